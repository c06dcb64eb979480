// Tests of the glTF loader's skins (io/gltf/skins.cpp, glTF 2.0 spec §3.7.3) on small files built
// here: JOINTS_n / WEIGHTS_n of every component type the spec allows, inverse bind matrices, and
// each bad input of docs/GLTF.md's skin rows, fatal or recoverable as the table says.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/gltf_builder.h"
#include "io/gltf_loader.h"

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, loadDoc, expectFatal, expectRecoverable, ...

// A skinned triangle: node 0 draws mesh 0 with skin 0, whose joints are node 1 (a root) and its
// child node 2. The values are the ones the tests below change.
struct SkinnedTriangle {
    int jointType = kUnsignedByte;
    int weightType = kFloat;  // FLOAT, or UNSIGNED_BYTE / UNSIGNED_SHORT (normalized)
    std::vector<double> joints = {0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
    // Per vertex four weights, as stored: floats, or integer codes for the normalized types.
    std::vector<double> weights = {0.5, 0.5, 0, 0, 1, 0, 0, 0, 0.25, 0.75, 0, 0};
    bool secondSet = false;  // JOINTS_1 / WEIGHTS_1 as a copy of the first set
    int ibmCount = 2;        // 0: no inverseBindMatrices
    std::string ibmType = "MAT4";
    std::string skinExtra;  // more members of skins[0]
    std::string skinJoints = "[1, 2]";
    std::string attributesExtra;  // more members of the primitive's attributes
    std::string nodes = R"([{"mesh": 0, "skin": 0}, {"children": [2], "translation": [0, 1, 0]},
                            {"translation": [1, 0, 0]}])";
    std::string scenes = R"([{"nodes": [0, 1]}])";

    Doc doc(Blob* blob) const {
        *blob = triangleBlob();
        std::string views = std::string("[") + kTriangleView;
        std::string accessors = std::string("[") + kTriangleAccessor;
        int accessorCount = 1;
        const auto view = [&](size_t offset) {
            blob->pad4();
            views += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                     R"(, "byteLength": )" + std::to_string(blob->size() - offset) + "}";
        };
        const auto addAccessor = [&](int componentType, bool normalized, int count,
                                     const std::string& type) {
            const int viewIndex = accessorCount;
            accessors += R"(, {"bufferView": )" + std::to_string(viewIndex) +
                         R"(, "componentType": )" + std::to_string(componentType) +
                         (normalized ? R"(, "normalized": true)" : "") + R"(, "count": )" +
                         std::to_string(count) + R"(, "type": ")" + type + "\"}";
            return accessorCount++;
        };
        std::string attributes = R"("POSITION": 0)";
        for (int set = 0; set < (secondSet ? 2 : 1); ++set) {
            size_t offset = blob->size();
            for (double j : joints) {
                blob->put(jointType, j);
            }
            view(offset);
            const int jointAccessor = addAccessor(jointType, false, 3, "VEC4");
            offset = blob->size();
            for (double w : weights) {
                blob->put(weightType, w);
            }
            view(offset);
            const int weightAccessor = addAccessor(weightType, weightType != kFloat, 3, "VEC4");
            attributes += ", \"JOINTS_" + std::to_string(set) +
                          "\": " + std::to_string(jointAccessor) + ", \"WEIGHTS_" +
                          std::to_string(set) + "\": " + std::to_string(weightAccessor);
        }
        std::string skin = R"({"joints": )" + skinJoints;
        if (ibmCount > 0) {
            const size_t offset = blob->size();
            for (int m = 0; m < ibmCount; ++m) {
                // Translations by (-m, -1, 0): the inverse of where joint m is bound.
                blob->floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0});
                blob->floats({-static_cast<float>(m), -1, 0, 1});
            }
            view(offset);
            skin += R"(, "inverseBindMatrices": )" +
                    std::to_string(addAccessor(kFloat, false, ibmCount, ibmType));
        }
        skin += skinExtra + "}";
        Doc doc;
        doc.bufferViews = views + "]";
        doc.accessors = accessors + "]";
        doc.meshes =
            R"([{"primitives": [{"attributes": {)" + attributes + attributesExtra + "}}]}]";
        doc.nodes = nodes;
        doc.scenes = scenes;
        doc.more = R"(, "skins": [)" + skin + "]";
        return doc;
    }
};

