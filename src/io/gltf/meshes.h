// Meshes and their morph targets (glTF 2.0 spec §3.7.2 "Meshes", §3.7.2.2 "Morph Targets"):
// each primitive's neutral attributes and triangles (meshes.cpp), then per target its POSITION
// and NORMAL deltas and the extra attributes (TANGENT, TEXCOORD_n, COLOR_n) it moves
// (targets.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/gltf/accessors.h"
#include "io/gltf/context.h"

namespace morph::io::gltf {

// Fills ctx.asset.meshes, one AssetMesh per glTF mesh; points and lines are skipped with a
// warning.
bool convertMeshes(Context& ctx);

// ---------------------------------------------------------------------------------------------
// Shared by meshes.cpp and targets.cpp.

// The accessor types an attribute accepts: `type`, or `otherType` (COLOR is VEC3 or VEC4).
struct VectorShape {
    int type;
    int otherType;
};
inline constexpr VectorShape kVec2{TINYGLTF_TYPE_VEC2, TINYGLTF_TYPE_VEC2};
inline constexpr VectorShape kVec3{TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC3};
inline constexpr VectorShape kVec4{TINYGLTF_TYPE_VEC4, TINYGLTF_TYPE_VEC4};
inline constexpr VectorShape kVec3Or4{TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4};

// A vertex attribute or target delta (isTargetDelta, for the validator's code): checks the
// accessor's type (one of `shape`) and count, then decodes (kept sparse where decodeFloats
// allows, with `keepSparse`).
bool decodeAttribute(Context& ctx, int index, const std::string& user, VectorShape shape,
                     uint64_t vertexCount, FloatData* out, bool isTargetDelta = false,
                     bool keepSparse = false);

// The primitive's targets into out->mesh.targets, out->mesh.extras (plus TEXCOORD_0 and
// COLOR_0, moved or not) and out->movedAttributes, after
// its neutral mesh has been decoded. hasNormals: the file gave NORMAL (generated normals have no
// deltas to add to).
bool decodeTargets(Context& ctx, const tinygltf::Primitive& primitive, const std::string& where,
                   const std::vector<std::string>& targetNames, uint64_t vertexCount,
                   bool hasNormals, AssetPrimitive* out);

// After decodeTargets: when every stored POSITION and NORMAL target delta of the primitive is a
// BYTE, SHORT or UNSIGNED_BYTE accessor (KHR_mesh_quantization), keeps them as int16 codes times
// a per-target scale (DeltaFormat::Snorm16, core/delta_format.h's decodeInt16Delta): the mesh's
// deltas become exactly what the GPU decodes, within half an ulp of the glTF formula. Otherwise
// the mesh stays f32.
void keepQuantizedTargets(const Context& ctx, const tinygltf::Primitive& primitive,
                          AssetPrimitive* out);

}  // namespace morph::io::gltf
