// The glTF loader on the Khronos sample assets in tests/data/gltf (part of the repository, with
// their licenses), with counts read from their JSON and values decoded here from the raw .bin
// bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "io/gltf_builder.h"
#include "io/gltf_loader.h"
#include "test_data.h"

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, makeGlb, loadDoc, ...

const fs::path kSamples = morph::test::khronosSample("");

float floatAt(const std::vector<uint8_t>& bytes, size_t offset) {
    uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) {
        bits |= uint32_t{bytes.at(offset + static_cast<size_t>(i))} << (8 * i);
    }
    float value = 0;
    std::memcpy(&value, &bits, 4);
    return value;
}

uint32_t u16At(const std::vector<uint8_t>& bytes, size_t offset) {
    return uint32_t{bytes.at(offset)} | (uint32_t{bytes.at(offset + 1)} << 8);
}

int32_t s16At(const std::vector<uint8_t>& bytes, size_t offset) {
    return static_cast<int16_t>(static_cast<uint16_t>(u16At(bytes, offset)));
}

// The BIN chunk of a GLB, found from its header (§4.3.3).
std::vector<uint8_t> glbBin(const std::vector<uint8_t>& glb) {
    const size_t jsonLength = glb.at(12) | (size_t{glb.at(13)} << 8) | (size_t{glb.at(14)} << 16) |
                              (size_t{glb.at(15)} << 24);
    const size_t binStart = 20 + jsonLength + 8;
    return std::vector<uint8_t>(glb.begin() + static_cast<std::ptrdiff_t>(binStart), glb.end());
}

TEST(GltfSamples, everyFileLoads) {
    size_t loaded = 0;
    for (const auto& entry : fs::recursive_directory_iterator(kSamples)) {
        const std::string extension = entry.path().extension().string();
        if (extension != ".gltf" && extension != ".glb") {
            continue;
        }
        SCOPED_TRACE(entry.path().string());
        std::string error;
        const auto asset = loadGltf(entry.path(), &error);
        ASSERT_TRUE(asset) << error;
        EXPECT_FALSE(asset->meshes.empty());
        // The Khronos samples pass the glTF-Validator, so no recoverable error may be found in
        // them: strict loads them too.
        GltfLimits strict;
        strict.strict = true;
        EXPECT_TRUE(loadGltf(entry.path(), &error, strict)) << error;
        ++loaded;
    }
    EXPECT_GE(loaded, 6u);
}

