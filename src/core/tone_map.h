// Tone mapping: how the lit picture's linear radiance, which a white surface under the key light,
// the fill light and the sky exceeds 1 in, becomes a display value in [0, 1] before the display
// gamma. As glTF-Sample-Viewer does it (its tonemapping.glsl): the colour is scaled by the
// exposure, then compressed by one operator. These are the CPU reference of shaders/mesh.frag's
// tone map (shared/tone_map.glsl); the shading views show data and are not tone mapped.
#pragma once

#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

namespace morph {

// Neutral: Khronos PBR Neutral (the default; it keeps base colours as they are up to 0.76 and
// rolls off above). Aces: Stephen Hill's fit of the ACES RRT and ODT with the 1/0.6 exposure
// boost glTF-Sample-Viewer and three.js apply before it. None: clamped to [0, 1], the picture
// vkmorph drew before it tone mapped.
enum class ToneMap { Neutral, Aces, None };

inline constexpr ToneMap kToneMaps[] = {ToneMap::Neutral, ToneMap::Aces, ToneMap::None};

const char* toString(ToneMap toneMap);
std::optional<ToneMap> parseToneMap(std::string_view name);

// --exposure EV: the linear colour is multiplied by 2^EV before the operator.
inline constexpr double kMaxAbsExposureEv = 16.0;
float exposureScale(float exposureEv);

// Khronos PBR Neutral ("Khronos PBR Neutral Tone Mapper", KhronosGroup/ToneMapping, 2024):
// with x = min(r, g, b), the offset f = x - 6.25 x^2 for x < 0.08, else 0.04, is removed; with
// p = max of the result, colours with p < 0.76 are kept; above it the peak is compressed to
// p' = 1 - d^2 / (p + d - 0.76), d = 0.24, the colour scaled by p' / p and mixed towards
// (p', p', p') by g = 1 - 1 / (0.15 (p - p') + 1).
glm::vec3 toneMapPbrNeutral(glm::vec3 color);

// ACES (Hill): c' = M_out · RRTAndODTFit(M_in · c / 0.6), clamped to [0, 1], where
// RRTAndODTFit(v) = (v (v + 0.0245786) - 0.000090537) / (v (0.983729 v + 0.4329510) + 0.238081)
// per component, M_in the sRGB -> ACES AP1 (with the RRT's saturation) matrix and M_out its way
// back (the ODT's saturation, AP1 -> sRGB).
glm::vec3 toneMapAcesHill(glm::vec3 color);

// The whole step: exposureScale(exposureEv) · color through `toneMap`, in [0, 1].
glm::vec3 applyToneMap(ToneMap toneMap, float exposureEv, glm::vec3 color);

}  // namespace morph
