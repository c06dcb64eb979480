// The committed glTF test assets (assets/gltf/, written by tools/make_gltf_assets.cpp) through
// the loader and evaluateAsset: sparse targets, weight animation, node and mesh weights, 1024
// targets. Every expected number is recomputed here from the formulas the generator documents,
// never read back from the loader, so a decoding bug cannot hide behind a self-consistent round
// trip.
#include <iterator>

#include <gtest/gtest.h>

#include "io/gltf_assets_support.h"

namespace morph::io {
namespace {

using namespace assets_test;

// ---------------------------------------------------------------------------------------------
// sparse_targets.gltf: "lift" moves 1, 6, 11 by (0, 0, 0.25 (m + 1)); "push" moves 4, 9, 14 by
// (0.125 (m + 1), -0.0625 (m + 1), 0).

TEST(GltfAssets, sparseTargetsDecodeOverZeros) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("sparse_targets.gltf", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetMesh& mesh = asset->meshes[0];
    ASSERT_EQ(mesh.primitives.size(), 1u);
    EXPECT_EQ(mesh.targetCount, 2u);
    EXPECT_EQ(mesh.targetNames, (std::vector<std::string>{"lift", "push"}));
    EXPECT_EQ(mesh.weights, (std::vector<float>{0.5f, 1.0f}));

    const AssetPrimitive& primitive = mesh.primitives[0];
    const MorphMesh& morph = primitive.mesh;
    expectGrid(morph, 4, 0.5, "sparse grid");
    EXPECT_EQ(morph.triangleIndices.size() / 3, 18u);
    EXPECT_FALSE(primitive.flatNormals);
    ASSERT_EQ(morph.targetCount(), 2u);

    const uint32_t moved[2][3] = {{1, 6, 11}, {4, 9, 14}};
    for (uint32_t t = 0; t < 2; ++t) {
        // Sparse accessors without a bufferView: kept sparse, their three entries each.
        EXPECT_TRUE(morph.targets[t].sparse);
        EXPECT_EQ(morph.targets[t].sparseIndices,
                  std::vector<uint32_t>(std::begin(moved[t]), std::end(moved[t])));
        for (uint32_t v = 0; v < 16; ++v) {
            glm::dvec3 expected(0.0);
            for (int m = 0; m < 3; ++m) {
                if (moved[t][m] == v) {
                    const double step = m + 1;
                    expected = t == 0 ? glm::dvec3(0.0, 0.0, 0.25 * step)
                                      : glm::dvec3(0.125 * step, -0.0625 * step, 0.0);
                }
            }
            const std::string label =
                "target " + std::to_string(t) + " vertex " + std::to_string(v);
            expectVec3(morph.targets[t].deltaAt(v).position, expected, kExact, label);
            expectVec3(morph.targets[t].deltaAt(v).normal, glm::dvec3(0.0), kExact,
                       label + " normal");
        }
    }
    ASSERT_EQ(primitive.movedAttributes.size(), 2u);
    for (const std::vector<std::string>& attributes : primitive.movedAttributes) {
        EXPECT_TRUE(contains(attributes, "POSITION"));
        EXPECT_FALSE(contains(attributes, "NORMAL"));
    }

    // No node.weights and no animation: the draw uses mesh.weights.
    const std::vector<DrawItem> items = evaluate(*asset, -1, 0.0);
    ASSERT_EQ(items.size(), 1u);
    expectWeights(items[0].weights, {0.5, 1.0}, 0.0, "mesh weights");
    expectMatrix(items[0].world, glm::dmat4(1.0), "identity node");
}

// ---------------------------------------------------------------------------------------------
// weights_animation.gltf: three dense targets, "cubic" (CUBICSPLINE) and "step" (STEP).

constexpr double kCubicTimes[4] = {0.0, 0.5, 1.5, 2.0};
constexpr double kCubicValues[4][3] = {{0, 0, 0}, {1, 0.5, 0.25}, {0.25, 1, 0.5}, {0, 0.75, 1}};
constexpr double kCubicIn[4][3] = {
    {0.5, -0.5, 1}, {-1, 0.25, 0.5}, {0.75, -0.25, -1}, {1, -1, 0.5}};
constexpr double kCubicOut[4][3] = {
    {1, 0.5, -0.5}, {0.5, -0.75, 0.25}, {-0.5, 1, 0.75}, {0.25, 0.5, -0.25}};
constexpr double kStepTimes[3] = {0.0, 1.0, 2.0};
constexpr double kStepValues[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0.5, 1}};

// glTF 2.0 Appendix C: with t_d = t_{k+1} - t_k and s = (t - t_k) / t_d,
//   p = (2s^3 - 3s^2 + 1) v_k + t_d (s^3 - 2s^2 + s) b_k + (-2s^3 + 3s^2) v_{k+1}
//       + t_d (s^3 - s^2) a_{k+1},
// clamped to the first / last value outside the keys.
std::vector<double> expectedCubic(double t) {
    if (t <= kCubicTimes[0]) {
        return {kCubicValues[0][0], kCubicValues[0][1], kCubicValues[0][2]};
    }
    if (t >= kCubicTimes[3]) {
        return {kCubicValues[3][0], kCubicValues[3][1], kCubicValues[3][2]};
    }
    int k = 0;
    while (t >= kCubicTimes[k + 1]) {
        ++k;
    }
    const double td = kCubicTimes[k + 1] - kCubicTimes[k];
    const double s = (t - kCubicTimes[k]) / td;
    const double s2 = s * s;
    const double s3 = s2 * s;
    std::vector<double> out(3);
    for (int w = 0; w < 3; ++w) {
        out[w] = (2 * s3 - 3 * s2 + 1) * kCubicValues[k][w] +
                 td * (s3 - 2 * s2 + s) * kCubicOut[k][w] +
                 (-2 * s3 + 3 * s2) * kCubicValues[k + 1][w] + td * (s3 - s2) * kCubicIn[k + 1][w];
    }
    return out;
}

std::vector<double> expectedStep(double t) {
    int k = 0;
    while (k + 1 < 3 && t >= kStepTimes[k + 1]) {
        ++k;
    }
    return {kStepValues[k][0], kStepValues[k][1], kStepValues[k][2]};
}

TEST(GltfAssets, weightsAnimationCubicSplineAndStep) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("weights_animation.gltf", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    // Node 1 carries a perspective camera without zfar (an infinite projection).
    ASSERT_EQ(asset->cameras.size(), 1u);
    EXPECT_FALSE(asset->cameras[0].orthographic);
    EXPECT_DOUBLE_EQ(asset->cameras[0].yfov, 0.6);
    EXPECT_FALSE(asset->cameras[0].zfar.has_value());
    EXPECT_EQ(asset->nodes.at(1).camera, 0);
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetMesh& mesh = asset->meshes[0];
    EXPECT_EQ(mesh.targetCount, 3u);
    ASSERT_EQ(mesh.primitives.size(), 1u);
    const MorphMesh& morph = mesh.primitives[0].mesh;
    expectGrid(morph, 4, 0.5, "animated grid");
    ASSERT_EQ(morph.targetCount(), 3u);
    for (int v = 0; v < 16; ++v) {
        const glm::dvec3 p = gridPosition(4, 0.5, v);
        const std::string label = "vertex " + std::to_string(v);
        expectVec3(morph.targets[0].deltas[v].position, {0.0, 0.0, 0.125 * (v % 4)}, kExact,
                   "target 0 " + label);
        expectVec3(morph.targets[1].deltas[v].position, {0.0, 0.0, 0.125 * (v / 4)}, kExact,
                   "target 1 " + label);
        expectVec3(morph.targets[2].deltas[v].position, {0.25 * p.x, 0.25 * p.y, 0.0}, kExact,
                   "target 2 " + label);
    }

    const int cubic = findAnimation(*asset, "cubic");
    const int step = findAnimation(*asset, "step");
    ASSERT_GE(cubic, 0);
    ASSERT_GE(step, 0);
    const AssetAnimation& cubicAnimation = asset->animations[cubic];
    ASSERT_EQ(cubicAnimation.samplers.size(), 1u);
    const AnimationSampler& cubicSampler = cubicAnimation.samplers[0];
    EXPECT_EQ(cubicSampler.interpolation, Interpolation::CubicSpline);
    EXPECT_EQ(cubicSampler.components, 3u);
    EXPECT_EQ(cubicSampler.input, (std::vector<float>{0.0f, 0.5f, 1.5f, 2.0f}));
    EXPECT_EQ(cubicSampler.output.size(), 4u * 3u * 3u);
    EXPECT_DOUBLE_EQ(cubicAnimation.startTime(), 0.0);
    EXPECT_DOUBLE_EQ(cubicAnimation.endTime(), 2.0);
    ASSERT_EQ(cubicAnimation.channels.size(), 1u);
    EXPECT_EQ(cubicAnimation.channels[0].path, AnimationPath::Weights);
    EXPECT_EQ(cubicAnimation.channels[0].node, 0);

    for (double t : {-0.5, 0.0, 0.1, 0.25, 0.5, 0.8, 1.0, 1.25, 1.5, 1.6, 1.9, 2.0, 3.0}) {
        const std::vector<double> expected = expectedCubic(t);
        const std::string label = "cubic at t = " + std::to_string(t);
        float sampled[3] = {};
        sampleAnimation(cubicSampler, t, false, sampled);
        expectWeights({sampled[0], sampled[1], sampled[2]}, expected, 1e-5, label);
        const std::vector<DrawItem> items = evaluate(*asset, cubic, t);
        ASSERT_EQ(items.size(), 1u);
        expectWeights(items[0].weights, expected, 1e-5, label + " (evaluateAsset)");
    }
    // The tangents matter: half way through the first interval the Hermite value differs from
    // the linear one (0.5, 0.25, 0.125), so a LINEAR fallback would fail above.
    const std::vector<double> quarter = expectedCubic(0.25);
    EXPECT_GT(std::abs(quarter[0] - 0.5), 0.05);

    const AnimationSampler& stepSampler = asset->animations[step].samplers.at(0);
    EXPECT_EQ(stepSampler.interpolation, Interpolation::Step);
    for (double t : {-1.0, 0.0, 0.5, 0.999, 1.0, 1.5, 1.999, 2.0, 4.0}) {
        const std::vector<double> expected = expectedStep(t);
        const std::vector<DrawItem> items = evaluate(*asset, step, t);
        ASSERT_EQ(items.size(), 1u);
        expectWeights(items[0].weights, expected, 0.0, "step at t = " + std::to_string(t));
    }

    // No animation, no node or mesh weights: all zero.
    const std::vector<DrawItem> rest = evaluate(*asset, -1, 0.0);
    ASSERT_EQ(rest.size(), 1u);
    expectWeights(rest[0].weights, {0.0, 0.0, 0.0}, 0.0, "rest pose");
}

// ---------------------------------------------------------------------------------------------
// node_weights.gltf: node 0 (mesh weights) under node 3 (matrix), node 1 (node.weights) under
// node 2 (TRS); scene roots [2, 3].

TEST(GltfAssets, nodeWeightsOverrideMeshWeightsAndTransformsCompose) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("node_weights.gltf", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    ASSERT_EQ(asset->nodes.size(), 4u);
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetMesh& mesh = asset->meshes[0];
    EXPECT_EQ(mesh.targetCount, 2u);
    EXPECT_EQ(mesh.weights, (std::vector<float>{0.25f, 0.75f}));
    EXPECT_EQ(mesh.targetNames, (std::vector<std::string>{"lift", "slide"}));
    const MorphMesh& morph = mesh.primitives.at(0).mesh;
    expectGrid(morph, 2, 1.0, "shared quad");
    ASSERT_EQ(morph.targetCount(), 2u);
    for (int v = 0; v < 4; ++v) {
        const double step = v + 1;
        expectVec3(morph.targets[0].deltas[v].position, {0.0, 0.0, 0.5 * step}, kExact, "lift");
        expectVec3(morph.targets[1].deltas[v].position, {0.25 * step, 0.0, 0.0}, kExact, "slide");
    }
    EXPECT_TRUE(asset->nodes[0].weights.empty());
    EXPECT_EQ(asset->nodes[1].weights, (std::vector<float>{1.0f, 0.0f}));
    EXPECT_TRUE(asset->nodes[3].hasMatrix);
    EXPECT_FALSE(asset->nodes[2].hasMatrix);

    const std::vector<DrawItem> items = evaluate(*asset, -1, 0.0);
    ASSERT_EQ(items.size(), 2u);
    // Depth first from root 2, then root 3: node 1 is drawn before node 0.
    EXPECT_EQ(items[0].node, 1);
    EXPECT_EQ(items[1].node, 0);
    EXPECT_EQ(items[0].mesh, 0);
    EXPECT_EQ(items[1].mesh, 0);
    expectWeights(items[0].weights, {1.0, 0.0}, 0.0, "node.weights override");
    expectWeights(items[1].weights, {0.25, 0.75}, 0.0, "mesh.weights fallback");

    // Node 1: T(0, 1, 0) R(90 degrees about Z) S(2, 1, 0.5) T(2, 0, 0).
    const double s = std::sqrt(0.5);
    const glm::dmat4 trs = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 1.0, 0.0)) *
                           glm::mat4_cast(glm::dquat(s, 0.0, 0.0, s)) *
                           glm::scale(glm::dmat4(1.0), glm::dvec3(2.0, 1.0, 0.5));
    expectMatrix(items[0].world, trs * glm::translate(glm::dmat4(1.0), {2.0, 0.0, 0.0}),
                 "node 1 world");
    // The same by hand: (x, y, z) -> (-y, 2x + 4 + 1, z / 2) after the child's (2, 0, 0).
    const glm::dmat4& w1 = items[0].world;
    expectVec3(glm::vec3(transformPoint(w1, {0, 0, 0})), {0.0, 5.0, 0.0}, 1e-6, "n1 o");
    expectVec3(glm::vec3(transformPoint(w1, {1, 0, 0})), {0.0, 7.0, 0.0}, 1e-6, "n1 x");
    expectVec3(glm::vec3(transformPoint(w1, {0, 1, 0})), {-1.0, 5.0, 0.0}, 1e-6, "n1 y");
    expectVec3(glm::vec3(transformPoint(w1, {0, 0, 1})), {0.0, 5.0, 0.5}, 1e-6, "n1 z");

    // Node 0: the matrix (x, y, z) -> (2x, -2z, 2y) + (0, 0, -3), after the child's (-2, 0, 0).
    const glm::dmat4 matrix(2, 0, 0, 0, 0, 0, 2, 0, 0, -2, 0, 0, 0, 0, -3, 1);
    expectMatrix(items[1].world, matrix * glm::translate(glm::dmat4(1.0), {-2.0, 0.0, 0.0}),
                 "node 0 world");
    const glm::dmat4& w0 = items[1].world;
    expectVec3(glm::vec3(transformPoint(w0, {0, 0, 0})), {-4.0, 0.0, -3.0}, 1e-6, "n0 o");
    expectVec3(glm::vec3(transformPoint(w0, {0, 0, 1})), {-4.0, -2.0, -3.0}, 1e-6, "n0 z");
    expectVec3(glm::vec3(transformPoint(w0, {0, 1, 0})), {-4.0, 0.0, -1.0}, 1e-6, "n0 y");
}

