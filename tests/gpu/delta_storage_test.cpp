// Every way MorphTargetBuffers stores deltas (dense, sparse, position-only, none; f32, f16,
// snorm16) on every path equals the CPU reference blending the same quantized mesh: every float
// compares equal on lavapipe, as the decodes are exact and the sums run in the same order (a -0
// may come back +0 where a path skips a zero term); within 1e-5 elsewhere.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "core/delta_format.h"
#include "core/morph.h"
#include "gpu/gpu_test_support.h"
#include "gpu/random_mesh.h"
#include "io/gltf_loader.h"
#include "io/quantized_gltf.h"
#include "render/morph_renderer.h"
#include "render/morph_target_buffers.h"

namespace morph::test {
namespace {

using render::MorphPath;
using render::TargetStorage;

// Target k by k % 5: 0 dense with normals; 1 dense, position only (a glTF POSITION-only
// target); 2 a band of 10% of the vertices with normals; 3 scattered 5% of the vertices,
// position only; 4 moves nothing.
MorphMesh mixedMorphMesh(uint32_t vertexCount, uint32_t targetCount, uint32_t seed) {
    MorphMesh mesh = randomMorphMesh(vertexCount, targetCount, seed);
    std::mt19937 rng(seed + 1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (uint32_t k = 0; k < targetCount; ++k) {
        std::vector<VertexDelta>& deltas = mesh.targets[k].deltas;
        const uint32_t kind = k % 5;
        const uint32_t bandStart = std::uniform_int_distribution<uint32_t>(0, vertexCount - 1)(rng);
        const uint32_t bandLength = std::max(1u, vertexCount / 10);
        for (uint32_t v = 0; v < vertexCount; ++v) {
            const bool inBand = (v + vertexCount - bandStart) % vertexCount < bandLength;
            if (kind == 1 || kind == 3) {
                deltas[v].normal = glm::vec3(0.0f);
            }
            if ((kind == 2 && !inBand) || (kind == 3 && unit(rng) >= 0.05f) || kind == 4) {
                deltas[v] = VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)};
            }
        }
    }
    return mesh;
}

// The same mesh with targets held sparse on the host (MorphTarget::sparse), mixed with dense
// ones: the band, the scattered and the empty targets, and every third dense one (held sparse
// with all its vertices listed, so Auto still stores it dense on the device).
MorphMesh keptSparse(const MorphMesh& dense) {
    MorphMesh mesh = dense;
    for (uint32_t k = 0; k < mesh.targetCount(); ++k) {
        if (k % 5 >= 2 || k % 3 == 0) {
            mesh.targets[k] = sparseTarget(mesh.targets[k]);
        }
    }
    return mesh;
}

// Every third weight zero, unless `allActive`.
std::vector<float> someWeights(uint32_t targetCount, uint32_t trial, bool allActive = false) {
    std::mt19937 rng(31 * trial + targetCount);
    std::uniform_real_distribution<float> weight(0.1f, 1.5f);
    std::vector<float> weights(targetCount);
    for (uint32_t k = 0; k < targetCount; ++k) {
        const float sign = (k + trial) % 2 == 0 ? 1.0f : -1.0f;
        weights[k] = !allActive && (k + trial) % 3 == 0 ? 0.0f : sign * weight(rng);
    }
    return weights;
}

class DeltaStorageTest : public GpuTest {
protected:
    // The read-back of `path` equals the CPU reference for a few weight sets.
    void expectReadBackMatches(const MorphMesh& mesh, MorphPath path, TargetStorage storage,
                               bool allActive = false) {
        render::RendererOptions options;
        options.width = options.height = 16;
        options.path = path;
        options.targetStorage = storage;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
        ASSERT_TRUE(renderer) << error;
        const float tolerance = isLavapipe() ? 0.0f : 1e-5f;
        for (uint32_t trial = 0; trial < 3; ++trial) {
            const std::vector<float> weights = someWeights(mesh.targetCount(), trial, allActive);
            auto actual = renderer->readBackMorph(weights, &error);
            ASSERT_TRUE(actual) << error;
            std::vector<Vertex> expected(mesh.vertexCount());
            blendMorphTargets(mesh, weights.data(), weights.size(), expected.data());
            uint32_t mismatches = 0;
            for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
                for (int c = 0; c < 3; ++c) {
                    const bool same =
                        std::abs((*actual)[v].position[c] - expected[v].position[c]) <= tolerance &&
                        std::abs((*actual)[v].normal[c] - expected[v].normal[c]) <= tolerance;
                    if (!same && mismatches++ < 3) {
                        ADD_FAILURE() << "trial " << trial << ", vertex " << v << ", component "
                                      << c << ": position " << (*actual)[v].position[c] << " vs "
                                      << expected[v].position[c] << ", normal "
                                      << (*actual)[v].normal[c] << " vs " << expected[v].normal[c];
                    }
                }
            }
            EXPECT_EQ(mismatches, 0u) << "trial " << trial;
        }
    }
};

