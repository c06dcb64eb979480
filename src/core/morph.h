// The CPU reference morph. This is the definition every GPU path is tested against:
//     p_out = p1 + sum_k w_k * d_k          (positions)
//     n_out = normalize(n1 + sum_k w_k * dn_k)   (normals)
// summed in target order, as the shaders do, so the paths agree to float rounding.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "core/mesh.h"

namespace morph {

// Largest mesh vertexCount * targetCount the loaders accept; checked before any allocation.
inline constexpr uint64_t kMaxMorphVertexTargets = uint64_t{1} << 26;

// Builds difference vectors d_i = p_target,i - p_neutral,i. Every target must have the neutral's
// vertex count and the same faces; `names` label the meshes in error messages (names[0] is the
// neutral, names[k+1] target k) and name the targets. On failure returns nullopt and sets *error.
std::optional<MorphMesh> buildMorphMesh(const Mesh& neutral, std::span<const Mesh> targets,
                                        std::span<const std::string> names, std::string* error);

// The blended normal's length below which the neutral normal is kept instead: two opposite
// normals blended half-way cancel, and normalizing zero would produce NaN. The shaders use the
// same threshold (shaders/shared/layout.h, MORPH_MIN_NORMAL_LENGTH_SQ).
inline constexpr float kMinNormalLengthSquared = 1e-12f;

// Writes the morphed vertices of `mesh` into out[0 .. vertexCount). weights[k] is the weight of
// target k; weightCount must not exceed targetCount (missing weights count as zero). Pure and
// allocation-free, so it doubles as the per-frame CPU path and as the reference in tests.
void blendMorphTargets(const MorphMesh& mesh, const float* weights, size_t weightCount,
                       Vertex* out);

// The morphed positions of the listed vertices only (in any order): out[j] is,
// bit for bit, the position blendMorphTargets writes for vertex vertices[j] (the same additions in
// the same order, a sparse target's unlisted vertices included). Normals are not computed. For
// the framing of an animation (core/morph_framing.h), which needs only some vertices' positions.
void blendPositions(const MorphMesh& mesh, const float* weights, size_t weightCount,
                    std::span<const uint32_t> vertices, glm::vec3* out);

// The lecture's textbook loop, kept as the baseline `vkmorph bench` measures the other paths
// against: vertex-major and scalar, for each vertex, for each target p += w * d, zero weights
// included (it does not know which targets are active). The additions per vertex happen in
// target order, as in blendMorphTargets, and the normal is renormalized the same way, so the
// result is identical; only the memory order (and so the speed) differs.
void blendSeed(const MorphMesh& mesh, const float* weights, size_t weightCount, Vertex* out);

// Whether the blend of `mesh` under `weights`, then `world` applied to the positions, stays
// finite in float32 for every vertex, whichever path computes it (CPU reference, shaders,
// export). Evaluated in double as a bound, per vertex and component c:
//     b_c = |p1_c| + sum_k |w_k| * |d_k,c|                      (positions, likewise normals)
//     t_r = sum_c |world[c][r]| * b_c + |world[3][r]|            (the transformed position)
// and each b and t must stay within kFiniteMorphBound, half of float32's largest value, which
// leaves room for the rounding of any order of float additions. Non-finite weights, and world
// entries beyond float32, fail too. Only positions are transformed: the renderer normalizes
// normals. On failure returns false and, when `problem` is not null, sets it to one line such
// as "vertex 7: the morphed position reaches 6.8e+38, beyond the float32 bound 1.7e+38".
inline constexpr double kFiniteMorphBound = 1.7014117e38;  // FLT_MAX / 2
bool morphStaysFinite(const MorphMesh& mesh, std::span<const float> weights,
                      const glm::dmat4& world, std::string* problem = nullptr);

// The largest magnitudes in a mesh, per component over all vertices: of the neutral positions and
// normals, and of each target's position and normal deltas. Computed once per mesh, they bound
// every vertex's blend at once, so a per-frame finiteness check costs O(K) instead of O(N·K).
struct MorphMagnitudes {
    glm::dvec3 neutralPosition{0.0};
    glm::dvec3 neutralNormal{0.0};
    std::vector<glm::dvec3> deltaPosition;  // per target
    std::vector<glm::dvec3> deltaNormal;
};
MorphMagnitudes morphMagnitudes(const MorphMesh& mesh);

// The bound of morphStaysFinite with the mesh's largest magnitudes in place of each vertex's:
// true guarantees morphStaysFinite would pass (the bound holds every vertex); false says only
// that the exact per-vertex check must decide.
bool morphBoundStaysFinite(const MorphMagnitudes& magnitudes, std::span<const float> weights,
                           const glm::dmat4& world);

// The reference for an extra attribute: neutral + sum_k w_k delta_k in target order (zero
// weights and targets without deltas skipped, as blendMorphTargets skips them), then COLOR_n
// clamped to [0, 1] and TANGENT's xyz renormalized (a cancelled one keeps the neutral direction,
// with kMinNormalLengthSquared) with its w kept. Writes vertexCount * components floats;
// weights past the target count are ignored.
void blendExtraAttribute(const ExtraAttribute& attribute, const float* weights, size_t weightCount,
                         float* out);

// Every extra attribute of `mesh`, each at its extraAttributeOffsets offset in `out`: the array
// every morph path produces for them.
void blendExtraAttributes(const MorphMesh& mesh, const float* weights, size_t weightCount,
                          float* out);

// One vertex of the blend: the same arithmetic, exposed for tests of single vertices.
Vertex blendVertex(const MorphMesh& mesh, uint32_t vertexIndex, const float* weights,
                   size_t weightCount);

}  // namespace morph
