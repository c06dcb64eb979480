// Golden images of the bundled default morph set, one per weight set, each rendered by every
// path and compared with the same PNG by the golden verdict of image_checks.h (a per-channel
// tolerance, a cap on the share of pixels beyond it, no localized cluster). On a mismatch the
// actual image and a diff land in build/test-output/.
//
// The goldens are lavapipe renders (assets/golden/default/). To regenerate after an intended
// change of the picture:  VKMORPH_UPDATE_GOLDEN=1 build/tests/gpu_tests --gtest_filter='Golden*'
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/morph.h"
#include "gpu/default_morph_set.h"
#include "gpu/gpu_test_support.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"
#include "io/obj_loader.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

namespace fs = std::filesystem;
using render::MorphPath;

// The tolerance (tests/gpu/image_checks.h): 8/255 per channel on at most 0.5% of the pixels, and
// no localized cluster of differing pixels.
constexpr uint32_t kSize = 256;

struct GoldenCase {
    const char* name;
    std::vector<float> weights;  // cube, star, twist
};

const GoldenCase kCases[] = {
    {"neutral", {0.0f, 0.0f, 0.0f}},
    {"cube", {1.0f, 0.0f, 0.0f}},
    {"star_twist", {0.0f, 0.6f, 0.5f}},
};

class GoldenTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {};

TEST_P(GoldenTest, defaultMorphSetMatchesGolden) {
    if (!isLavapipe()) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    const MorphPath path = GetParam();
    std::string error;
    const std::optional<MorphMesh> mesh = loadDefaultMorphSet(&error);
    ASSERT_TRUE(mesh) << error;
    render::RendererOptions options;
    options.width = kSize;
    options.height = kSize;
    options.path = path;
    auto renderer = render::MorphRenderer::create(*mContext, *mesh, options, &error);
    ASSERT_TRUE(renderer) << error;

    const bool update = std::getenv("VKMORPH_UPDATE_GOLDEN") != nullptr;
    const fs::path goldenDir = fs::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "default";
    const fs::path outputDir = fs::path(VKMORPH_BINARY_DIR) / "test-output" / "golden";
    for (const GoldenCase& c : kCases) {
        SCOPED_TRACE(c.name);
        const Image actual = renderer->renderFrame(c.weights, glm::mat4(1.0f));
        const std::string fileName =
            std::string(c.name) + "_" + std::to_string(kSize) + "x" + std::to_string(kSize);
        const fs::path goldenPath = goldenDir / (fileName + ".png");
        if (update && path == MorphPath::Cpu) {
            // The CPU path is the reference, so it is the one that writes the goldens.
            fs::create_directories(goldenDir);
            ASSERT_TRUE(io::writePng(goldenPath, actual, &error)) << error;
        }
        const std::optional<Image> golden = io::readPng(goldenPath, &error);
        ASSERT_TRUE(golden) << error << " (regenerate with VKMORPH_UPDATE_GOLDEN=1)";
        const ImageVerdict verdict = goldenVerdict(*golden, actual);
        std::printf("golden %s %s: %s\n", c.name, render::toString(path), verdict.message.c_str());
        if (!verdict.ok) {
            fs::create_directories(outputDir);
            const std::string stem = fileName + "_" + render::toString(path);
            io::writePng(outputDir / (stem + "_actual.png"), actual, &error);
            io::writePng(outputDir / (stem + "_diff.png"), verdict.comparison.diff, &error);
        }
        EXPECT_TRUE(verdict.ok) << verdict.message << "; see " << outputDir;
    }
}

INSTANTIATE_TEST_SUITE_P(AllPaths, GoldenTest,
                         ::testing::Values(MorphPath::Cpu, MorphPath::Vertex, MorphPath::Compute),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

}  // namespace
}  // namespace morph::test
