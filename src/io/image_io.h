// RGBA8 images: PNG write (atomic) and read via stb, comparison for golden tests, contact sheets.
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

// Encodes and writes under a temporary name, then renames (see atomic_file.h).
bool writePng(const std::filesystem::path& path, const Image& image, std::string* error);

// Any PNG stb can decode, converted to RGBA8.
std::optional<Image> readPng(const std::filesystem::path& path, std::string* error);

struct ImageComparison {
    uint32_t maxChannelDifference = 0;  // largest |a - b| over all channels of all pixels
    uint64_t differingPixels = 0;       // pixels with some channel differing by > tolerance
    double differingFraction = 0.0;     // differingPixels / pixel count
    Image diff;  // per pixel: red where over tolerance, grey = scaled difference elsewhere
};

// Compares two images of equal size (asserted by the caller: returns nullopt otherwise).
std::optional<ImageComparison> compareImages(const Image& expected, const Image& actual,
                                             uint32_t channelTolerance);

// Tiles frames of equal size left to right, top to bottom, `columns` per row, separated and
// surrounded by a 2-pixel dark border. Frames that differ in size are a caller bug (asserted).
Image makeContactSheet(std::span<const Image> frames, uint32_t columns);

}  // namespace morph::io
