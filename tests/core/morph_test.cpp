#include "core/morph.h"

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

namespace morph {
namespace {

// Values below are dyadic (k / 2^n), so every sum and product in these tests is exact in float
// and the expected vertices can be compared with ==.

void expectVec3Eq(const glm::vec3& actual, const glm::vec3& expected) {
    EXPECT_EQ(actual.x, expected.x);
    EXPECT_EQ(actual.y, expected.y);
    EXPECT_EQ(actual.z, expected.z);
}

void expectVec3Near(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 1e-6f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// True if `text` contains `number` as a whole number (not as part of a longer one).
bool containsNumber(const std::string& text, size_t number) {
    const std::string digits = std::to_string(number);
    for (size_t at = text.find(digits); at != std::string::npos; at = text.find(digits, at + 1)) {
        const bool digitBefore = at > 0 && std::isdigit(static_cast<unsigned char>(text[at - 1]));
        const size_t end = at + digits.size();
        const bool digitAfter =
            end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]));
        if (!digitBefore && !digitAfter) {
            return true;
        }
    }
    return false;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// The neutral triangle: three vertices in the z = 0 plane, all facing +Z.
MorphMesh neutralTriangle() {
    MorphMesh mesh;
    mesh.neutral = {
        {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
        {{1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
        {{0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
    };
    mesh.triangleIndices = {0, 1, 2};
    mesh.faceSizes = {3};
    mesh.faceIndices = {0, 1, 2};
    return mesh;
}

// Target 0 lifts the triangle to z = 1 and moves vertex 1 right; the normals stay +Z.
MorphTarget liftTarget() {
    MorphTarget target;
    target.name = "lift";
    target.deltas = {
        {{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}},
        {{1.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}},
        {{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}},
    };
    return target;
}

// Target 1 moves vertex 2 up and left, and turns vertex 0's normal from +Z to +X.
MorphTarget shearTarget() {
    MorphTarget target;
    target.name = "shear";
    target.deltas = {
        {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, -1.0f}},
        {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}},
        {{-2.0f, 4.0f, 0.0f}, {0.0f, 0.0f, 0.0f}},
    };
    return target;
}

MorphMesh twoTargetTriangle() {
    MorphMesh mesh = neutralTriangle();
    mesh.targets = {liftTarget(), shearTarget()};
    return mesh;
}

std::vector<Vertex> blendAll(const MorphMesh& mesh, const std::vector<float>& weights) {
    std::vector<Vertex> out(mesh.vertexCount());
    blendMorphTargets(mesh, weights.data(), weights.size(), out.data());
    return out;
}

// ---------------------------------------------------------------------------------------------
// blendMorphTargets / blendVertex

TEST(BlendMorphTargets, zeroWeightsIsNeutral) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<Vertex> out = blendAll(mesh, {0.0f, 0.0f});
    ASSERT_EQ(out.size(), 3u);
    for (size_t i = 0; i < out.size(); ++i) {
        expectVec3Eq(out[i].position, mesh.neutral[i].position);
        expectVec3Eq(out[i].normal, mesh.neutral[i].normal);
    }
}

TEST(BlendMorphTargets, noWeightsIsNeutral) {
    const MorphMesh mesh = twoTargetTriangle();
    std::vector<Vertex> out(mesh.vertexCount());
    blendMorphTargets(mesh, nullptr, 0, out.data());
    for (size_t i = 0; i < out.size(); ++i) {
        expectVec3Eq(out[i].position, mesh.neutral[i].position);
        expectVec3Eq(out[i].normal, mesh.neutral[i].normal);
    }
}

TEST(BlendMorphTargets, fullWeightIsTarget) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<Vertex> out = blendAll(mesh, {1.0f, 0.0f});
    expectVec3Eq(out[0].position, {0.0f, 0.0f, 1.0f});
    expectVec3Eq(out[1].position, {2.0f, 0.0f, 1.0f});
    expectVec3Eq(out[2].position, {0.0f, 1.0f, 1.0f});
    for (const Vertex& v : out) {
        expectVec3Eq(v.normal, {0.0f, 0.0f, 1.0f});
    }

    const std::vector<Vertex> shear = blendAll(mesh, {0.0f, 1.0f});
    expectVec3Eq(shear[0].position, {0.0f, 0.0f, 0.0f});
    expectVec3Eq(shear[0].normal, {1.0f, 0.0f, 0.0f});  // (0,0,1) + (1,0,-1), already unit
    expectVec3Eq(shear[1].position, {1.0f, 0.0f, 0.0f});
    expectVec3Eq(shear[2].position, {-2.0f, 5.0f, 0.0f});
}

TEST(BlendMorphTargets, halfWeightIsMidpoint) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<Vertex> out = blendAll(mesh, {0.5f, 0.0f});
    expectVec3Eq(out[0].position, {0.0f, 0.0f, 0.5f});
    expectVec3Eq(out[1].position, {1.5f, 0.0f, 0.5f});
    expectVec3Eq(out[2].position, {0.0f, 1.0f, 0.5f});
}

TEST(BlendMorphTargets, twoTargetsSumDeltas) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<Vertex> out = blendAll(mesh, {0.5f, 0.25f});
    // p = p1 + 0.5 * d_lift + 0.25 * d_shear
    expectVec3Eq(out[0].position, {0.0f, 0.0f, 0.5f});
    expectVec3Eq(out[1].position, {1.5f, 0.0f, 0.5f});
    expectVec3Eq(out[2].position, {-0.5f, 2.0f, 0.5f});
}

