#include "core/animation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace morph {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

glm::dquat axisAngle(double angle, const glm::dvec3& axis) {
    return glm::angleAxis(angle, glm::normalize(axis));
}

// The angle of the rotation that takes p to q (q and -q are the same rotation).
double rotationAngle(const glm::dquat& p, const glm::dquat& q) {
    const double d = std::min(1.0, std::abs(glm::dot(glm::normalize(p), glm::normalize(q))));
    return 2.0 * std::acos(d);
}

// The same rotation: equal up to sign.
void expectSameRotation(const glm::dquat& p, const glm::dquat& q, double tolerance) {
    EXPECT_NEAR(std::abs(glm::dot(p, q)), 1.0, tolerance)
        << "p = (" << p.w << ", " << p.x << ", " << p.y << ", " << p.z << ") q = (" << q.w << ", "
        << q.x << ", " << q.y << ", " << q.z << ")";
}

glm::dquat randomQuat(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    return glm::normalize(glm::dquat(normal(rng), normal(rng), normal(rng), normal(rng)));
}

glm::dvec3 randomVector(std::mt19937_64& rng, double scale) {
    std::normal_distribution<double> normal(0.0, scale);
    return {normal(rng), normal(rng), normal(rng)};
}

// ---------------------------------------------------------------------------------------------
// slerpShortest

TEST(SlerpShortest, hitsTheEndpoints) {
    std::mt19937_64 rng(1);
    for (int trial = 0; trial < 100; ++trial) {
        const glm::dquat a = randomQuat(rng);
        const glm::dquat b = randomQuat(rng);
        const glm::dquat q0 = slerpShortest(a, b, 0.0);
        EXPECT_NEAR(glm::length(q0 - a), 0.0, 1e-14);  // a itself, not only the same rotation
        expectSameRotation(slerpShortest(a, b, 1.0), b, 1e-14);
    }
}

TEST(SlerpShortest, staysUnitLength) {
    std::mt19937_64 rng(2);
    for (int trial = 0; trial < 100; ++trial) {
        const glm::dquat a = randomQuat(rng);
        const glm::dquat b = randomQuat(rng);
        for (int i = 0; i <= 64; ++i) {
            EXPECT_NEAR(glm::length(slerpShortest(a, b, i / 64.0)), 1.0, 1e-14);
        }
    }
}

TEST(SlerpShortest, normalizesItsInputs) {
    const glm::dquat a = 3.0 * axisAngle(0.2, {1, 0, 0});
    const glm::dquat b = 0.5 * axisAngle(1.2, {1, 0, 0});
    const glm::dquat q = slerpShortest(a, b, 0.5);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    expectSameRotation(q, axisAngle(0.7, {1, 0, 0}), 1e-15);
}

TEST(SlerpShortest, bAndMinusBGiveTheSameRotation) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 100; ++trial) {
        const glm::dquat a = randomQuat(rng);
        const glm::dquat b = randomQuat(rng);
        for (int i = 0; i <= 16; ++i) {
            const double u = i / 16.0;
            expectSameRotation(slerpShortest(a, b, u), slerpShortest(a, -b, u), 1e-14);
        }
    }
}

TEST(SlerpShortest, takesTheShortArcAtConstantAngularSpeed) {
    std::mt19937_64 rng(4);
    for (int trial = 0; trial < 100; ++trial) {
        const glm::dquat a = randomQuat(rng);
        // Half of the time b is given on the far side of the 4-sphere (dot < 0).
        const glm::dquat b = (trial % 2 == 0 ? 1.0 : -1.0) * randomQuat(rng);
        const double shortAngle = rotationAngle(a, b);  // <= π
        ASSERT_LE(shortAngle, kPi + 1e-12);
        double previous = 0.0;
        for (int i = 1; i <= 32; ++i) {
            const double u = i / 32.0;
            const double angle = rotationAngle(a, slerpShortest(a, b, u));
            EXPECT_GT(angle, previous) << "trial " << trial << " u=" << u;
            EXPECT_NEAR(angle, u * shortAngle, 1e-7) << "trial " << trial << " u=" << u;
            previous = angle;
        }
        EXPECT_NEAR(rotationAngle(a, slerpShortest(a, b, 0.5)), shortAngle / 2.0, 1e-7);
    }
}

