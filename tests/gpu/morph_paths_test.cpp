// The vertex and compute paths, read back from the device, equal the CPU reference within 1e-5
// for random meshes and weights; the CPU path is the reference itself.
#include <cmath>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "render/gpu_layout.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

using render::MorphPath;

constexpr float kTolerance = 1e-5f;

// (path, target count): 1 and 4 travel in push constants, 5 and 9 read the weight buffer.
class MorphPathTest : public GpuTest,
                      public ::testing::WithParamInterface<std::tuple<MorphPath, uint32_t>> {};

void expectMatchesReference(const MorphMesh& mesh, const std::vector<float>& weights,
                            const std::vector<Vertex>& actual) {
    std::vector<Vertex> expected(mesh.vertexCount());
    blendMorphTargets(mesh, weights.data(), weights.size(), expected.data());
    ASSERT_EQ(actual.size(), expected.size());
    float worstPosition = 0.0f;
    float worstNormal = 0.0f;
    for (size_t i = 0; i < expected.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            worstPosition =
                std::max(worstPosition, std::abs(actual[i].position[c] - expected[i].position[c]));
            worstNormal =
                std::max(worstNormal, std::abs(actual[i].normal[c] - expected[i].normal[c]));
        }
    }
    EXPECT_LE(worstPosition, kTolerance);
    EXPECT_LE(worstNormal, kTolerance);
}

TEST_P(MorphPathTest, readBackEqualsCpuReference) {
    const auto [path, targetCount] = GetParam();
    // 1001 vertices: not a multiple of the workgroup size, so the compute bounds check matters.
    const MorphMesh mesh = randomMorphMesh(1001, targetCount, 1234 + targetCount);
    render::RendererOptions options;
    options.width = 32;
    options.height = 32;
    options.path = path;
    std::string error;
    auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
    ASSERT_TRUE(renderer) << error;

    std::mt19937 rng(99 + targetCount);
    std::uniform_real_distribution<float> weight(-1.5f, 1.5f);
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<float> weights(targetCount);
        for (uint32_t k = 0; k < targetCount; ++k) {
            // Every third weight zero: the shaders skip zero weights, the CPU skips them too.
            weights[k] = (k + trial) % 3 == 0 ? 0.0f : weight(rng);
        }
        auto vertices = renderer->readBackMorph(weights, &error);
        ASSERT_TRUE(vertices) << error;
        SCOPED_TRACE("trial " + std::to_string(trial));
        expectMatchesReference(mesh, weights, *vertices);
    }
}

TEST_P(MorphPathTest, readBackAfterRenderingIsUnaffected) {
    const auto [path, targetCount] = GetParam();
    const MorphMesh mesh = randomMorphMesh(300, targetCount, 77);
    render::RendererOptions options;
    options.width = 48;
    options.height = 32;
    options.path = path;
    std::string error;
    auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
    ASSERT_TRUE(renderer) << error;
    const std::vector<float> first(targetCount, 0.25f);
    const std::vector<float> second(targetCount, 0.75f);
    const Image image = renderer->renderFrame(first, glm::mat4(1.0f));
    EXPECT_EQ(image.width, 48u);
    EXPECT_EQ(image.height, 32u);
    auto vertices = renderer->readBackMorph(second, &error);
    ASSERT_TRUE(vertices) << error;
    expectMatchesReference(mesh, second, *vertices);
}

INSTANTIATE_TEST_SUITE_P(
    AllPaths, MorphPathTest,
    ::testing::Combine(::testing::Values(MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu),
                       ::testing::Values(1u, 4u, 5u, 9u)),
    [](const ::testing::TestParamInfo<std::tuple<MorphPath, uint32_t>>& param) {
        return std::string(render::toString(std::get<0>(param.param))) + "_K" +
               std::to_string(std::get<1>(param.param));
    });

class RendererTest : public GpuTest {};

