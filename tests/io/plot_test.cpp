#include "io/plot.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace morph::io {
namespace {

// A tick is round when it is an integer multiple of a step 1, 2 or 5 × 10^k.
bool isMultipleOfRoundStep(double value, double step) {
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    const bool roundStep = std::abs(mantissa - 1.0) < 1e-9 || std::abs(mantissa - 2.0) < 1e-9 ||
                           std::abs(mantissa - 5.0) < 1e-9;
    const double k = value / step;
    return roundStep && std::abs(k - std::round(k)) < 1e-9;
}

TEST(AxisTicks, linearTicksAreMultiplesOfOneTwoOrFiveTimesAPowerOfTen) {
    // The ranges the issue saw as 63.6 and -9.77, and others of every scale and sign.
    const std::vector<std::pair<double, double>> ranges = {
        {-9.77, 63.6},      {0.0, 1.2},      {0.96, 1.04}, {-0.003, 0.017},
        {12345.0, 98765.0}, {-250.0, -20.0}, {1e-9, 7e-9}};
    for (const auto& [lo, hi] : ranges) {
        const std::vector<double> ticks = axisTicks(lo, hi, false);
        ASSERT_GE(ticks.size(), 4u) << lo << ".." << hi;
        ASSERT_LE(ticks.size(), 11u) << lo << ".." << hi;
        const double step = ticks[1] - ticks[0];
        for (size_t i = 0; i < ticks.size(); ++i) {
            EXPECT_GE(ticks[i], lo - 1e-9 * step);
            EXPECT_LE(ticks[i], hi + 1e-9 * step);
            EXPECT_TRUE(isMultipleOfRoundStep(ticks[i], step)) << ticks[i] << " step " << step;
            if (i > 0) {
                EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-9 * step);
            }
        }
    }
    const std::vector<double> issue = axisTicks(-9.77, 63.6, false);
    EXPECT_EQ(issue, (std::vector<double>{0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0}));
}

TEST(AxisTicks, logTicksArePowersOfTenOrOneTwoFive) {
    EXPECT_EQ(axisTicks(0.03, 250.0, true), (std::vector<double>{0.1, 1.0, 10.0, 100.0}));
    const std::vector<double> narrow = axisTicks(0.15, 6.0, true);
    // Only one power of ten inside: 0.2, 0.5, 1, 2 and 5.
    ASSERT_EQ(narrow.size(), 5u);
    EXPECT_DOUBLE_EQ(narrow[0], 0.2);
    EXPECT_DOUBLE_EQ(narrow[4], 5.0);
    const std::vector<double> oneTwoFive = axisTicks(1.5, 6.0, true);
    ASSERT_EQ(oneTwoFive.size(), 2u);
    EXPECT_DOUBLE_EQ(oneTwoFive[0], 2.0);
    EXPECT_DOUBLE_EQ(oneTwoFive[1], 5.0);
    // No 1, 2 or 5 inside: the linear ticks, still round.
    const std::vector<double> tight = axisTicks(1.1, 1.3, true);
    ASSERT_GE(tight.size(), 2u);
    for (double tick : tight) {
        EXPECT_TRUE(isMultipleOfRoundStep(tick, tight[1] - tight[0])) << tick;
    }
}

TEST(PlotPanels, drawsAnImageOfTheRequestedSize) {
    const std::vector<double> xs = {0.0, 0.5, 1.0};
    const PlotPanel panels[] = {{"a", {{"s", {1.0, 3.0, 2.0}, 255, 0, 0}}},
                                {"b", {{"t", {0.01, 1.0, 100.0}, 0, 0, 255}}, false, true}};
    const Image image = plotPanels(xs, "x", panels, 400, 120);
    EXPECT_EQ(image.width, 400u);
    EXPECT_EQ(image.height, 240u);
}

}  // namespace
}  // namespace morph::io