TEST(SlerpShortest, goesTheShortWayAroundAnAxis) {
    const glm::dquat a(1.0, 0.0, 0.0, 0.0);
    // 270° about +z is the same rotation as -90°: the short way passes -45°, not +135°.
    const glm::dquat b = axisAngle(1.5 * kPi, {0, 0, 1});
    const glm::dquat half = slerpShortest(a, b, 0.5);
    expectSameRotation(half, axisAngle(-0.25 * kPi, {0, 0, 1}), 1e-14);
    // 90° about +z: the middle is 45°.
    expectSameRotation(slerpShortest(a, axisAngle(0.5 * kPi, {0, 0, 1}), 0.5),
                       axisAngle(0.25 * kPi, {0, 0, 1}), 1e-14);
}

TEST(SlerpShortest, nearlyEqualQuaternionsFallBackCleanly) {
    const glm::dquat a = axisAngle(0.3, {1, 2, 3});
    for (double delta : {0.0, 1e-15, 1e-12, 1e-9, 1e-7, 1e-5}) {
        const glm::dquat b = axisAngle(0.3 + delta, {1, 2, 3});
        for (int i = 0; i <= 8; ++i) {
            const double u = i / 8.0;
            const glm::dquat q = slerpShortest(a, b, u);
            ASSERT_TRUE(std::isfinite(q.w) && std::isfinite(q.x)) << delta;
            EXPECT_NEAR(glm::length(q), 1.0, 1e-15) << delta;
            expectSameRotation(q, axisAngle(0.3 + u * delta, {1, 2, 3}), 1e-15);
        }
    }
}

