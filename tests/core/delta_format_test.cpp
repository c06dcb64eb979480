// Quantized deltas: the decoded values are what the GPU decodes (exactly representable in the
// format), and the error against the original mesh stays within the format's bound.
#include "core/delta_format.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

namespace morph {
namespace {

// A neutral in [-1, 1]^3 (bounding-box diagonal about 3.46) with K targets moving up to `reach`.
MorphMesh meshWithDeltas(uint32_t vertexCount, uint32_t targetCount, float reach, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    MorphMesh mesh;
    mesh.neutral.resize(vertexCount);
    for (Vertex& v : mesh.neutral) {
        v.position = {unit(rng), unit(rng), unit(rng)};
        v.normal = {0.0f, 0.0f, 1.0f};
    }
    mesh.targets.resize(targetCount);
    for (MorphTarget& target : mesh.targets) {
        target.deltas.resize(vertexCount);
        for (VertexDelta& d : target.deltas) {
            d.position = reach * glm::vec3(unit(rng), unit(rng), unit(rng));
            d.normal = 0.5f * glm::vec3(unit(rng), unit(rng), unit(rng));
        }
    }
    return mesh;
}

float boundingBoxDiagonal(const MorphMesh& mesh) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const Vertex& v : mesh.neutral) {
        lo = glm::min(lo, v.position);
        hi = glm::max(hi, v.position);
    }
    return glm::length(hi - lo);
}

TEST(DeltaFormat, namesRoundTrip) {
    for (DeltaFormat format : {DeltaFormat::F32, DeltaFormat::F16, DeltaFormat::Snorm16}) {
        EXPECT_EQ(parseDeltaFormat(toString(format)), format);
    }
    EXPECT_FALSE(parseDeltaFormat("f64"));
    EXPECT_EQ(storedDeltaBytes(DeltaFormat::F32), 12u);
    EXPECT_EQ(storedDeltaBytes(DeltaFormat::Snorm16), 8u);
}

TEST(DeltaFormat, snorm16ScaleIsThePowerOfTwoThatHoldsTheLargestDelta) {
    for (float maxAbs : {1e-6f, 0.001f, 0.37f, 1.0f, 32767.0f, 65536.0f, 3.3e5f}) {
        const float scale = snorm16Scale(maxAbs);
        int exponent = 0;
        EXPECT_EQ(std::frexp(scale, &exponent), 0.5f) << maxAbs;  // a power of two
        EXPECT_LE(maxAbs, 32767.0f * scale) << maxAbs;
        EXPECT_GT(maxAbs, 32767.0f * scale / 2.0f) << maxAbs;  // and the smallest one
    }
    EXPECT_EQ(snorm16Scale(0.0f), 0.0f);
}

TEST(DeltaFormat, f32LeavesTheDeltasAlone) {
    const MorphMesh original = meshWithDeltas(100, 3, 0.5f, 1);
    MorphMesh mesh = original;
    std::string error;
    ASSERT_TRUE(quantizeDeltas(mesh, DeltaFormat::F32, &error)) << error;
    EXPECT_EQ(maxPositionDeltaError(original, mesh), 0.0f);
    EXPECT_EQ(mesh.deltaFormat, DeltaFormat::F32);
}

