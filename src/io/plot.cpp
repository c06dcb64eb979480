#include "io/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

// stb_easy_font is header-only with static functions (Debian's libstb does not export it).
#include <stb_easy_font.h>

namespace morph::io {

namespace {

struct Rgb {
    uint8_t r, g, b;
};

constexpr Rgb kBackground{250, 250, 248};
constexpr Rgb kAxis{60, 60, 60};
constexpr Rgb kGrid{225, 225, 222};
constexpr int kMarginLeft = 96;
constexpr int kMarginRight = 16;
constexpr int kMarginTop = 30;
constexpr int kMarginBottom = 34;
constexpr int kTextScale = 2;  // stb_easy_font glyphs are ~7 px tall; 2x reads well

class Canvas {
public:
    Canvas(uint32_t width, uint32_t height) {
        mImage.width = width;
        mImage.height = height;
        mImage.rgba.resize(size_t{width} * height * 4);
        fillRect(0, 0, static_cast<int>(width), static_cast<int>(height), kBackground);
    }

    void blend(int x, int y, Rgb c, double alpha) {
        if (x < 0 || y < 0 || x >= static_cast<int>(mImage.width) ||
            y >= static_cast<int>(mImage.height) || alpha <= 0.0) {
            return;
        }
        uint8_t* p = &mImage.rgba[(size_t(y) * mImage.width + size_t(x)) * 4];
        const double a = std::min(alpha, 1.0);
        p[0] = static_cast<uint8_t>(std::lround(p[0] * (1.0 - a) + c.r * a));
        p[1] = static_cast<uint8_t>(std::lround(p[1] * (1.0 - a) + c.g * a));
        p[2] = static_cast<uint8_t>(std::lround(p[2] * (1.0 - a) + c.b * a));
        p[3] = 255;
    }

    void fillRect(int x0, int y0, int x1, int y1, Rgb c) {
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                blend(x, y, c, 1.0);
            }
        }
    }

    // A line about 2 px wide: distance-to-segment coverage, so slopes look smooth.
    void line(double x0, double y0, double x1, double y1, Rgb c, double width = 2.0) {
        const int minX = static_cast<int>(std::floor(std::min(x0, x1) - width));
        const int maxX = static_cast<int>(std::ceil(std::max(x0, x1) + width));
        const int minY = static_cast<int>(std::floor(std::min(y0, y1) - width));
        const int maxY = static_cast<int>(std::ceil(std::max(y0, y1) + width));
        const double dx = x1 - x0;
        const double dy = y1 - y0;
        const double lengthSquared = dx * dx + dy * dy;
        for (int y = minY; y <= maxY; ++y) {
            for (int x = minX; x <= maxX; ++x) {
                const double px = x + 0.5 - x0;
                const double py = y + 0.5 - y0;
                const double t = lengthSquared > 0.0
                                     ? std::clamp((px * dx + py * dy) / lengthSquared, 0.0, 1.0)
                                     : 0.0;
                const double distance = std::hypot(px - t * dx, py - t * dy);
                blend(x, y, c, 0.5 * width + 0.5 - distance);
            }
        }
    }

    void text(int x, int y, const std::string& s, Rgb c) {
        // Each quad takes 64 bytes and a glyph has at most 16 segments: 1 KiB per character.
        std::vector<char> buffer(s.size() * 1024 + 64);
        std::string copy = s;
        const int quads = stb_easy_font_print(0.0f, 0.0f, copy.data(), nullptr, buffer.data(),
                                              static_cast<int>(buffer.size()));
        // Each vertex: x, y, z floats and 4 colour bytes; quads are axis aligned.
        const float* v = reinterpret_cast<const float*>(buffer.data());
        for (int q = 0; q < quads; ++q) {
            const float* quad = v + q * 16;
            const float qx0 = quad[0], qy0 = quad[1], qx1 = quad[8], qy1 = quad[9];
            fillRect(x + static_cast<int>(qx0 * kTextScale), y + static_cast<int>(qy0 * kTextScale),
                     x + static_cast<int>(qx1 * kTextScale), y + static_cast<int>(qy1 * kTextScale),
                     c);
        }
    }

    static int textWidth(const std::string& s) {
        std::string copy = s;
        return stb_easy_font_width(copy.data()) * kTextScale;
    }

    Image take() { return std::move(mImage); }

private:
    Image mImage;
};

