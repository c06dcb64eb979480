// The glTF test builder shared by the loader's tests: little-endian blobs, documents with one
// JSON member per top-level property, GLBs, one folder per test. The bytes are written by the
// writer the asset generator uses too (tools/gltf_writer.h).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "io/gltf_loader.h"
#include "tools/gltf_writer.h"

namespace morph::io::gltf_test {

namespace fs = std::filesystem;

using gltf_writer::kByte;
using gltf_writer::kFloat;
using gltf_writer::kShort;
using gltf_writer::kUnsignedByte;
using gltf_writer::kUnsignedInt;
using gltf_writer::kUnsignedShort;

// ---------------------------------------------------------------------------------------------
// Building files.

// Little-endian binary data for a glTF buffer.
class Blob {
public:
    size_t size() const { return mBytes.size(); }
    const std::vector<uint8_t>& bytes() const { return mBytes; }

    // Appends one component of `componentType`; returns its offset.
    size_t put(int componentType, double value) {
        const size_t offset = mBytes.size();
        gltf_writer::appendComponent(mBytes, componentType, value);
        return offset;
    }

    size_t floats(std::initializer_list<float> values) {
        const size_t offset = mBytes.size();
        for (float v : values) {
            put(kFloat, v);
        }
        return offset;
    }

    size_t ints(int componentType, std::initializer_list<double> values) {
        const size_t offset = mBytes.size();
        for (double v : values) {
            put(componentType, v);
        }
        return offset;
    }

    void pad4() {
        while (mBytes.size() % 4 != 0) {
            mBytes.push_back(0);
        }
    }

    std::string dataUri() const { return gltf_writer::dataUri(mBytes); }

    std::string base64() const { return gltf_writer::base64(mBytes); }

private:
    std::vector<uint8_t> mBytes;
};

inline std::string replaceAll(std::string text, const std::string& key, const std::string& value) {
    for (size_t at = text.find(key); at != std::string::npos;
         at = text.find(key, at + value.size())) {
        text.replace(at, key.size(), value);
    }
    return text;
}

// A glTF document; each member is the JSON of that top-level property.
struct Doc {
    std::string bufferViews = "[]";
    std::string accessors = "[]";
    std::string meshes = "[]";
    std::string nodes = R"([{"mesh": 0}])";
    std::string scenes = R"([{"nodes": [0]}])";
    std::string more;  // further top-level members, each starting with a comma
    std::string uri;   // buffer URI; empty: the blob as a data: URI
    bool glb = false;  // buffer 0 is the GLB BIN chunk (no uri)

    std::string render(const Blob& blob) const {
        std::string text = R"({"asset": {"version": "2.0"})";
        if (blob.size() > 0) {
            text += R"(, "buffers": [{"byteLength": )" + std::to_string(blob.size());
            if (!glb) {
                text += R"(, "uri": ")" + (uri.empty() ? blob.dataUri() : uri) + "\"";
            }
            text += "}]";
        }
        text += ", \"bufferViews\": " + bufferViews + ", \"accessors\": " + accessors +
                ", \"meshes\": " + meshes + ", \"nodes\": " + nodes + ", \"scenes\": " + scenes +
                ", \"scene\": 0" + more + "}";
        return text;
    }
};

// One folder per test: ctest runs the tests of this binary as parallel processes, and two tests
// writing the same <name>/model.gltf at once would read each other's documents.
inline fs::path testRoot() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info == nullptr ? std::string("no_test")
                                       : std::string(info->test_suite_name()) + "." + info->name();
    std::replace(test.begin(), test.end(), '/', '_');  // parameterized test names
    return fs::path(::testing::TempDir()) / "vkmorph_gltf_loader_test" / test;
}

inline fs::path freshDir(const std::string& name) {
    const fs::path dir = testRoot() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

inline void writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

inline void writeText(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

inline std::vector<uint8_t> readBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Writes the document as <name>/model.gltf and loads it.
inline std::optional<Asset> loadDoc(const std::string& name, const Doc& doc, const Blob& blob,
                                    std::string* error, const GltfLimits& limits = {}) {
    const fs::path path = freshDir(name) / "model.gltf";
    writeText(path, doc.render(blob));
    return loadGltf(path, error, limits);
}

// A GLB of the JSON and, when not empty, the BIN chunk (glTF 2.0 spec §4.4).
inline std::vector<uint8_t> makeGlb(const std::string& json, const std::vector<uint8_t>& bin) {
    const std::string bytes = gltf_writer::glb(json, bin);
    return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

inline bool hasWarning(const Asset& asset, const std::string& text) {
    return std::any_of(asset.warnings.begin(), asset.warnings.end(),
                       [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

inline std::string allWarnings(const Asset& asset) {
    std::string text;
    for (const std::string& w : asset.warnings) {
        text += w + "\n";
    }
    return text;
}

// Loads `doc` and expects a fatal error whose message contains `expected` (location and code).
inline void expectFatal(const Doc& doc, const Blob& blob, const std::string& expected,
                        const GltfLimits& limits = {}) {
    std::string error;
    const auto asset = loadDoc("fatal", doc, blob, &error, limits);
    EXPECT_FALSE(asset) << "loaded; expected: " << expected;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

// Loads `doc` and expects a warning containing `expected`; with strict, the same text is fatal.
inline void expectRecoverable(const Doc& doc, const Blob& blob, const std::string& expected) {
    std::string error;
    const auto asset = loadDoc("recoverable", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, expected)) << allWarnings(*asset);
    GltfLimits strict;
    strict.strict = true;
    expectFatal(doc, blob, expected, strict);
}

inline void expectVec3(const glm::vec3& v, float x, float y, float z, float tolerance = 1e-6f) {
    EXPECT_NEAR(v.x, x, tolerance);
    EXPECT_NEAR(v.y, y, tolerance);
    EXPECT_NEAR(v.z, z, tolerance);
}

// One triangle, three float VEC3 positions in buffer view 0 (36 bytes): the base most tests
// extend.
inline Blob triangleBlob() {
    Blob blob;
    blob.floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
    return blob;
}

inline constexpr const char* kTriangleView = R"({"buffer": 0, "byteOffset": 0, "byteLength": 36})";
inline constexpr const char* kTriangleAccessor =
    R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"})";

inline Doc triangleDoc() {
    Doc doc;
    doc.bufferViews = std::string("[") + kTriangleView + "]";
    doc.accessors = std::string("[") + kTriangleAccessor + "]";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}}]}])";
    return doc;
}

}  // namespace morph::io::gltf_test
