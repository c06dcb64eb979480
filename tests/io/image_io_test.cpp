#include "io/image_io.h"

#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/temp_dir.h"

namespace morph::io {
namespace {

Image solidImage(uint32_t width, uint32_t height, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    Image image;
    image.width = width;
    image.height = height;
    for (uint32_t i = 0; i < width * height; ++i) {
        image.rgba.insert(image.rgba.end(), {r, g, b, a});
    }
    return image;
}

const uint8_t* pixelAt(const Image& image, uint32_t x, uint32_t y) {
    return &image.rgba[(size_t{y} * image.width + x) * 4];
}

void expectPixel(const Image& image, uint32_t x, uint32_t y, uint8_t r, uint8_t g, uint8_t b,
                 uint8_t a) {
    const uint8_t* p = pixelAt(image, x, y);
    EXPECT_EQ(p[0], r) << "(" << x << ", " << y << ")";
    EXPECT_EQ(p[1], g) << "(" << x << ", " << y << ")";
    EXPECT_EQ(p[2], b) << "(" << x << ", " << y << ")";
    EXPECT_EQ(p[3], a) << "(" << x << ", " << y << ")";
}

TEST(ImageIo, pngRoundTripIsByteIdentical) {
    testing::TempDir dir;
    Image image;
    image.width = 7;  // odd sizes catch row-stride mistakes
    image.height = 5;
    for (uint32_t i = 0; i < image.width * image.height * 4; ++i) {
        image.rgba.push_back(static_cast<uint8_t>((i * 37u + 11u) & 0xFF));
    }
    const std::filesystem::path path = dir / "frame.png";
    std::string error;
    ASSERT_TRUE(writePng(path, image, &error)) << error;
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"frame.png"}));

    const std::optional<Image> read = readPng(path, &error);
    ASSERT_TRUE(read) << error;
    EXPECT_EQ(read->width, 7u);
    EXPECT_EQ(read->height, 5u);
    EXPECT_EQ(read->rgba, image.rgba);
}

TEST(ImageIo, writePngErrors) {
    testing::TempDir dir;
    std::string error;
    const std::filesystem::path missing = dir / "missing" / "frame.png";
    EXPECT_FALSE(writePng(missing, solidImage(2, 2, 1, 2, 3, 4), &error));
    EXPECT_EQ(error, missing.string() + ": cannot write: No such file or directory");

    const std::filesystem::path path = dir / "empty.png";
    EXPECT_FALSE(writePng(path, Image{}, &error));
    EXPECT_EQ(error, path.string() + ": cannot write an empty image as PNG");

    Image short_ = solidImage(2, 2, 0, 0, 0, 255);
    short_.rgba.pop_back();
    EXPECT_FALSE(writePng(path, short_, &error));
    EXPECT_EQ(error, path.string() + ": cannot write PNG: 2x2 image holds 15 bytes");
    EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIo, readPngOfANonPngFile) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "not_a.png";
    std::ofstream(path, std::ios::binary) << "v 0 0 0\nthis is not an image\n";
    std::string error;
    EXPECT_FALSE(readPng(path, &error));
    EXPECT_EQ(error.rfind(path.string() + ": cannot decode PNG: ", 0), 0u) << error;
    EXPECT_GT(error.size(), (path.string() + ": cannot decode PNG: ").size()) << "stb's reason";
    EXPECT_EQ(error.find('\n'), std::string::npos);
}

TEST(ImageIo, readPngOfAMissingFile) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "missing.png";
    std::string error;
    EXPECT_FALSE(readPng(path, &error));
    EXPECT_EQ(error, path.string() + ": cannot open: No such file or directory");
}

