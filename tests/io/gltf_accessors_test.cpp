// Tests of the glTF loader on small files built here (JSON with base64 data: URIs, external .bin
// files, hand-made GLBs), with expected values worked out by hand from the glTF 2.0 spec: accessor
// decoding, strides and sparse substitution (io/gltf/accessors.cpp, sparse.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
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

struct ComponentCase {
    int componentType;
    bool normalized;
    std::vector<double> raw;      // nine components: three VEC3 positions
    std::vector<float> expected;  // worked out by hand from the spec's formulas
};

TEST(GltfAccessor, decodesEveryComponentTypeNormalizedAndNot) {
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

TEST(GltfAccessor, rejectsNormalizedFloatAndUnsignedInt) {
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

TEST(GltfAccessor, honoursByteStrideOfInterleavedViews) {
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

TEST(GltfAccessor, honoursByteStrideWithPaddedShorts) {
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

TEST(GltfAccessor, rejectsBadByteStride) {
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

TEST(GltfAccessor, outOfBoundsNamesTheAccessor) {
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

TEST(GltfAccessor, sparseWithBufferView) {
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

// With `base` (nine floats), the accessor has a bufferView of them under its substitutions.
SparseTargetFile sparseTarget(int indexType, std::initializer_list<double> sparseIndices,
                              std::initializer_list<float> base = {}) {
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
    std::string baseView;
    if (base.size() != 0) {
        const size_t baseOffset = f.blob.floats(base);
        f.doc.bufferViews.pop_back();
        f.doc.bufferViews += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(baseOffset) +
                             R"(, "byteLength": 36}])";
        baseView = R"("bufferView": 3, )";
    }
    f.doc.accessors = std::string("[") + kTriangleAccessor + ", {" + baseView +
                      R"("componentType": 5126, "count": 3, "type": "VEC3",
        "sparse": {"count": )" +
                      std::to_string(sparseIndices.size()) +
                      R"(, "indices": {"bufferView": 1, "componentType": )" +
                      std::to_string(indexType) + R"(}, "values": {"bufferView": 2}}}])";
    f.doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                        "targets": [{"POSITION": 1}]}]}])";
    return f;
}

TEST(GltfAccessor, sparseWithoutBufferViewStartsFromZeros) {
    for (int indexType : {kUnsignedByte, kUnsignedShort, kUnsignedInt}) {
        SCOPED_TRACE(indexType);
        SparseTargetFile f = sparseTarget(indexType, {1});
        std::string error;
        const auto asset = loadDoc("sparse_zero", f.doc, f.blob, &error);
        ASSERT_TRUE(asset) << error;
        const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
        ASSERT_EQ(primitive.mesh.targetCount(), 1u);
        // Kept sparse: only the listed vertex is held.
        const MorphTarget& target = primitive.mesh.targets[0];
        EXPECT_TRUE(target.sparse);
        EXPECT_EQ(target.sparseIndices, std::vector<uint32_t>{1});
        ASSERT_EQ(target.deltas.size(), 1u);
        expectVec3(target.deltaAt(0).position, 0, 0, 0);
        expectVec3(target.deltaAt(1).position, 0.5f, 0.25f, -1.0f);
        expectVec3(target.deltaAt(1).normal, 0, 0, 0);
        expectVec3(target.deltaAt(2).position, 0, 0, 0);
        EXPECT_EQ(primitive.movedAttributes[0], std::vector<std::string>{"POSITION"});
    }
}

// §3.6.2.3: with a bufferView the substitutions replace base values. A base of zeros is kept
// sparse like no base at all; any other base (a -0.0 included: it is not the +0.0 an unlisted
// vertex stands for) is decoded dense, with the substitutions applied.
TEST(GltfAccessor, sparseOverAZeroBaseStaysSparseOverOtherBasesDense) {
    std::string error;
    SparseTargetFile f = sparseTarget(kUnsignedShort, {0, 2}, {0, 0, 0, 0, 0, 0, 0, 0, 0});
    auto asset = loadDoc("sparse_zero_base", f.doc, f.blob, &error);
    ASSERT_TRUE(asset) << error;
    const MorphTarget& kept = asset->meshes[0].primitives[0].mesh.targets[0];
    EXPECT_TRUE(kept.sparse);
    EXPECT_EQ(kept.sparseIndices, (std::vector<uint32_t>{0, 2}));
    expectVec3(kept.deltaAt(2).position, 1.5f, 0.25f, -1.0f);

    for (const float baseValue : {4.0f, -0.0f}) {
        SCOPED_TRACE(baseValue);
        f = sparseTarget(kUnsignedShort, {0, 2}, {0, 0, 0, 0, baseValue, 0, 0, 0, 0});
        asset = loadDoc("sparse_base", f.doc, f.blob, &error);
        ASSERT_TRUE(asset) << error;
        const MorphTarget& dense = asset->meshes[0].primitives[0].mesh.targets[0];
        EXPECT_FALSE(dense.sparse);
        ASSERT_EQ(dense.deltas.size(), 3u);
        expectVec3(dense.deltas[0].position, 0.5f, 0.25f, -1.0f);
        EXPECT_EQ(std::bit_cast<uint32_t>(dense.deltas[1].position.y),
                  std::bit_cast<uint32_t>(baseValue));
        expectVec3(dense.deltas[2].position, 1.5f, 0.25f, -1.0f);
    }
}

TEST(GltfAccessor, noBufferViewAndNoSparseIsZeros) {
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

TEST(GltfAccessor, sparseIndicesMustIncreaseAndStayInRange) {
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
// Accessors and buffer views.

TEST(GltfAccessorRules, offsetAlignment) {
    Blob blob;
    blob.floats({0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0});
    Doc doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 48}])";
    doc.accessors = R"([{"bufferView": 0, "byteOffset": 2, "componentType": 5126, "count": 3,
                         "type": "VEC3"}])";
    expectFatal(doc, blob,
                "model.gltf: accessors[0].byteOffset: ACCESSOR_OFFSET_ALIGNMENT: 2 is not a "
                "multiple of 4");
    // Aligned in the view, but the view starts at byte 2 of the buffer.
    doc.bufferViews = R"([{"buffer": 0, "byteOffset": 2, "byteLength": 40}])";
    doc.accessors = R"([{"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3,
                         "type": "VEC3"}])";
    expectFatal(doc, blob, "accessors[0]: ACCESSOR_TOTAL_OFFSET_ALIGNMENT");
}

