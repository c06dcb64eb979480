#include "io/gltf/meshes.h"

#include <cassert>

#include <algorithm>
#include <cstddef>
#include <limits>

#include "core/morph.h"
#include "io/gltf/materials.h"
#include "io/gltf/skins.h"

namespace morph::io::gltf {
namespace {

// MorphMesh indexes vertices with uint32_t, whatever GltfLimits says.
constexpr uint64_t kMaxIndexableVertices = std::numeric_limits<uint32_t>::max();

// mesh.extras.targetNames: a common convention (Blender, three.js) rather than part of the
// spec, so malformed names are warnings, never errors.
void readTargetNames(Context& ctx, const tinygltf::Mesh& mesh, const std::string& name,
                     size_t targetCount, std::vector<std::string>* out) {
    if (!mesh.extras.IsObject() || !mesh.extras.Has("targetNames")) {
        return;
    }
    const tinygltf::Value& names = mesh.extras.Get("targetNames");
    if (!names.IsArray()) {
        ctx.warn(name + ": extras.targetNames is not an array; ignored");
        return;
    }
    for (size_t i = 0; i < names.ArrayLen(); ++i) {
        const tinygltf::Value& entry = names.Get(static_cast<int>(i));
        if (entry.IsString()) {
            out->push_back(entry.Get<std::string>());
        } else {
            // Kept as "" so that the names stay aligned with the targets.
            ctx.warn(name + ": extras.targetNames[" + str(i) + "] is not a string; using \"\"");
            out->emplace_back();
        }
    }
    if (out->size() != targetCount) {
        ctx.warn(name + ": extras.targetNames has " + str(out->size()) + " names for " +
                 str(targetCount) + " morph targets");
    }
}

// Triangle lists from the primitive's indices (§3.7.2.1, the topology table).
void buildTriangles(Context& ctx, int mode, const std::vector<uint32_t>& indices,
                    const std::string& where, std::vector<uint32_t>* triangles) {
    triangles->clear();
    const size_t n = indices.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0) {
            ctx.warn(where + ": " + str(n) +
                     " indices is not a multiple of 3; the last incomplete triangle is dropped");
        }
        triangles->assign(indices.begin(), indices.begin() + static_cast<ptrdiff_t>(n - n % 3));
        return;
    }
    if (n < 3) {
        return;
    }
    triangles->reserve((n - 2) * 3);
    for (size_t i = 0; i + 2 < n; ++i) {
        uint32_t a = 0;
        uint32_t b = 0;
        uint32_t c = 0;
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            // p_i = {v_i, v_(i+(1+i%2)), v_(i+(2-i%2))}: every odd triangle swaps its last
            // two corners so that all keep the winding of the first.
            a = indices[i];
            b = indices[i + 1 + i % 2];
            c = indices[i + 2 - i % 2];
            // Strips are stitched with repeated indices; those triangles have no area.
            if (a == b || b == c || a == c) {
                continue;
            }
        } else {
            // TRIANGLE_FAN: p_i = {v_(i+1), v_(i+2), v_0}.
            a = indices[i + 1];
            b = indices[i + 2];
            c = indices[0];
        }
        triangles->push_back(a);
        triangles->push_back(b);
        triangles->push_back(c);
    }
}

// §3.6.2.4 requires 4-byte aligned vertex attributes; bytes are read one at a time here, so
// a misaligned one is still read exactly.
// Call it only after the accessor decoded: its bufferView is then known to be in range.
bool checkVertexAlignment(Context& ctx, int index) {
    const tinygltf::Accessor& accessor = ctx.model.accessors[static_cast<size_t>(index)];
    if (accessor.bufferView < 0) {
        return true;
    }
    assert(static_cast<size_t>(accessor.bufferView) < ctx.model.bufferViews.size());
    const tinygltf::BufferView& view =
        ctx.model.bufferViews[static_cast<size_t>(accessor.bufferView)];
    const uint64_t offset = view.byteOffset + accessor.byteOffset;
    const uint64_t stride = view.byteStride != 0 ? view.byteStride
                                                 : uint64_t{typeComponents(accessor.type)} *
                                                       gltfComponentSize(accessor.componentType);
    if (offset % 4 == 0 && stride % 4 == 0) {
        return true;
    }
    return ctx.recoverable("accessors[" + std::to_string(index) + "]",
                           "MESH_PRIMITIVE_ACCESSOR_UNALIGNED",
                           "vertex data at buffer offset " + str(offset) + " with a stride of " +
                               str(stride) + " bytes is not 4-byte aligned");
}

