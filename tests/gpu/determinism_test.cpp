// Determinism: the same mesh, weights and camera give the same PNG bytes every time, so a golden
// or a cached frame can be compared byte for byte. Per path that must hold on any device: two
// renderer instances (fresh buffers, pipelines and images) produce identical files. Across paths
// the float operations may differ in order (GPU fma vs the CPU blend), so in general the paths
// agree up to a few scattered pixels; on lavapipe they are measured byte-identical (max channel
// difference 0 at 128x128 with 4x MSAA), which is asserted there so a change is noticed.
#include <filesystem>
#include <fstream>
#include <sstream>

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

constexpr uint32_t kSize = 128;

const std::vector<float> kWeightSets[] = {
    {0.0f, 0.0f, 0.0f},
    {1.0f, 0.0f, 0.0f},
    {0.0f, 0.6f, 0.5f},
    {0.35f, -0.2f, 0.8f},
};

class DeterminismTest : public GpuTest {
protected:
    void SetUp() override {
        GpuTest::SetUp();
        if (IsSkipped() || HasFatalFailure()) {
            return;
        }
        std::string error;
        mMesh = loadDefaultMorphSet(&error);
        ASSERT_TRUE(mMesh) << error;
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        mDir = fs::path(VKMORPH_BINARY_DIR) / "test-output" / "determinism" / info->name();
        fs::remove_all(mDir);
        fs::create_directories(mDir);
    }

    // One frame per weight set from a fresh renderer.
    std::vector<Image> renderAll(MorphPath path) {
        render::RendererOptions options;
        options.width = kSize;
        options.height = kSize;
        options.path = path;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, *mMesh, options, &error);
        EXPECT_TRUE(renderer) << error;
        std::vector<Image> images;
        if (renderer) {
            for (const std::vector<float>& weights : kWeightSets) {
                images.push_back(renderer->renderFrame(weights, glm::mat4(1.0f)));
            }
        }
        return images;
    }

    // The bytes `vkmorph render` would write for the image.
    std::string pngBytes(const Image& image, const std::string& name) {
        const fs::path path = mDir / (name + ".png");
        std::string error;
        EXPECT_TRUE(io::writePng(path, image, &error)) << error;
        std::ifstream in(path, std::ios::binary);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }

    std::optional<MorphMesh> mMesh;
    fs::path mDir;
};

TEST_F(DeterminismTest, eachPathGivesIdenticalPngBytesAcrossRenderers) {
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu}) {
        SCOPED_TRACE(render::toString(path));
        const std::vector<Image> first = renderAll(path);
        const std::vector<Image> second = renderAll(path);
        ASSERT_EQ(first.size(), std::size(kWeightSets));
        ASSERT_EQ(second.size(), first.size());
        for (size_t i = 0; i < first.size(); ++i) {
            const std::string stem = std::string(render::toString(path)) + std::to_string(i);
            const std::string a = pngBytes(first[i], stem + "_a");
            const std::string b = pngBytes(second[i], stem + "_b");
            EXPECT_FALSE(a.empty());
            EXPECT_TRUE(a == b) << "weight set " << i << ": PNG bytes differ between two runs";
        }
        // Not vacuous: the weights change the picture.
        EXPECT_NE(first[0].rgba, first[1].rgba);
    }
}

// The same frame through every path: identical images on lavapipe (measured byte-identical), and
// elsewhere no more than the few scattered pixels that rasterizing identical positions can
// differ by (image_checks.h, crossPathVerdict), never the 0.5 % a golden allows.
TEST_F(DeterminismTest, pathsDrawTheSameFrame) {
    const std::vector<Image> cpu = renderAll(MorphPath::Cpu);
    ASSERT_EQ(cpu.size(), std::size(kWeightSets));
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute}) {
        SCOPED_TRACE(render::toString(path));
        const std::vector<Image> gpu = renderAll(path);
        ASSERT_EQ(gpu.size(), cpu.size());
        for (size_t i = 0; i < cpu.size(); ++i) {
            const ImageVerdict verdict = crossPathVerdict(cpu[i], gpu[i], isLavapipe());
            std::printf("cross-path: %s vs cpu, weight set %zu: %s\n", render::toString(path), i,
                        verdict.message.c_str());
            EXPECT_TRUE(verdict.ok) << "weight set " << i << ": " << verdict.message;
            if (isLavapipe()) {
                EXPECT_EQ(pngBytes(cpu[i], "cpu" + std::to_string(i)),
                          pngBytes(gpu[i], render::toString(path) + std::to_string(i)));
            }
        }
    }
}

}  // namespace
}  // namespace morph::test
