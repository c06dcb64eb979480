#include "io/image_io.h"

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>
#include <system_error>

#include <zlib.h>

// Debian's libstb carries the implementation; defining STB_IMAGE_IMPLEMENTATION here would
// duplicate it. PNG writing is our own (encodePng, on zlib): stb's encoder takes its compression
// level from a process-wide variable, so threads could not each pick one, and its deflate is
// several times slower than zlib's (docs/PERFORMANCE.md).
#include <stb_image.h>

#include "io/atomic_file.h"
#include "io/bitmap_font.h"
#include "io/file_read.h"

namespace morph::io {
namespace {

// The contact sheet's border: dark, so the frames (usually on a lighter clear colour) stand out.
constexpr uint8_t kBorderGrey = 32;
constexpr uint32_t kBorderPixels = 2;
// Cells at least this wide get labels at twice the font's size.
constexpr uint32_t kLargeLabelCellWidth = 160;

// The grey of a pixel within tolerance tops out at mid grey, so red marks stay the loudest.
constexpr uint32_t kMaxDiffGrey = 128;

bool failWith(const std::filesystem::path& path, const std::string& problem, std::string* error) {
    if (error != nullptr) {
        *error = path.string() + ": " + problem;
    }
    return false;
}

}  // namespace

namespace {

void appendBigEndian32(std::string& out, uint32_t value) {
    out.push_back(static_cast<char>(value >> 24));
    out.push_back(static_cast<char>(value >> 16));
    out.push_back(static_cast<char>(value >> 8));
    out.push_back(static_cast<char>(value));
}

// A PNG chunk: length, type, data, and the CRC-32 of type and data.
void appendChunk(std::string& out, const char type[4], std::string_view data) {
    appendBigEndian32(out, static_cast<uint32_t>(data.size()));
    const size_t typeAt = out.size();
    out.append(type, 4);
    out.append(data);
    const uLong crc = ::crc32(0, reinterpret_cast<const Bytef*>(out.data() + typeAt),
                              static_cast<uInt>(data.size() + 4));
    appendBigEndian32(out, static_cast<uint32_t>(crc));
}

// The Paeth predictor of the PNG specification: of a (left), b (up) and c (up-left), the one
// closest to p = a + b - c, ties going to a, then b.
inline int paeth(int a, int b, int c) {
    const int pa = std::abs(b - c);          // |p - a|
    const int pb = std::abs(a - c);          // |p - b|
    const int pc = std::abs(a + b - 2 * c);  // |p - c|
    if (pa <= pb && pa <= pc) {
        return a;
    }
    return pb <= pc ? b : c;
}

// PNG's filters: the byte minus its prediction from a (left), b (up) and c (up-left).
enum Filter : uint8_t { kNone = 0, kSub = 1, kUp = 2, kAverage = 3, kPaeth = 4 };
constexpr int kFilterCount = 5;
constexpr size_t kPixelBytes = 4;

inline int predict(int filter, int a, int b, int c) {
    switch (filter) {
        case kSub:
            return a;
        case kUp:
            return b;
        case kAverage:
            return (a + b) >> 1;
        case kPaeth:
            return paeth(a, b, c);
        default:
            return 0;
    }
}

inline uint32_t magnitude(int residual) {
    return static_cast<uint32_t>(std::abs(static_cast<int>(static_cast<int8_t>(residual))));
}

// The filter the PNG specification recommends for a row: the one whose residuals, read as signed
// bytes, have the smallest sum of magnitudes (ties to the lower type). All five sums come from
// one pass over the row. `previous` is the unfiltered row above (zeros for the first row).
int chooseFilter(const uint8_t* row, const uint8_t* previous, size_t bytes) {
    uint32_t cost[kFilterCount] = {0, 0, 0, 0, 0};
    const auto add = [&](int x, int a, int b, int c) {
        cost[kNone] += magnitude(x);
        cost[kSub] += magnitude(x - a);
        cost[kUp] += magnitude(x - b);
        cost[kAverage] += magnitude(x - ((a + b) >> 1));
        cost[kPaeth] += magnitude(x - paeth(a, b, c));
    };
    // The first pixel has nothing to its left (a = c = 0); the rest need no such test.
    for (size_t i = 0; i < std::min(bytes, kPixelBytes); ++i) {
        add(row[i], 0, previous[i], 0);
    }
    for (size_t i = kPixelBytes; i < bytes; ++i) {
        add(row[i], row[i - kPixelBytes], previous[i], previous[i - kPixelBytes]);
    }
    int best = kNone;
    for (int f = 1; f < kFilterCount; ++f) {
        if (cost[f] < cost[best]) {
            best = f;
        }
    }
    return best;
}

// One loop per filter, so the filter is not decided again for every byte.
template <int kFilter>
void filterRowWith(const uint8_t* row, const uint8_t* previous, size_t bytes, uint8_t* out) {
    for (size_t i = 0; i < std::min(bytes, kPixelBytes); ++i) {
        out[i] = static_cast<uint8_t>(row[i] - predict(kFilter, 0, previous[i], 0));
    }
    for (size_t i = kPixelBytes; i < bytes; ++i) {
        out[i] = static_cast<uint8_t>(row[i] - predict(kFilter, row[i - kPixelBytes], previous[i],
                                                       previous[i - kPixelBytes]));
    }
}

void filterRow(int filter, const uint8_t* row, const uint8_t* previous, size_t bytes,
               uint8_t* out) {
    switch (filter) {
        case kSub:
            return filterRowWith<kSub>(row, previous, bytes, out);
        case kUp:
            return filterRowWith<kUp>(row, previous, bytes, out);
        case kAverage:
            return filterRowWith<kAverage>(row, previous, bytes, out);
        case kPaeth:
            return filterRowWith<kPaeth>(row, previous, bytes, out);
        default:
            std::memcpy(out, row, bytes);
    }
}

}  // namespace

std::optional<std::string> encodePng(const Image& image, int compressionLevel, std::string* error) {
    const auto fail = [&](const std::string& problem) -> std::optional<std::string> {
        if (error != nullptr) {
            *error = problem;
        }
        return std::nullopt;
    };
    if (image.empty()) {
        return fail("cannot write an empty image as PNG");
    }
    if (image.width > INT_MAX / 4 || image.height > INT_MAX ||
        image.rgba.size() != uint64_t{image.width} * image.height * 4) {
        return fail("cannot write PNG: " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image holds " +
                    std::to_string(image.rgba.size()) + " bytes");
    }
    if (compressionLevel < kMinPngCompression || compressionLevel > kMaxPngCompression) {
        return fail("PNG compression level " + std::to_string(compressionLevel) + " is outside " +
                    std::to_string(kMinPngCompression) + ".." + std::to_string(kMaxPngCompression));
    }
    // Each row: one filter-type byte, then the filtered bytes. Level 0 stores the data
    // uncompressed, where filtering only costs time, so it keeps filter 0.
    const size_t rowBytes = size_t{image.width} * 4;
    std::vector<uint8_t> filtered((rowBytes + 1) * image.height);
    std::vector<uint8_t> zeros(rowBytes, 0);
    for (size_t y = 0; y < image.height; ++y) {
        const uint8_t* row = &image.rgba[y * rowBytes];
        const uint8_t* previous = y == 0 ? zeros.data() : &image.rgba[(y - 1) * rowBytes];
        uint8_t* out = &filtered[y * (rowBytes + 1)];
        const int filter = compressionLevel == 0 ? kNone : chooseFilter(row, previous, rowBytes);
        out[0] = static_cast<uint8_t>(filter);
        filterRow(filter, row, previous, rowBytes, out + 1);
    }
    uLongf compressedSize = ::compressBound(static_cast<uLong>(filtered.size()));
    std::string compressed(compressedSize, '\0');
    if (::compress2(reinterpret_cast<Bytef*>(compressed.data()), &compressedSize, filtered.data(),
                    static_cast<uLong>(filtered.size()), compressionLevel) != Z_OK) {
        return fail("cannot encode PNG: zlib failed");
    }
    compressed.resize(compressedSize);

    std::string png("\x89PNG\r\n\x1a\n", 8);
    std::string header;
    appendBigEndian32(header, image.width);
    appendBigEndian32(header, image.height);
    header +=
        std::string("\x08\x06\x00\x00\x00", 5);  // 8 bits, RGBA, deflate, adaptive, no interlace
    appendChunk(png, "IHDR", header);
    appendChunk(png, "IDAT", compressed);
    appendChunk(png, "IEND", {});
    return png;
}

bool writePng(const std::filesystem::path& path, const Image& image, std::string* error,
              int compressionLevel) {
    std::string problem;
    const std::optional<std::string> bytes = encodePng(image, compressionLevel, &problem);
    if (!bytes) {
        return failWith(path, problem, error);
    }
    return writeFileAtomically(path, *bytes, error);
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

Image makeContactSheet(std::span<const Image> frames, uint32_t columns,
                       std::span<const std::string> labels) {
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
        if (index < labels.size()) {
            const uint32_t scale = frameWidth >= kLargeLabelCellWidth ? 2 : 1;
            drawLabel(&sheet, labels[index], static_cast<uint32_t>(x0), static_cast<uint32_t>(y0),
                      scale, frameWidth, frameHeight);
        }
    }
    return sheet;
}

}  // namespace morph::io