// The primitive's vertex count, POSITION's, checked against the limits before any allocation of
// that size.
bool primitiveVertexCount(Context& ctx, const tinygltf::Primitive& primitive,
                          const std::string& where, uint64_t* vertexCountOut) {
    const auto positionIt = primitive.attributes.find("POSITION");
    if (positionIt == primitive.attributes.end()) {
        return ctx.fail(
            where +
            ": MESH_PRIMITIVE_NO_POSITION: no POSITION attribute (vkmorph draws triangles)");
    }
    if (!checkAccessorIndex(ctx, positionIt->second, where + " POSITION")) {
        return false;
    }
    const uint64_t vertexCount = ctx.model.accessors[static_cast<size_t>(positionIt->second)].count;
    const uint64_t maxVertices = std::min(ctx.limits.maxVertices, kMaxIndexableVertices);
    if (vertexCount > maxVertices) {
        return ctx.fail(where + ": " + str(vertexCount) + " vertices, more than the limit of " +
                        str(maxVertices));
    }
    const size_t targetCount = primitive.targets.size();
    const uint64_t maxVertexTargets = std::min(ctx.limits.maxVertexTargets, kMaxMorphVertexTargets);
    if (targetCount > 0 && vertexCount > maxVertexTargets / targetCount) {
        return ctx.fail(where + ": " + str(vertexCount) + " vertices x " + str(targetCount) +
                        " targets is more than the limit of " + str(maxVertexTargets));
    }
    *vertexCountOut = vertexCount;
    return true;
}

// POSITION and NORMAL into mesh->neutral; *hasNormals tells whether the file had NORMAL.
bool decodeNeutral(Context& ctx, const tinygltf::Primitive& primitive, const std::string& where,
                   uint64_t vertexCount, MorphMesh* mesh, bool* hasNormalsOut) {
    const auto positionIt = primitive.attributes.find("POSITION");
    FloatData positions;
    if (!decodeAttribute(ctx, positionIt->second, where + " POSITION", kVec3, vertexCount,
                         &positions)) {
        return false;
    }
    FloatData normals;
    const auto normalIt = primitive.attributes.find("NORMAL");
    const bool hasNormals = normalIt != primitive.attributes.end();
    if (hasNormals &&
        !decodeAttribute(ctx, normalIt->second, where + " NORMAL", kVec3, vertexCount, &normals)) {
        return false;
    }
    mesh->neutral.resize(static_cast<size_t>(vertexCount));
    for (size_t v = 0; v < mesh->neutral.size(); ++v) {
        mesh->neutral[v].position = {positions.values[3 * v], positions.values[3 * v + 1],
                                     positions.values[3 * v + 2]};
    }
    if (hasNormals) {
        for (size_t v = 0; v < mesh->neutral.size(); ++v) {
            mesh->neutral[v].normal = {normals.values[3 * v], normals.values[3 * v + 1],
                                       normals.values[3 * v + 2]};
        }
    }
    *hasNormalsOut = hasNormals;
    return true;
}

// The primitive's vertex indices (§3.7.2.1), checked against the vertex count: its index
// accessor, or 0, 1, 2, ... without one.
bool decodePrimitiveIndices(Context& ctx, const tinygltf::Primitive& primitive,
                            const std::string& where, uint64_t vertexCount,
                            std::vector<uint32_t>* indicesOut) {
    std::vector<uint32_t>& indices = *indicesOut;
    if (primitive.indices >= 0) {
        if (!decodeIndices(ctx, primitive.indices, where, &indices)) {
            return false;
        }
        // §3.7.2.1: the largest value of the component type is the primitive restart value,
        // which indices MUST NOT contain; vkmorph draws lists, so it would be a vertex.
        const int indexType =
            ctx.model.accessors[static_cast<size_t>(primitive.indices)].componentType;
        const uint32_t restart = indexType == kUnsignedByte    ? 0xffu
                                 : indexType == kUnsignedShort ? 0xffffu
                                                               : 0xffffffffu;
        bool restartReported = false;
        for (size_t i = 0; i < indices.size(); ++i) {
            if (indices[i] == restart && indices[i] < vertexCount && !restartReported) {
                restartReported = true;
                if (!ctx.recoverable(where, "ACCESSOR_INDEX_PRIMITIVE_RESTART",
                                     "index " + str(i) + " is the restart value " + str(restart) +
                                         "; drawn as a vertex")) {
                    return false;
                }
            }
            if (indices[i] >= vertexCount) {
                return ctx.fail(where + ": ACCESSOR_INDEX_OOB: index " + str(i) + " is " +
                                str(indices[i]) + ", but the primitive has " + str(vertexCount) +
                                " vertices");
            }
        }
    } else {
        // Non-indexed: vertices are used in order (§3.7.2.1).
        indices.resize(static_cast<size_t>(vertexCount));
        for (size_t i = 0; i < indices.size(); ++i) {
            indices[i] = static_cast<uint32_t>(i);
        }
    }
    return true;
}

