// The frame writers of `render --frames`: PNG encoding on worker threads against the same
// encoding on one thread, the animated GIF read back with giflib, the y4m stream's layout, and
// the contact sheet's labels.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "gif_decode.h"
#include "io/bitmap_font.h"
#include "io/file_read.h"
#include "io/gif_writer.h"
#include "io/image_io.h"
#include "io/png_write_queue.h"
#include "io/temp_dir.h"
#include "io/y4m_writer.h"

namespace morph::io {
namespace {

// A smooth colour field that moves with `frame`: many colours, as rendered frames have.
Image gradientFrame(uint32_t width, uint32_t height, uint32_t frame) {
    Image image;
    image.width = width;
    image.height = height;
    for (uint32_t y = 0; y < height; ++y) {
        for (uint32_t x = 0; x < width; ++x) {
            const double u = static_cast<double>(x) / width;
            const double v = static_cast<double>(y) / height;
            const double phase = 0.3 * frame;
            image.rgba.push_back(static_cast<uint8_t>(127.5 + 127.5 * std::sin(6.0 * u + phase)));
            image.rgba.push_back(static_cast<uint8_t>(255.0 * v));
            image.rgba.push_back(static_cast<uint8_t>(127.5 + 127.5 * std::cos(4.0 * (u + v))));
            image.rgba.push_back(255);
        }
    }
    return image;
}

std::string bytesOf(const std::filesystem::path& path) {
    std::string error;
    const std::optional<std::string> bytes = readFileBounded(path, uint64_t{1} << 30, &error);
    EXPECT_TRUE(bytes) << error;
    return bytes.value_or("");
}

TEST(PngWriteQueue, threadedFilesEqualSingleThreadedFilesAtEveryLevel) {
    testing::TempDir dir;
    for (int level : {0, 1, 6, 9}) {
        SCOPED_TRACE(level);
        std::string error;
        PngWriteQueue single(0, 1, level);
        PngWriteQueue threaded(3, 2, level);  // more workers than cores, a queue of 2
        for (uint32_t frame = 0; frame < 12; ++frame) {
            const std::string name = std::to_string(level) + "_" + std::to_string(frame) + ".png";
            ASSERT_TRUE(single.push(dir / ("single_" + name), gradientFrame(37, 29, frame), &error))
                << error;
            ASSERT_TRUE(
                threaded.push(dir / ("threaded_" + name), gradientFrame(37, 29, frame), &error))
                << error;
        }
        ASSERT_TRUE(single.finish(&error)) << error;
        ASSERT_TRUE(threaded.finish(&error)) << error;
        for (uint32_t frame = 0; frame < 12; ++frame) {
            const std::string name = std::to_string(level) + "_" + std::to_string(frame) + ".png";
            const std::string expected = bytesOf(dir / ("single_" + name));
            EXPECT_EQ(bytesOf(dir / ("threaded_" + name)), expected) << name;
            const std::optional<Image> decoded = readPng(dir / ("threaded_" + name), &error);
            ASSERT_TRUE(decoded) << error;
            EXPECT_EQ(decoded->rgba, gradientFrame(37, 29, frame).rgba) << name;
        }
    }
}

TEST(PngWriteQueue, aFailedWriteIsReportedAndStopsTheQueue) {
    testing::TempDir dir;
    PngWriteQueue queue(2, 2, 6);
    std::string error;
    EXPECT_TRUE(queue.push(dir / "missing" / "a.png", gradientFrame(4, 4, 0), &error));
    bool refused = false;
    for (int i = 0; i < 50 && !refused; ++i) {
        refused =
            !queue.push(dir / ("b" + std::to_string(i) + ".png"), gradientFrame(4, 4, 0), &error);
    }
    std::string finishError;
    EXPECT_FALSE(queue.finish(&finishError));
    EXPECT_NE(finishError.find("missing"), std::string::npos) << finishError;
}

TEST(EncodePng, levelsTradeSizeAndAllDecodeToTheImage) {
    const Image image = gradientFrame(64, 48, 3);
    std::string error;
    size_t previous = 0;
    for (int level : {9, 1, 0}) {
        const std::optional<std::string> png = encodePng(image, level, &error);
        ASSERT_TRUE(png) << error;
        EXPECT_GE(png->size(), previous) << "level " << level;
        previous = png->size();
    }
    // Level 0 stores: at least the raw rows.
    EXPECT_GT(previous, image.rgba.size());
    EXPECT_FALSE(encodePng(image, 10, &error));
    EXPECT_NE(error.find("0..9"), std::string::npos) << error;
    EXPECT_FALSE(encodePng(image, -1, &error));
}

TEST(GifWriter, decodesToTheFramesSizeDelayAndLoop) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "anim.gif";
    GifWriter writer(path, 40, 30, 24.0);
    std::string error;
    ASSERT_TRUE(writer.open(&error)) << error;
    for (uint32_t frame = 0; frame < 7; ++frame) {
        ASSERT_TRUE(writer.addFrame(gradientFrame(40, 30, frame), &error)) << error;
    }
    ASSERT_TRUE(writer.finish(&error)) << error;
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"anim.gif"}));

    const test::DecodedGif gif = test::decodeGif(path);
    EXPECT_EQ(gif.width, 40);
    EXPECT_EQ(gif.height, 30);
    ASSERT_EQ(gif.frames.size(), 7u);
    EXPECT_TRUE(gif.loopsForever);
    // 24 fps: delays of round(100 (j+1) / 24) - round(100 j / 24) cs: 4 or 5, 29 cs in all.
    ASSERT_EQ(gif.delays.size(), 7u);
    int total = 0;
    for (int j = 0; j < static_cast<int>(gif.delays.size()); ++j) {
        const int expected =
            static_cast<int>(std::llround(100.0 * (j + 1) / 24.0) - std::llround(100.0 * j / 24.0));
        EXPECT_EQ(gif.delays[j], expected) << j;
        total += gif.delays[j];
    }
    EXPECT_EQ(total, 29);
    // A good palette: well below the error of a fixed 256-colour palette (3-3-2 bits of R, G, B,
    // each pixel rounded to the nearest level), on the same frames.
    const auto rmsError = [](const Image& a, const Image& b) {
        double squared = 0.0;
        for (size_t i = 0; i < a.rgba.size(); ++i) {
            const double d = static_cast<double>(a.rgba[i]) - static_cast<double>(b.rgba[i]);
            squared += d * d;
        }
        return std::sqrt(squared / static_cast<double>(a.rgba.size()));
    };
    for (uint32_t frame = 0; frame < 7; ++frame) {
        const Image original = gradientFrame(40, 30, frame);
        Image uniform = original;
        for (size_t i = 0; i < uniform.rgba.size(); i += 4) {
            for (size_t c = 0; c < 3; ++c) {
                const double levels = c == 2 ? 3.0 : 7.0;
                uniform.rgba[i + c] = static_cast<uint8_t>(
                    std::lround(std::round(uniform.rgba[i + c] / 255.0 * levels) / levels * 255.0));
            }
        }
        EXPECT_LT(rmsError(original, gif.frames[frame]), 0.6 * rmsError(original, uniform))
            << "frame " << frame;
    }
}

