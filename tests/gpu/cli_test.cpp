// The real vkmorph binary, as users and scripts run it: exit statuses, the one-line error on
// stderr, no output file on failure, and `export` agreeing across paths. Tests that create a
// device pass --validation, so a validation message makes the command (and the test) fail.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "io/obj_loader.h"
#include "io/obj_writer.h"

namespace morph::test {
namespace {

namespace fs = std::filesystem;

struct RunResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return q + "'";
}

class CliTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        mDir = fs::path(VKMORPH_BINARY_DIR) / "test-output" / "cli" /
               (std::string(info->test_suite_name()) + "." + info->name());
        fs::remove_all(mDir);
        fs::create_directories(mDir);
    }

    RunResult run(const std::vector<std::string>& args) {
        std::string command = quote(VKMORPH_EXE);
        for (const std::string& a : args) {
            command += " " + quote(a);
        }
        const fs::path out = mDir / "stdout.txt";
        const fs::path err = mDir / "stderr.txt";
        command += " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
        const int status = std::system(command.c_str());
        RunResult result;
        result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        result.out = readFile(out);
        result.err = readFile(err);
        return result;
    }

    static std::string asset(const char* name) {
        return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / name).string();
    }

    // Writes an OBJ pose: the positions given, the faces of a 2x2 quad grid (9 vertices).
    fs::path writeGridPose(const char* name, size_t vertexCount, float lift) {
        Mesh mesh;
        for (size_t i = 0; i < vertexCount; ++i) {
            mesh.positions.push_back(glm::vec3(float(i % 3), float(i / 3), lift * float(i)));
        }
        mesh.faceSizes = {4, 4};
        mesh.faceIndices = {0, 1, 4, 3, 1, 2, 5, 4};
        triangulateFaces(mesh);
        computeVertexNormals(mesh);
        const fs::path path = mDir / name;
        std::string error;
        EXPECT_TRUE(io::writeObj(path, mesh, "", &error)) << error;
        return path;
    }

    fs::path mDir;
};

void expectOneErrorLine(const RunResult& r, const std::string& needle) {
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("vkmorph: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in " << r.err;
}

TEST_F(CliTest, helpExitsZero) {
    const RunResult r = run({"--help"});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("render"), std::string::npos);
    EXPECT_NE(r.out.find("--list-gpus"), std::string::npos);
}

