#version 450
#extension GL_GOOGLE_include_directive : require
// The vertex-shader morph path: the neutral vertex arrives as vertex attributes, the difference
// vectors are fetched by gl_VertexIndex, and the weights come from push constants.
//
// Built twice (see CMakeLists.txt): plain for drawing, and with MORPH_CAPTURE for
// `vkmorph export --path vertex`, where the same code also stores what it computed so the
// result can be read back. The capture variant needs vertexPipelineStoresAndAtomics.
#include "morph_common.glsl"
#include "morph_targets.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;

layout(location = 0) out vec3 outWorldPosition;
layout(location = 1) out vec3 outWorldNormal;

#ifdef MORPH_CAPTURE
layout(std430, set = 0, binding = MORPH_BINDING_OUTPUT) writeonly buffer CaptureBlock {
    float captured[];
};
#endif

void main() {
    vec3 position = inPosition;
    vec3 normal = inNormal;
    uint v = uint(gl_VertexIndex);
    applyMorphTargets(v, position, normal);

#ifdef MORPH_CAPTURE
    uint base = v * MORPH_FLOATS_PER_VERTEX;
    captured[base] = position.x;
    captured[base + 1u] = position.y;
    captured[base + 2u] = position.z;
    captured[base + 3u] = normal.x;
    captured[base + 4u] = normal.y;
    captured[base + 5u] = normal.z;
    gl_PointSize = 1.0;
#endif

    outWorldPosition = objectToWorld(position);
    outWorldNormal = normalToWorld(normal);
    gl_Position = camera.viewProjection * vec4(outWorldPosition, 1.0);
}