TEST_F(RendererTest, fewerWeightsThanTargetsCountAsZero) {
    const MorphMesh mesh = randomMorphMesh(200, 6, 5);
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute}) {
        render::RendererOptions options;
        options.path = path;
        options.width = options.height = 16;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
        ASSERT_TRUE(renderer) << error;
        const std::vector<float> some = {0.5f, -0.25f};
        auto vertices = renderer->readBackMorph(some, &error);
        ASSERT_TRUE(vertices) << error;
        expectMatchesReference(mesh, some, *vertices);
    }
}

TEST_F(RendererTest, rejectsImageSizesOutOfRange) {
    const MorphMesh mesh = randomMorphMesh(10, 1, 1);
    render::RendererOptions options;
    options.width = 0;
    std::string error;
    EXPECT_FALSE(render::MorphRenderer::create(*mContext, mesh, options, &error));
    EXPECT_NE(error.find("out of range"), std::string::npos) << error;
    options.width = render::kMaxImageSide + 1;
    EXPECT_FALSE(render::MorphRenderer::create(*mContext, mesh, options, &error));
}

TEST_F(RendererTest, instancesOfOneMeshKeepTheirOwnWeights) {
    // Two instances of a 6-target mesh (weights in buffers, not push constants) and one of a
    // 2-target mesh in one frame: each instance's read-back follows its own weights.
    const MorphMesh shared = randomMorphMesh(150, 6, 11);
    const MorphMesh other = randomMorphMesh(90, 2, 12);
    const MorphMesh* const instances[] = {&shared, &other, &shared};
    const std::vector<std::vector<float>> weights = {
        {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f}, {0.7f, -0.3f}, {-0.6f, 0.0f, 0.9f, 0.0f, 0.2f, 1.0f}};
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu}) {
        SCOPED_TRACE(render::toString(path));
        render::RendererOptions options;
        options.path = path;
        options.width = options.height = 24;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, instances, options, &error);
        ASSERT_TRUE(renderer) << error;
        ASSERT_EQ(renderer->instanceCount(), 3u);
        const render::InstanceFrame frames[] = {{weights[0], glm::mat4(1.0f)},
                                                {weights[1], glm::mat4(2.0f)},
                                                {weights[2], glm::mat4(1.0f)}};
        renderer->renderFrame(frames);
        ASSERT_EQ(renderer->lastPushConstants().size(), 3u);
        EXPECT_EQ(renderer->lastPushConstants()[0].usesActiveList(), true);
        EXPECT_EQ(renderer->lastPushConstants()[1].usesActiveList(), false);
        // The third instance's active list holds its 4 nonzero weights of 6.
        EXPECT_EQ(renderer->lastPushConstants()[2].targetCount, 4u);
        for (size_t i = 0; i < 3; ++i) {
            auto vertices = renderer->readBackMorph(weights[i], &error, i);
            ASSERT_TRUE(vertices) << error;
            expectMatchesReference(*instances[i], weights[i], *vertices);
        }
    }
}

TEST(MorphPushConstants, carryTheModelTransformAsRows) {
    // The model transform is pushed as rows of a 3x4 matrix plus the normal matrix.
    render::MorphPushConstants push{};
    glm::mat4 model(1.0f);
    model[0][0] = 2.0f;                            // scale x by 2
    model[3] = glm::vec4(1.0f, 2.0f, 3.0f, 1.0f);  // translate
    render::setModelTransform(model, push);
    EXPECT_EQ(push.modelRows[0], glm::vec4(2.0f, 0.0f, 0.0f, 1.0f));
    EXPECT_EQ(push.modelRows[1], glm::vec4(0.0f, 1.0f, 0.0f, 2.0f));
    EXPECT_EQ(push.modelRows[2], glm::vec4(0.0f, 0.0f, 1.0f, 3.0f));
    EXPECT_FLOAT_EQ(push.normalRows[0].x, 0.5f);  // inverse transpose of the scale
    EXPECT_FLOAT_EQ(push.normalRows[1].y, 1.0f);
}

}  // namespace
}  // namespace morph::test
