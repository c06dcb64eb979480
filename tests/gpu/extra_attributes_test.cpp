// Extra attributes (TANGENT, TEXCOORD_n, COLOR_n) in the one morph-target store: on every path,
// with pushed weights and with the active list, dense and sparse position storage, f32 and
// snorm16 position deltas, and targets that move only UVs or only colours, the read-back extras
// equal morph::blendExtraAttributes within 1e-6 (tangents, renormalized through a device sqrt,
// 1e-5) and the vertices equal blendMorphTargets; COLOR_0 tints the picture, and a mesh without
// it draws exactly as before.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "core/delta_format.h"
#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

using render::MorphPath;
using render::TargetStorage;

constexpr uint32_t kVertices = 200;  // not a multiple of the workgroup size

float extraTolerance(const std::string& semantic) {
    return semantic == "TANGENT" ? 1e-5f : 1e-6f;
}

// Fills `attribute` with random neutral values and deltas for every target not in `unmoved`.
void fillExtra(ExtraAttribute& attribute, uint32_t targetCount,
               const std::vector<uint32_t>& unmoved, float deltaScale, std::mt19937& rng) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_real_distribution<float> symmetric(-1.0f, 1.0f);
    const size_t count = size_t{kVertices} * attribute.components;
    attribute.neutral.resize(count);
    for (float& value : attribute.neutral) {
        value = unit(rng);
    }
    attribute.targetDeltas.assign(targetCount, {});
    for (uint32_t k = 0; k < targetCount; ++k) {
        if (std::find(unmoved.begin(), unmoved.end(), k) != unmoved.end()) {
            continue;
        }
        attribute.targetDeltas[k].resize(count);
        for (float& value : attribute.targetDeltas[k]) {
            value = deltaScale * symmetric(rng);
        }
    }
}

// A random mesh with TEXCOORD_0 (2 components), COLOR_0 (RGBA, pushed past [0, 1]) and TANGENT
// (w mostly -1, junk in the deltas' w). With `pushed`, 3 targets that all move positions (so
// the weights travel in push constants); otherwise 7, of which target 5 moves only COLOR_0 and
// target 6 only TEXCOORD_0 (no position or normal deltas), so the active list carries them.
MorphMesh extraMesh(bool pushed, uint32_t seed) {
    const uint32_t targetCount = pushed ? 3 : 7;
    MorphMesh mesh = randomMorphMesh(kVertices, targetCount, seed);
    std::mt19937 rng(seed + 17);
    std::uniform_real_distribution<float> symmetric(-1.0f, 1.0f);
    mesh.extras.resize(3);
    // TEXCOORD_0 last, so that its values start past the others' (a nonzero offset).
    ExtraAttribute& color = mesh.extras[0];
    ExtraAttribute& tangent = mesh.extras[1];
    ExtraAttribute& texcoord = mesh.extras[2];
    texcoord.semantic = "TEXCOORD_0";
    texcoord.components = 2;
    color.semantic = "COLOR_0";
    color.components = 4;
    tangent.semantic = "TANGENT";
    tangent.components = 4;
    if (pushed) {
        fillExtra(texcoord, targetCount, {2}, 0.5f, rng);
        fillExtra(color, targetCount, {0}, 1.5f, rng);
        fillExtra(tangent, targetCount, {1}, 0.6f, rng);
    } else {
        fillExtra(texcoord, targetCount, {2, 5}, 0.5f, rng);
        fillExtra(color, targetCount, {0, 3, 6}, 1.5f, rng);
        fillExtra(tangent, targetCount, {1, 4, 5, 6}, 0.6f, rng);
        for (uint32_t k : {5u, 6u}) {
            for (VertexDelta& d : mesh.targets[k].deltas) {
                d = VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)};
            }
        }
    }
    for (uint32_t v = 0; v < kVertices; ++v) {
        float* t = &tangent.neutral[size_t{v} * 4];
        const glm::vec3 direction = randomUnit(rng);
        t[0] = direction.x;
        t[1] = direction.y;
        t[2] = direction.z;
        t[3] = v % 5 == 0 ? 1.0f : -1.0f;  // mostly -1: the sign a blend must not touch
        for (std::vector<float>& deltas : tangent.targetDeltas) {
            if (!deltas.empty()) {
                deltas[size_t{v} * 4 + 3] = 5.0f * symmetric(rng);  // junk w, never added
            }
        }
    }
    return mesh;
}

