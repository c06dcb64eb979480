// Tests of the glTF loader on small files built here (JSON with base64 data: URIs, external .bin
// files, hand-made GLBs), with expected values worked out by hand from the glTF 2.0 spec:
// primitives (topologies, indices, generated normals) and morph targets (io/gltf/meshes.cpp,
// targets.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "io/gltf_builder.h"
#include "io/gltf_loader.h"

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, makeGlb, loadDoc, ...

// Primitives.

// Six positions (view 0, 72 bytes) and UNSIGNED_BYTE indices (view 1) in `mode`.
std::optional<Asset> loadTopology(const std::string& name, int mode,
                                  std::initializer_list<double> indexValues, std::string* error) {
    Blob blob;
    blob.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0});
    const size_t indexOffset = blob.ints(kUnsignedByte, indexValues);
    Doc doc;
    std::string indices;
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 72})";
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3"})";
    if (indexValues.size() > 0) {
        doc.bufferViews += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(indexOffset) +
                           R"(, "byteLength": )" + std::to_string(indexValues.size()) + "}";
        doc.accessors += R"(, {"bufferView": 1, "componentType": 5121, "count": )" +
                         std::to_string(indexValues.size()) + R"(, "type": "SCALAR"})";
        indices = R"(, "indices": 1)";
    }
    doc.bufferViews += "]";
    doc.accessors += "]";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "mode": )" +
                 std::to_string(mode) + indices + "}]}]";
    return loadDoc(name, doc, blob, error);
}

TEST(GltfPrimitive, trianglesKeepIndexOrder) {
    std::string error;
    const auto asset = loadTopology("triangles", 4, {0, 1, 2, 2, 1, 3}, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3}));
    EXPECT_EQ(mesh.faceSizes, (std::vector<uint32_t>{3, 3}));
    EXPECT_EQ(mesh.faceIndices, mesh.triangleIndices);
}

TEST(GltfPrimitive, incompleteTriangleIsDroppedWithAWarning) {
    std::string error;
    const auto asset = loadTopology("incomplete", 4, {0, 1, 2, 3}, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.triangleIndices,
              (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_TRUE(hasWarning(*asset, "mesh 0 primitive 0: 4 indices is not a multiple of 3"))
        << allWarnings(*asset);
}

TEST(GltfPrimitive, triangleStripAlternatesWinding) {
    // Spec §3.7.2.1: p_i = {v_i, v_(i+(1+i%2)), v_(i+(2-i%2))}.
    std::string error;
    auto asset = loadTopology("strip", 5, {0, 1, 2, 3, 4}, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
    EXPECT_EQ(mesh.faceSizes, (std::vector<uint32_t>{3, 3, 3}));
    EXPECT_EQ(mesh.faceIndices, mesh.triangleIndices);

    // Repeated indices stitch strips; the zero-area triangles they make are skipped:
    // i=0 (0,1,2), i=1 (1,2,2) skipped, i=2 (2,2,3) skipped, i=3 (2,4,3).
    asset = loadTopology("strip", 5, {0, 1, 2, 2, 3, 4}, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.triangleIndices,
              (std::vector<uint32_t>{0, 1, 2, 2, 4, 3}));

    // Non-indexed strips use the vertices in order.
    asset = loadTopology("strip", 5, {}, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.triangleIndices.size(), 12u);
}

TEST(GltfPrimitive, triangleFanAroundFirstVertex) {
    // Spec §3.7.2.1: p_i = {v_(i+1), v_(i+2), v_0}.
    std::string error;
    auto asset = loadTopology("fan", 6, {}, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5, 0}));
    EXPECT_EQ(mesh.faceSizes, (std::vector<uint32_t>{3, 3, 3, 3}));

    asset = loadTopology("fan", 6, {5, 4, 3, 2}, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.triangleIndices,
              (std::vector<uint32_t>{4, 3, 5, 3, 2, 5}));
}

TEST(GltfPrimitive, pointsAndLinesAreSkippedWithAWarning) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0},
                                     {"attributes": {"POSITION": 0}, "mode": 4},
                                     {"attributes": {"POSITION": 0}, "mode": 1},
                                     {"attributes": {"POSITION": 0}, "mode": 2},
                                     {"attributes": {"POSITION": 0}, "mode": 3}]}])";
    std::string error;
    const auto asset = loadDoc("points", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->meshes[0].primitives.size(), 1u);
    EXPECT_TRUE(hasWarning(*asset, "mesh 0 primitive 0: points are not drawn; skipped"))
        << allWarnings(*asset);
    EXPECT_TRUE(hasWarning(*asset, "mesh 0 primitive 2: lines are not drawn; skipped"));
    EXPECT_TRUE(hasWarning(*asset, "mesh 0 primitive 3: line loops are not drawn; skipped"));
    EXPECT_TRUE(hasWarning(*asset, "mesh 0 primitive 4: line strips are not drawn; skipped"));

    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "mode": 7}]}])";
    EXPECT_FALSE(loadDoc("points", doc, blob, &error));
    EXPECT_NE(
        error.find("mesh 0 primitive 0: VALUE_NOT_IN_LIST: mode 7 is not a glTF primitive mode"),
        std::string::npos)
        << error;
}

