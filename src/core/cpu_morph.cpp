#include "core/cpu_morph.h"

#include "core/morph.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <new>

#include <glm/geometric.hpp>

// Bit-exactness needs the compiler to round each product before it is added, as the reference
// does: CMakeLists.txt builds this file and morph.cpp with -ffp-contract=off, because GCC's
// default (-ffp-contract=fast) fuses a * b + c into one FMA wherever the target has one (any
// -march with FMA), and a fused term rounds once instead of twice. -ffast-math would also
// re-associate the sums, so refuse it outright.
#if defined(__FAST_MATH__)
#error "cpu_morph.cpp must not be built with -ffast-math: it must round exactly as the reference"
#endif

namespace morph {

namespace {

// Layout. Every tile holds, one block after the other:
//     [neutral positions][neutral normals][renormalized neutral normals]
//     then for each target that moves the tile, in target order:
//     [position deltas] (if any is nonzero) [normal deltas] (if any is nonzero)
// and every block is structure-of-arrays: x[kTileVertices], y[...], z[...]. SoA keeps the
// renormalization vectorizable across vertices (one lane per vertex), and for the sums it makes
// no difference: sum[j] += w * delta[j] is one flat loop over a block whatever its order.
//
// Tile size: a tile's running sums (positions and normals, 2 blocks = 96 KiB at 4096 vertices)
// stay in the 1 MiB L2 while the tile's deltas stream past them, so each delta byte crosses the
// memory bus once and each output vertex is written once. Each pass over the sums reads up to
// four delta blocks side by side (addFourTerms), so the tile length is also the length of each
// sequential run the hardware prefetcher sees. Measured on the 2-core Zen 5 VM this was written
// on (N = 1e6, K = 8 position-only, against a copy of as many bytes in the same run): 1024
// vertices reached about 0.6 of the copy's speed, 2048 about 0.7, 4096 about 0.85, and 8192 or
// 16384 no better; larger tiles would also make sparse targets coarser.
constexpr size_t kTileVertices = CpuMorph::kTileVertices;
constexpr size_t kBlockFloats = 3 * kTileVertices;
constexpr size_t kNeutralBlocks = 3;

// 4 KiB aliasing: a load whose address matches a pending store's address in the low 12 bits
// waits for that store as if they overlapped. The sums are loaded and stored while a delta block
// is loaded in lockstep, so the stream keeps every block on a 4 KiB grid and the per-thread sums
// sit half a page (2 KiB) off that grid: a delta load and a pending sum store are then never
// within 2 KiB of each other modulo 4 KiB.
constexpr size_t kPageBytes = 4096;
constexpr size_t kPageFloats = kPageBytes / sizeof(float);
constexpr size_t kScratchSkewFloats = kPageFloats / 2;
static_assert(kBlockFloats * sizeof(float) % kPageBytes == 0,
              "blocks must tile the 4 KiB grid: kTileVertices must be a multiple of 1024");
constexpr size_t kScratchFloatsPerThread = 2 * kBlockFloats;  // position sums, normal sums

float* allocateFloats(size_t count) {
    void* memory =
        ::operator new (std::max<size_t>(count, 1) * sizeof(float), std::align_val_t{kPageBytes});
    float* floats = static_cast<float*>(memory);
    std::fill(floats, floats + count, 0.0f);
    return floats;
}

// A delta block may be left out when adding it is the same as adding nothing. Only +0.0 is
// tested for (by bits, not ==): a -0.0 delta times a negative weight is +0.0, which turns a -0.0
// sum into +0.0, so a block holding a -0.0 is stored like any nonzero block. (-0.0 deltas are
// rare: target - neutral gives -0.0 only for -0.0 - +0.0.) Skipped +0.0 deltas are accounted for
// in blendTile.
bool isPositiveZero(float value) {
    return std::bit_cast<uint32_t>(value) == 0;
}

bool isPositiveZero(const glm::vec3& value) {
    return isPositiveZero(value.x) && isPositiveZero(value.y) && isPositiveZero(value.z);
}

bool isNegativeZero(float value) {
    return std::bit_cast<uint32_t>(value) == 0x80000000u;
}

// The reference's renormalization, for the precomputed neutral normals.
glm::vec3 renormalized(const glm::vec3& blended, const glm::vec3& neutral) {
    const float lengthSquared = glm::dot(blended, blended);
    return lengthSquared > kMinNormalLengthSquared ? blended / std::sqrt(lengthSquared) : neutral;
}

// Copies one attribute of a tile's vertices into an SoA block.
template <typename Attribute>
void scatterBlock(float* block, size_t vertexCount, Attribute attribute) {
    for (size_t i = 0; i < vertexCount; ++i) {
        const glm::vec3 value = attribute(i);
        block[i] = value.x;
        block[kTileVertices + i] = value.y;
        block[2 * kTileVertices + i] = value.z;
    }
}

template <typename Attribute>
bool blockIsPositiveZero(size_t vertexCount, Attribute attribute) {
    for (size_t i = 0; i < vertexCount; ++i) {
        if (!isPositiveZero(attribute(i))) {
            return false;
        }
    }
    return true;
}

// The per-tile kernels. Fixed trip counts and __restrict let GCC vectorize them at -O2 (its
// "very cheap" cost model vectorizes only loops that need no remainder and no alias check).

// sums = neutral, or neutral + 0.0f, which is the same except that -0.0 becomes +0.0.
void startSums(float* __restrict sums, const float* __restrict neutral, bool addPositiveZero) {
    if (addPositiveZero) {
        for (size_t j = 0; j < kBlockFloats; ++j) {
            sums[j] = neutral[j] + 0.0f;
        }
    } else {
        std::memcpy(sums, neutral, kBlockFloats * sizeof(float));
    }
}

// One target's term, w * d rounded, then added: the reference's two roundings.
void addTerm(float* __restrict sums, float weight, const float* __restrict deltas) {
    for (size_t j = 0; j < kBlockFloats; ++j) {
        sums[j] += weight * deltas[j];
    }
}

// Four targets' terms in one pass, added in target order exactly as four addTerm calls would
// (the sum stays in a register between them). A pass costs a load and a store of the sums per
// vector besides the deltas' loads, so batching four terms cuts the L1 traffic per term from
// three accesses to one and a half: with 4-wide SSE2 a tile's sums are otherwise the bottleneck,
// not memory.
void addFourTerms(float* __restrict sums, const float* weights, const float* __restrict d0,
                  const float* __restrict d1, const float* __restrict d2,
                  const float* __restrict d3) {
    const float w0 = weights[0];
    const float w1 = weights[1];
    const float w2 = weights[2];
    const float w3 = weights[3];
    for (size_t j = 0; j < kBlockFloats; ++j) {
        float sum = sums[j];
        sum += w0 * d0[j];
        sum += w1 * d1[j];
        sum += w2 * d2[j];
        sum += w3 * d3[j];
        sums[j] = sum;
    }
}

// The terms of one attribute in one tile, queued in target order and applied four at a time.
class TermBatch {
public:
    explicit TermBatch(float* sums) : mSums(sums) {}

