// `bench`'s options: the sweep of generated meshes (N, K, active targets, density, skin joints,
// delta format), the paths, the frames, and the report files.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "app/file_names.h"
#include "cli/command_options.h"
#include "cli/number_list.h"
#include "core/bench_mesh.h"

namespace morph::cli {

namespace {

using bench::BenchPath;

template <typename T>
void appendUnique(std::vector<T>& values, const T& value) {
    if (std::find(values.begin(), values.end(), value) == values.end()) {
        values.push_back(value);
    }
}

// Counts such as "1000,4e6": integers, written plainly or in exponent form, within [lo, hi].
bool parseCounts(const char* option, const std::string& text, uint32_t lo, uint32_t hi,
                 std::vector<uint32_t>* counts, std::string* error) {
    counts->clear();
    for (std::string_view item : splitList(text)) {
        const std::optional<double> value = parseNumber<double>(item);
        if (!value || !std::isfinite(*value) || *value != std::floor(*value) || *value < lo ||
            *value > hi) {
            *error = std::string(option) + " '" + text + "': '" + std::string(item) +
                     "' is not an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
            return false;
        }
        appendUnique(*counts, static_cast<uint32_t>(*value));
    }
    return true;
}

bool parseDensities(const std::string& text, std::vector<double>* densities, std::string* error) {
    densities->clear();
    for (std::string_view item : splitList(text)) {
        const std::optional<double> value = parseNumber<double>(item);
        if (!value || !std::isfinite(*value) || !(*value > 0.0 && *value <= 1.0)) {
            *error =
                "--density '" + text + "': '" + std::string(item) + "' is not a fraction in (0, 1]";
            return false;
        }
        appendUnique(*densities, *value);
    }
    return true;
}

bool parseFormats(const std::string& text, std::vector<DeltaFormat>* formats, std::string* error) {
    formats->clear();
    for (std::string_view item : splitList(text)) {
        const std::optional<DeltaFormat> format = parseDeltaFormat(item);
        if (!format) {
            *error = "--delta-format '" + text + "': '" + std::string(item) +
                     "' is not one of f32, f16, snorm16";
            return false;
        }
        appendUnique(*formats, *format);
    }
    return true;
}

bool parsePaths(const std::string& text, std::vector<BenchPath>* paths, std::string* error) {
    paths->clear();
    for (std::string_view item : splitList(text)) {
        const std::optional<BenchPath> path = bench::parseBenchPath(item);
        if (!path) {
            *error = "--paths '" + text + "': '" + std::string(item) + "' is not one of " +
                     bench::benchPathNames();
            return false;
        }
        appendUnique(*paths, *path);
    }
    return true;
}

// An output file's folder must exist before a sweep that may take minutes.
bool checkOutputFolder(const char* option, const std::string& path, std::string* error) {
    if (path.empty()) {
        return true;
    }
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent)) {
        *error = std::string(option) + " " + path + ": the folder " + parent.string() +
                 " does not exist";
        return false;
    }
    return true;
}

}  // namespace

