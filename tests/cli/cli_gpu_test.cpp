// The CLI on a device: every command runs with --validation, so a validation message makes it
// (and the test) fail. `export` must agree across paths within 1e-5.
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"
#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "io/obj_loader.h"

namespace morph::test {
namespace {

TEST_F(CliGpuTest, listGpusNamesADevice) {
    const RunResult r = run({"--validation", "--list-gpus"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out.rfind("0: ", 0), 0u) << r.out;
}

TEST_F(CliGpuTest, gpuIndexOutOfRangeExitsTwo) {
    const RunResult r =
        run({"--validation", "--gpu", "63", "render", asset("blob_neutral.obj"), "--target",
             asset("blob_cube.obj"), "--weights", "1", "--out", (mDir / "x.png").string()});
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
    std::string error;
    const std::optional<MorphMesh> reference =
        io::loadObjMorphSet(files[0], std::span<const std::string>(files).subspan(1), &error);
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
    const std::vector<std::string> targets = {targetPath.string()};
    const std::optional<MorphMesh> reference = io::loadObjMorphSet(neutralPath, targets, &error);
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

// A CSV with a header line, as `plan` and `--push-log` write it: one map per row.
std::vector<std::map<std::string, double>> parseCsv(const std::string& text) {
    std::vector<std::map<std::string, double>> rows;
    std::istringstream in(text);
    std::string line;
    std::vector<std::string> header;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream cellStream(line);
        std::string cell;
        while (std::getline(cellStream, cell, ',')) {
            cells.push_back(cell);
        }
        if (header.empty()) {
            header = cells;
            continue;
        }
        std::map<std::string, double> row;
        for (size_t i = 0; i < cells.size() && i < header.size(); ++i) {
            row[header[i]] = std::stod(cells[i]);
        }
        rows.push_back(row);
    }
    return rows;
}

// Renders frames of each bundled scene through the CLI and checks that what was pushed to the
// shaders (--push-log) is what `vkmorph plan` prints: the translation is the plan's position,
// the 3x3 part is the plan's orientation (times the squash-and-stretch scale, which keeps
// volume), and the first pushed weight is the plan's f.
TEST_F(CliGpuTest, scenePushConstantsEqualPlan) {
    for (const char* sceneName : {"default.json", "bounce.json"}) {
        SCOPED_TRACE(sceneName);
        const std::string scene = asset(sceneName);
        const RunResult plan = run({"plan", scene, "--frames", "5", "--format", "csv"});
        ASSERT_EQ(plan.exitCode, 0) << plan.err;
        const fs::path out = mDir / fs::path(sceneName).stem();
        const fs::path pushLog = mDir / (fs::path(sceneName).stem().string() + "_push.csv");
        const RunResult render =
            run({"--validation", "render", scene, "--frames", "5", "--size", "64x64", "--out",
                 out.string(), "--push-log", pushLog.string()});
        ASSERT_EQ(render.exitCode, 0) << render.err;
        const auto planned = parseCsv(plan.out);
        const auto pushed = parseCsv(readFile(pushLog));
        ASSERT_EQ(planned.size(), 5u);
        ASSERT_EQ(pushed.size(), 5u);
        bool sawStretch = false;
        for (size_t j = 0; j < planned.size(); ++j) {
            SCOPED_TRACE("frame " + std::to_string(j));
            const auto& p = planned[j];
            const auto& q = pushed[j];
            EXPECT_NEAR(q.at("time"), p.at("time"), 1e-7);
            EXPECT_NEAR(q.at("m03"), p.at("x"), 1e-5);
            EXPECT_NEAR(q.at("m13"), p.at("y"), 1e-5);
            EXPECT_NEAR(q.at("m23"), p.at("z"), 1e-5);
            if (q.at("target_count") > 0) {
                EXPECT_NEAR(q.at("w0"), p.at("f"), 1e-6);
            }
            glm::dmat3 m;  // m[c][r], from the pushed rows
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    m[c][r] = q.at("m" + std::to_string(r) + std::to_string(c));
                }
            }
            const glm::dmat3 rotation =
                glm::mat3_cast(glm::dquat(p.at("qw"), p.at("qx"), p.at("qy"), p.at("qz")));
            const double s = p.at("stretch");
            EXPECT_NEAR(glm::determinant(m), 1.0, 1e-5);
            if (std::abs(s - 1.0) < 1e-9) {
                for (int c = 0; c < 3; ++c) {
                    for (int r = 0; r < 3; ++r) {
                        EXPECT_NEAR(m[c][r], rotation[c][r], 1e-5);
                    }
                }
            } else {
                // M = S·R with S symmetric, R orthogonal: M·Mᵀ = S², trace s² + 2/s.
                sawStretch = true;
                const glm::dmat3 mmt = m * glm::transpose(m);
                EXPECT_NEAR(mmt[0][0] + mmt[1][1] + mmt[2][2], s * s + 2.0 / s, 1e-4);
            }
        }
        if (std::string(sceneName) == "bounce.json") {
            EXPECT_TRUE(sawStretch) << "the bouncing ball never squashed or stretched";
        }
    }
}

}  // namespace
}  // namespace morph::test
