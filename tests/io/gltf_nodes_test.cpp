// Tests of the glTF loader on small files built here (JSON with base64 data: URIs, external .bin
// files, hand-made GLBs), with expected values worked out by hand from the glTF 2.0 spec: nodes and
// scenes (io/gltf/nodes.cpp).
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
#include "io/gltf_schema.h"

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, makeGlb, loadDoc, ...

TEST(GltfNodes, trsMatrixMeshChildrenWeights) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes =
        R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 0}]}]}])";
    doc.nodes = R"([
        {"name": "root", "children": [1, 2], "translation": [1, 2, 3],
         "rotation": [0, 0.7071067811865476, 0, 0.7071067811865476], "scale": [2, 3, 4]},
        {"matrix": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]},
        {"mesh": 0, "weights": [0.5]}])";
    std::string error;
    const auto asset = loadDoc("nodes", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->nodes.size(), 3u);
    const AssetNode& root = asset->nodes[0];
    EXPECT_EQ(root.name, "root");
    EXPECT_FALSE(root.hasMatrix);
    EXPECT_EQ(root.translation, glm::dvec3(1, 2, 3));
    // glTF's x, y, z, w order.
    EXPECT_DOUBLE_EQ(root.rotation.x, 0.0);
    EXPECT_DOUBLE_EQ(root.rotation.y, 0.7071067811865476);
    EXPECT_DOUBLE_EQ(root.rotation.z, 0.0);
    EXPECT_DOUBLE_EQ(root.rotation.w, 0.7071067811865476);
    EXPECT_EQ(root.scale, glm::dvec3(2, 3, 4));
    EXPECT_EQ(root.children, (std::vector<int>{1, 2}));
    EXPECT_EQ(root.mesh, -1);

    // Column-major: numbers 13, 14, 15 are the translation column.
    const AssetNode& matrixNode = asset->nodes[1];
    EXPECT_TRUE(matrixNode.hasMatrix);
    EXPECT_DOUBLE_EQ(matrixNode.matrix[0][0], 1.0);
    EXPECT_DOUBLE_EQ(matrixNode.matrix[0][1], 2.0);
    EXPECT_DOUBLE_EQ(matrixNode.matrix[1][0], 5.0);
    EXPECT_DOUBLE_EQ(matrixNode.matrix[3][0], 13.0);
    EXPECT_DOUBLE_EQ(matrixNode.matrix[3][2], 15.0);
    EXPECT_DOUBLE_EQ(matrixNode.matrix[3][3], 16.0);
    // Defaults stay for the TRS of a matrix node.
    EXPECT_EQ(matrixNode.translation, glm::dvec3(0.0));
    EXPECT_DOUBLE_EQ(matrixNode.rotation.w, 1.0);

    EXPECT_EQ(asset->nodes[2].mesh, 0);
    EXPECT_EQ(asset->nodes[2].weights, std::vector<float>{0.5f});
    ASSERT_EQ(asset->scenes.size(), 1u);
    EXPECT_EQ(asset->scenes[0], std::vector<int>{0});
    EXPECT_EQ(asset->defaultScene, 0);
}

TEST(GltfNodes, invalidReferencesAreErrors) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    std::string error;

    doc.nodes = R"([{"mesh": 3}])";
    EXPECT_FALSE(loadDoc("node_refs", doc, blob, &error));
    EXPECT_NE(error.find("node 0: UNRESOLVED_REFERENCE: mesh 3 does not exist"), std::string::npos)
        << error;

    doc.nodes = R"([{"children": [5]}])";
    EXPECT_FALSE(loadDoc("node_refs", doc, blob, &error));
    EXPECT_NE(error.find("node 0: UNRESOLVED_REFERENCE: child 5 does not exist"), std::string::npos)
        << error;

    doc.nodes = R"([{"mesh": 0}])";
    doc.scenes = R"([{"nodes": [0, 1]}])";
    EXPECT_FALSE(loadDoc("node_refs", doc, blob, &error));
    EXPECT_NE(error.find("scene 0: UNRESOLVED_REFERENCE: node 1 does not exist"), std::string::npos)
        << error;

    doc.scenes = R"([{"nodes": [0]}])";
    doc.nodes = R"([{"matrix": [1, 0, 0, 1]}])";
    EXPECT_FALSE(loadDoc("node_refs", doc, blob, &error));
    EXPECT_NE(error.find("node 0: ARRAY_LENGTH_NOT_IN_LIST: matrix has 4 numbers; expected 16"),
              std::string::npos)
        << error;

    doc.nodes = R"([{"mesh": 0, "weights": [1, 2]}])";
    EXPECT_FALSE(loadDoc("node_refs", doc, blob, &error));
    EXPECT_NE(error.find("node 0: NODE_WEIGHTS_INVALID: 2 weights but mesh 0 has 0 morph targets"),
              std::string::npos)
        << error;
}

