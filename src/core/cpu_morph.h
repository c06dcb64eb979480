// The fast CPU morph: the same result as blendMorphTargets (core/morph.h), bit for bit, at close
// to the machine's memory bandwidth on every core.
//
// The reference walks each target's full delta array, so a frame with K active targets reads
// N * K deltas, zero or not, from K separate arrays. CpuMorph re-lays the mesh out once, in
// tiles of vertices, so that a blend is one sequential stream through memory that holds only
// the deltas that can change something:
//   * a tile stores, in target order, each target's position deltas and normal deltas for its
//     vertices, and leaves out a block whose deltas are all zero (a target that moves a region of
//     the mesh costs only the tiles it touches; a position-only target carries no normals);
//   * a target held sparse (MorphTarget::sparse) that moves few of a tile's vertices keeps its
//     entries there as a list, added one by one in the same place of the target order, so a
//     face rig's small shapes on a big mesh cost their entries, not blocks;
//   * a tile's running sums stay in L2, so each delta is read from memory once and each output
//     vertex written once.
// Within a vertex the terms are added in target order exactly as the reference does; the SIMD
// lanes run across vertices, never across one vertex's targets, so no sum is re-associated.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include <glm/vec3.hpp>

#include "core/mesh.h"

namespace morph {

// Prepared once per mesh (the layout conversion is O(N*K)); blend() is the per-frame work.
class CpuMorph {
public:
    // Vertices per tile (see cpu_morph.cpp for how it was chosen).
    static constexpr uint32_t kTileVertices = 4096;

    // threadCount 0: std::thread::hardware_concurrency(). Workers are created here and live as
    // long as the object: blend() creates no thread and allocates nothing. The mesh is copied
    // into the tiled layout, so it need not outlive this object.
    explicit CpuMorph(const MorphMesh& mesh, unsigned threadCount = 0);
    ~CpuMorph();  // joins the workers
    CpuMorph(const CpuMorph&) = delete;
    CpuMorph& operator=(const CpuMorph&) = delete;

    // Writes exactly (bit for bit) what blendMorphTargets(mesh, weights.data(),
    // min(weights.size(), K), out) writes to out[0 .. vertexCount). weights.size() may be below
    // or above K: missing weights are zero, extra ones are ignored. Weights must be finite (as
    // morphStaysFinite requires of every path): an infinite weight times a zero delta is NaN in
    // the reference, and this path skips zero deltas. Not reentrant: one blend at a time.
    void blend(std::span<const float> weights, Vertex* out);
    // The same, where `out` holds the blend of `previous` (the weights of the last blend into
    // it): tiles that no target with a nonzero weight in either moves hold what this blend
    // would write there already, and are left alone. A frame of small shapes on a big mesh then
    // costs the tiles they move, not N. The result is blend(weights, out)'s, bit for bit.
    void blendOver(std::span<const float> weights, std::span<const float> previous, Vertex* out);

    // The bytes this blend must move for these weights: neutral read + the stored deltas of the
    // active (nonzero-weight) targets + output written. For benchmarks (effective bandwidth).
    uint64_t bytesMoved(std::span<const float> weights) const;

    unsigned threadCount() const { return mThreadCount; }
    uint32_t vertexCount() const { return mVertexCount; }
    uint32_t targetCount() const { return mTargetCount; }

private:
    // One target's blocks in one tile; the blocks themselves follow the tile's neutral blocks in
    // the stream, in target order, position block before normal block.
    // A sparse target that moves few of a tile's vertices keeps its entries there instead
    // (`listed`): entryCount SparseEntry from firstEntry, in increasing vertex order, and no
    // blocks in the stream.
    struct TileTarget {
        uint32_t target;
        bool hasPosition;
        bool hasNormal;
        bool listed;
        uint32_t firstEntry;
        uint32_t entryCount;
    };
    struct SparseEntry {
        uint32_t vertex;  // within the tile
        glm::vec3 position;
        glm::vec3 normal;
    };
    struct Tile {
        size_t streamOffset;  // in floats, where the tile's neutral blocks start
        uint32_t firstVertex;
        uint32_t vertexCount;  // kTileVertices except in the last tile
        uint32_t firstTarget;  // into mTileTargets
        uint32_t storedTargetCount;
        // Whether a neutral normal component is -0.0: only then can skipped zero normal deltas
        // change the output's bits (see blendTile).
        bool neutralNormalHasNegativeZero;
        bool neutralPositionHasNegativeZero;
    };
    struct FloatsDeleter {
        void operator()(float* p) const;
    };
    using AlignedFloats = std::unique_ptr<float[], FloatsDeleter>;

    void run(Vertex* out);
    // A sparse target's entries that a dense block of one tile holds.
    struct EntryRange {
        size_t first;
        size_t count;
    };
    // The construction's two passes: which blocks and entries each tile stores (returns the
    // stream's size in floats; per dense block of a sparse target, the entries it scatters),
    // then the stream itself, neutral blocks first in every tile.
    size_t planTiles(const MorphMesh& mesh, std::vector<EntryRange>* denseFromSparse);
    void fillStream(const MorphMesh& mesh, std::span<const EntryRange> denseFromSparse);
    void blendTiles(unsigned worker);
    void blendTile(const Tile& tile, float* scratch) const;
    // blendTile's rare case: where the neutral has a -0.0 and every positive-weight target covers
    // a vertex, its sum starts at the neutral itself, not at neutral + 0.0f.
    void restoreCoveredNeutrals(std::span<const TileTarget> entries, float* sums,
                                const float* neutral, uint32_t positiveBlocks,
                                uint32_t positiveLists, bool TileTarget::*has) const;
    void workerLoop(unsigned worker);

    uint32_t mVertexCount = 0;
    uint32_t mTargetCount = 0;
    unsigned mThreadCount = 1;

    AlignedFloats mStream;  // every tile's blocks, back to back
    std::vector<Tile> mTiles;
    std::vector<TileTarget> mTileTargets;
    std::vector<SparseEntry> mSparseEntries;
    std::vector<uint64_t> mStoredDeltaBytes;  // per target, over all tiles

    // Per-blend state, written by blend() before it wakes the workers.
    std::vector<float> mWeights;  // mTargetCount entries, zero-padded
    uint32_t mPositiveWeightCount = 0;
    Vertex* mOut = nullptr;
    std::vector<uint32_t> mTileList;  // the tiles this blend writes, into mTiles
    size_t mListedTiles = 0;
    std::atomic<size_t> mNextTile{0};  // into mTileList: the next run of tiles to take
    std::vector<float> mPrevious;      // blendOver's previous weights, zero-padded

    AlignedFloats mScratch;  // one tile's running sums per thread

    std::vector<std::thread> mWorkers;  // mThreadCount - 1; the calling thread is worker 0
    std::mutex mMutex;
    std::condition_variable mWake;
    std::condition_variable mDone;
    uint64_t mGeneration = 0;  // bumped per blend; a worker runs when it sees a new one
    unsigned mPendingWorkers = 0;
    bool mStopping = false;
};

}  // namespace morph