// AnimatedMorphCube/glTF: accessors 0 NORMAL, 1 TANGENT, 2 POSITION (view 2 at byte 672),
// targets {3 NORMAL, 4 POSITION (byte 1248), 5 TANGENT} and {6, 7 (byte 2112), 8}, 9 indices
// (36 UNSIGNED_SHORT at byte 2688), animation input 10 (127 keys), output 11 (254 floats at 3268).
void checkAnimatedMorphCube(const Asset& asset, const std::vector<uint8_t>& bin) {
    ASSERT_EQ(asset.meshes.size(), 1u);
    const AssetMesh& mesh = asset.meshes[0];
    EXPECT_EQ(mesh.name, "Cube");
    EXPECT_EQ(mesh.targetCount, 2u);
    EXPECT_EQ(mesh.weights, (std::vector<float>{0, 0}));
    ASSERT_EQ(mesh.primitives.size(), 1u);
    const AssetPrimitive& primitive = mesh.primitives[0];
    EXPECT_FALSE(primitive.flatNormals);
    ASSERT_EQ(primitive.mesh.vertexCount(), 24u);
    ASSERT_EQ(primitive.mesh.targetCount(), 2u);
    EXPECT_EQ(primitive.mesh.triangleIndices.size(), 36u);
    EXPECT_EQ(primitive.mesh.faceSizes.size(), 12u);
    for (size_t v = 0; v < 24; v += 5) {
        for (int c = 0; c < 3; ++c) {
            const size_t component = v * 12 + static_cast<size_t>(c) * 4;
            EXPECT_EQ(primitive.mesh.neutral[v].position[c], floatAt(bin, 672 + component));
            EXPECT_EQ(primitive.mesh.neutral[v].normal[c], floatAt(bin, 0 + component));
            EXPECT_EQ(primitive.mesh.targets[0].deltas[v].position[c],
                      floatAt(bin, 1248 + component));
            EXPECT_EQ(primitive.mesh.targets[1].deltas[v].position[c],
                      floatAt(bin, 2112 + component));
        }
    }
    for (size_t i = 0; i < 36; i += 7) {
        EXPECT_EQ(primitive.mesh.triangleIndices[i], u16At(bin, 2688 + 2 * i));
    }
    // Both targets move POSITION, NORMAL and TANGENT; TANGENT is the one extra.
    EXPECT_EQ(primitive.movedAttributes[0],
              (std::vector<std::string>{"POSITION", "NORMAL", "TANGENT"}));
    ASSERT_EQ(primitive.mesh.extras.size(), 1u);
    EXPECT_EQ(primitive.mesh.extras[0].semantic, "TANGENT");
    EXPECT_EQ(primitive.mesh.extras[0].components, 4u);
    EXPECT_EQ(primitive.mesh.extras[0].neutral[4 * 3 + 1], floatAt(bin, 288 + (4 * 3 + 1) * 4));
    EXPECT_EQ(primitive.mesh.extras[0].targetDeltas[1][4 * 3 + 2],
              floatAt(bin, 2400 + (3 * 3 + 2) * 4));

    ASSERT_EQ(asset.animations.size(), 1u);
    const AssetAnimation& animation = asset.animations[0];
    EXPECT_EQ(animation.name, "Square");
    ASSERT_EQ(animation.samplers.size(), 1u);
    ASSERT_EQ(animation.channels.size(), 1u);
    EXPECT_EQ(animation.channels[0].path, AnimationPath::Weights);
    EXPECT_EQ(animation.samplers[0].components, 2u);
    EXPECT_EQ(animation.samplers[0].input.size(), 127u);
    ASSERT_EQ(animation.samplers[0].output.size(), 254u);
    EXPECT_EQ(animation.samplers[0].output[101], floatAt(bin, 3268 + 101 * 4));
    EXPECT_EQ(animation.samplers[0].input[126], floatAt(bin, 2760 + 126 * 4));
}

TEST(GltfSamples, animatedMorphCube) {
    const fs::path dir = kSamples / "AnimatedMorphCube";
    std::string error;
    const auto asset = loadGltf(dir / "glTF" / "AnimatedMorphCube.gltf", &error);
    ASSERT_TRUE(asset) << error;
    checkAnimatedMorphCube(*asset, readBytes(dir / "glTF" / "AnimatedMorphCube.bin"));
    ASSERT_EQ(asset->nodes.size(), 1u);
    EXPECT_EQ(asset->nodes[0].name, "AnimatedMorphCube");
    EXPECT_EQ(asset->nodes[0].mesh, 0);
    EXPECT_EQ(asset->nodes[0].scale, glm::dvec3(100.0));
    EXPECT_DOUBLE_EQ(asset->nodes[0].rotation.y, 0.7071067);
    EXPECT_DOUBLE_EQ(asset->nodes[0].rotation.z, -0.7071068);
    EXPECT_EQ(asset->scenes, (std::vector<std::vector<int>>{{0}}));
    EXPECT_TRUE(asset->warnings.empty()) << allWarnings(*asset);

    const fs::path glbPath = dir / "glTF-Binary" / "AnimatedMorphCube.glb";
    const auto glb = loadGltf(glbPath, &error);
    ASSERT_TRUE(glb) << error;
    checkAnimatedMorphCube(*glb, glbBin(readBytes(glbPath)));
}

