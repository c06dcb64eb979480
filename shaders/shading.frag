#version 450
#extension GL_GOOGLE_include_directive : require
// The shading views of `--shading` (render::Shading), one binary for all of them, chosen by the
// specialization constant kShading; the lit picture is mesh.frag's. Every colour is written as
// computed (no display gamma), so a test can read the value back from the UNORM image.
#include "morph_common.glsl"

layout(constant_id = MORPH_SPEC_SHADING) const uint kShading = MORPH_SHADING_NORMALS;
// Weights: the displacement drawn at the top of the colour map; 0 draws everything at its bottom.
layout(constant_id = MORPH_SPEC_DISPLACEMENT_SCALE) const float kDisplacementScale = 1.0;

layout(location = 0) in vec3 inWorldPosition;
layout(location = 1) in vec3 inWorldNormal;
layout(location = 2) in vec2 inTexcoord;
// COLOR_0 is not shown by any view; declared so the interface matches what every vertex shader
// writes (draw_attributes.glsl).
layout(location = 3) in vec4 inColor;
layout(location = 4) flat in uint inHasColor;
layout(location = 5) in float inDisplacement;
layout(location = 6) flat in uint inHasTexcoord;

layout(location = 0) out vec4 outColor;

// A sequential colour map of five stops, black through violet, red and orange to pale yellow:
// lightness rises monotonically, so more displacement always reads as brighter, also in grey.
vec3 displacementColor(float t) {
    const vec3 stops[5] = vec3[](vec3(0.0, 0.0, 0.0), vec3(0.28, 0.05, 0.45),
                                 vec3(0.75, 0.15, 0.30), vec3(0.98, 0.55, 0.10),
                                 vec3(1.0, 0.95, 0.65));
    float x = clamp(t, 0.0, 1.0) * 4.0;
    int i = min(int(x), 3);
    return mix(stops[i], stops[i + 1], x - float(i));
}

void main() {
    vec3 color;
    if (kShading == MORPH_SHADING_NORMALS) {
        color = 0.5 + 0.5 * normalize(inWorldNormal);
    } else if (kShading == MORPH_SHADING_UV) {
        if (inHasTexcoord != 0u) {
            // fract(uv) in R and G; B holds an 8 x 8 checker per unit square (0 or 0.25), so
            // tiling and seams show while R and G stay the texture coordinate itself.
            vec2 cell = floor(inTexcoord * 8.0);
            float checker = mod(cell.x + cell.y, 2.0) == 0.0 ? 0.25 : 0.0;
            color = vec3(fract(inTexcoord), checker);
        } else {
            color = vec3(MORPH_SHADING_NO_TEXCOORD_GREY);
        }
    } else if (kShading == MORPH_SHADING_WEIGHTS) {
        float t = kDisplacementScale > 0.0 ? inDisplacement / kDisplacementScale : 0.0;
        color = displacementColor(t);
    } else {
        // Wireframe: the edges (polygonMode LINE) in one light colour.
        color = vec3(0.92, 0.92, 0.85);
    }
    outColor = vec4(color, 1.0);
}
