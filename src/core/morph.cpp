#include "core/morph.h"

#include "core/messages.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace morph {

std::optional<MorphMesh> buildMorphMesh(const Mesh& neutral, std::span<const Mesh> targets,
                                        std::span<const std::string> names, std::string* error) {
    assert(names.size() == targets.size() + 1);
    auto fail = [&](std::string message) -> std::optional<MorphMesh> {
        if (error) {
            *error = std::move(message);
        }
        return std::nullopt;
    };
    const size_t vertexCount = neutral.vertexCount();
    if (vertexCount == 0) {
        return fail(names[0] + ": the neutral mesh has no vertices");
    }
    if (neutral.normals.size() != vertexCount) {
        return fail(names[0] + ": expected one normal per vertex");
    }
    if (static_cast<uint64_t>(vertexCount) * std::max<size_t>(targets.size(), 1) >
        kMaxMorphVertexTargets) {
        return fail(names[0] + ": " + std::to_string(vertexCount) + " vertices x " +
                    std::to_string(targets.size()) + " targets exceeds the limit of " +
                    std::to_string(kMaxMorphVertexTargets) + " vertex deltas");
    }
    for (size_t k = 0; k < targets.size(); ++k) {
        const Mesh& target = targets[k];
        const std::string& name = names[k + 1];
        if (target.vertexCount() != vertexCount) {
            return fail(name + " has " + std::to_string(target.vertexCount()) +
                        " vertices but the neutral " + names[0] + " has " +
                        std::to_string(vertexCount) + "; morph targets need the same vertices");
        }
        if (target.normals.size() != vertexCount) {
            return fail(name + ": expected one normal per vertex");
        }
        if (target.faceSizes.size() != neutral.faceSizes.size()) {
            return fail(name + " has " + std::to_string(target.faceSizes.size()) +
                        " faces but the neutral " + names[0] + " has " +
                        std::to_string(neutral.faceSizes.size()) +
                        "; morph targets need the same topology");
        }
        if (target.faceSizes != neutral.faceSizes || target.faceIndices != neutral.faceIndices) {
            size_t face = 0;
            size_t corner = 0;
            while (face < neutral.faceSizes.size()) {
                const uint32_t size = neutral.faceSizes[face];
                if (target.faceSizes[face] != size || corner + size > target.faceIndices.size() ||
                    !std::equal(neutral.faceIndices.begin() + corner,
                                neutral.faceIndices.begin() + corner + size,
                                target.faceIndices.begin() + corner)) {
                    break;
                }
                corner += size;
                ++face;
            }
            return fail(name + ": face " + std::to_string(face + 1) +
                        " uses different vertices than in the neutral " + names[0] +
                        " (both have " + std::to_string(vertexCount) + " vertices and " +
                        std::to_string(neutral.faceSizes.size()) +
                        " faces); morph targets need the same topology");
        }
    }

    MorphMesh mesh;
    mesh.neutral.resize(vertexCount);
    for (size_t i = 0; i < vertexCount; ++i) {
        mesh.neutral[i] = {neutral.positions[i], neutral.normals[i]};
    }
    mesh.triangleIndices = neutral.triangleIndices;
    mesh.faceSizes = neutral.faceSizes;
    mesh.faceIndices = neutral.faceIndices;
    mesh.targets.resize(targets.size());
    for (size_t k = 0; k < targets.size(); ++k) {
        MorphTarget& target = mesh.targets[k];
        target.name = names[k + 1];
        target.deltas.resize(vertexCount);
        for (size_t i = 0; i < vertexCount; ++i) {
            target.deltas[i] = {targets[k].positions[i] - neutral.positions[i],
                                targets[k].normals[i] - neutral.normals[i]};
        }
    }
    mesh.objTexcoords = neutral.texcoords;
    mesh.faceTexcoordIndices = neutral.faceTexcoordIndices;
    if (!neutral.colors.empty()) {
        // The vertex colours become COLOR_0, moved by the targets that have colours of their
        // own (d = c_target - c_neutral, as for positions).
        ExtraAttribute color;
        color.semantic = "COLOR_0";
        color.components = 3;
        color.neutral.reserve(3 * vertexCount);
        for (const glm::vec3& c : neutral.colors) {
            color.neutral.insert(color.neutral.end(), {c.x, c.y, c.z});
        }
        color.targetDeltas.resize(targets.size());
        for (size_t k = 0; k < targets.size(); ++k) {
            if (targets[k].colors.size() != vertexCount) {
                continue;
            }
            std::vector<float>& deltas = color.targetDeltas[k];
            deltas.reserve(3 * vertexCount);
            for (size_t i = 0; i < vertexCount; ++i) {
                const glm::vec3 d = targets[k].colors[i] - neutral.colors[i];
                deltas.insert(deltas.end(), {d.x, d.y, d.z});
            }
        }
        mesh.extras.push_back(std::move(color));
    }
    return mesh;
}