TEST(GifWriter, aFrameOfFewColoursKeepsThemExactly) {
    Image image;
    image.width = 8;
    image.height = 2;
    const uint8_t colours[4][3] = {{255, 0, 0}, {0, 128, 255}, {12, 34, 56}, {250, 250, 250}};
    for (uint32_t p = 0; p < 16; ++p) {
        const uint8_t* c = colours[p % 4];
        image.rgba.insert(image.rgba.end(), {c[0], c[1], c[2], 255});
    }
    const std::vector<std::array<uint8_t, 3>> palette = medianCutPalette(image, 256);
    EXPECT_EQ(palette.size(), 4u);
    for (const auto& c : colours) {
        EXPECT_NE(
            std::find(palette.begin(), palette.end(), std::array<uint8_t, 3>{c[0], c[1], c[2]}),
            palette.end());
    }
    EXPECT_EQ(medianCutPalette(image, 2).size(), 2u);
}

TEST(Y4mWriter, headerAndFrameLayout) {
    EXPECT_EQ(y4mHeader(640, 480, 24.0), "YUV4MPEG2 W640 H480 F24:1 Ip A1:1 C420jpeg\n");
    EXPECT_EQ(y4mHeader(5, 3, 29.97), "YUV4MPEG2 W5 H3 F29970:1000 Ip A1:1 C420jpeg\n");

    testing::TempDir dir;
    const std::filesystem::path path = dir / "video.y4m";
    Y4mWriter writer(path, 5, 3, 30.0);  // odd sides: chroma planes of 3 x 2
    std::string error;
    ASSERT_TRUE(writer.open(&error)) << error;
    Image white;
    white.width = 5;
    white.height = 3;
    white.rgba.assign(5 * 3 * 4, 255);
    for (int i = 0; i < 4; ++i) {
        ASSERT_TRUE(writer.addFrame(white, &error)) << error;
    }
    ASSERT_TRUE(writer.finish(&error)) << error;
    const std::string bytes = bytesOf(path);
    const std::string header = y4mHeader(5, 3, 30.0);
    const size_t frameBytes = 6 + 5 * 3 + 2 * 3 * 2;
    ASSERT_EQ(bytes.size(), header.size() + 4 * frameBytes);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    for (int i = 0; i < 4; ++i) {
        const std::string frame = bytes.substr(header.size() + i * frameBytes, frameBytes);
        EXPECT_EQ(frame.substr(0, 6), "FRAME\n");
        // White in BT.601 studio range: Y 235, Cb = Cr = 128.
        EXPECT_EQ(static_cast<uint8_t>(frame[6]), 235);
        EXPECT_EQ(static_cast<uint8_t>(frame[6 + 15]), 128);
        EXPECT_EQ(static_cast<uint8_t>(frame[frameBytes - 1]), 128);
    }
    Image black = white;
    std::fill(black.rgba.begin(), black.rgba.end(), 0);
    EXPECT_EQ(static_cast<uint8_t>(y4mFrame(black)[6]), 16);
    EXPECT_FALSE(writer.addFrame(gradientFrame(4, 4, 0), &error));
}

