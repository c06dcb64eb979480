#include "io/obj_loader.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/temp_dir.h"

namespace morph::io {
namespace {

std::optional<Mesh> parse(std::string_view text, std::string* error, const ObjLimits& limits = {}) {
    return parseObj(text, "pose.obj", error, limits);
}

void expectVec3(const glm::vec3& actual, float x, float y, float z, float tolerance = 0.0f) {
    EXPECT_NEAR(actual.x, x, tolerance);
    EXPECT_NEAR(actual.y, y, tolerance);
    EXPECT_NEAR(actual.z, z, tolerance);
}

// Parses text that must fail and returns the error.
std::string parseError(std::string_view text, const ObjLimits& limits = {}) {
    std::string error;
    const std::optional<Mesh> mesh = parse(text, &error, limits);
    EXPECT_FALSE(mesh.has_value()) << text;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "errors are one line: " << error;
    return error;
}

constexpr const char* kTriangleVertices =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 0 1 0\n";

TEST(ObjLoader, triangle) {
    std::string error;
    const std::optional<Mesh> mesh = parse(std::string(kTriangleVertices) + "f 1 2 3\n", &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_EQ(mesh->vertexCount(), 3u);
    expectVec3(mesh->positions[0], 0, 0, 0);
    expectVec3(mesh->positions[1], 1, 0, 0);
    expectVec3(mesh->positions[2], 0, 1, 0);
    EXPECT_EQ(mesh->faceSizes, (std::vector<uint32_t>{3}));
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(mesh->triangleIndices, (std::vector<uint32_t>{0, 1, 2}));
    // Counter-clockwise seen from +Z, so the computed normal is +Z.
    ASSERT_EQ(mesh->normals.size(), 3u);
    for (const glm::vec3& n : mesh->normals) {
        expectVec3(n, 0, 0, 1);
    }
}

TEST(ObjLoader, parsesDecimalsAndExponents) {
    std::string error;
    const std::optional<Mesh> mesh =
        parse("v 1.5 -2.25e1 +3E-2\nv 0.1 .5 -0\nv 1e-50 2 3\nf 1 2 3\n", &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->positions[0], glm::vec3(1.5f, -22.5f, 0.03f));
    EXPECT_EQ(mesh->positions[1], glm::vec3(0.1f, 0.5f, 0.0f));
    EXPECT_TRUE(std::signbit(mesh->positions[1].z));
    EXPECT_EQ(mesh->positions[2].x, 0.0f);  // underflows to zero, which is what it means
}

TEST(ObjLoader, quadIsKeptAndFanTriangulated) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "f 1 2 3 4\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->faceSizes, (std::vector<uint32_t>{4}));
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2, 3}));
    EXPECT_EQ(mesh->triangleIndices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(ObjLoader, pentagonFanTriangulation) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\n"
        "f 1 2 3 4 5\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->faceSizes, (std::vector<uint32_t>{5}));
    EXPECT_EQ(mesh->triangleIndices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

TEST(ObjLoader, mixedTrianglesAndPolygons) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
        "f 1 2 3 4\n"
        "f 2 5 3\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->faceSizes, (std::vector<uint32_t>{4, 3}));
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2, 3, 1, 4, 2}));
    EXPECT_EQ(mesh->triangleIndices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
}

TEST(ObjLoader, negativeIndicesCountBackFromTheLastVertexSoFar) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
        "f -3 -2 -1\n"
        "v 1 1 0\n"
        "f -3 -2 -1\n"     // vertices 2, 3, 4 (1-based)
        "f 1 -3//-1 -1\n"  // positive and negative mixed
        "vn 0 0 1\n",      // (the -1 normal above comes later: checked below)
        &error);
    // The face on line 7 names normal -1 before any `vn`: that is an error.
    EXPECT_FALSE(mesh);
    EXPECT_EQ(error,
              "pose.obj:7: normal index -1 is out of range (the file has 0 normals before this "
              "line)");

    const std::optional<Mesh> valid = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
        "f -3 -2 -1\n"
        "v 1 1 0\n"
        "f -3 -2 -1\n"
        "f 1 -3 -1\n",
        &error);
    ASSERT_TRUE(valid) << error;
    EXPECT_EQ(valid->faceIndices, (std::vector<uint32_t>{0, 1, 2, 1, 2, 3, 0, 1, 3}));
}

