#include "core/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace morph {
namespace {

void expectVec3Eq(const glm::vec3& actual, const glm::vec3& expected) {
    EXPECT_EQ(actual.x, expected.x);
    EXPECT_EQ(actual.y, expected.y);
    EXPECT_EQ(actual.z, expected.z);
}

void expectVec3Near(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 1e-6f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// ---------------------------------------------------------------------------------------------
// computeVertexNormals

TEST(ComputeVertexNormals, singleTriangleFacesItsWinding) {
    Mesh mesh;
    mesh.positions = {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    mesh.triangleIndices = {0, 1, 2};  // counter-clockwise seen from +Z
    computeVertexNormals(mesh);
    ASSERT_EQ(mesh.normals.size(), 3u);
    for (const glm::vec3& n : mesh.normals) {
        expectVec3Eq(n, {0.0f, 0.0f, 1.0f});
    }

    mesh.triangleIndices = {0, 2, 1};  // the other winding
    computeVertexNormals(mesh);
    for (const glm::vec3& n : mesh.normals) {
        expectVec3Eq(n, {0.0f, 0.0f, -1.0f});
    }
}

TEST(ComputeVertexNormals, sharedVertexGetsAreaWeightedAverage) {
    // Vertex 0 is shared by a big triangle in the z = 0 plane (area 2, facing +Z) and a small one
    // in the y = 0 plane (area 1/2, facing +Y). The unnormalized face normals are the edge cross
    // products, twice the areas:
    //     (2,0,0) x (0,2,0) = (0,0,4)      (0,0,1) x (1,0,0) = (0,1,0)
    // so vertex 0 gets normalize(0,1,4) = (0,1,4)/sqrt(17), not the unweighted (0,1,1)/sqrt(2).
    Mesh mesh;
    mesh.positions = {
        {0.0f, 0.0f, 0.0f},                      // 0: shared
        {2.0f, 0.0f, 0.0f},                      // 1, 2: big triangle
        {0.0f, 2.0f, 0.0f}, {0.0f, 0.0f, 1.0f},  // 3, 4: small triangle
        {1.0f, 0.0f, 0.0f},
    };
    mesh.triangleIndices = {0, 1, 2, 0, 3, 4};
    computeVertexNormals(mesh);
    ASSERT_EQ(mesh.normals.size(), 5u);
    const float invSqrt17 = 1.0f / std::sqrt(17.0f);
    expectVec3Near(mesh.normals[0], {0.0f, invSqrt17, 4.0f * invSqrt17});
    EXPECT_NEAR(glm::length(mesh.normals[0]), 1.0f, 1e-6f);
    expectVec3Eq(mesh.normals[1], {0.0f, 0.0f, 1.0f});
    expectVec3Eq(mesh.normals[2], {0.0f, 0.0f, 1.0f});
    expectVec3Eq(mesh.normals[3], {0.0f, 1.0f, 0.0f});
    expectVec3Eq(mesh.normals[4], {0.0f, 1.0f, 0.0f});
}

TEST(ComputeVertexNormals, isolatedVertexGetsPlusZ) {
    Mesh mesh;
    mesh.positions = {{0.0f, 0.0f, 0.0f},
                      {0.0f, 0.0f, 1.0f},
                      {0.0f, 1.0f, 0.0f},
                      {5.0f, 5.0f, 5.0f}};  // vertex 3 is in no triangle
    mesh.triangleIndices = {0, 1, 2};       // faces -X
    mesh.normals = {{9.0f, 9.0f, 9.0f}};    // stale data is replaced, one normal per vertex
    computeVertexNormals(mesh);
    ASSERT_EQ(mesh.normals.size(), 4u);
    expectVec3Eq(mesh.normals[0], {-1.0f, 0.0f, 0.0f});
    expectVec3Eq(mesh.normals[3], {0.0f, 0.0f, 1.0f});
}

TEST(ComputeVertexNormals, degenerateTriangleGivesPlusZ) {
    Mesh mesh;
    // Three collinear points: the cross product is zero.
    mesh.positions = {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}, {2.0f, 2.0f, 2.0f}};
    mesh.triangleIndices = {0, 1, 2};
    computeVertexNormals(mesh);
    ASSERT_EQ(mesh.normals.size(), 3u);
    for (const glm::vec3& n : mesh.normals) {
        expectVec3Eq(n, {0.0f, 0.0f, 1.0f});
    }
}

TEST(ComputeVertexNormals, noTrianglesGivesPlusZEverywhere) {
    Mesh mesh;
    mesh.positions = {{1.0f, 2.0f, 3.0f}, {4.0f, 5.0f, 6.0f}};
    computeVertexNormals(mesh);
    ASSERT_EQ(mesh.normals.size(), 2u);
    expectVec3Eq(mesh.normals[0], {0.0f, 0.0f, 1.0f});
    expectVec3Eq(mesh.normals[1], {0.0f, 0.0f, 1.0f});
}

// ---------------------------------------------------------------------------------------------
// triangulateFaces

TEST(TriangulateFaces, triangleIsKept) {
    Mesh mesh;
    mesh.faceSizes = {3};
    mesh.faceIndices = {4, 7, 2};
    ASSERT_TRUE(triangulateFaces(mesh));
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{4, 7, 2}));
}

TEST(TriangulateFaces, quadIsTwoFanTriangles) {
    Mesh mesh;
    mesh.faceSizes = {4};
    mesh.faceIndices = {5, 1, 8, 3};
    ASSERT_TRUE(triangulateFaces(mesh));
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{5, 1, 8, 5, 8, 3}));
}