void BenchOptions::add(CLI::App* cli) {
    mSource.add(cli, &command.source, SourceOptions::Timing::TimeOrFrames,
                SourceOptions::Input::Optional);
    mVertices = cli->add_option("--vertices", mVerticesText,
                                "Generated meshes: vertex counts N, e.g. 1000,1e6")
                    ->type_name("N,..")
                    ->capture_default_str();
    mTargets = cli->add_option("--targets", mTargetsText, "Generated meshes: target counts K")
                   ->type_name("K,..")
                   ->capture_default_str();
    mActive = cli->add_option("--active", mActiveText,
                              "Generated meshes: targets with a nonzero weight (default: all K; "
                              "values above K are skipped for that K)")
                  ->type_name("A,..");
    mDensity = cli->add_option("--density", mDensityText,
                               "Generated meshes: fraction of the vertices each target moves, a "
                               "contiguous band, in (0, 1]")
                   ->type_name("D,..")
                   ->capture_default_str();
    mJoints = cli->add_option("--joints", mJointsText,
                              "Generated meshes: skin each by J joints, 4 influences per vertex, "
                              "applied after the morph (0: no skin; default: none); skin_ms "
                              "reports what a skin adds against 0")
                  ->type_name("J,..");
    mDeltaFormat =
        cli->add_option("--delta-format", mDeltaFormatText,
                        "How vertex and compute store the deltas: f32, f16, snorm16 (cpu, seed and "
                        "unmorphed always run once, with f32; bench FILE without it: as the file "
                        "keeps them)")
            ->type_name("F,..")
            ->capture_default_str();
    cli->add_option("--paths", mPathsText,
                    "seed (the lecture's scalar loop on the CPU), cpu (the reference CPU "
                    "path), vertex, compute, unmorphed (the draw without a morph: the floor)")
        ->type_name("P,..")
        ->capture_default_str();
    cli->add_flag("-q,--quiet", command.quiet, "No progress line on the terminal");
    cli->add_option("--repeat", command.repeat,
                    "Measured frames per configuration, after " +
                        std::to_string(bench::kWarmupFrames) + " warm-up frames")
        ->check(CLI::Range(1u, app::kMaxFrames))
        ->type_name("N")
        ->capture_default_str();
    cli->add_option("--size", mSizeText,
                    "Image size: small, so fragment work and the read-back stay small next to "
                    "the morph being measured")
        ->type_name("WxH")
        ->capture_default_str();
    cli->add_option("--json", command.jsonPath, "Write the results as JSON")
        ->type_name("FILE.json");
    cli->add_option("--csv", command.csvPath, "Write the results as CSV")->type_name("FILE.csv");
    cli->add_option("--plot", command.plotPath, "Plot median_ms against N, log-log, per path")
        ->type_name("FILE.png");
}

bool BenchOptions::finish(std::string* error) {
    bench::BenchCommand& c = command;
    c.deltaFormatsGiven = mDeltaFormat->count() > 0;
    if (!mSource.finish(error) ||
        !parseSize(mSizeText, render::kMaxImageSide, &c.width, &c.height, error) ||
        !parseCounts("--vertices", mVerticesText, kMinBenchVertices, bench::kMaxBenchVertices,
                     &c.vertexCounts, error) ||
        !parseCounts("--targets", mTargetsText, 1, bench::kMaxBenchTargets, &c.targetCounts,
                     error) ||
        (mActive->count() > 0 && !parseCounts("--active", mActiveText, 1, bench::kMaxBenchTargets,
                                              &c.activeCounts, error)) ||
        (mJoints->count() > 0 &&
         !parseCounts("--joints", mJointsText, 0, bench::kMaxBenchJoints, &c.jointCounts, error)) ||
        !parseDensities(mDensityText, &c.densities, error) ||
        !parseFormats(mDeltaFormatText, &c.deltaFormats, error) ||
        !parsePaths(mPathsText, &c.paths, error) ||
        !checkOutputFolder("--json", c.jsonPath, error) ||
        !checkOutputFolder("--csv", c.csvPath, error) ||
        !checkOutputFolder("--plot", c.plotPath, error)) {
        return false;
    }
    if (!c.plotPath.empty() && !app::isPngPath(c.plotPath)) {
        *error = "--plot " + c.plotPath + ": expected a FILE.png";
        return false;
    }
    return checkInputAgainstSweep(error);
}

bool BenchOptions::checkInputAgainstSweep(std::string* error) const {
    const app::SourceArgs& args = command.source;
    if (!args.path.empty()) {
        for (const CLI::Option* option : {mVertices, mTargets, mActive, mDensity, mJoints}) {
            if (option->count() > 0) {
                *error = option->get_name() +
                         " sets up the generated meshes; bench FILE measures the file's own";
                return false;
            }
        }
        return true;
    }
    // Without FILE the input options have nothing to act on.
    const std::pair<bool, const char*> fileOnly[] = {
        {!args.targetPaths.empty(), "--target"},      {args.gltfScene >= 0, "--scene"},
        {!args.animation.empty(), "--animation"},     {args.loop, "--loop"},
        {args.weights.has_value(), "--weights"},      {args.pingPong, "--ping-pong"},
        {args.periodSeconds.has_value(), "--period"}, {args.time.has_value(), "--time"},
        {args.frameCount.has_value(), "--frames"},
    };
    for (const auto& [given, name] : fileOnly) {
        if (given) {
            *error = std::string(name) +
                     " applies to an input FILE; without one bench measures generated meshes";
            return false;
        }
    }
    return true;
}

}  // namespace morph::cli