// ---------------------------------------------------------------------------------------------
// targets_1024.gltf: target k moves vertex k % 64 by (0, 0, (k + 1) / 4096); mesh.weights 1 at 0,
// 0.5 at 513, 0.25 at 1023; "pulse" goes linearly from 0 (t = 0) to ((7 k) % 16) / 16 (t = 2).

constexpr int kManyTargets = 1024;

double pulseWeight(int k, double t) {
    const double a = std::clamp(t / 2.0, 0.0, 1.0);
    return a * ((7 * k) % 16) / 16.0;
}

// The morphed grid by the formula: vertex v rises by sum over k = v (mod 64) of w_k (k + 1) / 4096.
void expectManyTargetsMorph(const MorphMesh& morph, const std::vector<double>& weights,
                            const std::string& what) {
    std::vector<float> w(weights.begin(), weights.end());
    std::vector<Vertex> out(morph.vertexCount());
    blendMorphTargets(morph, w.data(), w.size(), out.data());
    for (int v = 0; v < 64; ++v) {
        double rise = 0.0;
        for (int k = v; k < kManyTargets; k += 64) {
            rise += weights[k] * (k + 1) / 4096.0;
        }
        const glm::dvec3 expected = gridPosition(8, 0.25, v) + glm::dvec3(0.0, 0.0, rise);
        expectVec3(out[v].position, expected, 1e-5, what + " vertex " + std::to_string(v));
    }
}

