// Golden images of the bundled default morph set, one per weight set, each rendered by every
// path and compared with the same PNG by the golden verdict of image_checks.h (a per-channel
// tolerance, a cap on the share of pixels beyond it, no localized cluster). On a mismatch the
// actual image and a diff land in build/test-output/.
//
// The goldens are lavapipe renders (assets/golden/default/), drawn without tone mapping
// (--tone-map none: the pictures vkmorph drew before it tone mapped). To regenerate after an
// intended change of the picture:
//     VKMORPH_UPDATE_GOLDEN=1 build/tests/gpu_tests --gtest_filter='Golden*'
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <tuple>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/morph.h"
#include "gpu/default_morph_set.h"
#include "gpu/golden_check.h"
#include "gpu/gpu_test_support.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"
#include "io/obj_loader.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

namespace fs = std::filesystem;
using render::MorphPath;
using render::Shading;

// The tolerance (tests/gpu/image_checks.h): 8/255 per channel on at most 0.5% of the pixels, and
// no localized cluster of differing pixels.
constexpr uint32_t kSize = 256;
constexpr uint32_t kShadingSize = 128;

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
    if (!goldensApply()) {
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
    // These goldens are the pictures from before tone mapping, unchanged: ToneMap::None draws
    // them still (the other lit goldens are drawn with the default, Khronos PBR Neutral).
    options.toneMap = ToneMap::None;
    auto renderer = render::MorphRenderer::create(*mContext, *mesh, options, &error);
    ASSERT_TRUE(renderer) << error;

    const fs::path goldenDir = fs::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "default";
    for (const GoldenCase& c : kCases) {
        SCOPED_TRACE(c.name);
        const Image actual = renderer->renderFrame(c.weights, glm::mat4(1.0f));
        expectMatchesGolden(
            goldenDir,
            std::string(c.name) + "_" + std::to_string(kSize) + "x" + std::to_string(kSize), path,
            actual);
    }
}

// The shading views of the default morph set at the star/twist pose, one golden per view at
// assets/golden/shading/, written by the CPU path and matched by every path. The OBJ files have
// no texture coordinates, so the uv golden gives the mesh a TEXCOORD_0 from the neutral
// positions' longitude and latitude (two turns round, so the tiling shows).
class GoldenShadingTest : public GpuTest,
                          public ::testing::WithParamInterface<std::tuple<MorphPath, Shading>> {};

void addSphericalTexcoord(MorphMesh& mesh) {
    ExtraAttribute texcoord;
    texcoord.semantic = "TEXCOORD_0";
    texcoord.components = 2;
    texcoord.targetDeltas.resize(mesh.targetCount());
    for (const Vertex& v : mesh.neutral) {
        const glm::vec3 d = glm::normalize(v.position + glm::vec3(1e-6f));
        texcoord.neutral.push_back(2.0f * (0.5f + std::atan2(d.x, d.z) / 6.2831853f));
        texcoord.neutral.push_back(0.5f + std::asin(std::clamp(d.y, -1.0f, 1.0f)) / 3.1415927f);
    }
    mesh.extras.push_back(std::move(texcoord));
}

TEST_P(GoldenShadingTest, defaultMorphSetViewMatchesGolden) {
    if (!goldensApply()) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    const auto [path, shading] = GetParam();
    std::string error;
    std::optional<MorphMesh> mesh = loadDefaultMorphSet(&error);
    ASSERT_TRUE(mesh) << error;
    if (shading == Shading::Uv) {
        addSphericalTexcoord(*mesh);
    }
    const std::vector<float> weights = {0.0f, 0.6f, 0.5f};
    std::vector<Vertex> morphed(mesh->vertexCount());
    blendMorphTargets(*mesh, weights.data(), weights.size(), morphed.data());
    float largest = 0.0f;
    for (size_t v = 0; v < morphed.size(); ++v) {
        largest = std::max(largest, glm::length(morphed[v].position - mesh->neutral[v].position));
    }
    render::RendererOptions options;
    options.width = kShadingSize;
    options.height = kShadingSize;
    options.path = path;
    options.shading = shading;
    options.displacementScale = largest;
    auto renderer = render::MorphRenderer::create(*mContext, *mesh, options, &error);
    ASSERT_TRUE(renderer) << error;
    const Image actual = renderer->renderFrame(weights, glm::mat4(1.0f));

    expectMatchesGolden(fs::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "shading",
                        std::string("star_twist_") + render::toString(shading) + "_" +
                            std::to_string(kShadingSize) + "x" + std::to_string(kShadingSize),
                        path, actual);
}

INSTANTIATE_TEST_SUITE_P(AllPathsAllViews, GoldenShadingTest,
                         ::testing::Combine(::testing::Values(MorphPath::Cpu, MorphPath::Vertex,
                                                              MorphPath::Compute),
                                            ::testing::Values(Shading::Normals, Shading::Wireframe,
                                                              Shading::Uv, Shading::Weights)),
                         [](const ::testing::TestParamInfo<std::tuple<MorphPath, Shading>>& param) {
                             return std::string(render::toString(std::get<0>(param.param))) + "_" +
                                    render::toString(std::get<1>(param.param));
                         });

INSTANTIATE_TEST_SUITE_P(AllPaths, GoldenTest,
                         ::testing::Values(MorphPath::Cpu, MorphPath::Vertex, MorphPath::Compute),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

}  // namespace
}  // namespace morph::test