TEST(BlendMorphTargets, weightsOutsideUnitRangeExtrapolate) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<Vertex> out = blendAll(mesh, {-1.0f, 2.0f});
    expectVec3Eq(out[0].position, {0.0f, 0.0f, -1.0f});
    expectVec3Eq(out[1].position, {0.0f, 0.0f, -1.0f});
    expectVec3Eq(out[2].position, {-4.0f, 9.0f, -1.0f});
}

TEST(BlendMorphTargets, normalsAreRenormalized) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<Vertex> out = blendAll(mesh, {0.0f, 0.5f});
    // (0,0,1) + 0.5 * (1,0,-1) = (0.5, 0, 0.5), of length sqrt(0.5).
    const float s = 1.0f / std::sqrt(2.0f);
    expectVec3Near(out[0].normal, {s, 0.0f, s});
    EXPECT_NEAR(glm::length(out[0].normal), 1.0f, 1e-6f);
    // The other two normals have zero deltas and stay exactly +Z.
    expectVec3Eq(out[1].normal, {0.0f, 0.0f, 1.0f});
    expectVec3Eq(out[2].normal, {0.0f, 0.0f, 1.0f});
}

TEST(BlendMorphTargets, cancellingNormalsKeepNeutralNormal) {
    MorphMesh mesh = neutralTriangle();
    MorphTarget flip;
    flip.name = "flip";
    // Every normal turns from +Z to -Z: at w = 0.5 the blended normal is exactly zero.
    flip.deltas.assign(3, {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -2.0f}});
    mesh.targets = {flip};

    const std::vector<Vertex> out = blendAll(mesh, {0.5f});
    for (const Vertex& v : out) {
        EXPECT_FALSE(std::isnan(v.normal.x) || std::isnan(v.normal.y) || std::isnan(v.normal.z));
        expectVec3Eq(v.normal, {0.0f, 0.0f, 1.0f});
    }
    const Vertex single = blendVertex(mesh, 1, std::array{0.5f}.data(), 1);
    expectVec3Eq(single.normal, {0.0f, 0.0f, 1.0f});

    // Past the cancellation the normal points the target's way.
    const std::vector<Vertex> full = blendAll(mesh, {1.0f});
    expectVec3Eq(full[0].normal, {0.0f, 0.0f, -1.0f});
}