TEST(GltfPrimitive, missingNormalsAreGeneratedFlat) {
    // Non-indexed: no vertex is shared, so the vertex normals are the face normals.
    Blob blob;
    blob.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0});
    Doc doc;
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 72}])";
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}}]}])";
    std::string error;
    const auto asset = loadDoc("flat", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
    EXPECT_TRUE(primitive.flatNormals);
    // Triangle 0 lies in z = 0, counter-clockwise from +Z; triangle 1 in x = 0:
    // (0,0,1) - (0,0,0) x (0,1,0) - (0,0,0) = (-1, 0, 0).
    for (int v = 0; v < 3; ++v) {
        expectVec3(primitive.mesh.neutral[static_cast<size_t>(v)].normal, 0, 0, 1);
        expectVec3(primitive.mesh.neutral[static_cast<size_t>(v + 3)].normal, -1, 0, 0);
    }
    // Vertex order is the accessor order.
    expectVec3(primitive.mesh.neutral[4].position, 0, 0, 1);
}

TEST(GltfPrimitive, indexOutOfRangeIsAnError) {
    std::string error;
    EXPECT_FALSE(loadTopology("bad_index", 4, {0, 1, 6}, &error));
    EXPECT_NE(error.find("mesh 0 primitive 0: ACCESSOR_INDEX_OOB: index 2 is 6, but the primitive "
                         "has 6 vertices"),
              std::string::npos)
        << error;
}

TEST(GltfPrimitive, positionIsRequired) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes = R"([{"primitives": [{"attributes": {"NORMAL": 0}}]}])";
    std::string error;
    EXPECT_FALSE(loadDoc("no_position", doc, blob, &error));
    EXPECT_NE(error.find("mesh 0 primitive 0: MESH_PRIMITIVE_NO_POSITION: no POSITION attribute"),
              std::string::npos)
        << error;
}

// ---------------------------------------------------------------------------------------------
// Morph targets.

