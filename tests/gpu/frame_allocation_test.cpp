// After the first frame, MorphRenderer::renderFrame into a reused image allocates nothing on any
// path: weights go to push constants or the mapped active list, the CPU path blends into mapped
// memory with its preallocated workers, and the frame is read back into the image's storage.
// And the whole `render --frames` command (app::runRender: the input, the framing, the loop, the
// PNG queue) allocates per frame nothing that grows with the mesh.
// (Allocations inside Vulkan calls, the validation layer's, are not counted: counting_allocator.h.)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "app/command_support.h"
#include "app/render_command.h"
#include "counting_allocator.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "render/morph_renderer.h"
#include "tools/morph_sheet_gltf.h"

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

struct Allocated {
    uint64_t count = 0;
    uint64_t bytes = 0;
};

template <typename Call>
Allocated counted(const Call& call) {
    gAllocations = 0;
    gAllocatedBytes = 0;
    gAllocationCounting = true;
    call();
    gAllocationCounting = false;
    return {gAllocations.load(), gAllocatedBytes.load()};
}

// `vkmorph render FILE --frames F --size 32x32 --no-msaa --path cpu --out DIR --quiet` as
// app::runRender runs it, with what the framing (viewCamera) and the frame loop
// (renderAnimation: per frame the input, the draw, the read-back, the PNG queue, the contact
// sheet) allocate counted apart. Loading the file and creating the device are left out: the
// driver's shader compiler allocates freely there.
struct RenderAllocations {
    Allocated framing;
    Allocated loop;
};

RenderAllocations renderAllocations(const std::filesystem::path& file, uint32_t frames,
                                    const std::filesystem::path& out) {
    app::RenderCommand command;
    command.source.path = file.string();
    command.source.frameCount = frames;
    command.width = 32;
    command.height = 32;
    command.multisample = false;
    command.path = MorphPath::Cpu;
    command.out = out.string();
    command.quiet = true;
    app::DeviceOptions device;
    device.validation = true;
    RenderAllocations result;
    const std::unique_ptr<app::MorphSource> source = app::openSource(command.source);
    EXPECT_TRUE(source && app::prepareOutput(command.out, true) == app::kExitOk) << file;
    if (!source) {
        return result;
    }
    const std::vector<double> times = source->frameTimes(frames);
    int exitCode = 0;
    std::optional<app::Session> session =
        app::openSession(device, source->instances(), app::rendererOptions(command), &exitCode);
    EXPECT_TRUE(session) << exitCode;
    if (!session) {
        return result;
    }
    Camera camera;
    result.framing = counted([&] { camera = source->viewCamera(command.view.view, times, 1.0f); });
    session->renderer->setCamera(camera);
    result.loop = counted(
        [&] { exitCode = app::renderAnimation(*session, command, *source, frames, camera); });
    EXPECT_EQ(app::closeSession(session, exitCode), 0);
    return result;
}

TEST_F(FrameAllocationTest, renderCommandAllocatesNothingPerFrameThatGrowsWithTheMesh) {
    if (kAddressSanitized) {
        GTEST_SKIP() << "the counting allocator cannot replace operator new under ASan";
    }
    gIgnoreVulkanCalls = true;  // the validation layer and the driver allocate in vkCmd* calls
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(::testing::TempDir()) / "vkmorph_render_allocation_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // A frame's share: what 9 frames allocate beyond 3, over the 6 frames between. The sheets
    // are tools/morph_sheet_gltf.h's (8 dense targets moving every vertex every frame).
    constexpr uint32_t kFew = 3;
    constexpr uint32_t kMany = 9;
    const uint32_t sizes[2] = {2000, 20000};
    RenderAllocations perFrame[2];
    for (int i = 0; i < 2; ++i) {
        morph_sheet::Spec spec;
        spec.vertexCount = sizes[i];
        const fs::path file = dir / ("sheet" + std::to_string(sizes[i]) + ".glb");
        std::ofstream(file, std::ios::binary) << morph_sheet::makeGlb(spec);
        const std::string name = std::to_string(sizes[i]);
        const RenderAllocations few = renderAllocations(file, kFew, dir / (name + "_few"));
        const RenderAllocations many = renderAllocations(file, kMany, dir / (name + "_many"));
        const auto share = [&](const Allocated& a, const Allocated& b) {
            return Allocated{(b.count - a.count) / (kMany - kFew),
                             (b.bytes - a.bytes) / (kMany - kFew)};
        };
        perFrame[i] = {share(few.framing, many.framing), share(few.loop, many.loop)};
        std::printf(
            "N = %u, per frame: framing %llu allocations, %llu bytes; loop %llu "
            "allocations, %llu bytes\n",
            sizes[i], static_cast<unsigned long long>(perFrame[i].framing.count),
            static_cast<unsigned long long>(perFrame[i].framing.bytes),
            static_cast<unsigned long long>(perFrame[i].loop.count),
            static_cast<unsigned long long>(perFrame[i].loop.bytes));
    }
    // Ten times the vertices: the same allocations per frame, and not one more byte per frame
    // for every 20 added vertices (the bytes vary a little with the frames' PNG sizes and hulls).
    const uint64_t slack = (sizes[1] - sizes[0]) / 20;
    EXPECT_EQ(perFrame[1].framing.count, perFrame[0].framing.count);
    EXPECT_LE(perFrame[1].framing.bytes, perFrame[0].framing.bytes + slack);
    EXPECT_EQ(perFrame[1].loop.count, perFrame[0].loop.count);
    EXPECT_LE(perFrame[1].loop.bytes, perFrame[0].loop.bytes + slack);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace morph::test
