#include "io/glb_container.h"

#include "io/messages.h"

namespace morph::io {
namespace {

constexpr uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

uint32_t readU32(std::string_view bytes, size_t offset) {
    uint32_t value = 0;
    for (size_t i = 0; i < 4; ++i) {
        value |= uint32_t{static_cast<unsigned char>(bytes[offset + i])} << (8 * i);
    }
    return value;
}

void appendU32(std::string* out, uint32_t value) {
    for (int i = 0; i < 4; ++i) {
        out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
    }
}

// A chunk type for messages: its four bytes when printable ("JSON", "BIN"), else hex.
std::string typeName(uint32_t type) {
    std::string text;
    bool printable = true;
    for (int i = 0; i < 4; ++i) {
        const auto c = static_cast<unsigned char>((type >> (8 * i)) & 0xff);
        if (c == 0 && i == 3) {
            break;  // "BIN\0"
        }
        if (c < 0x20 || c > 0x7e) {
            printable = false;
        }
        text += static_cast<char>(c);
    }
    if (printable) {
        return "'" + text + "'";
    }
    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex = "0x";
    for (int shift = 28; shift >= 0; shift -= 4) {
        hex += kHex[(type >> shift) & 0xf];
    }
    return hex;
}

}  // namespace

std::optional<GlbChunks> readGlbContainer(std::string_view bytes, std::string* error) {
    const auto fail = [error](const std::string& where, const char* code,
                              const std::string& problem) {
        *error = where + ": " + code + ": " + problem;
        return std::nullopt;
    };
    if (bytes.size() < kGlbHeaderBytes) {
        return fail("GLB header", "GLB_UNEXPECTED_END_OF_HEADER",
                    "the file is " + str(bytes.size()) + " bytes, shorter than the " +
                        str(kGlbHeaderBytes) + "-byte header");
    }
    const uint32_t magic = readU32(bytes, 0);
    if (magic != kMagic) {
        return fail("GLB header", "GLB_INVALID_MAGIC", "the magic is not 'glTF'");
    }
    const uint32_t version = readU32(bytes, 4);
    if (version != 2) {
        // 1 was glTF 1.0's KHR_binary_glTF, with a different layout.
        return fail("GLB header", "GLB_INVALID_VERSION",
                    "container version " + str(version) + " is not 2");
    }
    const uint32_t length = readU32(bytes, 8);
    if (length < kGlbHeaderBytes + kGlbChunkHeaderBytes) {
        return fail(
            "GLB header", "GLB_LENGTH_TOO_SMALL",
            "the declared length " + str(length) + " cannot hold the header and the JSON chunk");
    }
    // Either way round the file is not what its header describes: cut short, or followed by
    // bytes that no chunk accounts for.
    if (length != bytes.size()) {
        return fail("GLB header", "GLB_LENGTH_MISMATCH",
                    "the declared length is " + str(length) + " but the file is " +
                        str(bytes.size()) + " bytes");
    }

    GlbChunks chunks;
    bool haveJson = false;  // chunk 0, or the loop has returned
    bool haveBin = false;
    size_t index = 0;
    for (size_t offset = kGlbHeaderBytes; offset < length; ++index) {
        const std::string where = "GLB chunk " + str(index) + " at byte " + str(offset);
        if (length - offset < kGlbChunkHeaderBytes) {
            return fail(where, "GLB_UNEXPECTED_END_OF_CHUNK_HEADER",
                        "only " + str(length - offset) + " bytes are left for the " +
                            str(kGlbChunkHeaderBytes) + "-byte chunk header");
        }
        const uint32_t chunkLength = readU32(bytes, offset);
        const uint32_t type = readU32(bytes, offset + 4);
        const size_t dataOffset = offset + kGlbChunkHeaderBytes;
        if (chunkLength > length - dataOffset) {
            return fail(where, "GLB_CHUNK_TOO_BIG",
                        typeName(type) + " chunk of " + str(chunkLength) +
                            " bytes does not fit the " + str(length - dataOffset) +
                            " bytes left in the file");
        }
        if (chunkLength % 4 != 0) {
            return fail(
                where, "GLB_CHUNK_LENGTH_UNALIGNED",
                typeName(type) + " chunk length " + str(chunkLength) + " is not a multiple of 4");
        }
        const std::string_view data = bytes.substr(dataOffset, chunkLength);
        if (index == 0 && type != kChunkJson) {
            return fail(where, "GLB_UNEXPECTED_FIRST_CHUNK",
                        "the first chunk must be JSON, not " + typeName(type));
        }
        if (type == kChunkJson) {
            if (haveJson) {
                return fail(where, "GLB_DUPLICATE_CHUNK", "a second JSON chunk");
            }
            if (chunkLength == 0) {
                return fail(where, "GLB_EMPTY_CHUNK", "the JSON chunk is empty");
            }
            haveJson = true;
            chunks.json = data;
            chunks.jsonOffset = dataOffset;
        } else if (type == kChunkBin) {
            if (haveBin) {
                return fail(where, "GLB_DUPLICATE_CHUNK", "a second BIN chunk");
            }
            if (index != 1) {
                return fail(where, "GLB_UNEXPECTED_BIN_CHUNK",
                            "the BIN chunk must come right after the JSON chunk");
            }
            haveBin = true;
            if (chunkLength == 0) {
                // The spec says an empty BIN chunk SHOULD be omitted; it holds nothing, so it
                // is read as omitted.
                chunks.canonical = false;
            } else {
                chunks.bin = data;
            }
        } else {
            // §4.4.3.1: "Client implementations MUST ignore chunks with unknown types".
            chunks.warnings.push_back(where + ": GLB_UNKNOWN_CHUNK_TYPE: " + typeName(type) +
                                      " chunk of " + str(chunkLength) + " bytes; skipped");
            chunks.canonical = false;
        }
        offset = dataOffset + chunkLength;
    }
    // length >= 20, so chunk 0 was read, and it can only have been the JSON chunk.
    return chunks;
}

std::string packGlb(std::string_view json, std::optional<std::string_view> bin) {
    const size_t jsonPadded = (json.size() + 3) / 4 * 4;
    const size_t binPadded = bin ? (bin->size() + 3) / 4 * 4 : 0;
    const size_t total = kGlbHeaderBytes + kGlbChunkHeaderBytes + jsonPadded +
                         (bin ? kGlbChunkHeaderBytes + binPadded : 0);
    std::string out;
    out.reserve(total);
    appendU32(&out, kMagic);
    appendU32(&out, 2);
    appendU32(&out, static_cast<uint32_t>(total));
    appendU32(&out, static_cast<uint32_t>(jsonPadded));
    appendU32(&out, kChunkJson);
    out += json;
    out.append(jsonPadded - json.size(), ' ');
    if (bin) {
        appendU32(&out, static_cast<uint32_t>(binPadded));
        appendU32(&out, kChunkBin);
        out += *bin;
        out.append(binPadded - bin->size(), '\0');
    }
    return out;
}

}  // namespace morph::io
