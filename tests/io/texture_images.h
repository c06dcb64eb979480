// Texture image bytes for the loaders' tests: a PNG encoded here (io/image_io.h), the bundled
// JPEG of MorphPrimitivesTest, and broken versions of both.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "test_data.h"

namespace morph::io::texture_test {

// A w x h PNG whose pixel (x, y) is (x * 16, y * 16, 200, 255 - x).
inline std::vector<uint8_t> makePng(uint32_t w, uint32_t h) {
    Image image;
    image.width = w;
    image.height = h;
    image.rgba.resize(size_t{w} * h * 4);
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            uint8_t* p = &image.rgba[(size_t{y} * w + x) * 4];
            p[0] = static_cast<uint8_t>(x * 16);
            p[1] = static_cast<uint8_t>(y * 16);
            p[2] = 200;
            p[3] = static_cast<uint8_t>(255 - x);
        }
    }
    std::string error;
    const std::optional<std::string> png = encodePng(image, 6, &error);
    EXPECT_TRUE(png) << error;
    return png ? std::vector<uint8_t>(png->begin(), png->end()) : std::vector<uint8_t>{};
}

// MorphPrimitivesTest's uv_texture.jpg: 512 x 512, baseline, 3 components.
inline std::vector<uint8_t> bundledJpeg() {
    std::ifstream in(test::khronosSample("MorphPrimitivesTest/glTF/uv_texture.jpg"),
                     std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// The first `keep` bytes.
inline std::vector<uint8_t> truncated(std::vector<uint8_t> bytes, size_t keep) {
    bytes.resize(std::min(bytes.size(), keep));
    return bytes;
}

// A PNG signature and IHDR chunk (with a valid CRC) that claim width x height RGBA8 pixels, and
// nothing else: 33 bytes that a careless decoder would allocate width * height * 4 bytes for.
inline std::vector<uint8_t> pngHeaderClaiming(uint32_t width, uint32_t height) {
    std::vector<uint8_t> bytes = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',
                                  0,    0,   0,   13,  'I',  'H',  'D',  'R'};
    for (uint32_t v : {width, height}) {
        for (int shift = 24; shift >= 0; shift -= 8) {
            bytes.push_back(static_cast<uint8_t>(v >> shift));
        }
    }
    // 8 bits, RGBA, deflate, adaptive filter, no interlace.
    bytes.insert(bytes.end(), {uint8_t{8}, uint8_t{6}, uint8_t{0}, uint8_t{0}, uint8_t{0}});
    // CRC-32 (ISO 3309) of the chunk type and data, bit by bit.
    uint32_t crc = 0xffffffffu;
    for (size_t i = 12; i < bytes.size(); ++i) {
        crc ^= bytes[i];
        for (int k = 0; k < 8; ++k) {
            crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
        }
    }
    crc ^= 0xffffffffu;
    for (int shift = 24; shift >= 0; shift -= 8) {
        bytes.push_back(static_cast<uint8_t>(crc >> shift));
    }
    return bytes;
}

}  // namespace morph::io::texture_test