TEST(GltfTargets, extraAttributesAndMovedLists) {
    Blob blob = triangleBlob();  // view 0: POSITION
    const auto addView = [&blob](std::initializer_list<float> values) {
        const size_t offset = blob.floats(values);
        return R"({"buffer": 0, "byteOffset": )" + std::to_string(offset) + R"(, "byteLength": )" +
               std::to_string(values.size() * 4) + "}";
    };
    const auto accessor = [](int view, const char* type) {
        return R"({"bufferView": )" + std::to_string(view) +
               R"(, "componentType": 5126, "count": 3, "type": ")" + type + "\"}";
    };
    Doc doc;
    doc.bufferViews = std::string("[") + kTriangleView + ", " +
                      addView({0, 0, 1, 0, 0, 1, 0, 0, 1}) + ", " +                 // 1 NORMAL
                      addView({1, 0, 0, 1, 1, 0, 0, -1, 0, 0, 1, 1}) + ", " +       // 2 TANGENT
                      addView({0, 0, 1, 0, 0, 1}) + ", " +                          // 3 TEXCOORD_0
                      addView({1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 0.5f}) + ", " +     // 4 COLOR_0
                      addView({0, 0, 0.5f, 0, 0, 0.5f, 0, 0, 0.5f}) + ", " +        // 5 t0 POSITION
                      addView({0, 0.5f, 0, 0, 0.5f, 0, 0.1f, 0.2f, 0.3f}) + ", " +  // 6 t0 TANGENT
                      addView({0.5f, 0, 0, 0.5f, 0.25f, 0.25f}) + ", " +      // 7 t0 TEXCOORD_0
                      addView({0, 0.1f, 0, 0, 0.1f, 0, 0, 0.1f, 0}) + ", " +  // 8 t1 NORMAL
                      addView({-1, 0, 0, 0, -1, 0, 0, 0, -1}) + ", " +        // 9 t1 COLOR_0
                      addView({1, 1, 1, 1, 1, 1}) + "]";                      // 10 t1 TEXCOORD_1
    doc.accessors = "[" + accessor(0, "VEC3") + ", " + accessor(1, "VEC3") + ", " +
                    accessor(2, "VEC4") + ", " + accessor(3, "VEC2") + ", " + accessor(4, "VEC4") +
                    ", " + accessor(5, "VEC3") + ", " + accessor(6, "VEC3") + ", " +
                    accessor(7, "VEC2") + ", " + accessor(8, "VEC3") + ", " + accessor(9, "VEC3") +
                    ", " + accessor(10, "VEC2") + "]";
    doc.meshes = R"([{"primitives": [{
        "attributes": {"POSITION": 0, "NORMAL": 1, "TANGENT": 2, "TEXCOORD_0": 3, "COLOR_0": 4},
        "targets": [{"POSITION": 5, "TANGENT": 6, "TEXCOORD_0": 7},
                    {"NORMAL": 8, "COLOR_0": 9, "TEXCOORD_1": 10}]}]}])";
    std::string error;
    const auto asset = loadDoc("extras", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->meshes[0].targetCount, 2u);
    const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
    EXPECT_FALSE(primitive.flatNormals);

    // POSITION and NORMAL deltas in the MorphMesh, zero where a target lacks them.
    const MorphMesh& mesh = primitive.mesh;
    ASSERT_EQ(mesh.targetCount(), 2u);
    expectVec3(mesh.targets[0].deltas[2].position, 0, 0, 0.5f);
    expectVec3(mesh.targets[0].deltas[2].normal, 0, 0, 0);
    expectVec3(mesh.targets[1].deltas[1].position, 0, 0, 0);
    expectVec3(mesh.targets[1].deltas[1].normal, 0, 0.1f, 0);

    ASSERT_EQ(primitive.movedAttributes.size(), 2u);
    EXPECT_EQ(primitive.movedAttributes[0],
              (std::vector<std::string>{"POSITION", "TANGENT", "TEXCOORD_0"}));
    EXPECT_EQ(primitive.movedAttributes[1], (std::vector<std::string>{"NORMAL", "COLOR_0"}));
    EXPECT_TRUE(hasWarning(*asset,
                           "mesh 0 primitive 0: MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR: "
                           "target 1 moves TEXCOORD_1, which the "
                           "primitive does not have; ignored"))
        << allWarnings(*asset);

    const auto find = [&primitive](const std::string& semantic) -> const ExtraAttribute* {
        for (const ExtraAttribute& extra : primitive.mesh.extras) {
            if (extra.semantic == semantic) {
                return &extra;
            }
        }
        return nullptr;
    };
    ASSERT_EQ(primitive.mesh.extras.size(), 3u);
    const ExtraAttribute* tangent = find("TANGENT");
    ASSERT_NE(tangent, nullptr);
    EXPECT_EQ(tangent->components, 4u);
    EXPECT_EQ(tangent->neutral, (std::vector<float>{1, 0, 0, 1, 1, 0, 0, -1, 0, 0, 1, 1}));
    ASSERT_EQ(tangent->targetDeltas.size(), 2u);
    // VEC3 deltas applied to xyz; w (handedness) never moves.
    EXPECT_EQ(tangent->targetDeltas[0],
              (std::vector<float>{0, 0.5f, 0, 0, 0, 0.5f, 0, 0, 0.1f, 0.2f, 0.3f, 0}));
    EXPECT_TRUE(tangent->targetDeltas[1].empty());

    const ExtraAttribute* texcoord = find("TEXCOORD_0");
    ASSERT_NE(texcoord, nullptr);
    EXPECT_EQ(texcoord->components, 2u);
    EXPECT_EQ(texcoord->neutral, (std::vector<float>{0, 0, 1, 0, 0, 1}));
    EXPECT_EQ(texcoord->targetDeltas[0], (std::vector<float>{0.5f, 0, 0, 0.5f, 0.25f, 0.25f}));
    EXPECT_TRUE(texcoord->targetDeltas[1].empty());

    // A VEC4 colour moved by VEC3 deltas: alpha's delta is 0.
    const ExtraAttribute* color = find("COLOR_0");
    ASSERT_NE(color, nullptr);
    EXPECT_EQ(color->components, 4u);
    EXPECT_EQ(color->neutral, (std::vector<float>{1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 0.5f}));
    EXPECT_TRUE(color->targetDeltas[0].empty());
    EXPECT_EQ(color->targetDeltas[1], (std::vector<float>{-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0}));
}

