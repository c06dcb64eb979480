// Tests of OBJ materials (io/obj_materials.h, io/mtl_loader.h): mtllib and usemtl into
// MorphMesh::materials and materialRanges, the MTL statements, map_Kd textures with the
// TEXCOORD_0 they need (split at UV seams), and the confinement of every file named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/obj_loader.h"
#include "temp_dir.h"
#include "texture_images.h"

namespace morph::io {
namespace {

namespace fs = std::filesystem;
using namespace texture_test;

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

void writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

// A quad (two triangles) and a triangle: faces 0 and 1 of a strip of four vertices, face 2.
constexpr const char* kVertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n";

std::optional<MorphMesh> load(const fs::path& obj, std::string* error) {
    return loadObjMorphSet(obj, {}, error);
}

std::string loadError(const fs::path& obj) {
    std::string error;
    EXPECT_FALSE(load(obj, &error));
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    return error;
}

TEST(ObjMaterials, withoutMtllibNothingChanges) {
    testing::TempDir dir;
    writeText(dir / "m.obj", std::string(kVertices) + "usemtl Skin\nf 1 2 3 4\nf 2 5 3\n");
    std::string error;
    const auto mesh = load(dir / "m.obj", &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_TRUE(mesh->materials.empty());
    EXPECT_TRUE(mesh->materialRanges.empty());
    EXPECT_EQ(mesh->findExtra("TEXCOORD_0"), -1);
}

TEST(ObjMaterials, usemtlRunsBecomeRangesInFaceOrder) {
    testing::TempDir dir;
    writeText(dir / "m.mtl",
              "# two materials\nnewmtl red\nKd 1 0 0\nNs 225\n"
              "newmtl ghost\nKd 0 0.5 1\nd 0.25\nnewmtl tinted\nTr 0.75\n");
    writeText(dir / "m.obj", std::string("mtllib m.mtl\n") + kVertices +
                                 "f 1 2 3\nusemtl red\nf 1 2 3 4\nf 2 5 3\nusemtl ghost\n"
                                 "f 1 3 4\nusemtl red\nf 2 5 3\nusemtl tinted\n");
    std::string error;
    const auto mesh = load(dir / "m.obj", &error);
    ASSERT_TRUE(mesh) << error;
    // Order of first use, then the default for the face before any usemtl; `tinted` has no face.
    ASSERT_EQ(mesh->materials.size(), 3u);
    const Material& red = mesh->materials[0];
    EXPECT_EQ(red.name, "red");
    EXPECT_EQ(red.baseColorFactor, glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(red.alphaMode, AlphaMode::Opaque);
    EXPECT_TRUE(red.doubleSided);
    EXPECT_EQ(red.metallicFactor, 0.0f);
    EXPECT_FLOAT_EQ(red.roughnessFactor, 0.5f);  // 1 - sqrt(225) / 30
    const Material& ghost = mesh->materials[1];
    EXPECT_EQ(ghost.baseColorFactor, glm::vec4(0, 0.5f, 1, 0.25f));
    EXPECT_EQ(ghost.alphaMode, AlphaMode::Blend);
    EXPECT_EQ(mesh->materials[2].name, "");
    EXPECT_TRUE(mesh->materials[2].doubleSided);
    // Faces: tri (default), quad + tri (red), tri (ghost), tri (red).
    const std::vector<std::tuple<uint32_t, uint32_t, uint32_t>> expected = {
        {0, 3, 2}, {3, 9, 0}, {12, 3, 1}, {15, 3, 0}};
    ASSERT_EQ(mesh->materialRanges.size(), expected.size());
    for (size_t r = 0; r < expected.size(); ++r) {
        SCOPED_TRACE(r);
        EXPECT_EQ(mesh->materialRanges[r].firstIndex, std::get<0>(expected[r]));
        EXPECT_EQ(mesh->materialRanges[r].indexCount, std::get<1>(expected[r]));
        EXPECT_EQ(mesh->materialRanges[r].material, std::get<2>(expected[r]));
    }
    EXPECT_EQ(mesh->triangleIndices.size(), 18u);
}

TEST(ObjMaterials, trIsTheInverseOfDissolveAndDWins) {
    testing::TempDir dir;
    writeText(dir / "m.mtl", "newmtl a\nTr 0.75\nnewmtl b\nTr 0.75\nd 0.5\n");
    writeText(dir / "m.obj",
              std::string("mtllib m.mtl\n") + kVertices + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n");
    std::string error;
    const auto mesh = load(dir / "m.obj", &error);
    ASSERT_TRUE(mesh) << error;
    EXPECT_FLOAT_EQ(mesh->materials[0].baseColorFactor.a, 0.25f);
    EXPECT_FLOAT_EQ(mesh->materials[1].baseColorFactor.a, 0.5f);
}

TEST(ObjMaterials, mapKdTextureWithOptionsAndTexcoords) {
    testing::TempDir dir;
    fs::create_directories(dir / "maps");
    writeBytes(dir / "maps" / "skin tone.png", makePng(4, 2));
    writeText(dir / "m.mtl",
              "newmtl skin\nKd 1 1 1\nmap_Kd -o 0.5 0.5 -clamp on -bm 1 maps/skin tone.png\n");
    // Every vertex has one vt: no split.
    writeText(dir / "m.obj", std::string("mtllib m.mtl\n") + kVertices +
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.25 0.75\n"
                                 "usemtl skin\nf 1/1 2/2 3/3 4/4\nf 2/2 5/5 3/3\n");
    std::string error;
    const auto mesh = load(dir / "m.obj", &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_EQ(mesh->materials.size(), 1u);
    const auto& texture = mesh->materials[0].baseColorTexture;
    ASSERT_TRUE(texture && texture->image);
    EXPECT_EQ(texture->image->width, 4u);
    EXPECT_EQ(texture->image->height, 2u);
    EXPECT_EQ(texture->wrapS, TextureWrap::ClampToEdge);
    EXPECT_EQ(texture->wrapT, TextureWrap::ClampToEdge);
    EXPECT_TRUE(mesh->seamCopyOf.empty());
    EXPECT_EQ(mesh->vertexCount(), 5u);
    const int a = mesh->findExtra("TEXCOORD_0");
    ASSERT_GE(a, 0);
    const ExtraAttribute& uv = mesh->extras[static_cast<size_t>(a)];
    EXPECT_EQ(uv.components, 2u);
    // v flipped to the top-left origin: vt (0.25, 0.75) of vertex 5 is (0.25, 0.25).
    EXPECT_EQ(uv.neutral, (std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0, 0.25f, 0.25f}));
}

TEST(ObjMaterials, uvSeamsSplitVerticesWithTheirDeltasAndKeepTheFileFaces) {
    testing::TempDir dir;
    writeBytes(dir / "t.png", makePng(2, 2));
    writeText(dir / "m.mtl", "newmtl skin\nmap_Kd t.png\n");
    // Vertices 2 and 3 are used with two different vt each: a seam.
    const std::string faces = "usemtl skin\nf 1/1 2/2 3/3 4/4\nf 2/5 5/6 3/7\n";
    const std::string texcoords =
        "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 0.5 0\nvt 1 0\nvt 0.75 1\n";
    writeText(dir / "m.obj", std::string("mtllib m.mtl\n") + kVertices + texcoords + faces);
    writeText(dir / "t.obj", "v 0 0 1\nv 1 0 2\nv 1 1 3\nv 0 1 4\nv 2 0 5\n" + texcoords + faces);
    std::string error;
    const std::vector<std::string> targets = {(dir / "t.obj").string()};
    const auto mesh = loadObjMorphSet(dir / "m.obj", targets, &error);
    ASSERT_TRUE(mesh) << error;
    // vt 5 = (0.5, 0) equals vt 2 in value but not in index; indices decide, as the file says.
    EXPECT_EQ(mesh->fileVertexCount(), 5u);
    ASSERT_EQ(mesh->seamCopyOf, (std::vector<uint32_t>{1, 2}));
    ASSERT_EQ(mesh->vertexCount(), 7u);
    EXPECT_EQ(mesh->neutral[5].position, mesh->neutral[1].position);
    EXPECT_EQ(mesh->neutral[6].position, mesh->neutral[2].position);
    EXPECT_EQ(mesh->targets[0].deltas.size(), 7u);
    EXPECT_EQ(mesh->targets[0].deltas[5].position, glm::vec3(0, 0, 2));
    EXPECT_EQ(mesh->targets[0].deltas[6].position, glm::vec3(0, 0, 3));
    // Drawn triangles: the quad on file vertices, the second face on the copies.
    EXPECT_EQ(mesh->triangleIndices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 5, 4, 6}));
    // The file's faces and vt corners stay as written (export).
    EXPECT_EQ(mesh->faceIndices, (std::vector<uint32_t>{0, 1, 2, 3, 1, 4, 2}));
    EXPECT_EQ(mesh->faceTexcoordIndices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6}));
    const ExtraAttribute& uv = mesh->extras[static_cast<size_t>(mesh->findExtra("TEXCOORD_0"))];
    ASSERT_EQ(uv.neutral.size(), 14u);
    EXPECT_EQ(uv.neutral[10], 0.5f);  // copy of vertex 2 with vt 5: (0.5, 1 - 0)
    EXPECT_EQ(uv.neutral[11], 1.0f);
    EXPECT_EQ(uv.neutral[12], 0.75f);  // copy of vertex 3 with vt 7: (0.75, 1 - 1)
    EXPECT_EQ(uv.neutral[13], 0.0f);
    ASSERT_EQ(mesh->materialRanges.size(), 1u);
    EXPECT_EQ(mesh->materialRanges[0].indexCount, 9u);
}

TEST(ObjMaterials, errorsNameTheFileAndLine) {
    testing::TempDir dir;
    fs::create_directories(dir / "model");
    fs::create_directories(dir / "elsewhere");
    writeText(dir / "elsewhere" / "m.mtl", "newmtl a\n");
    writeBytes(dir / "elsewhere" / "t.png", makePng(2, 2));
    const fs::path obj = dir / "model" / "m.obj";
    const auto objWith = [&](const std::string& head, const std::string& faces = "f 1 2 3\n") {
        writeText(obj, head + kVertices + faces);
    };
    objWith("mtllib missing.mtl\n");
    EXPECT_NE(loadError(obj).find(obj.string() + ":1: mtllib: "), std::string::npos);
    EXPECT_NE(loadError(obj).find("missing.mtl: cannot open"), std::string::npos) << loadError(obj);
    objWith("mtllib ../elsewhere/m.mtl\n");
    EXPECT_NE(loadError(obj).find("'..' path components are not allowed"), std::string::npos);
    objWith("mtllib " + (dir / "elsewhere" / "m.mtl").string() + "\n");
    EXPECT_NE(loadError(obj).find("absolute paths are not allowed"), std::string::npos);
    std::error_code ec;
    fs::create_symlink(dir / "elsewhere" / "m.mtl", dir / "model" / "link.mtl", ec);
    if (!ec) {
        objWith("mtllib link.mtl\n");
        EXPECT_NE(loadError(obj).find("outside the asset's folder"), std::string::npos);
    }
    writeText(dir / "model" / "m.mtl", "newmtl skin\nKd 1 0 0\n");
    objWith("mtllib m.mtl\n", "usemtl bone\nf 1 2 3\n");
    EXPECT_EQ(loadError(obj), obj.string() +
                                  ":7: usemtl 'bone' names no material of its "
                                  "mtllib files ('m.mtl')");
    writeText(dir / "model" / "m.mtl", "newmtl skin\nKd 1 0\n");
    objWith("mtllib m.mtl\n", "usemtl skin\nf 1 2 3\n");
    EXPECT_NE(loadError(obj).find("m.mtl:2: a `Kd` line needs 3 numbers"), std::string::npos)
        << loadError(obj);
    writeText(dir / "model" / "m.mtl", "newmtl skin\nmap_Kd ../elsewhere/t.png\n");
    EXPECT_NE(loadError(obj).find("m.mtl:2: map_Kd '../elsewhere/t.png': '..' path components"),
              std::string::npos)
        << loadError(obj);
    writeText(dir / "model" / "m.mtl", "newmtl skin\nmap_Kd gone.png\n");
    objWith("mtllib m.mtl\nvt 0 0\n", "usemtl skin\nf 1/1 2/1 3/1\n");
    EXPECT_NE(loadError(obj).find("m.mtl:2: map_Kd 'gone.png': "), std::string::npos)
        << loadError(obj);
    writeBytes(dir / "model" / "gone.png", truncated(makePng(4, 4), 50));
    EXPECT_NE(loadError(obj).find("m.mtl:2: map_Kd 'gone.png': truncated PNG"), std::string::npos)
        << loadError(obj);
}

}  // namespace
}  // namespace morph::io
