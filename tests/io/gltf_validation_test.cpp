// Hostile and malformed glTF before the object kinds: the JSON nesting bound, the GLB container
// and its buffers, the schema's integer rules, one test per row of the table in docs/GLTF.md
// (the rows of each object kind are tested in its own file: gltf_accessors_test.cpp, ...). Each
// test builds its file with the shared builder (io/gltf_builder.h); the expected message carries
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

std::vector<uint8_t> bytesOf(const std::string& text) {
    return std::vector<uint8_t>(text.begin(), text.end());
}

// ---------------------------------------------------------------------------------------------
// JSON nesting (INVALID_JSON).

TEST(JsonDepth, countsLevelsAndNamesTheFirstTooDeep) {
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

TEST(JsonDepth, leavesSyntaxErrorsToTheParser) {
    EXPECT_FALSE(findJsonTooDeep("{\"a\": [1, 2", 8));
    EXPECT_FALSE(findJsonTooDeep("not json", 8));
    // A syntax error after the violation does not hide it.
    EXPECT_TRUE(findJsonTooDeep("[[[[ oops", 2));
}

TEST(JsonDepth, longPathsAreCut) {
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

TEST(GltfJson, deepNestingInExtrasIsAnErrorNotACrash) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}}], "extras": )" +
                 deepArrays(100000) + "}]";
    expectFatal(doc, blob, "meshes[0].extras[0][0]");
    expectFatal(doc, blob, ": INVALID_JSON: nested more than 64 levels deep (at byte ");
}

TEST(GltfJson, deepNestingAnywhereIsAnError) {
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

TEST(GltfJson, nestingLimitIsALimit) {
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

TEST(GltfJson, deepNestingInTheGlbJsonChunk) {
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

TEST(GltfJson, syntaxErrorsCarryTheCode) {
    const fs::path path = freshDir("syntax") / "model.gltf";
    writeText(path, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ oops ]}");
    std::string error;
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("INVALID_JSON"), std::string::npos) << error;
    writeText(path, "[1, 2, 3]");
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("INVALID_JSON"), std::string::npos) << error;
}

TEST(GltfAsset, missingAssetIsUndefinedProperty) {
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

TEST(GlbContainer, canonicalFileLoads) {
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

TEST(GlbContainer, headerCodes) {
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

TEST(GlbContainer, lengthMustBeTheFileSize) {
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

TEST(GlbContainer, chunkCodes) {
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

TEST(GlbContainer, unknownChunksAfterBinAreSkipped) {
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

TEST(GlbContainer, emptyBinChunkIsReadAsOmitted) {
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

TEST(GlbContainer, binChunkShorterThanTheBuffer) {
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

TEST(GltfSchema, negativeAndFractionalValuesAreErrors) {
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

TEST(GltfSchema, negativeByteOffsetFailsTheLoad) {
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
// Buffers.

TEST(GltfBufferRules, glbBuffers) {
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

TEST(GltfBufferRules, dataUriAndByteLength) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.uri = "data:text/plain;base64," + blob.base64();
    expectRecoverable(doc, blob,
                      "buffers[0].uri: BUFFER_DATA_URI_MIME_TYPE_INVALID: 'data:text/plain'");
    doc.uri = "data:application/octet-stream;base64," + blob.base64().substr(0, 20);
    expectFatal(doc, blob, "BUFFER_BYTE_LENGTH_MISMATCH");
}

}  // namespace
}  // namespace morph::io
