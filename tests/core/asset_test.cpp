#include "core/asset.h"
#include "core/morph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace morph {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kTolerance = 1e-5f;

AnimationSampler makeSampler(Interpolation interpolation, std::vector<float> input,
                             std::vector<float> output, uint32_t components) {
    AnimationSampler sampler;
    sampler.interpolation = interpolation;
    sampler.input = std::move(input);
    sampler.output = std::move(output);
    sampler.components = components;
    return sampler;
}

std::vector<float> sample(const AnimationSampler& sampler, double t, bool rotation = false) {
    std::vector<float> out(sampler.components, -999.0f);
    sampleAnimation(sampler, t, rotation, out.data());
    return out;
}

void expectValues(const std::vector<float>& actual, const std::vector<float>& expected,
                  float tolerance = kTolerance) {
    ASSERT_EQ(actual.size(), expected.size());
    for (size_t i = 0; i < actual.size(); ++i) {
        EXPECT_NEAR(actual[i], expected[i], tolerance) << "component " << i;
    }
}

float length4(const std::vector<float>& q) {
    return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}

// The cubic Hermite segment in power form, p(s) = A s³ + B s² + C s + D, derived from the
// conditions p(0) = v0, p(1) = v1, p'(0) = td·b0, p'(1) = td·a1: an independent way of writing
// the spec's basis functions.
double hermitePowerForm(double v0, double b0, double v1, double a1, double td, double s) {
    const double m0 = td * b0;
    const double m1 = td * a1;
    const double d = v0;
    const double c = m0;
    const double b = 3.0 * (v1 - v0) - 2.0 * m0 - m1;
    const double a = 2.0 * (v0 - v1) + m0 + m1;
    return ((a * s + b) * s + c) * s + d;
}

// ---------------------------------------------------------------------------------------------
// sampleAnimation

TEST(SampleAnimationStep, holdsTheKeyAtOrBeforeT) {
    const AnimationSampler sampler =
        makeSampler(Interpolation::Step, {1.0f, 2.0f, 4.0f}, {10.0f, 20.0f, 40.0f}, 1);
    EXPECT_EQ(sample(sampler, 0.0)[0], 10.0f);  // before the first key: the first value
    EXPECT_EQ(sample(sampler, 1.0)[0], 10.0f);  // at a key: that key
    EXPECT_EQ(sample(sampler, 1.5)[0], 10.0f);  // between: the key before
    EXPECT_EQ(sample(sampler, 2.0)[0], 20.0f);  // at the next key: the next value, no lag
    EXPECT_EQ(sample(sampler, 3.99)[0], 20.0f);
    EXPECT_EQ(sample(sampler, 4.0)[0], 40.0f);    // at the last key
    EXPECT_EQ(sample(sampler, 100.0)[0], 40.0f);  // after: the last value
}

TEST(SampleAnimationStep, vec3) {
    const AnimationSampler sampler =
        makeSampler(Interpolation::Step, {0.0f, 1.0f}, {1, 2, 3, 4, 5, 6}, 3);
    expectValues(sample(sampler, 0.999), {1, 2, 3});
    expectValues(sample(sampler, 1.0), {4, 5, 6});
}

TEST(SampleAnimationLinear, scalar) {
    // Non-uniform spacing: 2 s, then 1 s.
    const AnimationSampler sampler =
        makeSampler(Interpolation::Linear, {0.0f, 2.0f, 3.0f}, {0.0f, 4.0f, 10.0f}, 1);
    EXPECT_NEAR(sample(sampler, 0.5)[0], 1.0f, kTolerance);  // 4 · 0.5/2
    EXPECT_NEAR(sample(sampler, 2.5)[0], 7.0f, kTolerance);  // 4 + 6 · 0.5
    EXPECT_EQ(sample(sampler, 2.0)[0], 4.0f);
    EXPECT_EQ(sample(sampler, 3.0)[0], 10.0f);
}

TEST(SampleAnimationLinear, vec3) {
    const AnimationSampler sampler =
        makeSampler(Interpolation::Linear, {1.0f, 3.0f}, {0, 0, 0, 2, 4, -6}, 3);
    expectValues(sample(sampler, 1.5), {0.5f, 1.0f, -1.5f});  // s = 0.25
    expectValues(sample(sampler, 2.0), {1.0f, 2.0f, -3.0f});
}

TEST(SampleAnimationLinear, clampsOutsideTheKeys) {
    const AnimationSampler sampler =
        makeSampler(Interpolation::Linear, {1.0f, 3.0f}, {0, 0, 0, 2, 4, -6}, 3);
    expectValues(sample(sampler, -5.0), {0, 0, 0});
    expectValues(sample(sampler, 1.0), {0, 0, 0});
    expectValues(sample(sampler, 3.0), {2, 4, -6});
    expectValues(sample(sampler, 7.0), {2, 4, -6});
    expectValues(sample(sampler, std::nan("")), {0, 0, 0});
}