    void add(float weight, const float* deltas) {
        mWeights[mCount] = weight;
        mDeltas[mCount] = deltas;
        if (++mCount == kBatch) {
            addFourTerms(mSums, mWeights, mDeltas[0], mDeltas[1], mDeltas[2], mDeltas[3]);
            mCount = 0;
        }
    }
    // Applies the up to three terms still queued.
    void finish() {
        for (size_t c = 0; c < mCount; ++c) {
            addTerm(mSums, mWeights[c], mDeltas[c]);
        }
        mCount = 0;
    }

private:
    static constexpr size_t kBatch = 4;
    float* mSums;
    float mWeights[kBatch] = {};
    const float* mDeltas[kBatch] = {};
    size_t mCount = 0;
};

// keep ? a : b without a branch. Written as a bit mask because GCC sinks the computation of an
// operand used on one side of `?:` into that side, which turns the loop into control flow that it
// then refuses to vectorize.
float select(bool keep, float a, float b) {
    const uint32_t mask = 0u - static_cast<uint32_t>(keep);
    return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & mask) |
                                (std::bit_cast<uint32_t>(b) & ~mask));
}

// renormalized() across a block, one vertex per lane. The quotients are computed in every lane
// and then selected; where the neutral is kept they may be inf or NaN, and are never used.
void renormalizeSums(float* __restrict sums, const float* __restrict neutral) {
    float* __restrict x = sums;
    float* __restrict y = sums + kTileVertices;
    float* __restrict z = sums + 2 * kTileVertices;
    const float* __restrict nx = neutral;
    const float* __restrict ny = neutral + kTileVertices;
    const float* __restrict nz = neutral + 2 * kTileVertices;
    for (size_t i = 0; i < kTileVertices; ++i) {
        // glm::dot's order: (x*x + y*y) + z*z.
        const float lengthSquared = x[i] * x[i] + y[i] * y[i] + z[i] * z[i];
        const float length = std::sqrt(lengthSquared);
        const bool keepSum = lengthSquared > kMinNormalLengthSquared;
        x[i] = select(keepSum, x[i] / length, nx[i]);
        y[i] = select(keepSum, y[i] / length, ny[i]);
        z[i] = select(keepSum, z[i] / length, nz[i]);
    }
}

}  // namespace