TEST(GltfAccessorRules, sparseOffsetAlignment) {
    Blob blob = triangleBlob();
    blob.ints(kUnsignedShort, {0, 2, 0});  // 36: indices at 38 (2-byte aligned)
    blob.pad4();
    blob.floats({5, 5, 5});  // 44
    Doc doc = triangleDoc();
    doc.bufferViews = std::string("[") + kTriangleView +
                      R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 6},
                          {"buffer": 0, "byteOffset": 44, "byteLength": 12}])";
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
        "sparse": {"count": 1, "indices": {"bufferView": 1, "byteOffset": 1, "componentType": 5123},
                   "values": {"bufferView": 2}}}])";
    expectFatal(doc, blob, "accessors[0].sparse.indices.byteOffset: ACCESSOR_OFFSET_ALIGNMENT");
    doc.accessors = replaceAll(doc.accessors, R"("byteOffset": 1)", R"("byteOffset": 2)");
    doc.accessors =
        replaceAll(doc.accessors, R"("bufferView": 2})", R"("bufferView": 2, "byteOffset": 2})");
    expectFatal(doc, blob, "accessors[0].sparse.values.byteOffset: ACCESSOR_OFFSET_ALIGNMENT");
}

TEST(GltfAccessorRules, minMaxAgainstTheData) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    // The data's bounds are min (0, 0, 0), max (1, 1, 0).
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                         "min": [0, 0, 0], "max": [1, 1, 0]}])";
    std::string error;
    auto asset = loadDoc("bounds", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(asset->warnings.empty()) << allWarnings(*asset);

    doc.accessors = replaceAll(doc.accessors, R"("max": [1, 1, 0])", R"("max": [1, 2, 0])");
    expectRecoverable(doc, blob, "accessors[0].max[1]: ACCESSOR_MAX_MISMATCH: declared 2");
    doc.accessors = replaceAll(doc.accessors, R"("max": [1, 2, 0])", R"("max": [1, 0.5, 0])");
    expectRecoverable(doc, blob,
                      "accessors[0].max[1]: ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND: 1 element");
    doc.accessors = replaceAll(doc.accessors, R"("max": [1, 0.5, 0])", R"("max": [1, 1, 0])");
    doc.accessors = replaceAll(doc.accessors, R"("min": [0, 0, 0])", R"("min": [-1, 0, 0])");
    expectRecoverable(doc, blob, "accessors[0].min[0]: ACCESSOR_MIN_MISMATCH");
    doc.accessors = replaceAll(doc.accessors, R"("min": [-1, 0, 0])", R"("min": [0.5, 0, 0])");
    expectRecoverable(doc, blob, "accessors[0].min[0]: ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND");
    doc.accessors = replaceAll(doc.accessors, R"("min": [0.5, 0, 0])", R"("min": [0, 0])");
    expectRecoverable(doc, blob, "accessors[0].min: ARRAY_LENGTH_NOT_IN_LIST");
}

