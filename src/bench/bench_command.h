// `vkmorph bench`: per-frame times of every morph path over a sweep of generated meshes (N
// vertices, K targets, active targets, delta density, delta format), or over an input FILE's
// frames; bench/bench_record.h defines every reported number.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/device_options.h"
#include "app/morph_source.h"
#include "core/delta_format.h"

namespace morph::bench {

// What bench measures: render's three morph paths, and two of its own, its baseline and its
// floor: seed, the lecture's scalar loop on the CPU (morph::blendSeed), uploaded and drawn as cpu
// is; and unmorphed, the neutral mesh drawn with no morph at all.
enum class BenchPath { Seed, Cpu, Vertex, Compute, Unmorphed };
inline constexpr BenchPath kBenchPaths[] = {BenchPath::Seed, BenchPath::Cpu, BenchPath::Vertex,
                                            BenchPath::Compute, BenchPath::Unmorphed};

// "seed", "cpu", "vertex", "compute", "unmorphed": the names of --paths and of the reports.
const char* toString(BenchPath path);
std::optional<BenchPath> parseBenchPath(std::string_view name);
// "seed, cpu, vertex, compute, unmorphed", for messages.
std::string benchPathNames();
// cpu and seed blend f32, unmorphed reads no deltas: they run with the f32 mesh only.
bool runsOnF32Only(BenchPath path);

// Frames drawn before measuring: pipelines, caches and lavapipe's JIT settle in these.
inline constexpr uint32_t kWarmupFrames = 3;
// The generated sweep's bounds (core/bench_mesh.h has the smallest N).
inline constexpr uint32_t kMaxBenchVertices = 1000000000;
inline constexpr uint32_t kMaxBenchTargets = 4096;

struct BenchCommand {
    app::SourceArgs source;  // path empty: the generated sweep
    std::vector<uint32_t> vertexCounts;
    std::vector<uint32_t> targetCounts;
    std::vector<uint32_t> activeCounts;  // empty: all K
    std::vector<double> densities;
    std::vector<DeltaFormat> deltaFormats;
    bool deltaFormatsGiven = false;  // --delta-format was given (else FILE: the file's format)
    std::vector<BenchPath> paths;
    uint32_t repeat = 20;
    uint32_t width = 64;
    uint32_t height = 64;
    std::string jsonPath;
    std::string csvPath;
    std::string plotPath;
    bool quiet = false;  // --quiet: no progress line
};

int runBench(const app::DeviceOptions& device, const BenchCommand& command);

}  // namespace morph::bench
