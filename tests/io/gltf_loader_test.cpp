// Tests of the glTF loader on small files built here (JSON with base64 data: URIs, external .bin
// files, hand-made GLBs), with expected values worked out by hand from the glTF 2.0 spec, and on
// the Khronos sample assets in shared/assets/gltf when they are present.
#include "io/gltf_loader.h"

#include "io/gltf_builder.h"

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

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, makeGlb, loadDoc, ...

// ---------------------------------------------------------------------------------------------
// Accessor decoding.

struct ComponentCase {
    int componentType;
    bool normalized;
    std::vector<double> raw;      // nine components: three VEC3 positions
    std::vector<float> expected;  // worked out by hand from the spec's formulas
};

TEST(GltfAccessor, DecodesEveryComponentTypeNormalizedAndNot) {
    const std::vector<ComponentCase> cases = {
        // Signed normalized: max(c / 127, -1), so -128 and -127 both give -1.
        {kByte,
         true,
         {127, -127, -128, 64, 0, -64, 1, -1, 0},
         {1.0f, -1.0f, -1.0f, 64.0f / 127.0f, 0.0f, -64.0f / 127.0f, 1.0f / 127.0f, -1.0f / 127.0f,
          0.0f}},
        // Unsigned normalized: c / 255.
        {kUnsignedByte,
         true,
         {255, 0, 51, 102, 204, 1, 0, 0, 0},
         {1.0f, 0.0f, 0.2f, 0.4f, 0.8f, 1.0f / 255.0f, 0, 0, 0}},
        {kShort,
         true,
         {32767, -32767, -32768, 16384, -16384, 0, 1, 0, 0},
         {1.0f, -1.0f, -1.0f, 16384.0f / 32767.0f, -16384.0f / 32767.0f, 0, 1.0f / 32767.0f, 0, 0}},
        {kUnsignedShort,
         true,
         {65535, 0, 13107, 26214, 52428, 1, 0, 0, 0},
         {1.0f, 0.0f, 0.2f, 0.4f, 0.8f, 1.0f / 65535.0f, 0, 0, 0}},
        // Unnormalized integers are their value (KHR_mesh_quantization).
        {kByte, false, {-128, 127, -1, 0, 5, -5, 1, 2, 3}, {-128, 127, -1, 0, 5, -5, 1, 2, 3}},
        {kUnsignedByte, false, {255, 0, 7, 8, 9, 10, 1, 2, 3}, {255, 0, 7, 8, 9, 10, 1, 2, 3}},
        {kShort,
         false,
         {-32768, 32767, -2, 300, -300, 0, 1, 2, 3},
         {-32768, 32767, -2, 300, -300, 0, 1, 2, 3}},
        {kUnsignedShort,
         false,
         {65535, 0, 9, 1000, 2000, 3000, 1, 2, 3},
         {65535, 0, 9, 1000, 2000, 3000, 1, 2, 3}},
        {kUnsignedInt,
         false,
         {100000, 16777216, 3, 4, 5, 6, 7, 8, 9},
         {100000, 16777216, 3, 4, 5, 6, 7, 8, 9}},
        {kFloat,
         false,
         {1.5, -2.25, 0.001, 4, 5, 6, 7, 8, 9},
         {1.5f, -2.25f, 0.001f, 4, 5, 6, 7, 8, 9}},
    };
    for (const ComponentCase& c : cases) {
        SCOPED_TRACE("componentType " + std::to_string(c.componentType) +
                     (c.normalized ? " normalized" : ""));
        Blob blob;
        for (double v : c.raw) {
            blob.put(c.componentType, v);
        }
        Doc doc;
        doc.bufferViews = R"([{"buffer": 0, "byteLength": )" + std::to_string(blob.size()) + "}]";
        doc.accessors = R"([{"bufferView": 0, "componentType": )" +
                        std::to_string(c.componentType) + R"(, "count": 3, "type": "VEC3")" +
                        (c.normalized ? R"(, "normalized": true)" : "") + "}]";
        doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}}]}])";
        std::string error;
        const auto asset = loadDoc("components", doc, blob, &error);
        ASSERT_TRUE(asset) << error;
        const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
        ASSERT_EQ(mesh.vertexCount(), 3u);
        for (size_t i = 0; i < 9; ++i) {
            EXPECT_FLOAT_EQ(mesh.neutral[i / 3].position[static_cast<int>(i % 3)], c.expected[i])
                << "component " << i;
        }
    }
}

TEST(GltfAccessor, RejectsNormalizedFloatAndUnsignedInt) {
    for (int type : {kFloat, kUnsignedInt}) {
        Blob blob = triangleBlob();
        Doc doc = triangleDoc();
        doc.accessors = R"([{"bufferView": 0, "componentType": )" + std::to_string(type) +
                        R"(, "normalized": true, "count": 3, "type": "VEC3"}])";
        std::string error;
        EXPECT_FALSE(loadDoc("normalized_float", doc, blob, &error));
        EXPECT_NE(error.find("accessor 0: "), std::string::npos) << error;
        EXPECT_NE(error.find("cannot be normalized"), std::string::npos) << error;
    }
}

TEST(GltfAccessor, HonoursByteStrideOfInterleavedViews) {
    // Position and normal interleaved, 24 bytes per vertex; the normal accessor starts at 12.
    Blob blob;
    blob.floats({0, 0, 0, 0, 0, 1, 2, 0, 0, 0, 1, 0, 0, 3, 0, 1, 0, 0});
    Doc doc;
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 72, "byteStride": 24}])";
    doc.accessors = R"([
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 3, "type": "VEC3"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}])";
    std::string error;
    const auto asset = loadDoc("stride", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
    EXPECT_FALSE(primitive.flatNormals);
    expectVec3(primitive.mesh.neutral[0].position, 0, 0, 0);
    expectVec3(primitive.mesh.neutral[1].position, 2, 0, 0);
    expectVec3(primitive.mesh.neutral[2].position, 0, 3, 0);
    expectVec3(primitive.mesh.neutral[0].normal, 0, 0, 1);
    expectVec3(primitive.mesh.neutral[1].normal, 0, 1, 0);
    expectVec3(primitive.mesh.neutral[2].normal, 1, 0, 0);
}

TEST(GltfAccessor, HonoursByteStrideWithPaddedShorts) {
    // UNSIGNED_SHORT VEC3 positions padded to 8 bytes, as gltfpack writes them; the padding
    // holds 0xffff, which must not leak into the values.
    Blob blob;
    blob.ints(kUnsignedShort, {1, 2, 3, 65535, 4, 5, 6, 65535, 7, 8, 9, 65535});
    Doc doc;
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 24, "byteStride": 8}])";
    doc.accessors = R"([{"bufferView": 0, "componentType": 5123, "count": 3, "type": "VEC3"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}}]}])";
    std::string error;
    const auto asset = loadDoc("stride_short", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    expectVec3(mesh.neutral[0].position, 1, 2, 3);
    expectVec3(mesh.neutral[1].position, 4, 5, 6);
    expectVec3(mesh.neutral[2].position, 7, 8, 9);
}

