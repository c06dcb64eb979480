// Skinning after the morph on the device (shaders/shared/skin.glsl in morph.vert and morph.comp,
// core/skin.h on the CPU path), for the generated skinned assets (assets/gltf/skinned_*.gltf):
// every instance's read-back, extra attributes included, equals the CPU reference (blend, then
// skin) at several animation times, and a picture of each file on each path matches its golden
// (assets/golden/skin/, written by the CPU path with VKMORPH_UPDATE_GOLDEN=1); a joint count
// past the device's limit is refused.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/asset.h"
#include "core/bench_mesh.h"
#include "core/camera.h"
#include "core/morph.h"
#include "core/skin.h"
#include "gpu/golden_check.h"
#include "gpu/gpu_test_support.h"
#include "io/gltf_loader.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

namespace fs = std::filesystem;
using render::MorphPath;

// The vertex and compute paths round 1 / sqrt in the normalizations as the device does (GLSL
// allows 2.5 ulp for the division), and everything else as the CPU does (`precise`, the same
// order): positions of size ~2 stay within a few ulps, normals within a few 1e-7.
constexpr float kTolerance = 1e-5f;

fs::path asset(const char* name) {
    return fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / name;
}

// One file, posed by evaluateAsset at `time` of its first animation.
struct Posed {
    Asset asset;
    std::vector<DrawItem> items;
    std::vector<std::vector<glm::mat4>> joints;
    std::vector<const MorphMesh*> instances;
    std::vector<uint32_t> jointCounts;

    std::span<const glm::mat4> jointsOf(size_t i) const {
        return items[i].skin < 0 ? std::span<const glm::mat4>()
                                 : std::span<const glm::mat4>(joints[items[i].skin]);
    }
};

Posed load(const char* name) {
    Posed posed;
    std::string error;
    std::optional<Asset> loaded = io::loadGltf(asset(name), &error);
    EXPECT_TRUE(loaded) << error;
    if (loaded) {
        posed.asset = std::move(*loaded);
    }
    return posed;
}

bool pose(Posed& posed, double time) {
    AssetPose pose;
    pose.animation = 0;
    pose.time = time;
    std::string error;
    std::optional<std::vector<DrawItem>> items =
        evaluateAsset(posed.asset, pose, &error, nullptr, &posed.joints);
    EXPECT_TRUE(items) << error;
    if (!items) {
        return false;
    }
    posed.items = std::move(*items);
    posed.instances.clear();
    posed.jointCounts.clear();
    for (const DrawItem& item : posed.items) {
        posed.instances.push_back(&posed.asset.meshes[item.mesh].primitives[item.primitive].mesh);
        posed.jointCounts.push_back(
            item.skin < 0 ? 0u : static_cast<uint32_t>(posed.asset.skins[item.skin].joints.size()));
    }
    return true;
}

class SkinPathTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {};

TEST_P(SkinPathTest, readBackEqualsBlendThenSkin) {
    const MorphPath path = GetParam();
    float worst = 0.0f;
    size_t exact = 0;
    size_t compared = 0;
    size_t skinnedInstances = 0;
    for (const char* name : {"skinned_morph.gltf", "skinned_shared.gltf"}) {
        SCOPED_TRACE(name);
        Posed posed = load(name);
        ASSERT_TRUE(pose(posed, 0.0));
        render::RendererOptions options;
        options.width = options.height = 16;
        options.path = path;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, posed.instances, options, &error,
                                                      posed.jointCounts);
        ASSERT_TRUE(renderer) << error;
        // 0: at rest; 0.5 and 1.7 between keys; 1: a key (90 and 60 degrees, the bulge full).
        for (double t : {0.0, 0.5, 1.0, 1.7}) {
            ASSERT_TRUE(pose(posed, t));
            for (size_t i = 0; i < posed.items.size(); ++i) {
                const MorphMesh& mesh = *posed.instances[i];
                const std::vector<float>& weights = posed.items[i].weights;
                const std::span<const glm::mat4> joints = posed.jointsOf(i);
                skinnedInstances += joints.empty() ? 0 : 1;
                auto morphed = renderer->readBackMorphed(weights, &error, i, joints);
                ASSERT_TRUE(morphed) << error;
                std::vector<Vertex> expected(mesh.vertexCount());
                const size_t count = std::min<size_t>(weights.size(), mesh.targetCount());
                blendMorphTargets(mesh, weights.data(), count, expected.data());
                skinVertices(mesh.skin, joints, expected);
                ASSERT_EQ(morphed->vertices.size(), expected.size());
                for (size_t v = 0; v < expected.size(); ++v) {
                    const Vertex& a = morphed->vertices[v];
                    const Vertex& e = expected[v];
                    for (int c = 0; c < 3; ++c) {
                        worst = std::max({worst, std::abs(a.position[c] - e.position[c]),
                                          std::abs(a.normal[c] - e.normal[c])});
                    }
                    exact += std::memcmp(&a, &e, sizeof(Vertex)) == 0 ? 1 : 0;
                    ++compared;
                }
            }
        }
    }
    std::printf("%s: %zu of %zu vertices bit-identical to the reference, worst difference %g\n",
                render::toString(path), exact, compared, static_cast<double>(worst));
    EXPECT_GT(skinnedInstances, 0u);
    EXPECT_LE(worst, kTolerance);
    if (path == MorphPath::Cpu) {
        // The CPU path is CpuMorph (bit-exact with blendMorphTargets) and then skinVertices.
        EXPECT_EQ(exact, compared);
    }
}