TEST(SampleAnimationLinear, rotationTakesTheShortestPath) {
    // Key 1 is 90° about z, stored negated (-q is the same rotation), so dot(q0, q1) < 0. The
    // short way from identity is 90° about +z; the halfway point is 45° about +z.
    const float c45 = static_cast<float>(std::cos(kPi / 4.0));
    const AnimationSampler sampler =
        makeSampler(Interpolation::Linear, {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0, -c45, -c45}, 4);
    const std::vector<float> half = sample(sampler, 0.5, true);
    expectValues(half, {0, 0, static_cast<float>(std::sin(kPi / 8.0)),
                        static_cast<float>(std::cos(kPi / 8.0))});
    EXPECT_NEAR(length4(half), 1.0f, 1e-6f);
    const std::vector<float> quarter = sample(sampler, 0.25, true);
    expectValues(quarter, {0, 0, static_cast<float>(std::sin(kPi / 16.0)),
                           static_cast<float>(std::cos(kPi / 16.0))});
    EXPECT_NEAR(length4(quarter), 1.0f, 1e-6f);
}

TEST(SampleAnimationLinear, rotationIsSlerpNotLerp) {
    // 0° to 120° about x: at s = 0.25 slerp gives exactly 30°; a normalized lerp would not.
    const double half = kPi / 3.0;  // half of 120°
    const AnimationSampler sampler = makeSampler(
        Interpolation::Linear, {0.0f, 2.0f},
        {0, 0, 0, 1, static_cast<float>(std::sin(half)), 0, 0, static_cast<float>(std::cos(half))},
        4);
    const std::vector<float> q = sample(sampler, 0.5, true);
    expectValues(q, {static_cast<float>(std::sin(kPi / 12.0)), 0, 0,
                     static_cast<float>(std::cos(kPi / 12.0))});
}

TEST(SampleAnimationLinear, rotationKeysAreReturnedNormalized) {
    const AnimationSampler sampler =
        makeSampler(Interpolation::Linear, {0.0f, 1.0f}, {0, 0, 0, 2, 0, 0, 3, 0}, 4);
    expectValues(sample(sampler, 0.0, true), {0, 0, 0, 1});
    expectValues(sample(sampler, 1.0, true), {0, 0, 1, 0});
    expectValues(sample(sampler, 9.0, true), {0, 0, 1, 0});
}

TEST(SampleAnimationLinear, weightsWithThreeTargets) {
    const AnimationSampler sampler =
        makeSampler(Interpolation::Linear, {0.0f, 1.0f}, {0.0f, 0.5f, 1.0f, 1.0f, 0.5f, 0.0f}, 3);
    expectValues(sample(sampler, 0.25), {0.25f, 0.5f, 0.75f});
}

TEST(SampleAnimationCubic, reproducesCubicsWithNonUniformSpacing) {
    // Keys at t = 0, 2, 3 (spacing 2 then 1). On [0, 2] the values and tangents are those of
    // f(t) = t³ - t, on [2, 3] those of g(t) = f(t) + 5 (t - 2)(t - 3). A Hermite segment whose
    // tangents are the derivatives in t (the spec scales them by the spacing) reproduces a cubic
    // exactly, so the expected values are f and g themselves. The middle key has a corner:
    // in-tangent f'(2) = 11, out-tangent g'(2) = 6; g'(3) = 31. a_0 and b_2 are never used.
    //                      a_k     v_k    b_k
    const std::vector<float> output = {100.0f, 0.0f,  -1.0f,     // t = 0: f(0) = 0, f'(0) = -1
                                       11.0f,  6.0f,  6.0f,      // t = 2
                                       31.0f,  24.0f, -100.0f};  // t = 3: g(3) = 24
    const AnimationSampler sampler =
        makeSampler(Interpolation::CubicSpline, {0.0f, 2.0f, 3.0f}, output, 1);
    const auto f = [](double t) { return t * t * t - t; };
    const auto g = [&](double t) { return f(t) + 5.0 * (t - 2.0) * (t - 3.0); };
    EXPECT_NEAR(sample(sampler, 0.5)[0], f(0.5), kTolerance);  // -0.375
    EXPECT_NEAR(sample(sampler, 1.0)[0], f(1.0), kTolerance);  // 0
    EXPECT_NEAR(sample(sampler, 1.5)[0], f(1.5), kTolerance);
    EXPECT_NEAR(sample(sampler, 2.5)[0], g(2.5), kTolerance);  // 11.875
    EXPECT_NEAR(sample(sampler, 2.9)[0], g(2.9), kTolerance);
    // At and outside the keys: v_k, never a tangent.
    EXPECT_EQ(sample(sampler, 0.0)[0], 0.0f);
    EXPECT_EQ(sample(sampler, 2.0)[0], 6.0f);
    EXPECT_EQ(sample(sampler, 3.0)[0], 24.0f);
    EXPECT_EQ(sample(sampler, -1.0)[0], 0.0f);
    EXPECT_EQ(sample(sampler, 4.0)[0], 24.0f);
}

