// Tests of texture image decoding (io/texture_image.h): PNG and JPEG to RGBA8, and every way a
// file can be refused, with the size stated by the header checked before decoding.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/input_limits.h"
#include "io/texture_image.h"
#include "texture_images.h"

namespace morph::io {
namespace {

using namespace texture_test;

std::string decodeError(const std::vector<uint8_t>& bytes, std::string_view mimeType = "") {
    std::string problem;
    EXPECT_FALSE(decodeTextureImage(bytes, mimeType, &problem));
    EXPECT_EQ(problem.find('\n'), std::string::npos) << problem;
    return problem;
}

TEST(TextureImage, pngDecodesToTheSameRgbaPixels) {
    const std::vector<uint8_t> png = makePng(5, 3);
    std::string problem;
    const std::optional<Image> image = decodeTextureImage(png, "image/png", &problem);
    ASSERT_TRUE(image) << problem;
    EXPECT_EQ(image->width, 5u);
    EXPECT_EQ(image->height, 3u);
    ASSERT_EQ(image->rgba.size(), 5u * 3u * 4u);
    // Pixel (4, 2): (64, 32, 200, 251).
    const uint8_t* p = &image->rgba[(2 * 5 + 4) * 4];
    EXPECT_EQ(p[0], 64);
    EXPECT_EQ(p[1], 32);
    EXPECT_EQ(p[2], 200);
    EXPECT_EQ(p[3], 251);
}

TEST(TextureImage, jpegDecodesToFourChannelsOfItsSize) {
    std::string problem;
    const std::optional<Image> image = decodeTextureImage(bundledJpeg(), "", &problem);
    ASSERT_TRUE(image) << problem;
    EXPECT_EQ(image->width, 512u);
    EXPECT_EQ(image->height, 512u);
    ASSERT_EQ(image->rgba.size(), 512u * 512u * 4u);
    for (size_t i = 3; i < image->rgba.size(); i += 4 * 997) {
        EXPECT_EQ(image->rgba[i], 255) << "a JPEG has no alpha: opaque";
    }
}

TEST(TextureImage, otherFormatsAndMimeTypesAreRefused) {
    const std::vector<uint8_t> gif = {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0, 0, 0, 0};
    EXPECT_NE(decodeError(gif).find("not a PNG or JPEG (it starts with 'GIF89a"),
              std::string::npos);
    const std::vector<uint8_t> bmp = {'B', 'M', 30, 0, 0, 0, 0, 0, 0, 0, 26, 0, 0, 0};
    EXPECT_NE(decodeError(bmp).find("not a PNG or JPEG"), std::string::npos);
    EXPECT_NE(decodeError(makePng(2, 2), "image/gif")
                  .find("mimeType 'image/gif' is not image/png or image/jpeg"),
              std::string::npos);
    EXPECT_NE(decodeError({}).find("not a PNG or JPEG"), std::string::npos);
}

TEST(TextureImage, corruptAndTruncatedPngAreRefused) {
    std::vector<uint8_t> png = makePng(8, 8);
    std::vector<uint8_t> corrupt = png;
    corrupt[corrupt.size() - 20] ^= 0x55;  // inside IDAT: its CRC no longer matches
    EXPECT_NE(decodeError(corrupt).find("corrupt PNG: chunk 'IDAT'"), std::string::npos)
        << decodeError(corrupt);
    EXPECT_NE(decodeError(truncated(png, png.size() - 16)).find("truncated PNG"),
              std::string::npos);
    EXPECT_NE(decodeError(truncated(png, 40)).find("truncated PNG"), std::string::npos);
    EXPECT_NE(decodeError(truncated(png, 12)).find("PNG"), std::string::npos);
}

TEST(TextureImage, corruptAndTruncatedJpegAreRefused) {
    const std::vector<uint8_t> jpeg = bundledJpeg();
    ASSERT_GT(jpeg.size(), 1000u);
    EXPECT_NE(decodeError(truncated(jpeg, jpeg.size() / 2)).find("truncated JPEG"),
              std::string::npos);
    EXPECT_NE(decodeError(truncated(jpeg, 100)).find("JPEG"), std::string::npos);
    std::vector<uint8_t> corrupt = jpeg;
    corrupt[2] = 0x00;  // SOI is no longer followed by a marker
    EXPECT_NE(decodeError(corrupt).find("not a PNG or JPEG"), std::string::npos);
    std::vector<uint8_t> noFrame(jpeg.begin(), jpeg.begin() + 4);
    noFrame.insert(noFrame.end(), 64, 0x00);
    EXPECT_NE(decodeError(noFrame).find("corrupt JPEG"), std::string::npos);
}

TEST(TextureImage, oversizeHeaderIsRefusedBeforeDecoding) {
    const std::vector<uint8_t> header = pngHeaderClaiming(100000, 100000);
    ASSERT_EQ(header.size(), 33u);
    // The header is all there is: a decoder that got this far without the limit would fail
    // reading pixel data, not report the size, so the message proves the order of the checks.
    std::string problem;
    EXPECT_FALSE(decodeTextureImage(header, "image/png", &problem));
    EXPECT_NE(problem.find("PNG of 100000 x 100000 pixels, more than the limit of 16384"),
              std::string::npos)
        << problem;
    // Within the side limit, over the pixel limit.
    EXPECT_NE(decodeError(pngHeaderClaiming(16384, 16384)).find("more than the limit"),
              std::string::npos);
}

}  // namespace
}  // namespace morph::io