void CpuMorph::FloatsDeleter::operator()(float* p) const {
    ::operator delete (p, std::align_val_t{kPageBytes});
}

CpuMorph::CpuMorph(const MorphMesh& mesh, unsigned threadCount)
    : mVertexCount(mesh.vertexCount()), mTargetCount(mesh.targetCount()) {
    mThreadCount =
        threadCount != 0 ? threadCount : std::max(1u, std::thread::hardware_concurrency());
    std::vector<EntryRange> denseFromSparse;
    const size_t streamFloats = planTiles(mesh, &denseFromSparse);
    // The padding vertices of the last tile stay zero: they are summed like the others (so the
    // kernels keep fixed trip counts) and never written out. So do the unlisted vertices of a
    // sparse target's blocks.
    mStream.reset(allocateFloats(streamFloats));
    fillStream(mesh, denseFromSparse);

    mWeights.assign(mTargetCount, 0.0f);
    mPrevious.assign(mTargetCount, 0.0f);
    mTileList.resize(mTiles.size());
    mScratch.reset(allocateFloats(mThreadCount * kScratchFloatsPerThread + kPageFloats));
    mWorkers.reserve(mThreadCount - 1);
    for (unsigned worker = 1; worker < mThreadCount; ++worker) {
        mWorkers.emplace_back([this, worker] { workerLoop(worker); });
    }
}