TEST(ObjLoader, cornerForms) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1 0\n"
        "vn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1\n"  // v/vt/vn
        "f 1//1 3//1 4//1\n",    // v//vn
        &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    for (const glm::vec3& n : mesh->normals) {
        expectVec3(n, 0, 0, 1);
    }

    const std::optional<Mesh> texturedOnly = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\n"
        "f 1/1 2/2 3/-1\n",  // v/vt, negative vt too
        &error);
    ASSERT_TRUE(texturedOnly) << error;
    EXPECT_EQ(texturedOnly->faceIndices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ObjLoader, textureCoordinatesKeepTheirOwnCornerIndices) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0.25 0.5\nvt 1 0\nvt 1 1 0\nvt 0.75\n"
        "vn 0 0 1\n"
        "f 1/4/1 2/2/1 3/-2/1\n"  // vt indices differ from the v indices
        "f 1//1 3//1 4//1\n",     // no vt at all
        &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_EQ(mesh->texcoords.size(), 4u);
    EXPECT_EQ(mesh->texcoords[0], glm::vec2(0.25f, 0.5f));
    EXPECT_EQ(mesh->texcoords[3], glm::vec2(0.75f, 0.0f));  // u only: v = 0
    EXPECT_EQ(mesh->faceTexcoordIndices,
              (std::vector<uint32_t>{3, 1, 2, kNoTexcoord, kNoTexcoord, kNoTexcoord}));
    EXPECT_TRUE(mesh->colors.empty());

    const std::optional<Mesh> plain = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n", &error);
    ASSERT_TRUE(plain) << error;
    EXPECT_TRUE(plain->texcoords.empty());
    EXPECT_TRUE(plain->faceTexcoordIndices.empty());
}

TEST(ObjLoader, vertexColoursAreKeptAndMissingOnesAreWhite) {
    std::string error;
    const std::optional<Mesh> mesh =
        parse("v 0 0 0\nv 1 0 0 0.5 0.25 0.125\nv 1 1 0 1 0 0 0.5\nf 1 2 3\n", &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_EQ(mesh->colors.size(), 3u);
    expectVec3(mesh->colors[0], 1, 1, 1);
    expectVec3(mesh->colors[1], 0.5f, 0.25f, 0.125f);
    expectVec3(mesh->colors[2], 1, 0, 0);
}

TEST(ObjLoader, fileNormalsAreAveragedPerVertex) {
    // Vertex 1 is shared by two faces that give it +X and +Y: the mean direction is
    // (1, 1, 0) / sqrt(2). Vertex 2's normal is written unnormalized and comes out unit.
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
        "vn 1 0 0\nvn 0 1 0\nvn 0 0 2\n"
        "f 1//1 2//3 3//1\n"
        "f 1//2 3//2 4//2\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    const float s = 1.0f / std::sqrt(2.0f);
    expectVec3(mesh->normals[0], s, s, 0, 1e-6f);
    expectVec3(mesh->normals[1], 0, 0, 1, 1e-6f);
    expectVec3(mesh->normals[2], s, s, 0, 1e-6f);
    expectVec3(mesh->normals[3], 0, 1, 0);
}

TEST(ObjLoader, unitFileNormalIsKeptExactly) {
    const float x = 0.267261237f;  // (1, 2, 3) / sqrt(14), as a float
    const float y = 0.534522474f;
    const float z = 0.801783741f;
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
        "vn 0.267261237 0.534522474 0.801783741\n"
        "f 1//1 2//1 3//1\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->normals[0], glm::vec3(x, y, z));
}

TEST(ObjLoader, cancellingFileNormalsFallBackToComputed) {
    // Vertex 1's two corners name opposite normals, which average to zero; it takes the computed
    // normal (+Z for this counter-clockwise triangle pair) instead.
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
        "vn 1 0 0\nvn -1 0 0\n"
        "f 1//1 2//1 3//1\n"
        "f 2//1 4//1 3//2\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    expectVec3(mesh->normals[0], 1, 0, 0);
    expectVec3(mesh->normals[2], 0, 0, 1, 1e-6f);
}

TEST(ObjLoader, unusedVertexWithFileNormalsGetsComputedFallback) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\n"
        "vn 1 0 0\n"
        "f 1//1 2//1 3//1\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_EQ(mesh->normals.size(), 4u);
    expectVec3(mesh->normals[3], 0, 0, 1);  // computeVertexNormals' choice for lone vertices
}

