// KHR_mesh_quantization targets stay quantized: the loader keeps BYTE and SHORT target deltas,
// normalized or not, as int16 codes times the accessor's scale (DeltaFormat::Snorm16), each
// decoded delta within the glTF formula's rounding, the clamped -32768 / -128 codes included; a
// target in floats keeps the whole mesh f32.
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "core/delta_format.h"
#include "io/quantized_gltf.h"

namespace morph::io::gltf_test {
namespace {

const MorphMesh& onlyMesh(const Asset& asset) {
    return asset.meshes.at(0).primitives.at(0).mesh;
}

// |decoded - formula| within one float ulp of the formula's value: float(code) * float(1 / max)
// rounds twice where the formula rounds once.
void expectWithinRounding(float decoded, double formula, const std::string& where) {
    const double ulp = std::nextafter(std::fabs(static_cast<float>(formula)), INFINITY) -
                       std::fabs(static_cast<float>(formula));
    EXPECT_LE(std::fabs(static_cast<double>(decoded) - formula), ulp)
        << where << ": " << decoded << " vs " << formula;
}

using Variant = std::tuple<int /*position type*/, bool /*normalized*/>;

class QuantizedTargetsTest : public ::testing::TestWithParam<Variant> {};

TEST_P(QuantizedTargetsTest, keepsCodesTimesTheAccessorScale) {
    const auto [type, normalized] = GetParam();
    std::vector<QuantizedTargetSpec> specs(3);
    for (QuantizedTargetSpec& spec : specs) {
        spec.positionType = type;
        spec.positionNormalized = normalized;
    }
    specs[1].normalType = 0;  // POSITION only
    specs[2].sparseVertices = true;
    const QuantizedGltf file = quantizedGltf(6, specs, 7);
    std::string error;
    const std::optional<Asset> asset = loadDoc("quantized", file.doc, file.blob, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = onlyMesh(*asset);
    ASSERT_EQ(mesh.deltaFormat, DeltaFormat::Snorm16);
    ASSERT_EQ(mesh.targetCount(), 3u);
    const float positionScale = normalized ? static_cast<float>(1.0 / maxCode(type)) : 1.0f;
    const float normalScale = static_cast<float>(1.0 / 127.0);
    for (uint32_t k = 0; k < 3; ++k) {
        const MorphTarget& target = mesh.targets[k];
        EXPECT_EQ(target.positionScale, positionScale) << "target " << k;
        EXPECT_EQ(target.normalScale, k == 1 ? 0.0f : normalScale) << "target " << k;
        for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
            for (int c = 0; c < 3; ++c) {
                const std::string where = "target " + std::to_string(k) + ", vertex " +
                                          std::to_string(v) + ", component " + std::to_string(c);
                const int positionCode = file.positionCodes[k][3 * v + c];
                const int normalCode = file.normalCodes[k][3 * v + c];
                const float position = target.deltas[v].position[c];
                const float normal = target.deltas[v].normal[c];
                // What the GPU decodes: the clamped code times the scale, bit for bit.
                const int clamped =
                    normalized ? std::max(positionCode, -maxCode(type)) : positionCode;
                EXPECT_EQ(position, decodeInt16Delta(clamped, positionScale)) << where;
                EXPECT_TRUE(int16DeltaCode(position, positionScale)) << where;
                expectWithinRounding(position, gltfDecoded(positionCode, type, normalized),
                                     where + " POSITION");
                EXPECT_EQ(normal,
                          k == 1 ? 0.0f : decodeInt16Delta(std::max(normalCode, -127), normalScale))
                    << where;
                expectWithinRounding(normal, gltfDecoded(normalCode, kByte, true),
                                     where + " NORMAL");
            }
        }
    }
    // The extremes: a normalized minimum code is exactly -1, the maximum exactly 1.
    if (normalized) {
        EXPECT_EQ(mesh.targets[0].deltas[0].position.x, -1.0f);
        EXPECT_EQ(mesh.targets[0].deltas[0].position.y, 1.0f);
    } else {
        EXPECT_EQ(mesh.targets[0].deltas[0].position.x, static_cast<float>(minCode(type)));
    }
    EXPECT_EQ(mesh.targets[0].deltas[0].normal.x, -1.0f);
    EXPECT_EQ(mesh.targets[0].deltas[0].normal.y, 1.0f);
}

INSTANTIATE_TEST_SUITE_P(ByteAndShort, QuantizedTargetsTest,
                         ::testing::Combine(::testing::Values(kByte, kShort), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<Variant>& param) {
                             return std::string(std::get<0>(param.param) == kByte ? "byte"
                                                                                  : "short") +
                                    (std::get<1>(param.param) ? "Normalized" : "Unnormalized");
                         });

TEST(QuantizedTargets, aFloatTargetKeepsTheMeshF32) {
    std::vector<QuantizedTargetSpec> specs(2);
    specs[1].positionType = kFloat;
    const QuantizedGltf file = quantizedGltf(4, specs, 3);
    std::string error;
    const std::optional<Asset> asset = loadDoc("mixed", file.doc, file.blob, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = onlyMesh(*asset);
    EXPECT_EQ(mesh.deltaFormat, DeltaFormat::F32);
    // Decoded by the accessor reader as before: the formula rounded once.
    EXPECT_EQ(mesh.targets[0].deltas[5].position.z,
              static_cast<float>(gltfDecoded(file.positionCodes[0][17], kShort, true)));
}

TEST(QuantizedTargets, bundledQuantizedAssetsStayQuantized) {
    for (const fs::path& path :
         {fs::path(VKMORPH_SOURCE_DIR) / "assets/gltf/quantized.gltf",
          fs::path(VKMORPH_SOURCE_DIR) /
              "tests/data/gltf/AnimatedMorphCube/glTF-Quantized/AnimatedMorphCube.gltf"}) {
        SCOPED_TRACE(path.string());
        std::string error;
        const std::optional<Asset> asset = loadGltf(path, &error);
        ASSERT_TRUE(asset) << error;
        const MorphMesh& mesh = onlyMesh(*asset);
        EXPECT_EQ(mesh.deltaFormat, DeltaFormat::Snorm16);
        for (const MorphTarget& target : mesh.targets) {
            EXPECT_EQ(target.positionScale, 1.0f);  // unnormalized SHORT positions
            EXPECT_EQ(target.normalScale, static_cast<float>(1.0 / 127.0));
        }
    }
}

}  // namespace
}  // namespace morph::io::gltf_test
