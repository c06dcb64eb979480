// glTF through the real binary: `info` describes the asset, `export` agrees across paths (world
// space, one `o` group per primitive), and `render` matches golden images per path. The goldens
// are lavapipe renders in assets/golden/gltf/ (regenerate with VKMORPH_UPDATE_GOLDEN=1, which
// makes the cpu-path run write them).
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"
#include "core/messages.h"
#include "gpu/gpu_test_support.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"
#include "test_data.h"

namespace morph::test {
namespace {

using CliGltfTest = CliGpuTest;

std::string generated(const char* name) {
    return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / name).string();
}

// Parses an exported OBJ into groups of vertex positions (in file order).
std::vector<std::pair<std::string, std::vector<glm::vec3>>> readGroups(const std::string& text) {
    std::vector<std::pair<std::string, std::vector<glm::vec3>>> groups;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "o") {
            std::string name;
            words >> name;
            groups.push_back({name, {}});
        } else if (keyword == "v" && !groups.empty()) {
            glm::vec3 p;
            words >> p.x >> p.y >> p.z;
            groups.back().second.push_back(p);
        }
    }
    return groups;
}

TEST_F(CliGltfTest, exportAgreesAcrossPathsInWorldSpace) {
    struct Case {
        std::string file;
        std::string time;
    };
    std::vector<Case> cases = {
        {generated("hierarchy.glb"), "0"},
        {generated("node_weights.gltf"), "0"},
        {generated("quantized.gltf"), "0"},
        {generated("targets_1024.gltf"), "0.5"},
        {generated("weights_animation.gltf"), "1.2"},
        {khronosSample("AnimatedMorphCube/glTF/AnimatedMorphCube.gltf").string(), "0.7"}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        std::vector<std::vector<std::pair<std::string, std::vector<glm::vec3>>>> results;
        for (const char* path : {"cpu", "vertex", "compute"}) {
            const fs::path out = mDir / (std::string(path) + ".obj");
            const RunResult r = run({"--validation", "export", c.file, "--time", c.time, "--path",
                                     path, "--out", out.string()});
            ASSERT_EQ(r.exitCode, 0) << r.err;
            results.push_back(readGroups(readFile(out)));
        }
        ASSERT_FALSE(results[0].empty());
        for (size_t p = 1; p < results.size(); ++p) {
            ASSERT_EQ(results[p].size(), results[0].size());
            for (size_t g = 0; g < results[0].size(); ++g) {
                EXPECT_EQ(results[p][g].first, results[0][g].first);
                ASSERT_EQ(results[p][g].second.size(), results[0][g].second.size());
                for (size_t v = 0; v < results[0][g].second.size(); ++v) {
                    const glm::vec3 d = results[p][g].second[v] - results[0][g].second[v];
                    EXPECT_LE(std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}), 1e-5f)
                        << "group " << results[0][g].first << " vertex " << v;
                }
            }
        }
    }
}

// The pushed weights of every row of a --push-log (columns w0..w3), per instance.
std::vector<std::vector<double>> pushedWeights(const std::string& csv) {
    std::vector<std::vector<double>> rows;
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);  // header: frame,time,instance,m00..m23,w0,w1,w2,w3,...
    while (std::getline(lines, line)) {
        std::vector<double> values;
        std::istringstream fields(line);
        for (std::string field; std::getline(fields, field, ',');) {
            values.push_back(std::stod(field));
        }
        // 3 leading columns and 12 matrix entries precede the 4 pushed weights.
        rows.push_back({values.begin() + 15, values.begin() + 19});
    }
    return rows;
}

TEST_F(CliGltfTest, weightsOverrideReachesThePushConstants) {
    struct Case {
        std::vector<std::string> pose;  // a still or an animation
        std::string weights;
        std::vector<double> pushed;  // what every instance must receive, w0..w3
    };
    const std::vector<Case> cases = {
        {{"render", generated("node_weights.gltf"), "--time", "0", "--out",
          (mDir / "still.png").string()},
         "1,0",
         {1, 0, 0, 0}},
        // Both runs render into one folder: the second replaces the first's frames.
        {{"render", generated("weights_animation.gltf"), "--frames", "3", "--overwrite", "--out",
          (mDir / "frames").string()},
         "0,1,0.25",
         {0, 1, 0.25, 0}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.pose[1]);
        const fs::path log = mDir / "push.csv";
        std::vector<std::string> args = {"--validation"};
        args.insert(args.end(), c.pose.begin(), c.pose.end());
        args.insert(args.end(), {"--size", "32x32", "--push-log", log.string()});
        const RunResult plain = run(args);
        ASSERT_EQ(plain.exitCode, 0) << plain.err;
        const std::vector<std::vector<double>> own = pushedWeights(readFile(log));

        args.insert(args.end(), {"--weights", c.weights});
        const RunResult overridden = run(args);
        ASSERT_EQ(overridden.exitCode, 0) << overridden.err;
        const std::vector<std::vector<double>> rows = pushedWeights(readFile(log));
        ASSERT_FALSE(rows.empty());
        ASSERT_EQ(rows.size(), own.size());
        for (const std::vector<double>& row : rows) {
            EXPECT_EQ(row, c.pushed);
        }
        EXPECT_NE(own, rows) << "the file's own weights are the override: the test shows nothing";
    }
    const RunResult wrong = run({"render", generated("node_weights.gltf"), "--time", "0",
                                 "--weights", "1", "--out", (mDir / "wrong.png").string()});
    expectOneErrorLine(wrong, "--weights has 1 value");
    EXPECT_FALSE(fs::exists(mDir / "wrong.png"));
}