TEST(GltfAccessor, RejectsBadByteStride) {
    // Float VEC3 elements are 12 bytes: a stride of 8 would overlap them.
    Blob blob;
    blob.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0});
    Doc doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 48, "byteStride": 8}])";
    std::string error;
    EXPECT_FALSE(loadDoc("bad_stride", doc, blob, &error));
    EXPECT_NE(error.find("accessor 0: ACCESSOR_SMALL_BYTESTRIDE: bufferView 0 has byteStride 8, "
                         "but VEC3 of FLOAT needs a "
                         "stride of at least 12 that is a multiple of 4"),
              std::string::npos)
        << error;

    // UNSIGNED_SHORT VEC3 elements are 6 bytes; 4 is too small.
    doc.accessors = R"([{"bufferView": 0, "componentType": 5123, "count": 3, "type": "VEC3"}])";
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 48, "byteStride": 4}])";
    EXPECT_FALSE(loadDoc("bad_stride", doc, blob, &error));
    EXPECT_NE(error.find("accessor 0: ACCESSOR_SMALL_BYTESTRIDE: bufferView 0 has byteStride 4"),
              std::string::npos)
        << error;

    // Strides that are not a multiple of 4 (and so of no component size) are already refused by
    // tinygltf's view parsing (§3.6.2.4 requires multiples of 4 for vertex data); the error still
    // names the file and the stride.
    doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 48, "byteStride": 14}])";
    EXPECT_FALSE(loadDoc("bad_stride", doc, blob, &error));
    EXPECT_NE(error.find("model.gltf: "), std::string::npos) << error;
    EXPECT_NE(error.find("byteStride"), std::string::npos) << error;
}

TEST(GltfAccessor, OutOfBoundsNamesTheAccessor) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    // 3 float VEC3 need 36 bytes; the view has 24.
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 24}])";
    std::string error;
    const fs::path path = testRoot() / "oob" / "model.gltf";
    EXPECT_FALSE(loadDoc("oob", doc, blob, &error));
    EXPECT_EQ(
        error,
        path.string() +
            ": accessor 0: ACCESSOR_TOO_LONG: bufferView 0 is 24 bytes but the accessor needs 36");

    // The accessor's byteOffset counts too: 4 + 2 * 12 = 28 > 24.
    doc.accessors = R"([{"bufferView": 0, "byteOffset": 4, "componentType": 5126, "count": 2,
                         "type": "VEC3"}])";
    EXPECT_FALSE(loadDoc("oob", doc, blob, &error));
    EXPECT_NE(
        error.find(
            "accessor 0: ACCESSOR_TOO_LONG: bufferView 0 is 24 bytes but the accessor needs 28"),
        std::string::npos)
        << error;

    // A view that does not fit in its buffer.
    doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteOffset": 12, "byteLength": 36}])";
    EXPECT_FALSE(loadDoc("oob", doc, blob, &error));
    EXPECT_NE(
        error.find(
            "bufferView 0: BUFFER_VIEW_TOO_LONG: bytes 12 + 36 do not fit in buffer 0 (36 bytes)"),
        std::string::npos)
        << error;

    // A count so large that (count - 1) * 4 + 4 wraps a 64-bit integer (index accessors have no
    // vertex limit, so only the overflow check stands in the way).
    doc = triangleDoc();
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 0, "componentType": 5125, "count": 9223372036854775807,
                          "type": "SCALAR"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
    EXPECT_FALSE(loadDoc("oob", doc, blob, &error));
    EXPECT_NE(error.find("accessor 1: ACCESSOR_TOO_LONG: bufferView 0 is 36 bytes but the accessor "
                         "needs more than 2^64"),
              std::string::npos)
        << error;
}

TEST(GltfAccessor, SparseWithBufferView) {
    Blob blob = triangleBlob();                               // view 0: base positions
    const size_t indices = blob.ints(kUnsignedByte, {0, 2});  // view 1
    blob.pad4();
    const size_t values = blob.floats({5, 6, 7, 8, 9, 10});  // view 2
    Doc doc = triangleDoc();
    doc.bufferViews = std::string("[") + kTriangleView + R"(, {"buffer": 0, "byteOffset": )" +
                      std::to_string(indices) +
                      R"(, "byteLength": 2}, {"buffer": 0, "byteOffset": )" +
                      std::to_string(values) + R"(, "byteLength": 24}])";
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
        "sparse": {"count": 2, "indices": {"bufferView": 1, "componentType": 5121},
                   "values": {"bufferView": 2}}}])";
    std::string error;
    const auto asset = loadDoc("sparse_view", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    expectVec3(mesh.neutral[0].position, 5, 6, 7);
    expectVec3(mesh.neutral[1].position, 1, 0, 0);
    expectVec3(mesh.neutral[2].position, 8, 9, 10);
}

// A triangle whose one target's POSITION accessor has no bufferView: zeros plus sparse values
// (the usual way exporters store a target that moves few vertices).
struct SparseTargetFile {
    Blob blob;
    Doc doc;
};

SparseTargetFile sparseTarget(int indexType, std::initializer_list<double> sparseIndices) {
    SparseTargetFile f;
    f.blob = triangleBlob();
    const size_t indices = f.blob.ints(indexType, sparseIndices);
    const size_t indexBytes = f.blob.size() - indices;
    f.blob.pad4();
    const size_t values = f.blob.size();
    for (size_t i = 0; i < sparseIndices.size(); ++i) {
        f.blob.floats({0.5f + static_cast<float>(i), 0.25f, -1.0f});
    }
    f.doc = triangleDoc();
    f.doc.bufferViews = std::string("[") + kTriangleView + R"(, {"buffer": 0, "byteOffset": )" +
                        std::to_string(indices) + R"(, "byteLength": )" +
                        std::to_string(indexBytes) + R"(}, {"buffer": 0, "byteOffset": )" +
                        std::to_string(values) + R"(, "byteLength": )" +
                        std::to_string(12 * sparseIndices.size()) + "}]";
    f.doc.accessors = std::string("[") + kTriangleAccessor +
                      R"(, {"componentType": 5126, "count": 3, "type": "VEC3",
        "sparse": {"count": )" +
                      std::to_string(sparseIndices.size()) +
                      R"(, "indices": {"bufferView": 1, "componentType": )" +
                      std::to_string(indexType) + R"(}, "values": {"bufferView": 2}}}])";
    f.doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                        "targets": [{"POSITION": 1}]}]}])";
    return f;
}

