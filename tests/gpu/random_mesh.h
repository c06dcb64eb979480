// Random morph meshes for comparing the GPU paths with the CPU reference.
#pragma once

#include <random>

#include <glm/geometric.hpp>

#include "core/mesh.h"

namespace morph::test {

inline glm::vec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> normal(0.0f, 1.0f);
    glm::vec3 v(normal(rng), normal(rng), normal(rng));
    return glm::length(v) > 1e-3f ? glm::normalize(v) : glm::vec3(0.0f, 0.0f, 1.0f);
}

// vertexCount vertices in [-1, 1]^3 with unit normals, random triangles, and targetCount
// targets whose deltas move positions by up to 0.5 and normals to other unit vectors.
inline MorphMesh randomMorphMesh(uint32_t vertexCount, uint32_t targetCount, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> coordinate(-1.0f, 1.0f);
    std::uniform_int_distribution<uint32_t> vertex(0, vertexCount - 1);
    MorphMesh mesh;
    mesh.neutral.resize(vertexCount);
    for (Vertex& v : mesh.neutral) {
        v.position = {coordinate(rng), coordinate(rng), coordinate(rng)};
        v.normal = randomUnit(rng);
    }
    const uint32_t triangleCount = vertexCount;
    for (uint32_t t = 0; t < triangleCount; ++t) {
        mesh.faceSizes.push_back(3);
        for (int c = 0; c < 3; ++c) {
            mesh.faceIndices.push_back(vertex(rng));
        }
    }
    mesh.triangleIndices = mesh.faceIndices;
    mesh.targets.resize(targetCount);
    for (uint32_t k = 0; k < targetCount; ++k) {
        mesh.targets[k].name = "target" + std::to_string(k);
        mesh.targets[k].deltas.resize(vertexCount);
        for (uint32_t i = 0; i < vertexCount; ++i) {
            mesh.targets[k].deltas[i].position =
                0.5f * glm::vec3(coordinate(rng), coordinate(rng), coordinate(rng));
            mesh.targets[k].deltas[i].normal = randomUnit(rng) - mesh.neutral[i].normal;
        }
    }
    return mesh;
}

}  // namespace morph::test
