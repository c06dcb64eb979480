#include "bench/measure.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include <glm/geometric.hpp>

#include "app/interrupt.h"
#include "core/morph.h"

namespace morph::bench {

render::RendererOptions benchRendererOptions(const BenchCommand& command, BenchPath path) {
    render::RendererOptions options;
    options.width = command.width;
    options.height = command.height;
    options.multisample = false;
    switch (path) {
        case BenchPath::Seed:
            options.path = render::MorphPath::Cpu;
            options.hostBlend = &blendSeed;
            break;
        case BenchPath::Cpu:
            options.path = render::MorphPath::Cpu;
            break;
        case BenchPath::Vertex:
            options.path = render::MorphPath::Vertex;
            break;
        case BenchPath::Compute:
            options.path = render::MorphPath::Compute;
            break;
        case BenchPath::Unmorphed:
            options.morph = false;
            break;
    }
    return options;
}

std::vector<DeltaFormat> meshFormats(const BenchCommand& command) {
    std::vector<DeltaFormat> formats = command.deltaFormats;
    const bool f32Paths = std::any_of(command.paths.begin(), command.paths.end(), runsOnF32Only);
    if (f32Paths && std::find(formats.begin(), formats.end(), DeltaFormat::F32) == formats.end()) {
        formats.insert(formats.begin(), DeltaFormat::F32);
    }
    return formats;
}

bool pathRunsInFormat(const BenchCommand& command, BenchPath path, DeltaFormat format) {
    if (runsOnF32Only(path)) {
        return format == DeltaFormat::F32;
    }
    return std::find(command.deltaFormats.begin(), command.deltaFormats.end(), format) !=
           command.deltaFormats.end();
}

size_t runsPerMesh(const BenchCommand& command) {
    size_t runs = 0;
    for (DeltaFormat format : meshFormats(command)) {
        for (BenchPath path : command.paths) {
            runs += pathRunsInFormat(command, path, format) ? 1 : 0;
        }
    }
    return runs;
}

uint32_t smallestDeviceStore(const BenchCommand& command) {
    uint32_t smallest = 0;
    for (BenchPath path : command.paths) {
        for (DeltaFormat format : command.deltaFormats) {
            if (!runsOnF32Only(path)) {
                const uint32_t bytes = storedDeltaBytes(format);
                smallest = smallest == 0 ? bytes : std::min(smallest, bytes);
            }
        }
    }
    return smallest;
}

void measureRoofline(BenchRun& run) {
    const Record* largest = nullptr;
    auto key = [](const Record& r) {
        return std::make_tuple(r.vertices, r.path == BenchPath::Compute,
                               uint64_t{r.active} * storedDeltaBytes(r.format));
    };
    for (const Record& r : run.results.records) {
        if ((r.path == BenchPath::Compute || r.path == BenchPath::Vertex) &&
            (!largest || key(r) > key(*largest))) {
            largest = &r;
        }
    }
    if (largest) {
        run.results.deviceCopy = render::measureDeviceCopy(
            run.context, largest->vertices, largest->active, largest->format, run.command.repeat,
            &run.results.deviceCopyError);
    }
}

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

namespace {

double morphMs(BenchPath path, const render::FrameTimings& timings, double wallMs) {
    switch (path) {
        case BenchPath::Seed:
        case BenchPath::Cpu:
            return timings.hostMorphMs;
        case BenchPath::Compute:
            return timings.gpuMorphMs.value_or(wallMs);
        case BenchPath::Vertex:
        case BenchPath::Unmorphed:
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

}  // namespace

Timings measure(render::MorphRenderer& renderer, BenchPath path,
                const std::vector<std::vector<render::InstanceFrame>>& frames, uint32_t repeat) {
    Image image;  // reused: the measured loop allocates nothing per frame
    std::vector<double> morph;
    std::vector<double> wall;
    morph.reserve(repeat);
    wall.reserve(repeat);
    // An interrupt ends the measurement at the next frame; runBench then writes nothing.
    for (uint32_t i = 0; i < kWarmupFrames + repeat && !app::interrupted(); ++i) {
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

Record makeRecord(BenchPath path, DeltaFormat format, const Timings& timings, const FrameWork& work,
                  double bandwidthGbs) {
    Record record;
    record.path = path;
    record.format = format;
    record.medianMs = timings.medianMs;
    record.p95Ms = timings.p95Ms;
    record.wallMedianMs = timings.wallMedianMs;
    const double seconds = timings.medianMs * 1e-3;
    record.updatesPerS = seconds > 0.0 ? work.updates / seconds : 0.0;
    record.effectiveGbs = seconds > 0.0 ? work.bytes / seconds / 1e9 : 0.0;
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

}  // namespace morph::bench