// One context per (path, format, storage), every K inside: the context and its validation layer
// are most of a test's time.
class DeltaStoragePathTest
    : public DeltaStorageTest,
      public ::testing::WithParamInterface<std::tuple<MorphPath, DeltaFormat, TargetStorage>> {};

TEST_P(DeltaStoragePathTest, readBackEqualsCpuReference) {
    const auto [path, format, storage] = GetParam();
    for (uint32_t targetCount : {1u, 4u, 5u, 64u}) {
        SCOPED_TRACE("K = " + std::to_string(targetCount));
        // 1003 vertices: not a multiple of the workgroup size.
        MorphMesh mesh = mixedMorphMesh(1003, targetCount, 500 + targetCount);
        std::string error;
        ASSERT_TRUE(quantizeDeltas(mesh, format, &error)) << error;
        expectReadBackMatches(mesh, path, storage);

        // Held sparse on the host, quantized as such: the reference gives the dense form's bits,
        // and the path gives the reference's values.
        SCOPED_TRACE("targets kept sparse");
        MorphMesh sparse = keptSparse(mixedMorphMesh(1003, targetCount, 500 + targetCount));
        ASSERT_TRUE(quantizeDeltas(sparse, format, &error)) << error;
        ASSERT_TRUE(sparse.targets[targetCount > 2 ? 2 : 0].sparse);
        for (uint32_t trial = 0; trial < 3; ++trial) {
            const std::vector<float> weights = someWeights(targetCount, trial);
            std::vector<Vertex> fromDense(mesh.vertexCount());
            std::vector<Vertex> fromSparse(mesh.vertexCount());
            blendMorphTargets(mesh, weights.data(), weights.size(), fromDense.data());
            blendMorphTargets(sparse, weights.data(), weights.size(), fromSparse.data());
            ASSERT_EQ(
                std::memcmp(fromDense.data(), fromSparse.data(), fromDense.size() * sizeof(Vertex)),
                0)
                << "trial " << trial;
        }
        expectReadBackMatches(sparse, path, storage);
    }
}

const char* storageName(TargetStorage storage) {
    switch (storage) {
        case TargetStorage::Auto:
            return "auto";
        case TargetStorage::Dense:
            return "dense";
        case TargetStorage::Sparse:
            return "sparse";
    }
    return "?";
}

auto layoutName = [](const auto& param) {
    return std::string(render::toString(std::get<0>(param.param))) + "_" +
           toString(std::get<1>(param.param)) + "_" + storageName(std::get<2>(param.param));
};

INSTANTIATE_TEST_SUITE_P(
    GpuLayouts, DeltaStoragePathTest,
    ::testing::Combine(::testing::Values(MorphPath::Vertex, MorphPath::Compute),
                       ::testing::Values(DeltaFormat::F32, DeltaFormat::F16, DeltaFormat::Snorm16),
                       ::testing::Values(TargetStorage::Auto, TargetStorage::Dense,
                                         TargetStorage::Sparse)),
    layoutName);

