#include "io/obj_writer.h"

#include <bit>
#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "io/obj_loader.h"
#include "io/temp_dir.h"

namespace morph::io {
namespace {

std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void expectBitIdentical(const glm::vec3& actual, const glm::vec3& expected, size_t vertex) {
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(std::bit_cast<uint32_t>(actual[axis]), std::bit_cast<uint32_t>(expected[axis]))
            << "vertex " << vertex << " axis " << axis << ": " << actual[axis] << " vs "
            << expected[axis];
    }
}

// Floats that a careless printer breaks: short decimals that are not exact in binary, tiny and
// huge magnitudes, negative zero, and denormals.
const std::vector<float> kAwkwardFloats = {
    0.1f,
    1e-7f,
    123456.789f,
    -0.0f,
    std::numeric_limits<float>::denorm_min(),
    -3.0f * std::numeric_limits<float>::denorm_min(),
    std::numeric_limits<float>::min() * 0.999f,  // the largest denormals
    std::numeric_limits<float>::min(),
    std::numeric_limits<float>::max(),
    -std::numeric_limits<float>::max(),
    1.0f / 3.0f,
    16777217.0f,  // rounds to 16777216
    0.333333343f,
    -2.71828175f,
    1.0f,
    0.0f,
};

TEST(ObjWriter, roundTripIsBitIdentical) {
    testing::TempDir dir;
    std::vector<Vertex> vertices;
    for (size_t i = 0; i + 2 < kAwkwardFloats.size(); ++i) {
        const glm::vec3 position(kAwkwardFloats[i], kAwkwardFloats[i + 1], kAwkwardFloats[i + 2]);
        // Unit normals in varied directions; the loader keeps a single unit `vn` as it is.
        const glm::vec3 normal = glm::normalize(glm::vec3(float(i) + 0.3f, -1.7f, 0.1f * float(i)));
        vertices.push_back({position, normal});
    }
    std::vector<uint32_t> faceSizes;
    std::vector<uint32_t> faceIndices;
    for (uint32_t i = 0; i + 2 < vertices.size(); i += 3) {
        faceSizes.push_back(3);
        faceIndices.insert(faceIndices.end(), {i, i + 1, i + 2});
    }
    // Every vertex must be in a face: an unused one gets a computed normal.
    const uint32_t last = static_cast<uint32_t>(vertices.size()) - 1;
    faceSizes.push_back(3);
    faceIndices.insert(faceIndices.end(), {last - 1, last, 0});
    const std::filesystem::path path = dir / "round_trip.obj";
    std::string error;
    ASSERT_TRUE(writeObj(path, vertices, faceSizes, faceIndices, "", &error)) << error;

    const std::optional<Mesh> mesh = loadObj(path, &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_EQ(mesh->vertexCount(), vertices.size());
    for (size_t i = 0; i < vertices.size(); ++i) {
        expectBitIdentical(mesh->positions[i], vertices[i].position, i);
        expectBitIdentical(mesh->normals[i], vertices[i].normal, i);
    }
    EXPECT_EQ(mesh->faceSizes, faceSizes);
    EXPECT_EQ(mesh->faceIndices, faceIndices);
}

TEST(ObjWriter, writesNineSignificantDigitsAndOneBasedCorners) {
    testing::TempDir dir;
    const std::vector<Vertex> vertices = {
        {{0.1f, -0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}},
        {{123456.789f, 2.5f, 1e-7f}, {0.0f, 0.0f, 1.0f}},
        {{0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}},
    };
    const std::vector<uint32_t> faceSizes = {3};
    const std::vector<uint32_t> faceIndices = {0, 1, 2};
    const std::filesystem::path path = dir / "tri.obj";
    std::string error;
    ASSERT_TRUE(writeObj(path, vertices, faceSizes, faceIndices, "pose: smile\nby vkmorph", &error))
        << error;
    EXPECT_EQ(readText(path),
              "# pose: smile\n"
              "# by vkmorph\n"
              "v 0.100000001 -0 1\n"
              "v 123456.789 2.5 1.00000001e-07\n"
              "v 0 1 0\n"
              "vn 0 0 1\n"
              "vn 0 0 1\n"
              "vn 0 0 1\n"
              "f 1//1 2//2 3//3\n");
}

TEST(ObjWriter, groupsNumberVerticesAcrossGroups) {
    testing::TempDir dir;
    const std::vector<Vertex> first = {
        {{0, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}};
    const std::vector<Vertex> second = {
        {{2, 0, 0}, {1, 0, 0}}, {{3, 0, 0}, {1, 0, 0}}, {{2, 1, 0}, {1, 0, 0}}};
    const std::vector<uint32_t> sizes = {3};
    const std::vector<uint32_t> faces = {0, 2, 1};
    const ObjGroup groups[] = {{"a", first, sizes, faces}, {"b", second, sizes, faces}};
    const std::filesystem::path path = dir / "groups.obj";
    std::string error;
    ASSERT_TRUE(writeObjGroups(path, groups, "", &error)) << error;
    EXPECT_EQ(readText(path),
              "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\n"
              "f 1//1 3//3 2//2\n"
              "o b\nv 2 0 0\nv 3 0 0\nv 2 1 0\nvn 1 0 0\nvn 1 0 0\nvn 1 0 0\n"
              "f 4//4 6//6 5//5\n");
}

TEST(ObjWriter, polygonsArePreserved) {
    testing::TempDir dir;
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {3, 1, 0}, {2, 2, 0}};
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
    mesh.faceSizes = {4, 3, 5};
    mesh.faceIndices = {0, 1, 2, 3, 1, 4, 2, 4, 5, 6, 2, 1};
    const std::filesystem::path path = dir / "polygons.obj";
    std::string error;
    ASSERT_TRUE(writeObj(path, mesh, "", &error)) << error;

    const std::string text = readText(path);
    EXPECT_NE(text.find("\nf 1//1 2//2 3//3 4//4\nf 2//2 5//5 3//3\nf 5//5 6//6 7//7 3//3 2//2\n"),
              std::string::npos)
        << text;
    EXPECT_EQ(text.find('#'), std::string::npos) << "an empty comment writes no lines";

    const std::optional<Mesh> loaded = loadObj(path, &error);
    ASSERT_TRUE(loaded) << error;
    EXPECT_EQ(loaded->faceSizes, mesh.faceSizes);
    EXPECT_EQ(loaded->faceIndices, mesh.faceIndices);
    EXPECT_EQ(loaded->triangleIndices,
              (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2, 4, 5, 6, 4, 6, 2, 4, 2, 1}));
}

TEST(ObjWriter, textureCoordinatesAndColoursRoundTripWithTheirCornerIndices) {
    testing::TempDir dir;
    const std::string text =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0.125 0.5\nvt 1 0\nvt 0.75 0.25\n"
        "vn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\n"
        "f 1/3/1 2/1/2 3/2/3\n"
        "f 1//1 3//3 4//4\n";
    std::string error;
    const std::optional<Mesh> mesh = parseObj(text, "in.obj", &error);
    ASSERT_TRUE(mesh) << error;
    const std::filesystem::path path = dir.path() / "out.obj";
    ASSERT_TRUE(writeObj(path, *mesh, "", &error)) << error;
    const std::string written = readText(path);
    // The corners exactly as they were: the vt index of each, none where there was none.
    EXPECT_NE(written.find("\nf 1/3/1 2/1/2 3/2/3\nf 1//1 3//3 4//4\n"), std::string::npos)
        << written;
    EXPECT_NE(written.find("vt 0.125 0.5\nvt 1 0\nvt 0.75 0.25\n"), std::string::npos) << written;
    const std::optional<Mesh> back = loadObj(path, &error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(back->texcoords, mesh->texcoords);
    EXPECT_EQ(back->faceTexcoordIndices, mesh->faceTexcoordIndices);

    Mesh colored = *mesh;
    colored.colors = {{1, 0, 0}, {0, 0.5f, 0}, {0, 0, 0.25f}, {0.1f, 0.2f, 0.3f}};
    ASSERT_TRUE(writeObj(path, colored, "", &error)) << error;
    EXPECT_NE(readText(path).find("v 1 0 0 0 0.5 0\n"), std::string::npos) << readText(path);
    const std::optional<Mesh> coloredBack = loadObj(path, &error);
    ASSERT_TRUE(coloredBack) << error;
    EXPECT_EQ(coloredBack->colors, colored.colors);
}

TEST(ObjWriter, overwritesAnExistingFile) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "pose.obj";
    std::ofstream(path) << "old content that is longer than the new one ...................\n";
    const std::vector<Vertex> vertices = {
        {{0, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}};
    const std::vector<uint32_t> faceSizes = {3};
    const std::vector<uint32_t> faceIndices = {0, 1, 2};
    std::string error;
    ASSERT_TRUE(writeObj(path, vertices, faceSizes, faceIndices, "", &error)) << error;
    EXPECT_EQ(readText(path).rfind("v 0 0 0\n", 0), 0u);
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"pose.obj"}));
}

