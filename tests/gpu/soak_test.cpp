// Soak: the bundled scene rendered for 10,000 frames through one renderer, validated. A leak of a
// few hundred bytes per frame (a buffer, a descriptor set, a command buffer not reused) would
// show here as megabytes of resident memory; a validation message at frame 7,000 would show
// here and nowhere else. The image is tiny so the run measures per-frame overhead, not fill.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/morph.h"
#include "core/scene.h"
#include "gpu/gpu_test_support.h"
#include "io/obj_loader.h"
#include "io/scene_loader.h"
#include "render/morph_renderer.h"
#include "vk/leak_check_support.h"

#if defined(VKMORPH_ADDRESS_SANITIZED)
#include <sanitizer/allocator_interface.h>
#endif

namespace morph::test {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kFrames = 10000;
constexpr uint32_t kWarmUpFrames = 500;
constexpr uint32_t kSize = 32;
// Allocator pools, the driver's lazily built pipeline variants and the validation layer's
// bookkeeping settle during the warm-up; after it, growth beyond this is a leak.
constexpr double kMaxGrowthMiB = 2.0;

// What the test holds flat. Normally resident memory, which any leak raises: ours, the driver's
// or the validation layer's, heap or mapped. Under AddressSanitizer freed blocks wait in a
// quarantine of up to 256 MiB before reuse, so resident memory climbs with the quarantine and
// says nothing; there the allocator's count of live heap bytes (every malloc in the process,
// the driver's included) is what a leak raises.
#if defined(VKMORPH_ADDRESS_SANITIZED)
constexpr const char* kMeasured = "live heap";
double measuredMiB() {
    return static_cast<double>(__sanitizer_get_current_allocated_bytes()) / (1024.0 * 1024.0);
}
#else
constexpr const char* kMeasured = "RSS";
double measuredMiB() {
    std::ifstream statm("/proc/self/statm");
    long long size = 0;
    long long resident = 0;
    statm >> size >> resident;
    return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) /
           (1024.0 * 1024.0);
}
#endif

using SoakTest = GpuTest;

TEST_F(SoakTest, tenThousandSceneFramesKeepMemoryFlatAndValidationSilent) {
    if (!fs::exists("/proc/self/statm")) {
        GTEST_SKIP() << "no /proc/self/statm to read resident memory from";
    }
    std::string error;
    const std::optional<io::SceneFile> scene =
        io::loadScene(fs::path(VKMORPH_SOURCE_DIR) / "assets" / "default.json", &error);
    ASSERT_TRUE(scene) << error;
    ASSERT_TRUE(scene->gltfPath.empty());
    const std::optional<MorphMesh> mesh =
        io::loadObjMorphSet(scene->neutralPath, scene->targetPaths, &error);
    ASSERT_TRUE(mesh) << error;

    render::RendererOptions options;
    options.width = kSize;
    options.height = kSize;
    auto renderer = render::MorphRenderer::create(*mContext, *mesh, options, &error);
    ASSERT_TRUE(renderer) << error;
    // The scene's keyframes stay within 2.6 of the origin; the blob is about unit size.
    renderer->setCamera(frameSphere(glm::vec3(0.0f), 3.8f, 1.0f));

    const uint32_t targetCount = mesh->targetCount();
    // The checksum is the number of the object's pixels (those that differ from the background
    // in the corner, which the framing keeps clear) over every frame: it uses every read-back,
    // and a frame that drew nothing is counted and fails the test.
    uint64_t checksum = 0;
    uint32_t emptyFrames = 0;
    auto renderRange = [&](uint32_t first, uint32_t last) {
        for (uint32_t frame = first; frame < last; ++frame) {
            const FrameState state = evaluateScene(
                scene->animation, targetCount, sceneFrameTime(scene->animation, frame, kFrames));
            const Image image = renderer->renderFrame(state.weights, glm::mat4(state.model));
            uint64_t objectPixels = 0;
            for (size_t p = 0; p < image.rgba.size(); p += 4) {
                objectPixels += std::memcmp(&image.rgba[p], &image.rgba[0], 4) != 0 ? 1 : 0;
            }
            emptyFrames += objectPixels == 0 ? 1 : 0;
            checksum += objectPixels;
        }
    };

    renderRange(0, kWarmUpFrames);
    const double before = measuredMiB();
    const auto start = std::chrono::steady_clock::now();
    renderRange(kWarmUpFrames, kFrames);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double after = measuredMiB();

    std::printf(
        "soak: %u frames at %ux%u on %s (%s path): %s %.2f MiB after %u warm-up frames, "
        "%.2f MiB at the end (%+.2f MiB); %.0f frames/s; checksum %llu\n",
        kFrames, kSize, kSize, mContext->gpu().name.c_str(), render::toString(renderer->path()),
        kMeasured, before, kWarmUpFrames, after, after - before,
        (kFrames - kWarmUpFrames) / seconds, static_cast<unsigned long long>(checksum));
    EXPECT_LE(after - before, kMaxGrowthMiB)
        << kMeasured << " grew by " << after - before << " MiB over " << kFrames - kWarmUpFrames
        << " frames";
    EXPECT_EQ(emptyFrames, 0u) << "frames in which the object was not drawn";
    EXPECT_GT(checksum, uint64_t{kFrames}) << "the object covers more than a pixel per frame";
    // The fixture's TearDown checks the validation count after the device is destroyed, which is
    // when a per-frame leak of Vulkan objects would be reported.
}

}  // namespace
}  // namespace morph::test