// Joints move vertices that no weight moves: a mesh of three CpuMorph tiles whose one target
// moves a band of a fifth of it, read back frame after frame with the weight held, then
// changed, then zero, while the joints turn every frame. Every vertex is skinned every frame
// from its morph, never from the last frame's skinned result (the CPU path diffs its morph
// against the last one, CpuMorph::blendOver, and must keep that apart from the skinned output).
TEST_P(SkinPathTest, jointsMoveEveryVertexWhileTheWeightsStay) {
    MorphMesh mesh = makeBenchMesh({9000, 1, 0.2, 7});
    constexpr uint32_t kJoints = 6;
    skinBenchMesh(mesh, kJoints);
    const uint32_t jointCounts[] = {kJoints};
    const MorphMesh* instances[] = {&mesh};
    render::RendererOptions options;
    options.width = options.height = 16;
    options.path = GetParam();
    std::string error;
    auto renderer =
        render::MorphRenderer::create(*mContext, instances, options, &error, jointCounts);
    ASSERT_TRUE(renderer) << error;
    const float frameWeights[] = {0.8f, 0.8f, 0.8f, 0.3f, 0.0f, 0.0f};
    for (uint32_t f = 0; f < std::size(frameWeights); ++f) {
        SCOPED_TRACE("frame " + std::to_string(f));
        const std::vector<glm::mat4> joints = benchJointMatrices(kJoints, f);
        auto morphed = renderer->readBackMorph({&frameWeights[f], 1}, &error, 0, joints);
        ASSERT_TRUE(morphed) << error;
        std::vector<Vertex> expected(mesh.vertexCount());
        blendMorphTargets(mesh, &frameWeights[f], 1, expected.data());
        skinVertices(mesh.skin, joints, expected);
        ASSERT_EQ(morphed->size(), expected.size());
        size_t wrong = 0;
        for (size_t v = 0; v < expected.size(); ++v) {
            const Vertex& a = (*morphed)[v];
            const Vertex& e = expected[v];
            bool close = true;
            for (int c = 0; c < 3; ++c) {
                close = close && std::abs(a.position[c] - e.position[c]) <= kTolerance &&
                        std::abs(a.normal[c] - e.normal[c]) <= kTolerance;
            }
            const bool exact = std::memcmp(&a, &e, sizeof(Vertex)) == 0;
            wrong += (GetParam() == MorphPath::Cpu ? exact : close) ? 0 : 1;
        }
        EXPECT_EQ(wrong, 0u);
    }
}