TEST_F(CliTest, mismatchedVertexCountsExitTwoNamingBothFilesAndCounts) {
    const fs::path neutral = writeGridPose("neutral.obj", 9, 0.0f);
    const fs::path target = writeGridPose("short.obj", 6, 0.1f);  // faces still in range? no:
    // The 6-vertex pose cannot hold the grid's faces, so give it a fitting face list instead.
    Mesh small;
    for (int i = 0; i < 6; ++i) {
        small.positions.push_back(glm::vec3(float(i % 3), float(i / 3), 0.0f));
    }
    small.faceSizes = {4, 4};
    small.faceIndices = {0, 1, 4, 3, 1, 2, 5, 4};
    triangulateFaces(small);
    computeVertexNormals(small);
    std::string error;
    ASSERT_TRUE(io::writeObj(target, small, "", &error)) << error;
    for (const char* path : {"vertex", "compute", "cpu"}) {
        SCOPED_TRACE(path);
        const fs::path out = mDir / "out.obj";
        const RunResult r = run({"export", neutral.string(), "--target", target.string(),
                                 "--weights", "0.5", "--path", path, "--out", out.string()});
        expectOneErrorLine(r, "short.obj has 6 vertices");
        EXPECT_NE(r.err.find("neutral.obj has 9"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
    }
}

TEST_F(CliTest, mismatchedTopologyExitsTwo) {
    const fs::path neutral = writeGridPose("neutral.obj", 9, 0.0f);
    Mesh other;
    for (int i = 0; i < 9; ++i) {
        other.positions.push_back(glm::vec3(float(i % 3), float(i / 3), 0.0f));
    }
    other.faceSizes = {4, 4};
    other.faceIndices = {0, 1, 4, 3, 1, 2, 5, 8};  // second face uses vertex 8, not 4
    triangulateFaces(other);
    computeVertexNormals(other);
    const fs::path target = mDir / "rewired.obj";
    std::string error;
    ASSERT_TRUE(io::writeObj(target, other, "", &error)) << error;
    const fs::path out = mDir / "out.png";
    const RunResult r = run({"render", neutral.string(), "--target", target.string(), "--weights",
                             "1", "--out", out.string()});
    expectOneErrorLine(r, "rewired.obj: face 2");
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, badArgumentsExitTwoWithOneLine) {
    const std::string n = asset("blob_neutral.obj");
    const std::string t = asset("blob_cube.obj");
    const std::string png = (mDir / "x.png").string();
    struct Case {
        std::vector<std::string> args;
        std::string needle;
    };
    const std::vector<Case> cases = {
        {{"render", n, "--target", t, "--weights", "1", "--size", "0x5", "--out", png}, "--size"},
        {{"render", n, "--target", t, "--weights", "1", "--size", "abc", "--out", png}, "--size"},
        {{"render", n, "--target", t, "--weights", "1", "--size", "9000x10", "--out", png},
         "--size"},
        {{"render", n, "--target", t, "--weights", "0.5,x", "--out", png}, "'x' is not a number"},
        {{"render", n, "--target", t, "--weights", "nan", "--out", png}, "--weights"},
        {{"render", n, "--target", t, "--weights", "0.5,0.5", "--out", png}, "1 target"},
        {{"render", n, "--target", t, "--frames", "0", "--out", png}, "--frames"},
        {{"render", n, "--target", t, "--frames", "3", "--out", png}, "must be a directory"},
        {{"render", n, "--target", t, "--out", png}, "--weights"},
        {{"render", n, "--target", t, "--weights", "1", "--path", "gpu", "--out", png}, "--path"},
        {{"render", n, "--target", t, "--weights", "1"}, "--out"},
        {{"render", n, "--weights", "1", "--out", png}, "--target"},
        {{"render", (mDir / "missing.obj").string(), "--target", t, "--weights", "1", "--out", png},
         "missing.obj"},
        {{"export", n, "--target", t, "--out", (mDir / "x.obj").string()}, "--weights"},
        {{"frobnicate"}, "frobnicate"},
    };
    for (const Case& c : cases) {
        std::string joined;
        for (const std::string& a : c.args) {
            joined += a + " ";
        }
        SCOPED_TRACE(joined);
        expectOneErrorLine(run(c.args), c.needle);
        EXPECT_FALSE(fs::exists(png));
    }
}

class CliGpuTest : public CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        std::string reason;
        if (!createValidatedContext(&reason)) {
            if (gpuRequired()) {
                FAIL() << "VKMORPH_REQUIRE_GPU=1 but no validated Vulkan device: " << reason;
            }
            GTEST_SKIP() << "no validated Vulkan device: " << reason;
        }
    }
};