TEST(SampleAnimationCubic, matchesThePowerFormWithArbitraryTangents) {
    // Three components, two intervals of spacing 0.5 and 2.5: checks the [a, v, b] stride.
    const std::vector<float> input = {1.0f, 1.5f, 4.0f};
    std::vector<float> output;
    for (int k = 0; k < 3; ++k) {
        for (int e = 0; e < 3; ++e) {      // a, v, b
            for (int i = 0; i < 3; ++i) {  // component
                output.push_back(static_cast<float>(0.3 * k - 0.7 * e + 1.1 * i + k * e * i));
            }
        }
    }
    const AnimationSampler sampler = makeSampler(Interpolation::CubicSpline, input, output, 3);
    const auto at = [&](int k, int e, int i) { return double{output[(3 * k + e) * 3 + i]}; };
    for (const double t : {1.1, 1.25, 1.49, 1.6, 2.0, 3.3, 3.99}) {
        const int k = t < 1.5 ? 0 : 1;
        const double td = double{input[k + 1]} - double{input[k]};
        const double s = (t - input[k]) / td;
        std::vector<float> expected;
        for (int i = 0; i < 3; ++i) {
            expected.push_back(static_cast<float>(hermitePowerForm(
                at(k, 1, i), at(k, 2, i), at(k + 1, 1, i), at(k + 1, 0, i), td, s)));
        }
        SCOPED_TRACE("t = " + std::to_string(t));
        expectValues(sample(sampler, t), expected, 1e-4f);
    }
}

TEST(SampleAnimationCubic, weightsWithThreeTargets) {
    // Keys at t = 1 and 3; per component the values and tangents of t², t³ and 1 - t, which the
    // segment reproduces exactly: at t = 2 that is 4, 8, -1.
    //                      a_0           v_0           b_0
    const std::vector<float> output = {0, 0, 0, 1, 1, 0, 2, 3, -1,
                                       //          a_1         v_1          b_1
                                       6, 27, -1, 9, 27, -2, 0, 0, 0};
    const AnimationSampler sampler =
        makeSampler(Interpolation::CubicSpline, {1.0f, 3.0f}, output, 3);
    expectValues(sample(sampler, 2.0), {4.0f, 8.0f, -1.0f});
    expectValues(sample(sampler, 1.5), {2.25f, 3.375f, -0.5f});
}

TEST(SampleAnimationCubic, rotationIsRenormalized) {
    // Identity to 180° about z with zero tangents: halfway the spline gives (0, 0, 0.5, 0.5),
    // which renormalizes to 90° about z.
    const std::vector<float> output = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,
                                       0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};
    const AnimationSampler sampler =
        makeSampler(Interpolation::CubicSpline, {0.0f, 1.0f}, output, 4);
    const std::vector<float> q = sample(sampler, 0.5, true);
    const float r = static_cast<float>(std::sqrt(0.5));
    expectValues(q, {0, 0, r, r});
    EXPECT_NEAR(length4(q), 1.0f, 1e-6f);
    // Off the midpoint the raw spline is not unit either: h00 = 0.84375, h01 = 0.15625.
    const std::vector<float> quarter = sample(sampler, 0.25, true);
    EXPECT_NEAR(length4(quarter), 1.0f, 1e-6f);
    EXPECT_NEAR(quarter[2] / quarter[3], 0.15625f / 0.84375f, kTolerance);
}

TEST(SampleAnimationSingleKey, returnsThatKeyForEveryKind) {
    const AnimationSampler step = makeSampler(Interpolation::Step, {2.0f}, {1, 2, 3}, 3);
    const AnimationSampler linear = makeSampler(Interpolation::Linear, {2.0f}, {1, 2, 3}, 3);
    // Cubic: [a_0, v_0, b_0]; the tangents must not leak in.
    const AnimationSampler cubic =
        makeSampler(Interpolation::CubicSpline, {2.0f}, {9, 9, 9, 1, 2, 3, 8, 8, 8}, 3);
    for (const double t : {-1.0, 2.0, 5.0}) {
        expectValues(sample(step, t), {1, 2, 3});
        expectValues(sample(linear, t), {1, 2, 3});
        expectValues(sample(cubic, t), {1, 2, 3});
    }
    const AnimationSampler rotation =
        makeSampler(Interpolation::CubicSpline, {0.0f}, {5, 5, 5, 5, 0, 0, 0, 2, 7, 7, 7, 7}, 4);
    expectValues(sample(rotation, 1.0, true), {0, 0, 0, 1});
}

TEST(AssetAnimation, startAndEndSpanEverySampler) {
    AssetAnimation animation;
    EXPECT_EQ(animation.startTime(), 0.0);
    EXPECT_EQ(animation.endTime(), 0.0);
    animation.samplers.push_back(makeSampler(Interpolation::Linear, {1.0f, 2.0f}, {0, 0}, 1));
    animation.samplers.push_back(makeSampler(Interpolation::Linear, {0.5f, 1.5f}, {0, 0}, 1));
    animation.samplers.push_back(makeSampler(Interpolation::Step, {1.25f, 3.0f}, {0, 0}, 1));
    EXPECT_EQ(animation.startTime(), 0.5);
    EXPECT_EQ(animation.endTime(), 3.0);
}

// ---------------------------------------------------------------------------------------------
// evaluateAsset

AssetMesh makeMesh(std::string name, int primitiveCount, uint32_t targetCount) {
    AssetMesh mesh;
    mesh.name = std::move(name);
    mesh.primitives.resize(static_cast<size_t>(primitiveCount));
    mesh.targetCount = targetCount;
    return mesh;
}

