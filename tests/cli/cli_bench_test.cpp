// `vkmorph bench` through the real binary with --validation: the contract of its outputs (JSON
// keys, one record per configuration, CSV, plot), skipped configurations and bench FILE. Times
// are checked to be positive and finite, and the derived fields to follow from them exactly:
// benchmarks are not tests, nothing here asserts a speed. The triad runs on small arrays
// (VKMORPH_BENCH_TRIAD_MIB) to keep the tests quick.
#include <cmath>
#include <cstdio>
#include <set>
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

class CliBenchTest : public CliGpuTest {
protected:
    RunResult bench(const std::vector<std::string>& args) {
        std::vector<std::string> all = {"--validation", "bench"};
        all.insert(all.end(), args.begin(), args.end());
        return runWithEnv({"VKMORPH_BENCH_TRIAD_MIB=16"}, all);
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
            std::vector<std::string> keys;
            for (const auto& item : record.items()) {
                keys.push_back(item.key());
            }
            EXPECT_EQ(keys, kRecordKeys);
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

    const std::string csvText = readFile(csv);
    std::string header = "device,driver";
    for (const std::string& key : kRecordKeys) {
        header += "," + key;
    }
    EXPECT_EQ(csvText.substr(0, csvText.find('\n')), header);
    EXPECT_EQ(static_cast<size_t>(std::count(csvText.begin(), csvText.end(), '\n')),
              expected.size() + 1);
    // The new columns come last, as %.9g of the JSON values (empty where JSON has null).
    size_t row = csvText.find('\n') + 1;
    for (const Json& record : root["results"]) {
        const std::string line = csvText.substr(row, csvText.find('\n', row) - row);
        row = csvText.find('\n', row) + 1;
        auto field = [](const Json& value) {
            if (value.is_null()) {
                return std::string();
            }
            char text[64];
            std::snprintf(text, sizeof(text), "%.9g", value.get<double>());
            return std::string(text);
        };
        EXPECT_EQ(line.substr(line.size() - (field(record["device_fraction"]).size() + 1 +
                                             field(record["overhead_ms"]).size())),
                  field(record["device_fraction"]) + "," + field(record["overhead_ms"]))
            << line;
    }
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
    std::set<std::pair<int, int>> seen;
    for (const Json& record : root["results"]) {
        EXPECT_TRUE(record["speedup_vs_seed"].is_null()) << record.dump();
        EXPECT_EQ(record["density"].get<double>(), 0.25);
        seen.insert({record["targets"].get<int>(), record["active_targets"].get<int>()});
    }
    EXPECT_EQ(seen, (std::set<std::pair<int, int>>{{2, 1}, {4, 1}, {4, 3}}));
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
    EXPECT_EQ(gltfRoot["results"].size(), 2u);
    EXPECT_EQ(gltfRoot["input"]["frames"][0]["time"], 0.5);
}

}  // namespace
}  // namespace morph::test
