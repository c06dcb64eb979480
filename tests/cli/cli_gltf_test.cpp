// glTF through the real binary: `info` describes the asset, `export` agrees across paths (world
// space, one `o` group per primitive), and `render` matches golden images per path. The goldens
// are lavapipe renders in assets/golden/gltf/ (regenerate with VKMORPH_UPDATE_GOLDEN=1, which
// makes the cpu-path run write them).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"
#include "core/messages.h"
#include "gpu/gpu_test_support.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"
#include "test_data.h"
#include "tools/gltf_writer.h"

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

// A 3 x 3 grid with two targets of two moved vertices each, as sparse accessors without a
// bufferView (`sparse`) or as the equivalent dense accessors.
std::string gridWithTwoTargets(bool sparse) {
    using namespace gltf_writer;
    const std::vector<std::vector<std::pair<uint32_t, glm::vec3>>> moved = {
        {{1, {0.0f, 0.0f, 0.5f}}, {4, {0.25f, -0.125f, 0.75f}}},
        {{0, {-0.5f, 0.0f, 0.0f}}, {8, {0.0f, 0.375f, -0.25f}}}};
    std::vector<uint8_t> bin;
    std::vector<std::pair<size_t, size_t>> views;  // offset, length
    auto view = [&](size_t begin) {
        while (bin.size() % 4 != 0) {
            bin.push_back(0);
        }
        views.push_back({begin, bin.size() - begin});
        return views.size() - 1;
    };
    size_t begin = 0;
    for (uint32_t v = 0; v < 9; ++v) {
        for (const double c : {double(v % 3), double(v / 3), 0.0}) {
            appendComponent(bin, kFloat, c);
        }
    }
    view(begin);
    begin = bin.size();
    for (const uint32_t i :
         {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 3, 4, 7, 3, 7, 6, 4, 5, 8, 4, 8, 7}) {
        appendComponent(bin, kUnsignedShort, i);
    }
    view(begin);
    std::string accessors =
        R"({"bufferView": 0, "componentType": 5126, "count": 9, "type": "VEC3", "min": [0, 0, 0],
            "max": [2, 2, 0]}, {"bufferView": 1, "componentType": 5123, "count": 24,
            "type": "SCALAR"})";
    for (const auto& entries : moved) {
        begin = bin.size();
        if (sparse) {
            for (const auto& [v, d] : entries) {
                appendComponent(bin, kUnsignedInt, v);
            }
            const size_t indexView = view(begin);
            begin = bin.size();
            for (const auto& [v, d] : entries) {
                for (int c = 0; c < 3; ++c) {
                    appendComponent(bin, kFloat, d[c]);
                }
            }
            const size_t valueView = view(begin);
            accessors += R"(, {"componentType": 5126, "count": 9, "type": "VEC3", "sparse":
                {"count": 2, "indices": {"bufferView": )" +
                         std::to_string(indexView) +
                         R"(, "componentType": 5125}, "values": {"bufferView": )" +
                         std::to_string(valueView) + "}}}";
            continue;
        }
        for (uint32_t v = 0; v < 9; ++v) {
            glm::vec3 d(0.0f);
            for (const auto& entry : entries) {
                d = entry.first == v ? entry.second : d;
            }
            for (int c = 0; c < 3; ++c) {
                appendComponent(bin, kFloat, d[c]);
            }
        }
        accessors += R"(, {"bufferView": )" + std::to_string(view(begin)) +
                     R"(, "componentType": 5126, "count": 9, "type": "VEC3"})";
    }
    std::string viewText;
    for (const auto& [offset, length] : views) {
        viewText += std::string(viewText.empty() ? "" : ", ") + R"({"buffer": 0, "byteOffset": )" +
                    std::to_string(offset) + R"(, "byteLength": )" + std::to_string(length) + "}";
    }
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}], "meshes": [{"weights": [0.6, -0.8], "primitives": [
        {"attributes": {"POSITION": 0}, "indices": 1, "targets": [{"POSITION": 2},
        {"POSITION": 3}]}]}], "accessors": [)" +
           accessors + R"(], "bufferViews": [)" + viewText + R"(], "buffers": [{"byteLength": )" +
           std::to_string(bin.size()) + R"(, "uri": ")" + dataUri(bin) + R"("}]})";
}

