#version 450
#extension GL_GOOGLE_include_directive : require
// Shades the morphed surface with the material of the range being drawn (set 1), or, for a
// mesh without materials, in the classic single colour. Either way a change of shape shows as a
// change of shading.
#include "morph_common.glsl"
#include "tone_map.glsl"

layout(location = 0) in vec3 inWorldPosition;
layout(location = 1) in vec3 inWorldNormal;
layout(location = 2) in vec2 inTexcoord;  // TEXCOORD_0, morphed
layout(location = 3) in vec4 inColor;     // COLOR_0, morphed
layout(location = 4) flat in uint inHasColor;

// Mirrors morph::render::MaterialUniforms (src/render/gpu_layout.h).
layout(std140, set = MORPH_SET_MATERIAL, binding = MORPH_MATERIAL_BINDING_FACTORS) uniform
MaterialBlock {
    vec4 baseColorFactor;  // linear RGBA
    vec4 factors;          // metallic, roughness, alphaCutoff, 0
    uvec4 modes;           // MORPH_SHADING_*, doubleSided, 0, 0
} material;
layout(set = MORPH_SET_MATERIAL, binding = MORPH_MATERIAL_BINDING_BASE_COLOR) uniform sampler2D
    baseColorTexture;

layout(location = 0) out vec4 outColor;

const float kPi = 3.14159265;

// The look of a mesh without materials: a key light, a cool sky / warm ground ambient and a
// Blinn-Phong highlight on one fixed colour (COLOR_0 tints it). Culling is off (exporters of
// such meshes disagree on winding), so back faces are lit from their side.
vec4 shadeClassic() {
    vec3 n = normalize(inWorldNormal);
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
    return vec4(linear, 1.0);
}

// The hemispheric ambient seen along direction d: warm ground below, cool sky above.
vec3 hemisphere(vec3 d) {
    const vec3 sky = vec3(0.40, 0.43, 0.48);
    const vec3 ground = vec3(0.14, 0.13, 0.12);
    return mix(ground, sky, 0.5 + 0.5 * d.y);
}

// One directional light of irradiance `intensity` (white) on the metallic-roughness BRDF:
//   f = (1 - F) c_diff / pi + D G F / (4 (n.l)(n.v)),
// D the GGX distribution with alpha = roughness^2, the Smith height-correlated visibility
// V = G / (4 (n.l)(n.v)) = 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2
// (1 - a^2) + a^2)), and F Schlick's Fresnel F0 + (1 - F0)(1 - v.h)^5. Returns f (n.l) E.
vec3 directLight(vec3 n, vec3 v, vec3 l, float intensity, vec3 diffuseColor, vec3 f0, float a) {
    float nl = max(dot(n, l), 0.0);
    if (nl <= 0.0) {
        return vec3(0.0);
    }
    float nv = max(dot(n, v), 1e-4);
    vec3 h = normalize(l + v);
    float nh = max(dot(n, h), 0.0);
    float vh = max(dot(v, h), 0.0);
    float a2 = a * a;
    float denom = nh * nh * (a2 - 1.0) + 1.0;
    float d = a2 / (kPi * denom * denom);
    float vis = 0.5 / (nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2));
    vec3 f = f0 + (1.0 - f0) * pow(1.0 - vh, 5.0);
    // E = pi * intensity, so that a white Lambertian surface facing the light reflects intensity.
    return ((1.0 - f) * diffuseColor + kPi * d * vis * f) * nl * intensity;
}

vec4 shadeMaterial(vec4 baseColor) {
    vec3 n = normalize(inWorldNormal);
    // Single-sided surfaces have their back faces culled; a double-sided one shows its back
    // face lit from that side.
    if (material.modes.y != 0u && !gl_FrontFacing) {
        n = -n;
    }
    float metallic = clamp(material.factors.x, 0.0, 1.0);
    float roughness = clamp(material.factors.y, 0.0, 1.0);
    // alpha = roughness^2 (glTF Appendix B), kept off zero so a mirror still has a highlight.
    float a = max(roughness * roughness, 0.002);
    vec3 v = normalize(camera.eye.xyz - inWorldPosition);
    vec3 diffuseColor = baseColor.rgb * (1.0 - metallic);
    vec3 f0 = mix(vec3(0.04), baseColor.rgb, metallic);

    vec3 key = normalize(camera.lightDirection.xyz);
    vec3 fill = normalize(camera.fillLightDirection.xyz);
    vec3 linear = directLight(n, v, key, 0.9, diffuseColor, f0, a) +
                  directLight(n, v, fill, 0.3, diffuseColor, f0, a);
    // Ambient: the hemisphere's irradiance on the diffuse part, and its radiance along the
    // mirror direction (blurred towards the normal's with roughness) times Schlick's Fresnel
    // at n.v, which fades to F0 for rough surfaces: a metal has no diffuse part, so this is
    // what keeps glTF's default material (white, metallic 1, roughness 1) a light grey.
    float nv = max(dot(n, v), 0.0);
    vec3 r = reflect(-v, n);
    vec3 environment = hemisphere(normalize(mix(r, n, roughness)));
    vec3 fresnel = f0 + (max(vec3(1.0 - roughness), f0) - f0) * pow(1.0 - nv, 5.0);
    linear += diffuseColor * hemisphere(n) + fresnel * environment * 1.6;
    return vec4(linear, baseColor.a);
}

void main() {
    uint shading = material.modes.x;
    vec4 shaded;
    if (shading == MORPH_SHADING_CLASSIC) {
        shaded = shadeClassic();
    } else {
        // glTF: base colour = factor x texture(TEXCOORD_0) x COLOR_0, all linear (the sRGB
        // texture is decoded by the sampler).
        vec4 baseColor = material.baseColorFactor * texture(baseColorTexture, inTexcoord);
        if (inHasColor != 0u) {
            baseColor *= inColor;
        }
        if (shading == MORPH_SHADING_MASK && baseColor.a < material.factors.z) {
            discard;
        }
        shaded = shadeMaterial(baseColor);
        if (shading != MORPH_SHADING_BLEND) {
            shaded.a = 1.0;
        }
    }
    // Exposure and tone map (--tone-map, --exposure), then the display gamma, since the target
    // is UNORM: glTF-Sample-Viewer's order.
    outColor = vec4(pow(toneMap(shaded.rgb), vec3(1.0 / 2.2)), clamp(shaded.a, 0.0, 1.0));
}
