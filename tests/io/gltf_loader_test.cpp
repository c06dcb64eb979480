// Tests of the glTF loader on small files built here (JSON with base64 data: URIs, external .bin
// files, hand-made GLBs), with expected values worked out by hand from the glTF 2.0 spec: what the
// entry decides: required extensions, GLB files and one-line errors (io/gltf_loader.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "io/gltf_builder.h"
#include "io/gltf_loader.h"

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, makeGlb, loadDoc, ...

TEST(GltfExtensions, requiredExtensions) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    std::string error;
    for (const char* name :
         {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_texture_basisu"}) {
        doc.more = std::string(R"(, "extensionsUsed": [")") + name +
                   R"("], "extensionsRequired": [")" + name + "\"]";
        const fs::path path = testRoot() / "ext" / "model.gltf";
        EXPECT_FALSE(loadDoc("ext", doc, blob, &error));
        EXPECT_EQ(error,
                  path.string() + ": requires extension " + name + ", which vkmorph cannot decode");
    }

    doc.more = R"(, "extensionsUsed": ["KHR_mesh_quantization", "KHR_materials_emissive_strength",
                   "KHR_texture_transform", "KHR_lights_punctual"],
                  "extensionsRequired": ["KHR_mesh_quantization",
                   "KHR_materials_emissive_strength", "KHR_texture_transform"])";
    auto asset = loadDoc("ext", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(asset->extensionsUsed.size(), 4u);
    EXPECT_EQ(asset->extensionsRequired,
              (std::vector<std::string>{"KHR_mesh_quantization", "KHR_materials_emissive_strength",
                                        "KHR_texture_transform"}));
    EXPECT_EQ(asset->warnings.size(), 2u) << allWarnings(*asset);
    EXPECT_TRUE(hasWarning(*asset, "KHR_materials_emissive_strength"));
    EXPECT_TRUE(hasWarning(*asset, "KHR_texture_transform"));

    // Draco used but not required: the file carries uncompressed data too.
    doc.more = R"(, "extensionsUsed": ["KHR_draco_mesh_compression"])";
    asset = loadDoc("ext", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "KHR_draco_mesh_compression")) << allWarnings(*asset);
}

// Skins are read (tests/io/gltf_skins_test.cpp); a camera on a mesh node is loaded, not warned
// about.
TEST(GltfExtensions, camerasAreLoaded) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0, "camera": 0}])";
    doc.more =
        R"(, "cameras": [{"type": "perspective", "perspective": {"yfov": 1, "znear": 0.1}}])";
    std::string error;
    const auto asset = loadDoc("cameras", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(asset->warnings.empty()) << allWarnings(*asset);
    ASSERT_EQ(asset->cameras.size(), 1u);
    EXPECT_FALSE(asset->cameras[0].orthographic);
    EXPECT_DOUBLE_EQ(asset->cameras[0].yfov, 1.0);
    EXPECT_DOUBLE_EQ(asset->cameras[0].znear, 0.1);
    EXPECT_FALSE(asset->cameras[0].zfar.has_value());  // absent: an infinite projection
    EXPECT_EQ(asset->nodes[0].camera, 0);
}

TEST(GltfCameras, orthographicCameraKeepsItsVolume) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0}, {"camera": 0, "translation": [0, 0, 5]}])";
    doc.more = R"(, "cameras": [{"type": "orthographic",
                   "orthographic": {"xmag": 2, "ymag": 1.5, "znear": 0, "zfar": 10}}])";
    std::string error;
    const auto asset = loadDoc("ortho", doc, blob, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->cameras.size(), 1u);
    EXPECT_TRUE(asset->cameras[0].orthographic);
    EXPECT_DOUBLE_EQ(asset->cameras[0].xmag, 2.0);
    EXPECT_DOUBLE_EQ(asset->cameras[0].ymag, 1.5);
    EXPECT_EQ(asset->cameras[0].zfar, std::optional<double>(10.0));
}

TEST(GltfCameras, badCamerasAreErrorsThatNameTheField) {
    const std::pair<const char*, const char*> cases[] = {
        {R"({"type": "perspective", "perspective": {"yfov": 0, "znear": 0.1}})",
         "cameras[0].perspective.yfov"},
        {R"({"type": "perspective", "perspective": {"yfov": 4, "znear": 0.1}})",
         "cameras[0].perspective.yfov"},
        {R"({"type": "perspective", "perspective": {"yfov": 1, "znear": 1, "zfar": 0.5}})",
         "cameras[0].perspective.zfar"},
        {R"({"type": "orthographic", "orthographic": {"xmag": 0, "ymag": 1, "znear": 0,
             "zfar": 1}})",
         "cameras[0].orthographic.xmag"},
        {R"({"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 2,
             "zfar": 1}})",
         "cameras[0].orthographic.zfar"},
    };
    for (const auto& [camera, field] : cases) {
        SCOPED_TRACE(camera);
        Blob blob = triangleBlob();
        Doc doc = triangleDoc();
        doc.nodes = R"([{"mesh": 0, "camera": 0}])";
        doc.more = std::string(R"(, "cameras": [)") + camera + "]";
        std::string error;
        EXPECT_FALSE(loadDoc("badcam", doc, blob, &error));
        EXPECT_NE(error.find(field), std::string::npos) << error;
    }
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    doc.nodes = R"([{"mesh": 0, "camera": 3}])";
    std::string error;
    EXPECT_FALSE(loadDoc("nocam", doc, blob, &error));
    EXPECT_NE(error.find("camera 3 does not exist"), std::string::npos) << error;
}

