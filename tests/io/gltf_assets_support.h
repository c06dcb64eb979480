// Shared by the tests of the committed glTF assets (gltf_assets_*_test.cpp): loading them,
// evaluating a pose, and the generator's grid, recomputed here from its documented formulas.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/asset.h"
#include "core/morph.h"
#include "io/gltf_loader.h"

namespace morph::io::assets_test {

inline constexpr float kExact =
    1e-6f;  // values that are exact in float, up to the loader's arithmetic

inline std::optional<Asset> loadAsset(const std::string& name, std::string* error) {
    return loadGltf(std::string(VKMORPH_SOURCE_DIR "/assets/gltf/") + name, error);
}

inline int findAnimation(const Asset& asset, const std::string& name) {
    for (size_t i = 0; i < asset.animations.size(); ++i) {
        if (asset.animations[i].name == name) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

inline std::vector<DrawItem> evaluate(const Asset& asset, int animation, double time) {
    AssetPose pose;
    pose.animation = animation;
    pose.time = time;
    std::string error;
    std::optional<std::vector<DrawItem>> items = evaluateAsset(asset, pose, &error);
    EXPECT_TRUE(items.has_value()) << error;
    return items.value_or(std::vector<DrawItem>{});
}

inline void expectVec3(const glm::vec3& actual, const glm::dvec3& expected, double tolerance,
                       const std::string& what) {
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(actual[c], expected[c], tolerance) << what << " component " << c;
    }
}

inline void expectWeights(const std::vector<float>& actual, const std::vector<double>& expected,
                          double tolerance, const std::string& what) {
    ASSERT_EQ(actual.size(), expected.size()) << what;
    for (size_t k = 0; k < expected.size(); ++k) {
        EXPECT_NEAR(actual[k], expected[k], tolerance) << what << " weight " << k;
    }
}

inline void expectMatrix(const glm::dmat4& actual, const glm::dmat4& expected,
                         const std::string& what) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_NEAR(actual[c][r], expected[c][r], 1e-9)
                << what << " [" << c << "][" << r << "]";
        }
    }
}

inline glm::dvec3 transformPoint(const glm::dmat4& m, const glm::vec3& p) {
    return glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0));
}

inline bool contains(const std::vector<std::string>& list, const std::string& value) {
    return std::find(list.begin(), list.end(), value) != list.end();
}

// The generator's grid: vertex j * n + i at ((i - (n - 1) / 2) s, (j - (n - 1) / 2) s, 0), and
// per cell the triangles (a, b, d), (a, d, c).
inline glm::dvec3 gridPosition(int n, double spacing, int v) {
    const double half = 0.5 * (n - 1);
    return {(v % n - half) * spacing, (v / n - half) * spacing, 0.0};
}

inline std::vector<uint32_t> gridTriangles(int n) {
    std::vector<uint32_t> indices;
    for (int j = 0; j + 1 < n; ++j) {
        for (int i = 0; i + 1 < n; ++i) {
            const auto a = static_cast<uint32_t>(j * n + i);
            const uint32_t b = a + 1;
            const uint32_t c = a + static_cast<uint32_t>(n);
            const uint32_t d = c + 1;
            indices.insert(indices.end(), {a, b, d, a, d, c});
        }
    }
    return indices;
}

inline void expectGrid(const MorphMesh& mesh, int n, double spacing, const std::string& what) {
    ASSERT_EQ(mesh.vertexCount(), static_cast<uint32_t>(n * n)) << what;
    for (int v = 0; v < n * n; ++v) {
        const std::string label = what + " vertex " + std::to_string(v);
        expectVec3(mesh.neutral[v].position, gridPosition(n, spacing, v), kExact, label);
        expectVec3(mesh.neutral[v].normal, {0.0, 0.0, 1.0}, kExact, label + " normal");
    }
    EXPECT_EQ(mesh.triangleIndices, gridTriangles(n)) << what;
}

// Triangles as index triples rotated to start at their smallest index (keeping the winding),
// then sorted: equal for two lists with the same oriented triangles in any order or rotation.
inline std::vector<std::array<uint32_t, 3>> canonicalTriangles(
    const std::vector<uint32_t>& indices) {
    std::vector<std::array<uint32_t, 3>> triangles;
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        std::array<uint32_t, 3> tri = {indices[t], indices[t + 1], indices[t + 2]};
        while (tri[0] != std::min({tri[0], tri[1], tri[2]})) {
            tri = {tri[1], tri[2], tri[0]};
        }
        triangles.push_back(tri);
    }
    std::sort(triangles.begin(), triangles.end());
    return triangles;
}

}  // namespace morph::io::assets_test