namespace {

glm::vec3 renormalized(const glm::vec3& blended, const glm::vec3& neutral) {
    const float lengthSquared = glm::dot(blended, blended);
    return lengthSquared > kMinNormalLengthSquared ? blended / std::sqrt(lengthSquared) : neutral;
}

}  // namespace

Vertex blendVertex(const MorphMesh& mesh, uint32_t vertexIndex, const float* weights,
                   size_t weightCount) {
    assert(weightCount <= mesh.targets.size());
    Vertex v = mesh.neutral[vertexIndex];
    for (size_t k = 0; k < weightCount; ++k) {
        const VertexDelta d = mesh.targets[k].deltaAt(vertexIndex);
        v.position += weights[k] * d.position;
        v.normal += weights[k] * d.normal;
    }
    v.normal = renormalized(v.normal, mesh.neutral[vertexIndex].normal);
    return v;
}

void blendMorphTargets(const MorphMesh& mesh, const float* weights, size_t weightCount,
                       Vertex* out) {
    assert(weightCount <= mesh.targets.size());
    const size_t vertexCount = mesh.neutral.size();
    std::copy(mesh.neutral.begin(), mesh.neutral.end(), out);
    // Target-major order streams each delta array once, which is what makes the CPU path
    // bandwidth-bound rather than latency-bound; per vertex the additions happen in the same
    // order as in blendVertex and the shaders. A zero weight adds exactly nothing, so skip it.
    for (size_t k = 0; k < weightCount; ++k) {
        const float w = weights[k];
        if (w == 0.0f) {
            continue;
        }
        const MorphTarget& target = mesh.targets[k];
        const VertexDelta* deltas = target.deltas.data();
        if (!target.sparse) {
            for (size_t i = 0; i < vertexCount; ++i) {
                out[i].position += w * deltas[i].position;
                out[i].normal += w * deltas[i].normal;
            }
            continue;
        }
        // A sparse target is blended as the dense one it stands for: the unlisted vertices get
        // w * (+0.0) too, so the definition does not depend on how a target is held.
        const VertexDelta zero{glm::vec3(0.0f), glm::vec3(0.0f)};
        const size_t entries = target.sparseIndices.size();
        size_t e = 0;
        for (size_t i = 0; i < vertexCount; ++i) {
            const bool listed = e < entries && target.sparseIndices[e] == i;
            const VertexDelta& d = listed ? deltas[e++] : zero;
            out[i].position += w * d.position;
            out[i].normal += w * d.normal;
        }
    }
    for (size_t i = 0; i < vertexCount; ++i) {
        out[i].normal = renormalized(out[i].normal, mesh.neutral[i].normal);
    }
}

void blendPositions(const MorphMesh& mesh, const float* weights, size_t weightCount,
                    std::span<const uint32_t> vertices, glm::vec3* out) {
    assert(weightCount <= mesh.targets.size());
    for (size_t j = 0; j < vertices.size(); ++j) {
        out[j] = mesh.neutral[vertices[j]].position;
    }
    for (size_t k = 0; k < weightCount; ++k) {
        const float w = weights[k];
        if (w == 0.0f) {
            continue;
        }
        const MorphTarget& target = mesh.targets[k];
        if (!target.sparse) {
            for (size_t j = 0; j < vertices.size(); ++j) {
                out[j] += w * target.deltas[vertices[j]].position;
            }
            continue;
        }
        // As in blendMorphTargets: an unlisted vertex gets w * (+0.0), which can change a -0.0.
        const glm::vec3 zero(0.0f);
        const auto indicesBegin = target.sparseIndices.begin();
        const auto indicesEnd = target.sparseIndices.end();
        for (size_t j = 0; j < vertices.size(); ++j) {
            const auto at = std::lower_bound(indicesBegin, indicesEnd, vertices[j]);
            const bool listed = at != indicesEnd && *at == vertices[j];
            out[j] += w * (listed ? target.deltas[static_cast<size_t>(at - indicesBegin)].position
                                  : zero);
        }
    }
}

