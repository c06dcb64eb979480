// The glTF test builder shared by the loader's tests: little-endian blobs, documents with one
// JSON member per top-level property, hand-packed GLBs, one folder per test.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "io/gltf_loader.h"

namespace morph::io::gltf_test {

namespace fs = std::filesystem;

inline constexpr int kByte = 5120;
inline constexpr int kUnsignedByte = 5121;
inline constexpr int kShort = 5122;
inline constexpr int kUnsignedShort = 5123;
inline constexpr int kUnsignedInt = 5125;
inline constexpr int kFloat = 5126;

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
        switch (componentType) {
            case kByte:
                putLe(static_cast<uint8_t>(static_cast<int8_t>(value)), 1);
                break;
            case kUnsignedByte:
                putLe(static_cast<uint8_t>(value), 1);
                break;
            case kShort:
                putLe(static_cast<uint16_t>(static_cast<int16_t>(value)), 2);
                break;
            case kUnsignedShort:
                putLe(static_cast<uint16_t>(value), 2);
                break;
            case kUnsignedInt:
                putLe(static_cast<uint32_t>(value), 4);
                break;
            default: {
                const auto f = static_cast<float>(value);
                uint32_t bits = 0;
                std::memcpy(&bits, &f, 4);
                putLe(bits, 4);
                break;
            }
        }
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

    std::string dataUri() const { return "data:application/octet-stream;base64," + base64(); }

    std::string base64() const {
        static constexpr char kAlphabet[] =
            "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        std::string out;
        for (size_t i = 0; i < mBytes.size(); i += 3) {
            const uint32_t b0 = mBytes[i];
            const uint32_t b1 = i + 1 < mBytes.size() ? mBytes[i + 1] : 0;
            const uint32_t b2 = i + 2 < mBytes.size() ? mBytes[i + 2] : 0;
            const uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
            out += kAlphabet[(triple >> 18) & 63];
            out += kAlphabet[(triple >> 12) & 63];
            out += i + 1 < mBytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
            out += i + 2 < mBytes.size() ? kAlphabet[triple & 63] : '=';
        }
        return out;
    }

private:
    void putLe(uint32_t value, int size) {
        for (int i = 0; i < size; ++i) {
            mBytes.push_back(static_cast<uint8_t>(value >> (8 * i)));
        }
    }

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

// Packs JSON and BIN chunks into a GLB (glTF 2.0 spec §4.3): 12-byte header, then chunks of
// length, type and data, each padded to 4 bytes (JSON with spaces, BIN with zeros).
inline std::vector<uint8_t> makeGlb(std::string json, std::vector<uint8_t> bin) {
    while (json.size() % 4 != 0) {
        json += ' ';
    }
    while (bin.size() % 4 != 0) {
        bin.push_back(0);
    }
    std::vector<uint8_t> out;
    const auto u32 = [&out](uint32_t v) {
        for (int i = 0; i < 4; ++i) {
            out.push_back(static_cast<uint8_t>(v >> (8 * i)));
        }
    };
    const auto total =
        static_cast<uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size()));
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(total);
    u32(static_cast<uint32_t>(json.size()));
    u32(0x4E4F534A);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    if (!bin.empty()) {
        u32(static_cast<uint32_t>(bin.size()));
        u32(0x004E4942);  // "BIN\0"
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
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
