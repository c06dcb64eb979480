// `export` keeps texture coordinates and vertex colours: an OBJ's faces come back with their
// own `v/vt/vn` corners and its `vt` lines unchanged, and a glTF's TEXCOORD_0 and COLOR_0,
// morphed by targets that move them (one of them only the colour), are written as `vt` lines
// and `v x y z r g b` colours equal to the CPU reference, on every path.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cli/cli_gpu_support.h"
#include "core/asset.h"
#include "core/morph.h"
#include "io/gltf_loader.h"
#include "io/image_io.h"
#include "io/obj_loader.h"

namespace morph::test {
namespace {

using CliExportAttributesTest = CliGpuTest;

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The lines of `text` that start with `keyword` and a space, in order.
std::vector<std::string> linesOf(const std::string& text, const std::string& keyword) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(keyword + " ", 0) == 0) {
            lines.push_back(line);
        }
    }
    return lines;
}

// A 2x2 grid pose of 9 vertices lifted by `lift` * i along z, after `head` (mtllib/usemtl
// lines or nothing): the `vt` indices differ from the `v` indices, and one face has none.
std::string gridPose(float lift, const std::string& head = "") {
    std::string text = head;
    for (int i = 0; i < 9; ++i) {
        text += "v " + std::to_string(i % 3) + " " + std::to_string(i / 3) + " " +
                std::to_string(lift * static_cast<float>(i)) + "\n";
    }
    for (int i = 0; i < 9; ++i) {
        text += "vn 0 0 1\n";
    }
    return text +
           "vt 0 0\nvt 0.5 0\nvt 1 0\nvt 0 0.5\nvt 0.5 0.5\nvt 1 0.5\nvt 0 1\nvt 0.5 1\nvt 1 1\n"
           "f 1/9/1 2/8/2 5/5/5 4/6/4\n"
           "f 2/7/2 3/1/3 6/2/6 5/3/5\n"
           "f 4//4 5//5 8//8 7//7\n"
           "f 5/4/5 6/4/6 9/4/9 8/4/8\n";
}