TEST(GltfAccessor, SparseWithoutBufferViewStartsFromZeros) {
    for (int indexType : {kUnsignedByte, kUnsignedShort, kUnsignedInt}) {
        SCOPED_TRACE(indexType);
        SparseTargetFile f = sparseTarget(indexType, {1});
        std::string error;
        const auto asset = loadDoc("sparse_zero", f.doc, f.blob, &error);
        ASSERT_TRUE(asset) << error;
        const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
        ASSERT_EQ(primitive.mesh.targetCount(), 1u);
        const auto& deltas = primitive.mesh.targets[0].deltas;
        expectVec3(deltas[0].position, 0, 0, 0);
        expectVec3(deltas[1].position, 0.5f, 0.25f, -1.0f);
        expectVec3(deltas[2].position, 0, 0, 0);
        EXPECT_EQ(primitive.movedAttributes[0], std::vector<std::string>{"POSITION"});
    }
}

TEST(GltfAccessor, NoBufferViewAndNoSparseIsZeros) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"componentType": 5126, "count": 3, "type": "VEC3"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                      "targets": [{"POSITION": 1}]}]}])";
    std::string error;
    const auto asset = loadDoc("zeros", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    for (const VertexDelta& delta : asset->meshes[0].primitives[0].mesh.targets[0].deltas) {
        expectVec3(delta.position, 0, 0, 0);
    }
}

TEST(GltfAccessor, SparseIndicesMustIncreaseAndStayInRange) {
    std::string error;
    SparseTargetFile f = sparseTarget(kUnsignedShort, {2, 1});
    EXPECT_FALSE(loadDoc("sparse_order", f.doc, f.blob, &error));
    EXPECT_NE(error.find("accessor 1: ACCESSOR_SPARSE_INDICES_NON_INCREASING: sparse indices must "
                         "strictly increase, but index 1 is 1 "
                         "after 2"),
              std::string::npos)
        << error;

    f = sparseTarget(kUnsignedShort, {1, 1});
    EXPECT_FALSE(loadDoc("sparse_order", f.doc, f.blob, &error));
    EXPECT_NE(error.find("strictly increase"), std::string::npos) << error;

    f = sparseTarget(kUnsignedByte, {0, 3});
    EXPECT_FALSE(loadDoc("sparse_order", f.doc, f.blob, &error));
    EXPECT_NE(error.find("accessor 1: ACCESSOR_SPARSE_INDEX_OOB: sparse index 1 is 3, but the "
                         "accessor has 3 elements"),
              std::string::npos)
        << error;

    // Sparse indices must be unsigned integer types.
    f = sparseTarget(kFloat, {1});
    EXPECT_FALSE(loadDoc("sparse_order", f.doc, f.blob, &error));
    EXPECT_NE(error.find("sparse indices must be UNSIGNED_BYTE"), std::string::npos) << error;
}

// ---------------------------------------------------------------------------------------------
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

TEST(GltfPrimitive, TrianglesKeepIndexOrder) {
    std::string error;
    const auto asset = loadTopology("triangles", 4, {0, 1, 2, 2, 1, 3}, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3}));
    EXPECT_EQ(mesh.faceSizes, (std::vector<uint32_t>{3, 3}));
    EXPECT_EQ(mesh.faceIndices, mesh.triangleIndices);
}