TEST(SlerpShortest, oppositeRotationsAreHandled) {
    // 180° apart as rotations (dot = 0): any great arc is shortest; the result must still be a
    // unit quaternion halfway between.
    const glm::dquat a(1.0, 0.0, 0.0, 0.0);
    const glm::dquat b = axisAngle(kPi, {0, 1, 0});
    const glm::dquat half = slerpShortest(a, b, 0.5);
    EXPECT_NEAR(glm::length(half), 1.0, 1e-15);
    EXPECT_NEAR(rotationAngle(a, half), kPi / 2.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// findInterval

TEST(FindInterval, uniformTimesMatchTheLecture) {
    // The lecture's example: keys at 0, 0.25, ..., 1.0; i = floor(t / T), t_c = t - T·i,
    // f = t_c / T.
    const double interval = 0.25;
    const std::vector<double> times = {0.0, 0.25, 0.5, 0.75, 1.0};
    for (int k = 0; k < 1000; ++k) {
        const double t = (k + 0.5) / 1000.0;  // never exactly on a key
        const double i = std::floor(t / interval);
        const double tc = t - interval * i;
        const IntervalLookup lookup = findInterval(times, t);
        EXPECT_EQ(lookup.interval, static_cast<size_t>(i)) << "t=" << t;
        EXPECT_NEAR(lookup.fraction, tc / interval, 1e-12) << "t=" << t;
    }
    const IntervalLookup r = findInterval(times, 0.3);  // i = 1, t_c = 0.05, f = 0.2
    EXPECT_EQ(r.interval, 1u);
    EXPECT_NEAR(r.fraction, 0.2, 1e-12);
}

TEST(FindInterval, aTimeOnAKeyStartsThatKeysInterval) {
    const std::vector<double> times = {0.0, 0.25, 0.5, 0.75, 1.0};
    for (size_t k = 0; k + 1 < times.size(); ++k) {
        const IntervalLookup lookup = findInterval(times, times[k]);
        EXPECT_EQ(lookup.interval, k);
        EXPECT_EQ(lookup.fraction, 0.0);
    }
}

TEST(FindInterval, nonUniformTimes) {
    const std::vector<double> times = {-1.0, 0.5, 2.0, 2.5, 6.5};
    struct Case {
        double t;
        size_t interval;
        double fraction;
    };
    const Case cases[] = {
        {-1.0, 0, 0.0},   {-0.25, 0, 0.5}, {0.5, 1, 0.0},  {1.625, 1, 0.75}, {2.0, 2, 0.0},
        {2.125, 2, 0.25}, {2.5, 3, 0.0},   {5.5, 3, 0.75}, {6.5, 3, 1.0},
    };
    for (const Case& c : cases) {
        const IntervalLookup lookup = findInterval(times, c.t);
        EXPECT_EQ(lookup.interval, c.interval) << "t=" << c.t;
        EXPECT_NEAR(lookup.fraction, c.fraction, 1e-15) << "t=" << c.t;
    }
}

TEST(FindInterval, clampsOutsideTheKeys) {
    const std::vector<double> times = {1.0, 2.0, 4.0};
    const IntervalLookup before = findInterval(times, 0.0);
    EXPECT_EQ(before.interval, 0u);
    EXPECT_EQ(before.fraction, 0.0);
    const IntervalLookup atEnd = findInterval(times, 4.0);
    EXPECT_EQ(atEnd.interval, 1u);
    EXPECT_EQ(atEnd.fraction, 1.0);
    const IntervalLookup after = findInterval(times, 100.0);
    EXPECT_EQ(after.interval, 1u);
    EXPECT_EQ(after.fraction, 1.0);
    const IntervalLookup farAfter = findInterval(times, kInf);
    EXPECT_EQ(farAfter.interval, 1u);
    EXPECT_EQ(farAfter.fraction, 1.0);
    const IntervalLookup farBefore = findInterval(times, -kInf);
    EXPECT_EQ(farBefore.interval, 0u);
    EXPECT_EQ(farBefore.fraction, 0.0);
}

TEST(FindInterval, twoKeysAreOneInterval) {
    const std::vector<double> times = {0.0, 2.0};
    for (int k = 0; k <= 20; ++k) {
        const double t = k / 10.0;
        const IntervalLookup lookup = findInterval(times, t);
        EXPECT_EQ(lookup.interval, 0u);
        EXPECT_NEAR(lookup.fraction, t / 2.0, 1e-15);
    }
}

TEST(FindInterval, nanTimeGivesTheStart) {
    const std::vector<double> times = {0.0, 1.0, 2.0};
    const IntervalLookup lookup = findInterval(times, kNaN);
    EXPECT_EQ(lookup.interval, 0u);
    EXPECT_EQ(lookup.fraction, 0.0);
}

TEST(FindInterval, fractionStaysInTheUnitIntervalForRandomTimes) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> gap(1e-6, 3.0);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<double> times = {gap(rng) - 1.5};
        for (int k = 0; k < 10; ++k) {
            times.push_back(times.back() + gap(rng));
        }
        std::uniform_real_distribution<double> anyTime(times.front() - 1.0, times.back() + 1.0);
        for (int k = 0; k < 100; ++k) {
            const double t = anyTime(rng);
            const IntervalLookup lookup = findInterval(times, t);
            ASSERT_LT(lookup.interval, times.size() - 1);
            EXPECT_GE(lookup.fraction, 0.0);
            EXPECT_LE(lookup.fraction, 1.0);
            if (t >= times.front() && t < times.back()) {
                EXPECT_LE(times[lookup.interval], t);
                EXPECT_LT(t, times[lookup.interval + 1]);
                const double back =
                    times[lookup.interval] +
                    lookup.fraction * (times[lookup.interval + 1] - times[lookup.interval]);
                EXPECT_NEAR(back, t, 1e-12);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// SquashStretch::matrix

TEST(SquashStretchMatrix, identityAtStretchOne) {
    const SquashStretch unit;
    const glm::dmat3 m = unit.matrix();
    for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
            EXPECT_EQ(m[c][r], c == r ? 1.0 : 0.0);
        }
    }
}

TEST(SquashStretchMatrix, preservesVolumeAndMapsTheAxes) {
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> stretch(0.2, 5.0);
    for (int trial = 0; trial < 1000; ++trial) {
        SquashStretch ss;
        ss.axis = glm::normalize(randomVector(rng, 1.0));
        ss.stretch = stretch(rng);
        const glm::dmat3 m = ss.matrix();
        EXPECT_NEAR(glm::determinant(m), 1.0, 1e-12) << "s=" << ss.stretch;
        // axis -> s·axis
        const glm::dvec3 mappedAxis = m * ss.axis;
        EXPECT_NEAR(glm::length(mappedAxis - ss.stretch * ss.axis), 0.0, 1e-12);
        // perpendicular w -> w / sqrt(s)
        const glm::dvec3 w = glm::cross(ss.axis, randomVector(rng, 1.0));
        const glm::dvec3 mappedW = m * w;
        EXPECT_NEAR(glm::length(mappedW - w / std::sqrt(ss.stretch)), 0.0,
                    1e-12 * std::max(1.0, glm::length(w)));
        // Symmetric: a pure scale, no rotation.
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) {
                EXPECT_NEAR(m[c][r], m[r][c], 1e-15);
            }
        }
    }
}

