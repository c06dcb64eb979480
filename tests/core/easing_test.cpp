#include "core/easing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace morph {
namespace {

constexpr double kPi = std::numbers::pi;

const std::vector<Ease> kAllEases = {Ease::Linear, Ease::In,         Ease::Out,
                                     Ease::InOut,  Ease::Smoothstep, Ease::Cubic};

// The closed forms again, written out independently of the implementation.
double expectedEase(Ease ease, double u) {
    switch (ease) {
        case Ease::Linear:
            return u;
        case Ease::In:
            return 1.0 - std::cos(u * kPi / 2.0);
        case Ease::Out:
            return std::sin(u * kPi / 2.0);
        case Ease::InOut:
            return 0.5 * (1.0 - std::cos(u * kPi));
        case Ease::Smoothstep:
            return 3.0 * u * u - 2.0 * u * u * u;
        case Ease::Cubic:
            return u < 0.5 ? 4.0 * u * u * u : 1.0 - std::pow(-2.0 * u + 2.0, 3.0) / 2.0;
    }
    return 0.0;
}

// ---------------------------------------------------------------------------------------------
// Names

TEST(EaseNames, roundTrip) {
    for (Ease ease : kAllEases) {
        const std::optional<Ease> parsed = parseEase(toString(ease));
        ASSERT_TRUE(parsed.has_value()) << toString(ease);
        EXPECT_EQ(*parsed, ease);
    }
}

TEST(EaseNames, spelledAsInTheSceneFile) {
    EXPECT_STREQ(toString(Ease::Linear), "linear");
    EXPECT_STREQ(toString(Ease::In), "in");
    EXPECT_STREQ(toString(Ease::Out), "out");
    EXPECT_STREQ(toString(Ease::InOut), "inout");
    EXPECT_STREQ(toString(Ease::Smoothstep), "smoothstep");
    EXPECT_STREQ(toString(Ease::Cubic), "cubic");
}

TEST(EaseNames, unknownNamesAreRejected) {
    EXPECT_FALSE(parseEase("").has_value());
    EXPECT_FALSE(parseEase("Linear").has_value());  // case matters, as in the file format
    EXPECT_FALSE(parseEase("ease-in").has_value());
    EXPECT_FALSE(parseEase("in ").has_value());
    EXPECT_FALSE(parseEase("in-out").has_value());
}

// ---------------------------------------------------------------------------------------------
// E(u)

TEST(ApplyEase, endpointsAreExact) {
    for (Ease ease : kAllEases) {
        EXPECT_EQ(applyEase(ease, 0.0), 0.0) << toString(ease);
        EXPECT_EQ(applyEase(ease, 1.0), 1.0) << toString(ease);
    }
}

TEST(ApplyEase, clampsOutsideTheUnitInterval) {
    for (Ease ease : kAllEases) {
        EXPECT_EQ(applyEase(ease, -0.5), 0.0) << toString(ease);
        EXPECT_EQ(applyEase(ease, -1e300), 0.0) << toString(ease);
        EXPECT_EQ(applyEase(ease, 1.5), 1.0) << toString(ease);
        EXPECT_EQ(applyEase(ease, 1e300), 1.0) << toString(ease);
    }
}

TEST(ApplyEase, knownValues) {
    EXPECT_NEAR(applyEase(Ease::Linear, 0.3), 0.3, 1e-15);
    // in(½) = 1 - cos(π/4) = 1 - √2/2
    EXPECT_NEAR(applyEase(Ease::In, 0.5), 1.0 - std::sqrt(2.0) / 2.0, 1e-15);
    // out(½) = sin(π/4) = √2/2
    EXPECT_NEAR(applyEase(Ease::Out, 0.5), std::sqrt(2.0) / 2.0, 1e-15);
    // inout(½) = (1 - cos(π/2)) / 2 = ½; inout(⅓) = (1 - cos(π/3)) / 2 = ¼
    EXPECT_NEAR(applyEase(Ease::InOut, 0.5), 0.5, 1e-15);
    EXPECT_NEAR(applyEase(Ease::InOut, 1.0 / 3.0), 0.25, 1e-15);
    // smoothstep(¼) = 3/16 - 2/64 = 5/32
    EXPECT_NEAR(applyEase(Ease::Smoothstep, 0.25), 5.0 / 32.0, 1e-15);
    EXPECT_NEAR(applyEase(Ease::Smoothstep, 0.5), 0.5, 1e-15);
    // cubic(¼) = 4/64 = 1/16; cubic(¾) = 1 - (½)³/2 = 15/16; cubic(½) = ½ from both sides
    EXPECT_NEAR(applyEase(Ease::Cubic, 0.25), 1.0 / 16.0, 1e-15);
    EXPECT_NEAR(applyEase(Ease::Cubic, 0.75), 15.0 / 16.0, 1e-15);
    EXPECT_NEAR(applyEase(Ease::Cubic, 0.5), 0.5, 1e-15);
    EXPECT_NEAR(applyEase(Ease::Cubic, std::nextafter(0.5, 0.0)), 0.5, 1e-15);
}

TEST(ApplyEase, matchesTheClosedFormsEverywhere) {
    for (Ease ease : kAllEases) {
        for (int i = 0; i <= 1000; ++i) {
            const double u = i / 1000.0;
            EXPECT_NEAR(applyEase(ease, u), expectedEase(ease, u), 1e-14)
                << toString(ease) << " u=" << u;
        }
    }
}

TEST(ApplyEase, staysInTheUnitIntervalAndNeverDecreases) {
    for (Ease ease : kAllEases) {
        double previous = 0.0;
        for (int i = 0; i <= 1000; ++i) {
            const double e = applyEase(ease, i / 1000.0);
            EXPECT_GE(e, 0.0) << toString(ease);
            EXPECT_LE(e, 1.0) << toString(ease);
            EXPECT_GE(e, previous) << toString(ease) << " i=" << i;
            previous = e;
        }
    }
}

TEST(ApplyEase, inAndOutAreMirrorImages) {
    // in(u) = 1 - out(1 - u): 1 - cos(uπ/2) = 1 - sin((1-u)π/2)
    for (int i = 0; i <= 100; ++i) {
        const double u = i / 100.0;
        EXPECT_NEAR(applyEase(Ease::In, u), 1.0 - applyEase(Ease::Out, 1.0 - u), 1e-15);
    }
}

TEST(ApplyEase, symmetricEasesArePointSymmetricAboutTheMiddle) {
    for (Ease ease : {Ease::Linear, Ease::InOut, Ease::Smoothstep, Ease::Cubic}) {
        for (int i = 0; i <= 100; ++i) {
            const double u = i / 100.0;
            EXPECT_NEAR(applyEase(ease, u), 1.0 - applyEase(ease, 1.0 - u), 1e-15)
                << toString(ease) << " u=" << u;
        }
    }
}

TEST(ApplyEase, inSpeedsUpAndOutSlowsDown) {
    // The lecture's "increasing" and "decreasing" spacing: in lies below the diagonal, out above.
    for (int i = 1; i < 100; ++i) {
        const double u = i / 100.0;
        EXPECT_LT(applyEase(Ease::In, u), u);
        EXPECT_GT(applyEase(Ease::Out, u), u);
    }
}

// ---------------------------------------------------------------------------------------------
// dE/du

TEST(EaseDerivative, knownValues) {
    EXPECT_EQ(easeDerivative(Ease::Linear, 0.7), 1.0);
    EXPECT_NEAR(easeDerivative(Ease::In, 0.0), 0.0, 1e-15);
    EXPECT_NEAR(easeDerivative(Ease::In, 1.0), kPi / 2.0, 1e-15);
    EXPECT_NEAR(easeDerivative(Ease::Out, 0.0), kPi / 2.0, 1e-15);
    EXPECT_NEAR(easeDerivative(Ease::Out, 1.0), 0.0, 1e-15);
    EXPECT_NEAR(easeDerivative(Ease::InOut, 0.5), kPi / 2.0, 1e-15);
    EXPECT_NEAR(easeDerivative(Ease::Smoothstep, 0.5), 1.5, 1e-15);
    EXPECT_NEAR(easeDerivative(Ease::Cubic, 0.5), 3.0, 1e-15);
    // Eases that start and end at rest.
    for (Ease ease : {Ease::InOut, Ease::Smoothstep, Ease::Cubic}) {
        EXPECT_NEAR(easeDerivative(ease, 0.0), 0.0, 1e-15) << toString(ease);
        EXPECT_NEAR(easeDerivative(ease, 1.0), 0.0, 1e-15) << toString(ease);
    }
}

TEST(EaseDerivative, isNonNegativeOnTheUnitInterval) {
    for (Ease ease : kAllEases) {
        for (int i = 0; i <= 1000; ++i) {
            EXPECT_GE(easeDerivative(ease, i / 1000.0), 0.0) << toString(ease) << " i=" << i;
        }
    }
}

TEST(EaseDerivative, matchesACentralFiniteDifference) {
    const double h = 1e-6;
    for (Ease ease : kAllEases) {
        for (int i = 1; i < 200; ++i) {
            const double u = i / 200.0;
            if (ease == Ease::Cubic && u == 0.5) {
                continue;  // the two cubic pieces meet here; covered by the one-sided check
            }
            const double numeric = (applyEase(ease, u + h) - applyEase(ease, u - h)) / (2.0 * h);
            EXPECT_NEAR(easeDerivative(ease, u), numeric, 1e-7) << toString(ease) << " u=" << u;
        }
    }
}

TEST(EaseDerivative, isOneSidedAtTheEnds) {
    const double h = 1e-7;
    for (Ease ease : kAllEases) {
        const double atStart = (applyEase(ease, h) - applyEase(ease, 0.0)) / h;
        const double atEnd = (applyEase(ease, 1.0) - applyEase(ease, 1.0 - h)) / h;
        EXPECT_NEAR(easeDerivative(ease, 0.0), atStart, 1e-6) << toString(ease);
        EXPECT_NEAR(easeDerivative(ease, 1.0), atEnd, 1e-6) << toString(ease);
        // Outside [0, 1] u is clamped, so the derivative is the end value.
        EXPECT_EQ(easeDerivative(ease, -1.0), easeDerivative(ease, 0.0)) << toString(ease);
        EXPECT_EQ(easeDerivative(ease, 2.0), easeDerivative(ease, 1.0)) << toString(ease);
    }
}

TEST(EaseDerivative, cubicIsC1WhereItsPiecesMeet) {
    const double below = easeDerivative(Ease::Cubic, std::nextafter(0.5, 0.0));
    const double above = easeDerivative(Ease::Cubic, 0.5);
    EXPECT_NEAR(below, 3.0, 1e-12);
    EXPECT_NEAR(above, 3.0, 1e-12);
}

TEST(EaseSecondDerivative, matchesACentralDifferenceOfTheDerivative) {
    const double h = 1e-6;
    for (Ease ease : kAllEases) {
        for (int i = 1; i < 200; ++i) {
            const double u = i / 200.0;
            if (ease == Ease::Cubic && u == 0.5) {
                continue;  // E'' jumps where the two cubic pieces meet
            }
            const double numeric =
                (easeDerivative(ease, u + h) - easeDerivative(ease, u - h)) / (2.0 * h);
            EXPECT_NEAR(easeSecondDerivative(ease, u), numeric, 1e-6)
                << toString(ease) << " u=" << u;
        }
    }
    EXPECT_NEAR(easeSecondDerivative(Ease::In, 0.0), kPi * kPi / 4.0, 1e-15);
    EXPECT_NEAR(easeSecondDerivative(Ease::Out, 1.0), -kPi * kPi / 4.0, 1e-15);
    EXPECT_EQ(easeSecondDerivative(Ease::Linear, 0.3), 0.0);
}

// ---------------------------------------------------------------------------------------------
// The lecture's in-between frame times

// The lecture's formulas, with Δt the whole interval t2 - t1 (slides "Acceleration", "Negative
// Acceleration" and the speed-up/slow-down one).
double lectureFrameTime(Ease ease, double t1, double t2, uint32_t n, uint32_t i) {
    const double dt = t2 - t1;
    const double di = static_cast<double>(i);
    const double dn = static_cast<double>(n);
    switch (ease) {
        case Ease::Linear:
            return t1 + di * dt / (dn + 1.0);  // "Constant Motion": t = t1 + jΔt, Δt = ∆/(n+1)
        case Ease::In:
            return t1 + dt * (1.0 - std::cos(di * kPi / (2.0 * (dn + 1.0))));
        case Ease::Out:
            return t1 + dt * std::sin(di * kPi / (2.0 * (dn + 1.0)));
        case Ease::InOut:
            return t1 + dt * (1.0 - std::cos(di * kPi / (dn + 1.0))) / 2.0;
        case Ease::Smoothstep:
        case Ease::Cubic:
            return t1 + dt * expectedEase(ease, di / (dn + 1.0));  // not in the lecture
    }
    return 0.0;
}

TEST(InbetweenFrameTimes, matchTheLectureForEveryEase) {
    const double t1 = 0.75;
    const double t2 = 2.25;
    for (Ease ease : kAllEases) {
        for (uint32_t n : {1u, 5u, 30u}) {
            const std::vector<double> times = inbetweenFrameTimes(t1, t2, n, ease);
            ASSERT_EQ(times.size(), n) << toString(ease);
            for (uint32_t i = 1; i <= n; ++i) {
                EXPECT_NEAR(times[i - 1], lectureFrameTime(ease, t1, t2, n, i), 1e-13)
                    << toString(ease) << " n=" << n << " i=" << i;
            }
        }
    }
}

TEST(InbetweenFrameTimes, oneFrameOfInIsAtOneMinusCosQuarterPi) {
    // n = 1, i = 1: t = t1 + Δt(1 - cos(π/4)).
    const std::vector<double> times = inbetweenFrameTimes(0.0, 2.0, 1, Ease::In);
    ASSERT_EQ(times.size(), 1u);
    EXPECT_NEAR(times[0], 2.0 * (1.0 - std::sqrt(0.5)), 1e-15);
}

TEST(InbetweenFrameTimes, linearHasConstantSpacing) {
    for (uint32_t n : {1u, 5u, 30u}) {
        const double t1 = 1.0;
        const double t2 = 4.0;
        const double spacing = (t2 - t1) / (n + 1);
        const std::vector<double> times = inbetweenFrameTimes(t1, t2, n, Ease::Linear);
        ASSERT_EQ(times.size(), n);
        EXPECT_NEAR(times.front() - t1, spacing, 1e-14);
        EXPECT_NEAR(t2 - times.back(), spacing, 1e-14);
        for (size_t i = 1; i < times.size(); ++i) {
            EXPECT_NEAR(times[i] - times[i - 1], spacing, 1e-14) << "n=" << n << " i=" << i;
        }
    }
}

TEST(InbetweenFrameTimes, spacingGrowsForInAndShrinksForOut) {
    const uint32_t n = 30;
    const std::vector<double> in = inbetweenFrameTimes(0.0, 1.0, n, Ease::In);
    const std::vector<double> out = inbetweenFrameTimes(0.0, 1.0, n, Ease::Out);
    for (size_t i = 2; i < n; ++i) {
        EXPECT_GT(in[i] - in[i - 1], in[i - 1] - in[i - 2]) << i;
        EXPECT_LT(out[i] - out[i - 1], out[i - 1] - out[i - 2]) << i;
    }
}

TEST(InbetweenFrameTimes, lieStrictlyBetweenTheKeysAndIncrease) {
    for (Ease ease : kAllEases) {
        const std::vector<double> times = inbetweenFrameTimes(-1.0, 3.0, 30, ease);
        double previous = -1.0;
        for (double t : times) {
            EXPECT_GT(t, previous) << toString(ease);
            EXPECT_LT(t, 3.0) << toString(ease);
            previous = t;
        }
    }
}

TEST(InbetweenFrameTimes, noFramesGiveAnEmptyList) {
    for (Ease ease : kAllEases) {
        EXPECT_TRUE(inbetweenFrameTimes(0.0, 1.0, 0, ease).empty()) << toString(ease);
    }
}

}  // namespace
}  // namespace morph