TEST(GltfPrimitive, IncompleteTriangleIsDroppedWithAWarning) {
    std::string error;
    const auto asset = loadTopology("incomplete", 4, {0, 1, 2, 3}, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.triangleIndices,
              (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_TRUE(hasWarning(*asset, "mesh 0 primitive 0: 4 indices is not a multiple of 3"))
        << allWarnings(*asset);
}

TEST(GltfPrimitive, TriangleStripAlternatesWinding) {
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

TEST(GltfPrimitive, TriangleFanAroundFirstVertex) {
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

TEST(GltfPrimitive, PointsAndLinesAreSkippedWithAWarning) {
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

TEST(GltfPrimitive, MissingNormalsAreGeneratedFlat) {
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

TEST(GltfPrimitive, IndexOutOfRangeIsAnError) {
    std::string error;
    EXPECT_FALSE(loadTopology("bad_index", 4, {0, 1, 6}, &error));
    EXPECT_NE(error.find("mesh 0 primitive 0: ACCESSOR_INDEX_OOB: index 2 is 6, but the primitive "
                         "has 6 vertices"),
              std::string::npos)
        << error;
}

TEST(GltfPrimitive, PositionIsRequired) {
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

TEST(GltfTargets, ExtraAttributesAndMovedLists) {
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
        for (const ExtraAttribute& extra : primitive.extras) {
            if (extra.semantic == semantic) {
                return &extra;
            }
        }
        return nullptr;
    };
    ASSERT_EQ(primitive.extras.size(), 3u);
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

TEST(GltfTargets, NormalDeltaWithoutNormalsIsIgnored) {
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

TEST(GltfTargets, PrimitivesMustAgreeOnTargetCount) {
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

TEST(GltfTargets, TargetCountMustMatchVertexCount) {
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

TEST(GltfTargets, MeshWeightsAndTargetNames) {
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

TEST(GltfTargets, LimitsAreCheckedBeforeAllocation) {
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
// Nodes and scenes.

TEST(GltfNodes, TrsMatrixMeshChildrenWeights) {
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

TEST(GltfNodes, InvalidReferencesAreErrors) {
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

TEST(GltfNodes, CyclesAndSharedChildrenAreErrors) {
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

TEST(GltfNodes, NoScenesMeansOneSceneOfRoots) {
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
// Animations.

// Two nodes (0 with a two-target mesh), and one animation whose samplers and channels are given.
struct AnimationFile {
    Blob blob;
    Doc doc;
    std::string views;      // extra buffer views, each with a leading comma
    std::string accessors;  // extra accessors (index 1 onwards), each with a leading comma
    std::string more;       // further top-level members, each with a leading comma
    int nextView = 1;

    AnimationFile() {
        blob = triangleBlob();
        doc = triangleDoc();
        doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                          "targets": [{"POSITION": 0}, {"POSITION": 0}]}]}])";
        doc.nodes = R"([{"mesh": 0}, {}])";
        doc.scenes = R"([{"nodes": [0, 1]}])";
    }

    // Adds an accessor of `type` over the given components; returns its index.
    int add(int componentType, const char* type, const std::vector<double>& values,
            bool normalized = false) {
        blob.pad4();
        const size_t offset = blob.size();
        for (double v : values) {
            blob.put(componentType, v);
        }
        const size_t length = blob.size() - offset;
        views += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                 R"(, "byteLength": )" + std::to_string(length) + "}";
        const size_t components = std::string(type) == "SCALAR" ? 1
                                  : std::string(type) == "VEC4" ? 4
                                                                : 3;
        accessors += R"(, {"bufferView": )" + std::to_string(nextView) + R"(, "componentType": )" +
                     std::to_string(componentType) + R"(, "count": )" +
                     std::to_string(values.size() / components) + R"(, "type": ")" + type + "\"" +
                     (normalized ? R"(, "normalized": true)" : "") + "}";
        return nextView++;  // accessor k uses view k
    }

    std::optional<Asset> load(const std::string& samplers, const std::string& channels,
                              std::string* error) {
        doc.bufferViews = std::string("[") + kTriangleView + views + "]";
        doc.accessors = std::string("[") + kTriangleAccessor + accessors + "]";
        doc.more = R"(, "animations": [{"name": "wave", "samplers": )" + samplers +
                   R"(, "channels": )" + channels + "}]" + more;
        return loadDoc("animation", doc, blob, error);
    }
};

TEST(GltfAnimation, DecodesSamplersAndChannels) {
    AnimationFile f;
    const int times = f.add(kFloat, "SCALAR", {0, 1, 2});
    const int translations = f.add(kFloat, "VEC3", {1, 2, 3, 4, 5, 6, 7, 8, 9});
    // Rotations as normalized shorts: c / 32767.
    const int rotations =
        f.add(kShort, "VEC4", {0, 0, 0, 32767, 0, 32767, 0, 0, -32768, 0, 0, 0}, true);
    const int twoTimes = f.add(kFloat, "SCALAR", {0, 0.5});
    // CUBICSPLINE weights for 2 targets: 2 keys x (in, value, out) x 2 = 12 normalized bytes.
    const int weights =
        f.add(kUnsignedByte, "SCALAR", {0, 0, 255, 51, 0, 0, 0, 0, 102, 255, 0, 0}, true);
    const std::string samplers =
        "[{\"input\": " + std::to_string(times) + ", \"output\": " + std::to_string(translations) +
        "}, {\"input\": " + std::to_string(times) + ", \"output\": " + std::to_string(rotations) +
        ", \"interpolation\": \"STEP\"}, {\"input\": " + std::to_string(twoTimes) +
        ", \"output\": " + std::to_string(weights) + ", \"interpolation\": \"CUBICSPLINE\"}]";
    const std::string channels = R"([
        {"sampler": 0, "target": {"node": 1, "path": "translation"}},
        {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
        {"sampler": 2, "target": {"node": 0, "path": "weights"}},
        {"sampler": 0, "target": {"node": 1, "path": "pointer"}}])";
    // KHR_animation_pointer used, not required: its channels are skipped.
    f.more = R"(, "extensionsUsed": ["KHR_animation_pointer"])";
    std::string error;
    const auto asset = f.load(samplers, channels, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->animations.size(), 1u);
    const AssetAnimation& animation = asset->animations[0];
    EXPECT_EQ(animation.name, "wave");
    ASSERT_EQ(animation.samplers.size(), 3u);

    const AnimationSampler& t = animation.samplers[0];
    EXPECT_EQ(t.interpolation, Interpolation::Linear);
    EXPECT_EQ(t.components, 3u);
    EXPECT_EQ(t.input, (std::vector<float>{0, 1, 2}));
    EXPECT_EQ(t.output, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));

    const AnimationSampler& r = animation.samplers[1];
    EXPECT_EQ(r.interpolation, Interpolation::Step);
    EXPECT_EQ(r.components, 4u);
    EXPECT_EQ(r.output, (std::vector<float>{0, 0, 0, 1, 0, 1, 0, 0, -1, 0, 0, 0}));

    const AnimationSampler& w = animation.samplers[2];
    EXPECT_EQ(w.interpolation, Interpolation::CubicSpline);
    EXPECT_EQ(w.components, 2u);
    ASSERT_EQ(w.output.size(), 12u);
    EXPECT_FLOAT_EQ(w.output[2], 1.0f);
    EXPECT_FLOAT_EQ(w.output[3], 0.2f);
    EXPECT_FLOAT_EQ(w.output[8], 0.4f);

    ASSERT_EQ(animation.channels.size(), 3u);
    EXPECT_EQ(animation.channels[0].path, AnimationPath::Translation);
    EXPECT_EQ(animation.channels[0].node, 1);
    EXPECT_EQ(animation.channels[1].path, AnimationPath::Rotation);
    EXPECT_EQ(animation.channels[1].sampler, 1);
    EXPECT_EQ(animation.channels[2].path, AnimationPath::Weights);
    EXPECT_EQ(animation.channels[2].node, 0);
    EXPECT_TRUE(hasWarning(*asset,
                           "animation 0 channel 3: path 'pointer' (KHR_animation_pointer) is not "
                           "supported; skipped"))
        << allWarnings(*asset);
}

TEST(GltfAnimation, SamplerValidation) {
    struct Case {
        const char* name;
        int inputType;
        std::vector<double> input;
        int outputType;
        const char* outputAccessorType;
        std::vector<double> output;
        bool normalized;
        const char* interpolation;
        const char* path;
        const char* expected;
    };
    const std::vector<Case> cases = {
        {"not increasing",
         kFloat,
         {0, 1, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1, 2, 2, 2},
         false,
         "LINEAR",
         "translation",
         "animation 0 sampler 0: ACCESSOR_ANIMATION_INPUT_NON_INCREASING: input times must "
         "strictly increase, but key 2"},
        {"decreasing",
         kFloat,
         {1, 0},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "LINEAR",
         "translation",
         "input times must strictly increase, but key 1"},
        {"count",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1, 2, 2, 2},
         false,
         "LINEAR",
         "translation",
         "animation 0 sampler 0: ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT: output accessor "
         "2 has 3 elements, but 2 keys need 2"},
        {"cubic count",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "CUBICSPLINE",
         "scale",
         "has 2 elements, but 2 keys need 6"},
        {"weights count",
         kFloat,
         {0, 1},
         kFloat,
         "SCALAR",
         {0, 1},
         false,
         "LINEAR",
         "weights",
         "output accessor 2 has 2 elements, but 2 keys need 4"},
        {"integer input",
         kUnsignedByte,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "LINEAR",
         "translation",
         "input accessor 1 is SCALAR of UNSIGNED_BYTE; expected SCALAR FLOAT"},
        {"integer translation",
         kFloat,
         {0, 1},
         kUnsignedByte,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         true,
         "LINEAR",
         "translation",
         "output accessor 2 is VEC3 of UNSIGNED_BYTE (normalized)"},
        {"unnormalized rotation",
         kFloat,
         {0, 1},
         kShort,
         "VEC4",
         {0, 0, 0, 1, 0, 0, 0, 1},
         false,
         "LINEAR",
         "rotation",
         "or a normalized integer type"},
        {"rotation type",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "LINEAR",
         "rotation",
         "is VEC3 of FLOAT; expected VEC4"},
        {"interpolation",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "BEZIER",
         "translation",
         "interpolation 'BEZIER' is not LINEAR, STEP or CUBICSPLINE"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        AnimationFile f;
        const int input = f.add(c.inputType, "SCALAR", c.input);
        const int output = f.add(c.outputType, c.outputAccessorType, c.output, c.normalized);
        const std::string samplers = "[{\"input\": " + std::to_string(input) +
                                     ", \"output\": " + std::to_string(output) +
                                     ", \"interpolation\": \"" + c.interpolation + "\"}]";
        const std::string channels = std::string(R"([{"sampler": 0, "target": {"node": )") +
                                     (std::string(c.path) == "weights" ? "0" : "1") +
                                     R"(, "path": ")" + c.path + "\"}}]";
        std::string error;
        EXPECT_FALSE(f.load(samplers, channels, &error));
        EXPECT_NE(error.find(c.expected), std::string::npos) << error;
    }
}

TEST(GltfAnimation, ChannelReferencesAreChecked) {
    AnimationFile f;
    const int input = f.add(kFloat, "SCALAR", {0, 1});
    const int output = f.add(kFloat, "VEC3", {0, 0, 0, 1, 1, 1});
    const std::string samplers =
        "[{\"input\": " + std::to_string(input) + ", \"output\": " + std::to_string(output) + "}]";
    std::string error;
    EXPECT_FALSE(
        f.load(samplers, R"([{"sampler": 0, "target": {"node": 9, "path": "scale"}}])", &error));
    EXPECT_NE(error.find("animation 0 channel 0: UNRESOLVED_REFERENCE: node 9 does not exist"),
              std::string::npos)
        << error;
    EXPECT_FALSE(
        f.load(samplers, R"([{"sampler": 4, "target": {"node": 1, "path": "scale"}}])", &error));
    EXPECT_NE(error.find("animation 0 channel 0: UNRESOLVED_REFERENCE: sampler 4 does not exist"),
              std::string::npos)
        << error;
}

// ---------------------------------------------------------------------------------------------
// Extensions and other features.

TEST(GltfExtensions, RequiredExtensions) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    std::string error;
    for (const char* name :
         {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_texture_basisu"}) {
        doc.more = std::string(R"(, "extensionsUsed": [")") + name +
                   R"("], "extensionsRequired": [")" + name + "\"]";
        const fs::path path = testRoot() / "ext" / "model.gltf";
        EXPECT_FALSE(loadDoc("ext", doc, blob, &error));
        EXPECT_EQ(error,
                  path.string() + ": requires extension " + name + ", which vkmorph cannot decode");
    }

    doc.more = R"(, "extensionsUsed": ["KHR_mesh_quantization", "KHR_materials_emissive_strength",
                   "KHR_texture_transform", "KHR_lights_punctual"],
                  "extensionsRequired": ["KHR_mesh_quantization",
                   "KHR_materials_emissive_strength", "KHR_texture_transform"])";
    auto asset = loadDoc("ext", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(asset->extensionsUsed.size(), 4u);
    EXPECT_EQ(asset->extensionsRequired,
              (std::vector<std::string>{"KHR_mesh_quantization", "KHR_materials_emissive_strength",
                                        "KHR_texture_transform"}));
    EXPECT_EQ(asset->warnings.size(), 2u) << allWarnings(*asset);
    EXPECT_TRUE(hasWarning(*asset, "KHR_materials_emissive_strength"));
    EXPECT_TRUE(hasWarning(*asset, "KHR_texture_transform"));

    // Draco used but not required: the file carries uncompressed data too.
    doc.more = R"(, "extensionsUsed": ["KHR_draco_mesh_compression"])";
    asset = loadDoc("ext", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "KHR_draco_mesh_compression")) << allWarnings(*asset);
}

TEST(GltfExtensions, SkinsAndCamerasAreWarnings) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0, "skin": 0, "camera": 0}])";
    doc.more = R"(, "skins": [{"joints": [0]}],
                   "cameras": [{"type": "perspective", "perspective": {"yfov": 1, "znear": 0.1}}])";
    std::string error;
    const auto asset = loadDoc("skins", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "skins are not applied")) << allWarnings(*asset);
    EXPECT_TRUE(hasWarning(*asset, "cameras are ignored")) << allWarnings(*asset);
}

