// Hostile and malformed glTF: the JSON nesting bound, the GLB container, the schema's integer
// rules and the validator's errors, one test per row of the table in docs/GLTF.md. Each test
// builds its file here with the shared builder (io/gltf_builder.h); the expected message carries
// the row's location and Khronos glTF-Validator code.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "io/glb_container.h"
#include "io/gltf_builder.h"
#include "io/gltf_loader.h"
#include "io/gltf_schema.h"
#include "io/json_depth.h"

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, makeGlb, loadDoc, ...

// Loads `doc` and expects a fatal error whose message contains `expected` (location and code).
void expectFatal(const Doc& doc, const Blob& blob, const std::string& expected,
                 const GltfLimits& limits = {}) {
    std::string error;
    const auto asset = loadDoc("fatal", doc, blob, &error, limits);
    EXPECT_FALSE(asset) << "loaded; expected: " << expected;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

// Loads `doc` and expects a warning containing `expected`; with strict, the same text is fatal.
void expectRecoverable(const Doc& doc, const Blob& blob, const std::string& expected) {
    std::string error;
    const auto asset = loadDoc("recoverable", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, expected)) << allWarnings(*asset);
    GltfLimits strict;
    strict.strict = true;
    expectFatal(doc, blob, expected, strict);
}

std::vector<uint8_t> bytesOf(const std::string& text) {
    return std::vector<uint8_t>(text.begin(), text.end());
}

// ---------------------------------------------------------------------------------------------
// JSON nesting (INVALID_JSON).

TEST(JsonDepth, CountsLevelsAndNamesTheFirstTooDeep) {
    // The root object is level 1, "a" level 2, a[1] level 3.
    const std::string text = R"({"a": [0, [[1]]], "b": 2})";
    EXPECT_FALSE(findJsonTooDeep(text, 4));
    const auto deep = findJsonTooDeep(text, 3);
    ASSERT_TRUE(deep);
    EXPECT_EQ(deep->location, "a[1][0]");
    EXPECT_EQ(deep->byteOffset, text.find("[1]"));
    const auto root = findJsonTooDeep(text, 0);
    ASSERT_TRUE(root);
    EXPECT_EQ(root->location, "");
    EXPECT_EQ(root->byteOffset, 0u);
}

TEST(JsonDepth, LeavesSyntaxErrorsToTheParser) {
    EXPECT_FALSE(findJsonTooDeep("{\"a\": [1, 2", 8));
    EXPECT_FALSE(findJsonTooDeep("not json", 8));
    // A syntax error after the violation does not hide it.
    EXPECT_TRUE(findJsonTooDeep("[[[[ oops", 2));
}

TEST(JsonDepth, LongPathsAreCut) {
    const std::string text = "{\"" + std::string(100, 'k') + "\": " + std::string(200, '[');
    const auto deep = findJsonTooDeep(text, 100);
    ASSERT_TRUE(deep);
    EXPECT_LE(deep->location.size(), 163u);
    EXPECT_EQ(deep->location.substr(deep->location.size() - 3), "...");
}

// 100,000 nested arrays: tinygltf's recursive reader would overflow the stack.
std::string deepArrays(size_t levels) {
    return std::string(levels, '[') + std::string(levels, ']');
}

TEST(GltfJson, DeepNestingInExtrasIsAnErrorNotACrash) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}}], "extras": )" +
                 deepArrays(100000) + "}]";
    expectFatal(doc, blob, "meshes[0].extras[0][0]");
    expectFatal(doc, blob, ": INVALID_JSON: nested more than 64 levels deep (at byte ");
}

TEST(GltfJson, DeepNestingAnywhereIsAnError) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.more = R"(, "extensions": {"VENDOR_x": )" + deepArrays(100000) + "}";
    expectFatal(doc, blob, "extensions.VENDOR_x[0]");
    doc.more = R"(, "unknownProperty": )" + deepArrays(100000);
    expectFatal(doc, blob, "unknownProperty[0]");
    doc.more = R"(, "deepObjects": )";
    for (int i = 0; i < 50000; ++i) {
        doc.more += "{\"k\": ";
    }
    doc.more += "0" + std::string(50000, '}');
    expectFatal(doc, blob, "deepObjects.k.k.k");
}

