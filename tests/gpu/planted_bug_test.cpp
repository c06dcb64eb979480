// The image checks see small geometry errors: with 11 of the blob's 2,562 vertices left
// unmorphed on the GPU (render::setUnmorphedVerticesForTests), the golden verdict and the
// cross-path verdict of image_checks.h must both fail, on the cube pose, where an unmorphed
// vertex stays on the sphere while its neighbours move out to the cube. Without the planted bug
// the same frames pass, so the failure is the bug's.
#include <filesystem>

#include <gtest/gtest.h>

#include "gpu/default_morph_set.h"
#include "gpu/gpu_test_support.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

using render::MorphPath;

constexpr uint32_t kSize = 256;  // the goldens' size
constexpr uint32_t kUnmorphedVertices = 11;

class PlantedBugTest : public GpuTest {
protected:
    void TearDown() override {
        render::setUnmorphedVerticesForTests(0);
        GpuTest::TearDown();
    }

    Image render(MorphPath path, uint32_t unmorphed) {
        render::setUnmorphedVerticesForTests(unmorphed);
        std::string error;
        const std::optional<MorphMesh> mesh = loadDefaultMorphSet(&error);
        EXPECT_TRUE(mesh) << error;
        if (!mesh) {
            return Image{};
        }
        render::RendererOptions options;
        options.width = kSize;
        options.height = kSize;
        options.path = path;
        options.toneMap = ToneMap::None;  // as the default/ goldens are drawn
        auto renderer = render::MorphRenderer::create(*mContext, *mesh, options, &error);
        EXPECT_TRUE(renderer) << error;
        render::setUnmorphedVerticesForTests(0);
        const float cube[] = {1.0f, 0.0f, 0.0f};
        return renderer ? renderer->renderFrame(cube, glm::mat4(1.0f)) : Image{};
    }
};

TEST_F(PlantedBugTest, elevenUnmorphedVerticesFailTheImageChecks) {
    const Image reference = render(MorphPath::Cpu, 0);
    std::string error;
    const std::optional<Image> golden =
        io::readPng(std::filesystem::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "default" /
                        ("cube_" + std::to_string(kSize) + "x" + std::to_string(kSize) + ".png"),
                    &error);
    ASSERT_TRUE(golden) << error;
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute}) {
        SCOPED_TRACE(render::toString(path));
        const Image correct = render(path, 0);
        const Image planted = render(path, kUnmorphedVertices);
        // Cross-path, as on any driver (not only the exact form lavapipe allows).
        const ImageVerdict correctAcross = crossPathVerdict(reference, correct, false);
        const ImageVerdict plantedAcross = crossPathVerdict(reference, planted, false);
        std::printf("planted bug, %s path vs cpu: %s\n", render::toString(path),
                    plantedAcross.message.c_str());
        EXPECT_TRUE(correctAcross.ok) << correctAcross.message;
        EXPECT_FALSE(plantedAcross.ok)
            << "the cross-path check missed the bug: " << plantedAcross.message;
        if (isLavapipe()) {
            const ImageVerdict correctGolden = goldenVerdict(*golden, correct);
            const ImageVerdict plantedGolden = goldenVerdict(*golden, planted);
            std::printf("planted bug, %s path vs golden: %s\n", render::toString(path),
                        plantedGolden.message.c_str());
            EXPECT_TRUE(correctGolden.ok) << correctGolden.message;
            EXPECT_FALSE(plantedGolden.ok)
                << "the golden check missed the bug: " << plantedGolden.message;
            // The global fraction alone would have let it pass: the block measure decides.
            EXPECT_LE(plantedGolden.comparison.differingFraction, kGoldenMaxDifferingFraction);
        }
    }
}

}  // namespace
}  // namespace morph::test