std::vector<std::vector<float>> weightSets(uint32_t targetCount) {
    std::vector<std::vector<float>> sets;
    sets.push_back(std::vector<float>(targetCount, 0.0f));  // the neutral
    std::vector<float> last(targetCount, 0.0f);
    last.back() = 1.0f;  // only the last target: UV-only in the listed mesh
    sets.push_back(last);
    std::mt19937 rng(11 + targetCount);
    std::uniform_real_distribution<float> weight(-1.0f, 2.0f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int trial = 0; trial < 6; ++trial) {
        std::vector<float> weights(targetCount);
        for (float& w : weights) {
            w = unit(rng) < 0.3f ? 0.0f : weight(rng);
        }
        sets.push_back(weights);
    }
    return sets;
}

using StoreParam = std::tuple<MorphPath, TargetStorage, bool /*pushed*/, DeltaFormat>;

class ExtraAttributeStoreTest : public GpuTest, public ::testing::WithParamInterface<StoreParam> {};

TEST_P(ExtraAttributeStoreTest, readBackMatchesTheCpuReference) {
    const auto [path, storage, pushed, format] = GetParam();
    MorphMesh mesh = extraMesh(pushed, 5);
    std::string error;
    ASSERT_TRUE(quantizeDeltas(mesh, format, &error)) << error;
    render::RendererOptions options;
    options.width = options.height = 16;
    options.path = path;
    options.targetStorage = storage;
    auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
    ASSERT_TRUE(renderer) << error;

    const std::vector<size_t> offsets = extraAttributeOffsets(mesh);
    std::map<std::string, float> largest;
    size_t clamped = 0;
    for (const std::vector<float>& weights : weightSets(mesh.targetCount())) {
        // The weights go where the renderer puts them for this mesh: pushed for the pushable
        // one (dense f32 targets that all move positions), the active list otherwise.
        const glm::mat4 identity(1.0f);
        renderer->renderFrame(weights, identity);
        EXPECT_EQ(renderer->lastPushConstants()[0].usesActiveList(),
                  !(pushed && format == DeltaFormat::F32 && storage == TargetStorage::Dense));

        auto morphed = renderer->readBackMorphed(weights, &error);
        ASSERT_TRUE(morphed) << error;
        std::vector<Vertex> expected(mesh.vertexCount());
        blendMorphTargets(mesh, weights.data(), weights.size(), expected.data());
        for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
            for (int c = 0; c < 3; ++c) {
                ASSERT_NEAR(morphed->vertices[v].position[c], expected[v].position[c], 1e-5f);
                ASSERT_NEAR(morphed->vertices[v].normal[c], expected[v].normal[c], 1e-5f);
            }
        }
        std::vector<float> expectedExtras(offsets.back());
        blendExtraAttributes(mesh, weights.data(), weights.size(), expectedExtras.data());
        ASSERT_EQ(morphed->extras.size(), expectedExtras.size());
        for (size_t a = 0; a < mesh.extras.size(); ++a) {
            const ExtraAttribute& attribute = mesh.extras[a];
            float& worst = largest[attribute.semantic];
            for (size_t i = offsets[a]; i < offsets[a + 1]; ++i) {
                const float difference = std::abs(morphed->extras[i] - expectedExtras[i]);
                worst = std::max(worst, difference);
                if (attribute.semantic == "COLOR_0") {
                    EXPECT_GE(morphed->extras[i], 0.0f);
                    EXPECT_LE(morphed->extras[i], 1.0f);
                    clamped += morphed->extras[i] == 0.0f || morphed->extras[i] == 1.0f;
                }
            }
            EXPECT_LE(worst, extraTolerance(attribute.semantic)) << attribute.semantic;
            if (attribute.semantic == "TANGENT") {
                for (uint32_t v = 0; v < kVertices; ++v) {
                    // The handedness is copied, never computed: exactly the neutral's.
                    EXPECT_EQ(morphed->extras[offsets[a] + size_t{v} * 4 + 3],
                              attribute.neutral[size_t{v} * 4 + 3]);
                }
            }
        }
    }
    EXPECT_GT(clamped, 0u) << "no colour reached the clamp; the test lost its point";
    for (const auto& [semantic, difference] : largest) {
        std::printf("%s: largest difference %.3g\n", semantic.c_str(),
                    static_cast<double>(difference));
    }
}