// A skinned TANGENT is turned by the skin matrix and renormalized, w kept, on every path.
TEST_P(SkinPathTest, tangentsAreSkinned) {
    MorphMesh mesh;
    mesh.neutral = {{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
                    {{1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
                    {{0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    mesh.triangleIndices = {0, 1, 2};
    MorphTarget target;
    target.deltas.assign(3, VertexDelta{{0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, 0.0f}});
    mesh.targets = {target};
    ExtraAttribute tangent;
    tangent.semantic = "TANGENT";
    tangent.components = 4;
    tangent.neutral = {1, 0, 0, 1, 1, 0, 0, -1, 1, 0, 0, 1};
    tangent.targetDeltas = {{0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0}};
    mesh.extras = {tangent};
    mesh.skin.influencesPerVertex = 4;
    mesh.skin.joints = {0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0};
    mesh.skin.weights = {0.5f, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    mesh.skin.largestJoint = 1;
    // Joint 1 stretches x by 3 and turns 90 degrees about Z.
    glm::mat4 stretch(0.0f);
    stretch[0] = {0.0f, 3.0f, 0.0f, 0.0f};
    stretch[1] = {-1.0f, 0.0f, 0.0f, 0.0f};
    stretch[2] = {0.0f, 0.0f, 1.0f, 0.0f};
    stretch[3] = {0.5f, 0.0f, 0.0f, 1.0f};
    const std::vector<glm::mat4> joints = {glm::mat4(1.0f), stretch};
    const uint32_t jointCounts[] = {2};
    const MorphMesh* instances[] = {&mesh};
    render::RendererOptions options;
    options.width = options.height = 16;
    options.path = GetParam();
    std::string error;
    auto renderer =
        render::MorphRenderer::create(*mContext, instances, options, &error, jointCounts);
    ASSERT_TRUE(renderer) << error;
    const float weight = 1.0f;
    auto morphed = renderer->readBackMorphed({&weight, 1}, &error, 0, joints);
    ASSERT_TRUE(morphed) << error;
    std::vector<float> expected(12);
    blendExtraAttributes(mesh, &weight, 1, expected.data());
    skinExtraAttributes(mesh, joints, expected);
    // Vertex 2 follows joint 1 alone: (1, 0, 0) + (0, 0, 0) is turned to (0, 3, 0), then (0, 1, 0).
    EXPECT_NEAR(expected[9], 1.0f, 1e-7f);
    ASSERT_EQ(morphed->extras.size(), expected.size());
    for (size_t e = 0; e < expected.size(); ++e) {
        EXPECT_NEAR(morphed->extras[e], expected[e], kTolerance) << "value " << e;
    }
    EXPECT_EQ(morphed->extras[7], -1.0f);  // vertex 1's handedness
}

// The picture of `name` at t = 1 (the bend, the bulge, both chains swung) on `path`, 64 x 64
// without MSAA, framed on its skinned vertices.
Image renderPicture(const vk::Context& context, MorphPath path, const char* name) {
    Posed posed = load(name);
    if (!pose(posed, 1.0)) {
        return {};
    }
    render::RendererOptions options;
    options.width = options.height = 64;
    options.path = path;
    options.multisample = false;
    std::string error;
    auto renderer =
        render::MorphRenderer::create(context, posed.instances, options, &error, posed.jointCounts);
    EXPECT_TRUE(renderer) << error;
    if (!renderer) {
        return {};
    }
    FramingPoints points(orbitBasis(kDefaultYawDegrees, kDefaultPitchDegrees));
    std::vector<render::InstanceFrame> frames;
    for (size_t i = 0; i < posed.items.size(); ++i) {
        const MorphMesh& mesh = *posed.instances[i];
        const std::vector<float>& weights = posed.items[i].weights;
        const glm::mat4 model =
            posed.items[i].skin < 0 ? glm::mat4(posed.items[i].world) : glm::mat4(1.0f);
        std::vector<Vertex> vertices(mesh.vertexCount());
        blendMorphTargets(mesh, weights.data(),
                          std::min<size_t>(weights.size(), mesh.targetCount()), vertices.data());
        skinVertices(mesh.skin, posed.jointsOf(i), vertices);
        for (const Vertex& v : vertices) {
            points.add(glm::vec3(model * glm::vec4(v.position, 1.0f)));
        }
        frames.push_back({weights, model, posed.jointsOf(i)});
    }
    renderer->setCamera(fitPerspective(points, kDefaultFovDegrees, 1.0f));
    return renderer->renderFrame(frames);
}

// Each file's picture on every path against its golden, and on the GPU paths byte for byte the
// CPU path's: their vertices are (readBackEqualsBlendThenSkin), so the rasterizer sees the same.
TEST_P(SkinPathTest, picturesMatchTheGoldensAndTheCpuPath) {
    const MorphPath path = GetParam();
    for (const char* name : {"skinned_morph.gltf", "skinned_shared.gltf"}) {
        SCOPED_TRACE(name);
        const Image image = renderPicture(*mContext, path, name);
        ASSERT_FALSE(image.rgba.empty());
        const std::string stem = fs::path(name).stem().string() + "_64x64";
        expectMatchesGolden(fs::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "skin", stem, path,
                            image);
        if (path != MorphPath::Cpu) {
            const Image cpu = renderPicture(*mContext, MorphPath::Cpu, name);
            EXPECT_TRUE(image.rgba == cpu.rgba) << "differs from the CPU path's picture";
        }
    }
}

// The joint count is checked against the device's storage-buffer range before anything of that
// size is allocated: 2^22 joints need 256 MiB of matrices, past the 2^27 bytes lavapipe (and
// most devices) allow a storage buffer.
using SkinLimitTest = GpuTest;

TEST_F(SkinLimitTest, tooManyJointsForTheDeviceAreRefused) {
    MorphMesh mesh;
    mesh.neutral = {{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
                    {{1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
                    {{0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    mesh.triangleIndices = {0, 1, 2};
    mesh.skin.influencesPerVertex = 4;
    mesh.skin.joints.assign(12, 0);
    mesh.skin.weights = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    const uint64_t range = mContext->properties().limits.maxStorageBufferRange;
    const uint32_t joints = static_cast<uint32_t>(range / sizeof(glm::mat4) + 1);
    const uint32_t jointCounts[] = {joints};
    const MorphMesh* instances[] = {&mesh};
    render::RendererOptions options;
    options.width = options.height = 16;
    std::string error;
    EXPECT_FALSE(render::MorphRenderer::create(*mContext, instances, options, &error, jointCounts));
    EXPECT_NE(error.find(std::to_string(joints) + " joints need"), std::string::npos) << error;
    EXPECT_NE(error.find("storage-buffer range"), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(AllPaths, SkinPathTest,
                         ::testing::Values(MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

}  // namespace
}  // namespace morph::test