TEST(ImageIo, compareCountsDifferencesOverTolerance) {
    // Four pixels: equal; green off by 3; alpha off by 10; red off by 1.
    Image expected = solidImage(2, 2, 100, 100, 100, 200);
    Image actual = expected;
    actual.rgba[1 * 4 + 1] = 103;
    actual.rgba[2 * 4 + 3] = 190;
    actual.rgba[3 * 4 + 0] = 99;

    const std::optional<ImageComparison> result = compareImages(expected, actual, 2);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->maxChannelDifference, 10u);
    EXPECT_EQ(result->differingPixels, 2u);
    EXPECT_DOUBLE_EQ(result->differingFraction, 0.5);
    ASSERT_EQ(result->diff.width, 2u);
    ASSERT_EQ(result->diff.height, 2u);
    expectPixel(result->diff, 0, 0, 0, 0, 0, 255);  // equal: black
    // Over tolerance, the heat ramp r = (d - 2) / 253: red with green 255 · 2r.
    expectPixel(result->diff, 1, 0, 255, 2, 0, 255);   // d = 3
    expectPixel(result->diff, 0, 1, 255, 16, 0, 255);  // d = 10
    expectPixel(result->diff, 1, 1, 64, 64, 64, 255);  // 1 of tolerance 2: half of mid grey
    EXPECT_EQ(result->channelMax[0], 1u);
    EXPECT_EQ(result->channelMax[1], 3u);
    EXPECT_EQ(result->channelMax[2], 0u);
    EXPECT_EQ(result->channelMax[3], 10u);
    // MSE over 16 channel values: (3² + 10² + 1²) / 16.
    EXPECT_NEAR(result->psnr, 10.0 * std::log10(255.0 * 255.0 / (110.0 / 16.0)), 1e-9);

    const std::optional<ImageComparison> loose = compareImages(expected, actual, 10);
    ASSERT_TRUE(loose);
    EXPECT_EQ(loose->differingPixels, 0u);
    EXPECT_EQ(loose->differingFraction, 0.0);
    EXPECT_EQ(loose->maxChannelDifference, 10u);

    const std::optional<ImageComparison> strict = compareImages(expected, actual, 0);
    ASSERT_TRUE(strict);
    EXPECT_EQ(strict->differingPixels, 3u);
    EXPECT_DOUBLE_EQ(strict->differingFraction, 0.75);
}

TEST(ImageIo, compareIdenticalImages) {
    const Image image = solidImage(3, 2, 9, 8, 7, 6);
    const std::optional<ImageComparison> result = compareImages(image, image, 0);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->maxChannelDifference, 0u);
    EXPECT_EQ(result->differingPixels, 0u);
    EXPECT_EQ(result->differingFraction, 0.0);
    EXPECT_TRUE(std::isinf(result->psnr));
}

TEST(ImageIo, heatMapReachesWhiteAtTheLargestDifference) {
    const Image black = solidImage(1, 1, 0, 0, 0, 255);
    const Image white = solidImage(1, 1, 255, 255, 255, 255);
    const std::optional<ImageComparison> result = compareImages(black, white, 0);
    ASSERT_TRUE(result);
    expectPixel(result->diff, 0, 0, 255, 255, 255, 255);
}

TEST(ImageIo, judgeAppliesTheFractionAndTheBlockCriteria) {
    // 16x16 with 4 differing pixels (1.5625 %), all in one 8x8 block.
    const Image expected = solidImage(16, 16, 50, 50, 50, 255);
    Image actual = expected;
    for (int i = 0; i < 4; ++i) {
        actual.rgba[size_t(i) * 4] = 90;
    }
    const auto judge = [&](ImageTolerance tolerance) {
        const std::optional<ImageJudgement> judgement = judgeImages(expected, actual, tolerance);
        EXPECT_TRUE(judgement);
        return judgement && judgement->within;
    };
    EXPECT_FALSE(judge({0, 0.0, std::nullopt}));
    EXPECT_TRUE(judge({40, 0.0, std::nullopt}));  // no channel differs by more than 40
    EXPECT_FALSE(judge({39, 0.0, std::nullopt}));
    EXPECT_TRUE(judge({0, 4.0 / 256.0, std::nullopt}));  // the fraction exactly at the cap
    EXPECT_FALSE(judge({0, 3.0 / 256.0, std::nullopt}));
    EXPECT_TRUE(judge({0, 0.5, 4u}));
    EXPECT_FALSE(judge({0, 0.5, 3u}));  // the block criterion alone fails it
    EXPECT_FALSE(judgeImages(expected, solidImage(16, 8, 50, 50, 50, 255), {}));
}

