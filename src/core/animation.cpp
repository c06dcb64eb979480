// The parts of the keyframe layer that the tracks share: shortest-arc slerp, the interval lookup,
// squash and stretch, and blend-weight tracks. TransformTrack lives in transform_track.cpp.
#include "core/animation.h"
#include "core/timing.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

namespace morph {

namespace {

// Below this angle between a and b (as 4-vectors) slerp's 1/sin(θ) weights lose precision and
// nlerp is indistinguishable from slerp: their difference is O(θ³), far below double rounding.
constexpr double kNlerpAngle = 1e-6;

// A loop's last weight must repeat the first; this absorbs rounding in generated scene files.
constexpr double kLoopWeightTolerance = 1e-9;

bool isFinite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

glm::dquat slerpShortest(const glm::dquat& a, const glm::dquat& b, double u) {
    const glm::dquat qa = glm::normalize(a);
    glm::dquat qb = glm::normalize(b);
    // q and -q are the same rotation; taking the one nearer a makes the path the short arc
    // (at most 180° of rotation) instead of the long way round.
    if (glm::dot(qa, qb) < 0.0) {
        qb = -qb;
    }
    // The angle between the 4-vectors from the half-angle identity: unlike acos(dot), which
    // loses half its digits near dot = 1, this is accurate for nearly equal quaternions.
    const double theta = 2.0 * std::atan2(glm::length(qa - qb), glm::length(qa + qb));
    if (theta < kNlerpAngle) {
        return glm::normalize(qa * (1.0 - u) + qb * u);
    }
    const double sinTheta = std::sin(theta);
    const double wa = std::sin((1.0 - u) * theta) / sinTheta;
    const double wb = std::sin(u * theta) / sinTheta;
    // Mathematically unit already; normalizing removes the rounding so errors cannot compound
    // when results are chained.
    return glm::normalize(qa * wa + qb * wb);
}

IntervalLookup findInterval(std::span<const double> times, double t) {
    assert(times.size() >= 2);
    if (times.size() < 2 || std::isnan(t)) {
        // No interval to speak of (a caller bug caught by the assert in debug builds) or no
        // meaningful time: answer the start of the first interval rather than read past the end.
        return {0, 0.0};
    }
    const size_t lastInterval = times.size() - 2;
    // The first key strictly after t: a t exactly on a key starts that key's interval, as
    // i = floor(t / t_interval) does for evenly spaced keys.
    const auto after = std::upper_bound(times.begin(), times.end(), t);
    const size_t afterIndex = static_cast<size_t>(after - times.begin());
    const size_t interval = std::min(afterIndex == 0 ? size_t{0} : afterIndex - 1, lastInterval);
    const double t0 = times[interval];
    const double t1 = times[interval + 1];
    // Comparisons first, so that t outside the keys, infinite t and a zero-length interval
    // (non-increasing times) all give a fraction in [0, 1] without dividing by zero.
    double fraction = 0.0;
    if (t >= t1) {
        fraction = 1.0;
    } else if (t > t0) {
        fraction = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    }
    return {interval, fraction};
}

glm::dmat3 SquashStretch::matrix() const {
    const double axisLength = glm::length(axis);
    if (!(stretch > 0.0) || !std::isfinite(stretch) || !(axisLength > 0.0) ||
        !std::isfinite(axisLength)) {
        return glm::dmat3(1.0);
    }
    // Renormalized so that a slightly non-unit axis still gives determinant 1.
    const glm::dvec3 n = axis / axisLength;
    const double across = 1.0 / std::sqrt(stretch);
    const double along = stretch - across;
    glm::dmat3 m(across);
    for (int column = 0; column < 3; ++column) {
        for (int row = 0; row < 3; ++row) {
            m[column][row] += along * n[row] * n[column];
        }
    }
    return m;
}

// Squash and stretch, the rule (v = velocity, a = acceleration, V = referenceSpeed,
// A = referenceAcceleration, k = strength):
//
//   stretch term  S = k · (|v| / V) / 2
//       Any motion smears along its direction, in proportion to speed: with k = 1, s = 2 at
//       twice the reference speed (the header's definition of strength).
//   impact term   I = k · max(0, |a| / A - 1)
//       Acceleration up to the track's reference level is ordinary flight (gravity, easing,
//       curving) and does not squash; beyond it, it does: with k = 1, s = 1/2 at twice the
//       reference acceleration. An impact is a short spike far above that level.
//       The whole |a| counts, not only its component against v: at the impact sample v is
//       the outgoing velocity (one-sided at the key) and a carries the key's velocity jump
//       spread over a frame (TransformTrack::sample), so at the bottom of a vertical bounce v
//       already points along the spike, and on a V-shaped path it is oblique to it. The spike
//       opposes the incoming motion in both cases.
//   net = S - I
//       net >= 0: axis = v / |v|, s = 1 + net             (flight: stretch along the motion)
//       net <  0: axis = a / |a|, s = 1 / (1 - net)       (impact: squash along the push)
//       Both give s = 1 at net = 0, so the deformation is continuous where the axis switches.
//   s is clamped to [1 / maxStretch, maxStretch].
//
// s = 1 along +Y (the identity) when the effect is off (disabled, strength <= 0), when nothing
// moves (v = 0 and |a| <= A), and for non-finite input (NaN or infinite vectors or settings,
// maxStretch below 1). A non-positive or non-finite reference switches off only its own term.
SquashStretch computeSquashStretch(const glm::dvec3& velocity, const glm::dvec3& acceleration,
                                   double referenceSpeed, double referenceAcceleration,
                                   const SquashStretchSettings& settings) {
    const SquashStretch identity;
    const double strength = settings.strength;
    const double maxStretch = settings.maxStretch;
    if (!settings.enabled || !(strength > 0.0) || !std::isfinite(strength) ||
        !(maxStretch >= 1.0) || std::isnan(maxStretch) || !isFinite(velocity) ||
        !isFinite(acceleration)) {
        return identity;
    }
    const double speed = glm::length(velocity);
    const double accel = glm::length(acceleration);
    if (!std::isfinite(speed) || !std::isfinite(accel)) {
        return identity;  // components finite but their length overflows
    }

    double stretchTerm = 0.0;
    if (referenceSpeed > 0.0 && std::isfinite(referenceSpeed)) {
        stretchTerm = strength * (speed / referenceSpeed) / 2.0;
    }
    double impactTerm = 0.0;
    if (referenceAcceleration > 0.0 && std::isfinite(referenceAcceleration)) {
        impactTerm = strength * std::max(0.0, accel / referenceAcceleration - 1.0);
    }
    const double net = stretchTerm - impactTerm;
    if (std::isnan(net)) {
        return identity;  // both terms overflowed (references near the smallest double)
    }

    SquashStretch result;
    if (net < 0.0) {
        result.axis = acceleration / accel;  // accel > 0: the impact term is positive
        result.stretch = 1.0 / (1.0 - net);
    } else if (net > 0.0) {
        result.axis = velocity / speed;  // speed > 0: the stretch term is positive
        result.stretch = 1.0 + net;
    } else {
        return identity;
    }
    result.stretch = std::clamp(result.stretch, 1.0 / maxStretch, maxStretch);
    return result;
}

std::optional<WeightTrack> WeightTrack::create(std::vector<WeightKey> keys, std::vector<Ease> ease,
                                               bool loop, std::string* error) {
    auto fail = [error](std::string message) -> std::optional<WeightTrack> {
        if (error != nullptr) {
            *error = std::move(message);
        }
        return std::nullopt;
    };
    // Messages start at the track's own JSON location ("keyframes[2].t"); the scene loader
    // prefixes where the track sits in the file.
    if (keys.empty()) {
        return fail("keyframes: expected at least one key");
    }
    for (size_t i = 0; i < keys.size(); ++i) {
        const std::string where = "keyframes[" + std::to_string(i) + "].";
        if (!std::isfinite(keys[i].time)) {
            return fail(where + "t: expected a finite number");
        }
        if (!std::isfinite(keys[i].weight)) {
            return fail(where + "w: expected a finite number");
        }
        if (i > 0 && !(keys[i].time > keys[i - 1].time)) {
            return fail(where + "t: times must increase");
        }
    }
    const size_t segments = keys.size() - 1;
    if (ease.size() != 1 && ease.size() != segments) {
        std::string expected = "1 entry";
        if (segments != 1) {
            expected += " or " + std::to_string(segments) + " (one per segment)";
        }
        return fail("ease: expected " + expected + ", got " + std::to_string(ease.size()));
    }
    if (loop) {
        if (keys.size() < 2) {
            return fail("loop needs at least two keys");
        }
        const double first = keys.front().weight;
        const double last = keys.back().weight;
        const double scale = std::max({1.0, std::abs(first), std::abs(last)});
        if (std::abs(last - first) > kLoopWeightTolerance * scale) {
            return fail("loop needs the last weight to equal the first");
        }
    }
    WeightTrack track;
    track.mKeys = std::move(keys);
    track.mTimes.resize(track.mKeys.size());
    std::transform(track.mKeys.begin(), track.mKeys.end(), track.mTimes.begin(),
                   [](const WeightKey& key) { return key.time; });
    track.mEase = std::move(ease);
    track.mLoop = loop;
    return track;
}

double WeightTrack::weightAt(double t) const {
    if (mKeys.size() == 1) {
        return mKeys.front().weight;
    }
    const double start = startTime();
    const double end = endTime();
    if (mLoop) {
        t = wrapLoopTime(t, start, end - start);
    }
    // Without loop, findInterval clamps: the first key's weight before it, the last's after.
    const IntervalLookup lookup = findInterval(mTimes, t);
    const Ease ease = mEase.size() == 1 ? mEase.front() : mEase[lookup.interval];
    const double e = applyEase(ease, lookup.fraction);
    // This form returns each key's weight exactly at e = 0 and e = 1.
    return (1.0 - e) * mKeys[lookup.interval].weight + e * mKeys[lookup.interval + 1].weight;
}

}  // namespace morph