size_t CpuMorph::planTiles(const MorphMesh& mesh, std::vector<EntryRange>* denseFromSparse) {
    const uint32_t tileCount =
        static_cast<uint32_t>((size_t{mVertexCount} + kTileVertices - 1) / kTileVertices);
    mTiles.resize(tileCount);
    mStoredDeltaBytes.assign(mTargetCount, 0);
    // Per sparse target, its first entry at or after the current tile (the tiles go up in
    // vertex order, as the entries do).
    std::vector<size_t> nextEntry(mTargetCount, 0);
    size_t streamFloats = 0;
    for (uint32_t t = 0; t < tileCount; ++t) {
        Tile& tile = mTiles[t];
        tile.streamOffset = streamFloats;
        tile.firstVertex = static_cast<uint32_t>(t * kTileVertices);
        tile.vertexCount =
            std::min(static_cast<uint32_t>(kTileVertices), mVertexCount - tile.firstVertex);
        tile.firstTarget = static_cast<uint32_t>(mTileTargets.size());
        tile.neutralNormalHasNegativeZero = false;
        tile.neutralPositionHasNegativeZero = false;
        for (uint32_t i = 0; i < tile.vertexCount; ++i) {
            const Vertex& v = mesh.neutral[tile.firstVertex + i];
            tile.neutralNormalHasNegativeZero =
                tile.neutralNormalHasNegativeZero || isNegativeZero(v.normal.x) ||
                isNegativeZero(v.normal.y) || isNegativeZero(v.normal.z);
            tile.neutralPositionHasNegativeZero =
                tile.neutralPositionHasNegativeZero || isNegativeZero(v.position.x) ||
                isNegativeZero(v.position.y) || isNegativeZero(v.position.z);
        }
        const uint32_t tileEnd = tile.firstVertex + tile.vertexCount;
        size_t blocks = kNeutralBlocks;
        for (uint32_t k = 0; k < mTargetCount; ++k) {
            const MorphTarget& target = mesh.targets[k];
            if (!target.sparse) {
                const VertexDelta* deltas = target.deltas.data() + tile.firstVertex;
                const bool hasPosition = !blockIsPositiveZero(
                    tile.vertexCount, [&](size_t i) { return deltas[i].position; });
                const bool hasNormal = !blockIsPositiveZero(
                    tile.vertexCount, [&](size_t i) { return deltas[i].normal; });
                if (hasPosition || hasNormal) {
                    mTileTargets.push_back({k, hasPosition, hasNormal, false, 0, 0});
                    const unsigned stored = unsigned{hasPosition} + unsigned{hasNormal};
                    blocks += stored;
                    mStoredDeltaBytes[k] += uint64_t{stored} * tile.vertexCount * sizeof(glm::vec3);
                }
                continue;
            }
            const size_t first = nextEntry[k];
            size_t end = first;
            bool hasPosition = false;
            bool hasNormal = false;
            while (end < target.sparseIndices.size() && target.sparseIndices[end] < tileEnd) {
                const VertexDelta& d = target.deltas[end];
                hasPosition = hasPosition || !isPositiveZero(d.position);
                hasNormal = hasNormal || !isPositiveZero(d.normal);
                ++end;
            }
            nextEntry[k] = end;
            if (!hasPosition && !hasNormal) {
                continue;
            }
            const size_t count = end - first;
            // Entries cost a scattered add each; a block a streamed add per vertex. Past an
            // eighth of the tile the block is the cheaper of the two.
            if (count * 8 >= tile.vertexCount) {
                mTileTargets.push_back({k, hasPosition, hasNormal, false, 0, 0});
                denseFromSparse->push_back({first, count});
                const unsigned stored = unsigned{hasPosition} + unsigned{hasNormal};
                blocks += stored;
                mStoredDeltaBytes[k] += uint64_t{stored} * tile.vertexCount * sizeof(glm::vec3);
                continue;
            }
            mTileTargets.push_back({k, hasPosition, hasNormal, true,
                                    static_cast<uint32_t>(mSparseEntries.size()),
                                    static_cast<uint32_t>(count)});
            for (size_t e = first; e < end; ++e) {
                mSparseEntries.push_back({target.sparseIndices[e] - tile.firstVertex,
                                          target.deltas[e].position, target.deltas[e].normal});
            }
            mStoredDeltaBytes[k] += uint64_t{count} * sizeof(SparseEntry);
        }
        tile.storedTargetCount = static_cast<uint32_t>(mTileTargets.size()) - tile.firstTarget;
        streamFloats += blocks * kBlockFloats;
    }
    return streamFloats;
}

void CpuMorph::fillStream(const MorphMesh& mesh, std::span<const EntryRange> denseFromSparse) {
    size_t nextDenseFromSparse = 0;
    for (const Tile& tile : mTiles) {
        const Vertex* neutral = mesh.neutral.data() + tile.firstVertex;
        float* block = mStream.get() + tile.streamOffset;
        scatterBlock(block, tile.vertexCount, [&](size_t i) { return neutral[i].position; });
        block += kBlockFloats;
        scatterBlock(block, tile.vertexCount, [&](size_t i) { return neutral[i].normal; });
        block += kBlockFloats;
        scatterBlock(block, tile.vertexCount,
                     [&](size_t i) { return renormalized(neutral[i].normal, neutral[i].normal); });
        block += kBlockFloats;
        for (uint32_t e = 0; e < tile.storedTargetCount; ++e) {
            const TileTarget& entry = mTileTargets[tile.firstTarget + e];
            if (entry.listed) {
                continue;
            }
            const MorphTarget& target = mesh.targets[entry.target];
            const VertexDelta* deltas = target.deltas.data() + tile.firstVertex;
            EntryRange range{0, 0};
            if (target.sparse) {
                range = denseFromSparse[nextDenseFromSparse++];
            }
            // Writes one attribute's block: every vertex of a dense target, the listed ones of
            // a sparse target (the block is zero already).
            auto fill = [&](glm::vec3 VertexDelta::*attribute) {
                if (!target.sparse) {
                    scatterBlock(block, tile.vertexCount,
                                 [&](size_t i) { return deltas[i].*attribute; });
                    return;
                }
                for (size_t s = range.first; s < range.first + range.count; ++s) {
                    const size_t i = target.sparseIndices[s] - tile.firstVertex;
                    const glm::vec3 value = target.deltas[s].*attribute;
                    block[i] = value.x;
                    block[kTileVertices + i] = value.y;
                    block[2 * kTileVertices + i] = value.z;
                }
            };
            if (entry.hasPosition) {
                fill(&VertexDelta::position);
                block += kBlockFloats;
            }
            if (entry.hasNormal) {
                fill(&VertexDelta::normal);
                block += kBlockFloats;
            }
        }
    }
}