void blendSeed(const MorphMesh& mesh, const float* weights, size_t weightCount, Vertex* out) {
    assert(weightCount <= mesh.targets.size());
    const size_t vertexCount = mesh.neutral.size();
    for (size_t i = 0; i < vertexCount; ++i) {
        Vertex v = mesh.neutral[i];
        for (size_t k = 0; k < weightCount; ++k) {
            const VertexDelta d = mesh.targets[k].deltaAt(static_cast<uint32_t>(i));
            v.position += weights[k] * d.position;
            v.normal += weights[k] * d.normal;
        }
        v.normal = renormalized(v.normal, mesh.neutral[i].normal);
        out[i] = v;
    }
}

namespace {

std::string shortNumber(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.2g", value);
    return buffer;
}

// The bound of morphStaysFinite for one set of per-component magnitudes: which part exceeds
// kFiniteMorphBound (null when none), and by how much. Shared by the per-vertex check and the
// mesh-wide one, so the two cannot disagree on the rule.
struct BoundExcess {
    const char* what = nullptr;  // "the morphed position", "... normal", "... in world space"
    double reached = 0.0;
};

BoundExcess exceedsFiniteBound(const glm::dvec3& position, const glm::dvec3& normal,
                               const glm::dmat4& world) {
    const double morphed = std::max({position.x, position.y, position.z});
    if (!(morphed <= kFiniteMorphBound)) {
        return {"the morphed position", morphed};
    }
    const double normalBound = std::max({normal.x, normal.y, normal.z});
    if (!(normalBound <= kFiniteMorphBound)) {
        return {"the morphed normal", normalBound};
    }
    for (int r = 0; r < 3; ++r) {
        double t = std::abs(world[3][r]);
        for (int c = 0; c < 3; ++c) {
            t += std::abs(world[c][r]) * position[c];
        }
        if (!(t <= kFiniteMorphBound)) {
            return {"the morphed position in world space", t};
        }
    }
    return {};
}

}  // namespace

bool morphStaysFinite(const MorphMesh& mesh, std::span<const float> weights,
                      const glm::dmat4& world, std::string* problem) {
    for (size_t k = 0; k < weights.size(); ++k) {
        if (!std::isfinite(weights[k])) {
            return fail(problem, "weight " + std::to_string(k) + " is not finite");
        }
    }
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!(std::abs(world[c][r]) <= std::numeric_limits<float>::max())) {
                return fail(problem, "the world transform's column " + std::to_string(c) +
                                         ", row " + std::to_string(r) + " is " +
                                         shortNumber(world[c][r]) + ", beyond float32");
            }
        }
    }
    const size_t targetCount = std::min<size_t>(weights.size(), mesh.targets.size());
    for (size_t v = 0; v < mesh.neutral.size(); ++v) {
        glm::dvec3 position = glm::abs(glm::dvec3(mesh.neutral[v].position));
        glm::dvec3 normal = glm::abs(glm::dvec3(mesh.neutral[v].normal));
        for (size_t k = 0; k < targetCount; ++k) {
            const double w = std::abs(double{weights[k]});
            const VertexDelta d = mesh.targets[k].deltaAt(static_cast<uint32_t>(v));
            position += w * glm::abs(glm::dvec3(d.position));
            normal += w * glm::abs(glm::dvec3(d.normal));
        }
        const BoundExcess excess = exceedsFiniteBound(position, normal, world);
        if (excess.what != nullptr) {
            return fail(problem, "vertex " + std::to_string(v) + ": " + excess.what + " reaches " +
                                     shortNumber(excess.reached) + ", beyond the float32 bound " +
                                     shortNumber(kFiniteMorphBound));
        }
    }
    return true;
}

MorphMagnitudes morphMagnitudes(const MorphMesh& mesh) {
    MorphMagnitudes magnitudes;
    for (const Vertex& v : mesh.neutral) {
        magnitudes.neutralPosition =
            glm::max(magnitudes.neutralPosition, glm::abs(glm::dvec3(v.position)));
        magnitudes.neutralNormal =
            glm::max(magnitudes.neutralNormal, glm::abs(glm::dvec3(v.normal)));
    }
    magnitudes.deltaPosition.assign(mesh.targets.size(), glm::dvec3(0.0));
    magnitudes.deltaNormal.assign(mesh.targets.size(), glm::dvec3(0.0));
    for (size_t k = 0; k < mesh.targets.size(); ++k) {
        for (const VertexDelta& d : mesh.targets[k].deltas) {
            magnitudes.deltaPosition[k] =
                glm::max(magnitudes.deltaPosition[k], glm::abs(glm::dvec3(d.position)));
            magnitudes.deltaNormal[k] =
                glm::max(magnitudes.deltaNormal[k], glm::abs(glm::dvec3(d.normal)));
        }
    }
    return magnitudes;
}

