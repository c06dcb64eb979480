// Tests of the glTF loader on small files built here (JSON with base64 data: URIs, external .bin
// files, hand-made GLBs), with expected values worked out by hand from the glTF 2.0 spec: external
// buffers and the sandbox that keeps them inside the asset's folder (io/gltf/resources.cpp).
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

TEST(GltfFiles, externalBufferNextToTheFile) {
    Blob blob = triangleBlob();
    const fs::path dir = freshDir("external");
    fs::create_directories(dir / "sub dir");
    writeBytes(dir / "sub dir" / "geometry.bin", blob.bytes());
    Doc doc = triangleDoc();
    doc.uri = "sub%20dir/geometry.bin";  // percent-encoded, as URIs are (RFC 3986)
    writeText(dir / "model.gltf", doc.render(blob));
    std::string error;
    const auto asset = loadGltf(dir / "model.gltf", &error);
    ASSERT_TRUE(asset) << error;
    expectVec3(asset->meshes[0].primitives[0].mesh.neutral[1].position, 1, 0, 0);
}

TEST(GltfFiles, externalResourceLimit) {
    // A 4096-byte .bin with a small limit that the JSON itself fits under.
    Blob blob;
    for (int i = 0; i < 1024; ++i) {
        blob.put(kFloat, 0.0);
    }
    const fs::path dir = freshDir("resource_limit");
    writeBytes(dir / "big.bin", blob.bytes());
    Doc doc = triangleDoc();
    doc.uri = "big.bin";
    writeText(dir / "model.gltf", doc.render(blob));
    GltfLimits limits;
    limits.maxFileBytes = 2048;
    std::string error;
    EXPECT_FALSE(loadGltf(dir / "model.gltf", &error, limits));
    EXPECT_NE(error.find("external resource 'big.bin' is 4096 bytes, more than the limit of 2048"),
              std::string::npos)
        << error;
}

TEST(GltfFiles, resourcesOutsideTheFolderAreRefused) {
    Blob blob = triangleBlob();
    const fs::path base = freshDir("escape");
    const fs::path assetDir = base / "asset";
    const fs::path outside = base / "outside";
    fs::create_directories(assetDir);
    fs::create_directories(outside);
    // The files exist, so only the policy can stop them.
    writeBytes(base / "secret.bin", blob.bytes());
    writeBytes(outside / "secret.bin", blob.bytes());
    writeBytes(assetDir / "inside.bin", blob.bytes());
    std::error_code ec;
    fs::create_symlink(outside / "secret.bin", assetDir / "link.bin", ec);
    const bool haveFileLink = !ec;
    fs::create_directory_symlink(outside, assetDir / "linkdir", ec);
    const bool haveDirLink = !ec;

    struct Case {
        std::string uri;
        std::string expected;
    };
    std::vector<Case> cases = {
        {"../secret.bin", "'..' path components are not allowed"},
        {"sub/../inside.bin", "'..' path components are not allowed"},
        {"%2e%2e/secret.bin", "'..' path components are not allowed"},
        {"..\\\\secret.bin", "'..' path components are not allowed"},
        {(outside / "secret.bin").string(), "absolute paths are not allowed"},
        {"file://" + (outside / "secret.bin").string(), "file: URIs are not allowed"},
        {"FILE:secret.bin", "file: URIs are not allowed"},
        {"http://example.com/secret.bin", "only relative paths and base64 data: URIs"},
    };
    if (haveFileLink) {
        cases.push_back({"link.bin", "outside the asset's folder"});
    }
    if (haveDirLink) {
        cases.push_back({"linkdir/secret.bin", "outside the asset's folder"});
    }
    for (const Case& c : cases) {
        SCOPED_TRACE(c.uri);
        Doc doc = triangleDoc();
        doc.uri = c.uri;
        writeText(assetDir / "model.gltf", doc.render(blob));
        std::string error;
        EXPECT_FALSE(loadGltf(assetDir / "model.gltf", &error));
        EXPECT_NE(error.find(c.expected), std::string::npos) << error;
        EXPECT_EQ(error.rfind((assetDir / "model.gltf").string() + ": external resource ", 0), 0u)
            << error;
    }

    // The same file through a path inside the folder is fine.
    Doc doc = triangleDoc();
    doc.uri = "inside.bin";
    writeText(assetDir / "model.gltf", doc.render(blob));
    std::string error;
    EXPECT_TRUE(loadGltf(assetDir / "model.gltf", &error)) << error;

    // A relative path to the asset works from any working directory: the working directory is
    // never searched.
    doc.uri = "only_in_cwd.bin";
    writeText(assetDir / "model.gltf", doc.render(blob));
    const fs::path cwd = fs::current_path();
    fs::current_path(outside);
    writeBytes(outside / "only_in_cwd.bin", blob.bytes());
    EXPECT_FALSE(loadGltf(assetDir / "model.gltf", &error));
    fs::current_path(cwd);
    EXPECT_NE(error.find("only_in_cwd.bin"), std::string::npos) << error;
}

}  // namespace
}  // namespace morph::io