std::string storeParamName(const ::testing::TestParamInfo<StoreParam>& info) {
    const auto [path, storage, pushed, format] = info.param;
    return std::string(render::toString(path)) +
           (storage == TargetStorage::Dense ? "_dense" : "_sparse") +
           (pushed ? "_pushed_" : "_listed_") + toString(format);
}

INSTANTIATE_TEST_SUITE_P(
    EveryPathAndLayout, ExtraAttributeStoreTest,
    ::testing::Combine(::testing::Values(MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu),
                       ::testing::Values(TargetStorage::Dense, TargetStorage::Sparse),
                       ::testing::Bool(),
                       ::testing::Values(DeltaFormat::F32, DeltaFormat::Snorm16)),
    storeParamName);

// Targets that move only UVs, or only colours: the UV-only target at weight 1 changes
// TEXCOORD_0 and nothing else, on every path.
class ExtraOnlyTargetTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {};

TEST_P(ExtraOnlyTargetTest, aTargetThatMovesOnlyOneAttributeMovesOnlyIt) {
    const MorphMesh mesh = extraMesh(false, 9);
    render::RendererOptions options;
    options.width = options.height = 16;
    options.path = GetParam();
    std::string error;
    auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
    ASSERT_TRUE(renderer) << error;
    const std::vector<size_t> offsets = extraAttributeOffsets(mesh);
    auto neutral = renderer->readBackMorphed(std::vector<float>(7, 0.0f), &error);
    ASSERT_TRUE(neutral) << error;
    // Target 6 moves only TEXCOORD_0 (extras[2]), target 5 only COLOR_0 (extras[0]).
    for (const auto& [target, moved] : {std::pair<uint32_t, size_t>{6, 2}, {5, 0}}) {
        SCOPED_TRACE("target " + std::to_string(target));
        std::vector<float> weights(7, 0.0f);
        weights[target] = 0.75f;
        auto morphed = renderer->readBackMorphed(weights, &error);
        ASSERT_TRUE(morphed) << error;
        for (uint32_t v = 0; v < kVertices; ++v) {
            EXPECT_EQ(morphed->vertices[v].position, neutral->vertices[v].position);
        }
        for (size_t a = 0; a < mesh.extras.size(); ++a) {
            size_t changed = 0;
            for (size_t i = offsets[a]; i < offsets[a + 1]; ++i) {
                changed += morphed->extras[i] != neutral->extras[i];
            }
            if (a == moved) {
                EXPECT_GT(changed, (offsets[a + 1] - offsets[a]) / 2) << mesh.extras[a].semantic;
            } else {
                EXPECT_EQ(changed, 0u) << mesh.extras[a].semantic;
            }
        }
    }
}