// §3.7.2.1: without NORMAL the client MUST use flat normals. True flat shading needs one vertex
// per triangle corner, but vertex i must stay accessor element i (export writes the vertices in
// file order, and the targets' deltas are per element). So the normals are area-weighted vertex
// normals: exactly the flat face normal when no two triangles share a vertex (the usual
// non-indexed case), a smooth approximation otherwise. AssetPrimitive::flatNormals tells the
// renderer they were generated.
void generateNormals(MorphMesh& mesh) {
    Mesh normalMesh;
    normalMesh.positions.resize(mesh.neutral.size());
    for (size_t v = 0; v < mesh.neutral.size(); ++v) {
        normalMesh.positions[v] = mesh.neutral[v].position;
    }
    normalMesh.triangleIndices = mesh.triangleIndices;
    computeVertexNormals(normalMesh);
    for (size_t v = 0; v < mesh.neutral.size(); ++v) {
        mesh.neutral[v].normal = normalMesh.normals[v];
    }
}

bool convertPrimitive(Context& ctx, const tinygltf::Primitive& primitive, const std::string& where,
                      const std::vector<std::string>& targetNames, AssetPrimitive* out) {
    uint64_t vertexCount = 0;
    bool hasNormals = false;
    std::vector<uint32_t> indices;
    if (!primitiveVertexCount(ctx, primitive, where, &vertexCount) ||
        !decodeNeutral(ctx, primitive, where, vertexCount, &out->mesh, &hasNormals) ||
        !decodePrimitiveIndices(ctx, primitive, where, vertexCount, &indices)) {
        return false;
    }
    MorphMesh& mesh = out->mesh;
    buildTriangles(ctx, primitive.mode, indices, where, &mesh.triangleIndices);
    mesh.faceIndices = mesh.triangleIndices;
    mesh.faceSizes.assign(mesh.triangleIndices.size() / 3, 3);
    if (!hasNormals) {
        generateNormals(mesh);
        out->flatNormals = true;
    }
    if (!decodeTargets(ctx, primitive, where, targetNames, vertexCount, hasNormals, out) ||
        !decodeSkinInfluences(ctx, primitive, where, vertexCount, &mesh.skin)) {
        return false;
    }
    // One material for the whole primitive (§3.7.2.1), the spec's default without one.
    Material material;
    if (!primitiveMaterial(ctx, primitive.material, mesh.findExtra("TEXCOORD_0") >= 0, where,
                           &material)) {
        return false;
    }
    mesh.materials = {std::move(material)};
    mesh.materialRanges = {MaterialRange{0, static_cast<uint32_t>(mesh.triangleIndices.size()), 0}};
    return true;
}