// ---------------------------------------------------------------------------------------------
// Files, GLB and external resources.

TEST(GltfFiles, LoadsGlb) {
    Blob blob;
    blob.floats({0, 0, 0, 2, 0, 0, 0, 2, 0});
    blob.ints(kUnsignedShort, {0, 1, 2});
    Doc doc = triangleDoc();
    doc.glb = true;
    doc.bufferViews =
        std::string("[") + kTriangleView + R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 6}])";
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
    const std::vector<uint8_t> glb = makeGlb(doc.render(blob), blob.bytes());
    const fs::path dir = freshDir("glb");
    std::string error;
    // The magic decides, not the extension.
    for (const char* name : {"model.glb", "misnamed.gltf"}) {
        writeBytes(dir / name, glb);
        const auto asset = loadGltf(dir / name, &error);
        ASSERT_TRUE(asset) << error;
        const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
        expectVec3(mesh.neutral[1].position, 2, 0, 0);
        expectVec3(mesh.neutral[2].position, 0, 2, 0);
        EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{0, 1, 2}));
    }

    // A truncated GLB (its header's length says more than the file has).
    std::vector<uint8_t> truncated(glb.begin(), glb.end() - 8);
    writeBytes(dir / "truncated.glb", truncated);
    EXPECT_FALSE(loadGltf(dir / "truncated.glb", &error));
    EXPECT_EQ(error.rfind((dir / "truncated.glb").string() + ": ", 0), 0u) << error;

    // Version 1 is glTF 1.0's binary container, not GLB 2.
    std::vector<uint8_t> version1 = glb;
    version1[4] = 1;
    writeBytes(dir / "v1.glb", version1);
    EXPECT_FALSE(loadGltf(dir / "v1.glb", &error));
    EXPECT_EQ(error, (dir / "v1.glb").string() +
                         ": GLB header: GLB_INVALID_VERSION: container version 1 is not 2");
}