TEST(GltfAssets, targets1024SparseOneVertexEachAndPulseAnimation) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("targets_1024.gltf", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetMesh& mesh = asset->meshes[0];
    EXPECT_EQ(mesh.targetCount, static_cast<uint32_t>(kManyTargets));
    const MorphMesh& morph = mesh.primitives.at(0).mesh;
    expectGrid(morph, 8, 0.25, "8 x 8 grid");
    EXPECT_EQ(morph.triangleIndices.size() / 3, 98u);
    ASSERT_EQ(morph.targetCount(), static_cast<uint32_t>(kManyTargets));
    int wrong = 0;
    for (int k = 0; k < kManyTargets; ++k) {
        // A sparse accessor of one entry over zeros: kept sparse, one vertex each.
        EXPECT_TRUE(morph.targets[k].sparse) << "target " << k;
        ASSERT_EQ(morph.targets[k].deltas.size(), 1u) << "target " << k;
        for (int v = 0; v < 64; ++v) {
            const float z = v == k % 64 ? static_cast<float>((k + 1) / 4096.0) : 0.0f;
            const VertexDelta d = morph.targets[k].deltaAt(static_cast<uint32_t>(v));
            if (d.position != glm::vec3(0.0f, 0.0f, z) || d.normal != glm::vec3(0.0f)) {
                if (++wrong <= 5) {  // a handful is enough to diagnose, not 65536 lines
                    ADD_FAILURE() << "target " << k << " vertex " << v << ": expected (0, 0, " << z
                                  << "), got (" << d.position.x << ", " << d.position.y << ", "
                                  << d.position.z << ")";
                }
            }
        }
    }
    EXPECT_EQ(wrong, 0);

    std::vector<double> meshWeights(kManyTargets, 0.0);
    meshWeights[0] = 1.0;
    meshWeights[513] = 0.5;
    meshWeights[1023] = 0.25;
    const std::vector<DrawItem> rest = evaluate(*asset, -1, 0.0);
    ASSERT_EQ(rest.size(), 1u);
    expectWeights(rest[0].weights, meshWeights, 0.0, "mesh weights");
    expectManyTargetsMorph(morph, meshWeights, "mesh weights");

    const int pulse = findAnimation(*asset, "pulse");
    ASSERT_GE(pulse, 0);
    for (double t : {0.0, 0.5, 1.25, 2.0, 5.0}) {
        std::vector<double> expected(kManyTargets);
        for (int k = 0; k < kManyTargets; ++k) {
            expected[k] = pulseWeight(k, t);
        }
        const std::string label = "pulse at t = " + std::to_string(t);
        const std::vector<DrawItem> items = evaluate(*asset, pulse, t);
        ASSERT_EQ(items.size(), 1u);
        expectWeights(items[0].weights, expected, 1e-6, label);
        expectManyTargetsMorph(morph, expected, label);
    }
}

}  // namespace
}  // namespace morph::io