TEST(BlendMorphTargets, missingWeightsCountAsZero) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<Vertex> oneWeight = blendAll(mesh, {0.5f});
    const std::vector<Vertex> explicitZero = blendAll(mesh, {0.5f, 0.0f});
    for (size_t i = 0; i < oneWeight.size(); ++i) {
        expectVec3Eq(oneWeight[i].position, explicitZero[i].position);
        expectVec3Eq(oneWeight[i].normal, explicitZero[i].normal);
        const Vertex single =
            blendVertex(mesh, static_cast<uint32_t>(i), std::array{0.5f}.data(), 1);
        expectVec3Eq(single.position, explicitZero[i].position);
        expectVec3Eq(single.normal, explicitZero[i].normal);
    }
    expectVec3Eq(oneWeight[2].position, {0.0f, 1.0f, 0.5f});
}

TEST(BlendMorphTargets, blendVertexMatchesBlendMorphTargets) {
    const MorphMesh mesh = twoTargetTriangle();
    // Non-dyadic weights too: the two functions must agree bit for bit, not just approximately.
    const std::vector<std::vector<float>> weightSets = {
        {0.0f, 0.0f}, {1.0f, 0.0f}, {0.3f, 0.7f}, {0.0f, 0.1f}, {-0.4f, 1.3f}, {0.5f, 0.5f},
    };
    for (const std::vector<float>& weights : weightSets) {
        const std::vector<Vertex> all = blendAll(mesh, weights);
        for (uint32_t i = 0; i < mesh.vertexCount(); ++i) {
            const Vertex single = blendVertex(mesh, i, weights.data(), weights.size());
            SCOPED_TRACE(testing::Message()
                         << "vertex " << i << ", w = (" << weights[0] << ", " << weights[1] << ")");
            expectVec3Eq(single.position, all[i].position);
            expectVec3Eq(single.normal, all[i].normal);
        }
    }
}