TEST(ObjLoader, unitSquareWithoutNormalsHasComputedPlusZ) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "f 1 2 3 4\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_EQ(mesh->normals.size(), 4u);
    for (const glm::vec3& n : mesh->normals) {
        expectVec3(n, 0, 0, 1, 1e-6f);
    }
}

TEST(ObjLoader, oneCornerWithoutNormalMeansAllNormalsAreComputed) {
    // The file claims -Z everywhere, but the second face's corner 3 has no `vn`: every normal is
    // then computed from the geometry, which is +Z.
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vn 0 0 -1\n"
        "f 1//1 2//1 3//1\n"
        "f 1//1 3//1 4\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    for (const glm::vec3& n : mesh->normals) {
        expectVec3(n, 0, 0, 1, 1e-6f);
    }
}

TEST(ObjLoader, crlfLineEndings) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "# exported on Windows\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvn 0 0 1\r\n"
        "f 1//1 2//1 3//1\r\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2}));
    expectVec3(mesh->normals[0], 0, 0, 1);
}

TEST(ObjLoader, errorLineNumbersCountCrlfLines) {
    EXPECT_EQ(parseError("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 4\r\n"),
              "pose.obj:4: face index 4 is out of range (the file has 3 vertices)");
}

TEST(ObjLoader, toleratesGroupsMaterialsCommentsAndUnknownStatements) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "# a comment\n"
        "mtllib pose.mtl\n"
        "o Head\n"
        "g head_group skin\n"
        "\n"
        "   \t\n"
        "v 0 0 0   # inline comment\n"
        "\tv  1   0\t0\n"
        "v 0 1 0\n"
        "vp 0.5 0.5\n"
        "cstype bezier\n"
        "usemtl Skin\n"
        "s 1\n"
        "s off\n"
        "l 1 2\n"
        "p 3\n"
        "f 1 2 3\n"
        "#no trailing newline",
        &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->vertexCount(), 3u);
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ObjLoader, vertexWithWeightOrColourKeepsXyz) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0 1\n"
        "v 1 0 0 0.5 0.5 0.5\n"
        "v 0 1 0\n"
        "f 1 2 3\n",
        &error);
    ASSERT_TRUE(mesh) << error;
    expectVec3(mesh->positions[0], 0, 0, 0);
    expectVec3(mesh->positions[1], 1, 0, 0);
}

TEST(ObjLoader, lineContinuation) {
    std::string error;
    const std::optional<Mesh> mesh = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 \\\n0\n"
        "f 1 2 \\\r\n 3 4\n"
        "f 1 2 4 x\n",  // line 8: the error line counts physical lines
        &error);
    EXPECT_FALSE(mesh);
    EXPECT_EQ(error, "pose.obj:8: malformed face corner 'x'");

    const std::optional<Mesh> valid = parse(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 \\\n0\n"
        "f 1 2 \\\r\n 3 4\n",
        &error);
    ASSERT_TRUE(valid) << error;
    expectVec3(valid->positions[3], 0, 1, 0);
    EXPECT_EQ(valid->faceSizes, (std::vector<uint32_t>{4}));
}

