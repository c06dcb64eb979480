// `vkmorph bench` through the real binary with --validation: the contract of its outputs (JSON
// keys, one record per configuration, CSV, plot), skipped configurations and bench FILE. No
// speed is asserted (benchmarks are not tests), but every derived figure is recomputed from the
// record's own fields by the formulas docs/USAGE.md states ("Benchmarks"), and the CSV is parsed
// back and compared with the JSON field by field. The triad runs on small arrays
// (VKMORPH_BENCH_TRIAD_MIB) to keep the tests quick.
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_gpu_support.h"

namespace morph::test {
namespace {

// Ordered: the test checks the record keys in their documented order.
using Json = nlohmann::ordered_json;

const std::vector<std::string> kRecordKeys = {
    "path",          "vertices",           "targets",         "active_targets",  "density",
    "delta_format",  "median_ms",          "p95_ms",          "wall_median_ms",  "updates_per_s",
    "effective_gbs", "bandwidth_fraction", "speedup_vs_seed", "device_fraction", "overhead_ms"};

// The triad's array size the tests ask for.
constexpr int kTriadMib = 16;

std::vector<std::string> keysOf(const Json& object) {
    std::vector<std::string> keys;
    for (const auto& item : object.items()) {
        keys.push_back(item.key());
    }
    return keys;
}

// |actual - expected| within `relative` of |expected|.
void expectRelativelyNear(double actual, double expected, double relative,
                          const std::string& what) {
    EXPECT_LE(std::fabs(actual - expected), relative * std::fabs(expected))
        << what << ": " << actual << " against " << expected;
}

// Bytes per stored position delta (core::storedDeltaBytes): 12 for f32, 8 for f16 and snorm16.
double storedDeltaBytes(const std::string& format) {
    return format == "f32" ? 12.0 : 8.0;
}

// One CSV line split into fields (RFC 4180: a quoted field may hold commas and doubled quotes).
std::vector<std::string> csvFields(const std::string& line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
            fields.back() += '"';
            ++i;
        } else if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            fields.emplace_back();
        } else {
            fields.back() += c;
        }
    }
    return fields;
}

class CliBenchTest : public CliGpuTest {
protected:
    RunResult bench(const std::vector<std::string>& args) {
        std::vector<std::string> all = {"--validation", "bench"};
        all.insert(all.end(), args.begin(), args.end());
        return runWithEnv({"VKMORPH_BENCH_TRIAD_MIB=" + std::to_string(kTriadMib)}, all);
    }

    static Json readJson(const fs::path& path) {
        return Json::parse(readFile(path), nullptr, /*allow_exceptions=*/false);
    }

    static void expectWellFormedRecords(const Json& root) {
        ASSERT_TRUE(root.is_object());
        EXPECT_TRUE(root["device"].is_string());
        EXPECT_FALSE(root["device"].get<std::string>().empty());
        EXPECT_TRUE(root["driver"].is_string());
        ASSERT_TRUE(root["bandwidth_gbs"].is_number());
        EXPECT_GT(root["bandwidth_gbs"].get<double>(), 0.0);
        ASSERT_TRUE(root["results"].is_array());
        for (const Json& record : root["results"]) {
            EXPECT_EQ(keysOf(record), kRecordKeys);
            for (const char* time : {"median_ms", "p95_ms", "wall_median_ms", "updates_per_s",
                                     "effective_gbs", "bandwidth_fraction"}) {
                ASSERT_TRUE(record[time].is_number()) << time << " in " << record.dump();
                const double value = record[time].get<double>();
                EXPECT_TRUE(std::isfinite(value) && value > 0.0) << time << " in " << record.dump();
            }
            EXPECT_GE(record["p95_ms"].get<double>(), record["median_ms"].get<double>());
        }
    }

