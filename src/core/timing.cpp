#include "core/timing.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace morph {

IntervalFraction intervalFraction(double timeSeconds, double intervalSeconds) {
    assert(intervalSeconds > 0.0);
    const double interval = std::floor(timeSeconds / intervalSeconds);
    const double inside = timeSeconds - intervalSeconds * interval;
    // Rounding can leave t_c a hair outside [0, t_interval); clamp so f stays in [0, 1).
    const double fraction = std::clamp(inside / intervalSeconds, 0.0, std::nextafter(1.0, 0.0));
    return {static_cast<int64_t>(interval), fraction};
}

double wrapLoopTime(double timeSeconds, double startSeconds, double durationSeconds) {
    if (!std::isfinite(timeSeconds) || !(durationSeconds > 0.0) ||
        !std::isfinite(durationSeconds)) {
        return startSeconds;
    }
    double wrapped = startSeconds + std::fmod(timeSeconds - startSeconds, durationSeconds);
    if (wrapped < startSeconds) {
        wrapped += durationSeconds;
    }
    // fmod is exact, but the additions can round up onto the end: that is the start again.
    return wrapped >= startSeconds + durationSeconds ? startSeconds : wrapped;
}

double sequenceFrameTime(uint32_t frame, uint32_t frameCount, double startSeconds,
                         double durationSeconds, bool loop) {
    if (frameCount <= 1 || !(durationSeconds > 0.0)) {
        return startSeconds;
    }
    const double divisions =
        loop ? static_cast<double>(frameCount) : static_cast<double>(frameCount - 1);
    return startSeconds + durationSeconds * static_cast<double>(frame) / divisions;
}

double pingPong(double u) {
    return 1.0 - std::abs(2.0 * u - 1.0);
}

std::vector<float> sequenceWeights(double u, uint32_t targetCount) {
    std::vector<float> weights(targetCount, 0.0f);
    if (targetCount == 0) {
        return weights;
    }
    const double scaled = std::clamp(u, 0.0, 1.0) * targetCount;
    const uint32_t interval = std::min(static_cast<uint32_t>(scaled), targetCount - 1);
    const double f = scaled - interval;
    weights[interval] = static_cast<float>(f);
    if (interval > 0) {
        weights[interval - 1] = static_cast<float>(1.0 - f);
    }
    return weights;
}

}  // namespace morph
