// Template definitions for core/curve.h; included at its end, not on its own.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace morph {

// Equidistant supporting points on y(x), solved numerically: for each step find x_{k+1} with
// |p(x_{k+1}) - p(x_k)| = d, d = v·Δt. Since |p(x + h) - p(x)| >= |h|, the root lies in
// (x_k, x_k + d]: the bracket needs no search. Illinois regula falsi inside that bracket converges
// superlinearly and never leaves it; the distance is continuous and, for functions without
// vertical tangents, increasing in x_{k+1} (curve.h), so the root is the one nearest x_k.
// v·Δt < 0 walks towards -x; v·Δt = 0 repeats the start point.
template <typename Function>
std::vector<glm::dvec3> supportingPointsOnFunction(Function y, double x0, double velocity,
                                                   double dt, size_t count) {
    std::vector<glm::dvec3> points;
    points.reserve(count);
    if (count == 0) {
        return points;
    }
    const double step = velocity * dt;
    const double distance = std::abs(step);
    const double direction = step < 0.0 ? -1.0 : 1.0;
    // The header's 1e-12 relative accuracy of each step's length.
    const double tolerance = 1e-12 * distance;
    double x = x0;
    double yx = static_cast<double>(y(x));
    points.emplace_back(x, yx, 0.0);
    for (size_t k = 1; k < count; ++k) {
        const auto excess = [&](double h) {
            const double xh = x + direction * h;
            const double dy = static_cast<double>(y(xh)) - yx;
            return std::sqrt(h * h + dy * dy) - distance;
        };
        double lo = 0.0;
        double hi = distance;
        double fLo = -distance;
        double fHi = excess(hi);
        double h = hi;
        double fH = fHi;
        int side = 0;  // which end stayed put last time (Illinois halves its value)
        for (int iteration = 0; iteration < 200 && std::abs(fH) > tolerance; ++iteration) {
            const double denominator = fHi - fLo;
            h = denominator > 0.0 ? (lo * fHi - hi * fLo) / denominator : 0.5 * (lo + hi);
            if (!(h > lo && h < hi)) {
                h = 0.5 * (lo + hi);
            }
            fH = excess(h);
            if (fH < 0.0) {
                lo = h;
                fLo = fH;
                if (side == -1) {
                    fHi *= 0.5;
                }
                side = -1;
            } else {
                hi = h;
                fHi = fH;
                if (side == 1) {
                    fLo *= 0.5;
                }
                side = 1;
            }
            if (hi - lo <= 1e-15 * (std::abs(x) + distance)) {
                break;
            }
        }
        x += direction * h;
        yx = static_cast<double>(y(x));
        points.emplace_back(x, yx, 0.0);
    }
    return points;
}

}  // namespace morph