TEST(GltfJson, NestingLimitIsALimit) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    // Root (1), meshes (2), meshes[0] (3), extras (4) and 60 more levels: 64 in all.
    doc.meshes =
        R"([{"primitives": [{"attributes": {"POSITION": 0}}], "extras": )" + deepArrays(61) + "}]";
    std::string error;
    EXPECT_TRUE(loadDoc("limit", doc, blob, &error)) << error;
    doc.meshes =
        R"([{"primitives": [{"attributes": {"POSITION": 0}}], "extras": )" + deepArrays(62) + "}]";
    expectFatal(doc, blob, "INVALID_JSON: nested more than 64 levels deep");
    GltfLimits limits;
    limits.maxJsonDepth = 100;
    EXPECT_TRUE(loadDoc("limit", doc, blob, &error, limits)) << error;
}

TEST(GltfJson, DeepNestingInTheGlbJsonChunk) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.glb = true;
    doc.more = R"(, "extras": )" + deepArrays(100000);
    const fs::path path = freshDir("deep_glb") / "model.glb";
    writeBytes(path, makeGlb(doc.render(blob), blob.bytes()));
    std::string error;
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("model.glb: extras[0]"), std::string::npos) << error;
    EXPECT_NE(error.find("INVALID_JSON"), std::string::npos) << error;
}

TEST(GltfJson, SyntaxErrorsCarryTheCode) {
    const fs::path path = freshDir("syntax") / "model.gltf";
    writeText(path, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ oops ]}");
    std::string error;
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("INVALID_JSON"), std::string::npos) << error;
    writeText(path, "[1, 2, 3]");
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("INVALID_JSON"), std::string::npos) << error;
}

TEST(GltfAsset, MissingAssetIsUndefinedProperty) {
    const fs::path path = freshDir("asset") / "model.gltf";
    writeText(path, R"({"nodes": []})");
    std::string error;
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("asset: UNDEFINED_PROPERTY"), std::string::npos) << error;
}

// ---------------------------------------------------------------------------------------------
// The GLB container (§4.4).

// A GLB of the triangle document, with its BIN chunk.
std::vector<uint8_t> triangleGlb() {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.glb = true;
    return makeGlb(doc.render(blob), blob.bytes());
}

void putU32(std::vector<uint8_t>* bytes, size_t offset, uint32_t value) {
    for (size_t i = 0; i < 4; ++i) {
        (*bytes)[offset + i] = static_cast<uint8_t>(value >> (8 * i));
    }
}

uint32_t getU32(const std::vector<uint8_t>& bytes, size_t offset) {
    uint32_t value = 0;
    for (size_t i = 0; i < 4; ++i) {
        value |= uint32_t{bytes[offset + i]} << (8 * i);
    }
    return value;
}

void appendChunk(std::vector<uint8_t>* bytes, uint32_t type, const std::vector<uint8_t>& data) {
    const size_t at = bytes->size();
    bytes->resize(at + 8);
    putU32(bytes, at, static_cast<uint32_t>(data.size()));
    putU32(bytes, at + 4, type);
    bytes->insert(bytes->end(), data.begin(), data.end());
    putU32(bytes, 8, static_cast<uint32_t>(bytes->size()));
}

std::string glbError(const std::vector<uint8_t>& bytes) {
    const fs::path path = freshDir("glb") / "model.glb";
    writeBytes(path, bytes);
    std::string error;
    EXPECT_FALSE(loadGltf(path, &error)) << "loaded";
    EXPECT_EQ(error.rfind(path.string() + ": ", 0), 0u) << error;
    return error;
}

constexpr uint32_t kJson = 0x4E4F534A;
constexpr uint32_t kBin = 0x004E4942;

