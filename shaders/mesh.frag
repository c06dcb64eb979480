#version 450
#extension GL_GOOGLE_include_directive : require
// Lit with the morphed normals: a key light, a cool sky / warm ground ambient and a Blinn-Phong
// highlight, so a change of shape shows as a change of shading. A mesh's COLOR_0 tints it.
#include "morph_common.glsl"

layout(location = 0) in vec3 inWorldPosition;
layout(location = 1) in vec3 inWorldNormal;
layout(location = 2) in vec2 inTexcoord;  // TEXCOORD_0, morphed; read by materials later
layout(location = 3) in vec4 inColor;     // COLOR_0, morphed
layout(location = 4) flat in uint inHasColor;

layout(location = 0) out vec4 outColor;

void main() {
    vec3 n = normalize(inWorldNormal);
    // Culling is off (exporters disagree on winding), so back faces are lit from their side.
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 l = normalize(camera.lightDirection.xyz);
    vec3 v = normalize(camera.eye.xyz - inWorldPosition);
    vec3 h = normalize(l + v);

    vec3 albedo = vec3(0.72, 0.34, 0.18);  // linear RGB
    if (inHasColor != 0u) {
        albedo *= inColor.rgb;  // glTF: COLOR_0 multiplies the base colour
    }
    vec3 sky = vec3(0.20, 0.24, 0.32);
    vec3 ground = vec3(0.05, 0.04, 0.035);
    vec3 ambient = mix(ground, sky, 0.5 + 0.5 * n.y);
    float diffuse = max(dot(n, l), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;
    vec3 linear = albedo * (ambient + diffuse) + vec3(0.3 * specular);
    // The target is UNORM, so apply the display gamma here.
    outColor = vec4(pow(clamp(linear, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