// Enough significant digits that ticks `step` apart print differently.
std::string formatNumber(double v, double step = 0.0) {
    int digits = 3;
    if (step > 0.0 && v != 0.0) {
        digits = std::clamp(static_cast<int>(std::ceil(std::log10(std::abs(v) / step))) + 2, 3, 9);
    }
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, v);
    return buffer;
}

}  // namespace

namespace {

// Log axes plot log10 of the values on a linear scale and label the ticks with 10^v.
double toAxis(double v, bool log) {
    return log ? (v > 0.0 ? std::log10(v) : NAN) : v;
}

// The largest step 1, 2 or 5 × 10^k not above span / intervals, so the range holds at least
// `intervals` steps (and fewer than 2.5 times as many).
double roundStep(double span, int intervals) {
    const double raw = span / intervals;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    double step = decade;
    for (double m : {2.0, 5.0}) {
        if (m * decade <= raw * (1.0 + 1e-9)) {
            step = m * decade;
        }
    }
    return step;
}

std::vector<double> linearTicks(double lo, double hi) {
    std::vector<double> ticks;
    if (!(hi > lo) || !std::isfinite(hi - lo)) {
        if (std::isfinite(lo)) {
            ticks.push_back(lo);
        }
        return ticks;
    }
    const double step = roundStep(hi - lo, 4);
    // k · step, not a running sum, so each tick is the round value itself; -0 prints as 0.
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
        const double tick = k * step;
        ticks.push_back(tick == 0.0 ? 0.0 : tick);
    }
    return ticks;
}

}  // namespace

std::vector<double> axisTicks(double lo, double hi, bool log) {
    if (!log) {
        return linearTicks(lo, hi);
    }
    if (!(lo > 0.0) || !(hi > lo)) {
        return linearTicks(lo, hi);
    }
    std::vector<double> decades;
    std::vector<double> roundValues;
    for (int k = static_cast<int>(std::floor(std::log10(lo))); k <= std::ceil(std::log10(hi));
         ++k) {
        for (double m : {1.0, 2.0, 5.0}) {
            const double v = m * std::pow(10.0, k);
            if (v >= lo * (1.0 - 1e-12) && v <= hi * (1.0 + 1e-12)) {
                roundValues.push_back(v);
                if (m == 1.0) {
                    decades.push_back(v);
                }
            }
        }
    }
    if (decades.size() >= 2) {
        return decades;
    }
    if (roundValues.size() >= 2) {
        return roundValues;
    }
    return linearTicks(lo, hi);
}