TEST(GlbContainer, CanonicalFileLoads) {
    const std::vector<uint8_t> glb = triangleGlb();
    const std::string text(glb.begin(), glb.end());
    std::string error;
    const auto chunks = readGlbContainer(text, &error);
    ASSERT_TRUE(chunks) << error;
    EXPECT_TRUE(chunks->canonical);
    EXPECT_EQ(chunks->jsonOffset, 20u);
    ASSERT_TRUE(chunks->bin);
    EXPECT_EQ(chunks->bin->size(), 36u);
    EXPECT_EQ(packGlb(chunks->json, chunks->bin), text);
}

TEST(GlbContainer, HeaderCodes) {
    const std::vector<uint8_t> glb = triangleGlb();
    EXPECT_NE(glbError({glb.begin(), glb.begin() + 8}).find("GLB_UNEXPECTED_END_OF_HEADER"),
              std::string::npos);
    std::vector<uint8_t> bytes = glb;
    putU32(&bytes, 4, 1);
    EXPECT_NE(glbError(bytes).find("GLB header: GLB_INVALID_VERSION: container version 1"),
              std::string::npos);
    bytes = glb;
    putU32(&bytes, 8, 16);
    EXPECT_NE(glbError(bytes).find("GLB_LENGTH_TOO_SMALL"), std::string::npos);
    std::string magic(reinterpret_cast<const char*>(glb.data()), glb.size());
    magic[3] = 'f';
    std::string error;
    EXPECT_FALSE(readGlbContainer(magic, &error));
    EXPECT_NE(error.find("GLB_INVALID_MAGIC"), std::string::npos) << error;
}

TEST(GlbContainer, LengthMustBeTheFileSize) {
    const std::vector<uint8_t> glb = triangleGlb();
    // Declared smaller than the file: the rest would be silently ignored.
    std::vector<uint8_t> bytes = glb;
    bytes.insert(bytes.end(), {0, 0, 0, 0, 0, 0, 0, 0});
    std::string error = glbError(bytes);
    EXPECT_NE(error.find("GLB header: GLB_LENGTH_MISMATCH: the declared length is " +
                         std::to_string(glb.size()) + " but the file is " +
                         std::to_string(bytes.size()) + " bytes"),
              std::string::npos)
        << error;
    // Declared larger: the file was cut short.
    bytes.assign(glb.begin(), glb.end() - 8);
    EXPECT_NE(glbError(bytes).find("GLB_LENGTH_MISMATCH"), std::string::npos);
}