TEST(SquashStretchMatrix, degenerateInputGivesTheIdentity) {
    SquashStretch zeroAxis;
    zeroAxis.axis = glm::dvec3(0.0);
    zeroAxis.stretch = 2.0;
    EXPECT_EQ(zeroAxis.matrix(), glm::dmat3(1.0));
    SquashStretch badStretch;
    badStretch.stretch = kNaN;
    EXPECT_EQ(badStretch.matrix(), glm::dmat3(1.0));
    badStretch.stretch = -1.0;
    EXPECT_EQ(badStretch.matrix(), glm::dmat3(1.0));
}

// ---------------------------------------------------------------------------------------------
// computeSquashStretch

SquashStretchSettings enabledSettings(double strength = 0.5, double maxStretch = 1.8) {
    SquashStretchSettings settings;
    settings.enabled = true;
    settings.strength = strength;
    settings.maxStretch = maxStretch;
    return settings;
}

void expectIdentity(const SquashStretch& ss) {
    EXPECT_EQ(ss.stretch, 1.0);
    EXPECT_EQ(ss.axis, glm::dvec3(0.0, 1.0, 0.0));
}

void expectParallel(const glm::dvec3& a, const glm::dvec3& b) {
    EXPECT_NEAR(std::abs(glm::dot(glm::normalize(a), glm::normalize(b))), 1.0, 1e-12);
}

TEST(ComputeSquashStretch, offWhenDisabledOrWithoutStrength) {
    const glm::dvec3 v(5.0, 0.0, 0.0);
    const glm::dvec3 a(0.0, 50.0, 0.0);
    SquashStretchSettings disabled = enabledSettings();
    disabled.enabled = false;
    expectIdentity(computeSquashStretch(v, a, 1.0, 1.0, disabled));
    expectIdentity(computeSquashStretch(v, {}, 1.0, 1.0, enabledSettings(0.0)));
    expectIdentity(computeSquashStretch(v, a, 1.0, 1.0, enabledSettings(0.0)));
    expectIdentity(computeSquashStretch(v, a, 1.0, 1.0, enabledSettings(-1.0)));
}

TEST(ComputeSquashStretch, atRestIsTheIdentity) {
    expectIdentity(computeSquashStretch({}, {}, 1.0, 1.0, enabledSettings()));
    // Acceleration at or below the reference level is flight, not impact.
    expectIdentity(computeSquashStretch({}, {0.0, -1.0, 0.0}, 1.0, 1.0, enabledSettings()));
}

TEST(ComputeSquashStretch, nonFiniteInputIsTheIdentity) {
    const glm::dvec3 v(2.0, 0.0, 0.0);
    const glm::dvec3 a(0.0, 3.0, 0.0);
    const auto s = enabledSettings();
    expectIdentity(computeSquashStretch({kNaN, 0.0, 0.0}, a, 1.0, 1.0, s));
    expectIdentity(computeSquashStretch(v, {0.0, kInf, 0.0}, 1.0, 1.0, s));
    expectIdentity(computeSquashStretch({1e300, 1e300, 0.0}, a, 1.0, 1.0, s));  // |v| overflows
    expectIdentity(computeSquashStretch(v, a, 1.0, 1.0, enabledSettings(kNaN)));
    expectIdentity(computeSquashStretch(v, a, 1.0, 1.0, enabledSettings(kInf)));
    expectIdentity(computeSquashStretch(v, a, 1.0, 1.0, enabledSettings(0.5, kNaN)));
    expectIdentity(computeSquashStretch(v, a, 1.0, 1.0, enabledSettings(0.5, 0.5)));
    // A missing reference switches off its term only.
    expectIdentity(computeSquashStretch(v, {}, kNaN, 1.0, s));
    expectIdentity(computeSquashStretch({}, a, 1.0, 0.0, s));
    EXPECT_GT(computeSquashStretch(v, a, 1.0, kNaN, s).stretch, 1.0);
}

