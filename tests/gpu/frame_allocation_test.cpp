// After the first frame, MorphRenderer::renderFrame into a reused image allocates nothing on any
// path: weights go to push constants or the mapped active list, the CPU path blends into mapped
// memory with its preallocated workers, and the frame is read back into the image's storage.
// (Allocations inside Vulkan calls, the validation layer's, are not counted: counting_allocator.h.)
#include <vector>

#include <gtest/gtest.h>

#include "counting_allocator.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

using render::MorphPath;

class FrameAllocationTest : public GpuTest {};

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitized = true;
#else
constexpr bool kAddressSanitized = false;
#endif
#else
constexpr bool kAddressSanitized = false;
#endif

TEST_F(FrameAllocationTest, framesAfterTheFirstAllocateNothing) {
    if (kAddressSanitized) {
        // AddressSanitizer replaces operator new itself; with this file's replacement too,
        // memory that a shared library (the validation layer, libstdc++) allocates through
        // ASan's operator new reaches this file's delete and is reported as a mismatch. The
        // plain ctest stage runs this test.
        GTEST_SKIP() << "the counting allocator cannot replace operator new under ASan";
    }
    gIgnoreVulkanCalls = true;  // the validation layer allocates inside vkCmd* calls
    {
        // Warm backtrace's own lazy loading up before anything is counted.
        void* frame[1];
        backtrace(frame, 1);
    }
    // 2 targets travel in push constants, 9 in the active list; the 9-target mesh is drawn twice.
    const MorphMesh small = randomMorphMesh(500, 2, 1);
    MorphMesh large = randomMorphMesh(700, 9, 2);
    // Materials: an opaque single-sided run and a blended one, so the frame also sorts the
    // blended runs of both instances back to front and picks a winding per instance.
    const uint32_t half = static_cast<uint32_t>(large.triangleIndices.size() / 6 * 3);
    Material glass;
    glass.alphaMode = AlphaMode::Blend;
    glass.baseColorFactor.a = 0.5f;
    large.materials = {Material{}, glass};
    large.materialRanges = {{0, half, 0},
                            {half, static_cast<uint32_t>(large.triangleIndices.size()) - half, 1}};
    const MorphMesh* const instances[] = {&small, &large, &large};
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu}) {
        SCOPED_TRACE(render::toString(path));
        render::RendererOptions options;
        options.width = 40;
        options.height = 24;
        options.path = path;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, instances, options, &error);
        ASSERT_TRUE(renderer) << error;
        std::vector<std::vector<float>> weights = {std::vector<float>(2, 0.5f),
                                                   std::vector<float>(9, 0.25f),
                                                   std::vector<float>(9, -0.5f)};
        std::vector<render::InstanceFrame> frames(3);
        for (size_t i = 0; i < frames.size(); ++i) {
            frames[i].weights = weights[i];
        }
        frames[2].model[0][0] = -1.0f;  // a mirroring instance: the other winding is front
        Image image;
        renderer->renderFrame(frames, image);  // the first frame may size the image

        gAllocations = 0;
        gAllocationCounting = true;
        for (int frame = 2; frame <= 10; ++frame) {
            for (std::vector<float>& w : weights) {
                for (size_t k = 0; k < w.size(); ++k) {
                    // Weights change every frame, zeros included, so the active list changes.
                    w[k] = (frame + static_cast<int>(k)) % 3 == 0
                               ? 0.0f
                               : 0.1f * static_cast<float>(frame);
                }
            }
            frames[1].model[3][0] = 0.01f * static_cast<float>(frame);
            renderer->renderFrame(frames, image);
        }
        gAllocationCounting = false;
        EXPECT_EQ(gAllocations.load(), 0u) << "allocations in frames 2..10";
        EXPECT_EQ(image.width, 40u);
        EXPECT_EQ(image.rgba.size(), size_t{40} * 24 * 4);

        // The counter itself works: a frame returned by value allocates its image.
        gAllocations = 0;
        gAllocationCounting = true;
        const Image fresh = renderer->renderFrame(frames);
        gAllocationCounting = false;
        EXPECT_GE(gAllocations.load(), 1u);
        EXPECT_EQ(fresh.rgba, image.rgba);
    }
}

}  // namespace
}  // namespace morph::test