TEST(GlbContainer, ChunkCodes) {
    const std::vector<uint8_t> glb = triangleGlb();
    const uint32_t jsonLength = getU32(glb, 12);
    const size_t binHeader = 20 + jsonLength;

    // The BIN chunk claims more bytes than the file holds.
    std::vector<uint8_t> bytes = glb;
    putU32(&bytes, binHeader, 4000);
    std::string error = glbError(bytes);
    EXPECT_NE(error.find("GLB chunk 1 at byte " + std::to_string(binHeader) +
                         ": GLB_CHUNK_TOO_BIG: 'BIN' chunk of 4000 bytes"),
              std::string::npos)
        << error;
    // The JSON chunk too.
    bytes = glb;
    putU32(&bytes, 12, 100000);
    EXPECT_NE(glbError(bytes).find("GLB chunk 0 at byte 12: GLB_CHUNK_TOO_BIG"), std::string::npos);

    // Lengths must keep chunks 4-byte aligned.
    bytes = glb;
    putU32(&bytes, binHeader, 34);
    bytes.resize(bytes.size() - 2);
    putU32(&bytes, 8, static_cast<uint32_t>(bytes.size()));
    EXPECT_NE(glbError(bytes).find("GLB_CHUNK_LENGTH_UNALIGNED"), std::string::npos);

    // The first chunk must be JSON.
    bytes = glb;
    putU32(&bytes, 16, 0x4E4F534B);
    EXPECT_NE(glbError(bytes).find("GLB_UNEXPECTED_FIRST_CHUNK"), std::string::npos);

    // Two BIN chunks, two JSON chunks, BIN not second.
    bytes = glb;
    appendChunk(&bytes, kBin, {1, 2, 3, 4});
    EXPECT_NE(glbError(bytes).find("GLB chunk 2 at byte " + std::to_string(glb.size()) +
                                   ": GLB_DUPLICATE_CHUNK: a second BIN chunk"),
              std::string::npos);
    bytes = glb;
    appendChunk(&bytes, kJson, bytesOf("{}  "));
    EXPECT_NE(glbError(bytes).find("GLB_DUPLICATE_CHUNK: a second JSON chunk"), std::string::npos);
    bytes.assign(glb.begin(), glb.begin() + static_cast<ptrdiff_t>(binHeader));
    putU32(&bytes, 8, static_cast<uint32_t>(bytes.size()));
    appendChunk(&bytes, 0x12345678, {0, 0, 0, 0});
    appendChunk(
        &bytes, kBin,
        std::vector<uint8_t>(glb.begin() + static_cast<ptrdiff_t>(binHeader) + 8, glb.end()));
    EXPECT_NE(glbError(bytes).find("GLB_UNEXPECTED_BIN_CHUNK"), std::string::npos);

    // A chunk header cut short, and an empty JSON chunk.
    bytes = glb;
    bytes.insert(bytes.end(), {1, 0, 0, 0});
    putU32(&bytes, 8, static_cast<uint32_t>(bytes.size()));
    EXPECT_NE(glbError(bytes).find("GLB_UNEXPECTED_END_OF_CHUNK_HEADER"), std::string::npos);
    bytes.clear();
    bytes.resize(12);
    putU32(&bytes, 0, 0x46546C67);
    putU32(&bytes, 4, 2);
    appendChunk(&bytes, kJson, {});
    EXPECT_NE(glbError(bytes).find("GLB_EMPTY_CHUNK"), std::string::npos);
}

TEST(GlbContainer, UnknownChunksAfterBinAreSkipped) {
    std::vector<uint8_t> bytes = triangleGlb();
    appendChunk(&bytes, 0x54584554, {9, 9, 9, 9, 9, 9, 9, 9});  // "TEXT"
    const fs::path path = freshDir("unknown_chunk") / "model.glb";
    writeBytes(path, bytes);
    std::string error;
    const auto asset = loadGltf(path, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "GLB_UNKNOWN_CHUNK_TYPE: 'TEXT' chunk of 8 bytes; skipped"))
        << allWarnings(*asset);
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.vertexCount(), 3u);
}

TEST(GlbContainer, EmptyBinChunkIsReadAsOmitted) {
    Doc doc = triangleDoc();
    doc.glb = true;
    Blob none;
    doc.bufferViews = "[]";
    doc.accessors = R"([{"componentType": 5126, "count": 3, "type": "VEC3"}])";
    std::vector<uint8_t> bytes = makeGlb(doc.render(none), {});
    appendChunk(&bytes, kBin, {});
    const fs::path path = freshDir("empty_bin") / "model.glb";
    writeBytes(path, bytes);
    std::string error;
    EXPECT_TRUE(loadGltf(path, &error)) << error;
}

TEST(GlbContainer, BinChunkShorterThanTheBuffer) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.glb = true;
    const std::string json = replaceAll(doc.render(blob), R"("buffers": [{"byteLength": 36}])",
                                        R"("buffers": [{"byteLength": 40}])");
    std::string error = glbError(makeGlb(json, blob.bytes()));
    EXPECT_NE(error.find("buffers[0].byteLength: BUFFER_BYTE_LENGTH_MISMATCH"), std::string::npos)
        << error;
    // No BIN chunk at all.
    error = glbError(makeGlb(doc.render(blob), {}));
    EXPECT_NE(error.find("BUFFER_MISSING_GLB_DATA"), std::string::npos) << error;
}

// ---------------------------------------------------------------------------------------------
// The schema's integer properties, which tinygltf would replace by their defaults.

