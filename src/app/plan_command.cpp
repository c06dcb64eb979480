// `vkmorph plan`: the per-frame timing of an input, as render pushes it: time, position and
// orientation of the first drawn instance, its blend value f (target 0's weight), every target's
// weight w0..wK-1, speed and stretch. Scenes carry their keyframe state (eased fraction, the
// path's analytic velocity, squash and stretch); other inputs are read off the model matrix.
#include "app/plan_command.h"

#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "app/command_support.h"
#include "app/exit_status.h"
#include "io/image_io.h"
#include "io/plot.h"

namespace morph::app {

namespace {

struct PlanRow {
    uint32_t frame = 0;
    double time = 0.0;
    TransformSample transform;
    double f = 0.0;
    std::vector<double> weights;  // the first instance's, one per target
};

glm::dvec3 translationOf(const glm::mat4& model) {
    return glm::dvec3(model[3]);
}

// The rotation of a model matrix with its axis scales divided out.
glm::dquat rotationOf(const glm::mat4& model) {
    glm::dmat3 axes(model);
    for (int c = 0; c < 3; ++c) {
        const double length = glm::length(axes[c]);
        axes[c] = length > 0.0 ? axes[c] / length : axes[c];
    }
    return glm::normalize(glm::quat_cast(axes));
}

PlanRow planRow(const MorphSource& source, uint32_t frame, double t) {
    const FrameInput input = source.frameAt(t);
    PlanRow row;
    row.frame = frame;
    row.time = t;
    if (input.motion) {
        row.transform = *input.motion;
    } else if (!input.models.empty()) {
        row.transform.position = translationOf(input.models.front());
        row.transform.orientation = rotationOf(input.models.front());
        // No keyframe track to differentiate analytically: the velocity is a one-sided
        // difference over a step far below a frame, forward inside the range and backward at
        // its end, so it never spans a key from both sides.
        const double h = 1e-6 * std::max(1.0, source.duration());
        const bool atEnd = source.animated() && t + h > source.startTime() + source.duration();
        const double other = atEnd ? t - h : t + h;
        const FrameInput next = source.frameAt(other);
        const glm::dvec3 delta = translationOf(next.models.front()) - row.transform.position;
        row.transform.velocity = (atEnd ? -delta : delta) / h;
    }
    const bool hasWeight = !input.weights.empty() && !input.weights.front().empty();
    row.f = hasWeight ? static_cast<double>(input.weights.front().front()) : row.transform.fraction;
    if (!input.weights.empty()) {
        row.weights.assign(input.weights.front().begin(), input.weights.front().end());
    }
    return row;
}

// The plan's columns, in order: a contract for scripts. After f come the first instance's
// weights w0..wK-1 (K is its target count), then speed and stretch.
std::vector<std::string> planColumns(size_t targetCount) {
    std::vector<std::string> columns = {"frame", "time", "x",  "y",  "z",
                                        "qx",    "qy",   "qz", "qw", "f"};
    for (size_t k = 0; k < targetCount; ++k) {
        columns.push_back("w" + std::to_string(k));
    }
    columns.push_back("speed");
    columns.push_back("stretch");
    return columns;
}

std::vector<double> planValues(const PlanRow& row) {
    const TransformSample& t = row.transform;
    std::vector<double> values = {static_cast<double>(row.frame),
                                  row.time,
                                  t.position.x,
                                  t.position.y,
                                  t.position.z,
                                  t.orientation.x,
                                  t.orientation.y,
                                  t.orientation.z,
                                  t.orientation.w,
                                  row.f};
    values.insert(values.end(), row.weights.begin(), row.weights.end());
    values.push_back(glm::length(t.velocity));
    values.push_back(t.squashStretch.stretch);
    return values;
}

std::string formatPlan(const std::vector<PlanRow>& rows, PlanFormat format) {
    std::string text;
    char buffer[96];
    const std::vector<std::string> columns =
        planColumns(rows.empty() ? 0 : rows.front().weights.size());
    const size_t columnCount = columns.size();
    if (format == PlanFormat::Csv) {
        for (size_t c = 0; c < columnCount; ++c) {
            text += (c ? "," : "") + columns[c];
        }
        text += "\n";
        for (const PlanRow& row : rows) {
            const std::vector<double> values = planValues(row);
            for (size_t c = 0; c < columnCount && c < values.size(); ++c) {
                std::snprintf(buffer, sizeof(buffer), c == 0 ? "%.0f" : ",%.9g", values[c]);
                text += buffer;
            }
            text += "\n";
        }
        return text;
    }
    text = "{\"frames\": [\n";
    for (size_t r = 0; r < rows.size(); ++r) {
        const std::vector<double> values = planValues(rows[r]);
        text += "  {";
        for (size_t c = 0; c < columnCount && c < values.size(); ++c) {
            std::snprintf(buffer, sizeof(buffer), c == 0 ? "\"%s\": %.0f" : ", \"%s\": %.9g",
                          columns[c].c_str(), values[c]);
            text += buffer;
        }
        text += r + 1 < rows.size() ? "},\n" : "}\n";
    }
    text += "]}\n";
    return text;
}

// Position, speed, blend value and weights against time: easing shows as curved position,
// constant speed as a flat speed line, squash and stretch as the stretch line leaving 1, and
// every target's weight gets its own line.
Image plotPlan(const std::vector<PlanRow>& rows) {
    // Distinct hues for the weights (the Tableau 10 set), repeated beyond ten targets.
    static constexpr uint8_t kPalette[][3] = {
        {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
        {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
    std::vector<double> times;
    io::PlotPanel position{
        "position", {{"x", {}, 214, 39, 40}, {"y", {}, 44, 160, 44}, {"z", {}, 31, 119, 180}}};
    io::PlotPanel speed{"speed (units/s)", {{"speed", {}, 148, 103, 189}}, true};
    io::PlotPanel blend{"blend value f and stretch",
                        {{"f", {}, 255, 127, 14}, {"stretch", {}, 23, 190, 207}}};
    io::PlotPanel weights{"weights w0..wK-1", {}};
    const size_t targetCount = rows.empty() ? 0 : rows.front().weights.size();
    for (size_t k = 0; k < targetCount; ++k) {
        const uint8_t* color = kPalette[k % std::size(kPalette)];
        weights.series.push_back({"w" + std::to_string(k), {}, color[0], color[1], color[2]});
    }
    for (const PlanRow& row : rows) {
        const TransformSample& t = row.transform;
        times.push_back(row.time);
        position.series[0].values.push_back(t.position.x);
        position.series[1].values.push_back(t.position.y);
        position.series[2].values.push_back(t.position.z);
        speed.series[0].values.push_back(glm::length(t.velocity));
        blend.series[0].values.push_back(row.f);
        blend.series[1].values.push_back(t.squashStretch.stretch);
        for (size_t k = 0; k < targetCount && k < row.weights.size(); ++k) {
            weights.series[k].values.push_back(row.weights[k]);
        }
    }
    std::vector<io::PlotPanel> panels = {position, speed, blend};
    if (targetCount > 0) {
        panels.push_back(weights);
    }
    return io::plotPanels(times, "time (s)", panels, 900, 260);
}

}  // namespace

int runPlan(const PlanCommand& command) {
    const SourceArgs& args = command.source;
    const std::unique_ptr<MorphSource> source = openSource(args);
    if (!source || !requireDrawable(*source)) {
        return kExitUsage;
    }
    const uint32_t frameCount = *args.frameCount;
    const std::vector<double> times = source->frameTimes(frameCount);
    if (!source->framesStayFinite(times)) {
        return kExitUsage;
    }
    std::vector<PlanRow> rows;
    for (uint32_t frame = 0; frame < frameCount; ++frame) {
        rows.push_back(planRow(*source, frame, times[frame]));
    }
    std::string error;
    if (!command.plotPath.empty() && !io::writePng(command.plotPath, plotPlan(rows), &error)) {
        printError(error);
        return kExitFailure;
    }
    std::fputs(formatPlan(rows, command.format).c_str(), stdout);
    return kExitOk;
}

}  // namespace morph::app