// The CPU path blends the MorphMesh itself (CpuMorph); the GPU storage does not apply to it,
// the quantized values do.
INSTANTIATE_TEST_SUITE_P(CpuPath, DeltaStoragePathTest,
                         ::testing::Combine(::testing::Values(MorphPath::Cpu),
                                            ::testing::Values(DeltaFormat::F32, DeltaFormat::F16,
                                                              DeltaFormat::Snorm16),
                                            ::testing::Values(TargetStorage::Auto)),
                         layoutName);

TEST_F(DeltaStorageTest, eachTargetIsStoredTheCheapestWay) {
    const MorphMesh mesh = mixedMorphMesh(2000, 10, 7);
    vk::CommandRunner commands(*mContext);
    std::string error;
    auto automatic =
        render::MorphTargetBuffers::create(*mContext, commands, mesh, TargetStorage::Auto, &error);
    ASSERT_TRUE(automatic) << error;
    for (uint32_t k = 0; k < mesh.targetCount(); ++k) {
        SCOPED_TRACE("target " + std::to_string(k));
        const uint32_t kind = k % 5;
        EXPECT_EQ(automatic->isSparse(k), kind == 2 || kind == 3);
        EXPECT_EQ(automatic->hasNormalDeltas(k), kind == 0 || kind == 2);
    }
    auto dense =
        render::MorphTargetBuffers::create(*mContext, commands, mesh, TargetStorage::Dense, &error);
    ASSERT_TRUE(dense) << error;
    // Dense f32: 12 bytes per vertex for each of the 8 moving targets' positions, and for the
    // normals of targets 0, 2, 5, 7 only.
    EXPECT_EQ(dense->deltaBytes(), uint64_t{2000} * 12 * (8 + 4));
    // Sparse storage of the 10% and 5% targets: their entries and the shared list heads cost
    // far less than four dense arrays.
    EXPECT_LT(automatic->deltaBytes(), dense->deltaBytes() * 2 / 3);

    // Held sparse on the host, the targets are stored the same way in the same bytes.
    const MorphMesh sparse = keptSparse(mesh);
    for (TargetStorage storage : {TargetStorage::Auto, TargetStorage::Dense}) {
        SCOPED_TRACE(storageName(storage));
        auto fromDense =
            render::MorphTargetBuffers::create(*mContext, commands, mesh, storage, &error);
        auto fromSparse =
            render::MorphTargetBuffers::create(*mContext, commands, sparse, storage, &error);
        ASSERT_TRUE(fromDense && fromSparse) << error;
        EXPECT_EQ(fromSparse->deltaBytes(), fromDense->deltaBytes());
        for (uint32_t k = 0; k < mesh.targetCount(); ++k) {
            EXPECT_EQ(fromSparse->isSparse(k), fromDense->isSparse(k)) << "target " << k;
            EXPECT_EQ(fromSparse->hasNormalDeltas(k), fromDense->hasNormalDeltas(k))
                << "target " << k;
        }
    }
    // A malformed sparse target is refused with a message, not read out of bounds.
    MorphMesh unsorted = sparse;
    MorphTarget& broken = unsorted.targets[2];
    ASSERT_GE(broken.sparseIndices.size(), 2u);
    std::swap(broken.sparseIndices[0], broken.sparseIndices[1]);
    EXPECT_FALSE(render::MorphTargetBuffers::create(*mContext, commands, unsorted,
                                                    TargetStorage::Auto, &error));
    EXPECT_NE(error.find("strictly increase"), std::string::npos) << error;

    MorphMesh half = mesh;
    ASSERT_TRUE(quantizeDeltas(half, DeltaFormat::F16, &error)) << error;
    auto halfDense =
        render::MorphTargetBuffers::create(*mContext, commands, half, TargetStorage::Dense, &error);
    ASSERT_TRUE(halfDense) << error;
    EXPECT_EQ(halfDense->deltaBytes(), uint64_t{2000} * 8 * (8 + 4));
}

