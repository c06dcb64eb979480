#include "core/cpu_morph.h"

#include "core/morph.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "counting_allocator.h"

namespace morph {
namespace {

constexpr uint32_t kTile = CpuMorph::kTileVertices;

// How a random target moves the mesh.
enum class TargetShape {
    Dense,               // every position and normal delta nonzero
    PositionOnly,        // normal deltas all +0.0
    Region,              // nonzero only for vertices in [regionBegin, regionEnd)
    PositionOnlyRegion,  // both of the above
};

struct Region {
    uint32_t begin = 0;
    uint32_t end = 0;
};

// Never zero, so a target that is left out or added in the wrong place changes the result.
float nonzero(std::mt19937& rng, float scale) {
    std::uniform_real_distribution<float> magnitude(0.05f, 1.0f);
    const float value = magnitude(rng) * scale;
    return (rng() & 1) != 0 ? value : -value;
}

glm::vec3 nonzeroVec3(std::mt19937& rng, float scale) {
    return {nonzero(rng, scale), nonzero(rng, scale), nonzero(rng, scale)};
}

// Neutral normals are deliberately not unit length, so the renormalization shows.
MorphMesh randomMesh(uint32_t vertexCount, std::span<const TargetShape> shapes, Region region,
                     std::mt19937& rng) {
    MorphMesh mesh;
    mesh.neutral.resize(vertexCount);
    for (Vertex& v : mesh.neutral) {
        v = {nonzeroVec3(rng, 10.0f), nonzeroVec3(rng, 2.0f)};
    }
    mesh.targets.resize(shapes.size());
    for (size_t k = 0; k < shapes.size(); ++k) {
        MorphTarget& target = mesh.targets[k];
        target.name = "t" + std::to_string(k);
        target.deltas.resize(vertexCount);
        const bool positionOnly =
            shapes[k] == TargetShape::PositionOnly || shapes[k] == TargetShape::PositionOnlyRegion;
        const bool regional =
            shapes[k] == TargetShape::Region || shapes[k] == TargetShape::PositionOnlyRegion;
        for (uint32_t i = 0; i < vertexCount; ++i) {
            const bool moves = !regional || (i >= region.begin && i < region.end);
            VertexDelta& d = target.deltas[i];
            d.position = moves ? nonzeroVec3(rng, 1.0f) : glm::vec3(0.0f);
            d.normal = moves && !positionOnly ? nonzeroVec3(rng, 0.5f) : glm::vec3(0.0f);
        }
    }
    return mesh;
}

// Zeros (both signs), negatives and positives; `count` may differ from the target count.
std::vector<float> randomWeights(size_t count, std::mt19937& rng) {
    std::vector<float> weights(count);
    std::uniform_int_distribution<int> kind(0, 9);
    std::uniform_real_distribution<float> value(-1.5f, 1.5f);
    for (float& w : weights) {
        const int k = kind(rng);
        w = k == 0 ? 0.0f : k == 1 ? -0.0f : value(rng);
    }
    return weights;
}

std::vector<Vertex> reference(const MorphMesh& mesh, std::span<const float> weights) {
    std::vector<Vertex> out(mesh.neutral.size());
    blendMorphTargets(mesh, weights.data(), std::min<size_t>(weights.size(), mesh.targetCount()),
                      out.data());
    return out;
}

std::vector<Vertex> fast(CpuMorph& morph, std::span<const float> weights) {
    // Filled with a pattern blend must overwrite everywhere.
    std::vector<Vertex> out(morph.vertexCount(), Vertex{glm::vec3(-7.0f), glm::vec3(-7.0f)});
    morph.blend(weights, out.data());
    return out;
}

// Bits, not ==: CpuMorph promises the reference's exact output, so -0.0 against +0.0 counts
// as a difference (and NaN would too, which == could not tell).
std::array<uint32_t, 6> bitsOf(const Vertex& v) {
    return std::bit_cast<std::array<uint32_t, 6>>(v);
}

// The number of vertices whose bits differ; reports the first few.
size_t countDifferences(const std::vector<Vertex>& actual, const std::vector<Vertex>& expected,
                        const std::string& context, bool report = true) {
    EXPECT_EQ(actual.size(), expected.size()) << context;
    size_t differences = 0;
    for (size_t i = 0; i < std::min(actual.size(), expected.size()); ++i) {
        if (bitsOf(actual[i]) != bitsOf(expected[i])) {
            if (report && ++differences <= 3) {
                ADD_FAILURE() << context << ": vertex " << i << " is (" << actual[i].position.x
                              << ", " << actual[i].position.y << ", " << actual[i].position.z
                              << " | " << actual[i].normal.x << ", " << actual[i].normal.y << ", "
                              << actual[i].normal.z << "), expected (" << expected[i].position.x
                              << ", " << expected[i].position.y << ", " << expected[i].position.z
                              << " | " << expected[i].normal.x << ", " << expected[i].normal.y
                              << ", " << expected[i].normal.z << ")";
            } else if (!report) {
                ++differences;
            }
        }
    }
    return differences;
}

void expectMatchesReference(const MorphMesh& mesh, CpuMorph& morph, std::span<const float> weights,
                            const std::string& context) {
    EXPECT_EQ(countDifferences(fast(morph, weights), reference(mesh, weights), context), 0u);
}

TEST(CpuMorphTest, MatchesReferenceBitForBitOnRandomMeshes) {
    std::mt19937 rng(1234);
    const uint32_t vertexCounts[] = {1,         7,         1000,          kTile - 1, kTile,
                                     kTile + 1, 2 * kTile, 3 * kTile + 5, 5000};
    const uint32_t targetCounts[] = {0, 1, 4, 5, 64};
    for (const uint32_t n : vertexCounts) {
        for (const uint32_t k : targetCounts) {
            std::vector<TargetShape> shapes(k);
            for (uint32_t t = 0; t < k; ++t) {
                shapes[t] = static_cast<TargetShape>(rng() % 4);
            }
            // A region that starts and ends inside tiles, so some tiles are partly moved.
            const Region region{n / 3, n / 3 + n / 4 + 1};
            const MorphMesh mesh = randomMesh(n, shapes, region, rng);
            for (const unsigned threads : {1u, 2u, 3u}) {
                CpuMorph morph(mesh, threads);
                ASSERT_EQ(morph.threadCount(), threads);
                const std::string context = "N=" + std::to_string(n) + " K=" + std::to_string(k) +
                                            " threads=" + std::to_string(threads);
                for (const size_t weightCount : {size_t{k}, size_t{k / 2}, size_t{k + 3}}) {
                    const std::vector<float> weights = randomWeights(weightCount, rng);
                    expectMatchesReference(mesh, morph, weights,
                                           context + " weights=" + std::to_string(weightCount));
                }
                const std::vector<float> zeros(k, 0.0f);
                expectMatchesReference(mesh, morph, zeros, context + " all weights zero");
                expectMatchesReference(mesh, morph, {}, context + " no weights");
            }
        }
    }
}

// The test data must be able to fail: with nonzero deltas everywhere, leaving out the last
// active target or swapping two targets changes the reference's bits.
TEST(CpuMorphTest, RandomDataDetectsDroppedAndReorderedTargets) {
    std::mt19937 rng(99);
    const std::vector<TargetShape> shapes(5, TargetShape::Dense);
    MorphMesh mesh = randomMesh(3000, shapes, {}, rng);
    const std::vector<float> weights = {0.3f, -0.7f, 0.0f, 1.1f, 0.45f};
    const std::vector<Vertex> expected = reference(mesh, weights);

    std::vector<float> dropped = weights;
    dropped.back() = 0.0f;
    EXPECT_EQ(countDifferences(reference(mesh, dropped), expected, "dropped", false), 3000u);

    MorphMesh reordered = mesh;
    std::swap(reordered.targets[0], reordered.targets[3]);
    std::vector<float> reorderedWeights = weights;
    std::swap(reorderedWeights[0], reorderedWeights[3]);
    EXPECT_GT(
        countDifferences(reference(reordered, reorderedWeights), expected, "reordered", false),
        100u);
}

// A -0.0 in the neutral stays -0.0 in the reference only if every term added to it is -0.0; a
// skipped +0.0 term (w > 0 times a left-out zero delta) must still turn it into +0.0.
TEST(CpuMorphTest, NegativeZeroNeutralComponentsKeepTheReferenceSign) {
    std::mt19937 rng(7);
    const std::vector<TargetShape> shapes = {TargetShape::PositionOnlyRegion, TargetShape::Region,
                                             TargetShape::PositionOnly};
    MorphMesh mesh = randomMesh(3 * kTile, shapes, {kTile, 2 * kTile}, rng);
    for (size_t i = 0; i < mesh.neutral.size(); i += 3) {
        mesh.neutral[i].position.y = -0.0f;
        mesh.neutral[i].normal.x = -0.0f;
    }
    // A -0.0 delta is stored (it is not +0.0): with w < 0 it adds +0.0.
    mesh.targets[2].deltas[5].position.y = -0.0f;
    CpuMorph morph(mesh, 2);
    const std::vector<std::vector<float>> weightSets = {
        {0.0f, 0.0f, 0.0f},  {0.5f, 0.0f, 0.0f},    {-0.5f, 0.0f, 0.0f},
        {0.0f, 0.5f, 0.0f},  {0.0f, -0.5f, 0.0f},   {0.0f, 0.0f, 0.5f},
        {0.0f, 0.0f, -0.5f}, {-0.5f, -0.25f, 0.0f}, {0.5f, -0.25f, -1.0f}};
    for (const std::vector<float>& weights : weightSets) {
        const std::vector<Vertex> expected = reference(mesh, weights);
        EXPECT_EQ(
            countDifferences(fast(morph, weights), expected,
                             "weights " + std::to_string(weights[0]) + " " +
                                 std::to_string(weights[1]) + " " + std::to_string(weights[2])),
            0u);
    }
    // The case the fix is for, spelled out: target 1 is skipped in tile 0, so only the +0.0
    // start can turn vertex 0's -0.0 into the reference's +0.0.
    const std::vector<float> weights = {0.0f, 0.5f, 0.0f};
    EXPECT_EQ(std::bit_cast<uint32_t>(reference(mesh, weights)[0].position.y), 0u);
    EXPECT_EQ(std::bit_cast<uint32_t>(fast(morph, weights)[0].position.y), 0u);
}

// Position-only targets leave the normal at renormalized(neutral normal), which for non-unit
// neutral normals is not the neutral normal: the precomputed copy must be the normalized one.
TEST(CpuMorphTest, PositionOnlyTargetsYieldRenormalizedNeutralNormals) {
    std::mt19937 rng(3);
    const std::vector<TargetShape> shapes(3, TargetShape::PositionOnly);
    MorphMesh mesh = randomMesh(kTile + 10, shapes, {}, rng);
    mesh.neutral[4].normal = glm::vec3(0.0f);  // degenerate: the reference keeps it
    CpuMorph morph(mesh, 1);
    const std::vector<float> weights = {0.25f, -1.0f, 0.75f};
    const std::vector<Vertex> out = fast(morph, weights);
    EXPECT_EQ(countDifferences(out, reference(mesh, weights), "position-only"), 0u);
    for (const size_t i : {size_t{0}, size_t{kTile + 9}}) {
        const glm::vec3 n = mesh.neutral[i].normal;
        EXPECT_GT(std::abs(glm::length(n) - 1.0f), 0.01f) << "the test needs non-unit normals";
        EXPECT_EQ(out[i].normal, n / std::sqrt(glm::dot(n, n)));
    }
    EXPECT_EQ(out[4].normal, glm::vec3(0.0f));
}

// Normals blended to exactly zero fall back to the neutral normal, not to its normalization.
TEST(CpuMorphTest, CancellingNormalsFallBackToTheNeutralNormal) {
    std::mt19937 rng(5);
    const std::vector<TargetShape> shapes = {TargetShape::Dense, TargetShape::Dense};
    MorphMesh mesh = randomMesh(2 * kTile + 3, shapes, {}, rng);
    for (size_t i = 0; i < mesh.neutral.size(); i += 2) {
        mesh.targets[1].deltas[i].normal = -mesh.neutral[i].normal;
    }
    CpuMorph morph(mesh, 3);
    const std::vector<float> weights = {0.0f, 1.0f};
    const std::vector<Vertex> out = fast(morph, weights);
    EXPECT_EQ(countDifferences(out, reference(mesh, weights), "cancelling"), 0u);
    EXPECT_EQ(out[0].normal, mesh.neutral[0].normal);
    EXPECT_EQ(out[2 * kTile + 2].normal, mesh.neutral[2 * kTile + 2].normal);
}

// A mesh whose targets are held sparse (MorphTarget::sparse), mixed with dense ones: each
// listed vertex is chosen with probability `density` per target, and some listed deltas are
// +0.0 or -0.0, which a sparse target may hold like any other value. A quarter of the neutral
// vertices have -0.0 components, so every sign rule of the skipped +0.0 terms is exercised.
MorphMesh randomSparseMesh(uint32_t vertexCount, uint32_t targetCount, std::mt19937& rng) {
    std::vector<TargetShape> shapes(targetCount, TargetShape::Dense);
    MorphMesh mesh = randomMesh(vertexCount, shapes, {}, rng);
    for (uint32_t i = 0; i < vertexCount; i += 4) {
        mesh.neutral[i].position.y = -0.0f;
        mesh.neutral[i].normal.x = -0.0f;
    }
    const double densities[] = {0.001, 0.02, 0.2, 0.9};
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (uint32_t k = 0; k < targetCount; ++k) {
        MorphTarget& target = mesh.targets[k];
        if (k % 5 == 4) {
            continue;  // stays dense
        }
        const double density = densities[rng() % 4];
        const bool positionOnly = rng() % 3 == 0;
        MorphTarget sparse;
        sparse.name = target.name;
        sparse.sparse = true;
        for (uint32_t i = 0; i < vertexCount; ++i) {
            if (unit(rng) >= density) {
                continue;
            }
            VertexDelta d = target.deltas[i];
            const uint32_t kind = rng() % 8;
            if (kind == 0) {
                d.position = glm::vec3(0.0f);
            } else if (kind == 1) {
                d.position = glm::vec3(-0.0f);
            }
            if (positionOnly) {
                d.normal = glm::vec3(0.0f);
            } else if (kind == 2) {
                d.normal = glm::vec3(-0.0f);
            }
            sparse.sparseIndices.push_back(i);
            sparse.deltas.push_back(d);
        }
        target = std::move(sparse);
    }
    return mesh;
}

// The dense targets the sparse ones stand for.
MorphMesh densified(MorphMesh mesh) {
    for (MorphTarget& target : mesh.targets) {
        target = denseTarget(target, mesh.vertexCount());
    }
    return mesh;
}

TEST(CpuMorphTest, SparseTargetsMatchTheReferenceAndTheDenseFormBitForBit) {
    std::mt19937 rng(4321);
    const uint32_t vertexCounts[] = {1, 7, kTile - 1, kTile + 1, 3 * kTile + 5};
    for (const uint32_t n : vertexCounts) {
        for (const uint32_t k : {1u, 4u, 5u, 64u}) {
            const MorphMesh mesh = randomSparseMesh(n, k, rng);
            const MorphMesh dense = densified(mesh);
            for (const unsigned threads : {1u, 3u}) {
                CpuMorph morph(mesh, threads);
                const std::string context = "N=" + std::to_string(n) + " K=" + std::to_string(k) +
                                            " threads=" + std::to_string(threads);
                for (int round = 0; round < 4; ++round) {
                    std::vector<float> weights = randomWeights(k, rng);
                    if (round == 1) {
                        for (float& w : weights) {
                            w = std::abs(w) + 0.25f;  // all positive: every skip turns -0 to +0
                        }
                    } else if (round == 2) {
                        for (float& w : weights) {
                            w = -std::abs(w) - 0.25f;  // all negative: no skip changes a bit
                        }
                    }
                    const std::string where = context + " round " + std::to_string(round);
                    const std::vector<Vertex> expected = reference(dense, weights);
                    EXPECT_EQ(countDifferences(reference(mesh, weights), expected,
                                               where + " reference, sparse vs dense"),
                              0u);
                    EXPECT_EQ(countDifferences(fast(morph, weights), expected, where), 0u);
                }
            }
        }
    }
}

// blendOver leaves the tiles that no target active now or before moves: over a sequence of
// frames into one buffer, each frame equals the reference bit for bit, also where a target
// stops moving (its tiles go back to the neutral), where zero weights of both signs come and
// go, and where the only change is whether some weight is positive (a tile whose neutral has a
// -0.0 then changes although no target moves it).
TEST(CpuMorphTest, BlendOverThePreviousFrameEqualsTheReferenceEveryFrame) {
    std::mt19937 rng(77);
    // Six regional targets, each over its own tile or two, of a mesh of eight tiles; -0.0
    // neutral components in the tiles no target moves.
    const uint32_t n = 8 * kTile - 5;
    std::vector<TargetShape> shapes(6, TargetShape::PositionOnlyRegion);
    shapes[1] = shapes[4] = TargetShape::Region;
    MorphMesh mesh = randomMesh(n, shapes, {}, rng);
    for (uint32_t k = 0; k < shapes.size(); ++k) {
        const MorphMesh regional = randomMesh(n, std::vector<TargetShape>{shapes[k]},
                                              {k * kTile, k * kTile + kTile + 9}, rng);
        mesh.targets[k].deltas = regional.targets[0].deltas;
    }
    for (uint32_t i = 6 * kTile; i < n; i += 3) {
        mesh.neutral[i].position.x = -0.0f;
        mesh.neutral[i].normal.z = -0.0f;
    }
    CpuMorph morph(mesh, 2);
    std::vector<Vertex> out(n);
    std::vector<float> previous(mesh.targetCount(), 0.0f);
    morph.blend(previous, out.data());
    const std::vector<std::vector<float>> frames = {
        {0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},  {0.0f, -0.7f, 0.0f, 0.0f, 0.0f, 0.0f},
        {0.0f, -0.7f, 0.0f, 0.0f, 0.0f, 0.3f}, {0.2f, 0.0f, -0.0f, 0.9f, 0.0f, 0.0f},
        {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f},  {0.0f, 0.0f, 0.0f, 0.0f, -0.4f, 0.0f},
        {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f},  {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.8f},
        {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, -0.8f}};
    for (size_t f = 0; f < frames.size(); ++f) {
        morph.blendOver(frames[f], previous, out.data());
        EXPECT_EQ(countDifferences(out, reference(mesh, frames[f]), "frame " + std::to_string(f)),
                  0u);
        previous = frames[f];
    }
    // A target's weight of -0.0 or 0.0 moves nothing: the previous frame's values stay, which
    // are the reference's.
    const std::vector<float> zeros = {-0.0f, 0.0f, 0.0f, 0.0f, 0.0f, -0.8f};
    morph.blendOver(zeros, previous, out.data());
    EXPECT_EQ(countDifferences(out, reference(mesh, frames.back()), "zero weights"), 0u);
}

// The case the covered-vertex rule is for: a vertex listed by the only positive-weight target,
// with a -0.0 neutral and a -0.0 delta, keeps -0.0 (-0 + -0); one that target does not list
// turns +0.0.
TEST(CpuMorphTest, SparseTargetKeepsNegativeZeroWhereItCoversTheVertex) {
    MorphMesh mesh;
    mesh.neutral.assign(100, Vertex{glm::vec3(-0.0f, 1.0f, 2.0f), glm::vec3(0.0f, 0.0f, 1.0f)});
    MorphTarget target;
    target.sparse = true;
    target.sparseIndices = {3, 50};
    target.deltas = {VertexDelta{glm::vec3(-0.0f, 1.0f, 0.0f), glm::vec3(0.0f)},
                     VertexDelta{glm::vec3(0.5f, 0.0f, 0.0f), glm::vec3(0.0f)}};
    mesh.targets.push_back(target);
    CpuMorph morph(mesh, 1);
    const std::vector<float> weights = {0.5f};
    const std::vector<Vertex> expected = reference(mesh, weights);
    EXPECT_EQ(std::bit_cast<uint32_t>(expected[3].position.x), 0x80000000u);
    EXPECT_EQ(std::bit_cast<uint32_t>(expected[4].position.x), 0u);
    EXPECT_EQ(countDifferences(fast(morph, weights), expected, "one sparse target"), 0u);
    EXPECT_EQ(countDifferences(reference(densified(mesh), weights), expected, "dense form"), 0u);
}

TEST(CpuMorphTest, BytesMovedCountsOnlyStoredDeltasOfActiveTargets) {
    std::mt19937 rng(11);
    const uint32_t n = 3 * kTile + 10;
    const std::vector<TargetShape> shapes = {TargetShape::Dense, TargetShape::PositionOnly,
                                             TargetShape::Region};
    const MorphMesh mesh = randomMesh(n, shapes, {kTile, kTile + 100}, rng);  // inside tile 1
    CpuMorph morph(mesh, 1);
    const uint64_t vertexBytes = sizeof(glm::vec3);
    const uint64_t neutralAndOutput = 2 * uint64_t{n} * sizeof(Vertex);
    EXPECT_EQ(morph.bytesMoved({}), neutralAndOutput);
    EXPECT_EQ(morph.bytesMoved(std::vector<float>{0.0f, -0.0f, 0.0f}), neutralAndOutput);
    EXPECT_EQ(morph.bytesMoved(std::vector<float>{0.5f}), neutralAndOutput + 2 * n * vertexBytes);
    // A position-only target moves half the bytes of a dense one.
    EXPECT_EQ(morph.bytesMoved(std::vector<float>{0.0f, -0.5f}),
              neutralAndOutput + n * vertexBytes);
    // A regional target moves only the tile it touches.
    EXPECT_EQ(morph.bytesMoved(std::vector<float>{0.0f, 0.0f, 1.0f}),
              neutralAndOutput + 2 * kTile * vertexBytes);
    // Extra weights are ignored.
    EXPECT_EQ(morph.bytesMoved(std::vector<float>{0.5f, 0.5f, 0.0f, 9.0f}),
              neutralAndOutput + 3 * n * vertexBytes);
}

TEST(CpuMorphTest, BlendAllocatesNothingAndCreatesNoThread) {
    std::mt19937 rng(13);
    const std::vector<TargetShape> shapes = {TargetShape::Dense, TargetShape::PositionOnly,
                                             TargetShape::Region, TargetShape::PositionOnlyRegion};
    const MorphMesh mesh = randomMesh(10 * kTile + 17, shapes, {kTile / 2, 4 * kTile}, rng);
    CpuMorph morph(mesh, 3);
    const std::vector<float> weights = {0.5f, -0.25f, 1.0f, 0.125f};
    const std::vector<float> longer = {0.5f, -0.25f, 1.0f, 0.125f, 3.0f, 4.0f};
    std::vector<Vertex> out(mesh.neutral.size());
    morph.blend(weights, out.data());  // the first call is outside the window

    gAllocations = 0;
    gAllocationCounting = true;
    for (int frame = 0; frame < 20; ++frame) {
        morph.blend(frame % 2 == 0 ? std::span<const float>(weights) : longer, out.data());
        morph.blend({}, out.data());
    }
    gAllocationCounting = false;
    EXPECT_EQ(gAllocations.load(), 0u);
    // The counter does count: a vector allocates.
    gAllocationCounting = true;
    std::vector<int>* probe = new std::vector<int>(4);
    gAllocationCounting = false;
    delete probe;
    EXPECT_GE(gAllocations.load(), 1u);
}

TEST(CpuMorphTest, ThreadCountZeroMeansEveryCore) {
    std::mt19937 rng(1);
    const MorphMesh mesh = randomMesh(10, {}, {}, rng);
    const CpuMorph morph(mesh);
    EXPECT_EQ(morph.threadCount(), std::max(1u, std::thread::hardware_concurrency()));
}

TEST(CpuMorphTest, EmptyMeshBlendsNothing) {
    const MorphMesh mesh;
    CpuMorph morph(mesh, 2);
    morph.blend(std::vector<float>{1.0f}, nullptr);
    EXPECT_EQ(morph.bytesMoved(std::vector<float>{1.0f}), 0u);
}

}  // namespace
}  // namespace morph
