// --json: the results with everything a reader needs to interpret them, so a result file
// explains itself.
#include <nlohmann/json.hpp>

#include "bench/bench_reports.h"

namespace morph::bench {

namespace {

using Json = nlohmann::ordered_json;

// The definitions of bench/bench_record.h, in the words the JSON carries.
Json definitionsJson(bool timestamps) {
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
        {"device_copy_gbs",
         "the device's roofline, in the same run: a compute kernel that reads the neutral "
         "vertices and the active deltas of the GPU configuration at the largest N through "
         "the uniform texel buffers the compute morph reads, and writes the vertices into a "
         "storage buffer, with no arithmetic (XOR of the raw words); its bytes / its median "
         "dispatch time"},
        {"device_fraction",
         "effective_gbs / device_copy_gbs, for vertex and compute; null elsewhere"},
        {"overhead_ms",
         "wall_median_ms - the unmorphed path's wall_median_ms at the same vertices, "
         "targets, active_targets and density; null without an unmorphed run"},
    };
}

Json valueJson(const RecordValue& value) {
    return std::visit(
        [](const auto& v) -> Json {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::optional<double>>) {
                return v ? Json(*v) : Json();
            } else {
                return Json(v);
            }
        },
        value);
}

Json recordJson(const Record& record) {
    Json j;
    for (const RecordField& field : recordFields(record)) {
        j[field.key] = valueJson(field.value);
    }
    return j;
}

Json inputJson(const BenchInput& input) {
    Json j = {{"file", input.file}, {"kind", input.kind}, {"instances", input.instances}};
    Json frames = Json::array();
    for (const app::FrameInput& frame : input.frames) {
        Json weights = Json::array();
        for (const std::vector<float>& w : frame.weights) {
            weights.push_back(w);
        }
        Json models = Json::array();
        for (const glm::mat4& m : frame.models) {
            std::vector<float> values(&m[0][0], &m[0][0] + 16);
            models.push_back(values);
        }
        frames.push_back({{"time", frame.time}, {"weights", weights}, {"models", models}});
    }
    j["frames"] = frames;
    return j;
}

}  // namespace

std::string jsonText(const BenchResults& results) {
    Json root;
    root["device"] = results.device;
    root["driver"] = results.driver;
    root["bandwidth_gbs"] = results.bandwidthGbs;
    root["bandwidth"] = {{"method", "STREAM triad a[i] = b[i] + s*c[i], best of " +
                                        std::to_string(kTriadPasses) + " passes"},
                         {"array_mib", results.triad.arrayBytes >> 20},
                         {"threads", results.triad.threads}};
    if (results.deviceCopy) {
        const render::DeviceCopyResult& copy = *results.deviceCopy;
        root["device_copy_gbs"] = copy.gigabytesPerSecond;
        root["device_copy"] = {{"vertices", copy.vertices},
                               {"terms", copy.terms},
                               {"delta_format", toString(copy.format)},
                               {"bytes", copy.bytes},
                               {"median_ms", copy.medianMs},
                               {"timestamps", copy.timestamps}};
    } else {
        root["device_copy_gbs"] = nullptr;
        if (!results.deviceCopyError.empty()) {
            root["device_copy"] = {{"error", results.deviceCopyError}};
        }
    }
    root["timestamps"] = results.timestamps;
    root["size"] = std::to_string(results.width) + "x" + std::to_string(results.height);
    root["repeat"] = results.repeat;
    root["warmup"] = kWarmupFrames;
    root["definitions"] = definitionsJson(results.timestamps);
    if (results.input) {
        root["input"] = inputJson(*results.input);
    }
    Json records = Json::array();
    for (const Record& record : results.records) {
        records.push_back(recordJson(record));
    }
    root["results"] = records;
    Json skipped = Json::array();
    for (const Skipped& s : results.skipped) {
        skipped.push_back({{"path", toString(s.path)},
                           {"vertices", s.vertices},
                           {"targets", s.targets},
                           {"density", s.density},
                           {"delta_format", toString(s.format)},
                           {"reason", s.reason}});
    }
    root["skipped"] = skipped;
    Json quantization = Json::array();
    for (const QuantizationNote& q : results.quantization) {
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

}  // namespace morph::bench