// More active targets than the active list's uniform block holds (MORPH_MAX_ACTIVE_TARGETS):
// the entries beyond it come from the overflow storage buffer, in the same target order.
TEST_F(DeltaStorageTest, activeTargetsBeyondTheUniformBlockOverflowInOrder) {
    const MorphMesh mesh = randomMorphMesh(120, MORPH_MAX_ACTIVE_TARGETS + 150, 21);
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute}) {
        SCOPED_TRACE(render::toString(path));
        expectReadBackMatches(mesh, path, TargetStorage::Dense, /*allActive=*/true);
    }
    // snorm16's scale entries follow the terms: past the block too.
    MorphMesh snorm = mesh;
    std::string error;
    ASSERT_TRUE(quantizeDeltas(snorm, DeltaFormat::Snorm16, &error)) << error;
    expectReadBackMatches(snorm, MorphPath::Compute, TargetStorage::Dense, /*allActive=*/true);
}

// KHR_mesh_quantization files: the loader keeps the targets' codes and scales (1 / 32767,
// 1 / 127, 1: not powers of two), and every path decodes code * scale as the CPU reference's
// deltas hold it, bit for bit on lavapipe, the clamped -32768 / -128 codes included.
struct QuantizedCase {
    const char* name;
    int positionType;
    bool positionNormalized;
};

class QuantizedGltfStoreTest : public DeltaStorageTest {
protected:
    MorphMesh loadQuantized(const QuantizedCase& c, uint32_t seed) {
        using namespace io::gltf_test;
        std::vector<QuantizedTargetSpec> specs(6);
        for (size_t k = 0; k < specs.size(); ++k) {
            specs[k].positionType = c.positionType;
            specs[k].positionNormalized = c.positionNormalized;
            specs[k].normalType = k % 3 == 1 ? 0 : k % 3 == 2 ? kShort : kByte;
            specs[k].sparseVertices = k >= 4;
        }
        const QuantizedGltf file = quantizedGltf(345, specs, seed);
        std::string error;
        const std::optional<Asset> asset = loadDoc(c.name, file.doc, file.blob, &error);
        EXPECT_TRUE(asset) << error;
        return asset ? asset->meshes.at(0).primitives.at(0).mesh : MorphMesh{};
    }
};

constexpr QuantizedCase kQuantizedCases[] = {{"shortNormalized", io::gltf_test::kShort, true},
                                             {"byteNormalized", io::gltf_test::kByte, true},
                                             {"shortUnnormalized", io::gltf_test::kShort, false},
                                             {"byteUnnormalized", io::gltf_test::kByte, false}};

TEST_F(QuantizedGltfStoreTest, everyPathDecodesTheCodesBitForBit) {
    for (const QuantizedCase& c : kQuantizedCases) {
        SCOPED_TRACE(c.name);
        const MorphMesh mesh = loadQuantized(c, 11);
        ASSERT_EQ(mesh.deltaFormat, DeltaFormat::Snorm16);
        for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu}) {
            SCOPED_TRACE(render::toString(path));
            for (TargetStorage storage :
                 {TargetStorage::Auto, TargetStorage::Dense, TargetStorage::Sparse}) {
                expectReadBackMatches(mesh, path, storage);
                if (path == MorphPath::Cpu) {
                    break;  // the CPU path blends the MorphMesh; the storage does not apply
                }
            }
        }
    }
}

TEST_F(QuantizedGltfStoreTest, bundledQuantizedAssetsMatchBitForBit) {
    for (const char* name :
         {"assets/gltf/quantized.gltf",
          "tests/data/gltf/AnimatedMorphCube/glTF-Quantized/AnimatedMorphCube.gltf"}) {
        SCOPED_TRACE(name);
        std::string error;
        const std::optional<Asset> asset =
            io::loadGltf(std::filesystem::path(VKMORPH_SOURCE_DIR) / name, &error);
        ASSERT_TRUE(asset) << error;
        const MorphMesh& mesh = asset->meshes.at(0).primitives.at(0).mesh;
        ASSERT_EQ(mesh.deltaFormat, DeltaFormat::Snorm16);
        for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu}) {
            SCOPED_TRACE(render::toString(path));
            expectReadBackMatches(mesh, path, TargetStorage::Auto, /*allActive=*/true);
        }
    }
}

