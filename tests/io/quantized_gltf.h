// Generated KHR_mesh_quantization files for the tests of quantized targets (the loader's decode,
// the 16-bit store on every path): a strip of triangles whose targets store POSITION and NORMAL
// deltas as BYTE or SHORT codes, normalized or not, with the extreme codes (-32768 / -128 among
// them) at known vertices.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "io/gltf_builder.h"

namespace morph::io::gltf_test {

// One target's accessors: componentType 0 leaves that attribute out of the target; kFloat
// stores the decoded values as floats instead of codes.
struct QuantizedTargetSpec {
    int positionType = kShort;
    bool positionNormalized = true;
    int normalType = kByte;
    bool normalNormalized = true;
    bool sparseVertices = false;  // moves every fifth vertex only (stored sparse on the GPU)
};

struct QuantizedGltf {
    Doc doc;
    Blob blob;
    // Per target, per vertex, xyz: the codes written (zero where the target stores none).
    std::vector<std::vector<int>> positionCodes;
    std::vector<std::vector<int>> normalCodes;
};

inline int minCode(int componentType) {
    return componentType == kByte ? -128 : componentType == kShort ? -32768 : 0;
}
inline int maxCode(int componentType) {
    return componentType == kByte ? 127 : componentType == kShort ? 32767 : 255;
}

// The glTF formula for one component (glTF 2.0 §3.11): normalized signed max(c / max, -1),
// unsigned c / max; unnormalized c.
inline double gltfDecoded(int code, int componentType, bool normalized) {
    if (!normalized) {
        return code;
    }
    return std::max(static_cast<double>(code) / maxCode(componentType), -1.0);
}

// Vertex 0 of every moving target holds (min, max, 0) codes, vertex 1 (min + 1, -max, 1); the
// rest are random over the full range.
inline QuantizedGltf quantizedGltf(uint32_t triangles,
                                   const std::vector<QuantizedTargetSpec>& specs, uint32_t seed) {
    QuantizedGltf out;
    const uint32_t vertexCount = 3 * triangles;
    std::mt19937 rng(seed);
    std::string views;
    std::string accessors;
    uint32_t accessorCount = 0;
    // One view per accessor; elements padded to 4 bytes (glTF's vertex attribute alignment).
    auto addAccessor = [&](int componentType, bool normalized, const std::vector<double>& values) {
        out.blob.pad4();
        const size_t offset = out.blob.size();
        const int size = componentType == kShort ? 2 : componentType == kFloat ? 4 : 1;
        const uint32_t stride = (3 * size + 3) / 4 * 4;
        double lo[3] = {1e300, 1e300, 1e300};
        double hi[3] = {-1e300, -1e300, -1e300};
        for (uint32_t v = 0; v < vertexCount; ++v) {
            for (int c = 0; c < 3; ++c) {
                const double value = values[3 * v + c];
                out.blob.put(componentType, value);
                lo[c] = std::min(lo[c], value);
                hi[c] = std::max(hi[c], value);
            }
            for (uint32_t pad = 3 * size; pad < stride; ++pad) {
                out.blob.put(kUnsignedByte, 0);
            }
        }
        // Bounds as the stored values: floats to 9 digits (they read back as the same float).
        auto list = [componentType](const double* v) {
            std::string text = "[";
            for (int c = 0; c < 3; ++c) {
                char number[32];
                std::snprintf(
                    number, sizeof(number), "%.9g",
                    componentType == kFloat ? static_cast<double>(static_cast<float>(v[c])) : v[c]);
                text += std::string(c == 0 ? "" : ", ") + number;
            }
            return text + "]";
        };
        views += std::string(views.empty() ? "" : ", ") + R"({"buffer": 0, "byteOffset": )" +
                 std::to_string(offset) + R"(, "byteLength": )" +
                 std::to_string(stride * vertexCount) + R"(, "byteStride": )" +
                 std::to_string(stride) + "}";
        accessors += std::string(accessors.empty() ? "" : ", ") + R"({"bufferView": )" +
                     std::to_string(accessorCount) + R"(, "componentType": )" +
                     std::to_string(componentType) + (normalized ? R"(, "normalized": true)" : "") +
                     R"(, "count": )" + std::to_string(vertexCount) +
                     R"(, "type": "VEC3", "min": )" + list(lo) + R"(, "max": )" + list(hi) + "}";
        return accessorCount++;
    };
    std::vector<double> positions(3 * vertexCount);
    std::vector<double> normals(3 * vertexCount);
    for (uint32_t v = 0; v < vertexCount; ++v) {
        const uint32_t corner = v % 3;
        positions[3 * v] = 0.25 * (v / 3) + (corner == 1 ? 0.2 : 0.0);
        positions[3 * v + 1] = corner == 2 ? 0.2 : 0.0;
        positions[3 * v + 2] = 0.0;
        normals[3 * v + 2] = 1.0;
    }
    const uint32_t position = addAccessor(kFloat, false, positions);
    const uint32_t normal = addAccessor(kFloat, false, normals);
    std::string targets;
    for (size_t k = 0; k < specs.size(); ++k) {
        const QuantizedTargetSpec& spec = specs[k];
        std::string target;
        for (const bool isPosition : {true, false}) {
            const int type = isPosition ? spec.positionType : spec.normalType;
            const bool normalized = isPosition ? spec.positionNormalized : spec.normalNormalized;
            std::vector<int> codes(3 * vertexCount, 0);
            if (type != 0) {
                const int codeType = type == kFloat ? kShort : type;
                std::uniform_int_distribution<int> code(minCode(codeType), maxCode(codeType));
                for (uint32_t v = 0; v < vertexCount; ++v) {
                    if (spec.sparseVertices && v % 5 != 0) {
                        continue;
                    }
                    for (int c = 0; c < 3; ++c) {
                        codes[3 * v + c] = code(rng);
                    }
                }
                const int lo = minCode(codeType);
                const int hi = maxCode(codeType);
                const int extremes[6] = {lo, hi, 0, lo + 1, -hi, 1};
                for (int i = 0; i < 6; ++i) {
                    codes[i] = extremes[i];
                }
                std::vector<double> values(codes.begin(), codes.end());
                if (type == kFloat) {
                    for (double& value : values) {
                        value = gltfDecoded(static_cast<int>(value), kShort, normalized);
                    }
                }
                const uint32_t accessor = addAccessor(type, normalized && type != kFloat, values);
                target += std::string(target.empty() ? "" : ", ") + "\"" +
                          (isPosition ? "POSITION" : "NORMAL") + "\": " + std::to_string(accessor);
            }
            (isPosition ? out.positionCodes : out.normalCodes).push_back(codes);
        }
        targets += std::string(targets.empty() ? "" : ", ") + "{" + target + "}";
    }
    out.doc.bufferViews = "[" + views + "]";
    out.doc.accessors = "[" + accessors + "]";
    out.doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": )" + std::to_string(position) +
                     R"(, "NORMAL": )" + std::to_string(normal) + R"(}, "targets": [)" + targets +
                     "]}]}]";
    out.doc.more =
        R"(, "extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"])";
    return out;
}

}  // namespace morph::io::gltf_test