TEST(BlendSeed, matchesBlendMorphTargetsBitForBit) {
    const MorphMesh mesh = twoTargetTriangle();
    // Zero weights too: the seed loop adds them, the reference skips them, and both must agree.
    const std::vector<std::vector<float>> weightSets = {
        {0.0f, 0.0f}, {1.0f, 0.0f}, {0.3f, 0.7f}, {0.0f, 0.1f}, {-0.4f, 1.3f}, {0.5f}, {},
    };
    for (const std::vector<float>& weights : weightSets) {
        SCOPED_TRACE(testing::Message() << weights.size() << " weights");
        const std::vector<Vertex> reference = blendAll(mesh, weights);
        std::vector<Vertex> seed(mesh.vertexCount());
        blendSeed(mesh, weights.data(), weights.size(), seed.data());
        for (uint32_t i = 0; i < mesh.vertexCount(); ++i) {
            expectVec3Eq(seed[i].position, reference[i].position);
            expectVec3Eq(seed[i].normal, reference[i].normal);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// buildMorphMesh

Mesh triangleMesh(const std::array<glm::vec3, 3>& positions,
                  const std::array<glm::vec3, 3>& normals) {
    Mesh mesh;
    mesh.positions.assign(positions.begin(), positions.end());
    mesh.normals.assign(normals.begin(), normals.end());
    mesh.faceSizes = {3};
    mesh.faceIndices = {0, 1, 2};
    mesh.triangleIndices = {0, 1, 2};
    return mesh;
}

Mesh neutralMesh() {
    const glm::vec3 z{0.0f, 0.0f, 1.0f};
    return triangleMesh({glm::vec3{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}},
                        {z, z, z});
}

TEST(BuildMorphMesh, buildMorphMeshComputesDifferenceVectors) {
    const Mesh neutral = neutralMesh();
    const glm::vec3 x{1.0f, 0.0f, 0.0f};
    const glm::vec3 z{0.0f, 0.0f, 1.0f};
    const std::vector<Mesh> targets = {
        triangleMesh({glm::vec3{0.0f, 0.0f, 2.0f}, {1.0f, 0.5f, 0.0f}, {-1.0f, 1.0f, 0.0f}},
                     {x, z, z}),
        triangleMesh({glm::vec3{0.25f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}},
                     {z, x, z}),
    };
    const std::vector<std::string> names = {"neutral.obj", "smile.obj", "frown.obj"};
    std::string error;
    const std::optional<MorphMesh> built = buildMorphMesh(neutral, targets, names, &error);
    ASSERT_TRUE(built.has_value()) << error;

    ASSERT_EQ(built->vertexCount(), 3u);
    ASSERT_EQ(built->targetCount(), 2u);
    for (uint32_t i = 0; i < 3; ++i) {
        expectVec3Eq(built->neutral[i].position, neutral.positions[i]);
        expectVec3Eq(built->neutral[i].normal, neutral.normals[i]);
    }
    EXPECT_EQ(built->triangleIndices, neutral.triangleIndices);
    EXPECT_EQ(built->faceSizes, neutral.faceSizes);
    EXPECT_EQ(built->faceIndices, neutral.faceIndices);

    EXPECT_EQ(built->targets[0].name, "smile.obj");
    EXPECT_EQ(built->targets[1].name, "frown.obj");
    ASSERT_EQ(built->targets[0].deltas.size(), 3u);
    ASSERT_EQ(built->targets[1].deltas.size(), 3u);
    // d = p_target - p_neutral, dn = n_target - n_neutral
    expectVec3Eq(built->targets[0].deltas[0].position, {0.0f, 0.0f, 2.0f});
    expectVec3Eq(built->targets[0].deltas[1].position, {0.0f, 0.5f, 0.0f});
    expectVec3Eq(built->targets[0].deltas[2].position, {-1.0f, 0.0f, 0.0f});
    expectVec3Eq(built->targets[0].deltas[0].normal, {1.0f, 0.0f, -1.0f});
    expectVec3Eq(built->targets[0].deltas[1].normal, {0.0f, 0.0f, 0.0f});
    expectVec3Eq(built->targets[0].deltas[2].normal, {0.0f, 0.0f, 0.0f});
    expectVec3Eq(built->targets[1].deltas[0].position, {0.25f, 0.0f, 0.0f});
    expectVec3Eq(built->targets[1].deltas[1].position, {0.0f, 0.0f, 0.0f});
    expectVec3Eq(built->targets[1].deltas[2].position, {0.0f, 0.0f, 0.0f});
    expectVec3Eq(built->targets[1].deltas[1].normal, {1.0f, 0.0f, -1.0f});

    // Full weight on a built target reproduces that target's file exactly.
    const std::vector<Vertex> out = blendAll(*built, {1.0f, 0.0f});
    for (size_t i = 0; i < 3; ++i) {
        expectVec3Eq(out[i].position, targets[0].positions[i]);
        expectVec3Eq(out[i].normal, targets[0].normals[i]);
    }
}

TEST(BuildMorphMesh, noTargetsIsJustTheNeutral) {
    const Mesh neutral = neutralMesh();
    const std::vector<std::string> names = {"neutral.obj"};
    std::string error;
    const std::optional<MorphMesh> built =
        buildMorphMesh(neutral, std::span<const Mesh>{}, names, &error);
    ASSERT_TRUE(built.has_value()) << error;
    EXPECT_EQ(built->vertexCount(), 3u);
    EXPECT_EQ(built->targetCount(), 0u);
}

TEST(BuildMorphMesh, vertexCountMismatchNamesBothFilesAndCounts) {
    const Mesh neutral = neutralMesh();
    Mesh target = neutralMesh();
    for (int extra = 0; extra < 2; ++extra) {
        target.positions.push_back({2.0f, 2.0f, 0.0f});
        target.normals.push_back({0.0f, 0.0f, 1.0f});
    }
    const std::vector<Mesh> targets = {neutralMesh(), target};
    const std::vector<std::string> names = {"neutral.obj", "ok.obj", "bad_pose.obj"};
    std::string error;
    EXPECT_FALSE(buildMorphMesh(neutral, targets, names, &error).has_value());
    EXPECT_TRUE(contains(error, "neutral.obj")) << error;
    EXPECT_TRUE(contains(error, "bad_pose.obj")) << error;
    EXPECT_FALSE(contains(error, "ok.obj")) << error;
    EXPECT_TRUE(containsNumber(error, 3)) << error;
    EXPECT_TRUE(containsNumber(error, 5)) << error;
}

TEST(BuildMorphMesh, faceCountMismatchNamesBothFilesAndCounts) {
    const Mesh neutral = neutralMesh();
    Mesh target = neutralMesh();
    target.faceSizes = {3, 3};
    target.faceIndices = {0, 1, 2, 0, 2, 1};
    target.triangleIndices = target.faceIndices;
    const std::vector<Mesh> targets = {target};
    const std::vector<std::string> names = {"neutral.obj", "extra_face.obj"};
    std::string error;
    EXPECT_FALSE(buildMorphMesh(neutral, targets, names, &error).has_value());
    EXPECT_TRUE(contains(error, "neutral.obj")) << error;
    EXPECT_TRUE(contains(error, "extra_face.obj")) << error;
    EXPECT_TRUE(containsNumber(error, 1)) << error;
    EXPECT_TRUE(containsNumber(error, 2)) << error;
    EXPECT_TRUE(contains(error, "face")) << error;
}

// Two faces over four vertices: [0 1 2] and [0 2 3].
Mesh quadAsTwoTriangles() {
    Mesh mesh;
    mesh.positions = {
        {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    mesh.normals.assign(4, glm::vec3{0.0f, 0.0f, 1.0f});
    mesh.faceSizes = {3, 3};
    mesh.faceIndices = {0, 1, 2, 0, 2, 3};
    mesh.triangleIndices = mesh.faceIndices;
    return mesh;
}

TEST(BuildMorphMesh, faceIndexMismatchNamesFace) {
    const Mesh neutral = quadAsTwoTriangles();
    Mesh target = quadAsTwoTriangles();
    target.faceIndices = {0, 1, 2, 0, 3, 2};  // the second face is wound the other way
    target.triangleIndices = target.faceIndices;
    const std::vector<Mesh> targets = {target};
    const std::vector<std::string> names = {"neutral.obj", "rewound.obj"};
    std::string error;
    EXPECT_FALSE(buildMorphMesh(neutral, targets, names, &error).has_value());
    EXPECT_TRUE(contains(error, "neutral.obj")) << error;
    EXPECT_TRUE(contains(error, "rewound.obj")) << error;
    EXPECT_TRUE(contains(error, "face 2")) << error;  // one-based, like an OBJ viewer
    EXPECT_FALSE(contains(error, "face 1")) << error;
}

TEST(BuildMorphMesh, faceSizeMismatchNamesFace) {
    Mesh neutral = quadAsTwoTriangles();
    neutral.faceSizes = {4, 3};
    neutral.faceIndices = {0, 1, 2, 3, 0, 1, 2};
    Mesh target = neutral;
    target.faceSizes = {3, 4};
    target.faceIndices = {0, 1, 2, 3, 0, 1, 2};
    const std::vector<Mesh> targets = {target};
    const std::vector<std::string> names = {"neutral.obj", "resized.obj"};
    std::string error;
    EXPECT_FALSE(buildMorphMesh(neutral, targets, names, &error).has_value());
    EXPECT_TRUE(contains(error, "resized.obj")) << error;
    EXPECT_TRUE(contains(error, "face 1")) << error;
}

TEST(BuildMorphMesh, emptyNeutralIsError) {
    const Mesh neutral;
    const std::vector<Mesh> targets = {neutralMesh()};
    const std::vector<std::string> names = {"empty.obj", "target.obj"};
    std::string error;
    EXPECT_FALSE(buildMorphMesh(neutral, targets, names, &error).has_value());
    EXPECT_TRUE(contains(error, "empty.obj")) << error;
}

TEST(BuildMorphMesh, missingNormalsIsError) {
    Mesh neutral = neutralMesh();
    neutral.normals.pop_back();
    const std::vector<std::string> names = {"neutral.obj"};
    std::string error;
    EXPECT_FALSE(buildMorphMesh(neutral, std::span<const Mesh>{}, names, &error).has_value());
    EXPECT_TRUE(contains(error, "neutral.obj")) << error;

    Mesh target = neutralMesh();
    target.normals.clear();
    const std::vector<Mesh> targets = {target};
    const std::vector<std::string> targetNames = {"neutral.obj", "no_normals.obj"};
    error.clear();
    EXPECT_FALSE(buildMorphMesh(neutralMesh(), targets, targetNames, &error).has_value());
    EXPECT_TRUE(contains(error, "no_normals.obj")) << error;
}

TEST(BuildMorphMesh, nullErrorIsAllowed) {
    const Mesh neutral;
    const std::vector<std::string> names = {"empty.obj"};
    EXPECT_FALSE(buildMorphMesh(neutral, std::span<const Mesh>{}, names, nullptr).has_value());
}

// tooManyVertexTargetsIsError is not tested here: kMaxMorphVertexTargets is 2^26, so reaching it
// takes either 2^26 neutral vertices (about 1.6 GB of positions and normals) or about 22 million
// Mesh objects (about 2.7 GB), too much for a unit test.

}  // namespace
}  // namespace morph

namespace morph {
namespace {

// ---------------------------------------------------------------------------------------------
// morphStaysFinite: the bound |p1| + sum |w_k| |d_k| (then the world transform) within FLT_MAX/2.

TEST(MorphStaysFinite, ordinaryBlendsAreFinite) {
    const MorphMesh mesh = twoTargetTriangle();
    const std::vector<float> weights = {1.0f, -2.0f};
    std::string problem;
    EXPECT_TRUE(morphStaysFinite(mesh, weights, glm::dmat4(1.0), &problem)) << problem;
    EXPECT_TRUE(morphStaysFinite(mesh, {}, glm::dmat4(1.0)));
}

TEST(MorphStaysFinite, weightsWhoseSumOverflowsAreCaught) {
    // Each term is finite as a float (3e38 * 1), but two of them sum past FLT_MAX.
    MorphMesh mesh = twoTargetTriangle();
    mesh.targets[1].deltas[2].position = {0.0f, 1.0f, 0.0f};
    mesh.targets[0].deltas[2].position = {0.0f, 1.0f, 0.0f};
    const std::vector<float> weights = {3e38f, 3e38f};
    std::string problem;
    EXPECT_FALSE(morphStaysFinite(mesh, weights, glm::dmat4(1.0), &problem));
    EXPECT_EQ(problem,
              "vertex 0: the morphed position reaches 3e+38, beyond the float32 bound "
              "1.7e+38");
    // Just under the bound passes.
    const std::vector<float> small = {1e37f, 1e37f};
    EXPECT_TRUE(morphStaysFinite(mesh, small, glm::dmat4(1.0), &problem)) << problem;
}

TEST(MorphStaysFinite, normalsAndWeightsThemselves) {
    const MorphMesh mesh = twoTargetTriangle();
    std::string problem;
    // Target 1 moves vertex 0's normal by (1, 0, -1): weight 2e38 overflows the normal only.
    MorphMesh normalsOnly = neutralTriangle();
    normalsOnly.targets = {shearTarget()};
    normalsOnly.targets[0].deltas[2].position = {0.0f, 0.0f, 0.0f};
    const std::vector<float> big = {2e38f};
    EXPECT_FALSE(morphStaysFinite(normalsOnly, big, glm::dmat4(1.0), &problem));
    EXPECT_NE(problem.find("vertex 0: the morphed normal reaches"), std::string::npos) << problem;
    const std::vector<float> nan = {0.0f, std::nanf("")};
    EXPECT_FALSE(morphStaysFinite(mesh, nan, glm::dmat4(1.0), &problem));
    EXPECT_EQ(problem, "weight 1 is not finite");
}

// morphBoundStaysFinite: the same bound with each mesh's largest magnitudes, so true must imply
// that morphStaysFinite passes; near the limit it may say false where the exact check passes.
TEST(MorphBoundStaysFinite, passingImpliesTheExactCheckPasses) {
    MorphMesh mesh = twoTargetTriangle();
    const MorphMagnitudes magnitudes = morphMagnitudes(mesh);
    for (const std::vector<float>& weights :
         {std::vector<float>{1.0f, -2.0f}, std::vector<float>{1000.0f, 1000.0f},
          std::vector<float>{}, std::vector<float>{1e30f, 0.0f}}) {
        if (morphBoundStaysFinite(magnitudes, weights, glm::dmat4(1.0))) {
            EXPECT_TRUE(morphStaysFinite(mesh, weights, glm::dmat4(1.0)));
        }
    }
    EXPECT_TRUE(
        morphBoundStaysFinite(magnitudes, std::vector<float>{1.0f, -2.0f}, glm::dmat4(1.0)));
    // The two targets move different vertices: each vertex alone stays under the bound, but the
    // mesh-wide magnitudes add both, so only the exact check can pass this.
    mesh.targets[0].deltas = std::vector<VertexDelta>(3, {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}});
    mesh.targets[1].deltas = mesh.targets[0].deltas;
    mesh.targets[0].deltas[0].position = {1e38f, 0.0f, 0.0f};
    mesh.targets[1].deltas[1].position = {1e38f, 0.0f, 0.0f};
    for (Vertex& v : mesh.neutral) {
        v.position = {0.0f, 0.0f, 0.0f};
    }
    const std::vector<float> ones = {1.0f, 1.0f};
    EXPECT_FALSE(morphBoundStaysFinite(morphMagnitudes(mesh), ones, glm::dmat4(1.0)));
    EXPECT_TRUE(morphStaysFinite(mesh, ones, glm::dmat4(1.0)));
    // Non-finite weights never pass.
    const std::vector<float> nan = {std::nanf(""), 0.0f};
    EXPECT_FALSE(morphBoundStaysFinite(morphMagnitudes(mesh), nan, glm::dmat4(1.0)));
}

TEST(MorphStaysFinite, worldTransformIsIncluded) {
    const MorphMesh mesh = neutralTriangle();  // positions within [0, 1]
    std::string problem;
    // A translation of 3.5e38 is finite as a double but not as a float.
    glm::dmat4 world(1.0);
    world[3][0] = 3.5e38;
    EXPECT_FALSE(morphStaysFinite(mesh, {}, world, &problem));
    EXPECT_NE(problem.find("column 3, row 0 is 3.5e+38, beyond float32"), std::string::npos)
        << problem;
    // 3e38 fits a float, but a vertex at x = 1 lands at 3e38 + 1 * scale 1e38.
    world = glm::dmat4(1e38);
    world[3] = glm::dvec4(1e38, 0.0, 0.0, 1.0);
    EXPECT_FALSE(morphStaysFinite(mesh, {}, world, &problem));
    EXPECT_EQ(problem,
              "vertex 1: the morphed position in world space reaches 2e+38, beyond the "
              "float32 bound 1.7e+38");
    world[3] = glm::dvec4(1e37, 0.0, 0.0, 1.0);
    world[0][0] = 1e37;
    world[1][1] = 1e37;
    world[2][2] = 1e37;
    EXPECT_TRUE(morphStaysFinite(mesh, {}, world, &problem)) << problem;
}

}  // namespace
}  // namespace morph
