// Keyframe animation (docs/FORMULAS.md): keyframes k_i = {t_i, p_i, q_i}, the interval index and
// the fraction inside it, easing, constant speed along the path, smooth loops, and squash and
// stretch. Produces what the renderer pushes per frame: the object transform and the blend
// weights. Vulkan-free.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/curve.h"
#include "core/easing.h"

namespace morph {

struct Keyframe {
    double time = 0.0;  // seconds
    glm::dvec3 position{0.0};
    glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // glm order: w, x, y, z
};

// Shortest-arc spherical interpolation, normalized: q(0) = a, q(1) = ±b (b or -b, whichever is
// nearer a), |q(u)| = 1. Falls back to normalized lerp when a and b are nearly equal.
glm::dquat slerpShortest(const glm::dquat& a, const glm::dquat& b, double u);

// The interval lookup i = floor(t / t_interval), generalized to non-uniform key times: the index i
// with times[i] <= t < times[i+1] (the last interval for t >= times.back(), the first for t <
// times.front()) and f = (t - times[i]) / (times[i+1] - times[i]) clamped to [0, 1]. With uniform
// times t_i = i·t_interval this is i = floor(t / t_interval), f = t_c / t_interval.
struct IntervalLookup {
    size_t interval;
    double fraction;
};
IntervalLookup findInterval(std::span<const double> times, double t);

// Squash and stretch: a volume-preserving scale, s along an axis and 1/sqrt(s) across it
// (determinant 1). In flight the axis is the velocity and s > 1 grows with speed; where the
// acceleration is well above the track's reference level (an impact, such as the upward spike at
// the bottom of a bounce) the axis is the acceleration and s < 1. The exact rule is documented
// at computeSquashStretch in animation.cpp.
struct SquashStretchSettings {
    bool enabled = false;
    double strength = 0.5;    // 0 = off; 1 = s reaches 2 at twice the reference speed
    double maxStretch = 1.8;  // s is clamped to [1 / maxStretch, maxStretch]
};

struct SquashStretch {
    glm::dvec3 axis{0.0, 1.0, 0.0};  // unit
    double stretch = 1.0;            // s
    glm::dmat3 matrix() const;       // (1/sqrt(s)) I + (s - 1/sqrt(s)) axis axisᵀ
};

// velocity/acceleration in world units per second (and per second²); referenceSpeed and
// referenceAcceleration make them dimensionless (the track's mean speed and mean |a|).
SquashStretch computeSquashStretch(const glm::dvec3& velocity, const glm::dvec3& acceleration,
                                   double referenceSpeed, double referenceAcceleration,
                                   const SquashStretchSettings& settings);

struct TrackSettings {
    PathKind path = PathKind::Linear;
    bool constantSpeed = false;  // reparameterize by arc length (easing then applies to s)
    std::vector<Ease> ease{Ease::Linear};  // one for every segment, or one per segment
    bool loop = false;  // time wraps over [t_0, t_n]; needs the last key to repeat the first
    SquashStretchSettings squashStretch;
    double frameRate = 30.0;  // one frame is the width over which a key's velocity jump acts
    std::vector<BezierControls> bezierControls;  // optional, one per segment (Bezier only)
};

struct TransformSample {
    double time = 0.0;      // after loop wrapping
    size_t segment = 0;     // the interval index i
    double fraction = 0.0;  // the eased in-interval fraction E_i(f)
    glm::dvec3 position{0.0};
    glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 velocity{0.0};
    glm::dvec3 acceleration{0.0};
    SquashStretch squashStretch;
    // translate(position) · squashStretch (world axes) · rotate(orientation)
    glm::dmat4 model() const;
};

class TransformTrack {
public:
    // keyframes: >= 2, strictly increasing times, finite values, unit-length-able quaternions
    // (normalized here). Returns nullopt + *error (e.g. "keyframes[3].t: times must increase").
    static std::optional<TransformTrack> create(std::vector<Keyframe> keyframes,
                                                TrackSettings settings, std::string* error);

    double startTime() const;
    double endTime() const;
    double duration() const { return endTime() - startTime(); }
    const std::vector<Keyframe>& keyframes() const { return mKeyframes; }
    const TrackSettings& settings() const { return mSettings; }

    // The state at time t (seconds). With loop, t wraps into [start, end) with no jump; without,
    // t is clamped to [start, end].
    TransformSample sample(double t) const;

private:
    // Position, the eased fraction and the path's derivatives at a time already wrapped/clamped.
    void evaluate(double t, TransformSample& out) const;
    // The analytic velocity and acceleration of the eased path in segment i at the
    // in-interval fraction f (docs/FORMULAS.md, "Derivatives of the eased path").
    void pathDerivatives(size_t i, double f, glm::dvec3* velocity, glm::dvec3* acceleration) const;
    // The sum over keys of each key's velocity jump spread over one frame (a hat of half-width h
    // and area 1 centred on the key): the impulse of an impact, as a frame sees it.
    glm::dvec3 keyImpulses(double t, double h) const;

    std::vector<Keyframe> mKeyframes;
    TrackSettings mSettings;
    std::optional<Curve> mCurve;
    std::optional<ArcLength> mArcLength;
    std::vector<double> mSegmentTimes;  // key times, retimed by arc length with constantSpeed
    // Per key, the outgoing minus the incoming velocity (zero at an open track's ends).
    std::vector<glm::dvec3> mKeyJumps;
    double mReferenceSpeed = 1.0;
    double mReferenceAcceleration = 1.0;
};

// A blend weight over time for one target: keys {t, w}, linear between keys after per-segment
// easing, clamped before the first and after the last key (or wrapped with loop).
struct WeightKey {
    double time = 0.0;
    double weight = 0.0;
};

class WeightTrack {
public:
    static std::optional<WeightTrack> create(std::vector<WeightKey> keys, std::vector<Ease> ease,
                                             bool loop, std::string* error);
    double weightAt(double t) const;
    double startTime() const { return mKeys.front().time; }
    double endTime() const { return mKeys.back().time; }

private:
    std::vector<WeightKey> mKeys;
    std::vector<double> mTimes;  // the keys' times, for findInterval without a copy per call
    std::vector<Ease> mEase;
    bool mLoop = false;
};

}  // namespace morph
