// The lit picture's tone map, chosen by specialization constants (MORPH_SPEC_TONE_MAP,
// MORPH_SPEC_EXPOSURE): the same formulas as core/tone_map.h, which is their CPU reference and
// cites their sources. Linear colour in, display value in [0, 1] out (before the display gamma).

layout(constant_id = MORPH_SPEC_TONE_MAP) const uint kToneMap = MORPH_TONE_MAP_NONE;
// 2^EV of --exposure EV.
layout(constant_id = MORPH_SPEC_EXPOSURE) const float kExposureScale = 1.0;

// Khronos PBR Neutral.
vec3 toneMapPbrNeutral(vec3 color) {
    const float startCompression = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(color.r, min(color.g, color.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    color -= offset;
    float peak = max(color.r, max(color.g, color.b));
    if (peak < startCompression) {
        return color;
    }
    const float d = 1.0 - startCompression;
    float newPeak = 1.0 - d * d / (peak + d - startCompression);
    color *= newPeak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
    return mix(color, vec3(newPeak), g);
}

// Stephen Hill's ACES fit, after the 1/0.6 exposure boost.
vec3 toneMapAcesHill(vec3 color) {
    const mat3 acesInput = mat3(0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383, 0.04823,
                                0.01566, 0.83777);
    const mat3 acesOutput = mat3(1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276,
                                 -0.07367, -0.00605, 1.07602);
    vec3 v = acesInput * (color / 0.6);
    vec3 a = v * (v + 0.0245786) - 0.000090537;
    vec3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return clamp(acesOutput * (a / b), 0.0, 1.0);
}

vec3 toneMap(vec3 color) {
    color *= kExposureScale;
    if (kToneMap == MORPH_TONE_MAP_NEUTRAL) {
        color = toneMapPbrNeutral(color);
    } else if (kToneMap == MORPH_TONE_MAP_ACES) {
        color = toneMapAcesHill(color);
    }
    return clamp(color, 0.0, 1.0);
}
