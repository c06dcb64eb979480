// The skinning reference (core/skin.h) against cases worked out by hand from the spec's formula
// (glTF 2.0 §3.7.3: J_j = globalTransform(joint_j) · inverseBindMatrix_j, p' = Σ w_i J_(j_i) p,
// morph first), and the joint matrices that evaluateAsset builds from a node hierarchy.
#include "core/skin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "core/asset.h"
#include "core/morph.h"

namespace morph {
namespace {

void expectVec3(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 0.0f) {
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(actual[c], expected[c], tolerance) << "component " << c;
    }
}

// One vertex, `n` influences.
SkinInfluences influences(std::vector<uint16_t> joints, std::vector<float> weights) {
    SkinInfluences skin;
    skin.influencesPerVertex = static_cast<uint32_t>(joints.size());
    skin.joints = std::move(joints);
    skin.weights = std::move(weights);
    for (size_t i = 0; i < skin.joints.size(); ++i) {
        if (skin.weights[i] != 0.0f) {
            skin.largestJoint = std::max<uint32_t>(skin.largestJoint, skin.joints[i]);
        }
    }
    return skin;
}

// J0 translates by (1, 0, 0). J1 turns 90 degrees about +Z, (x, y, z) -> (-y, x, z), then
// translates by (0, 2, 0). The vertex is the neutral (1, 2, 2) morphed by weight 0.5 of the
// delta (0, 0, 2): p = (1, 2, 3). By hand:
//     J0 p = (2, 2, 3)       J1 p = (-2, 1, 3) + (0, 2, 0) = (-2, 3, 3)
//     0.25 J0 p + 0.75 J1 p = (0.5 - 1.5, 0.5 + 2.25, 0.75 + 2.25) = (-1, 2.75, 3)
// Every product and sum is exact in float, so the reference must give these numbers exactly.
// The normal (1, 0, 0): S's 3x3 is 0.25 I + 0.75 R in the xy plane, a rotation scaled by
// sqrt(0.625) there, so S^-T n points where S n does: (0.25, 0.75, 0) / |..| = (1, 3, 0)/sqrt(10).
TEST(SkinReference, morphThenSkinMatchesTheHandComputedCase) {
    MorphMesh mesh;
    mesh.neutral = {{{1.0f, 2.0f, 2.0f}, {1.0f, 0.0f, 0.0f}}};
    MorphTarget target;
    target.deltas = {{{0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 0.0f}}};
    mesh.targets = {target};
    mesh.skin = influences({0, 1, 0, 0}, {0.25f, 0.75f, 0.0f, 0.0f});

    const glm::mat4 j0 = glm::translate(glm::mat4(1.0f), glm::vec3(1.0f, 0.0f, 0.0f));
    glm::mat4 j1(0.0f);
    j1[0] = glm::vec4(0.0f, 1.0f, 0.0f, 0.0f);   // x -> y
    j1[1] = glm::vec4(-1.0f, 0.0f, 0.0f, 0.0f);  // y -> -x
    j1[2] = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
    j1[3] = glm::vec4(0.0f, 2.0f, 0.0f, 1.0f);
    const std::vector<glm::mat4> joints = {j0, j1};

    std::vector<Vertex> vertices(1);
    const float weight = 0.5f;
    blendMorphTargets(mesh, &weight, 1, vertices.data());
    expectVec3(vertices[0].position, {1.0f, 2.0f, 3.0f});  // the morph comes first
    skinVertices(mesh.skin, joints, vertices);
    expectVec3(vertices[0].position, {-1.0f, 2.75f, 3.0f});
    const float r = 1.0f / std::sqrt(10.0f);
    expectVec3(vertices[0].normal, {r, 3.0f * r, 0.0f}, 1e-7f);

    // Skinning the neutral instead gives (1, 2, 2)'s image: the order matters.
    std::vector<Vertex> skinnedFirst = mesh.neutral;
    skinVertices(mesh.skin, joints, skinnedFirst);
    expectVec3(skinnedFirst[0].position, {-1.0f, 2.75f, 2.0f});
}

// Under the non-uniform scale (2, 1, 1) a normal follows the inverse transpose and a tangent the
// matrix: n = (1, 1, 0)/sqrt(2) -> (1/2, 1, 0) -> (1, 2, 0)/sqrt(5); t = (1, 1, 0)/sqrt(2) ->
// (2, 1, 0) -> (2, 1, 0)/sqrt(5). A mirroring joint, scale (-1, 1, 1), turns n = (1, 0, 0) into
// (-1, 0, 0): the cofactor alone would keep +x, so the determinant's sign has to be applied.
TEST(SkinReference, normalsFollowTheInverseTransposeAndTangentsTheMatrix) {
    const glm::mat4 stretch = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 1.0f, 1.0f));
    const float h = 1.0f / std::sqrt(2.0f);
    const float f = 1.0f / std::sqrt(5.0f);
    expectVec3(skinNormal(stretch, {h, h, 0.0f}), {f, 2.0f * f, 0.0f}, 1e-7f);
    expectVec3(skinTangent(stretch, {h, h, 0.0f}), {2.0f * f, f, 0.0f}, 1e-7f);
    // skinVertices takes the same rules: the vertex (1, 0, 0) goes to (2, 0, 0).
    std::vector<Vertex> vertex = {{{1.0f, 0.0f, 0.0f}, {h, h, 0.0f}}};
    skinVertices(influences({0, 0, 0, 0}, {1.0f, 0.0f, 0.0f, 0.0f}),
                 std::vector<glm::mat4>{stretch}, vertex);
    expectVec3(vertex[0].position, {2.0f, 0.0f, 0.0f});
    expectVec3(vertex[0].normal, {f, 2.0f * f, 0.0f}, 1e-7f);

    const glm::mat4 mirror = glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f));
    expectVec3(skinNormal(mirror, {1.0f, 0.0f, 0.0f}), {-1.0f, 0.0f, 0.0f});
    // A matrix of rank 0 has no normal direction to give: the morphed normal stays.
    expectVec3(skinNormal(glm::mat4(0.0f), {0.0f, 1.0f, 0.0f}), {0.0f, 1.0f, 0.0f});
}

