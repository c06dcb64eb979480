// Skinned and morphed glTF through the commands (the generated assets/gltf/skinned_*.gltf):
// `export` writes the skinned pose in world space on every path, matching the CPU reference at
// several times and the numbers worked out by hand; the skinned node's own transform moves
// nothing; `info` lists skins, joints and influences and bounds the skinned pose.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/cli_support.h"
#include "core/asset.h"
#include "core/morph.h"
#include "core/skin.h"
#include "io/gltf_loader.h"
#include "io/obj_loader.h"

namespace morph::test {
namespace {

std::string gltf(const char* name) {
    return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / name).string();
}

// Every drawn vertex of the file at `time`, in export's order (instances in draw order): the
// reference blend, then the reference skin, then the node's world matrix for unskinned ones.
std::vector<glm::vec3> referencePositions(const std::string& path, double time) {
    std::string error;
    const std::optional<Asset> asset = io::loadGltf(path, &error);
    EXPECT_TRUE(asset) << error;
    if (!asset) {
        return {};
    }
    AssetPose pose;
    pose.animation = 0;
    pose.time = time;
    std::vector<std::vector<glm::mat4>> joints;
    const auto items = evaluateAsset(*asset, pose, &error, nullptr, &joints);
    EXPECT_TRUE(items) << error;
    std::vector<glm::vec3> positions;
    for (const DrawItem& item : *items) {
        const MorphMesh& mesh = asset->meshes[item.mesh].primitives[item.primitive].mesh;
        std::vector<Vertex> vertices(mesh.vertexCount());
        blendMorphTargets(mesh, item.weights.data(), item.weights.size(), vertices.data());
        if (item.skin >= 0) {
            skinVertices(mesh.skin, joints[item.skin], vertices);
        }
        for (const Vertex& v : vertices) {
            positions.push_back(
                item.skin >= 0 ? v.position
                               : glm::vec3(item.world * glm::dvec4(glm::dvec3(v.position), 1)));
        }
    }
    return positions;
}

class SkinCliTest : public CliTest {
protected:
    std::vector<glm::vec3> exported(const std::string& path, double time, const char* morphPath) {
        const fs::path out = mDir / ("t" + std::to_string(time) + morphPath + ".obj");
        const RunResult r = run({"export", path, "--time", std::to_string(time), "--path",
                                 morphPath, "--out", out.string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(r.err, "");  // no warning: skins are read, not skipped
        std::string error;
        const std::optional<Mesh> mesh = io::loadObj(out, &error);
        EXPECT_TRUE(mesh) << error;
        return mesh ? mesh->positions : std::vector<glm::vec3>{};
    }
};

void expectNear(const std::vector<glm::vec3>& actual, const std::vector<glm::vec3>& expected,
                float tolerance) {
    ASSERT_EQ(actual.size(), expected.size());
    for (size_t v = 0; v < actual.size(); ++v) {
        for (int c = 0; c < 3; ++c) {
            ASSERT_NEAR(actual[v][c], expected[v][c], tolerance) << "vertex " << v << " axis " << c;
        }
    }
}

// The CPU path is the reference itself; export writes 9 significant digits, which read back as
// the same float. The GPU paths differ from it by their normalizations' rounding at most, which
// positions do not have: 1e-5 is far above what they show and far below a wrong joint.
TEST_F(SkinCliTest, exportMatchesTheReferenceAtSeveralTimesOnEveryPath) {
    const std::string arm = gltf("skinned_morph.gltf");
    for (double t : {0.0, 0.5, 1.0}) {
        SCOPED_TRACE(t);
        expectNear(exported(arm, t, "cpu"), referencePositions(arm, t), 0.0f);
    }
    const std::string shared = gltf("skinned_shared.gltf");
    for (const char* path : {"vertex", "compute"}) {
        SCOPED_TRACE(path);
        expectNear(exported(arm, 1.0, path), referencePositions(arm, 1.0), 1e-5f);
        expectNear(exported(shared, 0.7, path), referencePositions(shared, 0.7), 1e-5f);
    }
}

// By hand, from the file's definition (tools/make_gltf_assets.cpp, makeSkinnedMorph). At t = 0
// every joint matrix is the identity and the bulge's weight is 0: the export is the file's
// POSITION data, although the skinned node sits at (5, 0, 0), turned and scaled by 2, under a
// parent at (0, 3, 0). At t = 1 the elbow (at (0, 1, 0)) has turned 90 degrees about Z, (x, y)
// -> (-y, x), and the bulge is full:
//  - vertex 16, ring 4, (0.25, 2, 0.25), the upper joint's alone: relative to the elbow
//    (0.25, 1, 0.25), turned (-1, 0.25, 0.25), back (-1, 1.25, 0.25);
//  - vertex 8, ring 2, (0.25, 1, 0.25) bulged by (0.25, 0, 0.25) to (0.5, 1, 0.5), half and
//    half: the lower joint leaves it, the upper turns it to (0, 1.5, 0.5); the mean is
//    (0.25, 1.25, 0.5);
//  - vertex 0, ring 0, (0.25, 0, 0.25), the lower joint's: it stays.
TEST_F(SkinCliTest, exportOfTheSkinnedPoseByHand) {
    const std::string arm = gltf("skinned_morph.gltf");
    const std::vector<glm::vec3> rest = exported(arm, 0.0, "compute");
    ASSERT_EQ(rest.size(), 20u);
    for (int r = 0; r < 5; ++r) {
        EXPECT_NEAR(rest[4 * r].x, 0.25f, 1e-6f);
        EXPECT_NEAR(rest[4 * r].y, 0.5f * static_cast<float>(r), 1e-6f);
        EXPECT_NEAR(rest[4 * r].z, 0.25f, 1e-6f);
    }
    const std::vector<glm::vec3> bent = exported(arm, 1.0, "vertex");
    ASSERT_EQ(bent.size(), 20u);
    const auto expectAt = [&](size_t v, glm::vec3 p) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(bent[v][c], p[c], 1e-6f) << "vertex " << v << " axis " << c;
        }
    };
    expectAt(16, {-1.0f, 1.25f, 0.25f});
    expectAt(8, {0.25f, 1.25f, 0.5f});
    expectAt(0, {0.25f, 0.0f, 0.25f});
}

TEST_F(SkinCliTest, infoListsSkinsJointsAndInfluences) {
    const RunResult r = run({"info", gltf("skinned_shared.gltf"), "--time", "1"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* line :
         {"skin 0 'a': 2 joint(s), nodes 0, 1\n", "skin 1 'b': 2 joint(s), nodes 2, 3\n",
          "  node 4 'tube_a': mesh 0, skin 0\n", "  node 6 'tube_c': mesh 1, skin 1\n",
          "  primitive 0: 20 vertices, 32 triangles, skinned: 8 influences per vertex (JOINTS_0, "
          "JOINTS_1), joints up to 1 weighted\n",
          "instances: 4\n",
          "  instance 0 tube_a.tube_eight.0: 20 vertices, 0 targets, skinned by "
          "2 joints after the morph\n",
          "  instance 3 plain.plain.0: 4 vertices, 0 targets\n"}) {
        EXPECT_NE(r.out.find(line), std::string::npos) << "missing: " << line << "in\n" << r.out;
    }
    EXPECT_EQ(r.out.find("not applied"), std::string::npos) << r.out;

    // The world bounds are the skinned pose's: the arm at t = 1 reaches x = -1 (the bent tip)
    // and nothing near the node's own x = 5.
    const RunResult arm = run({"info", gltf("skinned_morph.gltf"), "--time", "1"});
    ASSERT_EQ(arm.exitCode, 0) << arm.err;
    const std::vector<glm::vec3> reference = referencePositions(gltf("skinned_morph.gltf"), 1.0);
    glm::vec3 lo(1e9f);
    glm::vec3 hi(-1e9f);
    for (const glm::vec3& p : reference) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    EXPECT_NEAR(lo.x, -1.0f, 1e-6f);
    EXPECT_LT(hi.x, 1.0f);
    char expected[200];
    std::snprintf(expected, sizeof(expected),
                  "world bounds at t = 1 s: min (%.6g, %.6g, %.6g), max (%.6g, %.6g, %.6g)", lo.x,
                  lo.y, lo.z, hi.x, hi.y, hi.z);
    EXPECT_NE(arm.out.find(expected), std::string::npos) << expected << "\n" << arm.out;
}

}  // namespace
}  // namespace morph::test