TEST(TriangulateFaces, pentagonIsThreeFanTriangles) {
    Mesh mesh;
    mesh.faceSizes = {5};
    mesh.faceIndices = {9, 0, 6, 2, 4};
    ASSERT_TRUE(triangulateFaces(mesh));
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{9, 0, 6, 9, 6, 2, 9, 2, 4}));
}

TEST(TriangulateFaces, mixedFacesAreConcatenatedInFileOrder) {
    Mesh mesh;
    mesh.faceSizes = {3, 4, 3};
    mesh.faceIndices = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    mesh.triangleIndices = {42, 42, 42};  // stale data is replaced
    ASSERT_TRUE(triangulateFaces(mesh));
    EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 3, 5, 6, 7, 8, 9}));
}

TEST(TriangulateFaces, noFacesIsNoTriangles) {
    Mesh mesh;
    ASSERT_TRUE(triangulateFaces(mesh));
    EXPECT_TRUE(mesh.triangleIndices.empty());
}

TEST(TriangulateFaces, faceWithFewerThanThreeCornersIsError) {
    Mesh mesh;
    mesh.faceSizes = {3, 2};
    mesh.faceIndices = {0, 1, 2, 0, 1};
    EXPECT_FALSE(triangulateFaces(mesh));

    mesh.faceSizes = {0};
    mesh.faceIndices = {};
    EXPECT_FALSE(triangulateFaces(mesh));
}

TEST(TriangulateFaces, cornerCountMismatchIsError) {
    Mesh mesh;
    mesh.faceSizes = {3, 3};
    mesh.faceIndices = {0, 1, 2, 0, 2};  // one corner short
    EXPECT_FALSE(triangulateFaces(mesh));

    mesh.faceIndices = {0, 1, 2, 0, 2, 3, 4};  // one corner too many
    EXPECT_FALSE(triangulateFaces(mesh));
}

// ---------------------------------------------------------------------------------------------
// Bounds and morphBounds

TEST(Bounds, defaultIsEmpty) {
    const Bounds bounds;
    EXPECT_TRUE(bounds.empty());
    EXPECT_EQ(bounds.radius(), 0.0f);
}

TEST(Bounds, onePointIsNotEmptyAndHasZeroRadius) {
    Bounds bounds;
    bounds.add({1.0f, -2.0f, 3.0f});
    EXPECT_FALSE(bounds.empty());
    expectVec3Eq(bounds.min, {1.0f, -2.0f, 3.0f});
    expectVec3Eq(bounds.max, {1.0f, -2.0f, 3.0f});
    expectVec3Eq(bounds.center(), {1.0f, -2.0f, 3.0f});
    EXPECT_EQ(bounds.radius(), 0.0f);
}

TEST(Bounds, addGrowsPerAxis) {
    Bounds bounds;
    bounds.add({-1.0f, 2.0f, 1.0f});
    bounds.add({3.0f, -2.0f, -3.0f});
    bounds.add({0.0f, 0.0f, 0.0f});  // inside: changes nothing
    expectVec3Eq(bounds.min, {-1.0f, -2.0f, -3.0f});
    expectVec3Eq(bounds.max, {3.0f, 2.0f, 1.0f});
    expectVec3Eq(bounds.center(), {1.0f, 0.0f, -1.0f});
    // Half the diagonal (4, 4, 4): sqrt(48) / 2 = 2 sqrt(3).
    EXPECT_NEAR(bounds.radius(), 2.0f * std::sqrt(3.0f), 1e-6f);
}

TEST(MorphBounds, includesTargetExtremes) {
    MorphMesh mesh;
    const glm::vec3 z{0.0f, 0.0f, 1.0f};
    mesh.neutral = {{{0.0f, 0.0f, 0.0f}, z}, {{1.0f, 0.0f, 0.0f}, z}, {{0.0f, 1.0f, 0.0f}, z}};
    mesh.triangleIndices = {0, 1, 2};

    const Bounds neutralOnly = morphBounds(mesh);
    expectVec3Eq(neutralOnly.min, {0.0f, 0.0f, 0.0f});
    expectVec3Eq(neutralOnly.max, {1.0f, 1.0f, 0.0f});

    MorphTarget stretch;
    stretch.name = "stretch";
    stretch.deltas = {{{0.0f, 0.0f, 0.0f}, {}}, {{2.0f, 0.0f, 0.0f}, {}}, {{0.0f, 0.0f, 0.0f}, {}}};
    MorphTarget sink;
    sink.name = "sink";
    sink.deltas = {{{-1.0f, -1.0f, 0.0f}, {}}, {{0.0f, 0.0f, 0.0f}, {}}, {{0.0f, 0.0f, -4.0f}, {}}};
    mesh.targets = {stretch, sink};

    // stretch puts vertex 1 at (3,0,0); sink puts vertex 0 at (-1,-1,0) and vertex 2 at (0,1,-4).
    const Bounds bounds = morphBounds(mesh);
    expectVec3Eq(bounds.min, {-1.0f, -1.0f, -4.0f});
    expectVec3Eq(bounds.max, {3.0f, 1.0f, 0.0f});
}

TEST(MorphBounds, emptyMeshIsEmpty) {
    EXPECT_TRUE(morphBounds(MorphMesh{}).empty());
}

}  // namespace
}  // namespace morph
