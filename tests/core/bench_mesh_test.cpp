#include "core/bench_mesh.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/morph.h"

namespace morph {
namespace {

uint32_t movedVertices(const MorphTarget& target) {
    uint32_t moved = 0;
    for (const VertexDelta& d : target.deltas) {
        moved += d.position != glm::vec3(0.0f) ? 1u : 0u;
    }
    return moved;
}

TEST(BenchMesh, exactlyNVerticesAndValidTriangles) {
    for (uint32_t n : {4u, 5u, 1000u, 4001u}) {
        const MorphMesh mesh = makeBenchMesh({n, 2, 1.0, 7});
        EXPECT_EQ(mesh.vertexCount(), n);
        ASSERT_FALSE(mesh.triangleIndices.empty());
        EXPECT_EQ(mesh.triangleIndices.size() % 3, 0u);
        for (uint32_t index : mesh.triangleIndices) {
            EXPECT_LT(index, n);
        }
    }
}

TEST(BenchMesh, eachTargetMovesABandOfTheDensity) {
    const MorphMesh mesh = makeBenchMesh({1000, 5, 0.25, 3});
    ASSERT_EQ(mesh.targetCount(), 5u);
    EXPECT_EQ(benchBandVertices(1000, 0.25), 250u);
    EXPECT_EQ(benchBandVertices(1000, 0.0001), 1u);
    for (const MorphTarget& target : mesh.targets) {
        EXPECT_EQ(movedVertices(target), 250u);
        for (const VertexDelta& d : target.deltas) {
            EXPECT_EQ(d.normal, glm::vec3(0.0f));
        }
    }
}

TEST(BenchMesh, sameSpecSameMesh) {
    const MorphMesh a = makeBenchMesh({500, 3, 0.5, 11});
    const MorphMesh b = makeBenchMesh({500, 3, 0.5, 11});
    for (size_t k = 0; k < a.targets.size(); ++k) {
        for (size_t i = 0; i < a.targets[k].deltas.size(); ++i) {
            ASSERT_EQ(a.targets[k].deltas[i].position, b.targets[k].deltas[i].position);
        }
    }
}

TEST(BenchMesh, seedBlendEqualsReferenceOnABenchMesh) {
    const MorphMesh mesh = makeBenchMesh({777, 6, 0.3, 5});
    const std::vector<float> weights = {0.3f, 0.0f, -0.7f, 1.0f, 0.0f, 0.45f};
    std::vector<Vertex> reference(mesh.vertexCount());
    std::vector<Vertex> seed(mesh.vertexCount());
    blendMorphTargets(mesh, weights.data(), weights.size(), reference.data());
    blendSeed(mesh, weights.data(), weights.size(), seed.data());
    for (uint32_t i = 0; i < mesh.vertexCount(); ++i) {
        ASSERT_EQ(seed[i].position, reference[i].position) << "vertex " << i;
        ASSERT_EQ(seed[i].normal, reference[i].normal) << "vertex " << i;
    }
}

}  // namespace
}  // namespace morph

namespace morph {
namespace {

// bench --joints: every vertex's four weights are the cubic B-spline basis, >= 0 and summing to
// 1; they reach only joints 0..J-1; a joint's matrix turns about its own pivot, which stays put.
TEST(BenchMesh, skinningByJJointsIsAPartitionOfUnity) {
    for (uint32_t joints : {1u, 4u, 37u}) {
        SCOPED_TRACE(joints);
        MorphMesh mesh = makeBenchMesh({1000, 1, 1.0, 7});
        skinBenchMesh(mesh, joints);
        ASSERT_EQ(mesh.skin.influencesPerVertex, 4u);
        for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
            double sum = 0.0;
            for (uint32_t i = 0; i < 4; ++i) {
                const float w = mesh.skin.weights[size_t{v} * 4 + i];
                EXPECT_GE(w, 0.0f);
                EXPECT_LT(mesh.skin.joints[size_t{v} * 4 + i], joints);
                sum += w;
            }
            EXPECT_NEAR(sum, 1.0, 1e-6) << "vertex " << v;
        }
        EXPECT_EQ(mesh.skin.largestJoint, joints - 1);
        const std::vector<glm::mat4> matrices = benchJointMatrices(joints, 3);
        ASSERT_EQ(matrices.size(), joints);
        const float pivot = -1.0f + 1.0f / static_cast<float>(joints);  // joint 0's
        const glm::vec4 moved = matrices[0] * glm::vec4(pivot, 0.0f, 0.0f, 1.0f);
        EXPECT_NEAR(moved.x, pivot, 1e-6f);
        EXPECT_NEAR(moved.y, 0.0f, 1e-6f);
        EXPECT_NE(matrices[0][0][1], 0.0f);  // it does turn
    }
}

}  // namespace
}  // namespace morph
