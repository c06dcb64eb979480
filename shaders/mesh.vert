#version 450
#extension GL_GOOGLE_include_directive : require
// Draws vertices that are already morphed (by the compute shader or by the CPU): only the
// keyframe transform from push constants and the camera are applied. TEXCOORD_0 and COLOR_0
// come from the morphed extra attributes that the same pass or the CPU wrote.
#include "morph_common.glsl"
#include "morph_targets.glsl"
#include "draw_attributes.glsl"
#ifdef MORPH_SHADING_VIEWS
#include "shading_attributes.glsl"
#include "skin.glsl"
// The neutral position, a second vertex stream, for the displacement of the weights view
// (skinned here, as the morphed vertices were, where a skin moves the instance).
layout(location = 2) in vec3 inNeutralPosition;
#endif

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;

layout(std430, set = 0, binding = MORPH_BINDING_EXTRA_OUTPUT) readonly buffer ExtraBlock {
    float morphedExtras[];
};

// Extra attribute a of vertex v as the morph wrote it; components past its count are 0.
vec4 morphedExtra(uint a, uint v) {
    ExtraLayout extra = extraLayout(a);
    uint first = extraValueIndex(extra, v);
    vec4 value = vec4(0.0);
    for (uint c = 0u; c < min(extra.components, 4u); ++c) {
        value[c] = morphedExtras[first + c];
    }
    return value;
}

void main() {
    outWorldPosition = objectToWorld(inPosition);
    outWorldNormal = normalToWorld(inNormal);
    gl_Position = camera.viewProjection * vec4(outWorldPosition, 1.0);
    uint v = uint(gl_VertexIndex);
    uint texcoord = extraIndexOf(MORPH_EXTRA_TEXCOORD0);
    uint color = extraIndexOf(MORPH_EXTRA_COLOR0);
    writeDrawAttributes(texcoord != MORPH_NO_EXTRA ? morphedExtra(texcoord, v).xy : vec2(0.0),
                        color != MORPH_NO_EXTRA,
                        color != MORPH_NO_EXTRA ? morphedExtra(color, v) : vec4(1.0),
                        color != MORPH_NO_EXTRA ? extraLayout(color).components : 4u);
#ifdef MORPH_SHADING_VIEWS
    vec3 neutralPosition = inNeutralPosition;
    if (isSkinned()) {
        neutralPosition = skinPosition(skinMatrix(v), inNeutralPosition);
    }
    writeShadingAttributes(inPosition, neutralPosition, texcoord != MORPH_NO_EXTRA);
#endif
}