TEST(GltfSchema, NegativeAndFractionalValuesAreErrors) {
    struct Case {
        const char* json;
        const char* expected;
    };
    const Case cases[] = {
        {R"({"accessors": [{"byteOffset": -4}]})",
         "accessors[0].byteOffset: VALUE_NOT_IN_RANGE: -4 is negative"},
        {R"({"bufferViews": [{}, {"byteOffset": -1}]})",
         "bufferViews[1].byteOffset: VALUE_NOT_IN_RANGE"},
        {R"({"bufferViews": [{"byteLength": 0}]})",
         "bufferViews[0].byteLength: VALUE_NOT_IN_RANGE: 0 is less than 1"},
        {R"({"bufferViews": [{"byteStride": 2}]})",
         "bufferViews[0].byteStride: VALUE_NOT_IN_RANGE: 2 is outside [4, 252]"},
        {R"({"bufferViews": [{"byteStride": 14}]})",
         "bufferViews[0].byteStride: VALUE_MULTIPLE_OF: 14 is not a multiple of 4"},
        {R"({"bufferViews": [{"byteStride": -12}]})", "bufferViews[0].byteStride"},
        {R"({"buffers": [{"byteLength": -1}]})", "buffers[0].byteLength: VALUE_NOT_IN_RANGE"},
        {R"({"accessors": [{"count": -3}]})", "accessors[0].count: VALUE_NOT_IN_RANGE"},
        {R"({"accessors": [{"bufferView": -3}]})",
         "accessors[0].bufferView: INVALID_INDEX: -3 is negative"},
        {R"({"accessors": [{"bufferView": 4294967295}]})",
         "accessors[0].bufferView: INVALID_INDEX: 4294967295 is over 2^31 - 1"},
        {R"({"accessors": [{"byteOffset": 4.5}]})",
         "accessors[0].byteOffset: TYPE_MISMATCH: 4.5 is not an integer"},
        {R"({"accessors": [{"byteOffset": "4"}]})",
         "accessors[0].byteOffset: TYPE_MISMATCH: a string is not an integer"},
        {R"({"accessors": [{"sparse": {"count": 1, "indices": {"byteOffset": -2}}}]})",
         "accessors[0].sparse.indices.byteOffset: VALUE_NOT_IN_RANGE"},
        {R"({"meshes": [{"primitives": [{"attributes": {"POSITION": -1}}]}]})",
         "meshes[0].primitives[0].attributes.POSITION: INVALID_INDEX"},
        {R"({"meshes": [{"primitives": [{"targets": [{"NORMAL": 0}, {"POSITION": -2}]}]}]})",
         "meshes[0].primitives[0].targets[1].POSITION: INVALID_INDEX"},
        {R"({"meshes": [{"primitives": [{"indices": -1}]}]})",
         "meshes[0].primitives[0].indices: INVALID_INDEX"},
        {R"({"meshes": [{"primitives": [{"mode": 1.5}]}]})",
         "meshes[0].primitives[0].mode: TYPE_MISMATCH"},
        {R"({"nodes": [{"mesh": -2}]})", "nodes[0].mesh: INVALID_INDEX"},
        {R"({"nodes": [{"children": [1, -1]}]})", "nodes[0].children[1]: INVALID_INDEX"},
        {R"({"scenes": [{"nodes": [[0]]}]})", "scenes[0].nodes[0]: TYPE_MISMATCH: an array"},
        {R"({"scene": -1})", "scene: INVALID_INDEX"},
        {R"({"animations": [{"channels": [{"target": {"node": -1}}]}]})",
         "animations[0].channels[0].target.node: INVALID_INDEX"},
        {R"({"animations": [{"samplers": [{"input": 0, "output": 1.0}]}]})",
         "animations[0].samplers[0].output: TYPE_MISMATCH: 1.0 is not an integer"},
    };
    for (const Case& c : cases) {
        const auto problem = findGltfSchemaProblem(c.json);
        ASSERT_TRUE(problem) << c.json;
        EXPECT_NE(problem->find(c.expected), std::string::npos) << *problem;
    }
    // Only the schema's own places: extras and unknown properties may hold anything.
    EXPECT_FALSE(findGltfSchemaProblem(
        R"({"nodes": [{"extras": {"mesh": -1, "byteOffset": 1.5}}], "count": -1,
            "accessors": [{"byteOffset": 0, "count": 1, "bufferView": 0, "min": [-1.5]}]})"));
}