std::optional<Asset> load(const SkinnedTriangle& file, std::string* error,
                          const GltfLimits& limits = {}) {
    Blob blob;
    const Doc doc = file.doc(&blob);
    return loadDoc("skin", doc, blob, error, limits);
}

void expectFatal(const SkinnedTriangle& file, const std::string& expected,
                 const GltfLimits& limits = {}) {
    Blob blob;
    const Doc doc = file.doc(&blob);
    gltf_test::expectFatal(doc, blob, expected, limits);
}

void expectRecoverable(const SkinnedTriangle& file, const std::string& expected) {
    Blob blob;
    const Doc doc = file.doc(&blob);
    gltf_test::expectRecoverable(doc, blob, expected);
}

// Every component type §3.7.3.2 allows: joints UNSIGNED_BYTE or UNSIGNED_SHORT, weights FLOAT or
// normalized UNSIGNED_BYTE / UNSIGNED_SHORT (codes c / 255 and c / 65535).
TEST(GltfSkins, readsJointsWeightsAndInverseBindMatricesOfEveryComponentType) {
    for (const int jointType : {kUnsignedByte, kUnsignedShort}) {
        for (const int weightType : {kFloat, kUnsignedByte, kUnsignedShort}) {
            SCOPED_TRACE(std::to_string(jointType) + " " + std::to_string(weightType));
            SkinnedTriangle file;
            file.jointType = jointType;
            file.weightType = weightType;
            const double one = weightType == kUnsignedByte    ? 255.0
                               : weightType == kUnsignedShort ? 65535.0
                                                              : 1.0;
            // 0.5 is not a code; 0.2 + 0.8 = 51/255 + 204/255 and 13107/65535 + 52428/65535.
            const double fifth = weightType == kFloat ? 0.2 : one / 5.0;
            file.weights = {fifth, one - fifth, 0, 0, one, 0, 0, 0, 0, one, 0, 0};
            file.joints = {1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
            std::string error;
            const auto asset = load(file, &error);
            ASSERT_TRUE(asset) << error;
            EXPECT_FALSE(hasWarning(*asset, "WEIGHTS")) << allWarnings(*asset);
            const SkinInfluences& skin = asset->meshes[0].primitives[0].mesh.skin;
            ASSERT_EQ(skin.influencesPerVertex, 4u);
            EXPECT_EQ(skin.joints, (std::vector<uint16_t>{1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}));
            EXPECT_FLOAT_EQ(skin.weights[0], 0.2f);
            EXPECT_FLOAT_EQ(skin.weights[1], 0.8f);
            EXPECT_EQ(skin.weights[4], 1.0f);
            EXPECT_EQ(skin.weights[9], 1.0f);
            EXPECT_EQ(skin.largestJoint, 1u);
            ASSERT_EQ(asset->skins.size(), 1u);
            EXPECT_EQ(asset->skins[0].joints, (std::vector<int>{1, 2}));
            ASSERT_EQ(asset->skins[0].inverseBindMatrices.size(), 2u);
            EXPECT_EQ(asset->skins[0].inverseBindMatrices[1][3][0], -1.0);
            EXPECT_EQ(asset->skins[0].inverseBindMatrices[1][3][1], -1.0);
            EXPECT_EQ(asset->nodes[0].skin, 0);
            EXPECT_EQ(asset->nodes[1].skin, -1);
        }
    }
}

TEST(GltfSkins, eightInfluencesAndAbsentInverseBindMatrices) {
    SkinnedTriangle file;
    file.secondSet = true;
    // Each set sums to 1, so the two together sum to 2: halved, with a recoverable error.
    file.ibmCount = 0;
    file.skinExtra = R"(, "skeleton": 1)";
    std::string error;
    const auto asset = load(file, &error);
    ASSERT_TRUE(asset) << error;
    const SkinInfluences& skin = asset->meshes[0].primitives[0].mesh.skin;
    ASSERT_EQ(skin.influencesPerVertex, 8u);
    EXPECT_EQ(skin.joints.size(), 24u);
    EXPECT_EQ(skin.joints[8 + 4], 1u);  // vertex 1, JOINTS_1.x
    EXPECT_FLOAT_EQ(skin.weights[0], 0.25f);
    EXPECT_FLOAT_EQ(skin.weights[4], 0.25f);
    EXPECT_TRUE(hasWarning(*asset, "ACCESSOR_WEIGHTS_NON_NORMALIZED: 3 vertices"))
        << allWarnings(*asset);
    EXPECT_EQ(asset->skins[0].inverseBindMatrices,
              (std::vector<glm::dmat4>{glm::dmat4(1.0), glm::dmat4(1.0)}));
    EXPECT_EQ(asset->skins[0].skeleton, 1);
}

// Weights that do not sum to 1 are divided by their sum; all zero, the first joint takes 1.
TEST(GltfSkins, weightsOffTheirSumAreRenormalized) {
    SkinnedTriangle file;
    file.weights = {0.5, 0.5, 0, 0, 2, 2, 0, 0, 0, 0, 0, 0};
    std::string error;
    const auto asset = load(file, &error);
    ASSERT_TRUE(asset) << error;
    const SkinInfluences& skin = asset->meshes[0].primitives[0].mesh.skin;
    EXPECT_EQ(skin.weights, (std::vector<float>{0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0}));
    EXPECT_TRUE(hasWarning(*asset,
                           "mesh 0 primitive 0 WEIGHTS_0: ACCESSOR_WEIGHTS_NON_NORMALIZED: "
                           "2 vertices' weights do not sum to 1 (vertex 1: 4)"))
        << allWarnings(*asset);
    expectRecoverable(file, "ACCESSOR_WEIGHTS_NON_NORMALIZED");
}

TEST(GltfSkins, badInfluencesAreFatal) {
    SkinnedTriangle file;
    file.joints[1] = 2;  // vertex 0 weighs joint 2 of a two-joint skin
    expectFatal(file,
                "nodes[0]: ACCESSOR_JOINTS_INDEX_OOB: mesh 0 primitive 0 vertex 0 has "
                "joint 2 (with a weight), but skin 0 has 2 joints");
    file = {};
    file.joints[2] = 9;  // with weight 0: never read, so no error
    std::string error;
    EXPECT_TRUE(load(file, &error)) << error;

    file = {};
    file.weights[1] = -0.5;
    file.weights[0] = 1.5;
    expectFatal(file,
                "mesh 0 primitive 0 WEIGHTS_0: ACCESSOR_WEIGHTS_NEGATIVE: vertex 0 "
                "component 1 has weight -0.5");

    file = {};
    file.attributesExtra = R"(, "JOINTS_1": 1)";
    expectFatal(file,
                "mesh 0 primitive 0: MESH_PRIMITIVE_JOINTS_WEIGHTS_MISMATCH: 2 JOINTS_n "
                "and 1 WEIGHTS_n attributes; JOINTS_1 has no WEIGHTS_1");
    file.attributesExtra = R"(, "WEIGHTS_1": 2)";
    expectFatal(file, "WEIGHTS_1 has no JOINTS_1");
    file.attributesExtra = R"(, "WEIGHTS_2": 2, "JOINTS_2": 1)";
    expectFatal(file, "MESH_PRIMITIVE_INDEXED_SEMANTIC_CONTINUITY: JOINTS_2 without JOINTS_1");

    file = {};
    file.jointType = kFloat;
    expectFatal(file,
                "mesh 0 primitive 0 JOINTS_0: MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_"
                "FORMAT: accessor 1 is FLOAT; expected UNSIGNED_BYTE or UNSIGNED_SHORT");
    file = {};
    file.weightType = kShort;  // signed: not a weight type
    file.weights = {16383, 16384, 0, 0, 32767, 0, 0, 0, 0, 32767, 0, 0};
    expectFatal(file,
                "WEIGHTS_0: MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT: accessor 2 "
                "is SHORT (normalized)");
}

TEST(GltfSkins, badSkinsAreFatal) {
    SkinnedTriangle file;
    file.skinJoints = "[1, 7]";
    expectFatal(file, "skins[0].joints[1]: UNRESOLVED_REFERENCE: node 7 does not exist");
    file = {};
    file.ibmCount = 1;
    expectFatal(file,
                "skins[0].inverseBindMatrices: INVALID_IBM_ACCESSOR_COUNT: accessor 3 has "
                "1 matrices for 2 joints");
    file = {};
    file.ibmType = "VEC4";
    expectFatal(file,
                "skins[0].inverseBindMatrices: SKIN_IBM_INVALID_FORMAT: accessor 3 is "
                "VEC4 of FLOAT; expected MAT4 of FLOAT");
    file = {};
    file.skinExtra = R"(, "skeleton": 9)";
    expectFatal(file, "skins[0].skeleton: UNRESOLVED_REFERENCE: node 9");
    file = {};
    file.nodes = R"([{"mesh": 0, "skin": 3}, {"children": [2]}, {}])";
    expectFatal(file, "nodes[0].skin: UNRESOLVED_REFERENCE: skin 3 does not exist");

    GltfLimits limits;
    limits.maxSkinJoints = 1;
    expectFatal(SkinnedTriangle{}, "skins[0].joints: 2 joints, more than the limit of 1", limits);

    file = {};
    file.secondSet = true;
    file.attributesExtra = R"(, "JOINTS_2": 1, "WEIGHTS_2": 2)";
    expectFatal(file,
                "3 JOINTS_n sets give 12 influences per vertex, more than the 8 vkmorph "
                "reads");
}

// A skin on a node whose mesh has no JOINTS_0 has nothing to move; the reverse is a warning.
TEST(GltfSkins, skinAndMeshMustAgree) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0, "skin": 0}, {}])";
    doc.more = R"(, "skins": [{"joints": [1]}])";
    gltf_test::expectFatal(doc, blob,
                           "nodes[0]: NODE_SKIN_WITH_NON_SKINNED_MESH: the node has skin 0, but "
                           "no primitive of mesh 0 has JOINTS_0");

    SkinnedTriangle file;
    file.nodes = R"([{"mesh": 0}, {"children": [2]}, {}])";
    std::string error;
    const auto asset = load(file, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "nodes[0]: NODE_SKINNED_MESH_WITHOUT_SKIN"))
        << allWarnings(*asset);
    EXPECT_EQ(asset->nodes[0].skin, -1);
}

TEST(GltfSkins, recoverableSkinErrors) {
    SkinnedTriangle file;
    // Joint 2 made a root of its own: no common root.
    file.nodes = R"([{"mesh": 0, "skin": 0}, {"translation": [0, 1, 0]}, {}])";
    file.scenes = R"([{"nodes": [0, 1, 2]}])";
    expectRecoverable(file, "skins[0].joints: SKIN_NO_COMMON_ROOT: node 2 and node 1");
    file = {};
    file.skinExtra = R"(, "skeleton": 2)";  // the child is not above node 1
    expectRecoverable(file,
                      "skins[0].skeleton: SKIN_SKELETON_INVALID: node 2 is not above joint "
                      "node 1");
    file = {};
    file.skinJoints = "[1, 1]";
    expectRecoverable(file, "skins[0].joints: DUPLICATE_ELEMENTS: node 1 is listed twice");
}

}  // namespace
}  // namespace morph::io