CpuMorph::~CpuMorph() {
    {
        std::lock_guard lock(mMutex);
        mStopping = true;
    }
    mWake.notify_all();
    for (std::thread& worker : mWorkers) {
        worker.join();
    }
}

namespace {

// `weights` zero-padded (or cut) to out.size(); returns how many are positive.
uint32_t copyWeights(std::span<const float> weights, std::vector<float>& out) {
    const size_t given = std::min(weights.size(), out.size());
    std::copy(weights.begin(), weights.begin() + static_cast<std::ptrdiff_t>(given), out.begin());
    std::fill(out.begin() + static_cast<std::ptrdiff_t>(given), out.end(), 0.0f);
    return static_cast<uint32_t>(
        std::count_if(out.begin(), out.end(), [](float w) { return w > 0.0f; }));
}

}  // namespace

void CpuMorph::blend(std::span<const float> weights, Vertex* out) {
    mPositiveWeightCount = copyWeights(weights, mWeights);
    for (size_t t = 0; t < mTiles.size(); ++t) {
        mTileList[t] = static_cast<uint32_t>(t);
    }
    mListedTiles = mTiles.size();
    run(out);
}

void CpuMorph::blendOver(std::span<const float> weights, std::span<const float> previous,
                         Vertex* out) {
    mPositiveWeightCount = copyWeights(weights, mWeights);
    const bool previousPositive = copyWeights(previous, mPrevious) > 0;
    // A tile that no active target (now or before) moves holds neutral-derived values that
    // depend on the weights only through whether some weight is positive, and only where its
    // neutral has a -0.0 component (blendTile's + 0.0f): unless that changed, it is unchanged.
    mListedTiles = 0;
    for (size_t t = 0; t < mTiles.size(); ++t) {
        const Tile& tile = mTiles[t];
        bool moved = (tile.neutralPositionHasNegativeZero || tile.neutralNormalHasNegativeZero) &&
                     previousPositive != (mPositiveWeightCount > 0);
        for (uint32_t e = 0; e < tile.storedTargetCount && !moved; ++e) {
            const uint32_t k = mTileTargets[tile.firstTarget + e].target;
            moved = mWeights[k] != 0.0f || mPrevious[k] != 0.0f;
        }
        if (moved) {
            mTileList[mListedTiles++] = static_cast<uint32_t>(t);
        }
    }
    run(out);
}

void CpuMorph::run(Vertex* out) {
    mNextTile.store(0, std::memory_order_relaxed);
    {
        // The mutex also publishes mWeights and mOut to the workers.
        std::lock_guard lock(mMutex);
        mOut = out;
        ++mGeneration;
        mPendingWorkers = static_cast<unsigned>(mWorkers.size());
    }
    mWake.notify_all();
    blendTiles(0);
    std::unique_lock lock(mMutex);
    mDone.wait(lock, [this] { return mPendingWorkers == 0; });
}

void CpuMorph::workerLoop(unsigned worker) {
    uint64_t seenGeneration = 0;
    for (;;) {
        {
            std::unique_lock lock(mMutex);
            mWake.wait(lock, [&] { return mStopping || mGeneration != seenGeneration; });
            if (mStopping) {
                return;
            }
            seenGeneration = mGeneration;
        }
        blendTiles(worker);
        std::lock_guard lock(mMutex);
        if (--mPendingWorkers == 0) {
            mDone.notify_one();
        }
    }
}

