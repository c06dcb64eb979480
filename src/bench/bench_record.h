// What `vkmorph bench` measured, as its reports (bench/bench_reports.h) write it.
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
//                      measured in the same run (bench/stream_bandwidth.h).
//   speedup_vs_seed    seed's median_ms / this median_ms for the same N, K, active and density;
//                      null where seed was not run.
//   device_fraction    effective_gbs / device_copy_gbs (vertex and compute; null elsewhere):
//                      device_copy_gbs is the device's own roofline, measured in the same run by
//                      render::measureDeviceCopy, a kernel that moves the bytes of the compute
//                      morph at the largest N through the same views with no arithmetic.
//   overhead_ms        wall_median_ms - the unmorphed path's wall_median_ms at the same N, K,
//                      active and density: what the morph adds to a frame; null without an
//                      unmorphed run.
// cpu and seed blend the f32 deltas, and unmorphed reads none, so those three run once per
// (N, K, active, density) with delta_format "f32"; vertex and compute run per format.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "app/morph_source.h"
#include "bench/bench_command.h"
#include "bench/stream_bandwidth.h"
#include "core/delta_format.h"
#include "render/device_copy.h"

namespace morph::bench {

// The STREAM triad's passes; the best one counts.
inline constexpr uint32_t kTriadPasses = 5;

// One measured configuration: a row of the results.
struct Record {
    BenchPath path = BenchPath::Vertex;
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
    std::optional<double> deviceFraction;
    std::optional<double> overheadMs;
};

// A record's value under one key: text, a count, a number, or a number that may be missing
// (JSON null, an empty CSV field).
using RecordValue = std::variant<std::string, uint32_t, double, std::optional<double>>;
struct RecordField {
    const char* key;
    RecordValue value;
};

// The record's fields in report order, under their JSON keys, which are also the CSV columns:
// both writers read this one list, so a field added here appears in both.
std::vector<RecordField> recordFields(const Record& record);

// A configuration that could not run, and why (a device limit, memory, a format).
struct Skipped {
    BenchPath path = BenchPath::Vertex;
    uint32_t vertices = 0;
    uint32_t targets = 0;
    double density = 1.0;
    DeltaFormat format = DeltaFormat::F32;
    std::string reason;
};

// What storing the deltas in 16 bits costs in accuracy, per quantized mesh.
struct QuantizationNote {
    uint32_t vertices = 0;
    uint32_t targets = 0;
    double density = 1.0;
    DeltaFormat format = DeltaFormat::F32;
    double maxError = 0.0;
    double relativeToDiagonal = 0.0;
};

// bench FILE: what was measured, the frames as drawn.
struct BenchInput {
    std::string file;
    std::string kind;  // app::describe of the input's kind
    size_t instances = 0;
    std::vector<app::FrameInput> frames;
};

// Everything a report writes: the machine, how it was measured, and the results.
struct BenchResults {
    std::string device;
    std::string driver;
    double bandwidthGbs = 0.0;
    TriadResult triad;
    bool timestamps = true;  // every renderer measured had GPU timestamps
    uint32_t width = 0;
    uint32_t height = 0;
    uint32_t repeat = 0;
    std::vector<Record> records;
    std::vector<Skipped> skipped;
    std::vector<QuantizationNote> quantization;
    std::optional<BenchInput> input;
    // The roofline (device_copy_gbs), or why there is none where a GPU path ran.
    std::optional<render::DeviceCopyResult> deviceCopy;
    std::string deviceCopyError;
};

// "vertex N=1000 K=8 density=0.5 f16": a configuration, for the progress line and the table.
std::string describeConfig(BenchPath path, uint32_t n, uint32_t k, double density,
                           DeltaFormat format);

// speedup_vs_seed of every record that has a seed record at the same N, K, active and density.
void fillSpeedups(std::vector<Record>& records);
// device_fraction (against results.deviceCopy) and overhead_ms (against the unmorphed record at
// the same N, K, active and density) of every record.
void fillFractions(BenchResults& results);

}  // namespace morph::bench
