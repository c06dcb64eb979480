// Push constants and the camera, shared by every vkmorph shader.
#include "layout.h"

// Mirrors morph::render::MorphPushConstants (src/render/gpu_layout.h), 128 bytes.
layout(push_constant) uniform MorphPush {
    vec4 modelRows[3];   // object -> world, the rows of a 3x4 affine matrix
    vec4 normalRows[3];  // inverse transpose of the 3x3 part, for normals
    vec4 pushedWeights;  // weights of the first MORPH_MAX_PUSHED_WEIGHTS targets
    uint targetCount;       // K, or the active-list length with MORPH_FLAG_ACTIVE_LIST
    uint vertexCount;
    uint flags;             // MORPH_FLAG_*
    uint pushedNormalMask;  // pushed weights: bit k set when target k has normal deltas
} pc;

layout(std140, set = 0, binding = MORPH_BINDING_CAMERA) uniform CameraBlock {
    mat4 viewProjection;
    vec4 eye;             // world-space camera position
    vec4 lightDirection;  // world-space direction towards the key light
    vec4 fillLightDirection;  // towards the fill light (materials only)
} camera;

vec3 objectToWorld(vec3 p) {
    vec4 h = vec4(p, 1.0);
    return vec3(dot(pc.modelRows[0], h), dot(pc.modelRows[1], h), dot(pc.modelRows[2], h));
}

vec3 normalToWorld(vec3 n) {
    return vec3(dot(pc.normalRows[0].xyz, n), dot(pc.normalRows[1].xyz, n),
                dot(pc.normalRows[2].xyz, n));
}