TEST(GltfSchema, NegativeByteOffsetFailsTheLoad) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.accessors = R"([{"bufferView": 0, "byteOffset": -12, "componentType": 5126, "count": 3,
                         "type": "VEC3"}])";
    expectFatal(doc, blob, "model.gltf: accessors[0].byteOffset: VALUE_NOT_IN_RANGE");
    doc = triangleDoc();
    doc.bufferViews = R"([{"buffer": 0, "byteOffset": -4, "byteLength": 36}])";
    expectFatal(doc, blob, "bufferViews[0].byteOffset: VALUE_NOT_IN_RANGE");
}

// ---------------------------------------------------------------------------------------------
// Accessors and buffer views.

TEST(GltfAccessorRules, OffsetAlignment) {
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

TEST(GltfAccessorRules, SparseOffsetAlignment) {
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

TEST(GltfAccessorRules, MinMaxAgainstTheData) {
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

TEST(GltfAccessorRules, InvalidFloat) {
    Blob blob;
    blob.floats({0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0});
    expectFatal(triangleDoc(), blob, "accessor 0: ACCESSOR_INVALID_FLOAT: element 2");
    Blob inf;
    inf.floats({0, 0, 0, std::numeric_limits<float>::infinity(), 0, 0, 0, 1, 0});
    expectFatal(triangleDoc(), inf, "accessor 0: ACCESSOR_INVALID_FLOAT: element 1");
}

TEST(GltfAccessorRules, UnalignedVertexData) {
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

TEST(GltfAccessorRules, IndicesWithStrideAndRestart) {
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

TEST(GltfAccessorRules, ExistingChecksCarryTheirCodes) {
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

// ---------------------------------------------------------------------------------------------
// Buffers.

TEST(GltfBufferRules, GlbBuffers) {
    // A second buffer without uri would silently share the BIN chunk.
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.glb = true;
    std::string json = replaceAll(doc.render(blob), R"("buffers": [{"byteLength": 36}])",
                                  R"("buffers": [{"byteLength": 36}, {"byteLength": 4}])");
    std::string error = glbError(makeGlb(json, blob.bytes()));
    EXPECT_NE(error.find("buffers[1]: BUFFER_MISSING_GLB_DATA"), std::string::npos) << error;

    // A BIN chunk more than 3 bytes longer than buffers[0].byteLength.
    const fs::path path = freshDir("bin_padding") / "model.glb";
    Doc small = triangleDoc();
    small.glb = true;
    small.bufferViews = R"([{"buffer": 0, "byteLength": 24}])";
    small.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"}])";
    small.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}])";
    Blob six;
    six.floats({0, 0, 0, 1, 0, 0});
    std::vector<uint8_t> bin = blob.bytes();  // 36 bytes for a 24-byte buffer
    writeBytes(path, makeGlb(small.render(six), bin));
    auto asset = loadGltf(path, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "buffers[0]: BUFFER_GLB_CHUNK_TOO_BIG: the BIN chunk is 36"))
        << allWarnings(*asset);
    GltfLimits strict;
    strict.strict = true;
    EXPECT_FALSE(loadGltf(path, &error, strict));
    EXPECT_NE(error.find("BUFFER_GLB_CHUNK_TOO_BIG"), std::string::npos) << error;
}

TEST(GltfBufferRules, DataUriAndByteLength) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.uri = "data:text/plain;base64," + blob.base64();
    expectRecoverable(doc, blob,
                      "buffers[0].uri: BUFFER_DATA_URI_MIME_TYPE_INVALID: 'data:text/plain'");
    doc.uri = "data:application/octet-stream;base64," + blob.base64().substr(0, 20);
    expectFatal(doc, blob, "BUFFER_BYTE_LENGTH_MISMATCH");
}

// ---------------------------------------------------------------------------------------------
// Meshes.

TEST(GltfMeshRules, TargetsAndWeights) {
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

TEST(GltfMeshRules, AttributeFormatAndCounts) {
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

TEST(GltfMeshRules, IndexOutOfBounds) {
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

// ---------------------------------------------------------------------------------------------
// Nodes and scenes: float32 range, TRS rules, the hierarchy.

TEST(GltfNodeRules, Float32Overflow) {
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

TEST(GltfNodeRules, MatrixAndTrs) {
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

TEST(GltfNodeRules, RotationUnitLength) {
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

TEST(GltfNodeRules, Hierarchy) {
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

// ---------------------------------------------------------------------------------------------
// Animations.

// The triangle, a two-target mesh on node 0, node 1 with a matrix, node 2 plain, and one
// animation over the accessors appended to the blob.
struct AnimationDoc {
    Blob blob = triangleBlob();
    std::string views;
    std::string accessors;
    int next = 1;

    int add(const char* type, std::initializer_list<float> values) {
        blob.pad4();
        const size_t offset = blob.size();
        blob.floats(values);
        const size_t components = std::string(type) == "SCALAR" ? 1
                                  : std::string(type) == "VEC4" ? 4
                                                                : 3;
        views += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                 R"(, "byteLength": )" + std::to_string(blob.size() - offset) + "}";
        accessors += R"(, {"bufferView": )" + std::to_string(next) +
                     R"(, "componentType": 5126, "count": )" +
                     std::to_string(values.size() / components) + R"(, "type": ")" + type + "\"}";
        return next++;
    }

    Doc doc(const std::string& samplers, const std::string& channels,
            const std::string& more = "") const {
        Doc d = triangleDoc();
        d.bufferViews = std::string("[") + kTriangleView + views + "]";
        d.accessors = std::string("[") + kTriangleAccessor + accessors + "]";
        d.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                         "targets": [{"POSITION": 0}, {"POSITION": 0}]}]},
                       {"primitives": [{"attributes": {"POSITION": 0}}]}])";
        d.nodes = R"([{"mesh": 0}, {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]},
                      {"mesh": 1}, {}])";
        d.scenes = R"([{"nodes": [0, 1, 2, 3]}])";
        d.more = R"(, "animations": [{"samplers": )" + samplers + R"(, "channels": )" + channels +
                 "}]" + more;
        return d;
    }
};