TEST(ComputeSquashStretch, flightStretchesAlongTheVelocity) {
    const auto settings = enabledSettings(0.5, 10.0);
    const glm::dvec3 gravity(0.0, -0.5, 0.0);  // below the reference acceleration of 1
    double previous = 1.0;
    for (double speed : {0.1, 0.5, 1.0, 2.0, 4.0, 8.0}) {
        const glm::dvec3 v = speed * glm::normalize(glm::dvec3(1.0, 0.5, -0.25));
        const SquashStretch ss = computeSquashStretch(v, gravity, 1.0, 1.0, settings);
        EXPECT_GT(ss.stretch, previous) << speed;  // s > 1 and increasing with speed
        EXPECT_NEAR(glm::length(ss.axis), 1.0, 1e-15);
        EXPECT_NEAR(glm::dot(ss.axis, glm::normalize(v)), 1.0, 1e-15);
        // The documented rule: s = 1 + k·(|v|/V)/2.
        EXPECT_NEAR(ss.stretch, 1.0 + 0.5 * speed / 2.0, 1e-14) << speed;
        previous = ss.stretch;
    }
}

TEST(ComputeSquashStretch, strengthOneReachesTwoAtTwiceTheReferenceSpeed) {
    const double referenceSpeed = 3.0;
    const SquashStretch ss = computeSquashStretch({0.0, 0.0, -2.0 * referenceSpeed}, {}, 3.0, 1.0,
                                                  enabledSettings(1.0, 4.0));
    EXPECT_NEAR(ss.stretch, 2.0, 1e-15);
    expectParallel(ss.axis, {0.0, 0.0, 1.0});
}

TEST(ComputeSquashStretch, impactSquashesAlongTheAcceleration) {
    const auto settings = enabledSettings(0.5, 10.0);
    // The bottom of a vertical bounce: falling slowly (the finite-difference velocity is small
    // where it flips) while the floor pushes up hard.
    const SquashStretch falling =
        computeSquashStretch({0.0, -0.2, 0.0}, {0.0, 6.0, 0.0}, 1.0, 1.0, settings);
    EXPECT_LT(falling.stretch, 1.0);
    EXPECT_NEAR(glm::dot(falling.axis, glm::dvec3(0.0, 1.0, 0.0)), 1.0, 1e-15);
    // s = 1 / (1 - net), net = k·|v|/2 - k·(|a| - 1) = 0.05 - 2.5
    EXPECT_NEAR(falling.stretch, 1.0 / (1.0 + 2.45), 1e-14);

    // Just after the bottom the velocity already points up: still squashed.
    const SquashStretch rising =
        computeSquashStretch({0.0, 0.2, 0.0}, {0.0, 6.0, 0.0}, 1.0, 1.0, settings);
    EXPECT_NEAR(rising.stretch, falling.stretch, 1e-15);

    // Exactly at the bottom the velocity is zero.
    const SquashStretch bottom = computeSquashStretch({}, {0.0, 6.0, 0.0}, 1.0, 1.0, settings);
    EXPECT_NEAR(bottom.stretch, 1.0 / 3.5, 1e-14);
    EXPECT_NEAR(glm::dot(bottom.axis, glm::dvec3(0.0, 1.0, 0.0)), 1.0, 1e-15);

    // A ball bouncing along a V-shaped path: at the corner the velocity is the mean of in and
    // out (horizontal) and the spike is vertical.
    const SquashStretch corner =
        computeSquashStretch({1.0, 0.0, 0.0}, {0.0, 30.0, 0.0}, 1.0, 1.0, settings);
    EXPECT_LT(corner.stretch, 1.0);
    EXPECT_NEAR(glm::dot(corner.axis, glm::dvec3(0.0, 1.0, 0.0)), 1.0, 1e-15);
}