// The bound of the issue: 16-bit deltas keep the position error at or below 1e-4 of the
// bounding-box diagonal. snorm16 does for deltas as large as the model (its step is the largest
// delta / 32767); f16 rounds each component to 11 significant bits, a relative error of 2^-12,
// so it holds 1e-4 of the diagonal only while deltas stay below about 40% of the diagonal
// (here: components up to 0.25 in a model of diagonal 3.46), and is bounded per component
// beyond that.
TEST(DeltaFormat, sixteenBitErrorStaysWithinTheBound) {
    for (float reach : {0.25f, 1.0f}) {
        const MorphMesh original = meshWithDeltas(2000, 4, reach, 7);
        const float diagonal = boundingBoxDiagonal(original);
        for (DeltaFormat format : {DeltaFormat::F16, DeltaFormat::Snorm16}) {
            SCOPED_TRACE(std::string(toString(format)) + " reach " + std::to_string(reach));
            MorphMesh mesh = original;
            std::string error;
            ASSERT_TRUE(quantizeDeltas(mesh, format, &error)) << error;
            const float worst = maxPositionDeltaError(original, mesh);
            EXPECT_GT(worst, 0.0f);  // the data really was rounded
            if (format == DeltaFormat::Snorm16 || reach <= 0.25f) {
                EXPECT_LE(worst, 1e-4f * diagonal);
            }
            // Per component: f16 rounds to 11 significant bits, snorm16 to half a code.
            for (size_t k = 0; k < mesh.targets.size(); ++k) {
                const float step = mesh.targets[k].positionScale;
                for (size_t v = 0; v < mesh.neutral.size(); ++v) {
                    for (int c = 0; c < 3; ++c) {
                        const float a = original.targets[k].deltas[v].position[c];
                        const float b = mesh.targets[k].deltas[v].position[c];
                        // f16 below 2^-14 is subnormal, with a fixed step of 2^-24.
                        const float bound =
                            format == DeltaFormat::F16
                                ? std::fmax(std::ldexp(std::fabs(a), -11), std::ldexp(1.0f, -25))
                                : 0.5f * step;
                        ASSERT_LE(std::fabs(a - b), bound) << "target " << k << " vertex " << v;
                    }
                }
            }
        }
    }
}

TEST(DeltaFormat, decodedValuesAreExactlyRepresentable) {
    MorphMesh mesh = meshWithDeltas(300, 2, 0.8f, 3);
    std::string error;
    MorphMesh half = mesh;
    ASSERT_TRUE(quantizeDeltas(half, DeltaFormat::F16, &error)) << error;
    MorphMesh snorm = mesh;
    ASSERT_TRUE(quantizeDeltas(snorm, DeltaFormat::Snorm16, &error)) << error;
    for (size_t k = 0; k < 2; ++k) {
        const float scale = snorm.targets[k].positionScale;
        const float normalScale = snorm.targets[k].normalScale;
        ASSERT_GT(scale, 0.0f);
        ASSERT_GT(normalScale, 0.0f);
        for (size_t v = 0; v < 300; ++v) {
            for (int c = 0; c < 3; ++c) {
                const float h = half.targets[k].deltas[v].position[c];
                EXPECT_EQ(glm::unpackHalf1x16(glm::packHalf1x16(h)), h);
                const float code = snorm.targets[k].deltas[v].position[c] / scale;
                EXPECT_EQ(code, std::nearbyint(code));
                EXPECT_LE(std::fabs(code), 32767.0f);
                const float normalCode = snorm.targets[k].deltas[v].normal[c] / normalScale;
                EXPECT_EQ(normalCode, std::nearbyint(normalCode));
            }
        }
    }
}

TEST(DeltaFormat, unrepresentableDeltasFailWithAMessage) {
    MorphMesh mesh = meshWithDeltas(10, 1, 0.5f, 4);
    mesh.targets[0].name = "wide";
    mesh.targets[0].deltas[3].position.y = 70000.0f;
    std::string error;
    MorphMesh half = mesh;
    EXPECT_FALSE(quantizeDeltas(half, DeltaFormat::F16, &error));
    EXPECT_NE(error.find("wide"), std::string::npos) << error;
    EXPECT_NE(error.find("f16"), std::string::npos) << error;
    MorphMesh snorm = mesh;  // snorm16 scales to any finite range
    EXPECT_TRUE(quantizeDeltas(snorm, DeltaFormat::Snorm16, &error)) << error;
    mesh.targets[0].deltas[3].position.y = std::nanf("");
    EXPECT_FALSE(quantizeDeltas(mesh, DeltaFormat::Snorm16, &error));
    EXPECT_NE(error.find("not finite"), std::string::npos) << error;
}

}  // namespace
}  // namespace morph