TEST(GltfAccessorRules, invalidFloat) {
    Blob blob;
    blob.floats({0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0});
    expectFatal(triangleDoc(), blob, "accessor 0: ACCESSOR_INVALID_FLOAT: element 2");
    Blob inf;
    inf.floats({0, 0, 0, std::numeric_limits<float>::infinity(), 0, 0, 0, 1, 0});
    expectFatal(triangleDoc(), inf, "accessor 0: ACCESSOR_INVALID_FLOAT: element 1");
}

TEST(GltfAccessorRules, unalignedVertexData) {
    // UNSIGNED_BYTE VEC3 positions, 3 bytes apart: readable, but not 4-byte aligned.
    Blob blob;
    blob.ints(kUnsignedByte, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    Doc doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 9}])";
    doc.accessors = R"([{"bufferView": 0, "componentType": 5121, "count": 3, "type": "VEC3"}])";
    doc.more = R"(, "extensionsUsed": ["KHR_mesh_quantization"],
                   "extensionsRequired": ["KHR_mesh_quantization"])";
    expectRecoverable(doc, blob, "accessors[0]: MESH_PRIMITIVE_ACCESSOR_UNALIGNED");
}

TEST(GltfAccessorRules, indicesWithStrideAndRestart) {
    Blob blob = triangleBlob();
    blob.ints(kUnsignedByte, {0, 1, 2, 0});
    Doc doc = triangleDoc();
    doc.bufferViews = std::string("[") + kTriangleView +
                      R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 4, "byteStride": 4}])";
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 1, "componentType": 5121, "count": 1, "type": "SCALAR"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
    expectRecoverable(doc, blob,
                      "bufferViews[1].byteStride: MESH_PRIMITIVE_INDICES_ACCESSOR_WITH_BYTESTRIDE");

    // 255 is UNSIGNED_BYTE's restart value; with 256 vertices it is also a vertex.
    Blob big;
    for (int v = 0; v < 256; ++v) {
        big.floats({static_cast<float>(v), static_cast<float>(v % 2), 0});
    }
    big.ints(kUnsignedByte, {0, 1, 255});
    big.pad4();
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 3072},
                          {"buffer": 0, "byteOffset": 3072, "byteLength": 3}])";
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 256, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"}])";
    expectRecoverable(doc, big, "mesh 0 primitive 0: ACCESSOR_INDEX_PRIMITIVE_RESTART: index 2");
}

TEST(GltfAccessorRules, existingChecksCarryTheirCodes) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteOffset": 12, "byteLength": 36}])";
    expectFatal(doc, blob, "bufferView 0: BUFFER_VIEW_TOO_LONG");
    doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteLength": 24}])";
    expectFatal(doc, blob, "accessor 0: ACCESSOR_TOO_LONG");
    doc = triangleDoc();
    doc.accessors = R"([{"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3"}])";
    expectFatal(doc, blob, "UNRESOLVED_REFERENCE: bufferView 3");
    doc = triangleDoc();
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "normalized": true, "count": 3,
                         "type": "VEC3"}])";
    expectFatal(doc, blob, "accessor 0: ACCESSOR_NORMALIZED_INVALID");
    doc = triangleDoc();
    doc.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
        "sparse": {"count": 4, "indices": {"bufferView": 0, "componentType": 5121},
                   "values": {"bufferView": 0}}}])";
    expectFatal(doc, blob, "accessor 0: ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE");
}

}  // namespace
}  // namespace morph::io