// Each thread takes the next run of kTilesPerTake listed tiles (in increasing order) until none
// is left: within a run it streams the layout front to back, which keeps the hardware
// prefetcher on one stream per core, and a thread that the host deschedules (the 2-vCPU VM
// this was measured on often loses its second core for milliseconds) leaves its share to the
// other instead of holding up the frame. Static halves made a blend of a few tiles vary by 2x.
void CpuMorph::blendTiles(unsigned worker) {
    constexpr size_t kTilesPerTake = 4;
    float* scratch = mScratch.get() + kScratchSkewFloats + worker * kScratchFloatsPerThread;
    for (;;) {
        const size_t begin = mNextTile.fetch_add(kTilesPerTake, std::memory_order_relaxed);
        if (begin >= mListedTiles) {
            return;
        }
        const size_t end = std::min(begin + kTilesPerTake, mListedTiles);
        for (size_t t = begin; t < end; ++t) {
            blendTile(mTiles[mTileList[t]], scratch);
        }
    }
}

// A vertex that every positive-weight target covers (all of them blocks, or lists that hold
// it) skips no +0.0 term: its sum starts at the neutral itself. That can only differ from
// neutral + 0.0f where the neutral has a -0.0, and the lists' vertices are the only
// candidates, so only those are looked at.
void CpuMorph::restoreCoveredNeutrals(std::span<const TileTarget> entries, float* sums,
                                      const float* neutral, uint32_t positiveBlocks,
                                      uint32_t positiveLists, bool TileTarget::*has) const {
    if (positiveLists == 0 || mPositiveWeightCount != positiveBlocks + positiveLists) {
        return;
    }
    auto positiveList = [&](const TileTarget& entry) {
        return entry.listed && entry.*has && mWeights[entry.target] > 0.0f;
    };
    auto holds = [&](const TileTarget& list, uint32_t vertex) {
        const SparseEntry* begin = mSparseEntries.data() + list.firstEntry;
        const SparseEntry* end = begin + list.entryCount;
        const SparseEntry* it = std::lower_bound(
            begin, end, vertex, [](const SparseEntry& e, uint32_t v) { return e.vertex < v; });
        return it != end && it->vertex == vertex;
    };
    const TileTarget* first = nullptr;
    for (const TileTarget& entry : entries) {
        if (positiveList(entry)) {
            first = &entry;
            break;
        }
    }
    for (uint32_t s = 0; s < first->entryCount; ++s) {
        const uint32_t i = mSparseEntries[first->firstEntry + s].vertex;
        bool covered = true;
        for (const TileTarget& entry : entries) {
            covered = covered && (&entry == first || !positiveList(entry) || holds(entry, i));
        }
        if (covered) {
            for (size_t c = 0; c < 3; ++c) {
                sums[c * kTileVertices + i] = neutral[c * kTileVertices + i];
            }
        }
    }
}

