#version 450
#extension GL_GOOGLE_include_directive : require
// The compute morph path: one invocation per vertex writes the morphed vertex into a buffer
// that mesh.vert then draws as its vertex buffer, and every extra attribute into the extra
// output that mesh.vert reads (a barrier in between orders the two).
#include "morph_common.glsl"
#include "morph_targets.glsl"

layout(local_size_x = MORPH_WORKGROUP_SIZE) in;

layout(constant_id = MORPH_SPEC_LEADING_TERMS) const uint kLeadingTerms = 0u;
layout(constant_id = MORPH_SPEC_NEUTRAL_TEXEL_WORDS) const uint kNeutralTexelWords = 3u;

// The neutral vertices as 12-byte texels, position then normal (render::Vertex): a texel fetch
// loads a whole vec3 per lane where lavapipe reads a storage buffer one word and one lane at a
// time (docs/PERFORMANCE.md measures both).
layout(set = 0, binding = MORPH_BINDING_NEUTRAL) uniform usamplerBuffer neutralVertices;

// Three floats of the neutral vertices from float `first` on (a multiple of 3).
vec3 neutralAt(uint first) {
    if (kNeutralTexelWords == 3u) {
        return uintBitsToFloat(texelFetch(neutralVertices, int(first / 3u)).xyz);
    }
    return uintBitsToFloat(uvec3(texelFetch(neutralVertices, int(first)).x,
                                 texelFetch(neutralVertices, int(first + 1u)).x,
                                 texelFetch(neutralVertices, int(first + 2u)).x));
}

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
    vec3 position = neutralAt(base);
    vec3 normal = neutralAt(base + 3u);
    // The leading dense terms in straight-line code (a constant trip count, unrolled): the host
    // picked this pipeline because its weights have at least kLeadingTerms such terms. Zero
    // weights add nothing, as in applyMorphTargets.
    for (uint j = 0u; j < kLeadingTerms; ++j) {
        MorphTerm term = morphTerm(j);
        if (term.positionWeight != 0.0) {
            position += term.positionWeight *
                        decodeDelta(densePosition(term.positionSlot, v), term.positionScale);
        }
    }
    applyMorphTargets(v, kLeadingTerms, position, normal);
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
        uint first = extraValueIndex(extra, v);
        for (uint c = 0u; c < min(extra.components, 4u); ++c) {
            morphedExtras[first + c] = value[c];
        }
    }
}