TEST(GltfNodes, cyclesAndSharedChildrenAreErrors) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    std::string error;

    doc.nodes = R"([{"children": [1]}, {"children": [0]}, {"mesh": 0}])";
    doc.scenes = R"([{"nodes": [2]}])";
    EXPECT_FALSE(loadDoc("cycle", doc, blob, &error));
    EXPECT_NE(error.find("nodes[0]: NODE_LOOP: node 0 is part of a cycle"), std::string::npos)
        << error;

    doc.nodes = R"([{"children": [0]}])";
    doc.scenes = R"([{"nodes": [0]}])";
    EXPECT_FALSE(loadDoc("cycle", doc, blob, &error));
    EXPECT_NE(error.find("nodes[0].children: NODE_LOOP: node 0 is its own child"),
              std::string::npos)
        << error;

    doc.nodes = R"([{"children": [2]}, {"children": [2]}, {"mesh": 0}])";
    doc.scenes = R"([{"nodes": [0, 1]}])";
    EXPECT_FALSE(loadDoc("cycle", doc, blob, &error));
    EXPECT_NE(error.find("NODE_PARENT_OVERRIDE: node 2 is a child of more than one parent"),
              std::string::npos)
        << error;
}

TEST(GltfNodes, noScenesMeansOneSceneOfRoots) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"children": [1]}, {"mesh": 0}, {"mesh": 0}])";
    // Render without "scenes" and "scene".
    std::string text = doc.render(blob);
    text = replaceAll(text, R"(, "scenes": [{"nodes": [0]}], "scene": 0)", "");
    ASSERT_EQ(text.find("scenes"), std::string::npos);
    const fs::path path = freshDir("no_scenes") / "model.gltf";
    writeText(path, text);
    std::string error;
    const auto asset = loadGltf(path, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->scenes.size(), 1u);
    EXPECT_EQ(asset->scenes[0], (std::vector<int>{0, 2}));
    EXPECT_EQ(asset->defaultScene, 0);
    EXPECT_TRUE(hasWarning(*asset, "no scenes")) << allWarnings(*asset);
}

// ---------------------------------------------------------------------------------------------
// Nodes and scenes: float32 range, TRS rules, the hierarchy.

TEST(GltfNodeRules, float32Overflow) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0, "translation": [3.5e38, 0, 0]}])";
    expectFatal(doc, blob,
                "nodes[0].translation[0]: VALUE_NOT_IN_RANGE: 3.5e+38 does not fit a float32");
    doc.nodes = R"([{"mesh": 0, "scale": [1, 1e39, 1]}])";
    expectFatal(doc, blob, "nodes[0].scale[1]: VALUE_NOT_IN_RANGE: 1e+39");
    doc.nodes = R"([{"mesh": 0, "rotation": [0, 0, -1e300, 1]}])";
    expectFatal(doc, blob, "nodes[0].rotation[2]: VALUE_NOT_IN_RANGE");
    doc.nodes = R"([{"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 4e38, 0, 0, 1]}])";
    expectFatal(doc, blob, "nodes[0].matrix[12]: VALUE_NOT_IN_RANGE");
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 0}]}],
                      "weights": [-3.5e38]}])";
    doc.nodes = R"([{"mesh": 0}])";
    expectFatal(doc, blob, "meshes[0].weights[0]: VALUE_NOT_IN_RANGE");
    doc.meshes =
        R"([{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 0}]}]}])";
    doc.nodes = R"([{"mesh": 0, "weights": [1e40]}])";
    expectFatal(doc, blob, "nodes[0].weights[0]: VALUE_NOT_IN_RANGE");
    // The largest float is fine.
    doc.nodes = R"([{"mesh": 0, "weights": [3.4028234e38]}])";
    std::string error;
    EXPECT_TRUE(loadDoc("max_float", doc, blob, &error)) << error;
}

