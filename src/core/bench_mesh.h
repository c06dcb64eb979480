// Meshes for `vkmorph bench`, generated in memory: a grid surface of exactly N vertices with K
// position-only targets, each moving a localized band of vertices the way real shapes do (a
// blink moves the eyelids, not the whole face). Deterministic for a given spec, so two runs
// measure the same data. Vulkan-free.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>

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

// Skins a bench mesh by `joints` joints (at least 1), 4 influences per vertex, as `bench --joints`
// measures: joint j stands at x_j = -1 + 2 (j + 0.5) / J along the grid's x axis, and a vertex at
// s = (x + 1) J / 2 - 0.5 takes the four joints around it, floor(s) - 1 .. floor(s) + 2 (clamped
// to the ends), weighted by the uniform cubic B-spline basis of s - floor(s): non-negative,
// summing to 1, smooth across the grid. Deterministic.
void skinBenchMesh(MorphMesh& mesh, uint32_t joints);

// The joint matrices of frame `frame`: joint j turns about +Z around (x_j, 0, 0) by
// 0.2 sin(0.7 frame + 1.3 j) radians, so every frame moves every joint a little differently.
std::vector<glm::mat4> benchJointMatrices(uint32_t joints, uint32_t frame);

}  // namespace morph
