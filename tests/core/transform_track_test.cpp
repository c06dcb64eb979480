#include "core/animation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

namespace morph {
namespace {

using glm::dquat;
using glm::dvec3;

std::vector<Keyframe> keysThrough(const std::vector<dvec3>& points, double duration) {
    std::vector<Keyframe> keys;
    for (size_t i = 0; i < points.size(); ++i) {
        keys.push_back({duration * static_cast<double>(i) / static_cast<double>(points.size() - 1),
                        points[i], dquat(1, 0, 0, 0)});
    }
    return keys;
}

TransformTrack makeTrack(std::vector<Keyframe> keys, TrackSettings settings) {
    std::string error;
    std::optional<TransformTrack> track =
        TransformTrack::create(std::move(keys), std::move(settings), &error);
    EXPECT_TRUE(track.has_value()) << error;
    return *track;
}

std::string createError(std::vector<Keyframe> keys, TrackSettings settings = {}) {
    std::string error;
    EXPECT_FALSE(TransformTrack::create(std::move(keys), std::move(settings), &error).has_value());
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    return error;
}

// The speed measured as a viewer sees it: |p(t + dt) - p(t)| / dt over `steps` equal steps of
// the whole track. Returns (max - min) / mean.
double speedSpread(const TransformTrack& track, int steps) {
    const double dt = track.duration() / steps;
    double lo = INFINITY;
    double hi = 0.0;
    double sum = 0.0;
    dvec3 previous = track.sample(track.startTime()).position;
    for (int k = 1; k <= steps; ++k) {
        const dvec3 p = track.sample(track.startTime() + k * dt).position;
        const double speed = glm::length(p - previous) / dt;
        lo = std::min(lo, speed);
        hi = std::max(hi, speed);
        sum += speed;
        previous = p;
    }
    return (hi - lo) / (sum / steps);
}

// Sharp turns and legs from 0.3 to 3.6 long: uniform key times make the speed vary a lot.
const std::vector<dvec3> kZigZag = {{0, 0, 0},   {1, 2, 0}, {2, 0, 0.5},  {5, 1, 0},
                                    {5.5, 3, 0}, {8, 0, 0}, {8.2, 0.2, 0}};

const std::vector<dvec3> kLoop = {{0, 0, 0},  {2, 0, 1},  {3, 2, 0},
                                  {1, 3, -1}, {-1, 1, 0}, {0, 0, 0}};

// ---------------------------------------------------------------------------------------------
// Validation

TEST(TransformTrackCreate, rejectsBadKeyframes) {
    const dquat identity(1, 0, 0, 0);
    EXPECT_EQ(createError({{0.0, dvec3(0), identity}}), "keyframes: need at least 2, got 1");
    EXPECT_EQ(createError({{0.0, dvec3(0), identity},
                           {1.0, dvec3(1), identity},
                           {2.0, dvec3(2), identity},
                           {2.0, dvec3(3), identity}}),
              "keyframes[3].t: times must increase");
    EXPECT_EQ(createError({{0.0, dvec3(0), identity}, {NAN, dvec3(1), identity}}),
              "keyframes[1].t: expected a finite number");
    EXPECT_EQ(createError({{0.0, dvec3(0), identity}, {1.0, dvec3(INFINITY), identity}}),
              "keyframes[1].position: expected finite numbers");
    EXPECT_EQ(createError({{0.0, dvec3(0), dquat(0, 0, 0, 0)}, {1.0, dvec3(1), identity}}),
              "keyframes[0].orientation: expected a nonzero finite length");
}

TEST(TransformTrackCreate, rejectsBadSettings) {
    const std::vector<Keyframe> keys = keysThrough(kZigZag, 6.0);  // 6 segments
    TrackSettings twoEases;
    twoEases.ease = {Ease::In, Ease::Out};
    EXPECT_EQ(createError(keys, twoEases), "ease: expected 1 entry or 6 (one per segment), got 2");
    TrackSettings noEase;
    noEase.ease.clear();
    EXPECT_NE(createError(keys, noEase).find("got 0"), std::string::npos);
    TrackSettings still;
    still.frameRate = 0.0;
    EXPECT_NE(createError(keys, still).find("frameRate"), std::string::npos);
    // Controls for a linear path would be ignored silently: refused instead.
    TrackSettings controls;
    controls.bezierControls.resize(6);
    EXPECT_NE(createError(keys, controls).find("path: "), std::string::npos);
    // Centripetal Catmull-Rom cannot pass the same point twice in a row.
    std::vector<Keyframe> pause = keys;
    pause[3].position = pause[2].position;
    TrackSettings catmullRom;
    catmullRom.path = PathKind::CatmullRom;
    EXPECT_EQ(createError(pause, catmullRom),
              "path: point 3 repeats point 2 (catmull-rom needs distinct consecutive points)");
}

TEST(TransformTrackCreate, loopMustEndAsItStarts) {
    TrackSettings loop;
    loop.loop = true;
    loop.path = PathKind::CatmullRom;
    std::vector<Keyframe> keys = keysThrough(kLoop, 5.0);
    keys.back().position = dvec3(1e-3, 0, 0);
    EXPECT_EQ(createError(keys, loop),
              "keyframes[5].position: a loop must end where it starts (keyframes[0].position)");
    keys.back().position = dvec3(0);
    keys.back().orientation = glm::angleAxis(0.1, dvec3(0, 0, 1));
    EXPECT_EQ(createError(keys, loop),
              "keyframes[5].orientation: a loop must end as it starts (keyframes[0].orientation)");
    // -q is the same rotation as q.
    keys.back().orientation = dquat(-1, 0, 0, 0);
    EXPECT_TRUE(TransformTrack::create(keys, loop, nullptr).has_value());
}

TEST(TransformTrackCreate, normalizesQuaternions) {
    const TransformTrack track =
        makeTrack({{0.0, dvec3(0), dquat(2, 0, 0, 0)}, {1.0, dvec3(1), dquat(0, 0, 0, 3)}}, {});
    EXPECT_NEAR(glm::length(track.keyframes()[0].orientation), 1.0, 1e-15);
    EXPECT_NEAR(glm::length(track.keyframes()[1].orientation), 1.0, 1e-15);
    EXPECT_NEAR(track.keyframes()[1].orientation.z, 1.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Timing and interpolation

TEST(TransformTrackSample, hitsTheKeyframes) {
    for (PathKind path : {PathKind::Linear, PathKind::CatmullRom, PathKind::Bezier}) {
        TrackSettings settings;
        settings.path = path;
        std::vector<Keyframe> keys = keysThrough(kZigZag, 3.0);
        for (size_t i = 0; i < keys.size(); ++i) {
            keys[i].orientation = glm::angleAxis(0.3 * static_cast<double>(i), dvec3(0, 1, 0));
        }
        const TransformTrack track = makeTrack(keys, settings);
        for (size_t i = 0; i < keys.size(); ++i) {
            const TransformSample s = track.sample(keys[i].time);
            EXPECT_LT(glm::length(s.position - keys[i].position), 1e-12) << toString(path);
            EXPECT_GT(std::abs(glm::dot(s.orientation, keys[i].orientation)), 1.0 - 1e-12);
        }
    }
}

TEST(TransformTrackSample, slerpsOrientationWithTheEasedFraction) {
    TrackSettings settings;
    settings.ease = {Ease::InOut};
    const TransformTrack track =
        makeTrack({{0.0, dvec3(0), dquat(1, 0, 0, 0)},
                   {2.0, dvec3(1, 0, 0), glm::angleAxis(std::numbers::pi / 2.0, dvec3(0, 0, 1))}},
                  settings);
    const TransformSample s = track.sample(0.5);  // f = 1/4, u = (1 - cos(π/4)) / 2
    const double u = (1.0 - std::cos(std::numbers::pi / 4.0)) / 2.0;
    EXPECT_EQ(s.segment, 0u);
    EXPECT_NEAR(s.fraction, u, 1e-12);
    EXPECT_NEAR(s.position.x, u, 1e-12);
    const dquat expected = glm::angleAxis(u * std::numbers::pi / 2.0, dvec3(0, 0, 1));
    EXPECT_GT(std::abs(glm::dot(s.orientation, expected)), 1.0 - 1e-12);
}

TEST(TransformTrackConstantSpeed, equalTimeStepsAreEqualDistancesOnACurvedPath) {
    TrackSettings settings;
    settings.path = PathKind::CatmullRom;
    const std::vector<Keyframe> keys = keysThrough(kZigZag, 4.0);

    // Uniform key times on legs of very different lengths, and Catmull-Rom's own speed
    // variation: far from constant. This is what the test guards against.
    const double uneven = speedSpread(makeTrack(keys, settings), 4000);
    EXPECT_GT(uneven, 1.0);

    settings.constantSpeed = true;
    const TransformTrack track = makeTrack(keys, settings);
    // Chord vs arc over one step (κ²Δs²/24) and the arc-length solve (1e-9) are all that is
    // left; the bound is 0.5 %.
    const double even = speedSpread(track, 4000);
    EXPECT_LT(even, 0.005);
    // Retiming keeps the ends and the duration.
    EXPECT_EQ(track.startTime(), 0.0);
    EXPECT_EQ(track.endTime(), 4.0);
    EXPECT_EQ(track.sample(0.0).position, kZigZag.front());
    EXPECT_LT(glm::length(track.sample(4.0).position - kZigZag.back()), 1e-12);
    RecordProperty("spreadWithoutConstantSpeed", std::to_string(uneven));
    RecordProperty("spreadWithConstantSpeed", std::to_string(even));
    std::printf("speed spread on the zig-zag: %.3g without constantSpeed, %.3g with\n", uneven,
                even);
}

TEST(TransformTrackConstantSpeed, supportingPointsAsKeyframesGiveConstantSpeed) {
    // The lecture's recipe ("Planing an Animation Path"): supporting points at equal distances,
    // keyframes at equal times, linear path. No arc-length retiming needed.
    for (int which = 0; which < 3; ++which) {
        std::vector<dvec3> points;
        if (which == 0) {
            points = supportingPointsOnLine(0.5, 1.0, 0.0, 2.0, 0.1, 41);
        } else if (which == 1) {
            points = supportingPointsOnFunction([](double x) { return x * x; }, -1.5, 2.0, 0.1, 41);
        } else {
            points = supportingPointsOnFunction([](double x) { return std::sin(3.0 * x); }, 0.0,
                                                2.0, 0.1, 41);
        }
        const TransformTrack track = makeTrack(keysThrough(points, 4.0), {});
        // 4 samples per key interval, so no step straddles a corner: every step is exact.
        const double spread = speedSpread(track, 160);
        EXPECT_LT(spread, 1e-9) << which;
        // Mid-interval, the one-frame stencil (1/30 s) stays inside one 0.1 s segment.
        EXPECT_NEAR(glm::length(track.sample(2.05).velocity), 2.0, 1e-9) << which;
    }
}

TEST(TransformTrackConstantSpeed, easeShapesTheArcLength) {
    TrackSettings settings;
    settings.path = PathKind::CatmullRom;
    settings.constantSpeed = true;
    settings.ease = {Ease::In};
    const std::vector<Keyframe> keys = keysThrough(kZigZag, 6.0);
    const TransformTrack track = makeTrack(keys, settings);

    // The retimed segment boundaries, as documented: proportional to arc length.
    const Curve curve = *Curve::create(PathKind::CatmullRom, kZigZag, false, {}, nullptr);
    const ArcLength arc(curve);
    const double total = arc.totalLength();
    for (size_t i = 0; i + 1 < kZigZag.size(); ++i) {
        const double s0 = arc.lengthAtSegmentStart(i);
        const double s1 = arc.lengthAtSegmentStart(i + 1);
        const double t0 = 6.0 * s0 / total;
        const double t1 = 6.0 * s1 / total;
        const TransformSample half = track.sample(0.5 * (t0 + t1));
        EXPECT_EQ(half.segment, i);
        // Ease "in": E(1/2) = 1 - cos(π/4) ≈ 0.29 of the segment's arc length, less than half.
        const double expected = 1.0 - std::cos(std::numbers::pi / 4.0);
        EXPECT_NEAR(half.fraction, expected, 1e-12);
        const ArcLength::Location at = arc.locate(curve, s0 + expected * (s1 - s0));
        EXPECT_LT(glm::length(half.position - curve.evaluate(at.segment, at.u)), 1e-9 * total);
        const double distance = [&] {
            // Arc length actually covered from the segment start to the sample.
            double s = 0.0;
            dvec3 previous = track.sample(t0).position;
            for (int k = 1; k <= 1000; ++k) {
                const dvec3 p = track.sample(t0 + (0.5 * (t1 - t0)) * k / 1000.0).position;
                s += glm::length(p - previous);
                previous = p;
            }
            return s;
        }();
        EXPECT_LT(distance, 0.5 * (s1 - s0));
        EXPECT_NEAR(distance, expected * (s1 - s0), 1e-4 * (s1 - s0));
    }
}

// ---------------------------------------------------------------------------------------------
// Loop and clamp

TEST(TransformTrackLoop, timeWrapsWithoutAJump) {
    for (bool constantSpeed : {false, true}) {
        TrackSettings settings;
        settings.path = PathKind::CatmullRom;
        settings.loop = true;
        settings.constantSpeed = constantSpeed;
        const TransformTrack track = makeTrack(keysThrough(kLoop, 5.0), settings);
        const TransformSample start = track.sample(0.0);
        const TransformSample nearEnd = track.sample(5.0 - 1e-9);
        // 1e-9 s at a speed of at most ~10 units/s.
        EXPECT_LT(glm::length(nearEnd.position - start.position), 1e-7);
        EXPECT_LT(nearEnd.time, 5.0);
        const TransformSample atEnd = track.sample(5.0);
        EXPECT_EQ(atEnd.time, 0.0);
        EXPECT_EQ(atEnd.position, start.position);
        // Whole periods later or earlier: the same state.
        for (double t : {0.3, 1.7, 4.9}) {
            EXPECT_LT(glm::length(track.sample(t + 15.0).position - track.sample(t).position),
                      1e-9);
            EXPECT_LT(glm::length(track.sample(t - 10.0).position - track.sample(t).position),
                      1e-9);
            EXPECT_GE(track.sample(t - 10.0).time, 0.0);
        }
        // The smooth loop: the velocity, by differences across the seam, does not turn there.
        const dvec3 vBefore = track.sample(5.0 - 0.05).velocity;
        const dvec3 vAfter = track.sample(0.05).velocity;
        const double cosine =
            glm::dot(vBefore, vAfter) / (glm::length(vBefore) * glm::length(vAfter));
        EXPECT_GT(cosine, std::cos(20.0 * std::numbers::pi / 180.0));  // 0.1 s apart
        const dvec3 vSeam = track.sample(0.0).velocity;
        EXPECT_GT(glm::dot(vSeam, vBefore), 0.0);
        EXPECT_GT(glm::dot(vSeam, vAfter), 0.0);
    }
}

TEST(TransformTrackSample, openTrackClampsTime) {
    const TransformTrack track = makeTrack(keysThrough(kZigZag, 3.0), {});
    EXPECT_EQ(track.sample(-2.0).time, 0.0);
    EXPECT_EQ(track.sample(-2.0).position, kZigZag.front());
    EXPECT_EQ(track.sample(7.0).time, 3.0);
    EXPECT_LT(glm::length(track.sample(7.0).position - kZigZag.back()), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Velocity, acceleration, model matrix

TEST(TransformTrackSample, velocityAndAccelerationOnAStraightConstantSpeedPath) {
    TrackSettings settings;
    settings.frameRate = 60.0;
    const TransformTrack track = makeTrack(
        {{1.0, dvec3(0), dquat(1, 0, 0, 0)}, {3.0, dvec3(4, 0, 0), dquat(1, 0, 0, 0)}}, settings);
    for (double t : {1.0, 1.5, 2.0, 3.0}) {
        const TransformSample s = track.sample(t);
        // Central inside, one-sided at the ends: exact for a linear motion either way.
        EXPECT_LT(glm::length(s.velocity - dvec3(2, 0, 0)), 1e-9) << t;
        EXPECT_LT(glm::length(s.acceleration), 1e-6) << t;
    }
}

TEST(TransformTrackSample, accelerationOfAnEasedMotion) {
    // x(t) = 1 - cos(t·π/2) on t in [0, 1] (ease "in"): x'' = (π/2)² cos(t·π/2).
    TrackSettings settings;
    settings.ease = {Ease::In};
    settings.frameRate = 1000.0;
    const TransformTrack track = makeTrack(
        {{0.0, dvec3(0), dquat(1, 0, 0, 0)}, {1.0, dvec3(1, 0, 0), dquat(1, 0, 0, 0)}}, settings);
    const double w = std::numbers::pi / 2.0;
    const TransformSample s = track.sample(0.5);
    // Central differences with h = 1 ms: O(h²) error, ~1e-6 here.
    EXPECT_NEAR(s.velocity.x, w * std::sin(0.5 * w), 1e-5);
    EXPECT_NEAR(s.acceleration.x, w * w * std::cos(0.5 * w), 1e-4);
}

// The bundled bounce (assets/bounce.json): 2.5 -> 1.0 in 0.6 s with ease "in", back up with
// "out", looping. At the impact the speed is the full analytic speed, 1.5 · E'(1) / 0.6 with
// E'(1) = π/2, not the ~0 a difference across the reversal gives.
TEST(TransformTrackSample, speedAtABounceImpactIsTheAnalyticSpeed) {
    TrackSettings settings;
    settings.ease = {Ease::In, Ease::Out};
    settings.loop = true;
    settings.squashStretch.enabled = true;
    const TransformTrack track = makeTrack({{0.0, dvec3(0, 2.5, 0), dquat(1, 0, 0, 0)},
                                            {0.6, dvec3(0, 1.0, 0), dquat(1, 0, 0, 0)},
                                            {1.2, dvec3(0, 2.5, 0), dquat(1, 0, 0, 0)}},
                                           settings);
    const double halfPi = std::numbers::pi / 2.0;
    const double impactSpeed = 1.5 * halfPi / 0.6;
    const TransformSample impact = track.sample(0.6);
    EXPECT_NEAR(glm::length(impact.velocity), impactSpeed, 1e-6 * impactSpeed);
    // One-sided at the key: the interval the key starts, so the ball is already going up.
    EXPECT_GT(impact.velocity.y, 0.0);
    // Just before the impact, falling at the analytic speed 1.5 · (π/2) sin(f·π/2) / 0.6.
    const double f = (0.6 - 1e-3) / 0.6;
    const double fallingSpeed = 1.5 * halfPi * std::sin(f * halfPi) / 0.6;
    const TransformSample falling = track.sample(0.6 - 1e-3);
    EXPECT_NEAR(falling.velocity.y, -fallingSpeed, 1e-6 * fallingSpeed);
    // The top of the bounce, the loop's seam, is at rest.
    EXPECT_NEAR(glm::length(track.sample(0.0).velocity), 0.0, 1e-12);
    // Squash and stretch reads the same derivatives: squashed along y at the impact.
    EXPECT_LT(impact.squashStretch.stretch, 1.0);
    EXPECT_NEAR(std::abs(impact.squashStretch.axis.y), 1.0, 1e-9);
}

TEST(TransformTrackSample, speedAtALinearTurnaroundIsTheAnalyticSpeed) {
    // 0 -> 4 -> 0 in x, one second each way, linear path and ease: speed 4 everywhere, the
    // turnaround and the open end included.
    const TransformTrack track = makeTrack({{0.0, dvec3(0), dquat(1, 0, 0, 0)},
                                            {1.0, dvec3(4, 0, 0), dquat(1, 0, 0, 0)},
                                            {2.0, dvec3(0), dquat(1, 0, 0, 0)}},
                                           {});
    for (double t : {0.0, 0.5, 1.0 - 1e-9, 1.0, 1.5, 2.0}) {
        EXPECT_NEAR(glm::length(track.sample(t).velocity), 4.0, 4e-6) << t;
    }
    EXPECT_LT(track.sample(1.0).velocity.x, 0.0);  // the key starts the way back
    EXPECT_GT(track.sample(1.0 - 1e-9).velocity.x, 0.0);
}

TEST(TransformTrackSample, analyticDerivativesMatchFineDifferencesInsideIntervals) {
    // Every path kind, with and without constant speed, under a non-trivial ease: v and a
    // against central differences of the positions over 1e-5 s, away from keys.
    for (PathKind path : {PathKind::Linear, PathKind::CatmullRom, PathKind::Bezier}) {
        for (bool constantSpeed : {false, true}) {
            TrackSettings settings;
            settings.path = path;
            settings.constantSpeed = constantSpeed;
            settings.ease = {Ease::InOut};
            // A key's velocity jump acts only within 1/frameRate of it: far from every sample.
            settings.frameRate = 1e4;
            const TransformTrack track = makeTrack(keysThrough(kZigZag, 3.0), settings);
            const double h = 1e-4;
            for (double t : {0.2, 0.7, 1.3, 2.2, 2.8}) {
                const TransformSample s = track.sample(t);
                const dvec3 before = track.sample(t - h).position;
                const dvec3 after = track.sample(t + h).position;
                const dvec3 v = (after - before) / (2.0 * h);
                const dvec3 a = (after - 2.0 * s.position + before) / (h * h);
                const std::string which = std::string(toString(path)) +
                                          (constantSpeed ? " constant speed" : "") +
                                          " t=" + std::to_string(t);
                // Central differences err by O(h²) (and the arc-length inversion adds its own
                // rounding under constant speed): far below these bounds.
                EXPECT_LT(glm::length(s.velocity - v), 1e-5 * std::max(1.0, glm::length(v)))
                    << which;
                EXPECT_LT(glm::length(s.acceleration - a), 1e-3 * std::max(1.0, glm::length(a)))
                    << which;
            }
        }
    }
}

TEST(TransformTrackSample, squashStretchFollowsTheSettings) {
    TrackSettings settings;
    settings.path = PathKind::CatmullRom;
    const std::vector<Keyframe> keys = keysThrough(kZigZag, 3.0);
    const TransformSample off = makeTrack(keys, settings).sample(1.0);
    EXPECT_EQ(off.squashStretch.stretch, 1.0);
    settings.squashStretch.enabled = true;
    const TransformSample on = makeTrack(keys, settings).sample(1.0);
    EXPECT_NE(on.squashStretch.stretch, 1.0);
    EXPECT_NEAR(glm::determinant(on.squashStretch.matrix()), 1.0, 1e-12);
}

TEST(TransformSampleModel, translatesScalesInWorldAxesThenRotates) {
    TransformSample s;
    s.position = dvec3(1, 2, 3);
    s.orientation = glm::angleAxis(std::numbers::pi / 2.0, dvec3(0, 0, 1));
    const glm::dmat4 plain = s.model();
    // The body's +x turns to +y, then moves by the position.
    const glm::dvec4 x = plain * glm::dvec4(1, 0, 0, 1);
    EXPECT_LT(glm::length(dvec3(x) - dvec3(1, 3, 3)), 1e-12);

    s.squashStretch.axis = dvec3(0, 1, 0);  // world y
    s.squashStretch.stretch = 4.0;          // 4 along y, 1/2 across
    const glm::dvec4 stretched = s.model() * glm::dvec4(1, 0, 0, 1);
    // Rotated onto world +y first, so stretched by 4 there.
    EXPECT_LT(glm::length(dvec3(stretched) - dvec3(1, 6, 3)), 1e-12);
    const glm::dvec4 across = s.model() * glm::dvec4(0, 1, 0, 1);  // rotated onto world -x
    EXPECT_LT(glm::length(dvec3(across) - dvec3(0.5, 2, 3)), 1e-12);
}

}  // namespace
}  // namespace morph