// The store holds 16-bit texels for such a file: 8 bytes per stored delta where f32 takes 12.
TEST_F(QuantizedGltfStoreTest, storesSixteenBitsPerComponent) {
    const MorphMesh mesh = loadQuantized(kQuantizedCases[0], 5);
    ASSERT_EQ(mesh.deltaFormat, DeltaFormat::Snorm16);
    MorphMesh floats = mesh;
    std::string error;
    ASSERT_TRUE(quantizeDeltas(floats, DeltaFormat::F32, &error)) << error;
    vk::CommandRunner commands(*mContext);
    auto quantized =
        render::MorphTargetBuffers::create(*mContext, commands, mesh, TargetStorage::Dense, &error);
    ASSERT_TRUE(quantized) << error;
    auto f32 = render::MorphTargetBuffers::create(*mContext, commands, floats, TargetStorage::Dense,
                                                  &error);
    ASSERT_TRUE(f32) << error;
    // Six targets' positions, and the normals of the four with NORMAL (k % 3 != 1).
    const uint64_t deltas = uint64_t{mesh.vertexCount()} * (6 + 4);
    EXPECT_EQ(quantized->deltaBytes(), deltas * storedDeltaBytes(DeltaFormat::Snorm16));
    EXPECT_EQ(quantized->deltaBytes(), deltas * 8);
    EXPECT_GE(f32->deltaBytes(), deltas * 12);
}

// A Snorm16 mesh whose deltas are not code * scale would blend other numbers on the GPU than
// on the CPU: the store refuses it with a message.
TEST_F(QuantizedGltfStoreTest, refusesDeltasThatAreNotCodesTimesTheScale) {
    MorphMesh mesh = loadQuantized(kQuantizedCases[0], 5);
    mesh.targets[0].deltas[7].position.x =
        std::nextafter(mesh.targets[0].deltas[7].position.x, 2.0f);
    vk::CommandRunner commands(*mContext);
    std::string error;
    EXPECT_FALSE(
        render::MorphTargetBuffers::create(*mContext, commands, mesh, TargetStorage::Auto, &error));
    EXPECT_NE(error.find("vertex 7: a delta is not a 16-bit code times the target's snorm16 scale"),
              std::string::npos)
        << error;
}

// Above 128 MiB of deltas, the storage-buffer range of lavapipe that used to be a wall: 1.5 M
// vertices x 8 position-only f32 targets are 144 MB of deltas.
TEST_F(DeltaStorageTest, deltasBeyond128MiBMorphOnTheGpuPaths) {
    constexpr uint32_t kVertices = 1'500'000;
    constexpr uint32_t kTargets = 8;
    MorphMesh mesh;
    mesh.neutral.resize(kVertices);
    // A cheap generator (the 12 M values would take seconds through <random> under ASan).
    uint32_t state = 3;
    auto coordinate = [&state] {
        state = state * 1664525u + 1013904223u;
        return static_cast<float>(state >> 8) * (2.0f / 16777216.0f) - 1.0f;
    };
    for (Vertex& v : mesh.neutral) {
        v.position = {coordinate(), coordinate(), coordinate()};
        v.normal = {0.0f, 0.0f, 1.0f};
    }
    mesh.triangleIndices = {0, 1, 2};
    mesh.targets.resize(kTargets);
    for (MorphTarget& target : mesh.targets) {
        target.deltas.resize(kVertices);
        for (VertexDelta& d : target.deltas) {
            d.position = {coordinate(), coordinate(), coordinate()};
            d.normal = glm::vec3(0.0f);
        }
    }
    ASSERT_GT(uint64_t{kVertices} * kTargets * 12, uint64_t{128} << 20);
    for (MorphPath path : {MorphPath::Compute, MorphPath::Vertex}) {
        SCOPED_TRACE(render::toString(path));
        expectReadBackMatches(mesh, path, TargetStorage::Auto);
    }
}

}  // namespace
}  // namespace morph::test
