// The lit picture's tone map on the device (shaders/shared/tone_map.glsl) against its CPU
// reference (core/tone_map.h), on assets/gltf/white_sphere.gltf: a white, dielectric, half-rough
// sphere, the material that a plain clamp blows out. Without tone mapping most of the sphere is
// at 250 or above in every channel; Khronos PBR Neutral and ACES keep its shading (few pixels
// that bright, a wide range of levels). The device's neutral picture is predicted pixel by
// pixel from an untone-mapped render two stops darker (so nothing clips): the radiance it
// encodes, L = 4 (p / 255)^2.2, through toneMapPbrNeutral and the display gamma.
#include <cmath>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "core/asset.h"
#include "core/camera.h"
#include "core/tone_map.h"
#include "gpu/gpu_test_support.h"
#include "io/gltf_loader.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

constexpr uint32_t kSize = 64;

class ToneMapRenderTest : public GpuTest {
protected:
    void SetUp() override {
        GpuTest::SetUp();
        if (IsSkipped() || HasFailure()) {
            return;
        }
        std::string error;
        const std::filesystem::path path =
            std::filesystem::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / "white_sphere.gltf";
        std::optional<Asset> asset = io::loadGltf(path, &error);
        ASSERT_TRUE(asset) << error;
        mMesh = asset->meshes.at(0).primitives.at(0).mesh;
        ASSERT_EQ(mMesh.materials.size(), 1u);
        ASSERT_EQ(mMesh.materials[0].baseColorFactor, glm::vec4(1.0f));
    }

    Image render(ToneMap toneMap, float exposureEv) {
        render::RendererOptions options;
        options.width = kSize;
        options.height = kSize;
        options.multisample = false;  // every pixel is one shaded sample: none is an average
        options.toneMap = toneMap;
        options.exposureEv = exposureEv;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, mMesh, options, &error);
        EXPECT_TRUE(renderer) << error;
        if (!renderer) {
            return {};
        }
        Bounds bounds;
        for (const Vertex& v : mMesh.neutral) {
            bounds.add(v.position);
        }
        renderer->setCamera(frameBounds(bounds, 1.0f));
        const float weights[] = {0.0f};
        return renderer->renderFrame(weights, glm::mat4(1.0f));
    }

    MorphMesh mMesh;
};

// The pixels the sphere covers: those that differ from the clear colour.
std::vector<size_t> spherePixels(const Image& image) {
    std::vector<size_t> pixels;
    const std::array<float, 4> clear = render::kDefaultBackground;
    for (size_t p = 0; p < size_t{image.width} * image.height; ++p) {
        for (int c = 0; c < 3; ++c) {
            if (std::abs(int{image.rgba[p * 4 + c]} - int(std::lround(clear[c] * 255.0f))) > 1) {
                pixels.push_back(p);
                break;
            }
        }
    }
    return pixels;
}

// The pixels of `pixels` at 250 or more in R, G and B.
std::vector<size_t> blownOut(const Image& image, const std::vector<size_t>& pixels) {
    std::vector<size_t> blown;
    for (size_t p : pixels) {
        if (image.rgba[p * 4] >= 250 && image.rgba[p * 4 + 1] >= 250 &&
            image.rgba[p * 4 + 2] >= 250) {
            blown.push_back(p);
        }
    }
    return blown;
}

size_t distinctGreens(const Image& image, const std::vector<size_t>& pixels) {
    std::set<int> levels;
    for (size_t p : pixels) {
        levels.insert(image.rgba[p * 4 + 1]);
    }
    return levels.size();
}

TEST_F(ToneMapRenderTest, whiteKeepsItsShadingWhereAClampBlowsItOut) {
    const Image clamped = render(ToneMap::None, 0.0f);
    const std::vector<size_t> pixels = spherePixels(clamped);
    // The sphere fills a good part of the frame (its bounding box's sphere is framed).
    ASSERT_GT(pixels.size(), size_t{kSize * kSize / 6});
    const auto share = [&](const std::vector<size_t>& some) {
        return static_cast<double>(some.size()) / static_cast<double>(pixels.size());
    };
    // The part the clamp flattens: nearly half the sphere, in at most 6 levels (the operators
    // roll it off into 9 or more: they compress highlights, which is the point).
    const std::vector<size_t> flattened = blownOut(clamped, pixels);
    std::printf("white sphere, share of pixels >= 250: none %.3f (%zu levels there)",
                share(flattened), distinctGreens(clamped, flattened));
    EXPECT_GT(share(flattened), 0.4);
    EXPECT_LE(distinctGreens(clamped, flattened), 6u);
    for (ToneMap toneMap : {ToneMap::Neutral, ToneMap::Aces}) {
        SCOPED_TRACE(toString(toneMap));
        const Image mapped = render(toneMap, 0.0f);
        ASSERT_EQ(spherePixels(mapped), pixels);
        // Almost nothing that bright, and the flattened part shaded again.
        std::printf(", %s %.3f (%zu levels)", toString(toneMap), share(blownOut(mapped, pixels)),
                    distinctGreens(mapped, flattened));
        EXPECT_LT(share(blownOut(mapped, pixels)), 0.05);
        EXPECT_GE(distinctGreens(mapped, flattened), 9u);
    }
    std::printf("\n");
}

TEST_F(ToneMapRenderTest, deviceNeutralIsTheCpuReference) {
    const Image dark = render(ToneMap::None, -2.0f);
    const Image neutral = render(ToneMap::Neutral, 0.0f);
    const std::vector<size_t> pixels = spherePixels(neutral);
    ASSERT_FALSE(pixels.empty());
    double sum = 0.0;
    int largest = 0;
    for (size_t p : pixels) {
        // The operator works on the colour as a whole (its minimum and its peak), not per channel.
        glm::vec3 radiance;
        for (int c = 0; c < 3; ++c) {
            ASSERT_LT(dark.rgba[p * 4 + c], 255) << "clipped at -2 EV";
            radiance[c] = static_cast<float>(4.0 * std::pow(dark.rgba[p * 4 + c] / 255.0, 2.2));
        }
        const glm::vec3 mapped = toneMapPbrNeutral(radiance);
        for (int c = 0; c < 3; ++c) {
            const double expected = 255.0 * std::pow(std::clamp(mapped[c], 0.0f, 1.0f), 1.0 / 2.2);
            const int difference =
                static_cast<int>(std::lround(std::abs(expected - neutral.rgba[p * 4 + c])));
            sum += difference;
            largest = std::max(largest, difference);
        }
    }
    const double mean = sum / static_cast<double>(3 * pixels.size());
    std::printf("neutral on the device against the CPU reference: mean %.3f, largest %d\n", mean,
                largest);
    // The darker render's 8 bits limit the radiance it gives back, most in the shadows.
    EXPECT_LT(mean, 0.75);
    EXPECT_LE(largest, 3);
    // The exposure scales before the operator: one stop brighter is brighter everywhere lit.
    const Image brighter = render(ToneMap::Neutral, 1.0f);
    size_t darkerThanBefore = 0;
    for (size_t p : pixels) {
        darkerThanBefore += brighter.rgba[p * 4 + 1] < neutral.rgba[p * 4 + 1] ? 1 : 0;
    }
    EXPECT_EQ(darkerThanBefore, 0u);
}

}  // namespace
}  // namespace morph::test
