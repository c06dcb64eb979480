// Meshes for `vkmorph bench`, generated in memory: a grid surface of exactly N vertices with K
// position-only targets, each moving a localized band of vertices the way real shapes do (a
// blink moves the eyelids, not the whole face). Deterministic for a given spec, so two runs
// measure the same data. Vulkan-free.
#pragma once

#include <cstdint>

#include "core/mesh.h"

namespace morph {

struct BenchMeshSpec {
    uint32_t vertices = 0;  // N, at least kMinBenchVertices
    uint32_t targets = 0;   // K
    double density = 1.0;   // in (0, 1]: each target moves ceil(density * N) vertices
    uint64_t seed = 1;
};

// A grid needs two rows of two vertices to hold one quad (two triangles), so it draws.
inline constexpr uint32_t kMinBenchVertices = 4;

// The vertices each target moves: ceil(density * N), clamped to 1..N.
uint32_t benchBandVertices(uint32_t vertices, double density);

// Host bytes makeBenchMesh allocates (neutral, indices, deltas), for a memory check before it.
uint64_t benchMeshBytes(const BenchMeshSpec& spec);

// The grid lies in z = 0 over [-1, 1] x [-1, 1] (cols = ceil(sqrt(N)), rows as needed; the last
// row may be partial), normals +Z, two triangles per complete quad. Target k moves a contiguous
// band of benchBandVertices(N, density) vertices in index order, starting at a pseudo-random
// offset and wrapping past the end; inside the band the position deltas are smooth-ish random
// values (a sine across the band plus noise) that are never zero; outside it they are zero.
// Normal deltas are zero everywhere. The deltas are f32: quantize with quantizeDeltas.
MorphMesh makeBenchMesh(const BenchMeshSpec& spec);

}  // namespace morph
