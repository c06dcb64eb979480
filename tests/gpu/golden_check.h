// One golden check for every GPU picture test: the CPU path (the reference) writes the golden
// when VKMORPH_UPDATE_GOLDEN is set, every path is judged by goldenVerdict (image_checks.h), and
// a failure leaves the frame and its difference image under build/test-output/golden/.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/image.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"
#include "render/morph_renderer.h"

namespace morph::test {

// Compares `actual` with goldenDir/fileName.png as drawn on `path`.
inline void expectMatchesGolden(const std::filesystem::path& goldenDir, const std::string& fileName,
                                render::MorphPath path, const Image& actual) {
    namespace fs = std::filesystem;
    const fs::path goldenPath = goldenDir / (fileName + ".png");
    std::string error;
    if (std::getenv("VKMORPH_UPDATE_GOLDEN") != nullptr && path == render::MorphPath::Cpu) {
        fs::create_directories(goldenDir);
        ASSERT_TRUE(io::writePng(goldenPath, actual, &error)) << error;
    }
    const std::optional<Image> golden = io::readPng(goldenPath, &error);
    ASSERT_TRUE(golden) << error << " (regenerate with VKMORPH_UPDATE_GOLDEN=1)";
    const ImageVerdict verdict = goldenVerdict(*golden, actual);
    std::printf("golden %s %s: %s\n", fileName.c_str(), render::toString(path),
                verdict.message.c_str());
    const fs::path outputDir = fs::path(VKMORPH_BINARY_DIR) / "test-output" / "golden";
    if (!verdict.ok) {
        fs::create_directories(outputDir);
        const std::string stem = fileName + "_" + render::toString(path);
        io::writePng(outputDir / (stem + "_actual.png"), actual, &error);
        io::writePng(outputDir / (stem + "_diff.png"), verdict.comparison.diff, &error);
    }
    EXPECT_TRUE(verdict.ok) << verdict.message << "; see " << outputDir;
}

}  // namespace morph::test