bool convertMesh(Context& ctx, size_t meshIndex, AssetMesh* out) {
    const tinygltf::Mesh& mesh = ctx.model.meshes[meshIndex];
    const std::string name = "mesh " + str(meshIndex);
    out->name = mesh.name;

    // §3.7.2.2: every primitive of a mesh MUST have the same number of targets, in the
    // same order, since mesh.weights and the animations address them by index.
    const size_t targetCount = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    for (size_t p = 1; p < mesh.primitives.size(); ++p) {
        if (mesh.primitives[p].targets.size() != targetCount) {
            return ctx.fail(name + ": MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT: primitive " + str(p) +
                            " has " + str(mesh.primitives[p].targets.size()) +
                            " morph targets but primitive 0 has " + str(targetCount) +
                            "; every primitive of a mesh must have the same count");
        }
    }
    if (targetCount > ctx.limits.maxTargets) {
        return ctx.fail(name + ": " + str(targetCount) + " morph targets, more than the limit of " +
                        str(ctx.limits.maxTargets));
    }
    out->targetCount = static_cast<uint32_t>(targetCount);

    if (!mesh.weights.empty() && mesh.weights.size() != targetCount) {
        return ctx.fail(name + ": MESH_INVALID_WEIGHTS_COUNT: " + str(mesh.weights.size()) +
                        " weights but " + str(targetCount) + " morph targets");
    }
    if (!toFloats(ctx, mesh.weights, "meshes[" + str(meshIndex) + "].weights", &out->weights)) {
        return false;
    }
    readTargetNames(ctx, mesh, name, targetCount, &out->targetNames);

    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const std::string where = name + " primitive " + str(p);
        const int mode = mesh.primitives[p].mode;
        const char* skipped = nullptr;
        switch (mode) {
            case TINYGLTF_MODE_POINTS:
                skipped = "points";
                break;
            case TINYGLTF_MODE_LINE:
                skipped = "lines";
                break;
            case TINYGLTF_MODE_LINE_LOOP:
                skipped = "line loops";
                break;
            case TINYGLTF_MODE_LINE_STRIP:
                skipped = "line strips";
                break;
            case TINYGLTF_MODE_TRIANGLES:
            case TINYGLTF_MODE_TRIANGLE_STRIP:
            case TINYGLTF_MODE_TRIANGLE_FAN:
                break;
            default:
                return ctx.fail(where + ": VALUE_NOT_IN_LIST: mode " + std::to_string(mode) +
                                " is not a glTF primitive mode");
        }
        if (skipped != nullptr) {
            ctx.warn(where + ": " + skipped + " are not drawn; skipped");
            continue;
        }
        AssetPrimitive primitive;
        if (!convertPrimitive(ctx, mesh.primitives[p], where, out->targetNames, &primitive)) {
            return false;
        }
        out->primitives.push_back(std::move(primitive));
    }
    return true;
}

}  // namespace

bool convertMeshes(Context& ctx) {
    ctx.asset.meshes.resize(ctx.model.meshes.size());
    for (size_t m = 0; m < ctx.model.meshes.size(); ++m) {
        if (!convertMesh(ctx, m, &ctx.asset.meshes[m])) {
            return false;
        }
    }
    return true;
}

// A vertex attribute or target delta: checks the accessor's type (one of the vector types
// in `shape`) and count, then decodes. Every component type is accepted: the core spec
// allows FLOAT and some normalized types, KHR_mesh_quantization the rest, and decoding each
// exactly as stored is never wrong, only more lenient than a validator.
bool decodeAttribute(Context& ctx, int index, const std::string& user, VectorShape shape,
                     uint64_t vertexCount, FloatData* out, bool isTargetDelta, bool keepSparse) {
    if (!checkAccessorIndex(ctx, index, user)) {
        return false;
    }
    const tinygltf::Accessor& accessor = ctx.model.accessors[static_cast<size_t>(index)];
    if (accessor.type != shape.type && accessor.type != shape.otherType) {
        std::string expected = typeName(shape.type);
        if (shape.otherType != shape.type) {
            expected += std::string(" or ") + typeName(shape.otherType);
        }
        return ctx.fail(user + ": MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT: accessor " +
                        std::to_string(index) + " is " + typeName(accessor.type) + "; expected " +
                        expected);
    }
    if (accessor.count != vertexCount) {
        return ctx.fail(user + ": " +
                        (isTargetDelta ? "MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT"
                                       : "MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT") +
                        ": accessor " + std::to_string(index) + " has " + str(accessor.count) +
                        " elements, but POSITION has " + str(vertexCount));
    }
    // Decoding first: it checks the accessor's bufferView index and bounds, which the alignment
    // check relies on (found by fuzzing: an out-of-range bufferView read past the views).
    return decodeFloats(ctx, index, vertexCount, out, keepSparse) &&
           checkVertexAlignment(ctx, index);
}

}  // namespace morph::io::gltf
