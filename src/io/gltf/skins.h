// Skins (glTF 2.0 spec §3.7.3 "Skins"): a primitive's JOINTS_n / WEIGHTS_n (skins.cpp, read with
// the primitive's other attributes), then every skin's joints, inverse bind matrices and
// skeleton, and which node draws which mesh with which skin (after the nodes). core/skin.h
// applies them after the morph.
#pragma once

#include <cstdint>
#include <string>

#include "core/mesh.h"
#include "io/gltf/context.h"

namespace morph::io::gltf {

// The primitive's JOINTS_0 / WEIGHTS_0, JOINTS_1 / WEIGHTS_1, ... into *out (left empty for a
// primitive without them): joints VEC4 UNSIGNED_BYTE or UNSIGNED_SHORT, weights VEC4 FLOAT or
// normalized UNSIGNED_BYTE / UNSIGNED_SHORT, each set paired, at most kMaxSkinInfluences
// influences per vertex. Weights must be non-negative; a vertex whose weights do not sum to 1 is
// renormalized (a recoverable error).
bool decodeSkinInfluences(Context& ctx, const tinygltf::Primitive& primitive,
                          const std::string& where, uint64_t vertexCount, SkinInfluences* out);

// Fills ctx.asset.skins and every node's skin after the nodes and meshes: joints that are nodes,
// inverse bind matrices MAT4 FLOAT of at least one per joint, a joint count within
// GltfLimits::maxSkinJoints, each skinned node's mesh skinned and its joint indices within its
// skin.
bool convertSkins(Context& ctx);

}  // namespace morph::io::gltf