std::vector<DrawItem> evaluate(const Asset& asset, const AssetPose& pose = {}) {
    std::string error;
    const std::optional<std::vector<DrawItem>> items = evaluateAsset(asset, pose, &error);
    EXPECT_TRUE(items.has_value()) << error;
    return items.value_or(std::vector<DrawItem>{});
}

std::string evaluateError(const Asset& asset, const AssetPose& pose = {}) {
    std::string error;
    const std::optional<std::vector<DrawItem>> items = evaluateAsset(asset, pose, &error);
    EXPECT_FALSE(items.has_value());
    return error;
}

glm::dvec3 transformPoint(const glm::dmat4& m, const glm::dvec3& p) {
    return glm::dvec3(m * glm::dvec4(p, 1.0));
}

void expectMatrixNear(const glm::dmat4& actual, const glm::dmat4& expected) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_NEAR(actual[c][r], expected[c][r], 1e-12) << "column " << c << " row " << r;
        }
    }
}

glm::dquat aboutZ(double angle) {
    return glm::angleAxis(angle, glm::dvec3(0.0, 0.0, 1.0));
}

// Root A with children B, C; B has child D; second root E. The indices are shuffled (A = 2,
// B = 4, C = 0, D = 1, E = 3) so that draw order cannot come from index order by accident.
Asset makeTree() {
    Asset asset;
    asset.meshes.push_back(makeMesh("single", 1, 0));
    asset.meshes.push_back(makeMesh("double", 2, 0));
    asset.nodes.resize(5);
    const char* names[] = {"C", "D", "A", "E", "B"};
    for (size_t i = 0; i < 5; ++i) {
        asset.nodes[i].name = names[i];
        asset.nodes[i].mesh = 0;
    }
    asset.nodes[2].mesh = 1;           // A: two primitives
    asset.nodes[2].children = {4, 0};  // A -> B, C
    asset.nodes[4].children = {1};     // B -> D
    asset.scenes.push_back({2, 3});    // roots A, E
    return asset;
}

TEST(AssetEvaluate, drawOrderIsDepthFirstPreOrder) {
    const std::vector<DrawItem> items = evaluate(makeTree());
    ASSERT_EQ(items.size(), 6u);
    const Asset asset = makeTree();
    std::string order;
    for (const DrawItem& item : items) {
        order += asset.nodes[static_cast<size_t>(item.node)].name;
        order += std::to_string(item.primitive);
    }
    EXPECT_EQ(order, "A0A1B0D0C0E0");
    EXPECT_EQ(items[0].mesh, 1);
    EXPECT_EQ(items[2].mesh, 0);
}

TEST(AssetEvaluate, nodesWithoutMeshEmitNothingButPassTheirTransform) {
    Asset asset = makeTree();
    asset.nodes[4].mesh = -1;  // B is a pure transform node
    asset.nodes[4].translation = {0.0, 0.0, 7.0};
    const std::vector<DrawItem> items = evaluate(asset);
    ASSERT_EQ(items.size(), 5u);
    EXPECT_EQ(items[2].node, 1);  // D, right after A's primitives
    EXPECT_EQ(transformPoint(items[2].world, glm::dvec3(0.0)), glm::dvec3(0.0, 0.0, 7.0));
}

TEST(AssetEvaluate, worldIsParentTimesLocal) {
    Asset asset = makeTree();
    asset.nodes[2].translation = {3.0, 0.0, 0.0};  // A
    asset.nodes[4].translation = {0.0, 2.0, 0.0};  // B
    asset.nodes[4].rotation = aboutZ(kPi / 2.0);
    asset.nodes[1].translation = {1.0, 0.0, 0.0};  // D
    const std::vector<DrawItem> items = evaluate(asset);
    ASSERT_EQ(items.size(), 6u);
    const DrawItem& d = items[3];
    ASSERT_EQ(d.node, 1);
    // D's origin: T_D -> (1, 0, 0), R_B -> (0, 1, 0), T_B -> (0, 3, 0), T_A -> (3, 3, 0).
    // The reverse composition (local · parent) would give (1, 5, 0).
    const glm::dvec3 origin = transformPoint(d.world, glm::dvec3(0.0));
    EXPECT_NEAR(origin.x, 3.0, 1e-12);
    EXPECT_NEAR(origin.y, 3.0, 1e-12);
    EXPECT_NEAR(origin.z, 0.0, 1e-12);
    const glm::dmat4 identity(1.0);
    const glm::dmat4 expected = glm::translate(identity, glm::dvec3(3, 0, 0)) *
                                glm::translate(identity, glm::dvec3(0, 2, 0)) *
                                glm::mat4_cast(aboutZ(kPi / 2.0)) *
                                glm::translate(identity, glm::dvec3(1, 0, 0));
    expectMatrixNear(d.world, expected);
    // E is a second root: its world is its own local, nothing of A's.
    expectMatrixNear(items[5].world, identity);
}