TEST_F(CliExportAttributesTest, objTextureCoordinatesRoundTripTheirCorners) {
    // A 2x2 grid: the `vt` indices differ from the `v` indices, one face has none.
    const fs::path neutral = mDir / "grid_neutral.obj";
    const fs::path target = mDir / "grid_lifted.obj";
    std::ofstream(neutral) << gridPose(0.0f);
    std::ofstream(target) << gridPose(0.25f);
    for (const char* path : {"vertex", "compute", "cpu"}) {
        SCOPED_TRACE(path);
        const fs::path out = mDir / (std::string(path) + ".obj");
        const RunResult r =
            run({"--validation", "export", neutral.string(), "--target", target.string(),
                 "--weights", "0.5", "--path", path, "--out", out.string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::string written = readText(out);
        EXPECT_EQ(linesOf(written, "f"), linesOf(gridPose(0.0f), "f")) << written;
        EXPECT_EQ(linesOf(written, "vt"), linesOf(gridPose(0.0f), "vt")) << written;
    }
}

TEST_F(CliExportAttributesTest, objTexturedMaterialSplitAtSeamsExportsTheFileAsItWas) {
    // The grid above with a map_Kd material: vertex 5 has vt 5, 3 and 4 and vertex 2 has vt 8
    // and 7, so drawing splits them, and export must still write the file's 9 vertices and its
    // faces, exactly as without the material.
    // A 2 x 2 PNG of (255, 128, 0, 255) pixels, written by the project's own encoder.
    Image image;
    image.width = 2;
    image.height = 2;
    image.rgba = {255, 128, 0, 255, 255, 128, 0, 255, 255, 128, 0, 255, 255, 128, 0, 255};
    std::string error;
    ASSERT_TRUE(io::writePng(mDir / "albedo.png", image, &error)) << error;
    std::ofstream(mDir / "grid.mtl") << "newmtl painted\nKd 1 1 1\nmap_Kd albedo.png\n";
    const fs::path plain = mDir / "plain_neutral.obj";
    const fs::path textured = mDir / "textured_neutral.obj";
    const fs::path target = mDir / "textured_lifted.obj";
    std::ofstream(plain) << gridPose(0.0f);
    std::ofstream(textured) << gridPose(0.0f, "mtllib grid.mtl\nusemtl painted\n");
    std::ofstream(target) << gridPose(0.25f);
    const auto mesh = io::loadObjMorphSet(textured, {}, &error);
    ASSERT_TRUE(mesh) << error;
    ASSERT_FALSE(mesh->seamCopyOf.empty()) << "the test needs a seam";
    for (const char* path : {"vertex", "compute", "cpu"}) {
        SCOPED_TRACE(path);
        std::string written[2];
        for (int t = 0; t < 2; ++t) {
            const fs::path out = mDir / (std::string(path) + std::to_string(t) + ".obj");
            const RunResult r =
                run({"--validation", "export", (t == 0 ? plain : textured).string(), "--target",
                     target.string(), "--weights", "0.5", "--path", path, "--out", out.string()});
            ASSERT_EQ(r.exitCode, 0) << r.err;
            written[t] = readText(out);
        }
        for (const char* keyword : {"v", "vn", "vt", "f"}) {
            EXPECT_EQ(linesOf(written[1], keyword), linesOf(written[0], keyword)) << keyword;
        }
        EXPECT_EQ(linesOf(written[1], "v").size(), 9u);
        EXPECT_EQ(linesOf(written[1], "f"), linesOf(gridPose(0.0f), "f"));
    }
    const RunResult info = run({"info", textured.string(), "--target", target.string()});
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("mesh: 9 vertices"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("instance 0: 9 vertices"), std::string::npos) << info.out;
    EXPECT_NE(
        info.out.find("    material 0 'painted': OPAQUE, double-sided, base colour (1, 1, 1, 1), "
                      "texture 2 x 2\n"),
        std::string::npos)
        << info.out;
}

// A little-endian float blob for a glTF buffer.
void appendFloats(std::vector<uint8_t>& bytes, const std::vector<float>& values) {
    for (float value : values) {
        const auto* raw = reinterpret_cast<const uint8_t*>(&value);
        bytes.insert(bytes.end(), raw, raw + sizeof(float));
    }
}

TEST_F(CliExportAttributesTest, gltfTexcoordsAndColoursAreMorphedLikeTheCpuReference) {
    // Two non-indexed triangles. Target 0 moves POSITION and TEXCOORD_0, target 1 only COLOR_0
    // (a VEC3 delta on an RGBA colour), with deltas that push colours past 1 to reach the clamp.
    const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<float> texcoords = {0, 0, 1, 0, 0, 1, 1, 0, 1, 1, 0, 1};
    const std::vector<float> colors = {1,    0,    0,    1, 0,    1,    0,    1, 0, 0, 1, 1,
                                       0.5f, 0.5f, 0.5f, 1, 0.2f, 0.4f, 0.6f, 1, 1, 1, 1, 1};
    const std::vector<float> targetPositions = {0, 0, 0.5f,  0, 0, 0.25f, 0, 0, 0,
                                                0, 0, 0.25f, 0, 0, 0.5f,  0, 0, 0};
    const std::vector<float> targetTexcoords = {0.125f, 0, 0, 0.25f, 0.5f,    0.5f,
                                                0.25f,  0, 0, 0,     -0.125f, 0.375f};
    const std::vector<float> targetColors = {-0.5f, 0.5f,  0,     0,    0,      0.75f,
                                             0.25f, 0.25f, 0.25f, 0.5f, -0.25f, 0,
                                             0.1f,  0.2f,  0.3f,  0.5f, 0.5f,   0.5f};
    std::vector<uint8_t> bytes;
    std::string views;
    std::string accessors;
    int index = 0;
    for (const auto& [values, type, count] : {std::tuple{&positions, "VEC3", 6},
                                              {&normals, "VEC3", 6},
                                              {&texcoords, "VEC2", 6},
                                              {&colors, "VEC4", 6},
                                              {&targetPositions, "VEC3", 6},
                                              {&targetTexcoords, "VEC2", 6},
                                              {&targetColors, "VEC3", 6}}) {
        const size_t offset = bytes.size();
        appendFloats(bytes, *values);
        views += std::string(index ? "," : "") + R"({"buffer":0,"byteOffset":)" +
                 std::to_string(offset) + R"(,"byteLength":)" + std::to_string(values->size() * 4) +
                 "}";
        accessors += std::string(index ? "," : "") + R"({"bufferView":)" + std::to_string(index) +
                     R"(,"componentType":5126,"count":)" + std::to_string(count) + R"(,"type":")" +
                     type + "\"" + (index == 0 ? R"(,"min":[0,0,0],"max":[1,1,0])" : "") + "}";
        ++index;
    }
    const fs::path bin = mDir / "attributes.bin";
    std::ofstream(bin, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
    const fs::path gltf = mDir / "attributes.gltf";
    std::ofstream(gltf) << R"({"asset":{"version":"2.0"},"buffers":[{"uri":"attributes.bin",)"
                        << R"("byteLength":)" << bytes.size() << "}],\"bufferViews\":[" << views
                        << "],\"accessors\":[" << accessors << R"(],"meshes":[{"primitives":[{)"
                        << R"("attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2,"COLOR_0":3},)"
                        << R"("targets":[{"POSITION":4,"TEXCOORD_0":5},{"COLOR_0":6}]}]}],)"
                        << R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})";

    std::string error;
    const std::optional<Asset> asset = io::loadGltf(gltf, &error);
    ASSERT_TRUE(asset) << error;
    const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
    const std::vector<float> weights = {0.75f, 1.5f};
    std::vector<float> expected(extraAttributeOffsets(mesh).back());
    blendExtraAttributes(mesh, weights.data(), weights.size(), expected.data());
    const std::vector<size_t> offsets = extraAttributeOffsets(mesh);
    const int texcoord = mesh.findExtra("TEXCOORD_0");
    const int color = mesh.findExtra("COLOR_0");
    ASSERT_GE(texcoord, 0);
    ASSERT_GE(color, 0);
    bool clamped = false;
    for (const char* path : {"vertex", "compute", "cpu"}) {
        SCOPED_TRACE(path);
        const fs::path out = mDir / (std::string(path) + ".obj");
        const RunResult r = run({"--validation", "export", gltf.string(), "--weights", "0.75,1.5",
                                 "--path", path, "--out", out.string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::optional<Mesh> written = io::loadObj(out, &error);
        ASSERT_TRUE(written) << error;
        ASSERT_EQ(written->texcoords.size(), 6u);
        ASSERT_EQ(written->colors.size(), 6u);
        // Corner i's vt is its vertex's.
        EXPECT_EQ(written->faceTexcoordIndices, written->faceIndices);
        for (size_t v = 0; v < 6; ++v) {
            const float* uv = &expected[offsets[static_cast<size_t>(texcoord)] + 2 * v];
            // OBJ's v runs up from the bottom, glTF's down from the top.
            EXPECT_NEAR(written->texcoords[v].x, uv[0], 1e-6f) << "vertex " << v;
            EXPECT_NEAR(written->texcoords[v].y, 1.0f - uv[1], 1e-6f) << "vertex " << v;
            const float* rgba = &expected[offsets[static_cast<size_t>(color)] + 4 * v];
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(written->colors[v][c], rgba[c], 1e-6f) << "vertex " << v;
                clamped = clamped || rgba[c] == 1.0f || rgba[c] == 0.0f;
            }
        }
        // The target moved them: the written values are not the neutral's.
        EXPECT_NE(written->texcoords[0].x, texcoords[0]);
        EXPECT_NE(written->colors[0].y, colors[1]);
    }
    EXPECT_TRUE(clamped);
}

}  // namespace
}  // namespace morph::test