    // device_fraction and overhead_ms as the record's own fields and the run's others give
    // them: effective_gbs / device_copy_gbs on the GPU paths (null elsewhere), and wall_median_ms
    // minus the unmorphed record's at the same vertices, targets, active targets and density
    // (null without one). Returns how many records had an overhead.
    static size_t expectDerivedFieldsRecomputed(const Json& root) {
        size_t overheads = 0;
        for (const Json& record : root["results"]) {
            SCOPED_TRACE(record.dump());
            const std::string path = record["path"].get<std::string>();
            if (path == "vertex" || path == "compute") {
                EXPECT_TRUE(root["device_copy_gbs"].is_number());
                EXPECT_TRUE(record["device_fraction"].is_number());
                EXPECT_DOUBLE_EQ(
                    record["device_fraction"].get<double>(),
                    record["effective_gbs"].get<double>() / root["device_copy_gbs"].get<double>());
            } else {
                EXPECT_TRUE(record["device_fraction"].is_null());
            }
            const Json* floor = nullptr;
            for (const Json& other : root["results"]) {
                if (other["path"] == "unmorphed" && other["vertices"] == record["vertices"] &&
                    other["targets"] == record["targets"] &&
                    other["active_targets"] == record["active_targets"] &&
                    other["density"] == record["density"]) {
                    floor = &other;
                }
            }
            if (!floor) {
                EXPECT_TRUE(record["overhead_ms"].is_null());
                continue;
            }
            ++overheads;
            EXPECT_TRUE(record["overhead_ms"].is_number());
            EXPECT_DOUBLE_EQ(
                record["overhead_ms"].get<double>(),
                record["wall_median_ms"].get<double>() - (*floor)["wall_median_ms"].get<double>());
        }
        return overheads;
    }

    // The derived figures against their definitions (docs/USAGE.md, "Benchmarks"), from the
    // record's own fields; `generated` for the sweep's grids, whose every target moves exactly
    // ceil(density N) vertices (position deltas only, never zero), so the bytes are known:
    //   updates_per_s      = N K_active / median
    //   effective_gbs      = (24 N + K_active ceil(d N) B + 24 N) / median / 1e9, B = 12 f32, 8
    //                        f16 / snorm16
    //   bandwidth_fraction = effective_gbs / bandwidth_gbs
    //   speedup_vs_seed    = seed's median / median at the same N, K, K_active and d; null
    //                        without that seed record.
    // JSON keeps doubles to the last bit, so only the order of the operations may differ.
    static void expectFiguresFollowTheirFormulas(const Json& root, bool generated) {
        const double bandwidth = root["bandwidth_gbs"].get<double>();
        for (const Json& record : root["results"]) {
            SCOPED_TRACE(record.dump());
            const double n = record["vertices"].get<double>();
            const double active = record["active_targets"].get<double>();
            const double density = record["density"].get<double>();
            const double seconds = record["median_ms"].get<double>() * 1e-3;
            const double effective = record["effective_gbs"].get<double>();
            if (generated) {
                expectRelativelyNear(record["updates_per_s"].get<double>(), n * active / seconds,
                                     1e-12, "updates_per_s");
                const double band = std::ceil(density * n);
                const double bytes =
                    48.0 * n +
                    active * band * storedDeltaBytes(record["delta_format"].get<std::string>());
                expectRelativelyNear(effective, bytes / seconds / 1e9, 1e-12, "effective_gbs");
            }
            expectRelativelyNear(record["bandwidth_fraction"].get<double>(), effective / bandwidth,
                                 1e-12, "bandwidth_fraction");
            const Json* seed = nullptr;
            for (const Json& other : root["results"]) {
                if (other["path"] == "seed" && other["vertices"] == record["vertices"] &&
                    other["targets"] == record["targets"] &&
                    other["active_targets"] == record["active_targets"] &&
                    other["density"] == record["density"]) {
                    seed = &other;
                }
            }
            if (seed == nullptr) {
                EXPECT_TRUE(record["speedup_vs_seed"].is_null());
            } else {
                ASSERT_TRUE(record["speedup_vs_seed"].is_number());
                expectRelativelyNear(
                    record["speedup_vs_seed"].get<double>(),
                    (*seed)["median_ms"].get<double>() / record["median_ms"].get<double>(), 1e-12,
                    "speedup_vs_seed");
            }
        }
    }

    // The CSV read back: the header, then one row per JSON record in the same order, every
    // field equal to the record's (numbers to the CSV's 9 significant digits; an empty
    // speedup_vs_seed where JSON has null), device and driver on every row.
    static void expectCsvMatchesJson(const std::string& csv, const Json& root) {
        std::istringstream lines(csv);
        std::string line;
        ASSERT_TRUE(std::getline(lines, line));
        std::vector<std::string> header = {"device", "driver"};
        header.insert(header.end(), kRecordKeys.begin(), kRecordKeys.end());
        EXPECT_EQ(csvFields(line), header);
        size_t row = 0;
        while (std::getline(lines, line)) {
            ASSERT_LT(row, root["results"].size()) << "more rows than records: " << line;
            const Json& record = root["results"][row++];
            const std::vector<std::string> fields = csvFields(line);
            ASSERT_EQ(fields.size(), header.size()) << line;
            EXPECT_EQ(fields[0], root["device"].get<std::string>());
            EXPECT_EQ(fields[1], root["driver"].get<std::string>());
            for (size_t k = 0; k < kRecordKeys.size(); ++k) {
                const Json& value = record[kRecordKeys[k]];
                const std::string& field = fields[2 + k];
                if (value.is_string()) {
                    EXPECT_EQ(field, value.get<std::string>()) << kRecordKeys[k];
                } else if (value.is_null()) {
                    EXPECT_EQ(field, "") << kRecordKeys[k];
                } else {
                    ASSERT_FALSE(field.empty()) << kRecordKeys[k];
                    expectRelativelyNear(std::stod(field), value.get<double>(), 1e-8,
                                         kRecordKeys[k] + " in row " + std::to_string(row));
                }
            }
        }
        EXPECT_EQ(row, root["results"].size());
    }

