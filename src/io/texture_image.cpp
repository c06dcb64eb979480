#include "io/texture_image.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include <zlib.h>

#include "io/input_limits.h"
#include "io/messages.h"

// stb_image's decoders, PNG and JPEG only, compiled into this translation unit alone and static
// (STB_IMAGE_STATIC), so they neither clash with Debian's libstb (image_io.cpp reads PNG
// references through it) nor give a hostile file the BMP, GIF, PSD, ... parsers to attack.
// Memory only: no stdio.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_NO_LINEAR
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace morph::io {
namespace {

constexpr std::array<uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::array<uint8_t, 3> kJpegSignature = {0xff, 0xd8, 0xff};  // SOI, then a marker

enum class Format { Png, Jpeg, Unknown };

Format formatOf(std::span<const uint8_t> bytes) {
    if (bytes.size() >= kPngSignature.size() &&
        std::memcmp(bytes.data(), kPngSignature.data(), kPngSignature.size()) == 0) {
        return Format::Png;
    }
    if (bytes.size() >= kJpegSignature.size() &&
        std::memcmp(bytes.data(), kJpegSignature.data(), kJpegSignature.size()) == 0) {
        return Format::Jpeg;
    }
    return Format::Unknown;
}

uint32_t bigEndian32(const uint8_t* p) {
    return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | uint32_t{p[3]};
}

std::string chunkName(const uint8_t* type) {
    return quote(std::string_view(reinterpret_cast<const char*>(type), 4));
}

// stb_image skips the chunks' CRCs and reads missing bytes as zeros, so a damaged or cut PNG
// could decode to garbage. PNG (ISO 15948 §5.3): signature, then chunks of length (4 bytes,
// big-endian, < 2^31), type (4), data, CRC-32 of type and data (4), ending with IEND.
bool checkPngChunks(std::span<const uint8_t> bytes, std::string* problem) {
    size_t at = kPngSignature.size();
    while (true) {
        if (bytes.size() - at < 12) {
            *problem = "truncated PNG: it ends after " + str(bytes.size()) +
                       " bytes, before the IEND chunk";
            return false;
        }
        const uint32_t length = bigEndian32(bytes.data() + at);
        const uint8_t* type = bytes.data() + at + 4;
        if (length > 0x7fffffffu || bytes.size() - at - 12 < length) {
            *problem = "truncated PNG: chunk " + chunkName(type) + " at byte " + str(at) +
                       " claims " + str(length) + " bytes, more than the " +
                       str(bytes.size() - at - 12) + " left";
            return false;
        }
        const uLong crc = crc32(crc32(0L, Z_NULL, 0), type, static_cast<uInt>(length) + 4);
        if (crc != bigEndian32(type + 4 + length)) {
            *problem = "corrupt PNG: chunk " + chunkName(type) + " at byte " + str(at) +
                       " fails its CRC check";
            return false;
        }
        if (std::memcmp(type, "IEND", 4) == 0) {
            return true;
        }
        at += size_t{length} + 12;
    }
}

// stb_image pads a cut JPEG's entropy-coded data with zeros and reports success. Every JPEG ends
// with EOI (FF D9) after its last scan (SOS, FF DA); inside the entropy-coded data FF is
// always followed by 00 or a restart marker, so neither pair appears there by chance. An
// EXIF thumbnail has its own SOS and EOI, before the main image's.
bool checkJpegEnd(std::span<const uint8_t> bytes, std::string* problem) {
    size_t lastScan = 0;
    bool endAfterScan = false;
    for (size_t i = 0; i + 1 < bytes.size(); ++i) {
        if (bytes[i] != 0xff) {
            continue;
        }
        if (bytes[i + 1] == 0xda) {
            lastScan = i;
            endAfterScan = false;
        } else if (bytes[i + 1] == 0xd9 && lastScan != 0) {
            endAfterScan = true;
        }
    }
    if (lastScan == 0) {
        *problem = "corrupt JPEG: no scan (SOS marker) in its " + str(bytes.size()) + " bytes";
        return false;
    }
    if (!endAfterScan) {
        *problem = "truncated JPEG: no end-of-image marker after the scan at byte " + str(lastScan);
        return false;
    }
    return true;
}

}  // namespace

std::optional<Image> decodeTextureImage(std::span<const uint8_t> bytes, std::string_view mimeType,
                                        std::string* problem) {
    if (!mimeType.empty() && mimeType != "image/png" && mimeType != "image/jpeg") {
        *problem = "mimeType " + quote(mimeType) + " is not image/png or image/jpeg";
        return std::nullopt;
    }
    const Format format = formatOf(bytes);
    if (format == Format::Unknown) {
        *problem = "not a PNG or JPEG (it starts with " +
                   quote(std::string_view(reinterpret_cast<const char*>(bytes.data()),
                                          std::min<size_t>(bytes.size(), 8))) +
                   ")";
        return std::nullopt;
    }
    const char* formatName = format == Format::Png ? "PNG" : "JPEG";
    if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
        *problem = std::string(formatName) + " of " + str(bytes.size()) +
                   " bytes, more than the decoder takes";
        return std::nullopt;
    }
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int length = static_cast<int>(bytes.size());
    // The header alone: the stated size is checked before decoding allocates for it. A PNG's
    // comes from its IHDR chunk (signature, length, "IHDR", width, height; big-endian), read
    // here because stb_image's header scan refuses images over 2^30 bytes as "unknown image
    // type" instead of saying how big they are.
    uint64_t w = 0;
    uint64_t h = 0;
    if (format == Format::Png && bytes.size() >= 24 &&
        std::memcmp(bytes.data() + 12, "IHDR", 4) == 0) {
        w = bigEndian32(bytes.data() + 16);
        h = bigEndian32(bytes.data() + 20);
    } else {
        int width = 0;
        int height = 0;
        int channels = 0;
        if (stbi_info_from_memory(data, length, &width, &height, &channels) == 0) {
            *problem = std::string("corrupt ") + formatName + ": " + stbi_failure_reason();
            return std::nullopt;
        }
        w = static_cast<uint64_t>(std::max(width, 0));
        h = static_cast<uint64_t>(std::max(height, 0));
    }
    if (w == 0 || h == 0) {
        *problem = std::string("corrupt ") + formatName + ": it states a size of " + str(w) +
                   " x " + str(h) + " pixels";
        return std::nullopt;
    }
    if (w > texture_limits::kMaxSide || h > texture_limits::kMaxSide ||
        w * h > texture_limits::kMaxPixels) {
        *problem = std::string(formatName) + " of " + str(w) + " x " + str(h) +
                   " pixels, more than the limit of " + str(texture_limits::kMaxSide) +
                   " pixels a side and " + str(texture_limits::kMaxPixels) + " pixels";
        return std::nullopt;
    }
    if (format == Format::Png ? !checkPngChunks(bytes, problem) : !checkJpegEnd(bytes, problem)) {
        return std::nullopt;
    }
    int width = 0;
    int height = 0;
    int channels = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(data, length, &width, &height, &channels, 4), &stbi_image_free);
    if (!pixels) {
        *problem = std::string("corrupt ") + formatName + ": " + stbi_failure_reason();
        return std::nullopt;
    }
    if (static_cast<uint64_t>(width) != w || static_cast<uint64_t>(height) != h) {
        *problem = std::string("corrupt ") + formatName + ": it decodes to " + str(width) + " x " +
                   str(height) + " pixels, not the " + str(w) + " x " + str(h) + " it states";
        return std::nullopt;
    }
    Image image;
    image.width = static_cast<uint32_t>(width);
    image.height = static_cast<uint32_t>(height);
    image.rgba.assign(pixels.get(), pixels.get() + w * h * 4);
    return image;
}

}  // namespace morph::io