TEST(GltfAnimationRules, InvalidChannelsAreFatal) {
    AnimationDoc a;
    const int times = a.add("SCALAR", {0, 1});
    const int vectors = a.add("VEC3", {0, 0, 0, 1, 1, 1});
    const int weights = a.add("SCALAR", {0, 0, 1, 1});
    const std::string samplers = "[{\"input\": " + std::to_string(times) +
                                 ", \"output\": " + std::to_string(vectors) +
                                 "}, {\"input\": " + std::to_string(times) +
                                 ", \"output\": " + std::to_string(weights) + "}]";
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 2, "path": "color"}}])"),
                a.blob,
                "animations[0].channels[0].target.path: VALUE_NOT_IN_LIST: 'color' is not "
                "translation, rotation, scale or weights");
    // 'pointer' without KHR_animation_pointer in extensionsUsed is an unknown path too.
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 2, "path": "pointer"}}])"),
                a.blob, "VALUE_NOT_IN_LIST: 'pointer'");
    // Weights of a node whose mesh has no targets, and of a node without a mesh.
    expectFatal(
        a.doc(samplers, R"([{"sampler": 1, "target": {"node": 2, "path": "weights"}}])"), a.blob,
        "animations[0].channels[0].target: ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS: "
        "animates the weights of node 2, whose mesh 1 has no morph targets");
    expectFatal(a.doc(samplers, R"([{"sampler": 1, "target": {"node": 3, "path": "weights"}}])"),
                a.blob,
                "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS: animates the weights of "
                "node 3, which has no mesh");
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 1, "path": "scale"}}])"),
                a.blob, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX: animates the scale of node 1");
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}},
                                    {"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                a.blob, "animations[0].channels[1].target: ANIMATION_DUPLICATE_TARGETS: channel 0");
    // The valid channel loads.
    std::string error;
    EXPECT_TRUE(loadDoc("animation", a.doc(samplers, R"([{"sampler": 1, "target": {"node": 0,
                                                              "path": "weights"}}])"),
                        a.blob, &error))
        << error;
}

