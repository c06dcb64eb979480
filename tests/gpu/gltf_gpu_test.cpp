// glTF assets on the device: for the generated test assets (assets/gltf/) and, where present,
// the Khronos samples in tests/data/gltf, every primitive's vertex and compute read-back
// equals the CPU reference within 1e-5 at several times; 1024 targets included.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/asset.h"
#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "io/gltf_loader.h"
#include "render/morph_renderer.h"
#include "test_data.h"

namespace morph::test {
namespace {

namespace fs = std::filesystem;
using render::MorphPath;

struct AssetCase {
    std::string path;
    std::vector<double> times;
};

std::vector<AssetCase> assetCases() {
    std::vector<AssetCase> cases;
    const fs::path generated = fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf";
    for (const char* name :
         {"sparse_targets.gltf", "weights_animation.gltf", "node_weights.gltf", "targets_1024.gltf",
          "quantized.gltf", "strips_fans.gltf", "hierarchy.glb"}) {
        cases.push_back({(generated / name).string(), {0.0, 0.37, 1.0, 1.9}});
    }
    for (const char* name :
         {"SimpleMorph/glTF/SimpleMorph.gltf", "SimpleMorph/glTF-Embedded/SimpleMorph.gltf",
          "AnimatedMorphCube/glTF/AnimatedMorphCube.gltf",
          "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
          "AnimatedMorphCube/glTF-Quantized/AnimatedMorphCube.gltf",
          "MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf"}) {
        cases.push_back({khronosSample(name).string(), {0.0, 0.5, 1.25, 2.0}});
    }
    return cases;
}

class GltfPathTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {};

TEST_P(GltfPathTest, everyPrimitiveMatchesTheCpuReference) {
    const MorphPath path = GetParam();
    float worst = 0.0f;
    size_t checkedPrimitives = 0;
    for (const AssetCase& c : assetCases()) {
        SCOPED_TRACE(c.path);
        std::string error;
        const std::optional<Asset> asset = io::loadGltf(c.path, &error);
        ASSERT_TRUE(asset) << error;
        AssetPose pose;
        pose.animation = asset->animations.empty() ? -1 : 0;
        const std::optional<std::vector<DrawItem>> first = evaluateAsset(*asset, pose, &error);
        ASSERT_TRUE(first) << error;
        std::vector<const MorphMesh*> instances;
        for (const DrawItem& item : *first) {
            instances.push_back(&asset->meshes[item.mesh].primitives[item.primitive].mesh);
        }
        render::RendererOptions options;
        options.width = options.height = 16;
        options.path = path;
        auto renderer = render::MorphRenderer::create(*mContext, instances, options, &error);
        ASSERT_TRUE(renderer) << error;
        for (double t : c.times) {
            pose.time = t;
            const std::optional<std::vector<DrawItem>> items = evaluateAsset(*asset, pose, &error);
            ASSERT_TRUE(items) << error;
            for (size_t i = 0; i < items->size(); ++i) {
                const MorphMesh& mesh = *instances[i];
                const std::vector<float>& weights = (*items)[i].weights;
                auto actual = renderer->readBackMorph(weights, &error, i);
                ASSERT_TRUE(actual) << error;
                std::vector<Vertex> expected(mesh.vertexCount());
                blendMorphTargets(mesh, weights.data(),
                                  std::min<size_t>(weights.size(), mesh.targetCount()),
                                  expected.data());
                for (size_t v = 0; v < expected.size(); ++v) {
                    for (int a = 0; a < 3; ++a) {
                        worst = std::max(
                            worst, std::abs((*actual)[v].position[a] - expected[v].position[a]));
                        worst = std::max(worst,
                                         std::abs((*actual)[v].normal[a] - expected[v].normal[a]));
                    }
                }
                ++checkedPrimitives;
            }
        }
    }
    std::printf("%s path: %zu primitive poses checked, largest difference %.3g\n",
                render::toString(path), checkedPrimitives, static_cast<double>(worst));
    EXPECT_GT(checkedPrimitives, 0u);
    EXPECT_LE(worst, 1e-5f);
}

INSTANTIATE_TEST_SUITE_P(AllPaths, GltfPathTest,
                         ::testing::Values(MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

}  // namespace
}  // namespace morph::test

// ---------------------------------------------------------------------------------------------
// Extra attributes on the device: render::ExtraAttributeMorph (shaders/morph_extra.comp) reads
// back what morph::blendExtraAttribute computes, within 1e-6 (tangents, renormalized through a
// device sqrt, within 1e-5), for every primitive of the assets above that morphs TANGENT,
// TEXCOORD_n or COLOR_n, and for synthetic attributes that reach the clamp, the kept tangent w,
// the cancelled tangent and targets without deltas, which the sample assets may not.
#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <span>

#include "gpu/random_mesh.h"
#include "render/extra_attribute_morph.h"

namespace morph::test {
namespace {

class ExtraAttributeMorphTest : public GpuTest {};

// The tolerance class of a semantic, which also names the line the tests print.
std::string extraKind(const std::string& semantic) {
    if (semantic == "TANGENT") {
        return "TANGENT";
    }
    return semantic.starts_with("COLOR_") ? "COLOR" : "TEXCOORD";
}

float extraTolerance(const std::string& semantic) {
    return semantic == "TANGENT" ? 1e-5f : 1e-6f;
}

// Morphs on the device and on the CPU with the same weights; returns the largest difference and
// leaves the CPU result in *expected and the device's in *actual.
float compareExtra(render::ExtraAttributeMorph& morph, const ExtraAttribute& attribute,
                   std::span<const float> weights, std::vector<float>* expected,
                   std::vector<float>* actual) {
    std::string error;
    std::optional<std::vector<float>> gpu = morph.morph(weights, &error);
    EXPECT_TRUE(gpu) << error;
    if (!gpu) {
        return std::numeric_limits<float>::infinity();
    }
    expected->assign(attribute.neutral.size(), 0.0f);
    blendExtraAttribute(attribute, weights.data(), weights.size(), expected->data());
    EXPECT_EQ(gpu->size(), expected->size());
    if (gpu->size() != expected->size()) {
        return std::numeric_limits<float>::infinity();
    }
    *actual = std::move(*gpu);
    float largest = 0.0f;
    for (size_t i = 0; i < expected->size(); ++i) {
        largest = std::max(largest, std::abs((*actual)[i] - (*expected)[i]));
    }
    return largest;
}

// Random weights for `count` targets: about a third exactly zero (skipped by both sides), the
// rest in [-1, 2] so sums leave [0, 1] and tangents can shrink or flip.
std::vector<float> randomWeights(std::mt19937& rng, size_t count) {
    std::uniform_real_distribution<float> weight(-1.0f, 2.0f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<float> weights(count);
    for (float& w : weights) {
        w = unit(rng) < 0.33f ? 0.0f : weight(rng);
    }
    return weights;
}

void printLargest(const char* what, size_t checks, const std::map<std::string, float>& largest) {
    std::printf("%s: %zu attribute morphs checked", what, checks);
    for (const auto& [kind, difference] : largest) {
        std::printf(", %s largest difference %.3g", kind.c_str(), static_cast<double>(difference));
    }
    std::printf("\n");
}

TEST_F(ExtraAttributeMorphTest, gltfPrimitivesMatchTheCpuReference) {
    std::map<std::string, float> largest;
    size_t checks = 0;
    std::mt19937 rng(20240611);
    for (const AssetCase& c : assetCases()) {
        SCOPED_TRACE(c.path);
        std::string error;
        const std::optional<Asset> asset = io::loadGltf(c.path, &error);
        ASSERT_TRUE(asset) << error;
        // The weights each mesh is drawn with at the test times, then random ones per mesh.
        std::vector<std::vector<std::vector<float>>> weightsOfMesh(asset->meshes.size());
        AssetPose pose;
        pose.animation = asset->animations.empty() ? -1 : 0;
        for (double t : c.times) {
            pose.time = t;
            const std::optional<std::vector<DrawItem>> items = evaluateAsset(*asset, pose, &error);
            ASSERT_TRUE(items) << error;
            for (const DrawItem& item : *items) {
                weightsOfMesh[item.mesh].push_back(item.weights);
            }
        }
        for (size_t m = 0; m < asset->meshes.size(); ++m) {
            const AssetMesh& mesh = asset->meshes[m];
            for (int trial = 0; trial < 3; ++trial) {
                weightsOfMesh[m].push_back(randomWeights(rng, mesh.targetCount));
            }
            for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                for (const ExtraAttribute& attribute : mesh.primitives[p].extras) {
                    SCOPED_TRACE("mesh " + std::to_string(m) + " primitive " + std::to_string(p) +
                                 " " + attribute.semantic);
                    auto morph = render::ExtraAttributeMorph::create(*mContext, attribute, &error);
                    ASSERT_TRUE(morph) << error;
                    std::vector<float> expected;
                    std::vector<float> actual;
                    for (const std::vector<float>& weights : weightsOfMesh[m]) {
                        const float difference =
                            compareExtra(*morph, attribute, weights, &expected, &actual);
                        EXPECT_LE(difference, extraTolerance(attribute.semantic));
                        float& worst = largest[extraKind(attribute.semantic)];
                        worst = std::max(worst, difference);
                        ++checks;
                    }
                }
            }
        }
    }
    // The generated assets morph positions and normals only; the extras come from the Khronos
    // samples (AnimatedMorphCube, MorphPrimitivesTest), which are part of the repository.
    printLargest("glTF extra attributes", checks, largest);
    EXPECT_GT(checks, 0u) << "no extra attribute was compared";
}

// TEXCOORD_0 (C=2), COLOR_0 (C=4, pushed outside [0, 1]) and TANGENT (C=4, w = -1 mostly, junk in
// the deltas' w slot), 7 targets of which some move only some attributes.
std::vector<ExtraAttribute> syntheticExtras(uint32_t vertexCount, uint32_t targetCount) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_real_distribution<float> symmetric(-1.0f, 1.0f);
    auto fill = [&](ExtraAttribute& attribute, const std::vector<uint32_t>& empty, float neutralLow,
                    float neutralHigh, float deltaScale) {
        std::uniform_real_distribution<float> neutral(neutralLow, neutralHigh);
        const size_t count = size_t{vertexCount} * attribute.components;
        attribute.neutral.resize(count);
        for (float& value : attribute.neutral) {
            value = neutral(rng);
        }
        attribute.targetDeltas.resize(targetCount);
        for (uint32_t k = 0; k < targetCount; ++k) {
            if (std::find(empty.begin(), empty.end(), k) != empty.end()) {
                continue;  // this target does not move the attribute
            }
            attribute.targetDeltas[k].resize(count);
            for (float& value : attribute.targetDeltas[k]) {
                value = deltaScale * symmetric(rng);
            }
        }
    };
    std::vector<ExtraAttribute> extras(3);
    extras[0].semantic = "TEXCOORD_0";
    extras[0].components = 2;
    fill(extras[0], {2, 5}, 0.0f, 1.0f, 0.5f);
    extras[1].semantic = "COLOR_0";
    extras[1].components = 4;
    fill(extras[1], {0, 3}, 0.0f, 1.0f, 1.5f);
    extras[2].semantic = "TANGENT";
    extras[2].components = 4;
    fill(extras[2], {1, 4, 6}, -1.0f, 1.0f, 0.6f);
    ExtraAttribute& tangent = extras[2];
    for (uint32_t v = 0; v < vertexCount; ++v) {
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
    // Vertex 0 cancels under target 0 alone at weight 1: the neutral direction must be kept.
    tangent.neutral[0] = 1.0f;
    tangent.neutral[1] = 0.0f;
    tangent.neutral[2] = 0.0f;
    for (uint32_t k = 0; k < targetCount; ++k) {
        if (!tangent.targetDeltas[k].empty()) {
            std::fill_n(tangent.targetDeltas[k].begin(), 3, 0.0f);
        }
    }
    tangent.targetDeltas[0][0] = -1.0f;
    return extras;
}

TEST_F(ExtraAttributeMorphTest, syntheticAttributesMatchTheCpuReference) {
    // 200 vertices: not a multiple of the workgroup size, so the last group's bounds check runs.
    constexpr uint32_t kVertices = 200;
    constexpr uint32_t kTargets = 7;
    const std::vector<ExtraAttribute> extras = syntheticExtras(kVertices, kTargets);

    std::vector<std::vector<float>> weightSets;
    weightSets.push_back({});                                          // no weights at all
    weightSets.push_back(std::vector<float>(kTargets, 0.0f));          // all zero: the neutral
    weightSets.push_back({1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f});  // the cancelled tangent
    // Only targets the tangent has no deltas for, and weights past the target count.
    weightSets.push_back({0.0f, 2.0f, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f, 3.0f, 3.0f});
    weightSets.push_back({0.5f, -0.25f, 1.5f});  // fewer weights than targets
    std::mt19937 rng(11);
    for (int trial = 0; trial < 24; ++trial) {
        // Now and then more weights than targets: the extra ones are ignored on both sides.
        weightSets.push_back(randomWeights(rng, trial % 6 == 5 ? kTargets + 2 : kTargets));
    }

    std::map<std::string, float> largest;
    size_t checks = 0;
    size_t clamped = 0;
    for (const ExtraAttribute& attribute : extras) {
        SCOPED_TRACE(attribute.semantic);
        std::string error;
        auto morph = render::ExtraAttributeMorph::create(*mContext, attribute, &error);
        ASSERT_TRUE(morph) << error;
        EXPECT_EQ(morph->vertexCount(), kVertices);
        EXPECT_EQ(morph->components(), attribute.components);
        std::vector<float> expected;
        std::vector<float> actual;
        for (size_t s = 0; s < weightSets.size(); ++s) {
            SCOPED_TRACE("weight set " + std::to_string(s));
            const float difference =
                compareExtra(*morph, attribute, weightSets[s], &expected, &actual);
            ASSERT_EQ(actual.size(), expected.size());
            EXPECT_LE(difference, extraTolerance(attribute.semantic));
            float& worst = largest[extraKind(attribute.semantic)];
            worst = std::max(worst, difference);
            ++checks;
            if (attribute.semantic == "COLOR_0") {
                for (float value : actual) {
                    EXPECT_GE(value, 0.0f);
                    EXPECT_LE(value, 1.0f);
                    clamped += (value == 0.0f || value == 1.0f) ? 1 : 0;
                }
            } else if (attribute.semantic == "TANGENT") {
                for (uint32_t v = 0; v < kVertices; ++v) {
                    // The handedness is copied, never computed: exactly the neutral's.
                    EXPECT_EQ(actual[size_t{v} * 4 + 3], attribute.neutral[size_t{v} * 4 + 3]);
                }
                if (s == 2) {
                    for (int c = 0; c < 3; ++c) {
                        EXPECT_EQ(actual[static_cast<size_t>(c)],
                                  attribute.neutral[static_cast<size_t>(c)]);
                    }
                }
            }
        }
    }
    EXPECT_GT(clamped, 0u) << "no colour reached the clamp; the test lost its point";
    std::printf("clamped colour components: %zu\n", clamped);
    printLargest("synthetic extra attributes", checks, largest);
}

TEST_F(ExtraAttributeMorphTest, malformedAttributesFailWithAMessage) {
    std::string error;
    ExtraAttribute wide;
    wide.semantic = "COLOR_0";
    wide.components = 5;
    wide.neutral.assign(10, 0.5f);
    EXPECT_FALSE(render::ExtraAttributeMorph::create(*mContext, wide, &error));
    EXPECT_NE(error.find("components"), std::string::npos) << error;

    ExtraAttribute ragged;
    ragged.semantic = "TEXCOORD_0";
    ragged.components = 2;
    ragged.neutral.assign(8, 0.5f);
    ragged.targetDeltas = {{}, std::vector<float>(6, 0.1f)};
    error.clear();
    EXPECT_FALSE(render::ExtraAttributeMorph::create(*mContext, ragged, &error));
    EXPECT_NE(error.find("target 1"), std::string::npos) << error;
}

}  // namespace
}  // namespace morph::test
