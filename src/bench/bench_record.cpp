#include "bench/bench_record.h"

#include <cstdio>

namespace morph::bench {

std::vector<RecordField> recordFields(const Record& r) {
    return {
        {"path", std::string(toString(r.path))},
        {"vertices", r.vertices},
        {"targets", r.targets},
        {"active_targets", r.active},
        {"density", r.density},
        {"delta_format", std::string(toString(r.format))},
        {"median_ms", r.medianMs},
        {"p95_ms", r.p95Ms},
        {"wall_median_ms", r.wallMedianMs},
        {"updates_per_s", r.updatesPerS},
        {"effective_gbs", r.effectiveGbs},
        {"bandwidth_fraction", r.bandwidthFraction},
        {"speedup_vs_seed", r.speedupVsSeed},
        {"device_fraction", r.deviceFraction},
        {"overhead_ms", r.overheadMs},
    };
}

std::string describeConfig(BenchPath path, uint32_t n, uint32_t k, double density,
                           DeltaFormat format) {
    char text[160];
    std::snprintf(text, sizeof(text), "%s N=%u K=%u density=%g %s", toString(path), n, k, density,
                  toString(format));
    return text;
}

void fillSpeedups(std::vector<Record>& records) {
    for (Record& record : records) {
        for (const Record& seed : records) {
            if (seed.path == BenchPath::Seed && seed.vertices == record.vertices &&
                seed.targets == record.targets && seed.active == record.active &&
                seed.density == record.density && record.medianMs > 0.0) {
                record.speedupVsSeed = seed.medianMs / record.medianMs;
            }
        }
    }
}

void fillFractions(BenchResults& results) {
    const double copyGbs = results.deviceCopy ? results.deviceCopy->gigabytesPerSecond : 0.0;
    for (Record& record : results.records) {
        if (copyGbs > 0.0 &&
            (record.path == BenchPath::Compute || record.path == BenchPath::Vertex)) {
            record.deviceFraction = record.effectiveGbs / copyGbs;
        }
        for (const Record& floor : results.records) {
            if (floor.path == BenchPath::Unmorphed && floor.vertices == record.vertices &&
                floor.targets == record.targets && floor.active == record.active &&
                floor.density == record.density) {
                record.overheadMs = record.wallMedianMs - floor.wallMedianMs;
            }
        }
    }
}

}  // namespace morph::bench
