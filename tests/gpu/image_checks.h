// The image checks every picture test uses (golden images, the same frame through every path,
// the glTF goldens of the CLI), so that all of them see the same errors.
//   Golden: within 8/255 per channel everywhere but at most 0.5 % of the pixels, AND no 8x8
//     block with more than kMaxGoldenBlockPixels pixels beyond that: MSAA edges and lighting
//     round differently between lavapipe builds and between the paths' floats, which scatters
//     single pixels along edges, while a wrong region of geometry (11 unmorphed vertices on the
//     blob) fills whole blocks and is caught on any driver.
//   Cross-path: the vertex, compute and cpu paths draw identical positions up to float rounding,
//     so on one device their images agree to the pixels that rasterizing the same triangles can
//     differ by: none on lavapipe (measured byte-identical), and elsewhere at most a few pixels,
//     never a block.
#pragma once

#include <string>

#include "core/image.h"
#include "io/image_io.h"

namespace morph::test {

inline constexpr uint32_t kGoldenChannelTolerance = 8;
inline constexpr double kGoldenMaxDifferingFraction = 0.005;
inline constexpr uint32_t kMaxGoldenBlockPixels = 6;
inline constexpr uint32_t kCrossPathChannelTolerance = 8;
inline constexpr uint64_t kMaxCrossPathPixels = 8;
inline constexpr uint32_t kMaxCrossPathBlockPixels = 2;

struct ImageVerdict {
    bool ok = false;
    std::string message;  // what differs, for the failure message
    io::ImageComparison comparison;
};

// The golden tolerance, as `vkmorph diff --tolerance 8 --max-fraction 0.005` judges it, plus the
// block criterion.
inline io::ImageTolerance goldenTolerance() {
    return {kGoldenChannelTolerance, kGoldenMaxDifferingFraction, kMaxGoldenBlockPixels};
}

inline ImageVerdict goldenVerdict(const Image& golden, const Image& actual) {
    ImageVerdict verdict;
    std::optional<io::ImageJudgement> judgement =
        io::judgeImages(golden, actual, goldenTolerance());
    if (!judgement) {
        verdict.message = "the sizes differ";
        return verdict;
    }
    verdict.ok = judgement->within;
    verdict.message = io::describeComparison(judgement->comparison, kGoldenChannelTolerance);
    verdict.comparison = std::move(judgement->comparison);
    return verdict;
}

// `exact`: the device is known to draw the paths byte-identically (lavapipe).
inline ImageVerdict crossPathVerdict(const Image& reference, const Image& actual, bool exact) {
    ImageVerdict verdict;
    const uint32_t tolerance = exact ? 0 : kCrossPathChannelTolerance;
    const double pixelCount = static_cast<double>(reference.width) * reference.height;
    const double maxFraction =
        exact || pixelCount == 0.0 ? 0.0 : static_cast<double>(kMaxCrossPathPixels) / pixelCount;
    std::optional<io::ImageJudgement> judgement = io::judgeImages(
        reference, actual,
        {tolerance, maxFraction, exact ? std::nullopt : std::optional(kMaxCrossPathBlockPixels)});
    if (!judgement) {
        verdict.message = "the sizes differ";
        return verdict;
    }
    verdict.ok = judgement->within;
    verdict.message = io::describeComparison(judgement->comparison, tolerance);
    verdict.comparison = std::move(judgement->comparison);
    return verdict;
}

}  // namespace morph::test
