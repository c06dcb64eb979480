// How bench measures one configuration: the renderer it draws with, the frames it times, the
// traffic a frame must move, and the record those make. Shared by the generated sweep
// (bench/generated_sweep.cpp) and bench FILE (bench/file_bench.cpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "app/progress.h"
#include "bench/bench_command.h"
#include "bench/bench_record.h"
#include "core/delta_format.h"
#include "core/mesh.h"
#include "render/morph_renderer.h"
#include "vk/context.h"

namespace morph::bench {

// A measurement in progress: what was asked, the device, and what has been measured so far.
struct BenchRun {
    const BenchCommand& command;
    const vk::Context& context;
    BenchResults results;
};

// The renderer of one path: render's own path, seed as the Cpu path with blendSeed for its host
// blend, unmorphed as a draw without a morph. One sample: MSAA adds fragment work and a resolve
// that no path's morph depends on.
render::RendererOptions benchRendererOptions(const BenchCommand& command, BenchPath path);

// The formats to build meshes in: the requested ones, plus f32 where cpu, seed or unmorphed
// run (they use f32 whatever --delta-format says).
std::vector<DeltaFormat> meshFormats(const BenchCommand& command);
bool pathRunsInFormat(const BenchCommand& command, BenchPath path, DeltaFormat format);
// The configurations measured per mesh: every path in each format it runs in.
size_t runsPerMesh(const BenchCommand& command);
// Bytes per delta of the smallest store a GPU path of the run keeps on the device; 0 when no
// path stores deltas there.
uint32_t smallestDeviceStore(const BenchCommand& command);

// The roofline: results.deviceCopy, the device copy of the bytes of the GPU configuration at the
// largest N that moves the most (compute's if it ran, else vertex's), with its active targets as
// dense terms; nothing where no GPU path ran.
void measureRoofline(BenchRun& run);

// What one frame must move, for effective_gbs and updates_per_s.
struct MeshTraffic {
    uint32_t vertices = 0;
    std::vector<uint64_t> nonzeroDeltas;  // per target: nonzero position + nonzero normal deltas
    uint64_t nonzeroPositions = 0;        // all targets, for the file's density
};
MeshTraffic meshTraffic(const MorphMesh& mesh);

struct FrameWork {
    double updates = 0.0;  // sum over instances of N * K_active
    double bytes = 0.0;
    uint32_t maxActive = 0;
};
FrameWork frameWork(std::span<const MeshTraffic* const> instances,
                    std::span<const std::span<const float>> weights, DeltaFormat format);

struct Timings {
    double medianMs = 0.0;
    double p95Ms = 0.0;
    double wallMedianMs = 0.0;
};

// Draws kWarmupFrames, then `repeat` measured frames, cycling through `frames`.
Timings measure(render::MorphRenderer& renderer, BenchPath path,
                const std::vector<std::vector<render::InstanceFrame>>& frames, uint32_t repeat);

// The record of a measured path: its timings with the rates the frame's work gives them. The
// caller sets the configuration (vertices, targets, active, density).
Record makeRecord(BenchPath path, DeltaFormat format, const Timings& timings, const FrameWork& work,
                  double bandwidthGbs);

// The length of the neutral mesh's bounding-box diagonal, which quantization errors are
// measured against.
float boundsDiagonal(const MorphMesh& mesh);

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
    app::ProgressLine mLine;
};

// The two ways to run: the generated sweep over command's N, K, active, density and formats,
// and bench FILE (command.source.path), which returns the exit status.
void runGenerated(BenchRun& run);
int runFile(BenchRun& run);

}  // namespace morph::bench