TEST(ComputeSquashStretch, strengthOneReachesHalfAtTwiceTheReferenceAcceleration) {
    const SquashStretch ss =
        computeSquashStretch({}, {4.0, 0.0, 0.0}, 1.0, 2.0, enabledSettings(1.0, 4.0));
    EXPECT_NEAR(ss.stretch, 0.5, 1e-15);
    expectParallel(ss.axis, {1.0, 0.0, 0.0});
}

TEST(ComputeSquashStretch, isClampedToMaxStretch) {
    const auto settings = enabledSettings(0.5, 1.8);
    const SquashStretch fast = computeSquashStretch({100.0, 0.0, 0.0}, {}, 1.0, 1.0, settings);
    EXPECT_EQ(fast.stretch, 1.8);
    const SquashStretch hit = computeSquashStretch({}, {0.0, 1000.0, 0.0}, 1.0, 1.0, settings);
    EXPECT_EQ(hit.stretch, 1.0 / 1.8);
    // maxStretch = 1 allows no deformation at all.
    EXPECT_EQ(
        computeSquashStretch({100.0, 0.0, 0.0}, {}, 1.0, 1.0, enabledSettings(0.5, 1.0)).stretch,
        1.0);
}

TEST(ComputeSquashStretch, isContinuousWhereTheAxisSwitches) {
    // Speed fixed, acceleration (perpendicular) growing through the point where the impact
    // term overtakes the stretch term: s passes through 1, so the matrix is continuous.
    const auto settings = enabledSettings(0.5, 10.0);
    const glm::dvec3 v(1.0, 0.0, 0.0);
    glm::dmat3 previous = computeSquashStretch(v, {0.0, 1.0, 0.0}, 1.0, 1.0, settings).matrix();
    for (int k = 1; k <= 2000; ++k) {
        const double accel = 1.0 + k * 0.001;  // the switch is at |a| = 1.5
        const glm::dmat3 m =
            computeSquashStretch(v, {0.0, accel, 0.0}, 1.0, 1.0, settings).matrix();
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(glm::length(m[c] - previous[c]), 0.0, 1e-3) << accel;
        }
        previous = m;
    }
}

