#version 450
#extension GL_GOOGLE_include_directive : require
// The compute morph path: one invocation per vertex writes the morphed (and, for a skinned
// instance, skinned) vertex into a buffer that mesh.vert then draws as its vertex buffer, and
// every extra attribute into the extra output that mesh.vert reads (a barrier in between orders
// the two).
#include "morph_common.glsl"
#include "morph_targets.glsl"
#include "skin.glsl"

layout(local_size_x = MORPH_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = MORPH_BINDING_NEUTRAL) readonly buffer NeutralBlock {
    float neutral[];
};

layout(std430, set = 0, binding = MORPH_BINDING_OUTPUT) writeonly buffer OutputBlock {
    float morphed[];
};

layout(std430, set = 0, binding = MORPH_BINDING_EXTRA_OUTPUT) writeonly buffer ExtraOutputBlock {
    float morphedExtras[];
};

void main() {
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertexCount) {
        return;
    }
    uint base = v * MORPH_FLOATS_PER_VERTEX;
    vec3 position = vec3(neutral[base], neutral[base + 1u], neutral[base + 2u]);
    vec3 normal = vec3(neutral[base + 3u], neutral[base + 4u], neutral[base + 5u]);
    applyMorphTargets(v, 0u, position, normal);
    // Then the skin: the morphed position is the one that is skinned (glTF 2.0 §3.7.3).
    mat4 skin = mat4(1.0);
    if (isSkinned()) {
        skin = skinMatrix(v);
        position = skinPosition(skin, position);
        normal = skinNormal(skin, normal);
    }
    morphed[base] = position.x;
    morphed[base + 1u] = position.y;
    morphed[base + 2u] = position.z;
    morphed[base + 3u] = normal.x;
    morphed[base + 4u] = normal.y;
    morphed[base + 5u] = normal.z;
    uint extraCount = extraAttributeCount();
    for (uint a = 0u; a < extraCount; ++a) {
        vec4 value = morphExtra(a, v);
        ExtraLayout extra = extraLayout(a);
        if (isSkinned() && extra.kind == MORPH_EXTRA_KIND_TANGENT && extra.components >= 3u) {
            value.xyz = skinTangent(skin, value.xyz);
        }
        uint first = extraValueIndex(extra, v);
        for (uint c = 0u; c < min(extra.components, 4u); ++c) {
            morphedExtras[first + c] = value[c];
        }
    }
}
