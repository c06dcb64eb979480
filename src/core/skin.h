// Linear blend skinning after the morph, the CPU reference every path is compared with (glTF 2.0
// spec §3.7.3 "Skins" and its implementation note): a vertex is first morphed, then carried by
// the joints that influence it.
//     J_j = globalTransform(joint_j) · inverseBindMatrix_j      (one matrix per joint and frame)
//     S_v = Σ_i w_v,i · J_(j_v,i)                                (the vertex's skin matrix)
//     p'  = S_v · (p_morphed, 1)
//     n'  = normalize(S_v^-T · n_morphed)       t' = normalize(S_v · t_morphed), w kept
// J already holds the joints' world transforms, so the skinned mesh node's own transform and its
// parents' are not applied to the result (the spec: "only the joint transforms are applied").
// A normal is a covector, so it follows the inverse transpose of S_v's 3x3; a tangent is a
// direction in the surface and follows S_v itself (glTF-Sample-Viewer does the same); the two
// agree, after normalizing, whenever S_v is a rotation times a uniform scale.
//
// The arithmetic is written out in a fixed order (shaders/shared/skin.glsl repeats it with
// `precise`), so the GPU paths round the same terms the same way.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "core/mesh.h"

namespace morph {

// S_v: the weighted sum of the joint matrices of vertex `vertex`, influence by influence in
// order, terms of weight 0 skipped (a zero sum of matrices then is the zero matrix). Every joint
// index must be below jointMatrices.size() (the loader checks it against the skin).
glm::mat4 skinMatrix(const SkinInfluences& skin, uint32_t vertex,
                     std::span<const glm::mat4> jointMatrices);

// S · (p, 1) as ((S[0] p.x + S[1] p.y) + S[2] p.z) + S[3], component by component.
glm::vec3 skinPosition(const glm::mat4& skin, const glm::vec3& p);

// normalize(S^-T n) as normalize(sign(det) · cof(S) n), with cof(S)'s columns the cross
// products of S's columns (S^-T = cof(S) / det): defined for every S, also a singular one. A
// result shorter than kMinNormalLengthSquared (S of rank below 2) keeps `n`.
glm::vec3 skinNormal(const glm::mat4& skin, const glm::vec3& n);

// normalize(S t) for a tangent's xyz; a cancelled one keeps `t`.
glm::vec3 skinTangent(const glm::mat4& skin, const glm::vec3& t);

// Skins morphed vertices in place: positions and normals of vertices[0 .. skin's vertex count).
// Pure and allocation-free.
void skinVertices(const SkinInfluences& skin, std::span<const glm::mat4> jointMatrices,
                  std::span<Vertex> vertices);
// The same from `morphed` into `out` (of the same size; they may be the same array), so that a
// caller keeps the morph apart from the skinned result. Without a skin, copies.
void skinVertices(const SkinInfluences& skin, std::span<const glm::mat4> jointMatrices,
                  std::span<const Vertex> morphed, std::span<Vertex> out);

// Skins the morphed TANGENT among the extra attributes (laid out at extraAttributeOffsets, as
// blendExtraAttributes writes them), xyz by skinTangent, w kept; the other attributes are not
// moved by a skin. Does nothing for a mesh without TANGENT.
void skinExtraAttributes(const MorphMesh& mesh, std::span<const glm::mat4> jointMatrices,
                         std::span<float> extras);

// A matrix that bounds every skin matrix of a vertex whose weights are non-negative and sum to 1:
// entry (c, r) is max_j |J_j[c][r]|, so |S_v · x|_r <= Σ_c bound[c][r] |x_c| + bound[3][r]. The
// finiteness checks (core/morph.h) take it in place of an object's world matrix.
glm::dmat4 skinBoundMatrix(std::span<const glm::mat4> jointMatrices);

}  // namespace morph
