#include "core/easing.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace morph {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2.0;

}  // namespace

const char* toString(Ease ease) {
    switch (ease) {
        case Ease::Linear:
            return "linear";
        case Ease::In:
            return "in";
        case Ease::Out:
            return "out";
        case Ease::InOut:
            return "inout";
        case Ease::Smoothstep:
            return "smoothstep";
        case Ease::Cubic:
            return "cubic";
    }
    return "linear";
}

std::optional<Ease> parseEase(std::string_view name) {
    for (Ease ease :
         {Ease::Linear, Ease::In, Ease::Out, Ease::InOut, Ease::Smoothstep, Ease::Cubic}) {
        if (name == toString(ease)) {
            return ease;
        }
    }
    return std::nullopt;
}

double applyEase(Ease ease, double u) {
    // The ends are returned exactly: 1 - cos(π/2) rounds to 1 - 2^-53, and a key's value must be
    // hit exactly when its interval ends, so that consecutive segments join without a step.
    if (u <= 0.0) {
        return 0.0;
    }
    if (u >= 1.0) {
        return 1.0;
    }
    switch (ease) {
        case Ease::Linear:
            return u;
        case Ease::In:
            return 1.0 - std::cos(u * kHalfPi);
        case Ease::Out:
            return std::sin(u * kHalfPi);
        case Ease::InOut:
            return (1.0 - std::cos(u * kPi)) / 2.0;
        case Ease::Smoothstep:
            return u * u * (3.0 - 2.0 * u);
        case Ease::Cubic: {
            if (u < 0.5) {
                return 4.0 * u * u * u;
            }
            const double r = -2.0 * u + 2.0;
            return 1.0 - r * r * r / 2.0;
        }
    }
    return u;
}

double easeDerivative(Ease ease, double u) {
    // The closed forms are smooth on [0, 1], so evaluating them at the clamped ends gives the
    // one-sided derivatives there.
    u = std::clamp(u, 0.0, 1.0);
    switch (ease) {
        case Ease::Linear:
            return 1.0;
        case Ease::In:
            return kHalfPi * std::sin(u * kHalfPi);
        case Ease::Out:
            return kHalfPi * std::cos(u * kHalfPi);
        case Ease::InOut:
            return kHalfPi * std::sin(u * kPi);
        case Ease::Smoothstep:
            return 6.0 * u * (1.0 - u);
        case Ease::Cubic: {
            if (u < 0.5) {
                return 12.0 * u * u;
            }
            const double r = -2.0 * u + 2.0;
            return 3.0 * r * r;
        }
    }
    return 1.0;
}

double easeSecondDerivative(Ease ease, double u) {
    u = std::clamp(u, 0.0, 1.0);
    switch (ease) {
        case Ease::Linear:
            return 0.0;
        case Ease::In:
            return kHalfPi * kHalfPi * std::cos(u * kHalfPi);
        case Ease::Out:
            return -kHalfPi * kHalfPi * std::sin(u * kHalfPi);
        case Ease::InOut:
            return kHalfPi * kPi * std::cos(u * kPi);
        case Ease::Smoothstep:
            return 6.0 - 12.0 * u;
        case Ease::Cubic:
            return u < 0.5 ? 24.0 * u : -12.0 * (-2.0 * u + 2.0);
    }
    return 0.0;
}

std::vector<double> inbetweenFrameTimes(double t1, double t2, uint32_t n, Ease ease) {
    std::vector<double> times;
    times.reserve(n);
    const double span = t2 - t1;
    const double subintervals = static_cast<double>(n) + 1.0;
    for (uint32_t i = 1; i <= n; ++i) {
        times.push_back(t1 + span * applyEase(ease, static_cast<double>(i) / subintervals));
    }
    return times;
}

}  // namespace morph