TEST(GltfFiles, ErrorsAreOneLineAndNameTheFile) {
    const fs::path dir = freshDir("errors");
    std::string error;
    EXPECT_FALSE(loadGltf(dir / "missing.gltf", &error));
    EXPECT_EQ(error.rfind((dir / "missing.gltf").string() + ": ", 0), 0u) << error;

    writeText(dir / "bad.gltf", "{\"asset\": {\"version\": \"2.0\"},\n\"nodes\": [ oops ]\n}");
    EXPECT_FALSE(loadGltf(dir / "bad.gltf", &error));
    EXPECT_EQ(error.rfind((dir / "bad.gltf").string() + ": ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;

    writeText(dir / "empty.gltf", "");
    EXPECT_FALSE(loadGltf(dir / "empty.gltf", &error));
    EXPECT_NE(error.find("is empty"), std::string::npos) << error;
}

TEST(GltfFiles, ExternalBufferNextToTheFile) {
    Blob blob = triangleBlob();
    const fs::path dir = freshDir("external");
    fs::create_directories(dir / "sub dir");
    writeBytes(dir / "sub dir" / "geometry.bin", blob.bytes());
    Doc doc = triangleDoc();
    doc.uri = "sub%20dir/geometry.bin";  // percent-encoded, as URIs are (RFC 3986)
    writeText(dir / "model.gltf", doc.render(blob));
    std::string error;
    const auto asset = loadGltf(dir / "model.gltf", &error);
    ASSERT_TRUE(asset) << error;
    expectVec3(asset->meshes[0].primitives[0].mesh.neutral[1].position, 1, 0, 0);
}

TEST(GltfFiles, ExternalResourceLimit) {
    // A 4096-byte .bin with a small limit that the JSON itself fits under.
    Blob blob;
    for (int i = 0; i < 1024; ++i) {
        blob.put(kFloat, 0.0);
    }
    const fs::path dir = freshDir("resource_limit");
    writeBytes(dir / "big.bin", blob.bytes());
    Doc doc = triangleDoc();
    doc.uri = "big.bin";
    writeText(dir / "model.gltf", doc.render(blob));
    GltfLimits limits;
    limits.maxFileBytes = 2048;
    std::string error;
    EXPECT_FALSE(loadGltf(dir / "model.gltf", &error, limits));
    EXPECT_NE(error.find("external resource 'big.bin' is 4096 bytes, more than the limit of 2048"),
              std::string::npos)
        << error;
}

TEST(GltfFiles, ResourcesOutsideTheFolderAreRefused) {
    Blob blob = triangleBlob();
    const fs::path base = freshDir("escape");
    const fs::path assetDir = base / "asset";
    const fs::path outside = base / "outside";
    fs::create_directories(assetDir);
    fs::create_directories(outside);
    // The files exist, so only the policy can stop them.
    writeBytes(base / "secret.bin", blob.bytes());
    writeBytes(outside / "secret.bin", blob.bytes());
    writeBytes(assetDir / "inside.bin", blob.bytes());
    std::error_code ec;
    fs::create_symlink(outside / "secret.bin", assetDir / "link.bin", ec);
    const bool haveFileLink = !ec;
    fs::create_directory_symlink(outside, assetDir / "linkdir", ec);
    const bool haveDirLink = !ec;

    struct Case {
        std::string uri;
        std::string expected;
    };
    std::vector<Case> cases = {
        {"../secret.bin", "'..' path components are not allowed"},
        {"sub/../inside.bin", "'..' path components are not allowed"},
        {"%2e%2e/secret.bin", "'..' path components are not allowed"},
        {"..\\\\secret.bin", "'..' path components are not allowed"},
        {(outside / "secret.bin").string(), "absolute paths are not allowed"},
        {"file://" + (outside / "secret.bin").string(), "file: URIs are not allowed"},
        {"FILE:secret.bin", "file: URIs are not allowed"},
        {"http://example.com/secret.bin", "only relative paths and base64 data: URIs"},
    };
    if (haveFileLink) {
        cases.push_back({"link.bin", "outside the asset's folder"});
    }
    if (haveDirLink) {
        cases.push_back({"linkdir/secret.bin", "outside the asset's folder"});
    }
    for (const Case& c : cases) {
        SCOPED_TRACE(c.uri);
        Doc doc = triangleDoc();
        doc.uri = c.uri;
        writeText(assetDir / "model.gltf", doc.render(blob));
        std::string error;
        EXPECT_FALSE(loadGltf(assetDir / "model.gltf", &error));
        EXPECT_NE(error.find(c.expected), std::string::npos) << error;
        EXPECT_EQ(error.rfind((assetDir / "model.gltf").string() + ": external resource ", 0), 0u)
            << error;
    }

    // The same file through a path inside the folder is fine.
    Doc doc = triangleDoc();
    doc.uri = "inside.bin";
    writeText(assetDir / "model.gltf", doc.render(blob));
    std::string error;
    EXPECT_TRUE(loadGltf(assetDir / "model.gltf", &error)) << error;

    // A relative path to the asset works from any working directory: the working directory is
    // never searched.
    doc.uri = "only_in_cwd.bin";
    writeText(assetDir / "model.gltf", doc.render(blob));
    const fs::path cwd = fs::current_path();
    fs::current_path(outside);
    writeBytes(outside / "only_in_cwd.bin", blob.bytes());
    EXPECT_FALSE(loadGltf(assetDir / "model.gltf", &error));
    fs::current_path(cwd);
    EXPECT_NE(error.find("only_in_cwd.bin"), std::string::npos) << error;
}

// ---------------------------------------------------------------------------------------------
// The Khronos sample assets (shared/assets/gltf), with counts read from their JSON and values
// decoded here from the raw .bin bytes.

const fs::path kSharedAssets = fs::path(VKMORPH_SOURCE_DIR "/../shared/assets/gltf");

float floatAt(const std::vector<uint8_t>& bytes, size_t offset) {
    uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) {
        bits |= uint32_t{bytes.at(offset + static_cast<size_t>(i))} << (8 * i);
    }
    float value = 0;
    std::memcpy(&value, &bits, 4);
    return value;
}

uint32_t u16At(const std::vector<uint8_t>& bytes, size_t offset) {
    return uint32_t{bytes.at(offset)} | (uint32_t{bytes.at(offset + 1)} << 8);
}

int32_t s16At(const std::vector<uint8_t>& bytes, size_t offset) {
    return static_cast<int16_t>(static_cast<uint16_t>(u16At(bytes, offset)));
}

// The BIN chunk of a GLB, found from its header (§4.3.3).
std::vector<uint8_t> glbBin(const std::vector<uint8_t>& glb) {
    const size_t jsonLength = glb.at(12) | (size_t{glb.at(13)} << 8) | (size_t{glb.at(14)} << 16) |
                              (size_t{glb.at(15)} << 24);
    const size_t binStart = 20 + jsonLength + 8;
    return std::vector<uint8_t>(glb.begin() + static_cast<std::ptrdiff_t>(binStart), glb.end());
}

#define REQUIRE_SHARED_ASSETS()                                                    \
    do {                                                                           \
        if (!fs::is_directory(kSharedAssets)) {                                    \
            GTEST_SKIP() << "no shared glTF assets at " << kSharedAssets.string(); \
        }                                                                          \
    } while (0)

TEST(GltfSharedAssets, EveryFileLoads) {
    REQUIRE_SHARED_ASSETS();
    size_t loaded = 0;
    for (const auto& entry : fs::recursive_directory_iterator(kSharedAssets)) {
        const std::string extension = entry.path().extension().string();
        if (extension != ".gltf" && extension != ".glb") {
            continue;
        }
        SCOPED_TRACE(entry.path().string());
        std::string error;
        const auto asset = loadGltf(entry.path(), &error);
        ASSERT_TRUE(asset) << error;
        EXPECT_FALSE(asset->meshes.empty());
        // The Khronos samples pass the glTF-Validator, so no recoverable error may be found in
        // them: strict loads them too.
        GltfLimits strict;
        strict.strict = true;
        EXPECT_TRUE(loadGltf(entry.path(), &error, strict)) << error;
        ++loaded;
    }
    EXPECT_GE(loaded, 6u);
}

// AnimatedMorphCube/glTF: accessors 0 NORMAL, 1 TANGENT, 2 POSITION (view 2 at byte 672),
// targets {3 NORMAL, 4 POSITION (byte 1248), 5 TANGENT} and {6, 7 (byte 2112), 8}, 9 indices
// (36 UNSIGNED_SHORT at byte 2688), animation input 10 (127 keys), output 11 (254 floats at 3268).
void checkAnimatedMorphCube(const Asset& asset, const std::vector<uint8_t>& bin) {
    ASSERT_EQ(asset.meshes.size(), 1u);
    const AssetMesh& mesh = asset.meshes[0];
    EXPECT_EQ(mesh.name, "Cube");
    EXPECT_EQ(mesh.targetCount, 2u);
    EXPECT_EQ(mesh.weights, (std::vector<float>{0, 0}));
    ASSERT_EQ(mesh.primitives.size(), 1u);
    const AssetPrimitive& primitive = mesh.primitives[0];
    EXPECT_FALSE(primitive.flatNormals);
    ASSERT_EQ(primitive.mesh.vertexCount(), 24u);
    ASSERT_EQ(primitive.mesh.targetCount(), 2u);
    EXPECT_EQ(primitive.mesh.triangleIndices.size(), 36u);
    EXPECT_EQ(primitive.mesh.faceSizes.size(), 12u);
    for (size_t v = 0; v < 24; v += 5) {
        for (int c = 0; c < 3; ++c) {
            const size_t component = v * 12 + static_cast<size_t>(c) * 4;
            EXPECT_EQ(primitive.mesh.neutral[v].position[c], floatAt(bin, 672 + component));
            EXPECT_EQ(primitive.mesh.neutral[v].normal[c], floatAt(bin, 0 + component));
            EXPECT_EQ(primitive.mesh.targets[0].deltas[v].position[c],
                      floatAt(bin, 1248 + component));
            EXPECT_EQ(primitive.mesh.targets[1].deltas[v].position[c],
                      floatAt(bin, 2112 + component));
        }
    }
    for (size_t i = 0; i < 36; i += 7) {
        EXPECT_EQ(primitive.mesh.triangleIndices[i], u16At(bin, 2688 + 2 * i));
    }
    // Both targets move POSITION, NORMAL and TANGENT; TANGENT is the one extra.
    EXPECT_EQ(primitive.movedAttributes[0],
              (std::vector<std::string>{"POSITION", "NORMAL", "TANGENT"}));
    ASSERT_EQ(primitive.extras.size(), 1u);
    EXPECT_EQ(primitive.extras[0].semantic, "TANGENT");
    EXPECT_EQ(primitive.extras[0].components, 4u);
    EXPECT_EQ(primitive.extras[0].neutral[4 * 3 + 1], floatAt(bin, 288 + (4 * 3 + 1) * 4));
    EXPECT_EQ(primitive.extras[0].targetDeltas[1][4 * 3 + 2], floatAt(bin, 2400 + (3 * 3 + 2) * 4));

    ASSERT_EQ(asset.animations.size(), 1u);
    const AssetAnimation& animation = asset.animations[0];
    EXPECT_EQ(animation.name, "Square");
    ASSERT_EQ(animation.samplers.size(), 1u);
    ASSERT_EQ(animation.channels.size(), 1u);
    EXPECT_EQ(animation.channels[0].path, AnimationPath::Weights);
    EXPECT_EQ(animation.samplers[0].components, 2u);
    EXPECT_EQ(animation.samplers[0].input.size(), 127u);
    ASSERT_EQ(animation.samplers[0].output.size(), 254u);
    EXPECT_EQ(animation.samplers[0].output[101], floatAt(bin, 3268 + 101 * 4));
    EXPECT_EQ(animation.samplers[0].input[126], floatAt(bin, 2760 + 126 * 4));
}

TEST(GltfSharedAssets, AnimatedMorphCube) {
    REQUIRE_SHARED_ASSETS();
    const fs::path dir = kSharedAssets / "AnimatedMorphCube";
    std::string error;
    const auto asset = loadGltf(dir / "glTF" / "AnimatedMorphCube.gltf", &error);
    ASSERT_TRUE(asset) << error;
    checkAnimatedMorphCube(*asset, readBytes(dir / "glTF" / "AnimatedMorphCube.bin"));
    ASSERT_EQ(asset->nodes.size(), 1u);
    EXPECT_EQ(asset->nodes[0].name, "AnimatedMorphCube");
    EXPECT_EQ(asset->nodes[0].mesh, 0);
    EXPECT_EQ(asset->nodes[0].scale, glm::dvec3(100.0));
    EXPECT_DOUBLE_EQ(asset->nodes[0].rotation.y, 0.7071067);
    EXPECT_DOUBLE_EQ(asset->nodes[0].rotation.z, -0.7071068);
    EXPECT_EQ(asset->scenes, (std::vector<std::vector<int>>{{0}}));
    EXPECT_TRUE(asset->warnings.empty()) << allWarnings(*asset);

    const fs::path glbPath = dir / "glTF-Binary" / "AnimatedMorphCube.glb";
    const auto glb = loadGltf(glbPath, &error);
    ASSERT_TRUE(glb) << error;
    checkAnimatedMorphCube(*glb, glbBin(readBytes(glbPath)));
}

TEST(GltfSharedAssets, AnimatedMorphCubeQuantized) {
    REQUIRE_SHARED_ASSETS();
    // KHR_mesh_quantization: accessor 0 NORMAL BYTE normalized (view 0, stride 4), 1 POSITION
    // UNSIGNED_SHORT (view 1 at byte 288, stride 8), targets {2 NORMAL, 3 POSITION SHORT at
    // 288 + 192} and {4, 5 at 288 + 384}, 6 indices (byte 864), 7 times (127 floats at 936),
    // 8 weights UNSIGNED_BYTE normalized (254 at 1444).
    const fs::path dir = kSharedAssets / "AnimatedMorphCube" / "glTF-Quantized";
    std::string error;
    const auto asset = loadGltf(dir / "AnimatedMorphCube.gltf", &error);
    ASSERT_TRUE(asset) << error;
    const std::vector<uint8_t> bin = readBytes(dir / "AnimatedMorphCube.bin");
    EXPECT_EQ(asset->extensionsRequired, std::vector<std::string>{"KHR_mesh_quantization"});
    EXPECT_TRUE(asset->warnings.empty()) << allWarnings(*asset);
    ASSERT_EQ(asset->meshes.size(), 1u);
    EXPECT_EQ(asset->meshes[0].targetCount, 2u);
    const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
    ASSERT_EQ(primitive.mesh.vertexCount(), 24u);
    EXPECT_EQ(primitive.mesh.triangleIndices.size(), 36u);
    EXPECT_TRUE(primitive.extras.empty());
    for (size_t v = 0; v < 24; v += 3) {
        for (int c = 0; c < 3; ++c) {
            const auto cs = static_cast<size_t>(c);
            EXPECT_EQ(primitive.mesh.neutral[v].position[c],
                      static_cast<float>(u16At(bin, 288 + v * 8 + cs * 2)));
            EXPECT_EQ(primitive.mesh.targets[0].deltas[v].position[c],
                      static_cast<float>(s16At(bin, 288 + 192 + v * 8 + cs * 2)));
            const auto normalByte = static_cast<int8_t>(bin.at(v * 4 + cs));
            EXPECT_FLOAT_EQ(primitive.mesh.neutral[v].normal[c],
                            std::max(static_cast<float>(normalByte) / 127.0f, -1.0f));
        }
    }
    // The quantization scale lives in node 0's transform, under node 1.
    ASSERT_EQ(asset->nodes.size(), 2u);
    EXPECT_EQ(asset->nodes[1].children, std::vector<int>{0});
    EXPECT_NEAR(asset->nodes[0].scale.x, 3.64900689e-06, 1e-15);
    EXPECT_EQ(asset->scenes, (std::vector<std::vector<int>>{{1}}));

    const AnimationSampler& sampler = asset->animations[0].samplers[0];
    EXPECT_EQ(sampler.components, 2u);
    ASSERT_EQ(sampler.output.size(), 254u);
    for (size_t k = 0; k < 254; k += 17) {
        EXPECT_FLOAT_EQ(sampler.output[k], static_cast<float>(bin.at(1444 + k)) / 255.0f);
    }
    EXPECT_EQ(sampler.input[5], floatAt(bin, 936 + 5 * 4));
}

TEST(GltfSharedAssets, SimpleMorph) {
    REQUIRE_SHARED_ASSETS();
    // One triangle, no normals, two targets; geometry in simpleMorphGeometry.bin (indices at 0,
    // positions at 8 with stride 12, targets at 8 + 36 and 8 + 72), animation in
    // simpleMorphAnimation.bin (5 times, 10 weights).
    const fs::path dir = kSharedAssets / "SimpleMorph";
    const std::vector<uint8_t> geometry = readBytes(dir / "glTF" / "simpleMorphGeometry.bin");
    const std::vector<uint8_t> animationBin = readBytes(dir / "glTF" / "simpleMorphAnimation.bin");
    for (const fs::path& path :
         {dir / "glTF" / "SimpleMorph.gltf", dir / "glTF-Embedded" / "SimpleMorph.gltf"}) {
        SCOPED_TRACE(path.string());
        std::string error;
        const auto asset = loadGltf(path, &error);
        ASSERT_TRUE(asset) << error;
        ASSERT_EQ(asset->meshes.size(), 1u);
        const AssetMesh& mesh = asset->meshes[0];
        EXPECT_EQ(mesh.targetCount, 2u);
        EXPECT_EQ(mesh.weights, (std::vector<float>{0.5f, 0.5f}));
        const AssetPrimitive& primitive = mesh.primitives[0];
        EXPECT_TRUE(primitive.flatNormals);
        ASSERT_EQ(primitive.mesh.vertexCount(), 3u);
        EXPECT_EQ(
            primitive.mesh.triangleIndices,
            (std::vector<uint32_t>{u16At(geometry, 0), u16At(geometry, 2), u16At(geometry, 4)}));
        for (size_t v = 0; v < 3; ++v) {
            for (int c = 0; c < 3; ++c) {
                const size_t at = 8 + v * 12 + static_cast<size_t>(c) * 4;
                EXPECT_EQ(primitive.mesh.neutral[v].position[c], floatAt(geometry, at));
                EXPECT_EQ(primitive.mesh.targets[0].deltas[v].position[c],
                          floatAt(geometry, at + 36));
                EXPECT_EQ(primitive.mesh.targets[1].deltas[v].position[c],
                          floatAt(geometry, at + 72));
            }
            // The triangle lies in z = 0: its generated normal is +Z.
            expectVec3(primitive.mesh.neutral[v].normal, 0, 0, 1);
        }
        ASSERT_EQ(asset->animations.size(), 1u);
        const AnimationSampler& sampler = asset->animations[0].samplers[0];
        EXPECT_EQ(sampler.components, 2u);
        ASSERT_EQ(sampler.input.size(), 5u);
        ASSERT_EQ(sampler.output.size(), 10u);
        for (size_t k = 0; k < 5; ++k) {
            EXPECT_EQ(sampler.input[k], floatAt(animationBin, 4 * k));
        }
        for (size_t k = 0; k < 10; ++k) {
            EXPECT_EQ(sampler.output[k], floatAt(animationBin, 20 + 4 * k));
        }
    }
}

TEST(GltfSharedAssets, MorphPrimitivesTest) {
    REQUIRE_SHARED_ASSETS();
    // Two primitives of one mesh, one POSITION target each: 21 vertices / 72 indices and
    // 9 vertices / 24 indices; TEXCOORD_0 is not morphed, the texture is never opened.
    const fs::path dir = kSharedAssets / "MorphPrimitivesTest" / "glTF";
    std::string error;
    const auto asset = loadGltf(dir / "MorphPrimitivesTest.gltf", &error);
    ASSERT_TRUE(asset) << error;
    const std::vector<uint8_t> bin = readBytes(dir / "MorphPrimitivesTest.bin");
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetMesh& mesh = asset->meshes[0];
    EXPECT_EQ(mesh.name, "mesh");
    EXPECT_EQ(mesh.targetCount, 1u);
    EXPECT_EQ(mesh.weights, std::vector<float>{0.5f});
    ASSERT_EQ(mesh.primitives.size(), 2u);
    EXPECT_EQ(mesh.primitives[0].mesh.vertexCount(), 21u);
    EXPECT_EQ(mesh.primitives[0].mesh.triangleIndices.size(), 72u);
    EXPECT_EQ(mesh.primitives[1].mesh.vertexCount(), 9u);
    EXPECT_EQ(mesh.primitives[1].mesh.triangleIndices.size(), 24u);
    for (const AssetPrimitive& primitive : mesh.primitives) {
        EXPECT_FALSE(primitive.flatNormals);
        EXPECT_TRUE(primitive.extras.empty());
        EXPECT_EQ(primitive.movedAttributes, (std::vector<std::vector<std::string>>{{"POSITION"}}));
    }
    // Primitive 1: POSITION at byte 1224, NORMAL at 1116, target at 1404, all stride 12.
    const AssetPrimitive& second = mesh.primitives[1];
    for (size_t v = 0; v < 9; v += 2) {
        for (int c = 0; c < 3; ++c) {
            const size_t at = v * 12 + static_cast<size_t>(c) * 4;
            EXPECT_EQ(second.mesh.neutral[v].position[c], floatAt(bin, 1224 + at));
            EXPECT_EQ(second.mesh.neutral[v].normal[c], floatAt(bin, 1116 + at));
            EXPECT_EQ(second.mesh.targets[0].deltas[v].position[c], floatAt(bin, 1404 + at));
        }
    }
    for (size_t i = 0; i < 24; i += 5) {
        EXPECT_EQ(second.mesh.triangleIndices[i], u16At(bin, 1068 + 2 * i));
    }
    ASSERT_EQ(asset->nodes.size(), 2u);
    EXPECT_EQ(asset->nodes[0].children, std::vector<int>{1});
    EXPECT_EQ(asset->nodes[1].mesh, 0);
    EXPECT_TRUE(asset->animations.empty());
}

}  // namespace
}  // namespace morph::io
