// The CLI contract without a device: usage and input errors exit 2 with one line on stderr and
// leave no output file; they are caught before any Vulkan object exists.
#include <gtest/gtest.h>

#include "cli/cli_support.h"

namespace morph::test {
namespace {

TEST_F(CliTest, helpExitsZero) {
    const RunResult r = run({"--help"});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("render"), std::string::npos);
    EXPECT_NE(r.out.find("--list-gpus"), std::string::npos);
}

TEST_F(CliTest, mismatchedVertexCountsExitTwoNamingBothFilesAndCounts) {
    const fs::path neutral = writeGridPose("neutral.obj", 9, 0.0f);
    // A 6-vertex pose (the grid's first two rows) with faces that fit it.
    const fs::path target = mDir / "short.obj";
    Mesh small;
    for (int i = 0; i < 6; ++i) {
        small.positions.push_back(glm::vec3(float(i % 3), float(i / 3), 0.0f));
    }
    small.faceSizes = {4};
    small.faceIndices = {0, 1, 4, 3};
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

}  // namespace
}  // namespace morph::test