TEST(ObjLoader, facesMayReferToVerticesDefinedLater) {
    std::string error;
    const std::optional<Mesh> mesh = parse("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ObjLoader, loadsFromFile) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "triangle.obj";
    {
        std::ofstream out(path, std::ios::binary);
        out << kTriangleVertices << "f 1 2 3\n";
    }
    std::string error;
    const std::optional<Mesh> mesh = loadObj(path, &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->vertexCount(), 3u);
    EXPECT_EQ(mesh->triangleIndices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ObjLoader, oneMegabyteGridParsesCompletely) {
    // A grid of quads, about 1 MB of text, in the shape exporters write.
    std::string text;
    constexpr int kSide = 110;
    for (int y = 0; y <= kSide; ++y) {
        for (int x = 0; x <= kSide; ++x) {
            text += "v " + std::to_string(static_cast<float>(x) * 0.0123456f) + " " +
                    std::to_string(static_cast<float>(y) * 0.0654321f) + " 0.123456789\n";
            text += "vn 0.000000 0.000000 1.000000\n";
        }
    }
    for (int y = 0; y < kSide; ++y) {
        for (int x = 0; x < kSide; ++x) {
            const int a = y * (kSide + 1) + x + 1;
            const int b = a + 1;
            const int c = b + kSide + 1;
            const int d = a + kSide + 1;
            text += "f " + std::to_string(a) + "//" + std::to_string(a) + " " + std::to_string(b) +
                    "//" + std::to_string(b) + " " + std::to_string(c) + "//" + std::to_string(c) +
                    " " + std::to_string(d) + "//" + std::to_string(d) + "\n";
        }
    }
    ASSERT_GT(text.size(), 1000000u);
    std::string error;
    const auto start = std::chrono::steady_clock::now();
    const std::optional<Mesh> mesh = parse(text, &error);
    const auto elapsed = std::chrono::steady_clock::now() - start;
    ASSERT_TRUE(mesh) << error;
    EXPECT_EQ(mesh->vertexCount(), size_t{(kSide + 1) * (kSide + 1)});
    EXPECT_EQ(mesh->faceSizes.size(), size_t{kSide * kSide});
    // Printed for information only: speed claims come from benchmarks, never from a timed unit
    // test on a shared machine.
    const double ms = std::chrono::duration<double, std::milli>(elapsed).count();
    std::printf("parsed %zu bytes in %.2f ms\n", text.size(), ms);
}

// Errors: each names the file, the line where there is one, and the problem.

TEST(ObjLoaderErrors, emptyFile) {
    EXPECT_EQ(parseError(""), "pose.obj: the file is empty");
}

TEST(ObjLoaderErrors, emptyFileOnDisk) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "empty.obj";
    std::ofstream(path, std::ios::binary).close();
    std::string error;
    EXPECT_FALSE(loadObj(path, &error));
    EXPECT_EQ(error, path.string() + ": the file is empty");
}

TEST(ObjLoaderErrors, noVerticesOrNoFaces) {
    EXPECT_EQ(parseError("# only a comment\n\n"), "pose.obj: no vertices (no `v` lines)");
    EXPECT_EQ(parseError(kTriangleVertices), "pose.obj: no faces (no `f` lines)");
}

TEST(ObjLoaderErrors, missingFile) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "missing.obj";
    std::string error;
    EXPECT_FALSE(loadObj(path, &error));
    EXPECT_EQ(error, path.string() + ": cannot open: No such file or directory");
}

TEST(ObjLoaderErrors, directoryIsNotAFile) {
    testing::TempDir dir;
    std::string error;
    EXPECT_FALSE(loadObj(dir.path(), &error));
    EXPECT_EQ(error.rfind(dir.path().string() + ": ", 0), 0u) << error;
}

TEST(ObjLoaderErrors, indexOutOfRange) {
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 3\nf 1 2 40\n"),
              "pose.obj:5: face index 40 is out of range (the file has 3 vertices)");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f -1 -2 -4\n"),
              "pose.obj:4: face index -4 is out of range (the file has 3 vertices before this "
              "line)");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "vn 0 0 1\nf 1//1 2//1 3//2\n"),
              "pose.obj:5: normal index 2 is out of range (the file has 1 normal)");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "vt 0 0\nf 1/1 2/1 3/2\n"),
              "pose.obj:5: texture coordinate index 2 is out of range (the file has 1 texture "
              "coordinate)");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 99999999999999999999\n"),
              "pose.obj:4: malformed face corner '99999999999999999999'");
}

TEST(ObjLoaderErrors, indexZero) {
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 0 1 2\n"),
              "pose.obj:4: face index 0 is invalid (OBJ indices start at 1)");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "vn 0 0 1\nf 1//0 2//1 3//1\n"),
              "pose.obj:5: normal index 0 is invalid (OBJ indices start at 1)");
}

