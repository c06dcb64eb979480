// The store under device limits lowered to small sizes (render::setStoreLimitsForTests), so the
// split of a dense store across texel views and buffers, and the refusals, run in CI at a few
// thousand vertices: a split store morphs exactly as one view does, a mesh needing more views
// than the shaders have is refused naming the limit, and the memory pre-check counts every
// buffer of the renderer, not the deltas alone.
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "core/delta_format.h"
#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "render/morph_renderer.h"
#include "render/morph_target_buffers.h"

namespace morph::test {
namespace {

using render::MorphPath;
using render::StoreLimits;

// 1001 vertices: not a multiple of the workgroup size.
constexpr uint32_t kVertices = 1001;

class StoreLimitsTest : public GpuTest {
protected:
    void TearDown() override {
        render::setStoreLimitsForTests(StoreLimits{});
        GpuTest::TearDown();
    }

    std::unique_ptr<render::MorphRenderer> renderer(const MorphMesh& mesh, MorphPath path,
                                                    std::string* error) {
        render::RendererOptions options;
        options.width = options.height = 16;
        options.path = path;
        return render::MorphRenderer::create(*mContext, mesh, options, error);
    }

    // The read-back equals the CPU reference bit for bit (on lavapipe) for all-active weights
    // (8 leading dense terms from several views, the rest in the loop) and for weights with
    // zeros, whose active list maps later terms into other views.
    void expectExact(const MorphMesh& mesh, MorphPath path) {
        SCOPED_TRACE(render::toString(path));
        std::string error;
        auto morph = renderer(mesh, path, &error);
        ASSERT_TRUE(morph) << error;
        const float tolerance = isLavapipe() ? 0.0f : 1e-5f;
        for (uint32_t trial = 0; trial < 2; ++trial) {
            std::vector<float> weights(mesh.targetCount());
            for (uint32_t k = 0; k < weights.size(); ++k) {
                weights[k] = trial == 1 && k % 3 == 1 ? 0.0f : 0.2f + 0.1f * static_cast<float>(k);
            }
            const auto actual = morph->readBackMorph(weights, &error);
            ASSERT_TRUE(actual) << error;
            std::vector<Vertex> expected(mesh.vertexCount());
            blendMorphTargets(mesh, weights.data(), weights.size(), expected.data());
            uint32_t mismatches = 0;
            for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
                for (int c = 0; c < 3; ++c) {
                    mismatches +=
                        std::abs((*actual)[v].position[c] - expected[v].position[c]) > tolerance ||
                        std::abs((*actual)[v].normal[c] - expected[v].normal[c]) > tolerance;
                }
            }
            EXPECT_EQ(mismatches, 0u) << "trial " << trial;
        }
    }
};

TEST_F(StoreLimitsTest, denseStoreSplitAcrossViewsMorphsExactly) {
    // Three targets' texels per view: ten dense targets with normals need four position and
    // four normal views.
    render::setStoreLimitsForTests({.maxTexels = 3 * kVertices});
    MorphMesh mesh = randomMorphMesh(kVertices, 10, 41);
    vk::CommandRunner commands(*mContext);
    std::string error;
    auto store = render::MorphTargetBuffers::create(*mContext, commands, mesh,
                                                    render::TargetStorage::Auto, &error);
    ASSERT_TRUE(store) << error;
    EXPECT_EQ(store->densePositionViews(), 4u);
    EXPECT_EQ(store->shape().denseViews, 4u);
    EXPECT_EQ(store->shape().slotsPerView, 3u);
    store.reset();
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute}) {
        expectExact(mesh, path);
    }

    // Split by buffer size instead, with 16-bit texels (8 bytes): two targets per buffer.
    render::setStoreLimitsForTests({.maxBufferBytes = 2 * kVertices * 8});
    MorphMesh half = randomMorphMesh(kVertices, 7, 42);
    ASSERT_TRUE(quantizeDeltas(half, DeltaFormat::F16, &error)) << error;
    store = render::MorphTargetBuffers::create(*mContext, commands, half,
                                               render::TargetStorage::Auto, &error);
    ASSERT_TRUE(store) << error;
    EXPECT_EQ(store->densePositionViews(), 4u);
    store.reset();
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute}) {
        expectExact(half, path);
    }
}

TEST_F(StoreLimitsTest, moreViewsThanTheShadersHaveAreRefusedNamingTheLimit) {
    // Two targets per view: ten targets need five.
    render::setStoreLimitsForTests({.maxTexels = 2 * kVertices});
    const MorphMesh mesh = randomMorphMesh(kVertices, 10, 43);
    std::string error;
    EXPECT_FALSE(renderer(mesh, MorphPath::Compute, &error));
    EXPECT_NE(error.find("10 dense targets of 1001 vertices need 5 texel views of at most 2 "
                         "targets on " +
                         mContext->gpu().name + " (2002 texels, maxTexelBufferElements"),
              std::string::npos)
        << error;
    // One target bigger than a view.
    render::setStoreLimitsForTests({.maxTexels = kVertices - 1});
    EXPECT_FALSE(renderer(mesh, MorphPath::Vertex, &error));
    EXPECT_NE(error.find("more than one texel view of " + mContext->gpu().name +
                         " holds (1000 "
                         "texels"),
              std::string::npos)
        << error;
    // The CPU path stores no deltas on the device: the same limits do not concern it.
    EXPECT_TRUE(renderer(mesh, MorphPath::Cpu, &error)) << error;
}

TEST_F(StoreLimitsTest, memoryPrecheckCountsEveryBufferAndNamesBothSizes) {
    const MorphMesh mesh = randomMorphMesh(kVertices, 4, 44);
    const uint64_t deltaBytes = uint64_t{kVertices} * 4 * 2 * 12;  // positions and normals
    const uint64_t neutralBytes = uint64_t{kVertices} * sizeof(Vertex);
    // Room for the deltas and the neutral vertices, not for the indices, the morphed output,
    // the active list and the frame.
    const uint64_t heap = deltaBytes + neutralBytes + 1;
    render::setStoreLimitsForTests({.heapBytes = heap});
    std::string error;
    EXPECT_FALSE(renderer(mesh, MorphPath::Compute, &error));
    const std::string available =
        "more than the " + std::to_string(heap) + " bytes of " + mContext->gpu().name;
    ASSERT_NE(error.find(available), std::string::npos) << error;
    ASSERT_NE(error.find(" of deltas, "), std::string::npos) << error;
    // "... need N bytes of device memory (D of deltas, O of vertices, ...)": N = D + O, D the
    // store's own bytes.
    const size_t needAt = error.find(" need ") + 6;
    const uint64_t needed = std::stoull(error.substr(needAt));
    const size_t deltasAt = error.find("(", needAt) + 1;
    EXPECT_EQ(std::stoull(error.substr(deltasAt)), deltaBytes) << error;
    const size_t otherAt = error.find(" of deltas, ") + 12;
    const uint64_t other = std::stoull(error.substr(otherAt));
    EXPECT_EQ(needed, deltaBytes + other) << error;
    // The other buffers: neutral, indices, morphed output at least.
    EXPECT_GE(other, 2 * neutralBytes + mesh.triangleIndices.size() * sizeof(uint32_t)) << error;
    // Exactly that much memory is enough.
    render::setStoreLimitsForTests({.heapBytes = needed});
    EXPECT_TRUE(renderer(mesh, MorphPath::Compute, &error)) << error;
}

}  // namespace
}  // namespace morph::test
