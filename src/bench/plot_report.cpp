// --plot: median_ms against N, log-log (io/plot.h draws it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "bench/bench_reports.h"
#include "io/plot.h"

namespace morph::bench {

Image plotImage(const BenchResults& results) {
    std::set<uint32_t> ns;
    for (const Record& r : results.records) {
        ns.insert(r.vertices);
    }
    const std::vector<double> xs(ns.begin(), ns.end());
    struct PanelKey {
        uint32_t targets, active;
        double density;
        bool operator<(const PanelKey& o) const {
            return std::tie(targets, active, density) < std::tie(o.targets, o.active, o.density);
        }
    };
    static constexpr uint8_t kColors[][3] = {{200, 60, 50},  {230, 140, 30},  {40, 110, 200},
                                             {40, 160, 90},  {120, 120, 120}, {150, 70, 180},
                                             {20, 170, 190}, {190, 90, 140},  {110, 80, 40},
                                             {0, 0, 0},      {160, 160, 40}};
    std::map<PanelKey, std::map<std::string, std::vector<double>>> panels;
    std::vector<std::string> seriesOrder;
    for (const Record& r : results.records) {
        const std::string label = runsOnF32Only(r.path)
                                      ? toString(r.path)
                                      : std::string(toString(r.path)) + " " + toString(r.format);
        if (std::find(seriesOrder.begin(), seriesOrder.end(), label) == seriesOrder.end()) {
            seriesOrder.push_back(label);
        }
        std::vector<double>& values = panels[{r.targets, r.active, r.density}][label];
        values.resize(xs.size(), NAN);
        values[static_cast<size_t>(
            std::find(xs.begin(), xs.end(), static_cast<double>(r.vertices)) - xs.begin())] =
            r.medianMs;
    }
    std::vector<io::PlotPanel> plotPanels;
    for (const auto& [key, series] : panels) {
        // Short: the legend shares the panel's top line and needs most of the width.
        char title[64];
        std::snprintf(title, sizeof(title), "K=%u A=%u d=%g", key.targets, key.active, key.density);
        io::PlotPanel panel;
        panel.title = title;
        panel.logY = true;
        for (const std::string& label : seriesOrder) {
            const auto found = series.find(label);
            if (found == series.end()) {
                continue;
            }
            const size_t index = static_cast<size_t>(
                std::find(seriesOrder.begin(), seriesOrder.end(), label) - seriesOrder.begin());
            const uint8_t* color = kColors[index % std::size(kColors)];
            panel.series.push_back({label, found->second, color[0], color[1], color[2]});
        }
        plotPanels.push_back(std::move(panel));
    }
    return io::plotPanels(xs, "vertices N; y: median_ms per frame (both log10)", plotPanels, 1700,
                          320, /*logX=*/true);
}

}  // namespace morph::bench