bool morphBoundStaysFinite(const MorphMagnitudes& magnitudes, std::span<const float> weights,
                           const glm::dmat4& world) {
    glm::dvec3 position = magnitudes.neutralPosition;
    glm::dvec3 normal = magnitudes.neutralNormal;
    const size_t targetCount = std::min(weights.size(), magnitudes.deltaPosition.size());
    for (size_t k = 0; k < targetCount; ++k) {
        const double w = std::abs(double{weights[k]});
        if (!std::isfinite(w)) {
            return false;
        }
        position += w * magnitudes.deltaPosition[k];
        normal += w * magnitudes.deltaNormal[k];
    }
    return exceedsFiniteBound(position, normal, world).what == nullptr;
}

int MorphMesh::findExtra(const std::string& semantic) const {
    for (size_t a = 0; a < extras.size(); ++a) {
        if (extras[a].semantic == semantic) {
            return static_cast<int>(a);
        }
    }
    return -1;
}

std::vector<size_t> extraAttributeOffsets(const MorphMesh& mesh) {
    std::vector<size_t> offsets(mesh.extras.size() + 1, 0);
    for (size_t a = 0; a < mesh.extras.size(); ++a) {
        offsets[a + 1] = offsets[a] + size_t{mesh.vertexCount()} * mesh.extras[a].components;
    }
    return offsets;
}

void blendExtraAttribute(const ExtraAttribute& attribute, const float* weights, size_t weightCount,
                         float* out) {
    const size_t c = attribute.components;
    const size_t count = attribute.neutral.size();
    std::copy(attribute.neutral.begin(), attribute.neutral.end(), out);
    if (c == 0) {
        return;
    }
    // Target-major like blendMorphTargets, so the additions per value happen in target order;
    // a zero weight adds exactly nothing, and an empty array is a target that does not move
    // this attribute (spec, "Morph Targets": a target holds only the attributes it displaces).
    const size_t used = std::min(weightCount, attribute.targetDeltas.size());
    for (size_t k = 0; k < used; ++k) {
        const float w = weights[k];
        const std::vector<float>& deltas = attribute.targetDeltas[k];
        assert(deltas.empty() || deltas.size() == count);
        if (w == 0.0f || deltas.size() != count) {
            continue;
        }
        for (size_t i = 0; i < count; ++i) {
            out[i] += w * deltas[i];
        }
    }
    if (attribute.semantic.starts_with("COLOR_")) {
        // COLOR_n is RGB or RGBA in [0, 1]; weights outside [0, 1], or summing past 1, would
        // otherwise overshoot.
        for (size_t i = 0; i < count; ++i) {
            out[i] = std::clamp(out[i], 0.0f, 1.0f);
        }
    } else if (attribute.semantic == "TANGENT" && c >= 3) {
        // Spec, "Morph Targets": tangent displacements are XYZ only; w is the handedness sign,
        // which blending must not touch, so it stays the neutral's whatever the delta arrays hold
        // in their fourth slot. The direction is renormalized like normals (same threshold as
        // blendMorphTargets: a cancelled tangent keeps the neutral direction).
        for (size_t v = 0; v + c <= count; v += c) {
            float* tangent = out + v;
            const float lengthSquared =
                tangent[0] * tangent[0] + tangent[1] * tangent[1] + tangent[2] * tangent[2];
            if (lengthSquared > kMinNormalLengthSquared) {
                const float inverseLength = 1.0f / std::sqrt(lengthSquared);
                for (size_t i = 0; i < 3; ++i) {
                    tangent[i] *= inverseLength;
                }
            } else {
                std::copy(attribute.neutral.begin() + static_cast<std::ptrdiff_t>(v),
                          attribute.neutral.begin() + static_cast<std::ptrdiff_t>(v + 3), tangent);
            }
            if (c == 4) {
                tangent[3] = attribute.neutral[v + 3];
            }
        }
    }
}

void blendExtraAttributes(const MorphMesh& mesh, const float* weights, size_t weightCount,
                          float* out) {
    // The offsets of extraAttributeOffsets, summed here: the per-frame paths allocate nothing.
    size_t offset = 0;
    for (const ExtraAttribute& attribute : mesh.extras) {
        blendExtraAttribute(attribute, weights, weightCount, out + offset);
        offset += size_t{mesh.vertexCount()} * attribute.components;
    }
}

}  // namespace morph