TEST(ImageIo, compareSizeMismatchIsNullopt) {
    EXPECT_FALSE(compareImages(solidImage(2, 2, 0, 0, 0, 0), solidImage(2, 3, 0, 0, 0, 0), 0));
    EXPECT_FALSE(compareImages(solidImage(2, 2, 0, 0, 0, 0), solidImage(4, 1, 0, 0, 0, 0), 0));
}

TEST(ImageIo, contactSheetPlacesFramesInRowsWithBorders) {
    // Three 2x1 frames, two per row: a 2x2 grid of cells, the last one empty.
    const std::vector<Image> frames = {solidImage(2, 1, 255, 0, 0, 255),
                                       solidImage(2, 1, 0, 255, 0, 255),
                                       solidImage(2, 1, 0, 0, 255, 255)};
    const Image sheet = makeContactSheet(frames, 2);
    ASSERT_EQ(sheet.width, 2u * 2u + 3u * 2u);   // two frames, three borders
    ASSERT_EQ(sheet.height, 2u * 1u + 3u * 2u);  // two rows
    ASSERT_EQ(sheet.rgba.size(), size_t{sheet.width} * sheet.height * 4);
    // Frame 0 at (2, 2), frame 1 at (2 + 2 + 2, 2), frame 2 at (2, 2 + 1 + 2).
    expectPixel(sheet, 2, 2, 255, 0, 0, 255);
    expectPixel(sheet, 3, 2, 255, 0, 0, 255);
    expectPixel(sheet, 6, 2, 0, 255, 0, 255);
    expectPixel(sheet, 7, 2, 0, 255, 0, 255);
    expectPixel(sheet, 2, 5, 0, 0, 255, 255);
    expectPixel(sheet, 3, 5, 0, 0, 255, 255);
    // Borders and the empty cell are dark, opaque, and not any frame's colour.
    for (const auto& [x, y] :
         {std::pair{0u, 0u}, std::pair{1u, 2u}, std::pair{4u, 2u}, std::pair{5u, 2u},
          std::pair{2u, 3u}, std::pair{2u, 4u}, std::pair{6u, 5u}, std::pair{9u, 7u}}) {
        const uint8_t* p = pixelAt(sheet, x, y);
        EXPECT_EQ(p[0], p[1]) << x << "," << y;
        EXPECT_EQ(p[1], p[2]) << x << "," << y;
        EXPECT_LT(p[0], 64) << x << "," << y;
        EXPECT_EQ(p[3], 255) << x << "," << y;
    }
}

TEST(ImageIo, contactSheetWithFewerFramesThanColumns) {
    const std::vector<Image> frames = {solidImage(3, 2, 1, 1, 1, 255),
                                       solidImage(3, 2, 2, 2, 2, 255)};
    const Image sheet = makeContactSheet(frames, 8);
    EXPECT_EQ(sheet.width, 2u * 3u + 3u * 2u);
    EXPECT_EQ(sheet.height, 2u + 2u * 2u);
    expectPixel(sheet, 2, 2, 1, 1, 1, 255);
    expectPixel(sheet, 7, 3, 2, 2, 2, 255);

    const Image single = makeContactSheet(std::span<const Image>(frames.data(), 1), 1);
    EXPECT_EQ(single.width, 3u + 4u);
    EXPECT_EQ(single.height, 2u + 4u);
    EXPECT_TRUE(makeContactSheet({}, 3).empty());
}

}  // namespace
}  // namespace morph::io