TEST(AssetEvaluate, localIsTranslationRotationScale) {
    Asset asset;
    asset.meshes.push_back(makeMesh("m", 1, 0));
    AssetNode node;
    node.mesh = 0;
    node.translation = {1.0, 2.0, 3.0};
    node.rotation = aboutZ(kPi / 2.0);
    node.scale = {2.0, 1.0, 1.0};
    asset.nodes.push_back(node);
    asset.scenes.push_back({0});
    const std::vector<DrawItem> items = evaluate(asset);
    ASSERT_EQ(items.size(), 1u);
    // (1, 0, 0): scaled to (2, 0, 0), rotated to (0, 2, 0), translated to (1, 4, 3). Rotating
    // before scaling (T·S·R) would give (1, 3, 3); translating first, (-1, 4, 3) or worse.
    const glm::dvec3 p = transformPoint(items[0].world, glm::dvec3(1.0, 0.0, 0.0));
    EXPECT_NEAR(p.x, 1.0, 1e-12);
    EXPECT_NEAR(p.y, 4.0, 1e-12);
    EXPECT_NEAR(p.z, 3.0, 1e-12);
    // Column by column: R·S maps x to (0, 2, 0) and y to (-1, 0, 0); the last column is T.
    const glm::dmat4 expected(glm::dvec4(0, 2, 0, 0), glm::dvec4(-1, 0, 0, 0),
                              glm::dvec4(0, 0, 1, 0), glm::dvec4(1, 2, 3, 1));
    expectMatrixNear(items[0].world, expected);
}

TEST(AssetEvaluate, matrixNodesUseTheirMatrix) {
    Asset asset;
    asset.meshes.push_back(makeMesh("m", 1, 0));
    AssetNode node;
    node.mesh = 0;
    node.hasMatrix = true;
    node.matrix = glm::translate(glm::dmat4(1.0), glm::dvec3(5.0, 0.0, 0.0));
    node.translation = {0.0, 9.0, 0.0};  // ignored: the matrix wins
    asset.nodes.push_back(node);
    asset.scenes.push_back({0});
    const std::vector<DrawItem> items = evaluate(asset);
    ASSERT_EQ(items.size(), 1u);
    expectMatrixNear(items[0].world, node.matrix);
}

TEST(AssetEvaluate, usesTheDefaultSceneOrTheRequestedOne) {
    Asset asset = makeTree();
    asset.scenes.push_back({0});  // scene 1: C alone
    asset.defaultScene = 1;
    std::vector<DrawItem> items = evaluate(asset);
    ASSERT_EQ(items.size(), 1u);
    EXPECT_EQ(items[0].node, 0);
    AssetPose pose;
    pose.scene = 0;
    items = evaluate(asset, pose);
    EXPECT_EQ(items.size(), 6u);
}

// One node per precedence level, meshes with two targets.
Asset makeWeightAsset() {
    Asset asset;
    asset.meshes.push_back(makeMesh("face", 1, 2));
    asset.meshes.back().weights = {0.1f, 0.2f};
    asset.meshes.push_back(makeMesh("plain", 1, 2));  // no mesh.weights
    asset.meshes.push_back(makeMesh("rigid", 1, 0));  // no targets
    asset.nodes.resize(5);
    asset.nodes[0].mesh = 0;  // mesh.weights
    asset.nodes[1].mesh = 0;  // node.weights
    asset.nodes[1].weights = {0.3f, 0.4f};
    asset.nodes[2].mesh = 0;  // animation over node.weights
    asset.nodes[2].weights = {0.3f, 0.4f};
    asset.nodes[3].mesh = 1;  // zeros
    asset.nodes[4].mesh = 2;  // nothing to weigh
    asset.scenes.push_back({0, 1, 2, 3, 4});
    AssetAnimation animation;
    animation.samplers.push_back(
        makeSampler(Interpolation::Linear, {0.0f, 1.0f}, {0.0f, 1.0f, 1.0f, 0.0f}, 2));
    animation.channels.push_back({0, 2, AnimationPath::Weights});
    asset.animations.push_back(animation);
    return asset;
}

TEST(AssetEvaluate, weightPrecedence) {
    const Asset asset = makeWeightAsset();
    AssetPose pose;
    pose.animation = 0;
    pose.time = 0.25;
    const std::vector<DrawItem> items = evaluate(asset, pose);
    ASSERT_EQ(items.size(), 5u);
    expectValues(items[0].weights, {0.1f, 0.2f});
    expectValues(items[1].weights, {0.3f, 0.4f});
    expectValues(items[2].weights, {0.25f, 0.75f});
    expectValues(items[3].weights, {0.0f, 0.0f});
    EXPECT_TRUE(items[4].weights.empty());
    // Without the animation node 2 falls back to its node.weights.
    const std::vector<DrawItem> still = evaluate(asset);
    expectValues(still[2].weights, {0.3f, 0.4f});
}

// A translation x(t) = t - 1 on t in [1, 3].
Asset makeMovingAsset() {
    Asset asset;
    asset.meshes.push_back(makeMesh("m", 1, 0));
    asset.nodes.resize(1);
    asset.nodes[0].mesh = 0;
    asset.scenes.push_back({0});
    AssetAnimation animation;
    animation.samplers.push_back(
        makeSampler(Interpolation::Linear, {1.0f, 3.0f}, {0, 0, 0, 2, 0, 0}, 3));
    animation.channels.push_back({0, 0, AnimationPath::Translation});
    asset.animations.push_back(animation);
    return asset;
}