// COLOR_0 reaches the picture: a green-tinted mesh draws differently from the untinted one, its
// target (which moves only the colour) changes the picture, and the paths agree. A mesh with
// TEXCOORD_0 but no COLOR_0 draws exactly as the same mesh without extras.
TEST_P(ExtraOnlyTargetTest, colourTintsThePictureAndItsAbsenceChangesNothing) {
    MorphMesh plain = randomMorphMesh(300, 1, 21);
    MorphMesh withTexcoord = plain;
    ExtraAttribute texcoord;
    texcoord.semantic = "TEXCOORD_0";
    texcoord.components = 2;
    texcoord.neutral.assign(size_t{plain.vertexCount()} * 2, 0.25f);
    texcoord.targetDeltas = {std::vector<float>(size_t{plain.vertexCount()} * 2, 0.5f)};
    withTexcoord.extras.push_back(texcoord);
    MorphMesh tinted = plain;
    ExtraAttribute color;
    color.semantic = "COLOR_0";
    color.components = 3;
    color.neutral.resize(size_t{plain.vertexCount()} * 3);
    for (size_t i = 0; i < color.neutral.size(); ++i) {
        color.neutral[i] = i % 3 == 1 ? 1.0f : 0.2f;  // green
    }
    color.targetDeltas = {std::vector<float>(color.neutral.size(), 0.0f)};
    for (size_t i = 0; i < color.neutral.size(); i += 3) {
        color.targetDeltas[0][i] = 0.8f;  // towards yellow
    }
    tinted.extras.push_back(color);

    render::RendererOptions options;
    options.width = options.height = 48;
    options.path = GetParam();
    auto draw = [&](const MorphMesh& mesh, float weight) {
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
        EXPECT_TRUE(renderer) << error;
        const float weights[] = {weight};
        return renderer ? renderer->renderFrame(weights, glm::mat4(1.0f)) : Image{};
    };
    const Image plainImage = draw(plain, 0.5f);
    const Image texcoordImage = draw(withTexcoord, 0.5f);
    const Image tintedImage = draw(tinted, 0.0f);
    const Image movedTintImage = draw(tinted, 1.0f);
    ASSERT_FALSE(plainImage.rgba.empty());
    EXPECT_EQ(texcoordImage.rgba, plainImage.rgba);
    EXPECT_NE(tintedImage.rgba, draw(plain, 0.0f).rgba);
    EXPECT_NE(movedTintImage.rgba, tintedImage.rgba);
    // Green tint: red falls where the mesh is drawn; the target brings red back.
    uint64_t redPlain = 0;
    uint64_t redTinted = 0;
    uint64_t redMoved = 0;
    const Image plainStill = draw(plain, 0.0f);
    for (size_t i = 0; i < plainStill.rgba.size(); i += 4) {
        redPlain += plainStill.rgba[i];
        redTinted += tintedImage.rgba[i];
        redMoved += movedTintImage.rgba[i];
    }
    EXPECT_LT(redTinted, redPlain);
    EXPECT_GT(redMoved, redTinted);
}

INSTANTIATE_TEST_SUITE_P(EveryPath, ExtraOnlyTargetTest,
                         ::testing::Values(MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

class ExtraAttributeErrorTest : public GpuTest {};

TEST_F(ExtraAttributeErrorTest, malformedAttributesFailWithAMessage) {
    render::RendererOptions options;
    options.width = options.height = 16;
    MorphMesh wide = randomMorphMesh(4, 2, 1);
    ExtraAttribute& color = wide.extras.emplace_back();
    color.semantic = "COLOR_0";
    color.components = 5;
    color.neutral.assign(20, 0.5f);
    std::string error;
    EXPECT_FALSE(render::MorphRenderer::create(*mContext, wide, options, &error));
    EXPECT_NE(error.find("COLOR_0 has 5 components"), std::string::npos) << error;

    MorphMesh ragged = randomMorphMesh(4, 2, 1);
    ExtraAttribute& texcoord = ragged.extras.emplace_back();
    texcoord.semantic = "TEXCOORD_0";
    texcoord.components = 2;
    texcoord.neutral.assign(8, 0.5f);
    texcoord.targetDeltas = {{}, std::vector<float>(6, 0.1f)};
    error.clear();
    EXPECT_FALSE(render::MorphRenderer::create(*mContext, ragged, options, &error));
    EXPECT_NE(error.find("TEXCOORD_0 target 1 has 6 delta values"), std::string::npos) << error;
}

}  // namespace
}  // namespace morph::test
