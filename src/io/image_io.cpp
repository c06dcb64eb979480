#include "io/image_io.h"

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <system_error>

// Debian's libstb carries the implementations; defining STB_*_IMPLEMENTATION here would
// duplicate them.
#include <stb_image.h>
#include <stb_image_write.h>

#include "io/atomic_file.h"
#include "io/file_read.h"

namespace morph::io {
namespace {

// The contact sheet's border: dark, so the frames (usually on a lighter clear colour) stand out.
constexpr uint8_t kBorderGrey = 32;
constexpr uint32_t kBorderPixels = 2;

// The grey of a pixel within tolerance tops out at mid grey, so red marks stay the loudest.
constexpr uint32_t kMaxDiffGrey = 128;

bool failWith(const std::filesystem::path& path, const std::string& problem, std::string* error) {
    if (error != nullptr) {
        *error = path.string() + ": " + problem;
    }
    return false;
}

void appendToString(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<size_t>(size));
}

}  // namespace

bool writePng(const std::filesystem::path& path, const Image& image, std::string* error) {
    if (image.empty()) {
        return failWith(path, "cannot write an empty image as PNG", error);
    }
    if (image.width > INT_MAX / 4 || image.height > INT_MAX ||
        image.rgba.size() != uint64_t{image.width} * image.height * 4) {
        return failWith(path,
                        "cannot write PNG: " + std::to_string(image.width) + "x" +
                            std::to_string(image.height) + " image holds " +
                            std::to_string(image.rgba.size()) + " bytes",
                        error);
    }
    std::string bytes;
    const int width = static_cast<int>(image.width);
    if (stbi_write_png_to_func(&appendToString, &bytes, width, static_cast<int>(image.height), 4,
                               image.rgba.data(), width * 4) == 0) {
        return failWith(path, "cannot encode PNG", error);
    }
    return writeFileAtomically(path, bytes, error);
}

std::optional<Image> readPng(const std::filesystem::path& path, std::string* error) {
    // Read the bytes ourselves so a missing file reports the system's reason, not stb's
    // "can't fopen"; stb takes the length as an int.
    const std::optional<std::string> read =
        readFileBounded(path, static_cast<uint64_t>(INT_MAX), error);
    if (!read) {
        return std::nullopt;
    }
    const std::string& bytes = *read;
    int width = 0;
    int height = 0;
    int channels = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                              static_cast<int>(bytes.size()), &width, &height, &channels, 4),
        &stbi_image_free);
    if (pixels == nullptr) {
        failWith(path, std::string("cannot decode PNG: ") + stbi_failure_reason(), error);
        return std::nullopt;
    }
    Image image;
    image.width = static_cast<uint32_t>(width);
    image.height = static_cast<uint32_t>(height);
    image.rgba.assign(pixels.get(), pixels.get() + size_t{image.width} * image.height * 4);
    return image;
}

std::optional<ImageComparison> compareImages(const Image& expected, const Image& actual,
                                             uint32_t channelTolerance) {
    if (expected.width != actual.width || expected.height != actual.height ||
        expected.rgba.size() != actual.rgba.size() ||
        expected.rgba.size() != size_t{expected.width} * expected.height * 4) {
        return std::nullopt;
    }
    ImageComparison result;
    result.diff.width = expected.width;
    result.diff.height = expected.height;
    result.diff.rgba.resize(expected.rgba.size());
    const size_t pixelCount = size_t{expected.width} * expected.height;
    const uint32_t blocksPerRow =
        (expected.width + kComparisonBlockSize - 1) / kComparisonBlockSize;
    const uint32_t blockRows = (expected.height + kComparisonBlockSize - 1) / kComparisonBlockSize;
    std::vector<uint32_t> blockCounts(size_t{blocksPerRow} * blockRows, 0);
    result.minX = expected.width;
    result.minY = expected.height;
    double squaredSum = 0.0;
    for (size_t pixel = 0; pixel < pixelCount; ++pixel) {
        uint32_t difference = 0;
        for (size_t channel = 0; channel < 4; ++channel) {
            const int a = expected.rgba[pixel * 4 + channel];
            const int b = actual.rgba[pixel * 4 + channel];
            difference = std::max(difference, static_cast<uint32_t>(a > b ? a - b : b - a));
        }
        result.maxChannelDifference = std::max(result.maxChannelDifference, difference);
        for (size_t channel = 0; channel < 4; ++channel) {
            const int a = expected.rgba[pixel * 4 + channel];
            const int b = actual.rgba[pixel * 4 + channel];
            const uint32_t d = static_cast<uint32_t>(a > b ? a - b : b - a);
            result.channelMax[channel] = std::max(result.channelMax[channel], d);
            squaredSum += double(d) * double(d);
        }
        uint8_t* out = &result.diff.rgba[pixel * 4];
        if (difference > channelTolerance) {
            ++result.differingPixels;
            const uint32_t x = static_cast<uint32_t>(pixel % expected.width);
            const uint32_t y = static_cast<uint32_t>(pixel / expected.width);
            result.minX = std::min(result.minX, x);
            result.minY = std::min(result.minY, y);
            result.maxX = std::max(result.maxX, x);
            result.maxY = std::max(result.maxY, y);
            uint32_t& block = blockCounts[size_t{y / kComparisonBlockSize} * blocksPerRow +
                                          x / kComparisonBlockSize];
            ++block;
            result.maxBlockDifferingPixels = std::max(result.maxBlockDifferingPixels, block);
            // The heat ramp beyond tolerance: r = (d - tol) / (255 - tol) in (0, 1], red to
            // yellow over the first half, yellow to white over the second.
            const double ramp = static_cast<double>(difference - channelTolerance) /
                                static_cast<double>(255 - channelTolerance);
            out[0] = 255;
            out[1] = static_cast<uint8_t>(std::lround(255.0 * std::min(1.0, 2.0 * ramp)));
            out[2] = static_cast<uint8_t>(std::lround(255.0 * std::max(0.0, 2.0 * ramp - 1.0)));
        } else {
            // Scaled so that differences just within tolerance still show.
            const uint32_t grey =
                channelTolerance == 0 ? 0 : difference * kMaxDiffGrey / channelTolerance;
            out[0] = out[1] = out[2] = static_cast<uint8_t>(grey);
        }
        out[3] = 255;
    }
    result.differingFraction = pixelCount == 0 ? 0.0
                                               : static_cast<double>(result.differingPixels) /
                                                     static_cast<double>(pixelCount);
    if (result.differingPixels == 0) {
        result.minX = result.minY = 0;
    }
    const double meanSquare =
        pixelCount == 0 ? 0.0 : squaredSum / (4.0 * static_cast<double>(pixelCount));
    result.psnr = meanSquare > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / meanSquare)
                                   : std::numeric_limits<double>::infinity();
    return result;
}

