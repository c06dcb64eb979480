#include "core/mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <glm/geometric.hpp>

namespace morph {

void computeVertexNormals(Mesh& mesh) {
    std::vector<glm::vec3> sums(mesh.positions.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < mesh.triangleIndices.size(); t += 3) {
        const uint32_t a = mesh.triangleIndices[t];
        const uint32_t b = mesh.triangleIndices[t + 1];
        const uint32_t c = mesh.triangleIndices[t + 2];
        const glm::vec3 faceNormal = glm::cross(mesh.positions[b] - mesh.positions[a],
                                                mesh.positions[c] - mesh.positions[a]);
        sums[a] += faceNormal;
        sums[b] += faceNormal;
        sums[c] += faceNormal;
    }
    mesh.normals.resize(mesh.positions.size());
    for (size_t i = 0; i < sums.size(); ++i) {
        const float lengthSquared = glm::dot(sums[i], sums[i]);
        mesh.normals[i] = lengthSquared > 0.0f && std::isfinite(lengthSquared)
                              ? sums[i] / std::sqrt(lengthSquared)
                              : glm::vec3(0.0f, 0.0f, 1.0f);
    }
}

bool triangulateFaces(Mesh& mesh) {
    size_t cornerCount = 0;
    size_t triangleCount = 0;
    for (uint32_t size : mesh.faceSizes) {
        if (size < 3) {
            return false;
        }
        cornerCount += size;
        triangleCount += size - 2;
    }
    if (cornerCount != mesh.faceIndices.size()) {
        return false;
    }
    mesh.triangleIndices.clear();
    mesh.triangleIndices.reserve(triangleCount * 3);
    size_t first = 0;
    for (uint32_t size : mesh.faceSizes) {
        for (uint32_t corner = 1; corner + 1 < size; ++corner) {
            mesh.triangleIndices.push_back(mesh.faceIndices[first]);
            mesh.triangleIndices.push_back(mesh.faceIndices[first + corner]);
            mesh.triangleIndices.push_back(mesh.faceIndices[first + corner + 1]);
        }
        first += size;
    }
    return true;
}

void Bounds::add(const glm::vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
}

float Bounds::radius() const {
    return empty() ? 0.0f : 0.5f * glm::length(max - min);
}

VertexDelta MorphTarget::deltaAt(uint32_t vertex) const {
    if (!sparse) {
        return deltas[vertex];
    }
    const auto it = std::lower_bound(sparseIndices.begin(), sparseIndices.end(), vertex);
    if (it == sparseIndices.end() || *it != vertex) {
        return VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)};
    }
    return deltas[static_cast<size_t>(it - sparseIndices.begin())];
}

MorphTarget sparseTarget(const MorphTarget& target) {
    if (target.sparse) {
        return target;
    }
    auto isPositiveZero = [](const glm::vec3& v) {
        return std::bit_cast<uint32_t>(v.x) == 0 && std::bit_cast<uint32_t>(v.y) == 0 &&
               std::bit_cast<uint32_t>(v.z) == 0;
    };
    MorphTarget sparse;
    sparse.name = target.name;
    sparse.sparse = true;
    sparse.positionScale = target.positionScale;
    sparse.normalScale = target.normalScale;
    for (size_t v = 0; v < target.deltas.size(); ++v) {
        const VertexDelta& d = target.deltas[v];
        if (!isPositiveZero(d.position) || !isPositiveZero(d.normal)) {
            sparse.sparseIndices.push_back(static_cast<uint32_t>(v));
            sparse.deltas.push_back(d);
        }
    }
    return sparse;
}

MorphTarget denseTarget(const MorphTarget& target, uint32_t vertexCount) {
    if (!target.sparse) {
        return target;
    }
    MorphTarget dense;
    dense.name = target.name;
    dense.positionScale = target.positionScale;
    dense.normalScale = target.normalScale;
    dense.deltas.assign(vertexCount, VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
    for (size_t e = 0; e < target.deltas.size(); ++e) {
        dense.deltas[target.sparseIndices[e]] = target.deltas[e];
    }
    return dense;
}

bool targetShapeIsValid(const MorphTarget& target, uint32_t vertexCount, std::string* problem) {
    const std::string name = "target " + (target.name.empty() ? "(unnamed)" : target.name);
    if (!target.sparse) {
        if (target.deltas.size() != vertexCount) {
            *problem = name + " has " + std::to_string(target.deltas.size()) + " deltas for " +
                       std::to_string(vertexCount) + " vertices";
            return false;
        }
        return true;
    }
    if (target.sparseIndices.size() != target.deltas.size()) {
        *problem = name + " has " + std::to_string(target.sparseIndices.size()) +
                   " sparse indices for " + std::to_string(target.deltas.size()) + " deltas";
        return false;
    }
    for (size_t e = 0; e < target.sparseIndices.size(); ++e) {
        const uint32_t v = target.sparseIndices[e];
        if (v >= vertexCount || (e > 0 && v <= target.sparseIndices[e - 1])) {
            *problem = name + ": sparse index " + std::to_string(e) + " is " + std::to_string(v) +
                       "; indices must strictly increase below the vertex count " +
                       std::to_string(vertexCount);
            return false;
        }
    }
    return true;
}

Bounds morphBounds(const MorphMesh& mesh) {
    Bounds bounds;
    for (const Vertex& v : mesh.neutral) {
        bounds.add(v.position);
    }
    for (const MorphTarget& target : mesh.targets) {
        for (size_t e = 0; e < target.deltas.size(); ++e) {
            bounds.add(mesh.neutral[target.vertexOf(e)].position + target.deltas[e].position);
        }
    }
    return bounds;
}

float morphRadius(const MorphMesh& mesh, const glm::vec3& center) {
    float radiusSquared = 0.0f;
    for (size_t i = 0; i < mesh.neutral.size(); ++i) {
        const glm::vec3 p = mesh.neutral[i].position - center;
        radiusSquared = std::max(radiusSquared, glm::dot(p, p));
    }
    for (const MorphTarget& target : mesh.targets) {
        for (size_t e = 0; e < target.deltas.size(); ++e) {
            const glm::vec3 p =
                mesh.neutral[target.vertexOf(e)].position + target.deltas[e].position - center;
            radiusSquared = std::max(radiusSquared, glm::dot(p, p));
        }
    }
    return std::sqrt(radiusSquared);
}

}  // namespace morph