TEST(GltfTargets, normalDeltaWithoutNormalsIsIgnored) {
    Blob blob = triangleBlob();
    blob.floats({0, 0, 1, 0, 0, 1, 0, 0, 1});
    Doc doc = triangleDoc();
    doc.bufferViews = std::string("[") + kTriangleView +
                      R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 36}])";
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                      "targets": [{"POSITION": 1, "NORMAL": 1}]}]}])";
    std::string error;
    const auto asset = loadDoc("normal_delta", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
    EXPECT_TRUE(primitive.flatNormals);
    expectVec3(primitive.mesh.targets[0].deltas[0].position, 0, 0, 1);
    expectVec3(primitive.mesh.targets[0].deltas[0].normal, 0, 0, 0);
    EXPECT_EQ(primitive.movedAttributes[0], std::vector<std::string>{"POSITION"});
    EXPECT_TRUE(hasWarning(*asset, "target 0 moves NORMAL")) << allWarnings(*asset);
}

TEST(GltfTargets, primitivesMustAgreeOnTargetCount) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 0}]},
                                     {"attributes": {"POSITION": 0}}]}])";
    std::string error;
    EXPECT_FALSE(loadDoc("target_count", doc, blob, &error));
    EXPECT_NE(error.find("mesh 0: MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT: primitive 1 has 0 morph "
                         "targets but primitive 0 has 1"),
              std::string::npos)
        << error;
}

TEST(GltfTargets, targetCountMustMatchVertexCount) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                      "targets": [{"POSITION": 1}]}]}])";
    std::string error;
    EXPECT_FALSE(loadDoc("target_vertices", doc, blob, &error));
    EXPECT_NE(
        error.find(
            "mesh 0 primitive 0 target 0 POSITION: "
            "MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT: accessor 1 has 2 elements, but "
            "POSITION has 3"),
        std::string::npos)
        << error;
}

TEST(GltfTargets, meshWeightsAndTargetNames) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes = R"([{"name": "face", "weights": [0.25, 0.75],
                      "extras": {"targetNames": ["smile", 3]},
                      "primitives": [{"attributes": {"POSITION": 0},
                                      "targets": [{"POSITION": 0}, {"POSITION": 0}]}]}])";
    std::string error;
    auto asset = loadDoc("weights", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    const AssetMesh& mesh = asset->meshes[0];
    EXPECT_EQ(mesh.name, "face");
    EXPECT_EQ(mesh.targetCount, 2u);
    EXPECT_EQ(mesh.weights, (std::vector<float>{0.25f, 0.75f}));
    EXPECT_EQ(mesh.targetNames, (std::vector<std::string>{"smile", ""}));
    EXPECT_EQ(mesh.primitives[0].mesh.targets[0].name, "smile");
    EXPECT_TRUE(hasWarning(*asset, "mesh 0: extras.targetNames[1] is not a string"))
        << allWarnings(*asset);

    // The spec requires one weight per target.
    doc.meshes = R"([{"weights": [0.25],
                      "primitives": [{"attributes": {"POSITION": 0},
                                      "targets": [{"POSITION": 0}, {"POSITION": 0}]}]}])";
    EXPECT_FALSE(loadDoc("weights", doc, blob, &error));
    EXPECT_NE(error.find("mesh 0: MESH_INVALID_WEIGHTS_COUNT: 1 weights but 2 morph targets"),
              std::string::npos)
        << error;
}

