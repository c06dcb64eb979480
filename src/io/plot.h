// Line charts as PNG-ready images, drawn with the project's own rasterizer and stb_easy_font
// labels: enough to see an easing curve or a constant speed at a glance, no plotting library.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.h"

namespace morph::io {

struct PlotSeries {
    std::string label;
    std::vector<double> values;  // one per x
    uint8_t red = 0, green = 0, blue = 0;
};

// One chart with a shared x axis; panels are stacked top to bottom.
struct PlotPanel {
    std::string title;
    std::vector<PlotSeries> series;
    // Start the y axis at zero (for magnitudes such as speed), so that a nearly constant value
    // reads as a flat line instead of being stretched to fill the panel.
    bool includeZero = false;
    // A log10 y axis (for times that span decades); values <= 0 are skipped.
    bool logY = false;
};

// Tick values for an axis over [lo, hi] (in data units; for a log axis, lo and hi are the
// values, not their logs). Linear: every multiple of a step of 1, 2 or 5 × 10^k inside the range,
// the step chosen for 4 to 10 intervals. Log: the powers of ten inside the range where there are
// at least two, else the values 1, 2 and 5 × 10^k inside it where there are at least two, else
// the linear ticks.
std::vector<double> axisTicks(double lo, double hi, bool log);

// Draws every panel over xs (ascending) into one image of width x (panelHeight · panels).
// Both axes carry ticks at round values (axisTicks); non-finite values are skipped. With logX the x
// axis is log10 (xs must then be positive).
Image plotPanels(std::span<const double> xs, std::string_view xLabel,
                 std::span<const PlotPanel> panels, uint32_t width, uint32_t panelHeight,
                 bool logX = false);

}  // namespace morph::io