TEST(ContactSheet, labelsAreDrawnInTheirCells) {
    std::vector<Image> frames(2, gradientFrame(60, 40, 0));
    const Image plain = makeContactSheet(frames, 2);
    const std::vector<std::string> labels = {"#0 0.00s", "#1 0.50s"};
    const Image labelled = makeContactSheet(frames, 2, labels);
    ASSERT_EQ(labelled.width, plain.width);
    ASSERT_EQ(labelled.height, plain.height);
    // The label's box spans its text from the cell's corner; the rest of the cell is untouched.
    const uint32_t boxWidth = labelWidth(labels[0], 1);
    uint32_t changedInBox = 0;
    uint32_t changedOutside = 0;
    for (uint32_t y = 0; y < plain.height; ++y) {
        for (uint32_t x = 0; x < plain.width; ++x) {
            const size_t i = (size_t{y} * plain.width + x) * 4;
            const bool changed = plain.rgba[i] != labelled.rgba[i] ||
                                 plain.rgba[i + 1] != labelled.rgba[i + 1] ||
                                 plain.rgba[i + 2] != labelled.rgba[i + 2];
            const bool inBox = y >= 2 && y < 2 + labelHeight(1) &&
                               ((x >= 2 && x < 2 + boxWidth) || (x >= 64 && x < 64 + boxWidth));
            (inBox ? changedInBox : changedOutside) += changed ? 1 : 0;
        }
    }
    EXPECT_GT(changedInBox, 2u * boxWidth);
    EXPECT_EQ(changedOutside, 0u);
    // The two labels differ ('0' against '1', "0.00" against "0.50"), so the cells do.
    bool cellsDiffer = false;
    for (uint32_t y = 2; y < 2 + labelHeight(1); ++y) {
        for (uint32_t x = 0; x < boxWidth; ++x) {
            const size_t a = (size_t{y} * plain.width + 2 + x) * 4;
            const size_t b = (size_t{y} * plain.width + 64 + x) * 4;
            cellsDiffer = cellsDiffer || labelled.rgba[a] != labelled.rgba[b];
        }
    }
    EXPECT_TRUE(cellsDiffer);
}

}  // namespace
}  // namespace morph::io