TEST(GltfSamples, animatedMorphCubeQuantized) {
    // KHR_mesh_quantization: accessor 0 NORMAL BYTE normalized (view 0, stride 4), 1 POSITION
    // UNSIGNED_SHORT (view 1 at byte 288, stride 8), targets {2 NORMAL, 3 POSITION SHORT at
    // 288 + 192} and {4, 5 at 288 + 384}, 6 indices (byte 864), 7 times (127 floats at 936),
    // 8 weights UNSIGNED_BYTE normalized (254 at 1444).
    const fs::path dir = kSamples / "AnimatedMorphCube" / "glTF-Quantized";
    std::string error;
    const auto asset = loadGltf(dir / "AnimatedMorphCube.gltf", &error);
    ASSERT_TRUE(asset) << error;
    const std::vector<uint8_t> bin = readBytes(dir / "AnimatedMorphCube.bin");
    EXPECT_EQ(asset->extensionsRequired, std::vector<std::string>{"KHR_mesh_quantization"});
    EXPECT_TRUE(asset->warnings.empty()) << allWarnings(*asset);
    ASSERT_EQ(asset->meshes.size(), 1u);
    EXPECT_EQ(asset->meshes[0].targetCount, 2u);
    const AssetPrimitive& primitive = asset->meshes[0].primitives[0];
    ASSERT_EQ(primitive.mesh.vertexCount(), 24u);
    EXPECT_EQ(primitive.mesh.triangleIndices.size(), 36u);
    EXPECT_TRUE(primitive.mesh.extras.empty());
    for (size_t v = 0; v < 24; v += 3) {
        for (int c = 0; c < 3; ++c) {
            const auto cs = static_cast<size_t>(c);
            EXPECT_EQ(primitive.mesh.neutral[v].position[c],
                      static_cast<float>(u16At(bin, 288 + v * 8 + cs * 2)));
            EXPECT_EQ(primitive.mesh.targets[0].deltas[v].position[c],
                      static_cast<float>(s16At(bin, 288 + 192 + v * 8 + cs * 2)));
            const auto normalByte = static_cast<int8_t>(bin.at(v * 4 + cs));
            EXPECT_FLOAT_EQ(primitive.mesh.neutral[v].normal[c],
                            std::max(static_cast<float>(normalByte) / 127.0f, -1.0f));
        }
    }
    // The quantization scale lives in node 0's transform, under node 1.
    ASSERT_EQ(asset->nodes.size(), 2u);
    EXPECT_EQ(asset->nodes[1].children, std::vector<int>{0});
    EXPECT_NEAR(asset->nodes[0].scale.x, 3.64900689e-06, 1e-15);
    EXPECT_EQ(asset->scenes, (std::vector<std::vector<int>>{{1}}));

    const AnimationSampler& sampler = asset->animations[0].samplers[0];
    EXPECT_EQ(sampler.components, 2u);
    ASSERT_EQ(sampler.output.size(), 254u);
    for (size_t k = 0; k < 254; k += 17) {
        EXPECT_FLOAT_EQ(sampler.output[k], static_cast<float>(bin.at(1444 + k)) / 255.0f);
    }
    EXPECT_EQ(sampler.input[5], floatAt(bin, 936 + 5 * 4));
}

TEST(GltfSamples, simpleMorph) {
    // One triangle, no normals, two targets; geometry in simpleMorphGeometry.bin (indices at 0,
    // positions at 8 with stride 12, targets at 8 + 36 and 8 + 72), animation in
    // simpleMorphAnimation.bin (5 times, 10 weights).
    const fs::path dir = kSamples / "SimpleMorph";
    const std::vector<uint8_t> geometry = readBytes(dir / "glTF" / "simpleMorphGeometry.bin");
    const std::vector<uint8_t> animationBin = readBytes(dir / "glTF" / "simpleMorphAnimation.bin");
    for (const fs::path& path :
         {dir / "glTF" / "SimpleMorph.gltf", dir / "glTF-Embedded" / "SimpleMorph.gltf"}) {
        SCOPED_TRACE(path.string());
        std::string error;
        const auto asset = loadGltf(path, &error);
        ASSERT_TRUE(asset) << error;
        ASSERT_EQ(asset->meshes.size(), 1u);
        const AssetMesh& mesh = asset->meshes[0];
        EXPECT_EQ(mesh.targetCount, 2u);
        EXPECT_EQ(mesh.weights, (std::vector<float>{0.5f, 0.5f}));
        const AssetPrimitive& primitive = mesh.primitives[0];
        EXPECT_TRUE(primitive.flatNormals);
        ASSERT_EQ(primitive.mesh.vertexCount(), 3u);
        EXPECT_EQ(
            primitive.mesh.triangleIndices,
            (std::vector<uint32_t>{u16At(geometry, 0), u16At(geometry, 2), u16At(geometry, 4)}));
        for (size_t v = 0; v < 3; ++v) {
            for (int c = 0; c < 3; ++c) {
                const size_t at = 8 + v * 12 + static_cast<size_t>(c) * 4;
                EXPECT_EQ(primitive.mesh.neutral[v].position[c], floatAt(geometry, at));
                EXPECT_EQ(primitive.mesh.targets[0].deltas[v].position[c],
                          floatAt(geometry, at + 36));
                EXPECT_EQ(primitive.mesh.targets[1].deltas[v].position[c],
                          floatAt(geometry, at + 72));
            }
            // The triangle lies in z = 0: its generated normal is +Z.
            expectVec3(primitive.mesh.neutral[v].normal, 0, 0, 1);
        }
        ASSERT_EQ(asset->animations.size(), 1u);
        const AnimationSampler& sampler = asset->animations[0].samplers[0];
        EXPECT_EQ(sampler.components, 2u);
        ASSERT_EQ(sampler.input.size(), 5u);
        ASSERT_EQ(sampler.output.size(), 10u);
        for (size_t k = 0; k < 5; ++k) {
            EXPECT_EQ(sampler.input[k], floatAt(animationBin, 4 * k));
        }
        for (size_t k = 0; k < 10; ++k) {
            EXPECT_EQ(sampler.output[k], floatAt(animationBin, 20 + 4 * k));
        }
    }
}

