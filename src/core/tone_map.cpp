#include "core/tone_map.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/mat3x3.hpp>

namespace morph {

const char* toString(ToneMap toneMap) {
    switch (toneMap) {
        case ToneMap::Neutral:
            return "neutral";
        case ToneMap::Aces:
            return "aces";
        case ToneMap::None:
            return "none";
    }
    return "?";
}

std::optional<ToneMap> parseToneMap(std::string_view name) {
    for (ToneMap toneMap : kToneMaps) {
        if (name == toString(toneMap)) {
            return toneMap;
        }
    }
    return std::nullopt;
}

float exposureScale(float exposureEv) {
    return std::exp2(exposureEv);
}

glm::vec3 toneMapPbrNeutral(glm::vec3 color) {
    constexpr float kStartCompression = 0.8f - 0.04f;
    constexpr float kDesaturation = 0.15f;
    const float x = std::min(color.r, std::min(color.g, color.b));
    const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    color -= offset;
    const float peak = std::max(color.r, std::max(color.g, color.b));
    if (peak < kStartCompression) {
        return color;
    }
    constexpr float d = 1.0f - kStartCompression;
    const float newPeak = 1.0f - d * d / (peak + d - kStartCompression);
    color *= newPeak / peak;
    const float g = 1.0f - 1.0f / (kDesaturation * (peak - newPeak) + 1.0f);
    return glm::mix(color, glm::vec3(newPeak), g);
}

glm::vec3 toneMapAcesHill(glm::vec3 color) {
    // Column-major, as GLSL's mat3 constructor: each group of three is one column.
    const glm::mat3 input(0.59719f, 0.07600f, 0.02840f, 0.35458f, 0.90834f, 0.13383f, 0.04823f,
                          0.01566f, 0.83777f);
    const glm::mat3 output(1.60475f, -0.10208f, -0.00327f, -0.53108f, 1.10813f, -0.07276f,
                           -0.07367f, -0.00605f, 1.07602f);
    const glm::vec3 v = input * (color / 0.6f);
    const glm::vec3 a = v * (v + 0.0245786f) - 0.000090537f;
    const glm::vec3 b = v * (0.983729f * v + 0.4329510f) + 0.238081f;
    return glm::clamp(output * (a / b), 0.0f, 1.0f);
}

glm::vec3 applyToneMap(ToneMap toneMap, float exposureEv, glm::vec3 color) {
    color *= exposureScale(exposureEv);
    switch (toneMap) {
        case ToneMap::Neutral:
            color = toneMapPbrNeutral(color);
            break;
        case ToneMap::Aces:
            color = toneMapAcesHill(color);
            break;
        case ToneMap::None:
            break;
    }
    return glm::clamp(color, 0.0f, 1.0f);
}

}  // namespace morph