double animatedX(const Asset& asset, double time, bool loop) {
    AssetPose pose;
    pose.animation = 0;
    pose.time = time;
    pose.loop = loop;
    const std::vector<DrawItem> items = evaluate(asset, pose);
    return items.empty() ? std::nan("") : items[0].world[3][0];
}

TEST(AssetEvaluate, loopWrapsAndOpenClamps) {
    const Asset asset = makeMovingAsset();
    EXPECT_NEAR(animatedX(asset, 2.0, false), 1.0, 1e-6);
    EXPECT_NEAR(animatedX(asset, 2.0, true), 1.0, 1e-6);
    // After the end: clamped to the last key, or wrapped by the duration 2 (4 -> 2).
    EXPECT_NEAR(animatedX(asset, 4.0, false), 2.0, 1e-6);
    EXPECT_NEAR(animatedX(asset, 4.0, true), 1.0, 1e-6);
    EXPECT_NEAR(animatedX(asset, 8.5, true), 1.5, 1e-6);  // 8.5 -> 2.5
    // Before the start: clamped to the first key, or wrapped (0 -> 2, -0.5 -> 1.5).
    EXPECT_NEAR(animatedX(asset, 0.0, false), 0.0, 1e-6);
    EXPECT_NEAR(animatedX(asset, 0.0, true), 1.0, 1e-6);
    EXPECT_NEAR(animatedX(asset, -0.5, true), 0.5, 1e-6);
    // The end itself is the start again when looping: [start, end).
    EXPECT_NEAR(animatedX(asset, 3.0, false), 2.0, 1e-6);
    EXPECT_NEAR(animatedX(asset, 3.0, true), 0.0, 1e-6);
}

TEST(AssetEvaluate, loopUsesTheWholeAnimationsRange) {
    Asset asset = makeMovingAsset();
    // A second sampler reaching t = 5 makes the period [1, 5): t = 6 wraps to 2, not to 2 of
    // the first sampler's own period.
    AssetAnimation& animation = asset.animations[0];
    animation.samplers.push_back(
        makeSampler(Interpolation::Linear, {1.0f, 5.0f}, {1, 1, 1, 1, 1, 1}, 3));
    animation.channels.push_back({1, 0, AnimationPath::Scale});
    EXPECT_NEAR(animatedX(asset, 6.0, true), 1.0, 1e-6);
    EXPECT_NEAR(animatedX(asset, 4.5, true), 2.0, 1e-6);  // inside, past sampler 0's end
}

// Two animations on one clock: "move" translates node 0 over [1, 3] (x = t - 1), "weigh"
// drives node 1's weights over [0, 4] (w0 = t / 4), and "late" also moves node 0, over [2, 2.5],
// to x = 10: the later animation of the file wins on the property both animate.
Asset makeTwoAnimationAsset() {
    Asset asset = makeMovingAsset();
    asset.meshes.push_back(makeMesh("face", 1, 2));
    asset.nodes.resize(2);
    asset.nodes[1].mesh = 1;
    asset.scenes[0] = {0, 1};
    asset.animations[0].name = "move";
    AssetAnimation weigh;
    weigh.name = "weigh";
    weigh.samplers.push_back(
        makeSampler(Interpolation::Linear, {0.0f, 4.0f}, {0.0f, 0.5f, 1.0f, 0.5f}, 2));
    weigh.channels.push_back({0, 1, AnimationPath::Weights});
    asset.animations.push_back(weigh);
    return asset;
}

TEST(AssetEvaluate, allAnimationsPlayTogetherOnTheLongestClock) {
    Asset asset = makeTwoAnimationAsset();
    const AnimationRange range = animationRange(asset, kAllAnimations);
    EXPECT_EQ(range.start, 0.0);
    EXPECT_EQ(range.end, 4.0);
    EXPECT_EQ(animationRange(asset, 0).start, 1.0);
    EXPECT_EQ(animationRange(asset, -1).end, 0.0);
    AssetPose pose;
    pose.animation = kAllAnimations;
    pose.time = 2.0;
    std::vector<DrawItem> items = evaluate(asset, pose);
    ASSERT_EQ(items.size(), 2u);
    EXPECT_NEAR(items[0].world[3][0], 1.0, 1e-6);  // "move" at 2
    expectValues(items[1].weights, {0.5f, 0.5f});  // "weigh" at 2
    // One clock: past "move"'s end it holds its last key while "weigh" goes on; with --loop the
    // period is the whole range [0, 4), so 5 wraps to 1 for both.
    pose.time = 3.5;
    items = evaluate(asset, pose);
    EXPECT_NEAR(items[0].world[3][0], 2.0, 1e-6);
    expectValues(items[1].weights, {0.875f, 0.5f});
    pose.time = 5.0;
    pose.loop = true;
    items = evaluate(asset, pose);
    EXPECT_NEAR(items[0].world[3][0], 0.0, 1e-6);
    expectValues(items[1].weights, {0.25f, 0.5f});
    // A later animation of the same property wins.
    AssetAnimation late;
    late.samplers.push_back(
        makeSampler(Interpolation::Step, {2.0f, 2.5f}, {10, 0, 0, 10, 0, 0}, 3));
    late.channels.push_back({0, 0, AnimationPath::Translation});
    asset.animations.push_back(late);
    pose.time = 2.0;
    pose.loop = false;
    items = evaluate(asset, pose);
    EXPECT_NEAR(items[0].world[3][0], 10.0, 1e-6);
    expectValues(items[1].weights, {0.5f, 0.5f});
}

