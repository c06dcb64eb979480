// What every vertex shader hands the fragment shader (mesh.frag): world position and normal,
// TEXCOORD_0, and COLOR_0 with a flat flag saying whether the mesh has one (without it the
// colour is exactly white, so the lit colour is unchanged). Include after morph_common.glsl.

layout(location = 0) out vec3 outWorldPosition;
layout(location = 1) out vec3 outWorldNormal;
layout(location = 2) out vec2 outTexcoord;
layout(location = 3) out vec4 outColor;
layout(location = 4) flat out uint outHasColor;

// COLOR_0 may be RGB: its alpha is then 1.
void writeDrawAttributes(vec2 texcoord, bool hasColor, vec4 color, uint colorComponents) {
    outTexcoord = texcoord;
    outColor = vec4(color.rgb, colorComponents >= 4u ? color.a : 1.0);
    outHasColor = hasColor ? 1u : 0u;
}
