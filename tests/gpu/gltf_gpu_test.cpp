// glTF assets on the device: for the generated test assets (assets/gltf/) and, where present,
// the Khronos samples in tests/data/gltf, every primitive's read-back on every path equals the
// CPU reference within 1e-5 at several times, its extra attributes (TANGENT, TEXCOORD_n,
// COLOR_n) included; 1024 targets included.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/asset.h"
#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "io/gltf_loader.h"
#include "render/morph_renderer.h"
#include "test_data.h"

namespace morph::test {
namespace {

namespace fs = std::filesystem;
using render::MorphPath;

struct AssetCase {
    std::string path;
    std::vector<double> times;
};

std::vector<AssetCase> assetCases() {
    std::vector<AssetCase> cases;
    const fs::path generated = fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf";
    for (const char* name :
         {"sparse_targets.gltf", "weights_animation.gltf", "node_weights.gltf", "targets_1024.gltf",
          "quantized.gltf", "strips_fans.gltf", "hierarchy.glb"}) {
        cases.push_back({(generated / name).string(), {0.0, 0.37, 1.0, 1.9}});
    }
    for (const char* name :
         {"SimpleMorph/glTF/SimpleMorph.gltf", "SimpleMorph/glTF-Embedded/SimpleMorph.gltf",
          "AnimatedMorphCube/glTF/AnimatedMorphCube.gltf",
          "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
          "AnimatedMorphCube/glTF-Quantized/AnimatedMorphCube.gltf",
          "MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf"}) {
        cases.push_back({khronosSample(name).string(), {0.0, 0.5, 1.25, 2.0}});
    }
    return cases;
}

class GltfPathTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {};

TEST_P(GltfPathTest, everyPrimitiveMatchesTheCpuReference) {
    const MorphPath path = GetParam();
    float worst = 0.0f;
    float worstExtra = 0.0f;
    size_t checkedPrimitives = 0;
    size_t checkedExtras = 0;
    for (const AssetCase& c : assetCases()) {
        SCOPED_TRACE(c.path);
        std::string error;
        const std::optional<Asset> asset = io::loadGltf(c.path, &error);
        ASSERT_TRUE(asset) << error;
        AssetPose pose;
        pose.animation = asset->animations.empty() ? -1 : 0;
        const std::optional<std::vector<DrawItem>> first = evaluateAsset(*asset, pose, &error);
        ASSERT_TRUE(first) << error;
        std::vector<const MorphMesh*> instances;
        for (const DrawItem& item : *first) {
            instances.push_back(&asset->meshes[item.mesh].primitives[item.primitive].mesh);
        }
        render::RendererOptions options;
        options.width = options.height = 16;
        options.path = path;
        auto renderer = render::MorphRenderer::create(*mContext, instances, options, &error);
        ASSERT_TRUE(renderer) << error;
        for (double t : c.times) {
            pose.time = t;
            const std::optional<std::vector<DrawItem>> items = evaluateAsset(*asset, pose, &error);
            ASSERT_TRUE(items) << error;
            for (size_t i = 0; i < items->size(); ++i) {
                const MorphMesh& mesh = *instances[i];
                const std::vector<float>& weights = (*items)[i].weights;
                auto morphed = renderer->readBackMorphed(weights, &error, i);
                ASSERT_TRUE(morphed) << error;
                const std::vector<Vertex>* actual = &morphed->vertices;
                std::vector<float> expectedExtras(extraAttributeOffsets(mesh).back());
                blendExtraAttributes(mesh, weights.data(),
                                     std::min<size_t>(weights.size(), mesh.targetCount()),
                                     expectedExtras.data());
                ASSERT_EQ(morphed->extras.size(), expectedExtras.size());
                for (size_t e = 0; e < expectedExtras.size(); ++e) {
                    worstExtra =
                        std::max(worstExtra, std::abs(morphed->extras[e] - expectedExtras[e]));
                }
                checkedExtras += mesh.extras.size();
                std::vector<Vertex> expected(mesh.vertexCount());
                blendMorphTargets(mesh, weights.data(),
                                  std::min<size_t>(weights.size(), mesh.targetCount()),
                                  expected.data());
                for (size_t v = 0; v < expected.size(); ++v) {
                    for (int a = 0; a < 3; ++a) {
                        worst = std::max(
                            worst, std::abs((*actual)[v].position[a] - expected[v].position[a]));
                        worst = std::max(worst,
                                         std::abs((*actual)[v].normal[a] - expected[v].normal[a]));
                    }
                }
                ++checkedPrimitives;
            }
        }
    }
    std::printf("%s path: %zu primitive poses checked, largest difference %.3g\n",
                render::toString(path), checkedPrimitives, static_cast<double>(worst));
    std::printf("%s path: %zu extra attribute poses checked, largest difference %.3g\n",
                render::toString(path), checkedExtras, static_cast<double>(worstExtra));
    EXPECT_GT(checkedPrimitives, 0u);
    EXPECT_LE(worst, 1e-5f);
    // The extras come from the Khronos samples (AnimatedMorphCube's TANGENT and TEXCOORD_0,
    // MorphPrimitivesTest's TEXCOORD_0), which are part of the repository.
    EXPECT_GT(checkedExtras, 0u);
    EXPECT_LE(worstExtra, 1e-5f);
}

// assets/gltf/sparse_targets.gltf's targets are sparse accessors without a bufferView, kept
// sparse by the loader: on every path the read-back equals the CPU reference exactly on
// lavapipe, and the reference equals the blend of the same targets held dense, bit for bit.
TEST_P(GltfPathTest, keptSparseTargetsMatchTheReferenceExactly) {
    const MorphPath path = GetParam();
    std::string error;
    const std::optional<Asset> asset = io::loadGltf(
        (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / "sparse_targets.gltf").string(),
        &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    ASSERT_GE(mesh.targetCount(), 1u);
    MorphMesh dense = mesh;
    for (MorphTarget& target : dense.targets) {
        EXPECT_TRUE(target.sparse) << target.name;
        EXPECT_LT(target.deltas.size(), mesh.vertexCount()) << target.name;
        target = denseTarget(target, mesh.vertexCount());
    }
    render::RendererOptions options;
    options.width = options.height = 16;
    options.path = path;
    auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
    ASSERT_TRUE(renderer) << error;
    const float tolerance = isLavapipe() ? 0.0f : 1e-5f;
    const std::vector<std::vector<float>> weightSets = {
        {0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, -0.75f}, {0.5f, 0.25f}, {-1.25f, 2.0f}};
    for (const std::vector<float>& weights : weightSets) {
        const size_t used = std::min<size_t>(weights.size(), mesh.targetCount());
        std::vector<Vertex> expected(mesh.vertexCount());
        std::vector<Vertex> fromDense(mesh.vertexCount());
        blendMorphTargets(mesh, weights.data(), used, expected.data());
        blendMorphTargets(dense, weights.data(), used, fromDense.data());
        ASSERT_EQ(std::memcmp(expected.data(), fromDense.data(), expected.size() * sizeof(Vertex)),
                  0);
        auto actual = renderer->readBackMorph(weights, &error);
        ASSERT_TRUE(actual) << error;
        for (size_t v = 0; v < expected.size(); ++v) {
            for (int a = 0; a < 3; ++a) {
                EXPECT_LE(std::abs((*actual)[v].position[a] - expected[v].position[a]), tolerance)
                    << "vertex " << v;
                EXPECT_LE(std::abs((*actual)[v].normal[a] - expected[v].normal[a]), tolerance)
                    << "vertex " << v;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllPaths, GltfPathTest,
                         ::testing::Values(MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

}  // namespace
}  // namespace morph::test
