// The committed glTF test assets (assets/gltf/, written by tools/make_gltf_assets.cpp) through
// the loader and evaluateAsset: quantized attributes, strips and fans, a GLB hierarchy. Every
// expected number is recomputed here from the formulas the generator documents, never read back
// from the loader, so a decoding bug cannot hide behind a self-consistent round trip.
#include <gtest/gtest.h>

#include "io/gltf_assets_support.h"

namespace morph::io {
namespace {

using namespace assets_test;

// ---------------------------------------------------------------------------------------------
// quantized.gltf: intended positions (5, -2, 1) + (0.3217 i, 0.2511 j, 0.0173 i j) stored in
// millimetres as SHORT, the node's scale 1/1000 and translation (5, -2, 1) undoing it; normals
// normalize(0.25 (i - 1), 0.25 (j - 1), 1) as BYTE normalized; one target with a position delta
// of (0, 0, 0.05 + 0.01 (i + j)) and a normal delta of (0.125 i, -0.125 j, 0).

TEST(GltfAssets, quantizedAttributesDequantizeThroughTheNodeTransform) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("quantized.gltf", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    EXPECT_TRUE(contains(asset->extensionsRequired, "KHR_mesh_quantization"));
    EXPECT_TRUE(contains(asset->extensionsUsed, "KHR_mesh_quantization"));
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetPrimitive& primitive = asset->meshes[0].primitives.at(0);
    const MorphMesh& morph = primitive.mesh;
    ASSERT_EQ(morph.vertexCount(), 9u);
    EXPECT_EQ(morph.triangleIndices, gridTriangles(3));
    ASSERT_EQ(morph.targetCount(), 1u);
    ASSERT_EQ(primitive.movedAttributes.size(), 1u);
    EXPECT_TRUE(contains(primitive.movedAttributes[0], "POSITION"));
    EXPECT_TRUE(contains(primitive.movedAttributes[0], "NORMAL"));
    EXPECT_FALSE(primitive.flatNormals);

    const std::vector<DrawItem> items = evaluate(*asset, -1, 0.0);
    ASSERT_EQ(items.size(), 1u);
    const glm::dmat4& world = items[0].world;
    const double step = 0.001;                           // one quantization unit in world space
    const double positionTolerance = 0.5 * step + 1e-6;  // round to nearest, plus float slack
    const double byteStep = 1.0 / 127.0;
    for (int v = 0; v < 9; ++v) {
        const double i = v % 3;
        const double j = v / 3;
        const std::string label = "vertex " + std::to_string(v);
        const glm::dvec3 intended =
            glm::dvec3(5.0, -2.0, 1.0) + glm::dvec3(0.3217 * i, 0.2511 * j, 0.0173 * i * j);
        expectVec3(glm::vec3(transformPoint(world, morph.neutral[v].position)), intended,
                   positionTolerance, label + " world position");

        const glm::dvec3 normal = glm::normalize(glm::dvec3(0.25 * (i - 1), 0.25 * (j - 1), 1));
        // Half a step of rounding, plus room for a loader that renormalizes after decoding.
        expectVec3(morph.neutral[v].normal, normal, byteStep, label + " normal");

        const VertexDelta& delta = morph.targets[0].deltas[v];
        const glm::dvec3 worldDelta = glm::dvec3(world * glm::dvec4(glm::dvec3(delta.position), 0));
        expectVec3(glm::vec3(worldDelta), {0.0, 0.0, 0.05 + 0.01 * (i + j)}, positionTolerance,
                   label + " world position delta");
        expectVec3(delta.normal, {0.125 * i, -0.125 * j, 0.0}, 0.5 * byteStep + 1e-6,
                   label + " normal delta");
    }
}

// ---------------------------------------------------------------------------------------------
// strips_fans.gltf + strips_fans.bin: a strip (interleaved POSITION + NORMAL), a fan (no NORMAL)
// and a points primitive that the loader skips with a warning.

TEST(GltfAssets, stripsAndFansTriangulateAndPointsAreSkipped) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("strips_fans.gltf", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetMesh& mesh = asset->meshes[0];
    EXPECT_EQ(mesh.targetCount, 1u);
    ASSERT_EQ(mesh.primitives.size(), 2u) << "the POINTS primitive should be skipped";
    const bool warned =
        std::any_of(asset->warnings.begin(), asset->warnings.end(), [](std::string warning) {
            for (char& c : warning) {
                c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            }
            return warning.find("point") != std::string::npos;
        });
    EXPECT_TRUE(warned) << "no warning mentions the points primitive";

    // Strip: vertex n at (n / 2, 1 - n % 2, 0); triangle i = (i, i + 1 + i % 2, i + 2 - i % 2)
    // (spec 3.7.2.1), which keeps every triangle counter-clockwise.
    const AssetPrimitive& strip = mesh.primitives[0];
    ASSERT_EQ(strip.mesh.vertexCount(), 6u);
    EXPECT_FALSE(strip.flatNormals);
    std::vector<uint32_t> stripTriangles;
    for (uint32_t i = 0; i < 4; ++i) {
        stripTriangles.insert(stripTriangles.end(), {i, i + 1 + i % 2, i + 2 - i % 2});
    }
    EXPECT_EQ(canonicalTriangles(strip.mesh.triangleIndices), canonicalTriangles(stripTriangles));
    ASSERT_EQ(strip.mesh.targetCount(), 1u);
    for (int n = 0; n < 6; ++n) {
        const std::string label = "strip vertex " + std::to_string(n);
        expectVec3(strip.mesh.neutral[n].position, {n / 2, 1 - n % 2, 0.0}, kExact, label);
        expectVec3(strip.mesh.neutral[n].normal, {0.0, 0.0, 1.0}, kExact, label + " normal");
        expectVec3(strip.mesh.targets[0].deltas[n].position, {0.0, 0.0, 0.125 * (n + 1)}, kExact,
                   label + " delta");
    }

    // Fan: centre (4, 0, 0), rim (5, 0), (5, 1), (4, 1), (3, 1), (3, 0); triangle i =
    // (i + 1, i + 2, 0). No NORMAL, so flat normals: +Z everywhere, the fan being flat. Vertices
    // are matched by position, so a loader that unwelds them for flat shading passes too.
    const AssetPrimitive& fan = mesh.primitives[1];
    EXPECT_TRUE(fan.flatNormals);
    const glm::dvec3 fanPositions[6] = {{4, 0, 0}, {5, 0, 0}, {5, 1, 0},
                                        {4, 1, 0}, {3, 1, 0}, {3, 0, 0}};
    std::vector<uint32_t> fanIndexOf(fan.mesh.vertexCount(), 99);
    for (uint32_t v = 0; v < fan.mesh.vertexCount(); ++v) {
        for (uint32_t n = 0; n < 6; ++n) {
            if (glm::distance(glm::dvec3(fan.mesh.neutral[v].position), fanPositions[n]) < 1e-6) {
                fanIndexOf[v] = n;
            }
        }
        ASSERT_NE(fanIndexOf[v], 99u) << "fan vertex " << v << " is not a fan position";
        expectVec3(fan.mesh.neutral[v].normal, {0.0, 0.0, 1.0}, kExact, "fan normal");
        ASSERT_EQ(fan.mesh.targetCount(), 1u);
        expectVec3(fan.mesh.targets[0].deltas[v].position, {0.0, 0.0, 0.25 * fanIndexOf[v]}, kExact,
                   "fan delta");
    }
    std::vector<uint32_t> fanTriangles;
    for (uint32_t index : fan.mesh.triangleIndices) {
        ASSERT_LT(index, fan.mesh.vertexCount());
        fanTriangles.push_back(fanIndexOf[index]);
    }
    std::vector<uint32_t> expectedFan;
    for (uint32_t i = 0; i < 4; ++i) {
        expectedFan.insert(expectedFan.end(), {i + 1, i + 2, 0});
    }
    EXPECT_EQ(fan.mesh.triangleIndices.size() / 3, 4u);
    EXPECT_EQ(canonicalTriangles(fanTriangles), canonicalTriangles(expectedFan));

    // Both triangle primitives are drawn; the skipped one leaves no draw item.
    const std::vector<DrawItem> items = evaluate(*asset, -1, 0.0);
    ASSERT_EQ(items.size(), 2u);
    EXPECT_EQ(items[0].primitive, 0);
    EXPECT_EQ(items[1].primitive, 1);
}

// ---------------------------------------------------------------------------------------------
// hierarchy.glb: scene roots [2, 1, 5]; node 2 (mesh 0, at (1, 0, 0)) has children [3, 4], node 3
// (mesh 1, at (0, 2, 0)) has child 0 (mesh 2, at (0, 0, 3)), node 4 (mesh 2) scales by 2, node 1
// (mesh 1) sits at (-5, 0, 0). Meshes: a triangle, a 2 x 2 grid, a 3 x 3 grid (spacing 0.5),
// each with one target moving every vertex by (0, 0, 0.5 (mesh + 1)) and weight 1. Node 5, at
// (-1.5, 1.5, 20), carries camera 0, orthographic.

TEST(GltfAssets, glbHierarchyDrawsDepthFirstInSceneOrder) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("hierarchy.glb", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    ASSERT_EQ(asset->scenes.size(), 1u);
    EXPECT_EQ(asset->scenes[0], (std::vector<int>{2, 1, 5}));
    EXPECT_EQ(asset->defaultScene, 0);
    ASSERT_EQ(asset->nodes.size(), 6u);
    ASSERT_EQ(asset->cameras.size(), 1u);
    EXPECT_TRUE(asset->cameras[0].orthographic);
    EXPECT_EQ(asset->nodes[5].camera, 0);
    ASSERT_EQ(asset->meshes.size(), 3u);

    const uint32_t vertexCounts[3] = {3, 4, 9};
    const size_t triangleCounts[3] = {1, 2, 8};
    for (int m = 0; m < 3; ++m) {
        const AssetMesh& mesh = asset->meshes[m];
        ASSERT_EQ(mesh.primitives.size(), 1u);
        const MorphMesh& morph = mesh.primitives[0].mesh;
        const std::string label = "mesh " + std::to_string(m);
        EXPECT_EQ(mesh.targetCount, 1u) << label;
        EXPECT_EQ(morph.vertexCount(), vertexCounts[m]) << label;
        EXPECT_EQ(morph.triangleIndices.size() / 3, triangleCounts[m]) << label;
        ASSERT_EQ(morph.targetCount(), 1u) << label;
        for (const VertexDelta& delta : morph.targets[0].deltas) {
            expectVec3(delta.position, {0.0, 0.0, 0.5 * (m + 1)}, kExact, label + " delta");
        }
    }
    expectGrid(asset->meshes[2].primitives[0].mesh, 3, 0.5, "grid3");

    AssetPose pose;
    std::vector<CameraItem> cameras;
    ASSERT_TRUE(evaluateAsset(*asset, pose, &error, &cameras)) << error;
    ASSERT_EQ(cameras.size(), 1u);
    EXPECT_EQ(cameras[0].node, 5);
    EXPECT_EQ(cameras[0].camera, 0);
    expectMatrix(cameras[0].world, glm::translate(glm::dmat4(1.0), glm::dvec3(-1.5, 1.5, 20.0)),
                 "camera world");

    const std::vector<DrawItem> items = evaluate(*asset, -1, 0.0);
    ASSERT_EQ(items.size(), 5u);
    const int order[5] = {2, 3, 0, 4, 1};
    const int meshes[5] = {0, 1, 2, 2, 1};
    const glm::dvec3 origins[5] = {{1, 0, 0}, {1, 2, 0}, {1, 2, 3}, {1, 0, 0}, {-5, 0, 0}};
    const double scales[5] = {1, 1, 1, 2, 1};
    for (int i = 0; i < 5; ++i) {
        const std::string label = "draw item " + std::to_string(i);
        EXPECT_EQ(items[i].node, order[i]) << label;
        EXPECT_EQ(items[i].mesh, meshes[i]) << label;
        EXPECT_EQ(items[i].primitive, 0) << label;
        expectWeights(items[i].weights, {1.0}, 0.0, label);
        const glm::dmat4 expected =
            glm::scale(glm::translate(glm::dmat4(1.0), origins[i]), glm::dvec3(scales[i]));
        expectMatrix(items[i].world, expected, label + " world");
    }
}

}  // namespace
}  // namespace morph::io