TEST_F(CliGpuTest, listGpusNamesADevice) {
    const RunResult r = run({"--list-gpus"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out.rfind("0: ", 0), 0u) << r.out;
}

TEST_F(CliGpuTest, gpuIndexOutOfRangeExitsTwo) {
    const RunResult r =
        run({"--gpu", "63", "render", asset("blob_neutral.obj"), "--target", asset("blob_cube.obj"),
             "--weights", "1", "--out", (mDir / "x.png").string()});
    expectOneErrorLine(r, "--gpu 63 is out of range");
    EXPECT_FALSE(fs::exists(mDir / "x.png"));
}

// Exports with every path and compares them with each other and with the in-process CPU
// reference: vertices in input order, the neutral's faces, within 1e-5.
void expectExportsAgree(
    CliTest& test, const std::function<RunResult(const std::string&, const fs::path&)>& exportWith,
    const MorphMesh& reference, const std::vector<float>& weights, const fs::path& dir) {
    (void)test;
    std::vector<Vertex> expected(reference.vertexCount());
    blendMorphTargets(reference, weights.data(), weights.size(), expected.data());
    for (const char* path : {"vertex", "compute", "cpu"}) {
        SCOPED_TRACE(path);
        const fs::path out = dir / (std::string(path) + ".obj");
        const RunResult r = exportWith(path, out);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_TRUE(r.err.empty()) << r.err;
        std::string error;
        const std::optional<Mesh> mesh = io::loadObj(out, &error);
        ASSERT_TRUE(mesh) << error;
        ASSERT_EQ(mesh->vertexCount(), expected.size());
        EXPECT_EQ(mesh->faceSizes, reference.faceSizes);
        EXPECT_EQ(mesh->faceIndices, reference.faceIndices);
        float worst = 0.0f;
        for (size_t i = 0; i < expected.size(); ++i) {
            for (int c = 0; c < 3; ++c) {
                worst = std::max(worst, std::abs(mesh->positions[i][c] - expected[i].position[c]));
                worst = std::max(worst, std::abs(mesh->normals[i][c] - expected[i].normal[c]));
            }
        }
        EXPECT_LE(worst, 1e-5f);
    }
}

TEST_F(CliGpuTest, exportOfDefaultAssetAgreesAcrossPaths) {
    const std::vector<std::string> files = {asset("blob_neutral.obj"), asset("blob_cube.obj"),
                                            asset("blob_star.obj"), asset("blob_twist.obj")};
    std::vector<Mesh> meshes;
    std::string error;
    for (const std::string& f : files) {
        std::optional<Mesh> m = io::loadObj(f, &error);
        ASSERT_TRUE(m) << error;
        meshes.push_back(std::move(*m));
    }
    const std::optional<MorphMesh> reference =
        buildMorphMesh(meshes[0], std::span<const Mesh>(meshes).subspan(1), files, &error);
    ASSERT_TRUE(reference) << error;
    const std::vector<float> weights = {0.3f, 0.5f, -0.2f};
    expectExportsAgree(
        *this,
        [&](const std::string& path, const fs::path& out) {
            return run({"--validation", "export", files[0], "--target", files[1], "--target",
                        files[2], "--target", files[3], "--weights", "0.3,0.5,-0.2", "--path", path,
                        "--out", out.string()});
        },
        *reference, weights, mDir);
}

TEST_F(CliGpuTest, exportOfRandomObjPairAgreesAcrossPaths) {
    // A random pair written as OBJ: the loader, the device paths and the writer end to end.
    MorphMesh random = randomMorphMesh(777, 1, 4242);
    Mesh neutral;
    Mesh target;
    for (uint32_t i = 0; i < random.vertexCount(); ++i) {
        neutral.positions.push_back(random.neutral[i].position);
        target.positions.push_back(random.neutral[i].position +
                                   random.targets[0].deltas[i].position);
    }
    for (Mesh* m : {&neutral, &target}) {
        m->faceSizes = random.faceSizes;
        m->faceIndices = random.faceIndices;
        triangulateFaces(*m);
        computeVertexNormals(*m);
    }
    const fs::path neutralPath = mDir / "random_neutral.obj";
    const fs::path targetPath = mDir / "random_pose.obj";
    std::string error;
    ASSERT_TRUE(io::writeObj(neutralPath, neutral, "", &error)) << error;
    ASSERT_TRUE(io::writeObj(targetPath, target, "", &error)) << error;
    // The reference goes through the same files, so it sees the same rounding.
    const std::optional<Mesh> n = io::loadObj(neutralPath, &error);
    const std::optional<Mesh> t = io::loadObj(targetPath, &error);
    ASSERT_TRUE(n && t) << error;
    const std::vector<std::string> names = {neutralPath.string(), targetPath.string()};
    const std::optional<MorphMesh> reference =
        buildMorphMesh(*n, std::span<const Mesh>(&*t, 1), names, &error);
    ASSERT_TRUE(reference) << error;
    expectExportsAgree(
        *this,
        [&](const std::string& path, const fs::path& out) {
            return run({"--validation", "export", neutralPath.string(), "--target",
                        targetPath.string(), "--weights", "0.6180339", "--path", path, "--out",
                        out.string()});
        },
        *reference, {0.6180339f}, mDir);
}

TEST_F(CliGpuTest, renderFramesWritesFramesAndContactSheet) {
    const fs::path out = mDir / "anim";
    const RunResult r = run({"--validation", "render", asset("blob_neutral.obj"), "--target",
                             asset("blob_cube.obj"), "--frames", "3", "--ping-pong", "--size",
                             "64x48", "--path", "compute", "--out", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* name :
         {"frame_0000.png", "frame_0001.png", "frame_0002.png", "contact_sheet.png"}) {
        EXPECT_TRUE(fs::exists(out / name)) << name;
    }
    EXPECT_FALSE(fs::exists(out / "frame_0003.png"));
    // No temporary files are left behind.
    for (const auto& entry : fs::directory_iterator(out)) {
        EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
    }
}

}  // namespace
}  // namespace morph::test