TEST(ObjLoaderErrors, nonFiniteCoordinate) {
    EXPECT_EQ(parseError("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
              "pose.obj:2: non-finite coordinate 'nan' in a `v` line");
    EXPECT_EQ(parseError("v 0 0 0\nv 1 -inf 0\n"),
              "pose.obj:2: non-finite coordinate '-inf' in a `v` line");
    EXPECT_EQ(parseError("v 0 0 1e999\n"),
              "pose.obj:1: non-finite coordinate '1e999' in a `v` line");
    EXPECT_EQ(parseError("v 0 0 1e39\n"), "pose.obj:1: non-finite coordinate '1e39' in a `v` line");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "vn 0 0 NaN\n"),
              "pose.obj:4: non-finite coordinate 'NaN' in a `vn` line");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "vt 0 infinity\n"),
              "pose.obj:4: non-finite coordinate 'infinity' in a `vt` line");
}

TEST(ObjLoaderErrors, garbageTokens) {
    EXPECT_EQ(parseError("v 0 0 zero\n"),
              "pose.obj:1: expected a number in a `v` line, found 'zero'");
    EXPECT_EQ(parseError("v 0 0 1.5x\n"),
              "pose.obj:1: expected a number in a `v` line, found '1.5x'");
    EXPECT_EQ(parseError("v 0 0 1,5\n"),
              "pose.obj:1: expected a number in a `v` line, found '1,5'");
    EXPECT_EQ(parseError("v 0 0\n"), "pose.obj:1: a `v` line needs 3 numbers, found 2");
    EXPECT_EQ(parseError("v 1 2 3 4 5 6 7 8\n"), "pose.obj:1: a `v` line has more than 7 numbers");
    EXPECT_EQ(parseError("vn 0 0 1 0\n"), "pose.obj:1: a `vn` line has more than 3 numbers");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 three\n"),
              "pose.obj:4: malformed face corner 'three'");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 3x\n"),
              "pose.obj:4: malformed face corner '3x'");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 3/\n"),
              "pose.obj:4: malformed face corner '3/'");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 3//\n"),
              "pose.obj:4: malformed face corner '3//'");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 3/1/1/1\n"),
              "pose.obj:4: malformed face corner '3/1/1/1'");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 /1\n"),
              "pose.obj:4: malformed face corner '/1'");
}

TEST(ObjLoaderErrors, faceWithTwoCorners) {
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2\n"),
              "pose.obj:4: a face has 2 corners (at least 3 needed)");
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f\n"),
              "pose.obj:4: a face has 0 corners (at least 3 needed)");
}

TEST(ObjLoaderErrors, lineOverTheLimit) {
    ObjLimits limits;
    limits.maxLineBytes = 16;
    EXPECT_EQ(parseError("v 0 0 0\nv 1.00000000000000 0 0\n", limits),
              "pose.obj:2: the line is longer than 16 bytes (the limit)");
    // A continued line counts as one.
    EXPECT_EQ(parseError("v 0 0 0\nv 1.0000 \\\n 0.00000 0\n", limits),
              "pose.obj:3: the line is longer than 16 bytes (the limit)");
}

TEST(ObjLoaderErrors, vertexLimitExceeded) {
    ObjLimits limits;
    limits.maxVertices = 2;
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 3\n", limits),
              "pose.obj:3: more than 2 vertices (the limit)");
}

TEST(ObjLoaderErrors, cornerLimitsExceeded) {
    ObjLimits limits;
    limits.maxCornersPerFace = 3;
    EXPECT_EQ(parseError("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", limits),
              "pose.obj:5: a face has more than 3 corners (the limit)");
    limits = {};
    limits.maxFaceCorners = 5;
    EXPECT_EQ(parseError(std::string(kTriangleVertices) + "f 1 2 3\nf 3 2 1\n", limits),
              "pose.obj:5: more than 5 face corners in the file (the limit)");
}

TEST(ObjLoaderErrors, fileOverTheSizeLimitIsRejectedBeforeReading) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "big.obj";
    {
        std::ofstream out(path, std::ios::binary);
        out << kTriangleVertices << "f 1 2 3\n";
    }
    ObjLimits limits;
    limits.maxFileBytes = 10;
    std::string error;
    EXPECT_FALSE(loadObj(path, &error, limits));
    EXPECT_EQ(error, path.string() + ": the file is 32 bytes, over the limit of 10");
    EXPECT_EQ(parseError("v 0 0 0\nv 1 0 0\n", limits),
              "pose.obj: the text is 16 bytes, over the limit of 10");
}

}  // namespace
}  // namespace morph::io
