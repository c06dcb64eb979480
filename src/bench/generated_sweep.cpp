// bench without FILE: generated grid meshes (core/bench_mesh.h) swept over every N, K, density
// and delta format asked for, each measured on every path at every active-target count.
#include <cmath>
#include <utility>

#include "bench/measure.h"
#include "bench/stream_bandwidth.h"
#include "core/bench_mesh.h"

namespace morph::bench {

namespace {

// Distinct weight sets a generated run cycles through, so no frame repeats the last one's.
constexpr uint32_t kDistinctFrames = 8;

// One generated mesh of the sweep.
struct SweepMesh {
    uint32_t n = 0;
    uint32_t k = 0;
    double density = 1.0;
};

// Weights per active-target count, in --active order: the first `active` targets move, each
// frame a little differently; the rest stay at zero (the renderer's active list skips them, seed
// does not).
using WeightSets = std::vector<std::pair<uint32_t, std::vector<std::vector<float>>>>;

// The --active values that fit K (all K without --active).
std::vector<uint32_t> activeCounts(const BenchCommand& command, uint32_t k) {
    std::vector<uint32_t> actives;
    if (command.activeCounts.empty()) {
        actives = {k};
    }
    for (uint32_t a : command.activeCounts) {
        if (a <= k) {
            actives.push_back(a);
        }
    }
    return actives;
}

WeightSets weightSets(std::span<const uint32_t> actives, uint32_t k) {
    WeightSets sets;
    for (uint32_t active : actives) {
        sets.push_back({active, {}});
        std::vector<std::vector<float>>& frames = sets.back().second;
        for (uint32_t f = 0; f < kDistinctFrames; ++f) {
            std::vector<float> w(k, 0.0f);
            for (uint32_t t = 0; t < active; ++t) {
                w[t] = 0.25f + 0.25f * (1.0f + std::sin(0.7f * static_cast<float>(f) +
                                                        1.3f * static_cast<float>(t)));
            }
            frames.push_back(std::move(w));
        }
    }
    return sets;
}

// Why the mesh cannot be measured at all, or empty: the renderer's own limits first (its reason
// names the device limit), then the host memory the mesh and, for a 16-bit format, its quantized
// copy need together.
std::string whyNotMeasurable(const BenchRun& run, const BenchMeshSpec& spec,
                             std::span<const DeltaFormat> formats) {
    std::string reason;
    // The smallest store the GPU paths will try: a larger one that does not fit is skipped
    // when its renderer refuses it.
    if (!render::MorphRenderer::checkDeviceLimits(run.context, spec.vertices, spec.targets,
                                                  smallestDeviceStore(run.command), &reason)) {
        return reason;
    }
    const uint64_t hostBytes =
        benchMeshBytes(spec) * (formats.size() > 1 || formats[0] != DeltaFormat::F32 ? 2 : 1);
    const uint64_t available = availableHostMemoryBytes();
    if (available > 0 && hostBytes > available / 10 * 8) {
        return "the generated mesh needs " + std::to_string(hostBytes >> 20) +
               " MiB of host memory, more than 80% of the " + std::to_string(available >> 20) +
               " MiB available";
    }
    return {};
}

// Every path of every format skipped for `reason`, each counted as done.
void skipMesh(BenchRun& run, Progress& progress, const SweepMesh& mesh,
              std::span<const DeltaFormat> formats, const std::string& reason) {
    for (DeltaFormat format : formats) {
        for (BenchPath path : run.command.paths) {
            if (pathRunsInFormat(run.command, path, format)) {
                run.results.skipped.push_back({path, mesh.n, mesh.k, mesh.density, format, reason});
                progress.step(describeConfig(path, mesh.n, mesh.k, mesh.density, format));
            }
        }
    }
}

// One path on one mesh in one format, at every active-target count.
void measurePath(BenchRun& run, Progress& progress, const SweepMesh& config, const MorphMesh& mesh,
                 const MeshTraffic& traffic, BenchPath path, DeltaFormat format,
                 const WeightSets& sets) {
    progress.step(describeConfig(path, config.n, config.k, config.density, format));
    std::string error;
    std::unique_ptr<render::MorphRenderer> renderer = render::MorphRenderer::create(
        run.context, mesh, benchRendererOptions(run.command, path), &error);
    if (!renderer) {
        run.results.skipped.push_back({path, config.n, config.k, config.density, format, error});
        return;
    }
    run.results.timestamps = run.results.timestamps && renderer->hasTimestamps();
    const MeshTraffic* const trafficOf[] = {&traffic};
    for (const auto& [active, weights] : sets) {
        std::vector<std::vector<render::InstanceFrame>> frames;
        for (const std::vector<float>& w : weights) {
            frames.push_back({render::InstanceFrame{w, glm::mat4(1.0f)}});
        }
        const Timings timings = measure(*renderer, path, frames, run.command.repeat);
        // Every set has `active` nonzero weights, so one stands for all.
        const std::span<const float> frameWeights[] = {weights.front()};
        const FrameWork work = frameWork(trafficOf, frameWeights, format);
        Record record = makeRecord(path, format, timings, work, run.results.bandwidthGbs);
        record.vertices = config.n;
        record.targets = config.k;
        record.active = active;
        record.density = config.density;
        run.results.records.push_back(record);
    }
}

// The mesh in one format (quantized from the f32 base where it is another), on every path that
// runs in that format.
void measureFormat(BenchRun& run, Progress& progress, const SweepMesh& config,
                   const MorphMesh& base, DeltaFormat format, const WeightSets& sets) {
    MorphMesh quantized;
    const MorphMesh* mesh = &base;
    if (format != DeltaFormat::F32) {
        quantized = base;
        std::string error;
        if (!quantizeDeltas(quantized, format, &error)) {
            for (BenchPath path : run.command.paths) {
                if (pathRunsInFormat(run.command, path, format)) {
                    run.results.skipped.push_back(
                        {path, config.n, config.k, config.density, format, error});
                }
            }
            return;
        }
        const double maxError = maxPositionDeltaError(base, quantized);
        const float diagonal = boundsDiagonal(base);
        run.results.quantization.push_back({config.n, config.k, config.density, format, maxError,
                                            diagonal > 0.0f ? maxError / diagonal : 0.0});
        mesh = &quantized;
    }
    const MeshTraffic traffic = meshTraffic(*mesh);
    for (BenchPath path : run.command.paths) {
        if (pathRunsInFormat(run.command, path, format)) {
            measurePath(run, progress, config, *mesh, traffic, path, format, sets);
        }
    }
}

}  // namespace

void runGenerated(BenchRun& run) {
    const BenchCommand& command = run.command;
    Progress progress(command.vertexCounts.size() * command.targetCounts.size() *
                          command.densities.size() * runsPerMesh(command),
                      command);
    const std::vector<DeltaFormat> formats = meshFormats(command);
    for (uint32_t n : command.vertexCounts) {
        for (uint32_t k : command.targetCounts) {
            const std::vector<uint32_t> actives = activeCounts(command, k);
            for (double density : command.densities) {
                if (actives.empty()) {
                    continue;  // every --active value exceeds this K
                }
                const SweepMesh config{n, k, density};
                const BenchMeshSpec spec{n, k, density, 0x5EEDull + n * 31ull + k};
                if (const std::string reason = whyNotMeasurable(run, spec, formats);
                    !reason.empty()) {
                    skipMesh(run, progress, config, formats, reason);
                    continue;
                }
                const MorphMesh base = makeBenchMesh(spec);
                const WeightSets sets = weightSets(actives, k);
                for (DeltaFormat format : formats) {
                    measureFormat(run, progress, config, base, format, sets);
                }
            }
        }
    }
}

}  // namespace morph::bench
