// `vkmorph bench`: per-frame times of every morph path, over a sweep of generated meshes or over
// an input file's frames.
//
// The numbers it reports, per configuration (path, N, K, active targets, density, format):
//   median_ms, p95_ms  the median and 95th percentile over the measured frames of the path's
//                      morph as the device or host measures it: compute = the dispatch (GPU
//                      timestamps around it), vertex = the draw (the morph runs inside it),
//                      unmorphed = the draw, cpu and seed = the host blend (steady_clock).
//                      Where the queue has no timestamps the GPU paths use wall time instead,
//                      and the output says so ("timestamps": false).
//   wall_median_ms     the median of the whole frame: morph, draw, submit, wait, read back.
//   updates_per_s      N * K_active / median: vertex-target updates per second.
//   effective_gbs      the bytes that must move per frame / median, in 1e9 B/s: the neutral
//                      vertex read (24 B/vertex), the active targets' nonzero deltas at the
//                      stored size (core::storedDeltaBytes: 12 B f32, 8 B f16/snorm16; position
//                      and, where a target has them, normal deltas), and the morphed vertex
//                      written (24 B/vertex). A lower bound on the traffic: a path that reads
//                      zero deltas or whole targets moves more.
//   bandwidth_fraction effective_gbs / bandwidth_gbs, the host's STREAM triad bandwidth
//                      measured in the same run (app/stream_bandwidth.h).
//   speedup_vs_seed    seed's median_ms / this median_ms for the same N, K, active and density;
//                      null where seed was not run.
// cpu and seed blend the f32 deltas, and unmorphed reads none, so those three run once per
// (N, K, active, density) with delta_format "f32"; vertex and compute run per format.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/command_support.h"
#include "app/commands.h"
#include "app/interrupt.h"
#include "app/progress.h"
#include "app/stream_bandwidth.h"
#include "core/bench_mesh.h"
#include "core/delta_format.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/plot.h"