TEST(ComputeSquashStretch, randomInputsPreserveVolume) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int trial = 0; trial < 2000; ++trial) {
        const glm::dvec3 v = randomVector(rng, std::pow(10.0, 4.0 * uniform(rng) - 2.0));
        const glm::dvec3 a = randomVector(rng, std::pow(10.0, 4.0 * uniform(rng) - 2.0));
        const double maxStretch = 1.0 + 3.0 * uniform(rng);
        const auto settings = enabledSettings(2.0 * uniform(rng), maxStretch);
        const double referenceSpeed = 0.1 + 5.0 * uniform(rng);
        const double referenceAcceleration = 0.1 + 5.0 * uniform(rng);
        const SquashStretch ss =
            computeSquashStretch(v, a, referenceSpeed, referenceAcceleration, settings);
        EXPECT_NEAR(glm::length(ss.axis), 1.0, 1e-14);
        EXPECT_GE(ss.stretch, 1.0 / maxStretch);
        EXPECT_LE(ss.stretch, maxStretch);
        const glm::dmat3 m = ss.matrix();
        EXPECT_NEAR(glm::determinant(m), 1.0, 1e-12);
        EXPECT_NEAR(glm::length(m * ss.axis - ss.stretch * ss.axis), 0.0, 1e-12);
        // The axis is the velocity when stretched and the acceleration when squashed.
        if (ss.stretch > 1.0) {
            expectParallel(ss.axis, v);
        } else if (ss.stretch < 1.0) {
            expectParallel(ss.axis, a);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// WeightTrack

WeightTrack makeTrack(std::vector<WeightKey> keys, std::vector<Ease> ease = {Ease::Linear},
                      bool loop = false) {
    std::string error;
    std::optional<WeightTrack> track =
        WeightTrack::create(std::move(keys), std::move(ease), loop, &error);
    if (!track.has_value()) {
        ADD_FAILURE() << error;
        return *WeightTrack::create({{0.0, 0.0}}, {Ease::Linear}, false, nullptr);
    }
    EXPECT_TRUE(error.empty()) << error;
    return std::move(*track);
}

std::string createError(std::vector<WeightKey> keys, std::vector<Ease> ease, bool loop) {
    std::string error;
    const std::optional<WeightTrack> track =
        WeightTrack::create(std::move(keys), std::move(ease), loop, &error);
    EXPECT_FALSE(track.has_value());
    return error;
}

TEST(WeightTrack, linearBetweenKeys) {
    const WeightTrack track = makeTrack({{0.0, 0.0}, {1.0, 1.0}, {3.0, 0.5}});
    EXPECT_EQ(track.startTime(), 0.0);
    EXPECT_EQ(track.endTime(), 3.0);
    EXPECT_EQ(track.weightAt(0.0), 0.0);
    EXPECT_EQ(track.weightAt(1.0), 1.0);
    EXPECT_EQ(track.weightAt(3.0), 0.5);
    EXPECT_NEAR(track.weightAt(0.25), 0.25, 1e-15);
    EXPECT_NEAR(track.weightAt(2.0), 0.75, 1e-15);
    EXPECT_NEAR(track.weightAt(2.5), 0.625, 1e-15);
}

TEST(WeightTrack, clampsOutsideTheKeys) {
    const WeightTrack track = makeTrack({{1.0, 0.2}, {2.0, 0.8}});
    EXPECT_EQ(track.weightAt(0.0), 0.2);
    EXPECT_EQ(track.weightAt(-100.0), 0.2);
    EXPECT_EQ(track.weightAt(2.0), 0.8);
    EXPECT_EQ(track.weightAt(5.0), 0.8);
}

TEST(WeightTrack, aSingleKeyIsConstant) {
    const WeightTrack track = makeTrack({{0.5, 0.3}});
    for (double t : {-1.0, 0.0, 0.5, 1.0, 10.0}) {
        EXPECT_EQ(track.weightAt(t), 0.3) << t;
    }
    EXPECT_EQ(track.startTime(), 0.5);
    EXPECT_EQ(track.endTime(), 0.5);
}

TEST(WeightTrack, oneEaseAppliesToEverySegment) {
    const WeightTrack track = makeTrack({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}, {Ease::In});
    const double in = 1.0 - std::cos(kPi / 4.0);  // in(½)
    EXPECT_NEAR(track.weightAt(0.5), in, 1e-15);
    EXPECT_NEAR(track.weightAt(1.5), 1.0 - in, 1e-15);
}

TEST(WeightTrack, easePerSegment) {
    const WeightTrack track = makeTrack({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}, {4.0, 1.0}},
                                        {Ease::Linear, Ease::Out, Ease::InOut});
    EXPECT_NEAR(track.weightAt(0.5), 0.5, 1e-15);
    // Segment 1 falls from 1 to 0 with out: w = 1 - sin(fπ/2).
    EXPECT_NEAR(track.weightAt(1.25), 1.0 - std::sin(0.25 * kPi / 2.0), 1e-15);
    // Segment 2 rises from 0 to 1 over two seconds with inout: w = (1 - cos(fπ))/2.
    EXPECT_NEAR(track.weightAt(2.5), (1.0 - std::cos(0.25 * kPi)) / 2.0, 1e-15);
    EXPECT_NEAR(track.weightAt(3.0), 0.5, 1e-15);
    // The keys themselves are hit exactly, whatever the ease.
    EXPECT_EQ(track.weightAt(1.0), 1.0);
    EXPECT_EQ(track.weightAt(2.0), 0.0);
    EXPECT_EQ(track.weightAt(4.0), 1.0);
}

TEST(WeightTrack, isContinuousAtKeys) {
    const WeightTrack track =
        makeTrack({{0.0, 0.1}, {1.0, 0.9}, {2.0, 0.4}}, {Ease::In, Ease::Cubic});
    const double below = track.weightAt(std::nextafter(1.0, 0.0));
    const double above = track.weightAt(std::nextafter(1.0, 2.0));
    EXPECT_NEAR(below, 0.9, 1e-12);
    EXPECT_NEAR(above, 0.9, 1e-12);
}

TEST(WeightTrack, loopWrapsTime) {
    const WeightTrack track =
        makeTrack({{1.0, 0.0}, {2.0, 1.0}, {3.0, 0.0}}, {Ease::Smoothstep}, true);
    for (int k = 0; k < 40; ++k) {
        const double t = 1.0 + k * 0.05;
        const double w = track.weightAt(t);
        EXPECT_NEAR(track.weightAt(t + 2.0), w, 1e-12) << t;
        EXPECT_NEAR(track.weightAt(t + 20.0), w, 1e-12) << t;
        EXPECT_NEAR(track.weightAt(t - 2.0), w, 1e-12) << t;
        EXPECT_NEAR(track.weightAt(t - 200.0), w, 1e-12) << t;
    }
    // The end wraps to the start; with the last weight equal to the first there is no jump.
    EXPECT_EQ(track.weightAt(3.0), 0.0);
    EXPECT_NEAR(track.weightAt(2.5), 0.5, 1e-15);
    EXPECT_NEAR(track.weightAt(4.5), 0.5, 1e-12);
    EXPECT_NEAR(track.weightAt(0.5), 0.5, 1e-12);  // before the start wraps too
    EXPECT_NEAR(track.weightAt(std::nextafter(3.0, 0.0)), 0.0, 1e-12);
}

TEST(WeightTrack, withoutLoopTimeIsNotWrapped) {
    const WeightTrack track = makeTrack({{1.0, 0.0}, {2.0, 1.0}, {3.0, 0.0}}, {Ease::Linear});
    EXPECT_EQ(track.weightAt(4.5), 0.0);
    EXPECT_EQ(track.weightAt(0.5), 0.0);
}

TEST(WeightTrack, errors) {
    EXPECT_EQ(createError({}, {Ease::Linear}, false), "keyframes: expected at least one key");
    EXPECT_EQ(createError({{0.0, 0.0}, {1.0, 1.0}, {1.0, 0.0}}, {Ease::Linear}, false),
              "keyframes[2].t: times must increase");
    EXPECT_EQ(createError({{0.0, 0.0}, {1.0, 1.0}, {0.5, 0.0}}, {Ease::Linear}, false),
              "keyframes[2].t: times must increase");
    EXPECT_EQ(createError({{0.0, 0.0}, {kNaN, 1.0}}, {Ease::Linear}, false),
              "keyframes[1].t: expected a finite number");
    EXPECT_EQ(createError({{0.0, 0.0}, {1.0, kInf}}, {Ease::Linear}, false),
              "keyframes[1].w: expected a finite number");
    EXPECT_EQ(createError({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}, {}, false),
              "ease: expected 1 entry or 2 (one per segment), got 0");
    EXPECT_EQ(
        createError({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}, {Ease::In, Ease::Out, Ease::In}, false),
        "ease: expected 1 entry or 2 (one per segment), got 3");
    EXPECT_EQ(createError({{0.0, 0.0}, {1.0, 1.0}}, {Ease::In, Ease::Out}, false),
              "ease: expected 1 entry, got 2");
    EXPECT_EQ(createError({{0.0, 0.0}}, {Ease::Linear}, true), "loop needs at least two keys");
    EXPECT_EQ(createError({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.5}}, {Ease::Linear}, true),
              "loop needs the last weight to equal the first");
}

TEST(WeightTrack, aNullErrorPointerIsAllowed) {
    EXPECT_FALSE(WeightTrack::create({}, {Ease::Linear}, false, nullptr).has_value());
    EXPECT_TRUE(WeightTrack::create({{0.0, 1.0}}, {Ease::Linear}, false, nullptr).has_value());
}

TEST(WeightTrack, loopAcceptsRoundingInTheRepeatedWeight) {
    std::string error;
    EXPECT_TRUE(WeightTrack::create({{0.0, 0.3}, {1.0, 0.7}, {2.0, 0.3 + 1e-12}}, {Ease::Linear},
                                    true, &error)
                    .has_value())
        << error;
}

}  // namespace
}  // namespace morph
