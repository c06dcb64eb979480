// A PNG read back the way the specification defines it, independently of the encoder and of stb:
// the signature, every chunk's CRC-32, IHDR, the IDAT stream inflated by zlib, and each row
// unfiltered by its filter type (PNG specification, 2nd edition, section 9: None, Sub, Up,
// Average, Paeth). For 8-bit RGBA (colour type 6) and 16-bit RGBA images without interlacing;
// anything else is reported as a test failure. The filter type of every row is kept, so a test
// can see which filters the encoder used.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

namespace morph::test {

struct DecodedPng {
    uint32_t width = 0;
    uint32_t height = 0;
    int bitDepth = 0;
    int colorType = 0;
    std::vector<uint8_t> rowFilters;  // one filter type per row, as stored
    // The samples in file order (RGBA), one value per channel: 0..255 or 0..65535.
    std::vector<uint16_t> samples;
    std::vector<std::string> chunkTypes;
};

// The Paeth predictor as the specification writes it (section 9.4).
inline int pngPaeth(int a, int b, int c) {
    const int p = a + b - c;
    const int pa = std::abs(p - a);
    const int pb = std::abs(p - b);
    const int pc = std::abs(p - c);
    if (pa <= pb && pa <= pc) {
        return a;
    }
    return pb <= pc ? b : c;
}

inline uint32_t pngBigEndian32(std::string_view bytes, size_t at) {
    return uint32_t{static_cast<uint8_t>(bytes[at])} << 24 |
           uint32_t{static_cast<uint8_t>(bytes[at + 1])} << 16 |
           uint32_t{static_cast<uint8_t>(bytes[at + 2])} << 8 |
           uint32_t{static_cast<uint8_t>(bytes[at + 3])};
}

inline DecodedPng decodePng(std::string_view bytes) {
    DecodedPng out;
    const std::string_view signature("\x89PNG\r\n\x1a\n", 8);
    EXPECT_EQ(bytes.substr(0, 8), signature) << "not a PNG signature";
    if (bytes.substr(0, 8) != signature) {
        return out;
    }
    std::string idat;
    size_t at = 8;
    while (at + 12 <= bytes.size()) {
        const uint32_t length = pngBigEndian32(bytes, at);
        EXPECT_LE(size_t{at} + 12 + length, bytes.size()) << "chunk runs past the end";
        if (at + 12 + length > bytes.size()) {
            return out;
        }
        const std::string type(bytes.substr(at + 4, 4));
        const std::string_view data = bytes.substr(at + 8, length);
        const uLong crc =
            ::crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + at + 4), length + 4);
        EXPECT_EQ(pngBigEndian32(bytes, at + 8 + length), static_cast<uint32_t>(crc))
            << "CRC of chunk " << type;
        out.chunkTypes.push_back(type);
        if (type == "IHDR") {
            EXPECT_EQ(length, 13u);
            out.width = pngBigEndian32(data, 0);
            out.height = pngBigEndian32(data, 4);
            out.bitDepth = static_cast<uint8_t>(data[8]);
            out.colorType = static_cast<uint8_t>(data[9]);
            EXPECT_EQ(data[10], 0) << "compression method";
            EXPECT_EQ(data[11], 0) << "filter method";
            EXPECT_EQ(data[12], 0) << "interlace method";
        } else if (type == "IDAT") {
            idat.append(data);
        }
        at += 12 + length;
    }
    EXPECT_EQ(at, bytes.size()) << "bytes after the last chunk";
    EXPECT_EQ(out.colorType, 6) << "RGBA";
    EXPECT_TRUE(out.bitDepth == 8 || out.bitDepth == 16) << out.bitDepth;
    if (out.colorType != 6 || (out.bitDepth != 8 && out.bitDepth != 16)) {
        return out;
    }
    const size_t pixelBytes = size_t{4} * (out.bitDepth / 8);
    const size_t rowBytes = pixelBytes * out.width;
    std::vector<uint8_t> raw((rowBytes + 1) * out.height);
    uLongf rawSize = static_cast<uLongf>(raw.size());
    EXPECT_EQ(::uncompress(raw.data(), &rawSize, reinterpret_cast<const Bytef*>(idat.data()),
                           static_cast<uLong>(idat.size())),
              Z_OK)
        << "IDAT does not inflate to " << raw.size() << " bytes";
    EXPECT_EQ(rawSize, raw.size());
    std::vector<uint8_t> previous(rowBytes, 0);
    std::vector<uint8_t> row(rowBytes);
    for (uint32_t y = 0; y < out.height; ++y) {
        const uint8_t* in = &raw[y * (rowBytes + 1)];
        const int filter = in[0];
        out.rowFilters.push_back(in[0]);
        EXPECT_LE(filter, 4) << "row " << y;
        for (size_t i = 0; i < rowBytes; ++i) {
            const int a = i >= pixelBytes ? row[i - pixelBytes] : 0;
            const int b = previous[i];
            const int c = i >= pixelBytes ? previous[i - pixelBytes] : 0;
            int prediction = 0;
            switch (filter) {
                case 1:
                    prediction = a;
                    break;
                case 2:
                    prediction = b;
                    break;
                case 3:
                    prediction = (a + b) / 2;
                    break;
                case 4:
                    prediction = pngPaeth(a, b, c);
                    break;
                default:
                    break;
            }
            row[i] = static_cast<uint8_t>(in[1 + i] + prediction);
        }
        for (size_t i = 0; i < rowBytes; i += out.bitDepth / 8) {
            out.samples.push_back(out.bitDepth == 8
                                      ? uint16_t{row[i]}
                                      : static_cast<uint16_t>(row[i] << 8 | row[i + 1]));
        }
        previous = row;
    }
    return out;
}

}  // namespace morph::test
