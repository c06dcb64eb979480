// The committed glTF test assets (assets/gltf/, written by tools/make_gltf_assets.cpp) through
// the loader and evaluateAsset. Every expected number is recomputed here from the formulas the
// generator documents, never read back from the loader, so a decoding bug cannot hide behind a
// self-consistent round trip.

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/asset.h"
#include "core/morph.h"
#include "io/gltf_loader.h"

namespace morph::io {
namespace {

constexpr float kExact = 1e-6f;  // values that are exact in float, up to the loader's arithmetic

std::optional<Asset> loadAsset(const std::string& name, std::string* error) {
    return loadGltf(std::string(VKMORPH_SOURCE_DIR "/assets/gltf/") + name, error);
}

int findAnimation(const Asset& asset, const std::string& name) {
    for (size_t i = 0; i < asset.animations.size(); ++i) {
        if (asset.animations[i].name == name) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

std::vector<DrawItem> evaluate(const Asset& asset, int animation, double time) {
    AssetPose pose;
    pose.animation = animation;
    pose.time = time;
    std::string error;
    std::optional<std::vector<DrawItem>> items = evaluateAsset(asset, pose, &error);
    EXPECT_TRUE(items.has_value()) << error;
    return items.value_or(std::vector<DrawItem>{});
}

void expectVec3(const glm::vec3& actual, const glm::dvec3& expected, double tolerance,
                const std::string& what) {
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(actual[c], expected[c], tolerance) << what << " component " << c;
    }
}

void expectWeights(const std::vector<float>& actual, const std::vector<double>& expected,
                   double tolerance, const std::string& what) {
    ASSERT_EQ(actual.size(), expected.size()) << what;
    for (size_t k = 0; k < expected.size(); ++k) {
        EXPECT_NEAR(actual[k], expected[k], tolerance) << what << " weight " << k;
    }
}

void expectMatrix(const glm::dmat4& actual, const glm::dmat4& expected, const std::string& what) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_NEAR(actual[c][r], expected[c][r], 1e-9)
                << what << " [" << c << "][" << r << "]";
        }
    }
}

glm::dvec3 transformPoint(const glm::dmat4& m, const glm::vec3& p) {
    return glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0));
}

bool contains(const std::vector<std::string>& list, const std::string& value) {
    return std::find(list.begin(), list.end(), value) != list.end();
}

// The generator's grid: vertex j * n + i at ((i - (n - 1) / 2) s, (j - (n - 1) / 2) s, 0), and
// per cell the triangles (a, b, d), (a, d, c).
glm::dvec3 gridPosition(int n, double spacing, int v) {
    const double half = 0.5 * (n - 1);
    return {(v % n - half) * spacing, (v / n - half) * spacing, 0.0};
}

std::vector<uint32_t> gridTriangles(int n) {
    std::vector<uint32_t> indices;
    for (int j = 0; j + 1 < n; ++j) {
        for (int i = 0; i + 1 < n; ++i) {
            const auto a = static_cast<uint32_t>(j * n + i);
            const uint32_t b = a + 1;
            const uint32_t c = a + static_cast<uint32_t>(n);
            const uint32_t d = c + 1;
            indices.insert(indices.end(), {a, b, d, a, d, c});
        }
    }
    return indices;
}

void expectGrid(const MorphMesh& mesh, int n, double spacing, const std::string& what) {
    ASSERT_EQ(mesh.vertexCount(), static_cast<uint32_t>(n * n)) << what;
    for (int v = 0; v < n * n; ++v) {
        const std::string label = what + " vertex " + std::to_string(v);
        expectVec3(mesh.neutral[v].position, gridPosition(n, spacing, v), kExact, label);
        expectVec3(mesh.neutral[v].normal, {0.0, 0.0, 1.0}, kExact, label + " normal");
    }
    EXPECT_EQ(mesh.triangleIndices, gridTriangles(n)) << what;
}

// Triangles as index triples rotated to start at their smallest index (keeping the winding),
// then sorted: equal for two lists with the same oriented triangles in any order or rotation.
std::vector<std::array<uint32_t, 3>> canonicalTriangles(const std::vector<uint32_t>& indices) {
    std::vector<std::array<uint32_t, 3>> triangles;
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        std::array<uint32_t, 3> tri = {indices[t], indices[t + 1], indices[t + 2]};
        while (tri[0] != std::min({tri[0], tri[1], tri[2]})) {
            tri = {tri[1], tri[2], tri[0]};
        }
        triangles.push_back(tri);
    }
    std::sort(triangles.begin(), triangles.end());
    return triangles;
}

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
        ASSERT_EQ(morph.targets[t].deltas.size(), 16u);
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
            expectVec3(morph.targets[t].deltas[v].position, expected, kExact, label);
            expectVec3(morph.targets[t].deltas[v].normal, glm::dvec3(0.0), kExact,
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

    // The --weights override beats both, and must match the target count.
    AssetPose pose;
    pose.weightsOverride = std::vector<float>{0.5f, 0.125f};
    std::optional<std::vector<DrawItem>> overridden = evaluateAsset(*asset, pose, &error);
    ASSERT_TRUE(overridden.has_value()) << error;
    ASSERT_EQ(overridden->size(), 2u);
    for (const DrawItem& item : *overridden) {
        expectWeights(item.weights, {0.5, 0.125}, 0.0, "override");
    }
    pose.weightsOverride = std::vector<float>{0.5f};
    error.clear();
    EXPECT_FALSE(evaluateAsset(*asset, pose, &error).has_value());
    EXPECT_FALSE(error.empty());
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
        ASSERT_EQ(morph.targets[k].deltas.size(), 64u) << "target " << k;
        for (int v = 0; v < 64; ++v) {
            const float z = v == k % 64 ? static_cast<float>((k + 1) / 4096.0) : 0.0f;
            const VertexDelta& d = morph.targets[k].deltas[v];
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
// hierarchy.glb: scene roots [2, 1]; node 2 (mesh 0, at (1, 0, 0)) has children [3, 4], node 3
// (mesh 1, at (0, 2, 0)) has child 0 (mesh 2, at (0, 0, 3)), node 4 (mesh 2) scales by 2, node 1
// (mesh 1) sits at (-5, 0, 0). Meshes: a triangle, a 2 x 2 grid, a 3 x 3 grid (spacing 0.5),
// each with one target moving every vertex by (0, 0, 0.5 (mesh + 1)) and weight 1.

TEST(GltfAssets, glbHierarchyDrawsDepthFirstInSceneOrder) {
    std::string error;
    const std::optional<Asset> asset = loadAsset("hierarchy.glb", &error);
    ASSERT_TRUE(asset.has_value()) << error;
    ASSERT_EQ(asset->scenes.size(), 1u);
    EXPECT_EQ(asset->scenes[0], (std::vector<int>{2, 1}));
    EXPECT_EQ(asset->defaultScene, 0);
    ASSERT_EQ(asset->nodes.size(), 5u);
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