TEST(AssetEvaluate, zeroDurationLoopClamps) {
    Asset asset = makeMovingAsset();
    asset.animations[0].samplers[0] = makeSampler(Interpolation::Step, {1.0f}, {4, 0, 0}, 3);
    EXPECT_NEAR(animatedX(asset, 10.0, true), 4.0, 1e-6);
}

TEST(AssetEvaluate, rotationChannelIsXyzw) {
    Asset asset = makeMovingAsset();
    const float c45 = static_cast<float>(std::cos(kPi / 4.0));
    // 90° about z, x, y, z, w order.
    asset.animations[0].samplers[0] = makeSampler(Interpolation::Step, {0.0f}, {0, 0, c45, c45}, 4);
    asset.animations[0].channels[0].path = AnimationPath::Rotation;
    AssetPose pose;
    pose.animation = 0;
    const std::vector<DrawItem> items = evaluate(asset, pose);
    ASSERT_EQ(items.size(), 1u);
    const glm::dvec3 p = transformPoint(items[0].world, glm::dvec3(1.0, 0.0, 0.0));
    EXPECT_NEAR(p.x, 0.0, 1e-6);
    EXPECT_NEAR(p.y, 1.0, 1e-6);
    EXPECT_NEAR(p.z, 0.0, 1e-6);
}

TEST(AssetEvaluate, animatedTrsOverridesAMatrix) {
    // Invalid per the spec (an animated node must not have a matrix); the animation wins and
    // the node's TRS is used.
    Asset asset = makeMovingAsset();
    asset.nodes[0].hasMatrix = true;
    asset.nodes[0].matrix = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 5.0, 0.0));
    AssetPose pose;
    pose.animation = 0;
    pose.time = 2.0;
    const std::vector<DrawItem> items = evaluate(asset, pose);
    ASSERT_EQ(items.size(), 1u);
    expectMatrixNear(items[0].world, glm::translate(glm::dmat4(1.0), glm::dvec3(1.0, 0.0, 0.0)));
    // Without the animation the matrix applies.
    expectMatrixNear(evaluate(asset)[0].world, asset.nodes[0].matrix);
}

TEST(AssetEvaluate, sceneOutOfRangeFails) {
    Asset asset = makeTree();
    AssetPose pose;
    pose.scene = 3;
    EXPECT_EQ(evaluateError(asset, pose), "scene 3 is out of range (the asset has 1)");
    asset.defaultScene = 1;
    EXPECT_EQ(evaluateError(asset), "scene 1 is out of range (the asset has 1)");
    asset.scenes.clear();
    asset.defaultScene = 0;
    EXPECT_EQ(evaluateError(asset), "scene 0 is out of range (the asset has 0)");
}

TEST(AssetEvaluate, animationOutOfRangeFails) {
    AssetPose pose;
    pose.animation = 1;
    EXPECT_EQ(evaluateError(makeMovingAsset(), pose),
              "animation 1 is out of range (the asset has 1)");
}

// ---------------------------------------------------------------------------------------------
// blendExtraAttribute

std::vector<float> blend(const ExtraAttribute& attribute, const std::vector<float>& weights) {
    std::vector<float> out(attribute.neutral.size(), -999.0f);
    blendExtraAttribute(attribute, weights.data(), weights.size(), out.data());
    return out;
}

TEST(ExtraAttribute, texcoordIsNeutralPlusWeightedDeltas) {
    ExtraAttribute uv;
    uv.semantic = "TEXCOORD_0";
    uv.components = 2;
    uv.neutral = {0.0f, 0.0f, 1.0f, 1.0f};
    uv.targetDeltas = {{0.5f, 0.0f, 0.0f, -0.5f},
                       {},                         // target 1 does not move TEXCOORD_0
                       {9.0f, 9.0f, 9.0f, 9.0f}};  // beyond weightCount: ignored
    // Texture coordinates are not clamped: 2 · 0.5 = 1 is fine, and so would be more.
    expectValues(blend(uv, {2.0f, 1.0f}), {1.0f, 0.0f, 1.0f, 0.0f});
    expectValues(blend(uv, {0.5f}), {0.25f, 0.0f, 1.0f, 0.75f});
    expectValues(blend(uv, {}), uv.neutral);
    expectValues(blend(uv, {0.0f, 0.0f, 1.0f}), {9.0f, 9.0f, 10.0f, 10.0f});
}

TEST(ExtraAttribute, colorIsClamped) {
    ExtraAttribute color;
    color.semantic = "COLOR_0";
    color.components = 4;
    color.neutral = {0.5f, 0.5f, 0.5f, 1.0f};
    color.targetDeltas = {{0.4f, -0.4f, 0.0f, 0.5f}};
    expectValues(blend(color, {0.5f}), {0.7f, 0.3f, 0.5f, 1.0f});
    expectValues(blend(color, {2.0f}), {1.0f, 0.0f, 0.5f, 1.0f});
    expectValues(blend(color, {-2.0f}), {0.0f, 1.0f, 0.5f, 0.0f});
}