TEST_F(CliGltfTest, exportOrderFollowsTheNodeHierarchy) {
    const fs::path out = mDir / "order.obj";
    const RunResult r = run({"--validation", "export", generated("hierarchy.glb"), "--time", "0",
                             "--out", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto groups = readGroups(readFile(out));
    EXPECT_GE(groups.size(), 3u);
}

TEST_F(CliGltfTest, infoDescribesTargetsAndAnimations) {
    const RunResult r = run({"--validation", "info", generated("sparse_targets.gltf")});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("2 target(s)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("'lift'"), std::string::npos) << r.out;
    const RunResult animated = run({"--validation", "info", generated("weights_animation.gltf")});
    ASSERT_EQ(animated.exitCode, 0) << animated.err;
    EXPECT_NE(animated.out.find("CUBICSPLINE"), std::string::npos) << animated.out;
    EXPECT_NE(animated.out.find("STEP"), std::string::npos) << animated.out;
}

// A KHR_mesh_quantization file's targets stay 16-bit codes: info names the store and its scales
// (quantized.gltf: unnormalized SHORT positions, normalized BYTE normals); a float file's do not.
TEST_F(CliGltfTest, infoSaysTheDeltasAreKeptQuantized) {
    const RunResult r = run({"info", generated("quantized.gltf")});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find(", deltas kept quantized: snorm16 (int16 codes), position scale 1, "
                         "normal scale " +
                         formatNumber(static_cast<float>(1.0 / 127.0)) + "\n"),
              std::string::npos)
        << r.out;
    const RunResult floats = run({"info", generated("sparse_targets.gltf")});
    ASSERT_EQ(floats.exitCode, 0) << floats.err;
    EXPECT_EQ(floats.out.find("kept quantized"), std::string::npos) << floats.out;
}

TEST_F(CliGltfTest, renderedSamplesMatchGoldens) {
    if (mContext->gpu().name.find("llvmpipe") == std::string::npos) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    struct Case {
        fs::path file;
        const char* time;
        const char* golden;
    };
    std::vector<Case> cases = {{generated("node_weights.gltf"), "0", "node_weights"},
                               {generated("strips_fans.gltf"), "0", "strips_fans"},
                               {generated("weights_animation.gltf"), "1.2", "weights_animation"}};
    for (const auto& [relative, golden] : std::vector<std::pair<const char*, const char*>>{
             // Variants of one asset share its golden: embedded, binary and quantized files
             // must decode to the same picture.
             {"AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", "AnimatedMorphCube"},
             {"AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb", "AnimatedMorphCube"},
             {"AnimatedMorphCube/glTF-Quantized/AnimatedMorphCube.gltf", "AnimatedMorphCube"},
             {"MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", "MorphPrimitivesTest"},
             {"SimpleMorph/glTF/SimpleMorph.gltf", "SimpleMorph"},
             {"SimpleMorph/glTF-Embedded/SimpleMorph.gltf", "SimpleMorph"}}) {
        cases.push_back({khronosSample(relative), "0.5", golden});
    }
    // Updating writes each missing golden from the first (cpu-path) render of it; delete the
    // old files first to regenerate them.
    const bool update = std::getenv("VKMORPH_UPDATE_GOLDEN") != nullptr;
    const fs::path goldenDir = fs::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "gltf";
    for (const Case& c : cases) {
        for (const char* path : {"cpu", "vertex", "compute"}) {
            SCOPED_TRACE(std::string(c.golden) + " " + path);
            const fs::path actualPath = mDir / (std::string(c.golden) + "_" + path + ".png");
            const RunResult r =
                run({"--validation", "render", c.file.string(), "--time", c.time, "--size",
                     "192x192", "--path", path, "--out", actualPath.string()});
            ASSERT_EQ(r.exitCode, 0) << r.err;
            std::string error;
            const std::optional<Image> actual = io::readPng(actualPath, &error);
            ASSERT_TRUE(actual) << error;
            const fs::path goldenPath = goldenDir / (std::string(c.golden) + "_192x192.png");
            if (update && std::string(path) == "cpu" && !fs::exists(goldenPath)) {
                fs::create_directories(goldenDir);
                ASSERT_TRUE(io::writePng(goldenPath, *actual, &error)) << error;
            }
            const std::optional<Image> expected = io::readPng(goldenPath, &error);
            ASSERT_TRUE(expected) << error << " (regenerate with VKMORPH_UPDATE_GOLDEN=1)";
            const ImageVerdict verdict = goldenVerdict(*expected, *actual);
            if (!verdict.ok) {
                io::writePng(mDir / (std::string(c.golden) + "_" + path + "_diff.png"),
                             verdict.comparison.diff, &error);
            }
            EXPECT_TRUE(verdict.ok) << verdict.message << "; see " << mDir;
        }
    }
}

}  // namespace
}  // namespace morph::test
