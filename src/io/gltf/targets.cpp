// Morph targets (glTF 2.0 spec §3.7.2.2): per target, POSITION and NORMAL deltas into the
// MorphMesh, and TANGENT, TEXCOORD_n and COLOR_n deltas into the primitive's extra attributes.
#include <algorithm>
#include <iterator>

#include "io/gltf/meshes.h"

namespace morph::io::gltf {
namespace {

// The extra attribute for `semantic`, created with the primitive's neutral values the first
// time a target moves it; null (after a warning) when the primitive lacks that attribute.
ExtraAttribute* extraFor(Context& ctx, const tinygltf::Primitive& primitive,
                         const std::string& semantic, const std::string& where, size_t target,
                         uint64_t vertexCount, size_t targetCount, AssetPrimitive* out,
                         bool* failed) {
    for (ExtraAttribute& extra : out->mesh.extras) {
        if (extra.semantic == semantic) {
            return &extra;
        }
    }
    const auto it = primitive.attributes.find(semantic);
    if (it == primitive.attributes.end()) {
        *failed = !ctx.recoverable(where, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR",
                                   "target " + str(target) + " moves " + semantic +
                                       ", which the primitive does not have; ignored");
        return nullptr;
    }
    VectorShape shape = kVec4;
    if (semantic.rfind("TEXCOORD_", 0) == 0) {
        shape = kVec2;
    } else if (semantic.rfind("COLOR_", 0) == 0) {
        shape = kVec3Or4;
    }
    FloatData neutral;
    if (!decodeAttribute(ctx, it->second, where + " " + semantic, shape, vertexCount, &neutral)) {
        *failed = true;
        return nullptr;
    }
    ExtraAttribute extra;
    extra.semantic = semantic;
    extra.components = neutral.components;
    extra.neutral = std::move(neutral.values);
    extra.targetDeltas.resize(targetCount);
    out->mesh.extras.push_back(std::move(extra));
    return &out->mesh.extras.back();
}

// A target's POSITION and NORMAL deltas (each decoded dense, kept sparse, or absent: count 0)
// into `target`. Sparse when neither is dense: the union of their listed vertices, so a face
// rig's sparse accessors never cost N deltas per target; a target with neither moves nothing
// and holds no entries. Dense otherwise, with zeros where an attribute is absent.
void storeDeltas(const FloatData& position, const FloatData& normal, uint64_t vertexCount,
                 MorphTarget* target) {
    const bool hasPosition = position.count != 0;
    const bool hasNormal = normal.count != 0;
    auto deltaOf = [](const FloatData& data, size_t element) {
        return glm::vec3(data.values[3 * element], data.values[3 * element + 1],
                         data.values[3 * element + 2]);
    };
    if ((!hasPosition || position.sparse) && (!hasNormal || normal.sparse)) {
        target->sparse = true;
        const std::vector<uint32_t> none;
        const std::vector<uint32_t>& a = hasPosition ? position.sparseIndices : none;
        const std::vector<uint32_t>& b = hasNormal ? normal.sparseIndices : none;
        target->sparseIndices.reserve(std::max(a.size(), b.size()));
        std::set_union(a.begin(), a.end(), b.begin(), b.end(),
                       std::back_inserter(target->sparseIndices));
        target->deltas.assign(target->sparseIndices.size(),
                              VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
        // Both lists and the union increase, so one cursor per list finds each entry.
        size_t pa = 0;
        size_t pb = 0;
        for (size_t e = 0; e < target->sparseIndices.size(); ++e) {
            const uint32_t v = target->sparseIndices[e];
            if (pa < a.size() && a[pa] == v) {
                target->deltas[e].position = deltaOf(position, pa++);
            }
            if (pb < b.size() && b[pb] == v) {
                target->deltas[e].normal = deltaOf(normal, pb++);
            }
        }
        return;
    }
    target->deltas.assign(static_cast<size_t>(vertexCount),
                          VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
    const auto fill = [&](const FloatData& data, glm::vec3 VertexDelta::*attribute) {
        for (size_t e = 0; e < static_cast<size_t>(data.values.size() / 3); ++e) {
            const size_t v = data.sparse ? data.sparseIndices[e] : e;
            target->deltas[v].*attribute = deltaOf(data, e);
        }
    };
    if (hasPosition) {
        fill(position, &VertexDelta::position);
    }
    if (hasNormal) {
        fill(normal, &VertexDelta::normal);
    }
}

// Target k's attributes, sorted POSITION, NORMAL, then the rest.
bool decodeTarget(Context& ctx, const tinygltf::Primitive& primitive, const std::string& where,
                  size_t k, const std::vector<std::string>& targetNames, uint64_t vertexCount,
                  bool hasNormals, AssetPrimitive* out) {
    const size_t targetCount = primitive.targets.size();
    MorphTarget& target = out->mesh.targets[k];
    if (k < targetNames.size()) {
        target.name = targetNames[k];
    }
    FloatData positionDeltas;
    FloatData normalDeltas;
    std::vector<std::string>& moved = out->movedAttributes[k];
    const std::string targetWhere = where + " target " + str(k);
    for (const auto& [semantic, accessorIndex] : primitive.targets[k]) {
        const std::string user = targetWhere + " " + semantic;
        if (semantic == "POSITION" || semantic == "NORMAL") {
            if (semantic == "NORMAL" && !hasNormals) {
                if (!ctx.recoverable(where, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR",
                                     "target " + str(k) +
                                         " moves NORMAL, which the primitive does not have "
                                         "(its normals are generated); ignored")) {
                    return false;
                }
                continue;
            }
            FloatData& deltas = semantic == "POSITION" ? positionDeltas : normalDeltas;
            if (!decodeAttribute(ctx, accessorIndex, user, kVec3, vertexCount, &deltas, true,
                                 true)) {
                return false;
            }
            moved.push_back(semantic);
            continue;
        }
        const bool isTangent = semantic == "TANGENT";
        const bool isTexcoord = semantic.rfind("TEXCOORD_", 0) == 0;
        const bool isColor = semantic.rfind("COLOR_", 0) == 0;
        if (!isTangent && !isTexcoord && !isColor) {
            ctx.warn(where + ": target " + str(k) + " moves " + semantic +
                     ", which vkmorph does not morph; ignored");
            continue;
        }
        bool failed = false;
        ExtraAttribute* extra =
            extraFor(ctx, primitive, semantic, where, k, vertexCount, targetCount, out, &failed);
        if (failed) {
            return false;
        }
        if (extra == nullptr) {
            continue;
        }
        // TANGENT deltas are VEC3 for a VEC4 tangent (w, the handedness, never morphs);
        // COLOR deltas may be VEC3 or VEC4 whatever the neutral colour is.
        VectorShape shape = kVec3;
        if (isTexcoord) {
            shape = kVec2;
        } else if (isColor) {
            shape = kVec3Or4;
        }
        FloatData deltas;
        if (!decodeAttribute(ctx, accessorIndex, user, shape, vertexCount, &deltas, true)) {
            return false;
        }
        std::vector<float>& stored = extra->targetDeltas[k];
        stored.assign(static_cast<size_t>(vertexCount) * extra->components, 0.0f);
        const uint32_t copied = std::min(extra->components, deltas.components);
        for (size_t v = 0; v < static_cast<size_t>(vertexCount); ++v) {
            for (uint32_t c = 0; c < copied; ++c) {
                stored[v * extra->components + c] = deltas.values[v * deltas.components + c];
            }
        }
        moved.push_back(semantic);
    }
    storeDeltas(positionDeltas, normalDeltas, vertexCount, &target);
    // POSITION, NORMAL, then the rest, so `info` reads the same for every file.
    std::stable_sort(moved.begin(), moved.end(), [](const std::string& a, const std::string& b) {
        const auto rank = [](const std::string& s) {
            return s == "POSITION" ? 0 : s == "NORMAL" ? 1 : 2;
        };
        return rank(a) < rank(b);
    });
    return true;
}

}  // namespace

bool decodeTargets(Context& ctx, const tinygltf::Primitive& primitive, const std::string& where,
                   const std::vector<std::string>& targetNames, uint64_t vertexCount,
                   bool hasNormals, AssetPrimitive* out) {
    const size_t targetCount = primitive.targets.size();
    MorphMesh& mesh = out->mesh;
    // Morph targets (§3.7.2.2): deltas are added to the neutral attribute.
    mesh.targets.resize(targetCount);
    out->movedAttributes.resize(targetCount);
    for (size_t k = 0; k < targetCount; ++k) {
        if (!decodeTarget(ctx, primitive, where, k, targetNames, vertexCount, hasNormals, out)) {
            return false;
        }
    }
    keepQuantizedTargets(ctx, primitive, out);
    // The first texture coordinates and vertex colours reach the shaders and `export` whether
    // or not a target moves them; unmoved, they are extras without deltas.
    for (const char* semantic : {"TEXCOORD_0", "COLOR_0"}) {
        if (primitive.attributes.count(semantic) == 0) {
            continue;
        }
        bool failed = false;
        extraFor(ctx, primitive, semantic, where, 0, vertexCount, targetCount, out, &failed);
        if (failed) {
            return false;
        }
    }
    return true;
}

}  // namespace morph::io::gltf