TEST(ExtraAttribute, tangentIsRenormalizedAndKeepsW) {
    // TANGENT stores 4 floats per vertex in the neutral and, with the same stride, in each
    // delta array; the fourth slot of a delta is 0 (glTF tangent displacements are XYZ) and in
    // any case never changes the handedness w.
    ExtraAttribute tangent;
    tangent.semantic = "TANGENT";
    tangent.components = 4;
    tangent.neutral = {1.0f, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f, 1.0f, 1.0f};
    tangent.targetDeltas = {{0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
                            {-1.0f, 0.0f, 0.0f, 5.0f, 0.0f, 0.0f, -1.0f, 3.0f}};
    const float r = static_cast<float>(std::sqrt(0.5));
    expectValues(blend(tangent, {1.0f, 0.0f}), {r, r, 0.0f, -1.0f, 0.0f, 0.0f, 1.0f, 1.0f});
    // Target 1 at full weight cancels both tangents: the neutral direction is kept, and w is
    // the neutral's despite the non-zero fourth delta.
    expectValues(blend(tangent, {0.0f, 1.0f}), {1.0f, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f, 1.0f, 1.0f});
    // Half of target 1 shortens them; renormalization gives the neutral directions back.
    expectValues(blend(tangent, {0.0f, 0.5f}), {1.0f, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f, 1.0f, 1.0f});
    // Past full weight the direction flips (still unit), w unchanged.
    expectValues(blend(tangent, {0.0f, 3.0f}), {-1.0f, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f, -1.0f, 1.0f});
}

}  // namespace
}  // namespace morph

namespace morph {
namespace {

// ---------------------------------------------------------------------------------------------
// The node hierarchy's world matrices through morphStaysFinite, as the commands check every
// frame: each node's numbers fit a float, their product need not.

Asset finiteTestAsset() {
    Asset asset;
    AssetMesh mesh;
    mesh.targetCount = 1;
    AssetPrimitive primitive;
    primitive.mesh.neutral = {
        {{0, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}};
    primitive.mesh.triangleIndices = {0, 1, 2};
    MorphTarget target;
    target.deltas.assign(3, VertexDelta{{0, 0, 1}, {0, 0, 0}});
    primitive.mesh.targets = {target};
    mesh.primitives = {primitive};
    asset.meshes = {mesh};
    AssetNode parent;
    parent.children = {1};
    AssetNode child;
    child.mesh = 0;
    asset.nodes = {parent, child};
    asset.scenes = {{0}};
    return asset;
}

// morphStaysFinite for every draw item, as MorphSource::framesStayFinite applies it.
bool itemsStayFinite(const Asset& asset, const std::vector<DrawItem>& items, std::string* error) {
    for (const DrawItem& item : items) {
        const MorphMesh& mesh = asset.meshes[static_cast<size_t>(item.mesh)]
                                    .primitives[static_cast<size_t>(item.primitive)]
                                    .mesh;
        if (!morphStaysFinite(mesh, item.weights, item.world, error)) {
            return false;
        }
    }
    return true;
}

TEST(AssetFinite, nodeTransformsTimesPositions) {
    Asset asset = finiteTestAsset();
    std::string error;
    std::optional<std::vector<DrawItem>> items = evaluateAsset(asset, {}, &error);
    ASSERT_TRUE(items) << error;
    EXPECT_TRUE(itemsStayFinite(asset, *items, &error)) << error;

    // Each node's numbers fit a float; their product in the world matrix does not.
    asset.nodes[0].scale = glm::dvec3(1e20);
    asset.nodes[1].translation = glm::dvec3(3e20, 0, 0);
    items = evaluateAsset(asset, {}, &error);
    ASSERT_TRUE(items) << error;
    EXPECT_FALSE(itemsStayFinite(asset, *items, &error));
    EXPECT_NE(error.find("beyond float32"), std::string::npos) << error;

    // A translation of 3e38 (a float) under no scale: positions of 1 push it over the bound.
    asset = finiteTestAsset();
    asset.nodes[1].translation = glm::dvec3(0, 3e38, 0);
    items = evaluateAsset(asset, {}, &error);
    ASSERT_TRUE(items) << error;
    EXPECT_FALSE(itemsStayFinite(asset, *items, &error));
    EXPECT_NE(error.find("in world space reaches 3e+38"), std::string::npos) << error;
}

TEST(AssetFinite, overriddenWeightsOverflowPositions) {
    Asset asset = finiteTestAsset();
    std::string error;
    std::optional<std::vector<DrawItem>> items = evaluateAsset(asset, {}, &error);
    ASSERT_TRUE(items) << error;
    // An override of every weight, as a caller applies it to the items (the command line's
    // --weights). Positions: 0 + 3e38 * 1 is above FLT_MAX / 2.
    for (DrawItem& item : *items) {
        item.weights.assign(item.weights.size(), 3e38f);
    }
    EXPECT_FALSE(itemsStayFinite(asset, *items, &error));
    EXPECT_NE(error.find("vertex 0: the morphed position reaches 3e+38"), std::string::npos)
        << error;
}

}  // namespace
}  // namespace morph
