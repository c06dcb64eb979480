// The text reports: --csv and the table on standard output.
#include <cstdio>

#include "bench/bench_reports.h"

namespace morph::bench {

namespace {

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

std::string csvValue(const RecordValue& value) {
    char text[64] = "";
    if (const std::string* s = std::get_if<std::string>(&value)) {
        return csvField(*s);
    }
    if (const uint32_t* count = std::get_if<uint32_t>(&value)) {
        std::snprintf(text, sizeof(text), "%u", *count);
    } else if (const double* number = std::get_if<double>(&value)) {
        std::snprintf(text, sizeof(text), "%.9g", *number);
    } else if (const auto* maybe = std::get_if<std::optional<double>>(&value); maybe && *maybe) {
        std::snprintf(text, sizeof(text), "%.9g", **maybe);
    }
    return text;
}

}  // namespace

std::string csvText(const BenchResults& results) {
    std::string text = "device,driver";
    for (const RecordField& field : recordFields(Record{})) {
        text += std::string(",") + field.key;
    }
    text += "\n";
    const std::string prefix = csvField(results.device) + "," + csvField(results.driver);
    for (const Record& record : results.records) {
        text += prefix;
        for (const RecordField& field : recordFields(record)) {
            text += "," + csvValue(field.value);
        }
        text += "\n";
    }
    return text;
}

void printTable(const BenchResults& results) {
    std::printf("vkmorph bench on %s (driver %s), %ux%u, %u frames after %u warm-up\n",
                results.device.c_str(), results.driver.c_str(), results.width, results.height,
                results.repeat, kWarmupFrames);
    std::printf("memory bandwidth: %.2f GB/s (STREAM triad, %u threads, 3 x %llu MiB)\n",
                results.bandwidthGbs, results.triad.threads,
                static_cast<unsigned long long>(results.triad.arrayBytes >> 20));
    if (results.deviceCopy) {
        const render::DeviceCopyResult& copy = *results.deviceCopy;
        std::printf(
            "device copy: %.2f GB/s (%u vertices x %u %s terms through texel buffers, "
            "%.3f ms)\n",
            copy.gigabytesPerSecond, copy.vertices, copy.terms, toString(copy.format),
            copy.medianMs);
    } else if (!results.deviceCopyError.empty()) {
        std::printf("device copy: not measured: %s\n", results.deviceCopyError.c_str());
    }
    std::printf("median/p95: %s; cpu and seed: host blend time\n",
                results.timestamps ? "GPU timestamps (compute: dispatch; vertex, unmorphed: draw)"
                                   : "no GPU timestamps on this device: GPU paths use wall time");
    std::printf("%-9s %9s %5s %6s %7s %-7s %10s %10s %10s %10s %8s %6s %8s %6s %9s\n", "path", "N",
                "K", "active", "density", "format", "median_ms", "p95_ms", "wall_ms", "Mupdates/s",
                "eff_GB/s", "%bw", "vs_seed", "%dev", "over_ms");
    for (const Record& r : results.records) {
        char speedup[32] = "-";
        if (r.speedupVsSeed) {
            std::snprintf(speedup, sizeof(speedup), "%.2fx", *r.speedupVsSeed);
        }
        char device[32] = "-";
        if (r.deviceFraction) {
            std::snprintf(device, sizeof(device), "%.1f%%", 100.0 * *r.deviceFraction);
        }
        char overhead[32] = "-";
        if (r.overheadMs) {
            std::snprintf(overhead, sizeof(overhead), "%.3f", *r.overheadMs);
        }
        std::printf(
            "%-9s %9u %5u %6u %7.3g %-7s %10.4f %10.4f %10.4f %10.2f %8.2f %5.1f%% %8s %6s %9s\n",
            toString(r.path), r.vertices, r.targets, r.active, r.density, toString(r.format),
            r.medianMs, r.p95Ms, r.wallMedianMs, r.updatesPerS / 1e6, r.effectiveGbs,
            100.0 * r.bandwidthFraction, speedup, device, overhead);
    }
    for (const QuantizationNote& q : results.quantization) {
        std::printf(
            "%s deltas (N=%u K=%u): max position error %.3g, %.3g of the bounding-box "
            "diagonal\n",
            toString(q.format), q.vertices, q.targets, q.maxError, q.relativeToDiagonal);
    }
    for (const Skipped& s : results.skipped) {
        std::printf("skipped %s: %s\n",
                    describeConfig(s.path, s.vertices, s.targets, s.density, s.format).c_str(),
                    s.reason.c_str());
    }
}

}  // namespace morph::bench
