// `vkmorph bench` through the real binary with --validation: the contract of its outputs (JSON
// keys, one record per configuration, CSV, plot), skipped configurations and bench FILE. Times
// are checked to be positive and finite only: benchmarks are not tests, nothing here asserts a
// speed. The triad runs on small arrays (VKMORPH_BENCH_TRIAD_MIB) to keep the tests quick.
#include <cmath>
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
    "path",          "vertices",           "targets",        "active_targets", "density",
    "delta_format",  "median_ms",          "p95_ms",         "wall_median_ms", "updates_per_s",
    "effective_gbs", "bandwidth_fraction", "speedup_vs_seed"};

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

    const std::string csvText = readFile(csv);
    std::string header = "device,driver";
    for (const std::string& key : kRecordKeys) {
        header += "," + key;
    }
    EXPECT_EQ(csvText.substr(0, csvText.find('\n')), header);
    EXPECT_EQ(static_cast<size_t>(std::count(csvText.begin(), csvText.end(), '\n')),
              expected.size() + 1);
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
    // 1e6 vertices x 4096 targets: 4.1e9 position deltas, far beyond the texel-buffer limit of
    // any device (2^27 texels on lavapipe); it must be skipped before the mesh is built, and the
    // small one still runs.
    const RunResult r = bench({"--vertices", "1000,1e6", "--targets", "4096", "--active", "1",
                               "--paths", "vertex", "--repeat", "1", "--json", json.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Json root = readJson(json);
    expectWellFormedRecords(root);
    ASSERT_EQ(root["results"].size(), 1u);
    EXPECT_EQ(root["results"][0]["vertices"], 1000);
    ASSERT_EQ(root["skipped"].size(), 1u);
    EXPECT_EQ(root["skipped"][0]["vertices"], 1000000);
    EXPECT_NE(root["skipped"][0]["reason"].get<std::string>().find("texel buffer limit"),
              std::string::npos)
        << root["skipped"].dump();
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