std::optional<ImageJudgement> judgeImages(const Image& expected, const Image& actual,
                                          const ImageTolerance& tolerance) {
    std::optional<ImageComparison> comparison = compareImages(expected, actual, tolerance.channel);
    if (!comparison) {
        return std::nullopt;
    }
    ImageJudgement judgement;
    judgement.within = comparison->differingFraction <= tolerance.maxFraction &&
                       (!tolerance.maxBlockPixels ||
                        comparison->maxBlockDifferingPixels <= *tolerance.maxBlockPixels);
    judgement.comparison = std::move(*comparison);
    return judgement;
}

std::string describeComparison(const ImageComparison& comparison, uint32_t channelTolerance) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "%llu pixels (%.3g%%) differ by more than %u (max %u), at most %u in one %ux%u "
                  "block",
                  static_cast<unsigned long long>(comparison.differingPixels),
                  comparison.differingFraction * 100.0, channelTolerance,
                  comparison.maxChannelDifference, comparison.maxBlockDifferingPixels,
                  kComparisonBlockSize, kComparisonBlockSize);
    std::string out = text;
    if (comparison.differingPixels > 0) {
        std::snprintf(text, sizeof(text), ", within x %u..%u, y %u..%u", comparison.minX,
                      comparison.maxX, comparison.minY, comparison.maxY);
        out += text;
    }
    return out;
}

Image makeContactSheet(std::span<const Image> frames, uint32_t columns) {
    assert(columns > 0);
    Image sheet;
    if (frames.empty() || frames[0].empty()) {
        return sheet;
    }
    const uint32_t frameWidth = frames[0].width;
    const uint32_t frameHeight = frames[0].height;
    // A sheet of fewer frames than columns is only as wide as the frames it holds.
    const uint32_t columnCount =
        std::min(std::max(columns, 1u), static_cast<uint32_t>(frames.size()));
    const uint32_t rowCount =
        static_cast<uint32_t>((frames.size() + columnCount - 1) / columnCount);
    sheet.width = columnCount * frameWidth + (columnCount + 1) * kBorderPixels;
    sheet.height = rowCount * frameHeight + (rowCount + 1) * kBorderPixels;
    sheet.rgba.resize(size_t{sheet.width} * sheet.height * 4);
    for (size_t i = 0; i < sheet.rgba.size(); i += 4) {
        sheet.rgba[i] = sheet.rgba[i + 1] = sheet.rgba[i + 2] = kBorderGrey;
        sheet.rgba[i + 3] = 255;
    }
    for (size_t index = 0; index < frames.size(); ++index) {
        const Image& frame = frames[index];
        assert(frame.width == frameWidth && frame.height == frameHeight);
        if (frame.width != frameWidth || frame.height != frameHeight ||
            frame.rgba.size() != size_t{frameWidth} * frameHeight * 4) {
            continue;  // release builds: leave the cell dark rather than read out of bounds
        }
        const size_t x0 = kBorderPixels + (index % columnCount) * (frameWidth + kBorderPixels);
        const size_t y0 = kBorderPixels + (index / columnCount) * (frameHeight + kBorderPixels);
        const size_t rowBytes = size_t{frameWidth} * 4;
        for (size_t y = 0; y < frameHeight; ++y) {
            std::memcpy(&sheet.rgba[((y0 + y) * sheet.width + x0) * 4], &frame.rgba[y * rowBytes],
                        rowBytes);
        }
    }
    return sheet;
}

}  // namespace morph::io