TEST(GltfNodeRules, matrixAndTrs) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
                     "translation": [1, 2, 3]}])";
    expectFatal(doc, blob, "nodes[0]: NODE_MATRIX_TRS: has both a matrix and a translation");
    EXPECT_TRUE(findGltfSchemaProblem(R"({"nodes": [{"rotation": [0, 0, 0, 1], "matrix": []}]})"));
    EXPECT_FALSE(findGltfSchemaProblem(R"({"nodes": [{"matrix": []}, {"scale": [1, 1, 1]}]})"));
    doc.nodes = R"([{"mesh": 0, "matrix": [1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}])";
    expectRecoverable(doc, blob, "nodes[0].matrix: NODE_MATRIX_NON_TRS");
    doc.nodes = R"([{"mesh": 0, "matrix": [1, 0, 0]}])";
    expectFatal(doc, blob, "node 0: ARRAY_LENGTH_NOT_IN_LIST");
}

TEST(GltfNodeRules, rotationUnitLength) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0, "rotation": [0, 0, 0, 0]}])";
    expectFatal(doc, blob, "nodes[0].rotation: ROTATION_NON_UNIT: the quaternion has length 0");
    doc.nodes = R"([{"mesh": 0, "rotation": [0, 0, 0, 2]}])";
    expectRecoverable(doc, blob,
                      "nodes[0].rotation: ROTATION_NON_UNIT: the quaternion has length 2");
    std::string error;
    const auto asset = loadDoc("rotation", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_DOUBLE_EQ(asset->nodes[0].rotation.w, 1.0);
    // Rounding in a file written with 7 digits is not an error.
    doc.nodes = R"([{"mesh": 0, "rotation": [0, 0.7071068, 0, 0.7071068]}])";
    const auto rounded = loadDoc("rotation", doc, blob, &error);
    ASSERT_TRUE(rounded) << error;
    EXPECT_TRUE(rounded->warnings.empty()) << allWarnings(*rounded);
}

TEST(GltfNodeRules, hierarchy) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"children": [1]}, {"children": [0]}, {"mesh": 0}])";
    doc.scenes = R"([{"nodes": [2]}])";
    expectFatal(doc, blob, "nodes[0]: NODE_LOOP");
    doc.nodes = R"([{"children": [2]}, {"children": [2]}, {"mesh": 0}])";
    doc.scenes = R"([{"nodes": [0, 1]}])";
    expectFatal(doc, blob, "nodes[1].children: NODE_PARENT_OVERRIDE: node 2");
    doc.nodes = R"([{"children": [1]}, {"mesh": 0}])";
    doc.scenes = R"([{"nodes": [0, 1]}])";
    expectFatal(doc, blob, "scenes[0].nodes[1]: SCENE_NON_ROOT_NODE: node 1 has a parent");
    doc.nodes = R"([{"mesh": 0}])";
    doc.scenes = R"([{"nodes": [0, 0]}])";
    expectFatal(doc, blob, "scenes[0].nodes[1]: DUPLICATE_ELEMENTS");
    doc.scenes = R"([{"nodes": [0]}])";
    doc.more = R"(, "scene": 4)";
    doc.more = "";
    doc.nodes = R"([{"mesh": 2}])";
    expectFatal(doc, blob, "node 0: UNRESOLVED_REFERENCE: mesh 2");
    doc.nodes = R"([{"mesh": 0, "weights": [1]}])";
    expectFatal(doc, blob, "node 0: NODE_WEIGHTS_INVALID");
}

}  // namespace
}  // namespace morph::io