namespace morph::app {

namespace {

using render::MorphPath;

// Frames drawn before measuring: pipelines, caches and lavapipe's JIT settle in these.
constexpr uint32_t kWarmupFrames = 3;
// Distinct weight sets a generated run cycles through, so no frame repeats the last one's.
constexpr uint32_t kDistinctFrames = 8;
constexpr uint32_t kTriadPasses = 5;
constexpr uint32_t kMaxBenchVertices = 1000000000;
constexpr uint32_t kMaxBenchTargets = 4096;

constexpr MorphPath kBenchPaths[] = {MorphPath::Seed, MorphPath::Cpu, MorphPath::Vertex,
                                     MorphPath::Compute, MorphPath::Unmorphed};

// cpu and seed blend f32, unmorphed reads no deltas: they run with the f32 mesh only.
bool runsOnF32Only(MorphPath path) {
    return path == MorphPath::Seed || path == MorphPath::Cpu || path == MorphPath::Unmorphed;
}

std::string benchPathNames() {
    std::string names;
    for (MorphPath path : kBenchPaths) {
        names += std::string(names.empty() ? "" : ", ") + render::toString(path);
    }
    return names;
}

std::vector<std::string_view> splitList(std::string_view text) {
    std::vector<std::string_view> items;
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        items.push_back(
            text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
        if (comma == std::string_view::npos) {
            return items;
        }
        start = comma + 1;
    }
}

template <typename T>
void appendUnique(std::vector<T>& values, const T& value) {
    if (std::find(values.begin(), values.end(), value) == values.end()) {
        values.push_back(value);
    }
}

bool parseNumber(std::string_view item, double* value) {
    const char* end = item.data() + item.size();
    const auto [ptr, ec] = std::from_chars(item.data(), end, *value);
    return !item.empty() && ec == std::errc() && ptr == end && std::isfinite(*value);
}

// Counts such as "1000,4e6": integers, written plainly or in exponent form, within [lo, hi].
bool parseCounts(const char* option, const std::string& text, uint32_t lo, uint32_t hi,
                 std::vector<uint32_t>* counts, std::string* error) {
    counts->clear();
    for (std::string_view item : splitList(text)) {
        double value = 0.0;
        if (!parseNumber(item, &value) || value != std::floor(value) || value < lo || value > hi) {
            *error = std::string(option) + " '" + text + "': '" + std::string(item) +
                     "' is not an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
            return false;
        }
        appendUnique(*counts, static_cast<uint32_t>(value));
    }
    return true;
}

bool parseDensities(const std::string& text, std::vector<double>* densities, std::string* error) {
    densities->clear();
    for (std::string_view item : splitList(text)) {
        double value = 0.0;
        if (!parseNumber(item, &value) || !(value > 0.0 && value <= 1.0)) {
            *error =
                "--density '" + text + "': '" + std::string(item) + "' is not a fraction in (0, 1]";
            return false;
        }
        appendUnique(*densities, value);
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

bool parsePaths(const std::string& text, std::vector<MorphPath>* paths, std::string* error) {
    paths->clear();
    for (std::string_view item : splitList(text)) {
        const auto* found = std::find_if(std::begin(kBenchPaths), std::end(kBenchPaths),
                                         [&](MorphPath p) { return item == render::toString(p); });
        if (found == std::end(kBenchPaths)) {
            *error = "--paths '" + text + "': '" + std::string(item) + "' is not one of " +
                     benchPathNames();
            return false;
        }
        appendUnique(*paths, *found);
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

// ---------------------------------------------------------------------------------------------
// What one frame must move, for effective_gbs and updates_per_s.

struct MeshTraffic {
    uint32_t vertices = 0;
    std::vector<uint64_t> nonzeroDeltas;  // per target: nonzero position + nonzero normal deltas
    uint64_t nonzeroPositions = 0;        // all targets, for the file's density
};

MeshTraffic meshTraffic(const MorphMesh& mesh) {
    MeshTraffic traffic;
    traffic.vertices = mesh.vertexCount();
    traffic.nonzeroDeltas.resize(mesh.targetCount());
    for (size_t k = 0; k < mesh.targets.size(); ++k) {
        uint64_t positions = 0;
        uint64_t normals = 0;
        for (const VertexDelta& d : mesh.targets[k].deltas) {
            positions += d.position != glm::vec3(0.0f) ? 1 : 0;
            normals += d.normal != glm::vec3(0.0f) ? 1 : 0;
        }
        traffic.nonzeroDeltas[k] = positions + normals;
        traffic.nonzeroPositions += positions;
    }
    return traffic;
}

struct FrameWork {
    double updates = 0.0;  // sum over instances of N * K_active
    double bytes = 0.0;
    uint32_t maxActive = 0;
};

FrameWork frameWork(std::span<const MeshTraffic* const> instances,
                    std::span<const std::span<const float>> weights, DeltaFormat format) {
    FrameWork work;
    for (size_t i = 0; i < instances.size(); ++i) {
        const MeshTraffic& mesh = *instances[i];
        uint32_t active = 0;
        double deltas = 0.0;
        for (size_t k = 0; k < std::min(weights[i].size(), mesh.nonzeroDeltas.size()); ++k) {
            if (weights[i][k] != 0.0f) {
                ++active;
                deltas += static_cast<double>(mesh.nonzeroDeltas[k]);
            }
        }
        work.updates += static_cast<double>(mesh.vertices) * active;
        work.bytes += 2.0 * sizeof(Vertex) * mesh.vertices + deltas * storedDeltaBytes(format);
        work.maxActive = std::max(work.maxActive, active);
    }
    return work;
}

// ---------------------------------------------------------------------------------------------
// Measuring.

struct Record {
    MorphPath path = MorphPath::Vertex;
    uint32_t vertices = 0;
    uint32_t targets = 0;
    uint32_t active = 0;
    double density = 1.0;
    DeltaFormat format = DeltaFormat::F32;
    double medianMs = 0.0;
    double p95Ms = 0.0;
    double wallMedianMs = 0.0;
    double updatesPerS = 0.0;
    double effectiveGbs = 0.0;
    double bandwidthFraction = 0.0;
    std::optional<double> speedupVsSeed;
};

struct Skipped {
    std::string path;  // one path, or "all" when the mesh itself cannot be built
    uint32_t vertices = 0;
    uint32_t targets = 0;
    double density = 1.0;
    DeltaFormat format = DeltaFormat::F32;
    std::string reason;
};

struct QuantizationNote {
    uint32_t vertices = 0;
    uint32_t targets = 0;
    double density = 1.0;
    DeltaFormat format = DeltaFormat::F32;
    double maxError = 0.0;
    double relativeToDiagonal = 0.0;
};

double morphMs(MorphPath path, const render::FrameTimings& timings, double wallMs) {
    switch (path) {
        case MorphPath::Seed:
        case MorphPath::Cpu:
            return timings.hostMorphMs;
        case MorphPath::Compute:
            return timings.gpuMorphMs.value_or(wallMs);
        case MorphPath::Vertex:
        case MorphPath::Unmorphed:
            return timings.gpuDrawMs.value_or(wallMs);
    }
    return wallMs;
}

double percentile(std::vector<double> values, double fraction) {
    std::sort(values.begin(), values.end());
    // Nearest rank: the smallest value with at least `fraction` of the values at or below it.
    const size_t rank =
        static_cast<size_t>(std::ceil(fraction * static_cast<double>(values.size())));
    return values[std::clamp<size_t>(rank, 1, values.size()) - 1];
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct Timings {
    double medianMs = 0.0;
    double p95Ms = 0.0;
    double wallMedianMs = 0.0;
};

// Draws kWarmupFrames, then `repeat` measured frames, cycling through `frames`.
Timings measure(render::MorphRenderer& renderer, MorphPath path,
                const std::vector<std::vector<render::InstanceFrame>>& frames, uint32_t repeat) {
    Image image;  // reused: the measured loop allocates nothing per frame
    std::vector<double> morph;
    std::vector<double> wall;
    morph.reserve(repeat);
    wall.reserve(repeat);
    // An interrupt ends the measurement at the next frame; runBench then writes nothing.
    for (uint32_t i = 0; i < kWarmupFrames + repeat && !interrupted(); ++i) {
        const auto start = std::chrono::steady_clock::now();
        renderer.renderFrame(frames[i % frames.size()], image);
        const double wallMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        if (i >= kWarmupFrames) {
            wall.push_back(wallMs);
            morph.push_back(morphMs(path, renderer.lastFrameTimings(), wallMs));
        }
    }
    if (wall.empty()) {
        return {};  // interrupted before a measured frame
    }
    return {median(morph), percentile(morph, 0.95), median(wall)};
}

Record makeRecord(MorphPath path, DeltaFormat format, const Timings& timings, double updates,
                  double bytes, double bandwidthGbs) {
    Record record;
    record.path = path;
    record.format = format;
    record.medianMs = timings.medianMs;
    record.p95Ms = timings.p95Ms;
    record.wallMedianMs = timings.wallMedianMs;
    const double seconds = timings.medianMs * 1e-3;
    record.updatesPerS = seconds > 0.0 ? updates / seconds : 0.0;
    record.effectiveGbs = seconds > 0.0 ? bytes / seconds / 1e9 : 0.0;
    record.bandwidthFraction = bandwidthGbs > 0.0 ? record.effectiveGbs / bandwidthGbs : 0.0;
    return record;
}

float boundsDiagonal(const MorphMesh& mesh) {
    Bounds bounds;
    for (const Vertex& v : mesh.neutral) {
        bounds.add(v.position);
    }
    return bounds.empty() ? 0.0f : glm::length(bounds.max - bounds.min);
}

// The progress line (app/progress.h) in frames: each measured configuration draws its warm-up and
// its --repeat frames; a skipped one counts as done.
class Progress {
public:
    Progress(size_t configurations, const BenchCommand& command)
        : mFramesPerStep(kWarmupFrames + command.repeat),
          mLine("bench", configurations * mFramesPerStep, command.quiet) {}

    void step(const std::string& what) { mLine.advance(mFramesPerStep, what); }

private:
    uint64_t mFramesPerStep;
    ProgressLine mLine;
};

struct BenchRun {
    const BenchCommand& command;
    const vk::Context& context;
    double bandwidthGbs = 0.0;
    bool timestamps = true;
    std::vector<Record> records;
    std::vector<Skipped> skipped;
    std::vector<QuantizationNote> quantization;
    nlohmann::ordered_json input;  // bench FILE: what was measured
};

render::RendererOptions benchRendererOptions(const BenchCommand& command, MorphPath path) {
    render::RendererOptions options;
    options.width = command.width;
    options.height = command.height;
    options.path = path;
    // One sample: MSAA adds fragment work and a resolve that no path's morph depends on.
    options.multisample = false;
    return options;
}

// The formats to build meshes in: the requested ones, plus f32 where cpu, seed or unmorphed
// run (they use f32 whatever --delta-format says).
std::vector<DeltaFormat> meshFormats(const BenchCommand& command) {
    std::vector<DeltaFormat> formats = command.deltaFormats;
    const bool f32Paths = std::any_of(command.paths.begin(), command.paths.end(), runsOnF32Only);
    if (f32Paths && std::find(formats.begin(), formats.end(), DeltaFormat::F32) == formats.end()) {
        formats.insert(formats.begin(), DeltaFormat::F32);
    }
    return formats;
}

bool pathRunsInFormat(const BenchCommand& command, MorphPath path, DeltaFormat format) {
    if (runsOnF32Only(path)) {
        return format == DeltaFormat::F32;
    }
    return std::find(command.deltaFormats.begin(), command.deltaFormats.end(), format) !=
           command.deltaFormats.end();
}

size_t runsPerMesh(const BenchCommand& command) {
    size_t runs = 0;
    for (DeltaFormat format : meshFormats(command)) {
        for (MorphPath path : command.paths) {
            runs += pathRunsInFormat(command, path, format) ? 1 : 0;
        }
    }
    return runs;
}

std::string describeConfig(MorphPath path, uint32_t n, uint32_t k, double density,
                           DeltaFormat format) {
    char text[160];
    std::snprintf(text, sizeof(text), "%s N=%u K=%u density=%g %s", render::toString(path), n, k,
                  density, toString(format));
    return text;
}

void runGenerated(BenchRun& run) {
    const BenchCommand& command = run.command;
    Progress progress(command.vertexCounts.size() * command.targetCounts.size() *
                          command.densities.size() * runsPerMesh(command),
                      command);
    const std::vector<DeltaFormat> formats = meshFormats(command);
    for (uint32_t n : command.vertexCounts) {
        for (uint32_t k : command.targetCounts) {
            std::vector<uint32_t> actives;
            if (command.activeCounts.empty()) {
                actives = {k};
            }
            for (uint32_t a : command.activeCounts) {
                if (a <= k) {
                    actives.push_back(a);
                }
            }
            for (double density : command.densities) {
                const BenchMeshSpec spec{n, k, density, 0x5EEDull + n * 31ull + k};
                auto skipAll = [&](const std::string& reason) {
                    for (DeltaFormat format : formats) {
                        for (MorphPath path : command.paths) {
                            if (pathRunsInFormat(command, path, format)) {
                                run.skipped.push_back(
                                    {render::toString(path), n, k, density, format, reason});
                                progress.step(describeConfig(path, n, k, density, format));
                            }
                        }
                    }
                };
                if (actives.empty()) {
                    continue;  // every --active value exceeds this K
                }
                // The renderer's own limits first: its reason names the device limit.
                std::string reason;
                if (!render::MorphRenderer::checkDeviceLimits(run.context, n, k, &reason)) {
                    skipAll(reason);
                    continue;
                }
                // The mesh and, for a 16-bit format, its quantized copy live together.
                const uint64_t hostBytes =
                    benchMeshBytes(spec) *
                    (formats.size() > 1 || formats[0] != DeltaFormat::F32 ? 2 : 1);
                const uint64_t available = availableHostMemoryBytes();
                if (available > 0 && hostBytes > available / 10 * 8) {
                    skipAll("the generated mesh needs " + std::to_string(hostBytes >> 20) +
                            " MiB of host memory, more than 80% of the " +
                            std::to_string(available >> 20) + " MiB available");
                    continue;
                }
                const MorphMesh base = makeBenchMesh(spec);
                const float diagonal = boundsDiagonal(base);

                // Weights: the first `active` targets move, each frame a little differently; the
                // rest stay at zero (the renderer's active list skips them, seed does not).
                std::map<uint32_t, std::vector<std::vector<float>>> weightSets;
                for (uint32_t active : actives) {
                    std::vector<std::vector<float>>& sets = weightSets[active];
                    for (uint32_t f = 0; f < kDistinctFrames; ++f) {
                        std::vector<float> w(k, 0.0f);
                        for (uint32_t t = 0; t < active; ++t) {
                            w[t] = 0.25f + 0.25f * (1.0f + std::sin(0.7f * static_cast<float>(f) +
                                                                    1.3f * static_cast<float>(t)));
                        }
                        sets.push_back(std::move(w));
                    }
                }

                for (DeltaFormat format : formats) {
                    MorphMesh quantized;
                    const MorphMesh* mesh = &base;
                    if (format != DeltaFormat::F32) {
                        quantized = base;
                        std::string error;
                        if (!quantizeDeltas(quantized, format, &error)) {
                            for (MorphPath path : command.paths) {
                                if (pathRunsInFormat(command, path, format)) {
                                    run.skipped.push_back(
                                        {render::toString(path), n, k, density, format, error});
                                }
                            }
                            continue;
                        }
                        const double maxError = maxPositionDeltaError(base, quantized);
                        run.quantization.push_back({n, k, density, format, maxError,
                                                    diagonal > 0.0f ? maxError / diagonal : 0.0});
                        mesh = &quantized;
                    }
                    const MeshTraffic traffic = meshTraffic(*mesh);
                    const MeshTraffic* const trafficOf[] = {&traffic};
                    for (MorphPath path : command.paths) {
                        if (!pathRunsInFormat(command, path, format)) {
                            continue;
                        }
                        progress.step(describeConfig(path, n, k, density, format));
                        std::string error;
                        std::unique_ptr<render::MorphRenderer> renderer =
                            render::MorphRenderer::create(
                                run.context, *mesh, benchRendererOptions(command, path), &error);
                        if (!renderer) {
                            run.skipped.push_back(
                                {render::toString(path), n, k, density, format, error});
                            continue;
                        }
                        run.timestamps = run.timestamps && renderer->hasTimestamps();
                        for (uint32_t active : actives) {
                            const std::vector<std::vector<float>>& sets = weightSets[active];
                            std::vector<std::vector<render::InstanceFrame>> frames;
                            for (const std::vector<float>& w : sets) {
                                frames.push_back({render::InstanceFrame{w, glm::mat4(1.0f)}});
                            }
                            const Timings timings =
                                measure(*renderer, path, frames, command.repeat);
                            // Every set has `active` nonzero weights, so one stands for all.
                            const std::span<const float> weights[] = {sets.front()};
                            const FrameWork work = frameWork(trafficOf, weights, format);
                            Record record = makeRecord(path, format, timings, work.updates,
                                                       work.bytes, run.bandwidthGbs);
                            record.vertices = n;
                            record.targets = k;
                            record.active = active;
                            record.density = density;
                            run.records.push_back(record);
                        }
                    }
                }
            }
        }
    }
}

nlohmann::ordered_json weightsJson(const FrameInput& input) {
    nlohmann::ordered_json weights = nlohmann::ordered_json::array();
    for (const std::vector<float>& w : input.weights) {
        weights.push_back(w);
    }
    return weights;
}

int measureFile(BenchRun& run, MorphSource* source);

// bench FILE: the file's meshes, drawn at its frames (--frames N over its time range) or at one
// pose (--time T, default the range's start; --weights applies either way), on every path.
// Without --delta-format, vertex and compute store the deltas as the file keeps them (snorm16
// for a KHR_mesh_quantization file's integer targets), as render does.
int runFile(BenchRun& run) {
    const std::unique_ptr<MorphSource> source = openSource(run.command.source.args);
    if (!source || !requireDrawable(*source)) {
        return kExitUsage;
    }
    const std::span<const MorphMesh* const> instances = source->instances();
    const bool oneStoredFormat =
        !instances.empty() &&
        std::all_of(instances.begin(), instances.end(), [&](const MorphMesh* mesh) {
            return mesh->deltaFormat == instances.front()->deltaFormat;
        });
    if (run.command.deltaFormatsGiven || !oneStoredFormat ||
        instances.front()->deltaFormat == DeltaFormat::F32) {
        return measureFile(run, source.get());
    }
    BenchCommand asStored = run.command;
    asStored.deltaFormats = {instances.front()->deltaFormat};
    BenchRun stored{asStored, run.context, run.bandwidthGbs, run.timestamps, {}, {}, {}, {}};
    const int exitCode = measureFile(stored, source.get());
    run.timestamps = stored.timestamps;
    run.records = std::move(stored.records);
    run.skipped = std::move(stored.skipped);
    run.quantization = std::move(stored.quantization);
    run.input = std::move(stored.input);
    return exitCode;
}

int measureFile(BenchRun& run, MorphSource* source) {
    const BenchCommand& command = run.command;
    const SourceArgs& args = command.source.args;
    const bool animation = args.frameCount.has_value();
    const double stillTime = args.time.value_or(source->startTime());
    const std::vector<double> times =
        animation ? source->frameTimes(*args.frameCount) : std::vector<double>{stillTime};
    if (!source->framesStayFinite(times)) {
        return kExitUsage;
    }
    std::vector<FrameInput> inputs;
    for (double t : times) {
        inputs.push_back(source->frameAt(t));
    }
    const std::span<const MorphMesh* const> instances = source->instances();
    // Distinct meshes: instances may share one, which is quantized and counted once.
    std::vector<const MorphMesh*> meshes;
    for (const MorphMesh* mesh : instances) {
        appendUnique(meshes, mesh);
    }
    uint32_t vertices = 0;
    uint32_t targets = 0;
    for (const MorphMesh* mesh : instances) {
        vertices += mesh->vertexCount();
        targets = std::max(targets, mesh->targetCount());
    }

    run.input = {
        {"file", args.path}, {"kind", describe(source->kind())}, {"instances", instances.size()}};
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    for (const FrameInput& input : inputs) {
        nlohmann::ordered_json models = nlohmann::ordered_json::array();
        for (const glm::mat4& m : input.models) {
            std::vector<float> values(&m[0][0], &m[0][0] + 16);
            models.push_back(values);
        }
        frames.push_back(
            {{"time", input.time}, {"weights", weightsJson(input)}, {"models", models}});
    }
    run.input["frames"] = frames;

    const float aspect = static_cast<float>(command.width) / static_cast<float>(command.height);
    const Camera camera = source->viewCamera(ViewArgs{}, times, aspect);
    // The file's density from its own deltas, before any quantization flushes small ones to
    // zero: every format's records share it, so they meet seed's for speedup_vs_seed.
    uint64_t nonzero = 0;
    uint64_t deltaSlots = 0;
    for (const MorphMesh* mesh : instances) {
        nonzero += meshTraffic(*mesh).nonzeroPositions;
        deltaSlots += uint64_t{mesh->vertexCount()} * mesh->targetCount();
    }
    const double density =
        deltaSlots > 0 ? static_cast<double>(nonzero) / static_cast<double>(deltaSlots) : 0.0;
    Progress progress(runsPerMesh(command), command);
    for (DeltaFormat format : meshFormats(command)) {
        std::vector<MorphMesh> quantized;
        quantized.reserve(meshes.size());
        std::vector<const MorphMesh*> drawn(instances.begin(), instances.end());
        bool representable = true;
        std::string error;
        // Meshes already in `format` (a quantized file's snorm16) are drawn as loaded.
        if (!std::all_of(meshes.begin(), meshes.end(),
                         [format](const MorphMesh* mesh) { return mesh->deltaFormat == format; })) {
            double maxError = 0.0;
            double diagonal = 0.0;
            for (const MorphMesh* mesh : meshes) {
                quantized.push_back(*mesh);
                representable = representable && quantizeDeltas(quantized.back(), format, &error);
                maxError =
                    std::max<double>(maxError, maxPositionDeltaError(*mesh, quantized.back()));
                diagonal = std::max<double>(diagonal, boundsDiagonal(*mesh));
            }
            for (const MorphMesh*& mesh : drawn) {
                mesh = &quantized[static_cast<size_t>(
                    std::find(meshes.begin(), meshes.end(), mesh) - meshes.begin())];
            }
            if (representable && format != DeltaFormat::F32) {
                run.quantization.push_back({vertices, targets, density, format, maxError,
                                            diagonal > 0.0 ? maxError / diagonal : 0.0});
            }
        }
        std::vector<MeshTraffic> traffic;
        for (const MorphMesh* mesh : drawn) {
            traffic.push_back(meshTraffic(*mesh));
        }
        std::vector<const MeshTraffic*> trafficOf;
        for (const MeshTraffic& t : traffic) {
            trafficOf.push_back(&t);
        }
        // Work averaged over the frames, which the measured loop cycles through evenly.
        FrameWork work;
        for (const FrameInput& input : inputs) {
            std::vector<std::span<const float>> weights(input.weights.begin(), input.weights.end());
            const FrameWork frame = frameWork(trafficOf, weights, format);
            work.updates += frame.updates / static_cast<double>(inputs.size());
            work.bytes += frame.bytes / static_cast<double>(inputs.size());
            work.maxActive = std::max(work.maxActive, frame.maxActive);
        }
        std::vector<std::vector<render::InstanceFrame>> frameList;
        for (const FrameInput& input : inputs) {
            std::vector<render::InstanceFrame> perInstance;
            for (size_t i = 0; i < input.models.size(); ++i) {
                perInstance.push_back({input.weights[i], input.models[i]});
            }
            frameList.push_back(std::move(perInstance));
        }
        for (MorphPath path : command.paths) {
            if (!pathRunsInFormat(command, path, format)) {
                continue;
            }
            progress.step(std::string(render::toString(path)) + " " + toString(format));
            if (!representable) {
                run.skipped.push_back(
                    {render::toString(path), vertices, targets, density, format, error});
                continue;
            }
            std::string createError;
            std::unique_ptr<render::MorphRenderer> renderer = render::MorphRenderer::create(
                run.context, drawn, benchRendererOptions(command, path), &createError);
            if (!renderer) {
                run.skipped.push_back(
                    {render::toString(path), vertices, targets, density, format, createError});
                continue;
            }
            renderer->setCamera(camera);
            run.timestamps = run.timestamps && renderer->hasTimestamps();
            const Timings timings = measure(*renderer, path, frameList, command.repeat);
            Record record =
                makeRecord(path, format, timings, work.updates, work.bytes, run.bandwidthGbs);
            record.vertices = vertices;
            record.targets = targets;
            record.active = work.maxActive;
            record.density = density;
            run.records.push_back(record);
        }
    }
    return kExitOk;
}

void fillSpeedups(std::vector<Record>& records) {
    for (Record& record : records) {
        for (const Record& seed : records) {
            if (seed.path == MorphPath::Seed && seed.vertices == record.vertices &&
                seed.targets == record.targets && seed.active == record.active &&
                seed.density == record.density && record.medianMs > 0.0) {
                record.speedupVsSeed = seed.medianMs / record.medianMs;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Output.

std::string driverText(const vk::GpuInfo& gpu) {
    char hex[16];
    std::snprintf(hex, sizeof(hex), "0x%x", gpu.driverVersion);
    std::string text = vk::formatVersion(gpu.driverVersion) + " (" + hex + ")";
    if (!gpu.driverInfo.empty()) {
        // "Mesa 22.3.6 (LLVM 15.0.6) (llvmpipe, version 0.0.1 (0x1))"
        text = gpu.driverInfo + " (" + gpu.driverName + ", version " + text + ")";
    }
    return text;
}

const char* const kRecordKeys[] = {
    "path",          "vertices",           "targets",        "active_targets", "density",
    "delta_format",  "median_ms",          "p95_ms",         "wall_median_ms", "updates_per_s",
    "effective_gbs", "bandwidth_fraction", "speedup_vs_seed"};

// The definitions at the top of this file, carried in the JSON so a result file explains itself.
nlohmann::ordered_json definitionsJson(bool timestamps) {
    const std::string gpuClock =
        timestamps ? "GPU timestamp queries" : "wall time (this device has no GPU timestamps)";
    return {
        {"median_ms",
         "median over the measured frames of the path's morph time: compute = the dispatch, "
         "vertex = the draw (the morph runs inside it), unmorphed = the draw (" +
             gpuClock + "); cpu and seed = the host blend"},
        {"p95_ms", "95th percentile (nearest rank) of the same times"},
        {"wall_median_ms", "median of the whole frame: morph, draw, submit, wait, read back"},
        {"updates_per_s", "vertices x active targets / median_ms"},
        {"effective_gbs",
         "bytes that must move / median_ms: 24 B/vertex neutral read + the active targets' "
         "nonzero deltas x stored bytes (12 f32, 8 f16/snorm16) + 24 B/vertex written"},
        {"bandwidth_fraction", "effective_gbs / bandwidth_gbs (STREAM triad, same run)"},
        {"speedup_vs_seed",
         "seed's median_ms / this median_ms at the same vertices, targets, "
         "active_targets and density; null without a seed run"},
    };
}

nlohmann::ordered_json recordJson(const Record& r) {
    nlohmann::ordered_json j;
    j["path"] = render::toString(r.path);
    j["vertices"] = r.vertices;
    j["targets"] = r.targets;
    j["active_targets"] = r.active;
    j["density"] = r.density;
    j["delta_format"] = toString(r.format);
    j["median_ms"] = r.medianMs;
    j["p95_ms"] = r.p95Ms;
    j["wall_median_ms"] = r.wallMedianMs;
    j["updates_per_s"] = r.updatesPerS;
    j["effective_gbs"] = r.effectiveGbs;
    j["bandwidth_fraction"] = r.bandwidthFraction;
    j["speedup_vs_seed"] =
        r.speedupVsSeed ? nlohmann::ordered_json(*r.speedupVsSeed) : nlohmann::ordered_json();
    return j;
}

std::string jsonText(const BenchRun& run, const TriadResult& triad) {
    nlohmann::ordered_json root;
    root["device"] = run.context.gpu().name;
    root["driver"] = driverText(run.context.gpu());
    root["bandwidth_gbs"] = run.bandwidthGbs;
    root["bandwidth"] = {{"method", "STREAM triad a[i] = b[i] + s*c[i], best of " +
                                        std::to_string(kTriadPasses) + " passes"},
                         {"array_mib", triad.arrayBytes >> 20},
                         {"threads", triad.threads}};
    root["timestamps"] = run.timestamps;
    root["size"] = std::to_string(run.command.width) + "x" + std::to_string(run.command.height);
    root["repeat"] = run.command.repeat;
    root["warmup"] = kWarmupFrames;
    root["definitions"] = definitionsJson(run.timestamps);
    if (!run.input.is_null()) {
        root["input"] = run.input;
    }
    nlohmann::ordered_json results = nlohmann::ordered_json::array();
    for (const Record& record : run.records) {
        results.push_back(recordJson(record));
    }
    root["results"] = results;
    nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
    for (const Skipped& s : run.skipped) {
        skipped.push_back({{"path", s.path},
                           {"vertices", s.vertices},
                           {"targets", s.targets},
                           {"density", s.density},
                           {"delta_format", toString(s.format)},
                           {"reason", s.reason}});
    }
    root["skipped"] = skipped;
    nlohmann::ordered_json quantization = nlohmann::ordered_json::array();
    for (const QuantizationNote& q : run.quantization) {
        quantization.push_back({{"vertices", q.vertices},
                                {"targets", q.targets},
                                {"density", q.density},
                                {"delta_format", toString(q.format)},
                                {"max_position_error", q.maxError},
                                {"relative_to_diagonal", q.relativeToDiagonal}});
    }
    root["quantization"] = quantization;
    return root.dump(2) + "\n";
}

std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) {
        return text;
    }
    std::string quoted = "\"";
    for (char c : text) {
        quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return quoted + "\"";
}

// device and driver first on every row, so each row stands alone when files are concatenated;
// then the JSON record keys in order; speedup_vs_seed is empty where JSON has null.
std::string csvText(const BenchRun& run) {
    std::string text = "device,driver";
    for (const char* key : kRecordKeys) {
        text += std::string(",") + key;
    }
    text += "\n";
    const std::string prefix =
        csvField(run.context.gpu().name) + "," + csvField(driverText(run.context.gpu()));
    for (const Record& r : run.records) {
        char row[512];
        std::snprintf(row, sizeof(row), ",%s,%u,%u,%u,%.9g,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,",
                      render::toString(r.path), r.vertices, r.targets, r.active, r.density,
                      toString(r.format), r.medianMs, r.p95Ms, r.wallMedianMs, r.updatesPerS,
                      r.effectiveGbs, r.bandwidthFraction);
        text += prefix + row;
        if (r.speedupVsSeed) {
            std::snprintf(row, sizeof(row), "%.9g", *r.speedupVsSeed);
            text += row;
        }
        text += "\n";
    }
    return text;
}

void printTable(const BenchRun& run, const TriadResult& triad) {
    const vk::GpuInfo& gpu = run.context.gpu();
    std::printf("vkmorph bench on %s (driver %s), %ux%u, %u frames after %u warm-up\n",
                gpu.name.c_str(), driverText(gpu).c_str(), run.command.width, run.command.height,
                run.command.repeat, kWarmupFrames);
    std::printf("memory bandwidth: %.2f GB/s (STREAM triad, %u threads, 3 x %llu MiB)\n",
                run.bandwidthGbs, triad.threads,
                static_cast<unsigned long long>(triad.arrayBytes >> 20));
    std::printf("median/p95: %s; cpu and seed: host blend time\n",
                run.timestamps ? "GPU timestamps (compute: dispatch; vertex, unmorphed: draw)"
                               : "no GPU timestamps on this device: GPU paths use wall time");
    std::printf("%-9s %9s %5s %6s %7s %-7s %10s %10s %10s %10s %8s %6s %8s\n", "path", "N", "K",
                "active", "density", "format", "median_ms", "p95_ms", "wall_ms", "Mupdates/s",
                "eff_GB/s", "%bw", "vs_seed");
    for (const Record& r : run.records) {
        char speedup[32] = "-";
        if (r.speedupVsSeed) {
            std::snprintf(speedup, sizeof(speedup), "%.2fx", *r.speedupVsSeed);
        }
        std::printf("%-9s %9u %5u %6u %7.3g %-7s %10.4f %10.4f %10.4f %10.2f %8.2f %5.1f%% %8s\n",
                    render::toString(r.path), r.vertices, r.targets, r.active, r.density,
                    toString(r.format), r.medianMs, r.p95Ms, r.wallMedianMs, r.updatesPerS / 1e6,
                    r.effectiveGbs, 100.0 * r.bandwidthFraction, speedup);
    }
    for (const QuantizationNote& q : run.quantization) {
        std::printf(
            "%s deltas (N=%u K=%u): max position error %.3g, %.3g of the bounding-box "
            "diagonal\n",
            toString(q.format), q.vertices, q.targets, q.maxError, q.relativeToDiagonal);
    }
    for (const Skipped& s : run.skipped) {
        std::printf("skipped %s: %s\n",
                    describeConfig(
                        *std::find_if(std::begin(kBenchPaths), std::end(kBenchPaths),
                                      [&](MorphPath p) { return s.path == render::toString(p); }),
                        s.vertices, s.targets, s.density, s.format)
                        .c_str(),
                    s.reason.c_str());
    }
}

// median_ms against N on log-log axes: one panel per (K, active, density), one line per path
// (and format, for the GPU paths run in several).
Image plotImage(const BenchRun& run) {
    std::set<uint32_t> ns;
    for (const Record& r : run.records) {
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
    for (const Record& r : run.records) {
        const std::string label = runsOnF32Only(r.path) ? render::toString(r.path)
                                                        : std::string(render::toString(r.path)) +
                                                              " " + toString(r.format);
        appendUnique(seriesOrder, label);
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

}  // namespace

void BenchCommand::addOptions(CLI::App* command) {
    source.add(command, SourceOptions::Timing::TimeOrFrames, SourceOptions::Input::Optional);
    mVertices = command
                    ->add_option("--vertices", mVerticesText,
                                 "Generated meshes: vertex counts N, e.g. 1000,1e6")
                    ->type_name("N,..")
                    ->capture_default_str();
    mTargets = command->add_option("--targets", mTargetsText, "Generated meshes: target counts K")
                   ->type_name("K,..")
                   ->capture_default_str();
    mActive = command
                  ->add_option("--active", mActiveText,
                               "Generated meshes: targets with a nonzero weight (default: all K; "
                               "values above K are skipped for that K)")
                  ->type_name("A,..");
    mDensity = command
                   ->add_option("--density", mDensityText,
                                "Generated meshes: fraction of the vertices each target moves, a "
                                "contiguous band, in (0, 1]")
                   ->type_name("D,..")
                   ->capture_default_str();
    mDeltaFormat =
        command
            ->add_option(
                "--delta-format", mDeltaFormatText,
                "How vertex and compute store the deltas: f32, f16, snorm16 (cpu, seed and "
                "unmorphed always run once, with f32; bench FILE without it: as the file "
                "keeps them)")
            ->type_name("F,..")
            ->capture_default_str();
    command
        ->add_option("--paths", mPathsText,
                     "seed (the lecture's scalar loop on the CPU), cpu (the reference CPU "
                     "path), vertex, compute, unmorphed (the draw without a morph: the floor)")
        ->type_name("P,..")
        ->capture_default_str();
    command->add_flag("--quiet", quiet, "No progress line on the terminal");
    command
        ->add_option("--repeat", repeat,
                     "Measured frames per configuration, after " + std::to_string(kWarmupFrames) +
                         " warm-up frames")
        ->check(CLI::Range(1u, kMaxFrames))
        ->type_name("N")
        ->capture_default_str();
    command
        ->add_option("--size", mSizeText,
                     "Image size: small, so fragment work and the read-back stay small next to "
                     "the morph being measured")
        ->type_name("WxH")
        ->capture_default_str();
    command->add_option("--json", jsonPath, "Write the results as JSON")->type_name("FILE.json");
    command->add_option("--csv", csvPath, "Write the results as CSV")->type_name("FILE.csv");
    command->add_option("--plot", plotPath, "Plot median_ms against N, log-log, per path")
        ->type_name("FILE.png");
}

bool BenchCommand::finish(std::string* error) {
    deltaFormatsGiven = mDeltaFormat->count() > 0;
    if (!source.finish(error) ||
        !parseSize(mSizeText, render::kMaxImageSide, &width, &height, error) ||
        !parseCounts("--vertices", mVerticesText, kMinBenchVertices, kMaxBenchVertices,
                     &vertexCounts, error) ||
        !parseCounts("--targets", mTargetsText, 1, kMaxBenchTargets, &targetCounts, error) ||
        (mActive->count() > 0 &&
         !parseCounts("--active", mActiveText, 1, kMaxBenchTargets, &activeCounts, error)) ||
        !parseDensities(mDensityText, &densities, error) ||
        !parseFormats(mDeltaFormatText, &deltaFormats, error) ||
        !parsePaths(mPathsText, &paths, error) || !checkOutputFolder("--json", jsonPath, error) ||
        !checkOutputFolder("--csv", csvPath, error) ||
        !checkOutputFolder("--plot", plotPath, error)) {
        return false;
    }
    if (!plotPath.empty() && !isPngPath(plotPath)) {
        *error = "--plot " + plotPath + ": expected a FILE.png";
        return false;
    }
    const SourceArgs& args = source.args;
    if (!args.path.empty()) {
        for (const CLI::Option* option : {mVertices, mTargets, mActive, mDensity}) {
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

int runBench(const DeviceOptions& device, const BenchCommand& command) {
    std::string error;
    vk::ContextOptions contextOptions;
    contextOptions.validation = device.validation;
    contextOptions.gpuIndex = device.gpuIndex;
    std::optional<Session> session(Session{});
    session->context = vk::Context::createHeadless(contextOptions, &error);
    if (!session->context) {
        printError(error);
        return error.rfind("--gpu", 0) == 0 ? kExitUsage : kExitFailure;
    }
    BenchRun run{command, *session->context};
    const TriadResult triad = measureTriadBandwidth(defaultTriadArrayBytes(), kTriadPasses);
    run.bandwidthGbs = triad.gigabytesPerSecond;

    int exitCode = kExitOk;
    if (command.source.args.path.empty()) {
        runGenerated(run);
    } else {
        exitCode = runFile(run);
    }
    if (interrupted()) {
        return closeSession(session, reportInterrupt("no results written (a partial sweep is no "
                                                     "measurement)"));
    }
    if (exitCode == kExitOk) {
        fillSpeedups(run.records);
        printTable(run, triad);
        if ((!command.jsonPath.empty() &&
             !io::writeFileAtomically(command.jsonPath, jsonText(run, triad), &error)) ||
            (!command.csvPath.empty() &&
             !io::writeFileAtomically(command.csvPath, csvText(run), &error)) ||
            (!command.plotPath.empty() &&
             !io::writePng(command.plotPath, plotImage(run), &error))) {
            printError(error);
            exitCode = kExitFailure;
        }
    }
    return closeSession(session, exitCode);
}

}  // namespace morph::app
