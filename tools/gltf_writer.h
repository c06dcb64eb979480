// The one glTF writer for the tests (tests/io/gltf_builder.h) and the asset generator
// (tools/make_gltf_assets.cpp): buffer bytes, data: URIs and GLB containers. Each caller builds its
// JSON its own way (strings in the tests, so that a test can write what no JSON library would;
// ordered_json in the generator); the bytes around it are written here, once. The GLB container is
// io::packGlb, the same code the loader uses to hand tinygltf a canonical container.
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/glb_container.h"

namespace morph::gltf_writer {

// Component types, glTF 2.0 spec §3.6.2.2.
inline constexpr int kByte = 5120;
inline constexpr int kUnsignedByte = 5121;
inline constexpr int kShort = 5122;
inline constexpr int kUnsignedShort = 5123;
inline constexpr int kUnsignedInt = 5125;
inline constexpr int kFloat = 5126;

inline void appendLittleEndian(std::vector<uint8_t>& out, uint64_t bits, int sizeInBytes) {
    for (int i = 0; i < sizeInBytes; ++i) {
        out.push_back(static_cast<uint8_t>((bits >> (8 * i)) & 0xffu));
    }
}

// One component, little-endian (§3.6.2.2): integer types as the two's complement of the value
// (callers pass integral values) truncated to the component size; FLOAT, and any number that is
// not a glTF 2.0 integer type (so a test can write a file with INT or DOUBLE components), as the
// IEEE bits of the value rounded to float.
inline void appendComponent(std::vector<uint8_t>& out, int componentType, double value) {
    int sizeInBytes = 0;
    switch (componentType) {
        case kByte:
        case kUnsignedByte:
            sizeInBytes = 1;
            break;
        case kShort:
        case kUnsignedShort:
            sizeInBytes = 2;
            break;
        case kUnsignedInt:
            sizeInBytes = 4;
            break;
        default:
            appendLittleEndian(out, std::bit_cast<uint32_t>(static_cast<float>(value)), 4);
            return;
    }
    appendLittleEndian(out, static_cast<uint64_t>(static_cast<int64_t>(value)), sizeInBytes);
}

// RFC 4648 §4 base64, with '=' padding.
inline std::string base64(std::span<const uint8_t> data) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((data.size() + 2) / 3 * 4);
    for (size_t i = 0; i < data.size(); i += 3) {
        const size_t left = data.size() - i;
        uint32_t chunk = static_cast<uint32_t>(data[i]) << 16;
        if (left > 1) {
            chunk |= static_cast<uint32_t>(data[i + 1]) << 8;
        }
        if (left > 2) {
            chunk |= data[i + 2];
        }
        out.push_back(kAlphabet[(chunk >> 18) & 63u]);
        out.push_back(kAlphabet[(chunk >> 12) & 63u]);
        out.push_back(left > 1 ? kAlphabet[(chunk >> 6) & 63u] : '=');
        out.push_back(left > 2 ? kAlphabet[chunk & 63u] : '=');
    }
    return out;
}

// A buffer embedded as a data: URI of the media type §5.10 names for buffers.
inline std::string dataUri(std::span<const uint8_t> data) {
    return "data:application/octet-stream;base64," + base64(data);
}

// A GLB (§4.4): header, the JSON chunk padded with spaces and, when `bin` is not empty, the BIN
// chunk padded with zeros.
inline std::string glb(std::string_view json, std::span<const uint8_t> bin) {
    std::optional<std::string_view> binChunk;
    if (!bin.empty()) {
        binChunk = std::string_view(reinterpret_cast<const char*>(bin.data()), bin.size());
    }
    return io::packGlb(json, binChunk);
}

}  // namespace morph::gltf_writer