// ---------------------------------------------------------------------------------------------
// Files and GLB.

TEST(GltfFiles, loadsGlb) {
    Blob blob;
    blob.floats({0, 0, 0, 2, 0, 0, 0, 2, 0});
    blob.ints(kUnsignedShort, {0, 1, 2});
    Doc doc = triangleDoc();
    doc.glb = true;
    doc.bufferViews =
        std::string("[") + kTriangleView + R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 6}])";
    doc.accessors = std::string("[") + kTriangleAccessor +
                    R"(, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}])";
    doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
    const std::vector<uint8_t> glb = makeGlb(doc.render(blob), blob.bytes());
    const fs::path dir = freshDir("glb");
    std::string error;
    // The magic decides, not the extension.
    for (const char* name : {"model.glb", "misnamed.gltf"}) {
        writeBytes(dir / name, glb);
        const auto asset = loadGltf(dir / name, &error);
        ASSERT_TRUE(asset) << error;
        const MorphMesh& mesh = asset->meshes[0].primitives[0].mesh;
        expectVec3(mesh.neutral[1].position, 2, 0, 0);
        expectVec3(mesh.neutral[2].position, 0, 2, 0);
        EXPECT_EQ(mesh.triangleIndices, (std::vector<uint32_t>{0, 1, 2}));
    }

    // A truncated GLB (its header's length says more than the file has).
    std::vector<uint8_t> truncated(glb.begin(), glb.end() - 8);
    writeBytes(dir / "truncated.glb", truncated);
    EXPECT_FALSE(loadGltf(dir / "truncated.glb", &error));
    EXPECT_EQ(error.rfind((dir / "truncated.glb").string() + ": ", 0), 0u) << error;

    // Version 1 is glTF 1.0's binary container, not GLB 2.
    std::vector<uint8_t> version1 = glb;
    version1[4] = 1;
    writeBytes(dir / "v1.glb", version1);
    EXPECT_FALSE(loadGltf(dir / "v1.glb", &error));
    EXPECT_EQ(error, (dir / "v1.glb").string() +
                         ": GLB header: GLB_INVALID_VERSION: container version 1 is not 2");
}

TEST(GltfFiles, errorsAreOneLineAndNameTheFile) {
    const fs::path dir = freshDir("errors");
    std::string error;
    EXPECT_FALSE(loadGltf(dir / "missing.gltf", &error));
    EXPECT_EQ(error.rfind((dir / "missing.gltf").string() + ": ", 0), 0u) << error;

    writeText(dir / "bad.gltf", "{\"asset\": {\"version\": \"2.0\"},\n\"nodes\": [ oops ]\n}");
    EXPECT_FALSE(loadGltf(dir / "bad.gltf", &error));
    EXPECT_EQ(error.rfind((dir / "bad.gltf").string() + ": ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;

    writeText(dir / "empty.gltf", "");
    EXPECT_FALSE(loadGltf(dir / "empty.gltf", &error));
    EXPECT_NE(error.find("is empty"), std::string::npos) << error;
}

// ---------------------------------------------------------------------------------------------
// Asset and extensions.

TEST(GltfAssetRules, versionsAndExtensions) {
    Blob blob = triangleBlob();
    Doc doc = triangleDoc();
    const fs::path path = freshDir("version") / "model.gltf";
    writeText(path, replaceAll(doc.render(blob), R"("version": "2.0")", R"("version": "3.0")"));
    std::string error;
    EXPECT_FALSE(loadGltf(path, &error));
    EXPECT_NE(error.find("asset.version: UNKNOWN_ASSET_MAJOR_VERSION"), std::string::npos) << error;

    const std::string minVersion = replaceAll(doc.render(blob), R"("version": "2.0")",
                                              R"("version": "2.0", "minVersion": "2.1")");
    writeText(path, minVersion);
    auto asset = loadGltf(path, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_TRUE(hasWarning(*asset, "asset.minVersion: ASSET_MIN_VERSION_GREATER_THAN_VERSION"))
        << allWarnings(*asset);

    doc.more = R"(, "extensionsRequired": ["KHR_mesh_quantization"])";
    expectRecoverable(doc, blob, "extensionsRequired: UNUSED_EXTENSION_REQUIRED");
}

TEST(GltfStrict, cleanFilesLoadUnderStrict) {
    GltfLimits strict;
    strict.strict = true;
    std::string error;
    EXPECT_TRUE(loadDoc("strict", triangleDoc(), triangleBlob(), &error, strict)) << error;
}

}  // namespace
}  // namespace morph::io
