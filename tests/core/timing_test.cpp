#include "core/timing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace morph {
namespace {

// ---------------------------------------------------------------------------------------------
// intervalFraction: i = floor(t / T), t_c = t - T * i, f = t_c / T

TEST(IntervalFraction, matchesTheLectureInsideAnInterval) {
    // t = 0.3, T = 0.25: i = 1, t_c = 0.05, f = 0.2
    const IntervalFraction r = intervalFraction(0.3, 0.25);
    EXPECT_EQ(r.interval, 1);
    EXPECT_NEAR(r.fraction, 0.2, 1e-12);
}

TEST(IntervalFraction, firstInterval) {
    const IntervalFraction r = intervalFraction(0.1, 0.25);
    EXPECT_EQ(r.interval, 0);
    EXPECT_NEAR(r.fraction, 0.4, 1e-12);

    const IntervalFraction zero = intervalFraction(0.0, 0.25);
    EXPECT_EQ(zero.interval, 0);
    EXPECT_EQ(zero.fraction, 0.0);
}

TEST(IntervalFraction, exactBoundaryStartsTheNextInterval) {
    // t = 1.0, T = 0.25: i = 4, t_c = 0, f = 0
    const IntervalFraction r = intervalFraction(1.0, 0.25);
    EXPECT_EQ(r.interval, 4);
    EXPECT_EQ(r.fraction, 0.0);
}

TEST(IntervalFraction, manyIntervalsLater) {
    // t = 10.75, T = 0.5: i = 21, t_c = 0.25, f = 0.5 (all exact in binary)
    const IntervalFraction r = intervalFraction(10.75, 0.5);
    EXPECT_EQ(r.interval, 21);
    EXPECT_EQ(r.fraction, 0.5);
}

TEST(IntervalFraction, negativeTimeWrapsIntoUnitRange) {
    // t = -0.1, T = 1: floor gives i = -1 (truncation would give 0), t_c = 0.9, f = 0.9
    const IntervalFraction r = intervalFraction(-0.1, 1.0);
    EXPECT_EQ(r.interval, -1);
    EXPECT_NEAR(r.fraction, 0.9, 1e-12);

    // t = -0.3, T = 0.25: i = -2, t_c = 0.2, f = 0.8
    const IntervalFraction s = intervalFraction(-0.3, 0.25);
    EXPECT_EQ(s.interval, -2);
    EXPECT_NEAR(s.fraction, 0.8, 1e-12);

    // A whole negative number of intervals lands on a boundary.
    const IntervalFraction b = intervalFraction(-0.5, 0.25);
    EXPECT_EQ(b.interval, -2);
    EXPECT_EQ(b.fraction, 0.0);
}

TEST(IntervalFraction, fractionIsAlwaysBelowOne) {
    // -1e-20 / 1 floors to -1, and -1e-20 + 1 rounds to exactly 1.0: f must still stay below 1.
    const IntervalFraction tiny = intervalFraction(-1e-20, 1.0);
    EXPECT_EQ(tiny.interval, -1);
    EXPECT_LT(tiny.fraction, 1.0);
    EXPECT_GE(tiny.fraction, 0.0);

    const double intervals[] = {0.25, 1.0 / 3.0, 0.1, 1.0, 7.0};
    for (double T : intervals) {
        for (int step = -200; step <= 200; ++step) {
            const double t = step * 0.0371;
            const IntervalFraction r = intervalFraction(t, T);
            SCOPED_TRACE(testing::Message() << "t = " << t << ", T = " << T);
            EXPECT_GE(r.fraction, 0.0);
            EXPECT_LT(r.fraction, 1.0);
            // The decomposition reassembles the time: t = T * (i + f).
            EXPECT_NEAR(T * (static_cast<double>(r.interval) + r.fraction), t, 1e-9);
        }
    }
}

TEST(LoopFraction, isTimeModPeriodOverPeriod) {
    EXPECT_EQ(loopFraction(0.0, 2.0), 0.0);
    EXPECT_EQ(loopFraction(5.0, 2.0), 0.5);  // 5 mod 2 = 1
    EXPECT_NEAR(loopFraction(2.7, 1.0), 0.7, 1e-12);
    EXPECT_EQ(loopFraction(4.0, 2.0), 0.0);
    EXPECT_NEAR(loopFraction(-0.5, 2.0), 0.75, 1e-12);
    EXPECT_EQ(loopFraction(0.3, 0.25), intervalFraction(0.3, 0.25).fraction);
}

// ---------------------------------------------------------------------------------------------
// pingPong

TEST(PingPong, goesZeroOneZero) {
    EXPECT_EQ(pingPong(0.0), 0.0);
    EXPECT_EQ(pingPong(0.25), 0.5);
    EXPECT_EQ(pingPong(0.5), 1.0);
    EXPECT_EQ(pingPong(0.75), 0.5);
    EXPECT_EQ(pingPong(1.0), 0.0);  // the loop closes without a jump
}

TEST(PingPong, isSymmetricAroundHalf) {
    for (int step = 0; step <= 50; ++step) {
        const double u = step / 100.0;
        EXPECT_NEAR(pingPong(u), pingPong(1.0 - u), 1e-12) << "u = " << u;
        EXPECT_NEAR(pingPong(u), 2.0 * u, 1e-12) << "u = " << u;  // rising half
    }
}

// ---------------------------------------------------------------------------------------------
// sequenceWeights: interval i = floor(u K), f = u K - i, w_i = f, w_{i-1} = 1 - f, others 0

void expectWeights(const std::vector<float>& actual, const std::vector<float>& expected) {
    ASSERT_EQ(actual.size(), expected.size());
    for (size_t k = 0; k < expected.size(); ++k) {
        EXPECT_NEAR(actual[k], expected[k], 1e-6f) << "weight " << k;
    }
}

TEST(SequenceWeights, oneTargetIsTheFraction) {
    expectWeights(sequenceWeights(0.0, 1), {0.0f});
    expectWeights(sequenceWeights(0.3, 1), {0.3f});
    expectWeights(sequenceWeights(0.5, 1), {0.5f});
    expectWeights(sequenceWeights(1.0, 1), {1.0f});
}

TEST(SequenceWeights, threeTargets) {
    // u = 0: interval 0, f = 0 -> the neutral mesh
    expectWeights(sequenceWeights(0.0, 3), {0.0f, 0.0f, 0.0f});
    // u = 1/6: u K = 0.5, interval 0, f = 0.5 -> half-way from neutral to target 0
    expectWeights(sequenceWeights(1.0 / 6.0, 3), {0.5f, 0.0f, 0.0f});
    // u = 1/3: u K = 1, interval 1, f = 0 -> w_0 = 1, exactly target 0
    expectWeights(sequenceWeights(1.0 / 3.0, 3), {1.0f, 0.0f, 0.0f});
    // u = 0.5: u K = 1.5, interval 1, f = 0.5 -> half target 0, half target 1
    expectWeights(sequenceWeights(0.5, 3), {0.5f, 0.5f, 0.0f});
    // u = 0.75: u K = 2.25, interval 2, f = 0.25
    expectWeights(sequenceWeights(0.75, 3), {0.0f, 0.75f, 0.25f});
    // u = 1: the last interval with f = 1 -> exactly the last target
    expectWeights(sequenceWeights(1.0, 3), {0.0f, 0.0f, 1.0f});
}

TEST(SequenceWeights, zeroTargetsIsEmpty) {
    EXPECT_TRUE(sequenceWeights(0.0, 0).empty());
    EXPECT_TRUE(sequenceWeights(0.5, 0).empty());
    EXPECT_TRUE(sequenceWeights(1.0, 0).empty());
}

TEST(SequenceWeights, isContinuousAndAtMostTwoNonzero) {
    const uint32_t K = 4;
    std::vector<float> previous = sequenceWeights(0.0, K);
    for (int step = 1; step <= 1000; ++step) {
        const double u = step / 1000.0;
        const std::vector<float> w = sequenceWeights(u, K);
        ASSERT_EQ(w.size(), K);
        int nonzero = 0;
        float sum = 0.0f;
        for (uint32_t k = 0; k < K; ++k) {
            EXPECT_GE(w[k], 0.0f);
            EXPECT_LE(w[k], 1.0f);
            EXPECT_NEAR(w[k], previous[k], 0.0041f) << "u = " << u << ", k = " << k;
            nonzero += w[k] != 0.0f ? 1 : 0;
            sum += w[k];
        }
        EXPECT_LE(nonzero, 2) << "u = " << u;
        if (u >= 1.0 / K) {
            EXPECT_NEAR(sum, 1.0f, 1e-6f) << "u = " << u;  // a convex blend of two targets
        }
        previous = w;
    }
}

// ---------------------------------------------------------------------------------------------
// frameTime: t_j = j * T / frameCount

TEST(FrameTime, spreadsFramesOverOnePeriod) {
    EXPECT_EQ(frameTime(0, 4, 2.0), 0.0);
    EXPECT_EQ(frameTime(1, 4, 2.0), 0.5);
    EXPECT_EQ(frameTime(3, 4, 2.0), 1.5);
    EXPECT_EQ(frameTime(4, 4, 2.0), 2.0);  // the first frame of the next loop
    EXPECT_NEAR(frameTime(1, 3, 1.0), 1.0 / 3.0, 1e-15);
    EXPECT_EQ(frameTime(0, 1, 5.0), 0.0);
}

TEST(FrameTime, lastFrameStopsShortOfTheLoopStart) {
    const uint32_t frames = 60;
    const double period = 2.5;
    EXPECT_LT(loopFraction(frameTime(frames - 1, frames, period), period), 1.0);
    EXPECT_NEAR(loopFraction(frameTime(frames - 1, frames, period), period), 59.0 / 60.0, 1e-12);
    EXPECT_NEAR(loopFraction(frameTime(frames, frames, period), period), 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// sequenceFrameTime: loops leave out frame N, open sequences include both ends

TEST(SequenceFrameTime, loopAndOpenSequencesSpaceFramesDifferently) {
    EXPECT_EQ(sequenceFrameTime(0, 4, 1.0, 2.0, true), 1.0);
    EXPECT_EQ(sequenceFrameTime(3, 4, 1.0, 2.0, true), 2.5);   // 1 + 3 * 2 / 4
    EXPECT_EQ(sequenceFrameTime(3, 4, 1.0, 2.0, false), 3.0);  // the last frame is the end
    EXPECT_EQ(sequenceFrameTime(1, 3, 0.0, 2.0, false), 1.0);
    EXPECT_EQ(sequenceFrameTime(5, 1, 0.5, 2.0, false), 0.5);  // one frame: the start
    EXPECT_EQ(sequenceFrameTime(2, 4, 0.5, 0.0, true), 0.5);   // no duration: the start
}

// ---------------------------------------------------------------------------------------------
// wrapLoopTime: the one loop rule of every track

TEST(WrapLoopTime, wrapsIntoTheHalfOpenPeriod) {
    EXPECT_EQ(wrapLoopTime(1.5, 1.0, 2.0), 1.5);
    EXPECT_EQ(wrapLoopTime(3.0, 1.0, 2.0), 1.0);  // the end is the start again
    EXPECT_EQ(wrapLoopTime(3.5, 1.0, 2.0), 1.5);
    EXPECT_EQ(wrapLoopTime(0.5, 1.0, 2.0), 2.5);  // before the start wraps from the end
    EXPECT_NEAR(wrapLoopTime(-100.25, 0.0, 2.0), 1.75, 1e-12);
    // Just below a multiple of the period, fmod plus the start may round onto the end.
    const double justBelow = std::nextafter(1.0 + 2.0 * 3, 0.0);
    const double wrapped = wrapLoopTime(justBelow, 1.0, 2.0);
    EXPECT_GE(wrapped, 1.0);
    EXPECT_LT(wrapped, 3.0);
}

TEST(WrapLoopTime, nonFiniteTimesAndEmptyPeriodsMapToTheStart) {
    EXPECT_EQ(wrapLoopTime(std::numeric_limits<double>::infinity(), 1.0, 2.0), 1.0);
    EXPECT_EQ(wrapLoopTime(-std::numeric_limits<double>::infinity(), 1.0, 2.0), 1.0);
    EXPECT_EQ(wrapLoopTime(std::nan(""), 1.0, 2.0), 1.0);
    EXPECT_EQ(wrapLoopTime(5.0, 1.0, 0.0), 1.0);
    EXPECT_EQ(wrapLoopTime(5.0, 1.0, std::numeric_limits<double>::infinity()), 1.0);
}

}  // namespace
}  // namespace morph