TEST(GltfTargets, limitsAreCheckedBeforeAllocation) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                      "targets": [{"POSITION": 0}, {"POSITION": 0}]}]}])";
    std::string error;
    EXPECT_FALSE(loadDoc("limits", doc, blob, &error, GltfLimits{.maxVertices = 2}));
    EXPECT_NE(error.find("mesh 0 primitive 0: 3 vertices, more than the limit of 2"),
              std::string::npos)
        << error;
    EXPECT_FALSE(loadDoc("limits", doc, blob, &error, GltfLimits{.maxTargets = 1}));
    EXPECT_NE(error.find("mesh 0: 2 morph targets, more than the limit of 1"), std::string::npos)
        << error;
    EXPECT_FALSE(loadDoc("limits", doc, blob, &error, GltfLimits{.maxVertexTargets = 5}));
    EXPECT_NE(error.find("3 vertices x 2 targets is more than the limit of 5"), std::string::npos)
        << error;
    EXPECT_FALSE(loadDoc("limits", doc, blob, &error, GltfLimits{.maxFileBytes = 100}));
    EXPECT_NE(error.find("over the limit of 100"), std::string::npos) << error;
}

// ---------------------------------------------------------------------------------------------
// Meshes.

TEST(GltfMeshRules, targetsAndWeights) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes =
        R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"COLOR_0": 0}]}]}])";
    expectRecoverable(doc, blob,
                      "mesh 0 primitive 0: MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR: target 0 "
                      "moves COLOR_0");
    doc.meshes =
        R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"NORMAL": 0}]}]}])";
    expectRecoverable(doc, blob,
                      "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR: target 0 moves NORMAL");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 0}]}],
                      "weights": [0.5, 0.5]}])";
    expectFatal(doc, blob, "mesh 0: MESH_INVALID_WEIGHTS_COUNT");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 0}]},
                                     {"attributes": {"POSITION": 0}}]}])";
    expectFatal(doc, blob, "mesh 0: MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT");
    doc.meshes = R"([{"primitives": [{"attributes": {"NORMAL": 0}}]}])";
    expectFatal(doc, blob, "mesh 0 primitive 0: MESH_PRIMITIVE_NO_POSITION");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 0}]}])";
    expectFatal(doc, blob, "MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT");
}

TEST(GltfMeshRules, attributeFormatAndCounts) {
    Blob blob = triangleBlob();
    blob.floats({0, 0, 1, 0, 0, 1});
    Doc doc = triangleDoc();
    doc.bufferViews = std::string("[") + kTriangleView +
                      R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 24}])";
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"},
                        {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC2"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}])";
    expectFatal(doc, blob, "NORMAL: MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT: accessor 1 has 2");
    doc.meshes =
        R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 1}]}]}])";
    expectFatal(doc, blob,
                "target 0 POSITION: MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 2}}]}])";
    expectFatal(doc, blob, "POSITION: MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "mode": 8}]}])";
    expectFatal(doc, blob, "mesh 0 primitive 0: VALUE_NOT_IN_LIST: mode 8");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 7}]}])";
    expectFatal(doc, blob, "UNRESOLVED_REFERENCE: primitive indices accessor out of bounds");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 7}}]}])";
    expectFatal(doc, blob, "POSITION: UNRESOLVED_REFERENCE: refers to accessor 7");
}

TEST(GltfMeshRules, indexOutOfBounds) {
    Blob blob = triangleBlob();
    blob.ints(kUnsignedShort, {0, 1, 3});
    blob.pad4();
    Doc doc = triangleDoc();
    doc.bufferViews =
        std::string("[") + kTriangleView + R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 6}])";
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
    expectFatal(doc, blob, "mesh 0 primitive 0: ACCESSOR_INDEX_OOB: index 2 is 3");
}

}  // namespace
}  // namespace morph::io