// Skinning from one array into another (the CPU path keeps its morph apart from what it draws):
// the morph is left as it was, and vertices past the skin's count are copied unmoved. J0
// translates by (1, 0, 0): (1, 2, 3) -> (2, 2, 3); the second vertex has no influences.
TEST(SkinReference, skinningIntoAnotherArrayLeavesTheMorphAsItWas) {
    const std::vector<Vertex> morphed = {{{1.0f, 2.0f, 3.0f}, {0.0f, 0.0f, 1.0f}},
                                         {{4.0f, 5.0f, 6.0f}, {0.0f, 1.0f, 0.0f}}};
    const std::vector<glm::mat4> joints = {
        glm::translate(glm::mat4(1.0f), glm::vec3(1.0f, 0.0f, 0.0f))};
    std::vector<Vertex> out(2);
    skinVertices(influences({0, 0, 0, 0}, {1.0f, 0.0f, 0.0f, 0.0f}), joints, morphed, out);
    expectVec3(out[0].position, {2.0f, 2.0f, 3.0f});
    expectVec3(out[0].normal, {0.0f, 0.0f, 1.0f});
    expectVec3(out[1].position, {4.0f, 5.0f, 6.0f});
    expectVec3(out[1].normal, {0.0f, 1.0f, 0.0f});
    expectVec3(morphed[0].position, {1.0f, 2.0f, 3.0f});
}

// Eight influences (JOINTS_0 and JOINTS_1) with weights 1/8 each on joints that translate by
// (k, 0, 0), k = 0..7: the vertex moves by the mean, 3.5. A zero weight's joint is never read,
// even one past the joint list (index 40 below, with eight matrices).
TEST(SkinReference, eightInfluencesAndZeroWeightsSkipped) {
    std::vector<glm::mat4> joints;
    for (int k = 0; k < 8; ++k) {
        joints.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(float(k), 0.0f, 0.0f)));
    }
    const SkinInfluences eight =
        influences({0, 1, 2, 3, 4, 5, 6, 7}, std::vector<float>(8, 0.125f));
    expectVec3(skinPosition(skinMatrix(eight, 0, joints), {0.0f, 1.0f, 0.0f}), {3.5f, 1.0f, 0.0f});

    const SkinInfluences padded = influences({5, 40, 40, 40}, {1.0f, 0.0f, 0.0f, 0.0f});
    expectVec3(skinPosition(skinMatrix(padded, 0, joints), {0.0f, 0.0f, 0.0f}), {5.0f, 0.0f, 0.0f});
}

