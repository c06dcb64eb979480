// RGBA8 images: PNG write (atomic, zlib) and read (stb), comparison for golden tests, contact
// sheets.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/image.h"

namespace morph::io {

// The image type lives in core so the renderer can return it without depending on io.
using morph::Image;

// zlib's levels: 0 stores, 1 is fastest, 9 smallest. The default is the fastest: on rendered
// frames its files are about as small as stb's default ones were, at a fraction of the time
// (docs/PERFORMANCE.md), and a render's time goes mostly to its frames.
inline constexpr int kMinPngCompression = 0;
inline constexpr int kMaxPngCompression = 9;
inline constexpr int kDefaultPngCompression = 1;

// The PNG file of an RGBA8 image: 8-bit RGBA, each row's filter chosen by the smallest sum of
// magnitudes, deflated by zlib at compressionLevel. Deterministic: the same image and level give
// the same bytes on every call and thread. nullopt with *error set for an empty or inconsistent
// image or a level outside 0..9.
std::optional<std::string> encodePng(const Image& image, int compressionLevel, std::string* error);

// Encodes and writes under a temporary name, then renames (see atomic_file.h).
bool writePng(const std::filesystem::path& path, const Image& image, std::string* error,
              int compressionLevel = kDefaultPngCompression);

// Any PNG stb can decode, converted to RGBA8.
std::optional<Image> readPng(const std::filesystem::path& path, std::string* error);

// Side of the square blocks in which ImageComparison counts differing pixels: a wrong region of
// geometry (a few unmorphed vertices) fills a block, while the rounding of identical positions
// on another rasterizer scatters single pixels along edges.
inline constexpr uint32_t kComparisonBlockSize = 8;

struct ImageComparison {
    uint32_t maxChannelDifference = 0;      // largest |a - b| over all channels of all pixels
    uint32_t channelMax[4] = {0, 0, 0, 0};  // largest |a - b| per channel: R, G, B, A
    // Peak signal-to-noise ratio over all four channels of all pixels, in dB:
    // 10 log10(255² / MSE), MSE the mean of (a - b)²; +infinity for identical images.
    double psnr = 0.0;
    uint64_t differingPixels = 0;    // pixels with some channel differing by > tolerance
    double differingFraction = 0.0;  // differingPixels / pixel count
    // The most differing pixels in any kComparisonBlockSize-square block (aligned to the image's
    // top-left corner): the structural measure that sees a localized cluster, which a global
    // fraction dilutes.
    uint32_t maxBlockDifferingPixels = 0;
    // The bounding box of the differing pixels, inclusive; meaningful when differingPixels > 0.
    uint32_t minX = 0, minY = 0, maxX = 0, maxY = 0;
    // A heat map of the largest channel difference d per pixel: within tolerance, grey scaled
    // from black (equal) to mid grey (d = tolerance); beyond it, red (just over) through yellow
    // to white (d = 255).
    Image diff;
};

// What an image comparison may show and still pass: at most maxFraction of the pixels differ by
// more than `channel` in some channel, and, where maxBlockPixels is set, no
// kComparisonBlockSize-square block holds more than that many such pixels.
struct ImageTolerance {
    uint32_t channel = 0;
    double maxFraction = 0.0;
    std::optional<uint32_t> maxBlockPixels;
};

// Compares and judges in one step: nullopt where the sizes differ, else the comparison and
// whether it is within the tolerance. `vkmorph diff` and the project's golden tests both judge
// images with this.
struct ImageJudgement {
    ImageComparison comparison;
    bool within = false;
};
std::optional<ImageJudgement> judgeImages(const Image& expected, const Image& actual,
                                          const ImageTolerance& tolerance);

// One line for a failure message: "12 pixels (0.02%) differ by more than 8 (max 158), at most
// 9 in one 8x8 block, within x 40..47, y 100..110".
std::string describeComparison(const ImageComparison& comparison, uint32_t channelTolerance);

// Compares two images of equal size (asserted by the caller: returns nullopt otherwise).
std::optional<ImageComparison> compareImages(const Image& expected, const Image& actual,
                                             uint32_t channelTolerance);

// Tiles frames of equal size left to right, top to bottom, `columns` per row, separated and
// surrounded by a 2-pixel dark border. Frames that differ in size are a caller bug (asserted).
// labels, when given, holds one per frame, drawn in the cell's top-left corner (bitmap_font.h),
// at twice the font's size in cells 160 pixels wide or more, clipped to the cell.
Image makeContactSheet(std::span<const Image> frames, uint32_t columns,
                       std::span<const std::string> labels = {});

}  // namespace morph::io