void CpuMorph::blendTile(const Tile& tile, float* scratch) const {
    const std::span<const TileTarget> entries(mTileTargets.data() + tile.firstTarget,
                                              tile.storedTargetCount);

    // Skipped deltas are all +0.0, and adding w * (+0.0) to a sum s changes s only when s is
    // -0.0 and w > 0 (the term is then +0.0 and -0.0 + +0.0 = +0.0). Whatever the position of such
    // a term among the others, the final bits are those of adding one +0.0 first: a zero term
    // changes nothing once the sum is nonzero, and a zero sum's sign matters only until a nonzero
    // term arrives. So a vertex starts its sum at neutral + 0.0f when some target with w > 0
    // skips it, and the result is bit-exact, -0.0 included (the tests compare bits). A block
    // covers the whole tile; a listed target covers only its entries' vertices, so it counts as
    // skipping the tile here, and restoreCoveredNeutrals undoes the + 0.0f where it does not.
    uint32_t positivePositionBlocks = 0;
    uint32_t positiveNormalBlocks = 0;
    uint32_t positivePositionLists = 0;
    uint32_t positiveNormalLists = 0;
    bool normalsMove = false;
    for (const TileTarget& entry : entries) {
        const float w = mWeights[entry.target];
        if (w == 0.0f) {
            continue;
        }
        if (w > 0.0f) {
            (entry.listed ? positivePositionLists : positivePositionBlocks) +=
                entry.hasPosition ? 1 : 0;
            (entry.listed ? positiveNormalLists : positiveNormalBlocks) += entry.hasNormal ? 1 : 0;
        }
        normalsMove = normalsMove || entry.hasNormal;
    }
    const bool positionsSkipPositiveZero = mPositiveWeightCount > positivePositionBlocks;
    const bool normalsSkipPositiveZero = mPositiveWeightCount > positiveNormalBlocks;
    // With no active target moving this tile's normals, the reference's normal is
    // renormalized(n1 + zeros), which is the precomputed renormalized(n1) unless a skipped +0.0
    // turns a -0.0 component of n1 into +0.0; only then are the normals summed after all.
    const bool sumNormals =
        normalsMove || (normalsSkipPositiveZero && tile.neutralNormalHasNegativeZero);

    const float* block = mStream.get() + tile.streamOffset;
    const float* neutralPosition = block;
    const float* neutralNormal = block + kBlockFloats;
    const float* restNormal = block + 2 * kBlockFloats;
    block += kNeutralBlocks * kBlockFloats;
    float* positionSum = scratch;
    float* normalSum = scratch + kBlockFloats;

    startSums(positionSum, neutralPosition, positionsSkipPositiveZero);
    if (positionsSkipPositiveZero && tile.neutralPositionHasNegativeZero) {
        restoreCoveredNeutrals(entries, positionSum, neutralPosition, positivePositionBlocks,
                               positivePositionLists, &TileTarget::hasPosition);
    }
    if (sumNormals) {
        startSums(normalSum, neutralNormal, normalsSkipPositiveZero);
        if (normalsSkipPositiveZero && tile.neutralNormalHasNegativeZero) {
            restoreCoveredNeutrals(entries, normalSum, neutralNormal, positiveNormalBlocks,
                                   positiveNormalLists, &TileTarget::hasNormal);
        }
    }
    // A listed target's entries, added after every earlier term of their vertices (the queued
    // block terms are applied first), so each vertex's sum keeps target order.
    auto addEntries = [&](TermBatch& batch, float* sums, float w, const TileTarget& list,
                          glm::vec3 SparseEntry::*attribute) {
        batch.finish();
        const SparseEntry* listed = mSparseEntries.data() + list.firstEntry;
        for (uint32_t s = 0; s < list.entryCount; ++s) {
            const glm::vec3& d = listed[s].*attribute;
            const size_t i = listed[s].vertex;
            sums[i] += w * d.x;
            sums[kTileVertices + i] += w * d.y;
            sums[2 * kTileVertices + i] += w * d.z;
        }
    };
    TermBatch positionTerms(positionSum);
    TermBatch normalTerms(normalSum);
    for (const TileTarget& entry : entries) {
        const float w = mWeights[entry.target];
        if (entry.listed) {
            if (w != 0.0f && entry.hasPosition) {
                addEntries(positionTerms, positionSum, w, entry, &SparseEntry::position);
            }
            if (w != 0.0f && entry.hasNormal) {
                addEntries(normalTerms, normalSum, w, entry, &SparseEntry::normal);
            }
            continue;
        }
        if (entry.hasPosition) {
            if (w != 0.0f) {
                positionTerms.add(w, block);
            }
            block += kBlockFloats;
        }
        if (entry.hasNormal) {
            if (w != 0.0f) {
                normalTerms.add(w, block);
            }
            block += kBlockFloats;
        }
    }
    positionTerms.finish();
    normalTerms.finish();
    if (sumNormals) {
        renormalizeSums(normalSum, neutralNormal);
    }

    const float* normal = sumNormals ? normalSum : restNormal;
    Vertex* out = mOut + tile.firstVertex;
    for (size_t i = 0; i < tile.vertexCount; ++i) {
        out[i].position = {positionSum[i], positionSum[kTileVertices + i],
                           positionSum[2 * kTileVertices + i]};
        out[i].normal = {normal[i], normal[kTileVertices + i], normal[2 * kTileVertices + i]};
    }
}

uint64_t CpuMorph::bytesMoved(std::span<const float> weights) const {
    uint64_t bytes = uint64_t{mVertexCount} * sizeof(Vertex) * 2;  // neutral in, output out
    const size_t given = std::min<size_t>(weights.size(), mTargetCount);
    for (size_t k = 0; k < given; ++k) {
        if (weights[k] != 0.0f) {
            bytes += mStoredDeltaBytes[k];
        }
    }
    return bytes;
}

}  // namespace morph