    // The keys around the records, with the values this run asked for.
    static void expectRunKeys(const Json& root, int repeat, bool file) {
        std::vector<std::string> keys = {"device", "driver", "bandwidth_gbs", "bandwidth"};
        // The roofline where a GPU path ran (device_copy holds why not, where it failed).
        if (root.contains("device_copy")) {
            keys.insert(keys.end(), {"device_copy_gbs", "device_copy"});
        } else {
            keys.push_back("device_copy_gbs");
        }
        keys.insert(keys.end(), {"timestamps", "size", "repeat", "warmup", "definitions"});
        if (file) {
            keys.push_back("input");
        }
        keys.insert(keys.end(), {"results", "skipped", "quantization"});
        EXPECT_EQ(keysOf(root), keys);
        EXPECT_EQ(keysOf(root["bandwidth"]),
                  (std::vector<std::string>{"method", "array_mib", "threads"}));
        EXPECT_EQ(root["bandwidth"]["array_mib"], kTriadMib);
        EXPECT_GE(root["bandwidth"]["threads"].get<int>(), 1);
        EXPECT_TRUE(root["timestamps"].is_boolean());
        EXPECT_EQ(root["size"], "64x64");
        EXPECT_EQ(root["repeat"], repeat);
        EXPECT_EQ(root["warmup"], 3);
        EXPECT_EQ(
            keysOf(root["definitions"]),
            (std::vector<std::string>{"median_ms", "p95_ms", "wall_median_ms", "updates_per_s",
                                      "effective_gbs", "bandwidth_fraction", "speedup_vs_seed",
                                      "device_copy_gbs", "device_fraction", "overhead_ms"}));
        for (const auto& item : root["definitions"].items()) {
            EXPECT_GT(item.value().get<std::string>().size(), 20u) << item.key();
        }
        for (const Json& skipped : root["skipped"]) {
            EXPECT_EQ(keysOf(skipped),
                      (std::vector<std::string>{"path", "vertices", "targets", "density",
                                                "delta_format", "reason"}));
        }
        for (const Json& note : root["quantization"]) {
            EXPECT_EQ(keysOf(note),
                      (std::vector<std::string>{"vertices", "targets", "density", "delta_format",
                                                "max_position_error", "relative_to_diagonal"}));
            EXPECT_NE(note["delta_format"], "f32");
        }
    }
};