TEST(GltfSamples, morphPrimitivesTest) {
    // Two primitives of one mesh, one POSITION target each: 21 vertices / 72 indices and
    // 9 vertices / 24 indices; TEXCOORD_0 is not morphed, the texture is never opened.
    const fs::path dir = kSamples / "MorphPrimitivesTest" / "glTF";
    std::string error;
    const auto asset = loadGltf(dir / "MorphPrimitivesTest.gltf", &error);
    ASSERT_TRUE(asset) << error;
    const std::vector<uint8_t> bin = readBytes(dir / "MorphPrimitivesTest.bin");
    ASSERT_EQ(asset->meshes.size(), 1u);
    const AssetMesh& mesh = asset->meshes[0];
    EXPECT_EQ(mesh.name, "mesh");
    EXPECT_EQ(mesh.targetCount, 1u);
    EXPECT_EQ(mesh.weights, std::vector<float>{0.5f});
    ASSERT_EQ(mesh.primitives.size(), 2u);
    EXPECT_EQ(mesh.primitives[0].mesh.vertexCount(), 21u);
    EXPECT_EQ(mesh.primitives[0].mesh.triangleIndices.size(), 72u);
    EXPECT_EQ(mesh.primitives[1].mesh.vertexCount(), 9u);
    EXPECT_EQ(mesh.primitives[1].mesh.triangleIndices.size(), 24u);
    for (const AssetPrimitive& primitive : mesh.primitives) {
        EXPECT_FALSE(primitive.flatNormals);
        // TEXCOORD_0 is kept for export and the shaders, though no target moves it.
        ASSERT_EQ(primitive.mesh.extras.size(), 1u);
        EXPECT_EQ(primitive.mesh.extras[0].semantic, "TEXCOORD_0");
        EXPECT_EQ(primitive.mesh.extras[0].neutral.size(), 2 * primitive.mesh.vertexCount());
        ASSERT_EQ(primitive.mesh.extras[0].targetDeltas.size(), 1u);
        EXPECT_TRUE(primitive.mesh.extras[0].targetDeltas[0].empty());
        EXPECT_EQ(primitive.movedAttributes, (std::vector<std::vector<std::string>>{{"POSITION"}}));
    }
    // Primitive 1: POSITION at byte 1224, NORMAL at 1116, target at 1404, all stride 12.
    const AssetPrimitive& second = mesh.primitives[1];
    for (size_t v = 0; v < 9; v += 2) {
        for (int c = 0; c < 3; ++c) {
            const size_t at = v * 12 + static_cast<size_t>(c) * 4;
            EXPECT_EQ(second.mesh.neutral[v].position[c], floatAt(bin, 1224 + at));
            EXPECT_EQ(second.mesh.neutral[v].normal[c], floatAt(bin, 1116 + at));
            EXPECT_EQ(second.mesh.targets[0].deltas[v].position[c], floatAt(bin, 1404 + at));
        }
    }
    for (size_t i = 0; i < 24; i += 5) {
        EXPECT_EQ(second.mesh.triangleIndices[i], u16At(bin, 1068 + 2 * i));
    }
    ASSERT_EQ(asset->nodes.size(), 2u);
    EXPECT_EQ(asset->nodes[0].children, std::vector<int>{1});
    EXPECT_EQ(asset->nodes[1].mesh, 0);
    EXPECT_TRUE(asset->animations.empty());
}

}  // namespace
}  // namespace morph::io
