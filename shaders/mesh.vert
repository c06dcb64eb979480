#version 450
#extension GL_GOOGLE_include_directive : require
// Draws vertices that are already morphed (by the compute shader or by the CPU): only the
// keyframe transform from push constants and the camera are applied.
#include "morph_common.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;

layout(location = 0) out vec3 outWorldPosition;
layout(location = 1) out vec3 outWorldNormal;

void main() {
    outWorldPosition = objectToWorld(inPosition);
    outWorldNormal = normalToWorld(inNormal);
    gl_Position = camera.viewProjection * vec4(outWorldPosition, 1.0);
}
