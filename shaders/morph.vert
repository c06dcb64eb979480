#version 450
#extension GL_GOOGLE_include_directive : require
// The vertex-shader morph path: the neutral vertex arrives as vertex attributes, the difference
// vectors are fetched by gl_VertexIndex, and the weights come from push constants or the active
// list. TEXCOORD_0 and COLOR_0 are morphed here too, for the fragment shader.
//
// One binary draws and captures: the specialization constant kCapture (MORPH_SPEC_CAPTURE) adds
// a store of what the shader computed, for `vkmorph export --path vertex` and the read-back
// tests, so the code that is tested is the code that draws. The store needs
// vertexPipelineStoresAndAtomics; for a device without it the build also compiles this file with
// MORPH_NO_VERTEX_STORES, which leaves the store out (and read-back is then unavailable).
#include "morph_common.glsl"
#include "morph_targets.glsl"
#include "skin.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;

// Delta streams (built with -DMORPH_DELTA_STREAMS=n): the position deltas of the first n terms
// of the morph arrive as vertex attributes, each bound at its target's slot in the dense delta
// buffer (render::MorphRenderer binds them per draw). lavapipe fetches vertex attributes in its
// vertex-fetch stage, in bulk, while a texel fetch in its single-threaded vertex shader costs a
// lookup per lane; a GPU's input assembler likewise prefetches attributes. The formats decode
// exactly (R32G32B32_SFLOAT, R16G16B16A16_SFLOAT, R16G16B16A16_SSCALED for snorm16's codes, then
// times the term's scale), so the sum is the same as through decodeDelta. The remaining terms, and every normal delta, are
// read by applyMorphTargets.
#ifndef MORPH_DELTA_STREAMS
#define MORPH_DELTA_STREAMS 0
#endif
#if MORPH_DELTA_STREAMS > 0
layout(location = 2) in vec3 inDeltaStreams[MORPH_DELTA_STREAMS];
#endif

#include "draw_attributes.glsl"
#ifdef MORPH_SHADING_VIEWS
#include "shading_attributes.glsl"
#endif

#ifndef MORPH_NO_VERTEX_STORES
layout(constant_id = MORPH_SPEC_CAPTURE) const bool kCapture = false;
layout(std430, set = 0, binding = MORPH_BINDING_OUTPUT) writeonly buffer CaptureBlock {
    float captured[];
};
layout(std430, set = 0, binding = MORPH_BINDING_EXTRA_OUTPUT) writeonly buffer ExtraCaptureBlock {
    float capturedExtras[];
};
#endif

void main() {
    vec3 position = inPosition;
    vec3 normal = inNormal;
    uint v = uint(gl_VertexIndex);
    uint firstPositionTerm = 0u;
#if MORPH_DELTA_STREAMS > 0
    // The host binds streams only for terms that exist and are dense (pc.targetCount >= n).
    for (uint j = 0u; j < uint(MORPH_DELTA_STREAMS); ++j) {
        MorphTerm term = morphTerm(j);
        position += term.positionWeight * (inDeltaStreams[j] * term.positionScale);
    }
    firstPositionTerm = uint(MORPH_DELTA_STREAMS);
#endif
    applyMorphTargets(v, firstPositionTerm, position, normal);
    // Then the skin (glTF 2.0 §3.7.3: the morphed position is the one that is skinned), and the
    // neutral the same way, for the shading views' displacement.
    vec3 neutralPosition = inPosition;
    mat4 skin = mat4(1.0);
    if (isSkinned()) {
        skin = skinMatrix(v);
        position = skinPosition(skin, position);
        normal = skinNormal(skin, normal);
        neutralPosition = skinPosition(skin, inPosition);
    }

#ifndef MORPH_NO_VERTEX_STORES
    if (kCapture) {
        uint base = v * MORPH_FLOATS_PER_VERTEX;
        captured[base] = position.x;
        captured[base + 1u] = position.y;
        captured[base + 2u] = position.z;
        captured[base + 3u] = normal.x;
        captured[base + 4u] = normal.y;
        captured[base + 5u] = normal.z;
        uint extraCount = extraAttributeCount();
        for (uint a = 0u; a < extraCount; ++a) {
            vec4 value = morphExtra(a, v);
            ExtraLayout extra = extraLayout(a);
            if (isSkinned() && extra.kind == MORPH_EXTRA_KIND_TANGENT && extra.components >= 3u) {
                value.xyz = skinTangent(skin, value.xyz);
            }
            uint first = extraValueIndex(extra, v);
            for (uint c = 0u; c < min(extra.components, 4u); ++c) {
                capturedExtras[first + c] = value[c];
            }
        }
        gl_PointSize = 1.0;  // the capture draws one point per vertex
    }
#endif

    outWorldPosition = objectToWorld(position);
    outWorldNormal = normalToWorld(normal);
    gl_Position = camera.viewProjection * vec4(outWorldPosition, 1.0);
    // Only the attributes the fragment shader reads are morphed for drawing.
    uint texcoord = extraIndexOf(MORPH_EXTRA_TEXCOORD0);
    uint color = extraIndexOf(MORPH_EXTRA_COLOR0);
    writeDrawAttributes(texcoord != MORPH_NO_EXTRA ? morphExtra(texcoord, v).xy : vec2(0.0),
                        color != MORPH_NO_EXTRA, color != MORPH_NO_EXTRA ? morphExtra(color, v)
                                                                         : vec4(1.0),
                        color != MORPH_NO_EXTRA ? extraLayout(color).components : 4u);
#ifdef MORPH_SHADING_VIEWS
    writeShadingAttributes(position, neutralPosition, texcoord != MORPH_NO_EXTRA);
#endif
}