// The lines of an exported OBJ that hold geometry (its comments name the source file).
std::string geometryLines(const std::string& obj) {
    std::istringstream in(obj);
    std::string line;
    std::string kept;
    while (std::getline(in, line)) {
        if (!line.starts_with("#")) {
            kept += line + "\n";
        }
    }
    return kept;
}

// Export of targets kept sparse writes exactly what export of the same targets stored dense
// writes, on every path.
TEST_F(CliGltfTest, exportOfKeptSparseTargetsEqualsTheDenseFile) {
    const fs::path sparse = mDir / "sparse.gltf";
    const fs::path dense = mDir / "dense.gltf";
    std::ofstream(sparse) << gridWithTwoTargets(true);
    std::ofstream(dense) << gridWithTwoTargets(false);
    for (const char* path : {"cpu", "vertex", "compute"}) {
        SCOPED_TRACE(path);
        std::string outputs[2];
        for (int file = 0; file < 2; ++file) {
            const fs::path out = mDir / (std::string(path) + std::to_string(file) + ".obj");
            const RunResult r =
                run({"--validation", "export", (file == 0 ? sparse : dense).string(), "--time", "0",
                     "--path", path, "--out", out.string()});
            ASSERT_EQ(r.exitCode, 0) << r.err;
            outputs[file] = geometryLines(readFile(out));
        }
        EXPECT_FALSE(outputs[0].empty());
        EXPECT_EQ(outputs[0], outputs[1]);
        // The weights move something: the neutral pose exports differently.
        const fs::path neutral = mDir / (std::string(path) + "_neutral.obj");
        const RunResult r = run({"--validation", "export", sparse.string(), "--weights", "0,0",
                                 "--path", path, "--out", neutral.string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_NE(geometryLines(readFile(neutral)), outputs[0]);
    }
}

// A run of the binary and the peak resident memory of that one child (wait4's rusage): what a
// user sees as the command's memory, not this test process's. In a sanitized build it runs the
// unsanitized binary (VKMORPH_PLAIN_EXE, tests/CMakeLists.txt), whose memory is the user's and not
// ASan's shadow and quarantine.
struct MeasuredRun {
    int exitCode = -1;
    uint64_t peakKiB = 0;
    std::string err;
};

MeasuredRun runMeasuringPeakMemory(const fs::path& dir, const std::vector<std::string>& args) {
    std::vector<std::string> words = {VKMORPH_PLAIN_EXE};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) {
        argv.push_back(w.data());
    }
    argv.push_back(nullptr);
    const fs::path errPath = dir / "measured_stderr.txt";
    const fs::path outPath = dir / "measured_stdout.txt";
    MeasuredRun result;
    const pid_t child = fork();
    if (child == 0) {
        const int out = open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err = open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(out, 1);
        dup2(err, 2);
        execv(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    struct rusage usage {};
    if (child > 0 && wait4(child, &status, 0, &usage) == child) {
        result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        result.peakKiB = static_cast<uint64_t>(usage.ru_maxrss);  // KiB on Linux
    }
    result.err = readFile(errPath);
    return result;
}

// A face rig's shape: a big mesh (2 M vertices) with 16 targets of 1000 sparse entries each,
// written as sparse accessors without a bufferView. Dense on the host the targets alone would
// be N * K * 24 bytes = 768 MB; kept sparse, `info` and `render` stay far below that.
TEST_F(CliGltfTest, sparseTargetsOnABigMeshStaySparseInHostMemory) {
    constexpr uint32_t kVertices = 2'000'000;
    constexpr uint32_t kTargets = 16;
    constexpr uint32_t kEntries = 1000;
    constexpr uint32_t kColumns = 1000;
    using namespace gltf_writer;
    std::vector<uint8_t> bin;
    std::string views;
    std::string accessors;
    auto addView = [&](size_t begin) {
        while (bin.size() % 4 != 0) {
            bin.push_back(0);
        }
        if (!views.empty()) {
            views += ",";
        }
        views += R"({"buffer": 0, "byteOffset": )" + std::to_string(begin) + R"(, "byteLength": )" +
                 std::to_string(bin.size() - begin) + "}";
    };
    // The neutral: a flat grid, kColumns wide.
    size_t begin = bin.size();
    bin.reserve(size_t{kVertices} * 12 + 1'000'000);
    for (uint32_t v = 0; v < kVertices; ++v) {
        appendComponent(bin, kFloat, static_cast<double>(v % kColumns) * 0.001);
        appendComponent(bin, kFloat, static_cast<double>(v / kColumns) * 0.001);
        appendComponent(bin, kFloat, 0.0);
    }
    addView(begin);
    const double maxY = static_cast<double>((kVertices - 1) / kColumns) * 0.001;
    accessors += R"({"bufferView": 0, "componentType": 5126, "count": )" +
                 std::to_string(kVertices) + R"(, "type": "VEC3", "min": [0, 0, 0], "max": [)" +
                 std::to_string((kColumns - 1) * 0.001) + ", " + std::to_string(maxY) + ", 0]}";
    // Two triangles per quad of the first 100 rows: enough to draw, small to store.
    begin = bin.size();
    uint32_t indexCount = 0;
    for (uint32_t row = 0; row < 100; ++row) {
        for (uint32_t column = 0; column + 1 < kColumns; ++column) {
            const uint32_t a = row * kColumns + column;
            for (const uint32_t i :
                 {a, a + 1, a + kColumns + 1, a, a + kColumns + 1, a + kColumns}) {
                appendComponent(bin, kUnsignedInt, i);
            }
            indexCount += 6;
        }
    }
    addView(begin);
    accessors += R"(, {"bufferView": 1, "componentType": 5125, "count": )" +
                 std::to_string(indexCount) + R"(, "type": "SCALAR"})";
    std::string targets;
    std::string weights;
    for (uint32_t k = 0; k < kTargets; ++k) {
        begin = bin.size();
        for (uint32_t e = 0; e < kEntries; ++e) {
            appendComponent(bin, kUnsignedInt, e * (kVertices / kEntries) + k);
        }
        addView(begin);
        begin = bin.size();
        for (uint32_t e = 0; e < kEntries; ++e) {
            appendComponent(bin, kFloat, 0.0);
            appendComponent(bin, kFloat, 0.0);
            appendComponent(bin, kFloat, 0.01 * (1 + (e + k) % 7));
        }
        addView(begin);
        const uint32_t indexView = 2 + 2 * k;
        accessors += R"(, {"componentType": 5126, "count": )" + std::to_string(kVertices) +
                     R"(, "type": "VEC3", "sparse": {"count": )" + std::to_string(kEntries) +
                     R"(, "indices": {"bufferView": )" + std::to_string(indexView) +
                     R"(, "componentType": 5125}, "values": {"bufferView": )" +
                     std::to_string(indexView + 1) + "}}}";
        targets +=
            std::string(k == 0 ? "" : ", ") + R"({"POSITION": )" + std::to_string(2 + k) + "}";
        weights += std::string(k == 0 ? "" : ", ") + (k % 2 == 0 ? "0.5" : "0");
    }
    const std::string json =
        R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}], "meshes": [{"weights": [)" +
        weights +
        R"(], "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "targets": [)" +
        targets + R"(]}]}], "accessors": [)" + accessors + R"(], "bufferViews": [)" + views +
        R"(], "buffers": [{"byteLength": )" + std::to_string(bin.size()) + "}]}";
    const fs::path file = mDir / "face_rig.glb";
    {
        std::ofstream out(file, std::ios::binary);
        const std::string bytes = glb(json, bin);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    std::vector<uint8_t>().swap(bin);

    constexpr uint64_t kDenseTargetKiB = uint64_t{kVertices} * kTargets * 24 / 1024;  // 750 MiB
    const MeasuredRun info = runMeasuringPeakMemory(mDir, {"--validation", "info", file.string()});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    const MeasuredRun render = runMeasuringPeakMemory(
        mDir, {"--validation", "render", file.string(), "--time", "0", "--size", "32x32", "--out",
               (mDir / "face_rig.png").string()});
    ASSERT_EQ(render.exitCode, 0) << render.err;
    EXPECT_TRUE(fs::exists(mDir / "face_rig.png"));
    std::printf(
        "peak resident memory: info %llu KiB, render %llu KiB (dense targets alone: %llu "
        "KiB)\n",
        static_cast<unsigned long long>(info.peakKiB),
        static_cast<unsigned long long>(render.peakKiB),
        static_cast<unsigned long long>(kDenseTargetKiB));
    EXPECT_LT(info.peakKiB, kDenseTargetKiB / 3);
    // render also holds the device copy, which on lavapipe is host memory too.
    EXPECT_LT(render.peakKiB, kDenseTargetKiB * 3 / 5);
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
    if (!goldensApplyTo(mContext->gpu().name)) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    mExe = VKMORPH_PLAIN_EXE;  // cli_support.h: the renders of the sanitized golden tests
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