// Joint matrices from a node hierarchy, by hand: the root (node 0) translates by (0, 0, 5); the
// joint (node 1, its child) turns 90 degrees about +Z; its inverse bind matrix translates by
// (-1, 0, 0). J = T(0,0,5) · R · T(-1,0,0), so the point (1, 0, 0), where the joint's bind pose
// puts it, goes to R · 0 + (0, 0, 5) = (0, 0, 5), and (2, 0, 0) to R (1, 0, 0) + (0, 0, 5) =
// (0, 1, 5). The skinned mesh's node (node 2) translates by (100, 0, 0): the draw item keeps
// that world matrix but is marked skinned, and the matrix is not part of J.
TEST(SkinReference, jointMatricesComeFromTheHierarchyNotTheMeshNode) {
    Asset asset;
    asset.nodes.resize(3);
    asset.nodes[0].translation = {0.0, 0.0, 5.0};
    asset.nodes[0].children = {1};
    asset.nodes[1].rotation = glm::angleAxis(std::acos(-1.0) / 2.0, glm::dvec3(0.0, 0.0, 1.0));
    asset.nodes[2].translation = {100.0, 0.0, 0.0};
    asset.nodes[2].mesh = 0;
    asset.nodes[2].skin = 0;
    AssetMesh mesh;
    AssetPrimitive primitive;
    primitive.mesh.neutral = {{{1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    primitive.mesh.skin = influences({0, 0, 0, 0}, {1.0f, 0.0f, 0.0f, 0.0f});
    mesh.primitives.push_back(primitive);
    asset.meshes.push_back(mesh);
    AssetSkin skin;
    skin.joints = {1};
    skin.inverseBindMatrices = {glm::translate(glm::dmat4(1.0), glm::dvec3(-1.0, 0.0, 0.0))};
    asset.skins.push_back(skin);
    asset.scenes = {{0, 2}};

    std::string error;
    std::vector<std::vector<glm::mat4>> joints;
    const auto items = evaluateAsset(asset, AssetPose{}, &error, nullptr, &joints);
    ASSERT_TRUE(items) << error;
    ASSERT_EQ(items->size(), 1u);
    EXPECT_EQ((*items)[0].skin, 0);
    EXPECT_EQ((*items)[0].world[3][0], 100.0);
    ASSERT_EQ(joints.size(), 1u);
    ASSERT_EQ(joints[0].size(), 1u);
    const glm::mat4& j = joints[0][0];
    expectVec3(skinPosition(j, {1.0f, 0.0f, 0.0f}), {0.0f, 0.0f, 5.0f}, 1e-6f);
    expectVec3(skinPosition(j, {2.0f, 0.0f, 0.0f}), {0.0f, 1.0f, 5.0f}, 1e-6f);

    // Without a skin the same node is drawn by its own transform.
    asset.nodes[2].skin = -1;
    const auto plain = evaluateAsset(asset, AssetPose{}, &error, nullptr, &joints);
    ASSERT_TRUE(plain) << error;
    EXPECT_EQ((*plain)[0].skin, -1);
}

// The finiteness bound: a skin matrix of weights >= 0 summing to 1 is bounded entry by entry by
// the joints' largest magnitudes; a NaN entry bounds nothing.
TEST(SkinReference, boundMatrixHoldsTheLargestEntries) {
    glm::mat4 a(1.0f);
    a[3] = glm::vec4(-7.0f, 2.0f, 0.0f, 1.0f);
    glm::mat4 b(1.0f);
    b[0][0] = -3.0f;
    b[3] = glm::vec4(1.0f, 9.0f, 0.0f, 1.0f);
    const glm::dmat4 bound = skinBoundMatrix(std::vector<glm::mat4>{a, b});
    EXPECT_EQ(bound[0][0], 3.0);
    EXPECT_EQ(bound[3][0], 7.0);
    EXPECT_EQ(bound[3][1], 9.0);
    EXPECT_EQ(bound[3][3], 1.0);
    b[1][1] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_TRUE(std::isinf(skinBoundMatrix(std::vector<glm::mat4>{a, b})[1][1]));
}

}  // namespace
}  // namespace morph
