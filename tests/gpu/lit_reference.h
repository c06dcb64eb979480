// The lit colour of a material, computed on the host by the formulas of docs/FORMULAS.md
// ("Shading materials", shaders/mesh.frag) with the renderer's two lights
// (MorphRenderer::setCamera), so a picture test can say which colour a pixel must have:
// a flat surface seen at a known pixel, its normal, the material's factors, and the display
// encoding of the UNORM target (clamp, then the 1/2.2 gamma). No tone map is applied: these are
// the pictures of a renderer that writes the shaded colour as it is.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/camera.h"
#include "core/material.h"

namespace morph::test {

// The renderer's lights: the key from above, left and in front, the fill from the right.
inline const glm::dvec3 kKeyLight = glm::normalize(glm::dvec3(-0.45, 0.8, 0.6));
inline const glm::dvec3 kFillLight = glm::normalize(glm::dvec3(0.8, 0.15, 0.45));
constexpr double kKeyIntensity = 0.9;
constexpr double kFillIntensity = 0.3;

// The sRGB transfer function's decode (IEC 61966-2-1), which an R8G8B8A8_SRGB texture applies.
inline double srgbToLinear(double encoded) {
    return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

inline glm::dvec3 hemisphere(const glm::dvec3& d) {
    const glm::dvec3 sky(0.40, 0.43, 0.48);
    const glm::dvec3 ground(0.14, 0.13, 0.12);
    return glm::mix(ground, sky, 0.5 + 0.5 * d.y);
}

inline glm::dvec3 directLight(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& l,
                              double intensity, const glm::dvec3& diffuse, const glm::dvec3& f0,
                              double a) {
    const double nl = std::max(glm::dot(n, l), 0.0);
    if (nl <= 0.0) {
        return glm::dvec3(0.0);
    }
    const double nv = std::max(glm::dot(n, v), 1e-4);
    const glm::dvec3 h = glm::normalize(l + v);
    const double nh = std::max(glm::dot(n, h), 0.0);
    const double vh = std::max(glm::dot(v, h), 0.0);
    const double a2 = a * a;
    const double denom = nh * nh * (a2 - 1.0) + 1.0;
    const double d = a2 / (std::numbers::pi * denom * denom);
    const double vis = 0.5 / (nl * std::sqrt(nv * nv * (1.0 - a2) + a2) +
                              nv * std::sqrt(nl * nl * (1.0 - a2) + a2));
    const glm::dvec3 f = f0 + (1.0 - f0) * std::pow(1.0 - vh, 5.0);
    return ((1.0 - f) * diffuse + std::numbers::pi * d * vis * f) * nl * intensity;
}

// The linear shaded colour of base colour `base` (linear RGB) with the material's metallic and
// roughness, at world point p with unit normal n, seen from `eye`.
inline glm::dvec3 litLinear(const glm::dvec3& base, double metallic, double roughness,
                            const glm::dvec3& n, const glm::dvec3& p, const glm::dvec3& eye) {
    const double a = std::max(roughness * roughness, 0.002);
    const glm::dvec3 v = glm::normalize(eye - p);
    const glm::dvec3 diffuse = base * (1.0 - metallic);
    const glm::dvec3 f0 = glm::mix(glm::dvec3(0.04), base, metallic);
    glm::dvec3 linear = directLight(n, v, kKeyLight, kKeyIntensity, diffuse, f0, a) +
                        directLight(n, v, kFillLight, kFillIntensity, diffuse, f0, a);
    const double nv = std::max(glm::dot(n, v), 0.0);
    const glm::dvec3 r = glm::reflect(-v, n);
    const glm::dvec3 environment = hemisphere(glm::normalize(glm::mix(r, n, roughness)));
    const glm::dvec3 fresnel =
        f0 + (glm::max(glm::dvec3(1.0 - roughness), f0) - f0) * std::pow(1.0 - nv, 5.0);
    linear += diffuse * hemisphere(n) + fresnel * environment * 1.6;
    return linear;
}

// The 8-bit value the UNORM target holds for a linear colour: clamped, gamma 1/2.2.
inline glm::dvec3 displayEncoded(const glm::dvec3& linear) {
    glm::dvec3 out;
    for (int c = 0; c < 3; ++c) {
        out[c] = 255.0 * std::pow(std::clamp(linear[c], 0.0, 1.0), 1.0 / 2.2);
    }
    return out;
}

// The displayed colour of `material` with base colour `base` (linear; the factor times any
// texel) on a surface of normal n at p.
inline glm::dvec3 litDisplayed(const Material& material, const glm::dvec3& base,
                               const glm::dvec3& n, const glm::dvec3& p, const glm::dvec3& eye) {
    return displayEncoded(
        litLinear(base, material.metallicFactor, material.roughnessFactor, n, p, eye));
}

// Where the centre of pixel (x, y) of a width x height picture looks at the plane z = z0 (world
// space): the ray through the pixel centre, intersected with the plane. The projection has
// Vulkan's Y-down flip, as the renderer's cameras do.
inline glm::dvec3 pixelOnPlaneZ(const Camera& camera, uint32_t x, uint32_t y, uint32_t width,
                                uint32_t height, double z0) {
    const glm::dmat4 inverse = glm::inverse(glm::dmat4(camera.viewProjection()));
    const double ndcX = (x + 0.5) / width * 2.0 - 1.0;
    const double ndcY = (y + 0.5) / height * 2.0 - 1.0;
    glm::dvec4 nearPoint = inverse * glm::dvec4(ndcX, ndcY, 0.0, 1.0);
    glm::dvec4 farPoint = inverse * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
    const glm::dvec3 a = glm::dvec3(nearPoint) / nearPoint.w;
    const glm::dvec3 b = glm::dvec3(farPoint) / farPoint.w;
    const double t = (z0 - a.z) / (b.z - a.z);
    return a + t * (b - a);
}

}  // namespace morph::test