TEST_F(CliBenchTest, smokeRunGivesOneWellFormedRecordPerConfiguration) {
    const fs::path json = mDir / "bench.json";
    const fs::path csv = mDir / "bench.csv";
    const fs::path plot = mDir / "bench.png";
    const RunResult r =
        bench({"--vertices", "1000,4e3", "--targets", "1,5", "--repeat", "2", "--delta-format",
               "f32,f16,snorm16", "--paths", "seed,cpu,vertex,compute,unmorphed", "--json",
               json.string(), "--csv", csv.string(), "--plot", plot.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // Progress goes to a terminal only; this stderr is a file.
    EXPECT_EQ(r.err, "");
    const Json root = readJson(json);
    expectWellFormedRecords(root);
    expectFiguresFollowTheirFormulas(root, true);
    expectRunKeys(root, 2, false);
    EXPECT_NE(r.out.find(root["device"].get<std::string>()), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("GB/s"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("max position error"), std::string::npos) << r.out;

    // Per (N, K): seed, cpu and unmorphed once with f32; vertex and compute per format.
    std::set<std::tuple<std::string, int, int, std::string>> expected;
    for (int n : {1000, 4000}) {
        for (int k : {1, 5}) {
            for (const char* path : {"seed", "cpu", "unmorphed"}) {
                expected.insert({path, n, k, "f32"});
            }
            for (const char* path : {"vertex", "compute"}) {
                for (const char* format : {"f32", "f16", "snorm16"}) {
                    expected.insert({path, n, k, format});
                }
            }
        }
    }
    std::set<std::tuple<std::string, int, int, std::string>> seen;
    for (const Json& record : root["results"]) {
        EXPECT_EQ(record["active_targets"], record["targets"]) << "default --active is all K";
        EXPECT_EQ(record["density"].get<double>(), 1.0);
        EXPECT_TRUE(record["speedup_vs_seed"].is_number()) << "seed ran: " << record.dump();
        EXPECT_TRUE(
            seen.insert({record["path"].get<std::string>(), record["vertices"].get<int>(),
                         record["targets"].get<int>(), record["delta_format"].get<std::string>()})
                .second)
            << "duplicate " << record.dump();
    }
    EXPECT_EQ(seen, expected);
    EXPECT_EQ(root["results"].size(), expected.size());
    EXPECT_EQ(expectDerivedFieldsRecomputed(root), expected.size());

    // The roofline: the compute configuration at the largest N that moves the most bytes, N =
    // 4000 with 5 f32 terms: 24 B of neutral and 24 B of output per vertex, 12 B per delta.
    const Json& copy = root["device_copy"];
    EXPECT_EQ(copy["vertices"], 4000);
    EXPECT_EQ(copy["terms"], 5);
    EXPECT_EQ(copy["delta_format"], "f32");
    EXPECT_EQ(copy["bytes"], 4000 * (48 + 5 * 12));
    EXPECT_DOUBLE_EQ(root["device_copy_gbs"].get<double>(),
                     copy["bytes"].get<double>() / (copy["median_ms"].get<double>() * 1e6));

    expectCsvMatchesJson(readFile(csv), root);
    const std::string png = readFile(plot);
    ASSERT_GE(png.size(), 8u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(CliBenchTest, activeAboveKIsSkippedAndSpeedupIsNullWithoutSeed) {
    const fs::path json = mDir / "bench.json";
    const RunResult r =
        bench({"--vertices", "1000", "--targets", "2,4", "--active", "1,3", "--density", "0.25",
               "--paths", "vertex", "--repeat", "1", "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Json root = readJson(json);
    expectWellFormedRecords(root);
    // No unmorphed run: no overhead; the roofline still measured for the vertex path.
    EXPECT_EQ(expectDerivedFieldsRecomputed(root), 0u);
    EXPECT_EQ(root["device_copy"]["terms"], 3);
    expectFiguresFollowTheirFormulas(root, true);
    std::set<std::pair<int, int>> seen;
    for (const Json& record : root["results"]) {
        EXPECT_TRUE(record["speedup_vs_seed"].is_null()) << record.dump();
        EXPECT_EQ(record["density"].get<double>(), 0.25);
        seen.insert({record["targets"].get<int>(), record["active_targets"].get<int>()});
    }
    EXPECT_EQ(seen, (std::set<std::pair<int, int>>{{2, 1}, {4, 1}, {4, 3}}));
}

TEST_F(CliBenchTest, everyFigureFollowsItsFormulaWithFewerActiveTargetsOnSparseTargets) {
    // K = 4 with 1 or 3 active, each target moving ceil(0.3333 N) = 334 of N = 1000 vertices (a
    // grid with a partial last row), in f32 and f16: N K, N K_active and the byte counts of the
    // two formats all differ, and seed ran, so every speed-up is a number.
    const fs::path json = mDir / "bench.json";
    const fs::path csv = mDir / "bench.csv";
    const RunResult r =
        bench({"--vertices", "1000", "--targets", "4", "--active", "1,3", "--density", "0.3333",
               "--paths", "seed,cpu,vertex,compute,unmorphed", "--delta-format", "f32,f16",
               "--repeat", "2", "--json", json.string(), "--csv", csv.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Json root = readJson(json);
    expectWellFormedRecords(root);
    expectRunKeys(root, 2, false);
    // seed, cpu and unmorphed in f32, vertex and compute in both formats, for each active count.
    ASSERT_EQ(root["results"].size(), 14u);
    for (const Json& record : root["results"]) {
        EXPECT_EQ(record["vertices"], 1000);
        EXPECT_EQ(record["targets"], 4);
        EXPECT_NE(record["active_targets"], record["targets"]);
        EXPECT_EQ(record["density"].get<double>(), 0.3333);
        EXPECT_TRUE(record["speedup_vs_seed"].is_number()) << record.dump();
    }
    expectFiguresFollowTheirFormulas(root, true);
    expectCsvMatchesJson(readFile(csv), root);
    // The f16 copy's quantization note: one, for this mesh, within what rounding to f16 can do
    // to the grid's deltas (half an ulp per component: 2^-15 on the lift, up to 0.1; 2^-18 on
    // the sway, under 0.01), and relative to the grid's diagonal, which is over 2.
    ASSERT_EQ(root["quantization"].size(), 1u);
    const Json& note = root["quantization"][0];
    EXPECT_EQ(note["vertices"], 1000);
    EXPECT_EQ(note["targets"], 4);
    EXPECT_EQ(note["density"].get<double>(), 0.3333);
    EXPECT_EQ(note["delta_format"], "f16");
    const double error = note["max_position_error"].get<double>();
    EXPECT_GT(error, 0.0);
    EXPECT_LE(error, std::hypot(std::ldexp(1.0, -15), std::ldexp(1.0, -18), std::ldexp(1.0, -18)));
    EXPECT_LT(note["relative_to_diagonal"].get<double>(), error / 2.0);
    EXPECT_TRUE(root["skipped"].empty()) << root["skipped"].dump();
}

TEST_F(CliBenchTest, configurationBeyondTheDeviceIsSkippedWithTheRenderersReason) {
    const fs::path json = mDir / "bench.json";
    // 1e6 vertices x 4096 targets: 4.1e9 position deltas, 49 GB, beyond the memory of any
    // device this runs on (and the texel views the shaders have); it must be skipped before the
    // mesh is built, for the one reason that cannot be worked around, memory, and the small one
    // still runs.
    const RunResult r = bench({"--vertices", "1000,1e6", "--targets", "4096", "--active", "1",
                               "--paths", "vertex", "--repeat", "1", "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Json root = readJson(json);
    expectWellFormedRecords(root);
    ASSERT_EQ(root["results"].size(), 1u);
    EXPECT_EQ(root["results"][0]["vertices"], 1000);
    ASSERT_EQ(root["skipped"].size(), 1u);
    EXPECT_EQ(root["skipped"][0]["vertices"], 1000000);
    const std::string reason = root["skipped"][0]["reason"].get<std::string>();
    EXPECT_EQ(reason.rfind("4096 targets x 1000000 vertices need ", 0), 0u) << reason;
    EXPECT_NE(reason.find(" bytes of device memory (49152000000 of deltas, "), std::string::npos)
        << reason;
    EXPECT_NE(reason.find("more than the "), std::string::npos) << reason;
    EXPECT_NE(r.out.find("skipped vertex N=1000000"), std::string::npos) << r.out;
}

TEST_F(CliBenchTest, benchFileMeasuresAnObjPoseSetAndAGltfAsset) {
    const fs::path json = mDir / "obj.json";
    const RunResult obj = bench({asset("blob_neutral.obj"), "--target", asset("blob_cube.obj"),
                                 "--target", asset("blob_star.obj"), "--frames", "4", "--repeat",
                                 "2", "--delta-format", "f32,snorm16", "--json", json.string()});
    ASSERT_EQ(obj.exitCode, 0) << obj.err;
    const Json root = readJson(json);
    expectWellFormedRecords(root);
    expectFiguresFollowTheirFormulas(root, false);
    expectDerivedFieldsRecomputed(root);
    expectRunKeys(root, 2, true);
    // Five paths, vertex and compute twice.
    EXPECT_EQ(root["results"].size(), 7u);
    EXPECT_EQ(root["input"]["frames"].size(), 4u);
    for (const Json& record : root["results"]) {
        EXPECT_EQ(record["vertices"], 2562);
        EXPECT_EQ(record["targets"], 2);
        // seed ran on the same mesh, so every record, 16-bit ones included, has a speedup.
        EXPECT_TRUE(record["speedup_vs_seed"].is_number()) << record.dump();
    }

    const fs::path gltfJson = mDir / "gltf.json";
    const RunResult gltf = bench(
        {(fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / "weights_animation.gltf").string(),
         "--time", "0.5", "--repeat", "2", "--paths", "compute,cpu", "--json", gltfJson.string()});
    ASSERT_EQ(gltf.exitCode, 0) << gltf.err;
    const Json gltfRoot = readJson(gltfJson);
    expectWellFormedRecords(gltfRoot);
    expectFiguresFollowTheirFormulas(gltfRoot, false);
    expectDerivedFieldsRecomputed(gltfRoot);
    EXPECT_EQ(gltfRoot["results"].size(), 2u);
    EXPECT_EQ(gltfRoot["input"]["frames"][0]["time"], 0.5);
}

}  // namespace
}  // namespace morph::test