TEST(ObjWriter, failedWriteLeavesNothingBehind) {
    testing::TempDir dir;
    const std::vector<Vertex> vertices = {
        {{0, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}};
    const std::vector<uint32_t> faceSizes = {3};
    const std::vector<uint32_t> faceIndices = {0, 1, 2};

    // Into a directory that does not exist: the temporary file cannot even be created.
    const std::filesystem::path missing = dir / "no_such_dir" / "pose.obj";
    std::string error;
    EXPECT_FALSE(writeObj(missing, vertices, faceSizes, faceIndices, "", &error));
    EXPECT_EQ(error, missing.string() + ": cannot write: No such file or directory");
    EXPECT_FALSE(std::filesystem::exists(missing));
    EXPECT_TRUE(dir.entries().empty());

    // Over a directory: the temporary file is written, the rename fails, and the temporary file
    // must be cleaned up.
    const std::filesystem::path directory = dir / "occupied";
    std::filesystem::create_directory(directory);
    error.clear();
    EXPECT_FALSE(writeObj(directory, vertices, faceSizes, faceIndices, "", &error));
    EXPECT_EQ(error.rfind(directory.string() + ": cannot write: ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
    EXPECT_TRUE(std::filesystem::is_directory(directory));
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"occupied"}));
}

TEST(ObjWriter, rejectsInconsistentInput) {
    testing::TempDir dir;
    const std::vector<Vertex> vertices = {
        {{0, 0, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}};
    const std::filesystem::path path = dir / "bad.obj";
    std::string error;
    const std::vector<uint32_t> faceSizes = {4};
    const std::vector<uint32_t> threeCorners = {0, 1, 2};
    EXPECT_FALSE(writeObj(path, vertices, faceSizes, threeCorners, "", &error));
    EXPECT_EQ(error, path.string() +
                         ": cannot write: the face sizes add up to 4 corners but there are 3 face "
                         "indices");
    const std::vector<uint32_t> triangle = {3};
    const std::vector<uint32_t> outOfRange = {0, 1, 3};
    EXPECT_FALSE(writeObj(path, vertices, triangle, outOfRange, "", &error));
    EXPECT_EQ(error, path.string() +
                         ": cannot write: face index 3 is out of range (there are 3 vertices)");
    Mesh noNormals;
    noNormals.positions = {{0, 0, 0}};
    EXPECT_FALSE(writeObj(path, noNormals, "", &error));
    EXPECT_EQ(error, path.string() + ": cannot write: the mesh has 1 positions but 0 normals");
    EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
}  // namespace morph::io