Image plotPanels(std::span<const double> linearXs, std::string_view xLabel,
                 std::span<const PlotPanel> panels, uint32_t width, uint32_t panelHeight,
                 bool logX) {
    Canvas canvas(width, panelHeight * static_cast<uint32_t>(std::max<size_t>(panels.size(), 1)));
    if (linearXs.empty()) {
        return canvas.take();
    }
    std::vector<double> xs(linearXs.begin(), linearXs.end());
    for (double& x : xs) {
        x = toAxis(x, logX);
    }
    const double xMin = xs.front();
    const double xMax = xs.back() > xs.front() ? xs.back() : xs.front() + 1.0;
    for (size_t p = 0; p < panels.size(); ++p) {
        PlotPanel panel = panels[p];
        for (PlotSeries& s : panel.series) {
            for (double& v : s.values) {
                v = toAxis(v, panel.logY);
            }
        }
        const int top = static_cast<int>(p * panelHeight);
        const int plotLeft = kMarginLeft;
        const int plotRight = static_cast<int>(width) - kMarginRight;
        const int plotTop = top + kMarginTop;
        const int plotBottom = top + static_cast<int>(panelHeight) - kMarginBottom;

        double yMin = INFINITY;
        double yMax = -INFINITY;
        for (const PlotSeries& s : panel.series) {
            for (double v : s.values) {
                if (std::isfinite(v)) {
                    yMin = std::min(yMin, v);
                    yMax = std::max(yMax, v);
                }
            }
        }
        if (!(yMin <= yMax)) {
            yMin = 0.0;
            yMax = 1.0;
        }
        if (panel.includeZero) {
            yMin = std::min(yMin, 0.0);
            yMax = std::max(yMax, 0.0);
        }
        // Pad flat series so a constant (the point of a constant-speed plot) sits mid-panel.
        const double span = yMax - yMin;
        const double pad = span > 1e-12 * std::max(1.0, std::abs(yMax))
                               ? 0.06 * span
                               : 0.5 * std::max(1.0, std::abs(yMax));
        yMin -= pad;
        yMax += pad;
        auto toX = [&](double x) {
            return plotLeft + (x - xMin) / (xMax - xMin) * (plotRight - plotLeft);
        };
        auto toY = [&](double y) {
            return plotBottom - (y - yMin) / (yMax - yMin) * (plotBottom - plotTop);
        };

        const auto fromAxis = [](double v, bool log) { return log ? std::pow(10.0, v) : v; };
        const std::vector<double> yTicks =
            axisTicks(fromAxis(yMin, panel.logY), fromAxis(yMax, panel.logY), panel.logY);
        const double yStep = yTicks.size() >= 2 ? yTicks[1] - yTicks[0] : 0.0;
        for (double tick : yTicks) {
            const double gy = toY(toAxis(tick, panel.logY));
            canvas.line(plotLeft, gy, plotRight, gy, kGrid, 1.0);
            const std::string label = formatNumber(tick, panel.logY ? 0.0 : yStep);
            canvas.text(plotLeft - 8 - Canvas::textWidth(label), static_cast<int>(gy) - 6, label,
                        kAxis);
        }
        canvas.line(plotLeft, plotTop, plotLeft, plotBottom, kAxis, 1.5);
        canvas.line(plotLeft, plotBottom, plotRight, plotBottom, kAxis, 1.5);
        canvas.text(plotLeft, top + 8, panel.title, kAxis);
        // Right-aligned; where that would run into the title, packed tighter right after it.
        int legendWidth = 0;
        for (const PlotSeries& s : panel.series) {
            legendWidth += Canvas::textWidth(s.label) + 48;
        }
        const int titleEnd = plotLeft + Canvas::textWidth(panel.title) + 24;
        const bool packed = plotRight - legendWidth < titleEnd;
        int legendX = packed ? titleEnd : plotRight - legendWidth;
        for (const PlotSeries& s : panel.series) {
            canvas.line(legendX, top + 14, legendX + 20, top + 14, {s.red, s.green, s.blue});
            canvas.text(legendX + 26, top + 8, s.label, kAxis);
            legendX += Canvas::textWidth(s.label) + (packed ? 36 : 48);
        }
        // The x title sits mid-axis, so tick labels that would run into it are left out.
        const std::string xTitle(xLabel);
        const int titleLeft = (plotLeft + plotRight - Canvas::textWidth(xTitle)) / 2;
        const int titleRight = titleLeft + Canvas::textWidth(xTitle);
        const std::vector<double> xTicks =
            axisTicks(fromAxis(xMin, logX), fromAxis(xMax, logX), logX);
        const double xStep = xTicks.size() >= 2 ? xTicks[1] - xTicks[0] : 0.0;
        for (double tick : xTicks) {
            const double gx = toX(toAxis(tick, logX));
            canvas.line(gx, plotBottom, gx, plotBottom + 4, kAxis, 1.0);
            const std::string label = formatNumber(tick, logX ? 0.0 : xStep);
            const int labelWidth = Canvas::textWidth(label);
            const int left = std::clamp(static_cast<int>(gx) - labelWidth / 2,
                                        plotLeft - labelWidth / 2, plotRight - labelWidth);
            if (left + labelWidth + 6 < titleLeft || left > titleRight + 6) {
                canvas.text(left, plotBottom + 8, label, kAxis);
            }
        }
        canvas.text(titleLeft, plotBottom + 8, xTitle, kAxis);

        for (const PlotSeries& s : panel.series) {
            const Rgb color{s.red, s.green, s.blue};
            for (size_t i = 0; i + 1 < xs.size() && i + 1 < s.values.size(); ++i) {
                if (std::isfinite(s.values[i]) && std::isfinite(s.values[i + 1])) {
                    canvas.line(toX(xs[i]), toY(s.values[i]), toX(xs[i + 1]), toY(s.values[i + 1]),
                                color);
                }
            }
            if (xs.size() == 1 && !s.values.empty() && std::isfinite(s.values[0])) {
                canvas.line(toX(xs[0]) - 2, toY(s.values[0]), toX(xs[0]) + 2, toY(s.values[0]),
                            color);
            }
        }
    }
    return canvas.take();
}

}  // namespace morph::io