TEST(GltfAnimationRules, Samplers) {
    AnimationDoc a;
    const int times = a.add("SCALAR", {-1, 1});
    const int vectors = a.add("VEC3", {0, 0, 0, 1, 1, 1});
    const int rotations = a.add("VEC4", {0, 0, 0, 1, 0, 0, 0, 1.5f});
    const int zero = a.add("VEC4", {0, 0, 0, 1, 0, 0, 0, 0});
    const auto sampler = [&](int input, int output) {
        return "[{\"input\": " + std::to_string(input) + ", \"output\": " + std::to_string(output) +
               "}]";
    };
    expectRecoverable(a.doc(sampler(times, vectors),
                            R"([{"sampler": 0, "target": {"node": 2, "path": "translation"}}])"),
                      a.blob, "animation 0 sampler 0: ACCESSOR_ANIMATION_INPUT_NEGATIVE");
    const int positive = a.add("SCALAR", {0, 1});
    expectRecoverable(
        a.doc(sampler(positive, rotations),
              R"([{"sampler": 0, "target": {"node": 2, "path": "rotation"}}])"),
        a.blob,
        "animation 0 sampler 0: ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION: key 1 "
        "has length 1.5");
    expectFatal(a.doc(sampler(positive, zero),
                      R"([{"sampler": 0, "target": {"node": 2, "path": "rotation"}}])"),
                a.blob, "animation 0 sampler 0: ROTATION_NON_UNIT: key 1 is a zero quaternion");
    expectFatal(a.doc(sampler(vectors, vectors),
                      R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                a.blob, "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT");
    expectFatal(a.doc(sampler(positive, positive),
                      R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                a.blob, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT");
}

TEST(GltfAnimationRules, SamplerAccessorWithStride) {
    AnimationDoc a;
    const int times = a.add("SCALAR", {0, 1});
    const int vectors = a.add("VEC3", {0, 0, 0, 1, 1, 1});
    a.views = replaceAll(a.views, R"("byteLength": 8})", R"("byteLength": 8, "byteStride": 4})");
    expectRecoverable(a.doc("[{\"input\": " + std::to_string(times) +
                                ", \"output\": " + std::to_string(vectors) + "}]",
                            R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                      a.blob, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE");
}

// ---------------------------------------------------------------------------------------------
// Asset and extensions.

TEST(GltfAssetRules, VersionsAndExtensions) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    const fs::path path = freshDir("version") / "model.gltf";
    writeText(path, replaceAll(doc.render(blob), R"("version": "2.0")", R"("version": "3.0")"));
    std::string error;
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("asset.version: UNKNOWN_ASSET_MAJOR_VERSION"), std::string::npos) << error;

    const std::string minVersion = replaceAll(doc.render(blob), R"("version": "2.0")",
                                              R"("version": "2.0", "minVersion": "2.1")");
    writeText(path, minVersion);
    auto asset = loadGltf(path, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "asset.minVersion: ASSET_MIN_VERSION_GREATER_THAN_VERSION"))
        << allWarnings(*asset);

    doc.more = R"(, "extensionsRequired": ["KHR_mesh_quantization"])";
    expectRecoverable(doc, blob, "extensionsRequired: UNUSED_EXTENSION_REQUIRED");
}

TEST(GltfStrict, CleanFilesLoadUnderStrict) {
    GltfLimits strict;
    strict.strict = true;
    std::string error;
    EXPECT_TRUE(loadDoc("strict", triangleDoc(), triangleBlob(), &error, strict)) << error;
}

}  // namespace
}  // namespace morph::io
