// Tests of glTF materials (io/gltf/materials.cpp): the metallic-roughness factors, alpha modes,
// samplers, and base colour images from external files (through the buffers' sandbox), data:
// URIs and GLB buffer views, with every refusal a one-line error naming the image.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "io/gltf_builder.h"
#include "io/gltf_loader.h"
#include "test_data.h"
#include "texture_images.h"

namespace morph::io {
namespace {

using namespace gltf_test;
using namespace texture_test;

// One triangle with TEXCOORD_0 (views 0 and 1), drawn with material 0 unless `material` is
// empty; `images`, `textures`, `samplers` and `materials` are the JSON arrays.
struct TexturedDoc {
    std::string images = "[]";
    std::string textures = R"([{"source": 0}])";
    std::string samplers = "[]";
    std::string materials = R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])";
    std::string material = R"(, "material": 0)";
    bool glb = false;
    std::vector<uint8_t> embedded;  // appended to the buffer as bufferView 2

    Blob blob() const {
        Blob b = triangleBlob();
        b.floats({0, 0, 1, 0, 0, 1});
        for (uint8_t byte : embedded) {
            b.put(kUnsignedByte, byte);
        }
        return b;
    }

    Doc doc() const {
        Doc d;
        d.glb = glb;
        d.bufferViews = std::string("[") + kTriangleView +
                        R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 24})";
        if (!embedded.empty()) {
            d.bufferViews += R"(, {"buffer": 0, "byteOffset": 60, "byteLength": )" +
                             std::to_string(embedded.size()) + "}";
        }
        d.bufferViews += "]";
        d.accessors = std::string("[") + kTriangleAccessor +
                      R"(, {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}])";
        d.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1})" +
                   material + "}]}]";
        d.more = ", \"images\": " + images + ", \"textures\": " + textures +
                 ", \"samplers\": " + samplers + ", \"materials\": " + materials;
        return d;
    }
};

std::string imageUri(const std::string& uri) {
    return R"([{"uri": ")" + uri + "\"}]";
}

// Writes the document as <dir>/model.gltf (or .glb) and loads it.
std::optional<Asset> loadTextured(const fs::path& dir, const TexturedDoc& t, std::string* error) {
    const Doc doc = t.doc();
    const Blob blob = t.blob();
    fs::path path = dir / (t.glb ? "model.glb" : "model.gltf");
    if (t.glb) {
        writeBytes(path, makeGlb(doc.render(blob), blob.bytes()));
    } else {
        writeText(path, doc.render(blob));
    }
    return loadGltf(path, error);
}

const Material& firstMaterial(const Asset& asset) {
    return asset.meshes.at(0).primitives.at(0).mesh.materials.at(0);
}

// Loads and expects a one-line error containing `expected`, after the file's name.
void expectTexturedFatal(const fs::path& dir, const TexturedDoc& t, const std::string& expected) {
    std::string error;
    EXPECT_FALSE(loadTextured(dir, t, &error)) << "loaded; expected: " << expected;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
    EXPECT_EQ(error.rfind((dir / (t.glb ? "model.glb" : "model.gltf")).string() + ": ", 0), 0u)
        << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(GltfMaterials, morphPrimitivesTestHasRedAndGreenWithTheSharedJpeg) {
    std::string error;
    const auto asset =
        loadGltf(test::khronosSample("MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf"), &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->meshes.size(), 1u);
    ASSERT_EQ(asset->meshes[0].primitives.size(), 2u);
    const char* names[] = {"red", "green"};
    const glm::vec4 colours[] = {{1, 0, 0, 1}, {0, 1, 0, 1}};
    for (size_t p = 0; p < 2; ++p) {
        SCOPED_TRACE(p);
        const MorphMesh& mesh = asset->meshes[0].primitives[p].mesh;
        ASSERT_EQ(mesh.materials.size(), 1u);
        const Material& m = mesh.materials[0];
        EXPECT_EQ(m.name, names[p]);
        EXPECT_EQ(m.baseColorFactor, colours[p]);
        EXPECT_EQ(m.metallicFactor, 0.0f);
        EXPECT_EQ(m.roughnessFactor, 1.0f);
        EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
        EXPECT_FALSE(m.doubleSided);
        ASSERT_TRUE(m.baseColorTexture);
        ASSERT_TRUE(m.baseColorTexture->image);
        EXPECT_EQ(m.baseColorTexture->image->width, 512u);
        EXPECT_EQ(m.baseColorTexture->image->height, 512u);
        EXPECT_EQ(m.baseColorTexture->image->rgba.size(), 512u * 512u * 4u);
        EXPECT_EQ(m.baseColorTexture->wrapS, TextureWrap::Repeat);
        EXPECT_FALSE(m.baseColorTexture->nearestMinification);  // 9729 LINEAR
        ASSERT_EQ(mesh.materialRanges.size(), 1u);
        EXPECT_EQ(mesh.materialRanges[0].firstIndex, 0u);
        EXPECT_EQ(mesh.materialRanges[0].indexCount, mesh.triangleIndices.size());
        EXPECT_EQ(mesh.materialRanges[0].material, 0u);
    }
    // One image, decoded once, shared by both materials.
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.materials[0].baseColorTexture->image.get(),
              asset->meshes[0].primitives[1].mesh.materials[0].baseColorTexture->image.get());
}

TEST(GltfMaterials, primitiveWithoutMaterialGetsTheSpecDefault) {
    TexturedDoc t;
    t.material.clear();
    t.materials = "[]";
    t.textures = "[]";
    std::string error;
    const auto asset = loadTextured(freshDir("default"), t, &error);
    ASSERT_TRUE(asset) << error;
    const Material& m = firstMaterial(*asset);
    EXPECT_EQ(m.baseColorFactor, glm::vec4(1.0f));
    EXPECT_EQ(m.metallicFactor, 1.0f);
    EXPECT_EQ(m.roughnessFactor, 1.0f);
    EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
    EXPECT_FALSE(m.doubleSided);
    EXPECT_FALSE(m.baseColorTexture);
    ASSERT_EQ(asset->meshes[0].primitives[0].mesh.materialRanges.size(), 1u);
    EXPECT_EQ(asset->meshes[0].primitives[0].mesh.materialRanges[0].indexCount, 3u);
}

TEST(GltfMaterials, factorsAlphaModesAndDoubleSided) {
    TexturedDoc t;
    t.textures = "[]";
    t.materials = R"([{"name": "glass", "alphaMode": "MASK", "alphaCutoff": 0.25,
        "doubleSided": true, "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 0.75],
        "metallicFactor": 0.125, "roughnessFactor": 0.375}}])";
    std::string error;
    auto asset = loadTextured(freshDir("factors"), t, &error);
    ASSERT_TRUE(asset) << error;
    const Material& m = firstMaterial(*asset);
    EXPECT_EQ(m.name, "glass");
    EXPECT_EQ(m.baseColorFactor, glm::vec4(0.5f, 0.25f, 1.0f, 0.75f));
    EXPECT_EQ(m.metallicFactor, 0.125f);
    EXPECT_EQ(m.roughnessFactor, 0.375f);
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_EQ(m.alphaCutoff, 0.25f);
    EXPECT_TRUE(m.doubleSided);
    t.materials = R"([{"alphaMode": "BLEND"}])";
    asset = loadTextured(freshDir("blend"), t, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_EQ(firstMaterial(*asset).alphaMode, AlphaMode::Blend);
}

TEST(GltfMaterials, externalPngImageIsDecoded) {
    const fs::path dir = freshDir("external");
    fs::create_directories(dir / "tex dir");
    writeBytes(dir / "tex dir" / "albedo.png", makePng(4, 2));
    TexturedDoc t;
    t.images = imageUri("tex%20dir/albedo.png");
    std::string error;
    const auto asset = loadTextured(dir, t, &error);
    ASSERT_TRUE(asset) << error;
    const Material& m = firstMaterial(*asset);
    ASSERT_TRUE(m.baseColorTexture && m.baseColorTexture->image);
    EXPECT_EQ(m.baseColorTexture->image->width, 4u);
    EXPECT_EQ(m.baseColorTexture->image->height, 2u);
    EXPECT_EQ(m.baseColorTexture->image->rgba[4], 16);  // pixel (1, 0) is red 16
}

TEST(GltfMaterials, dataUriImageIsDecoded) {
    TexturedDoc t;
    t.images = R"([{"uri": "data:image/png;base64,)" + gltf_writer::base64(makePng(3, 3)) + "\"}]";
    std::string error;
    const auto asset = loadTextured(freshDir("data_uri"), t, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_TRUE(firstMaterial(*asset).baseColorTexture);
    EXPECT_EQ(firstMaterial(*asset).baseColorTexture->image->width, 3u);
}

TEST(GltfMaterials, glbBufferViewImageIsDecoded) {
    TexturedDoc t;
    t.glb = true;
    t.embedded = bundledJpeg();
    t.images = R"([{"bufferView": 2, "mimeType": "image/jpeg"}])";
    std::string error;
    const auto asset = loadTextured(freshDir("glb"), t, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_TRUE(firstMaterial(*asset).baseColorTexture);
    EXPECT_EQ(firstMaterial(*asset).baseColorTexture->image->width, 512u);
    EXPECT_EQ(firstMaterial(*asset).baseColorTexture->image->rgba.size(), 512u * 512u * 4u);
}

TEST(GltfMaterials, samplerModes) {
    TexturedDoc t;
    t.images = R"([{"uri": "data:image/png;base64,)" + gltf_writer::base64(makePng(2, 2)) + "\"}]";
    t.textures = R"([{"source": 0, "sampler": 0}])";
    t.samplers = R"([{"wrapS": 33071, "wrapT": 33648, "magFilter": 9728, "minFilter": 9986}])";
    std::string error;
    auto asset = loadTextured(freshDir("sampler"), t, &error);
    ASSERT_TRUE(asset) << error;
    const Texture& texture = *firstMaterial(*asset).baseColorTexture;
    EXPECT_EQ(texture.wrapS, TextureWrap::ClampToEdge);
    EXPECT_EQ(texture.wrapT, TextureWrap::MirroredRepeat);
    EXPECT_TRUE(texture.nearestMagnification);
    EXPECT_TRUE(texture.nearestMinification);  // NEAREST_MIPMAP_LINEAR
    t.samplers = R"([{"wrapS": 10497, "magFilter": 9729, "minFilter": 9985}])";
    asset = loadTextured(freshDir("sampler2"), t, &error);
    ASSERT_TRUE(asset) << error;
    const Texture& linear = *firstMaterial(*asset).baseColorTexture;
    EXPECT_EQ(linear.wrapS, TextureWrap::Repeat);
    EXPECT_EQ(linear.wrapT, TextureWrap::Repeat);
    EXPECT_FALSE(linear.nearestMagnification);
    EXPECT_FALSE(linear.nearestMinification);  // LINEAR_MIPMAP_NEAREST
}

TEST(GltfMaterials, texCoordOtherThanZeroIsAWarningAndTheTextureIgnored) {
    TexturedDoc t;
    t.images = imageUri("never_read.png");  // not decoded, so it need not exist
    t.materials =
        R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1}}}])";
    std::string error;
    const auto asset = loadTextured(freshDir("texcoord1"), t, &error);
    ASSERT_TRUE(asset) << error;
    EXPECT_FALSE(firstMaterial(*asset).baseColorTexture);
    EXPECT_TRUE(hasWarning(*asset, "baseColorTexture uses TEXCOORD_1")) << allWarnings(*asset);
}

TEST(GltfMaterials, imagesNoDrawnPrimitiveUsesAreNotDecoded) {
    TexturedDoc t;
    t.images = imageUri("corrupt.png");
    t.material.clear();  // the material exists, no primitive uses it
    const fs::path dir = freshDir("unused");
    writeBytes(dir / "corrupt.png", truncated(makePng(4, 4), 30));
    std::string error;
    EXPECT_TRUE(loadTextured(dir, t, &error)) << error;
}

TEST(GltfMaterials, sandboxRefusesImagesOutsideTheFolder) {
    const fs::path base = freshDir("escape");
    const fs::path assetDir = base / "asset";
    const fs::path outside = base / "outside";
    fs::create_directories(assetDir);
    fs::create_directories(outside);
    writeBytes(base / "secret.png", makePng(2, 2));
    writeBytes(outside / "secret.png", makePng(2, 2));
    std::vector<std::pair<std::string, std::string>> cases = {
        {"../secret.png", "'..' path components are not allowed"},
        {(outside / "secret.png").string(), "absolute paths are not allowed"},
        {"file://" + (outside / "secret.png").string(), "file: URIs are not allowed"},
    };
    std::error_code ec;
    fs::create_symlink(outside / "secret.png", assetDir / "link.png", ec);
    if (!ec) {
        cases.push_back({"link.png", "outside the asset's folder"});
    }
    for (const auto& [uri, expected] : cases) {
        SCOPED_TRACE(uri);
        TexturedDoc t;
        t.images = imageUri(uri);
        expectTexturedFatal(assetDir, t, "image 0 (");
        expectTexturedFatal(assetDir, t, expected);
    }
}

TEST(GltfMaterials, missingCorruptTruncatedAndOversizeImagesAreErrors) {
    const fs::path dir = freshDir("broken");
    const std::vector<uint8_t> png = makePng(8, 8);
    std::vector<uint8_t> corruptPng = png;
    corruptPng[corruptPng.size() - 20] ^= 0x55;
    const std::vector<uint8_t> jpeg = bundledJpeg();
    std::vector<uint8_t> corruptJpeg(jpeg.begin(), jpeg.begin() + 4);
    corruptJpeg.insert(corruptJpeg.end(), 64, 0);
    writeBytes(dir / "corrupt.png", corruptPng);
    writeBytes(dir / "truncated.png", truncated(png, png.size() - 16));
    writeBytes(dir / "corrupt.jpg", corruptJpeg);
    writeBytes(dir / "truncated.jpg", truncated(jpeg, jpeg.size() / 2));
    writeBytes(dir / "huge.png", pngHeaderClaiming(100000, 100000));
    writeBytes(dir / "tex.gif", {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0, 0, 0, 0});
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"missing.png", "image 0 ('missing.png'): 'missing.png': no such file"},
        {"corrupt.png", "image 0 ('corrupt.png'): corrupt PNG"},
        {"truncated.png", "image 0 ('truncated.png'): truncated PNG"},
        {"corrupt.jpg", "image 0 ('corrupt.jpg'): corrupt JPEG"},
        {"truncated.jpg", "image 0 ('truncated.jpg'): truncated JPEG"},
        {"huge.png", "PNG of 100000 x 100000 pixels, more than the limit"},
        {"tex.gif", "image 0 ('tex.gif'): not a PNG or JPEG"},
    };
    for (const auto& [uri, expected] : cases) {
        SCOPED_TRACE(uri);
        TexturedDoc t;
        t.images = imageUri(uri);
        expectTexturedFatal(dir, t, expected);
    }
    TexturedDoc gif;
    gif.images = R"([{"uri": "data:image/gif;base64,R0lGODlhAQABAAAAACw="}])";
    expectTexturedFatal(dir, gif, "mimeType 'image/gif' is not image/png or image/jpeg");
    TexturedDoc webp;
    webp.images = R"([{"uri": "data:image/webp;base64,UklGRg=="}])";
    expectTexturedFatal(dir, webp, "is not a base64 data: URI of media type image/png");
    TexturedDoc glbGif;
    glbGif.glb = true;
    glbGif.embedded = png;
    glbGif.images = R"([{"bufferView": 2, "mimeType": "image/gif"}])";
    expectTexturedFatal(dir, glbGif, "image 0 (bufferView 2): mimeType 'image/gif'");
    TexturedDoc noMime;
    noMime.glb = true;
    noMime.embedded = png;
    noMime.images = R"([{"bufferView": 2}])";
    expectTexturedFatal(dir, noMime, "image 0 (bufferView 2): IMAGE_MIME_TYPE_MISSING");
    TexturedDoc glbCut;
    glbCut.glb = true;
    glbCut.embedded = truncated(jpeg, jpeg.size() / 3);
    glbCut.images = R"([{"bufferView": 2, "mimeType": "image/jpeg"}])";
    expectTexturedFatal(dir, glbCut, "image 0 (bufferView 2): truncated JPEG");
}

TEST(GltfMaterials, invalidMaterialsTexturesAndSamplersAreErrors) {
    const fs::path dir = freshDir("invalid");
    struct Case {
        std::string materials;
        std::string textures;
        std::string samplers;
        std::string expected;
    };
    const std::string textured =
        R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])";
    const std::vector<Case> cases = {
        {R"([{"alphaMode": "GLASS"}])", "[]", "[]",
         "materials[0].alphaMode: VALUE_NOT_IN_LIST: 'GLASS' is not OPAQUE, MASK or BLEND"},
        {R"([{"alphaCutoff": -0.5}])", "[]", "[]", "materials[0].alphaCutoff: VALUE_NOT_IN_RANGE"},
        {R"([{"pbrMetallicRoughness": {"baseColorFactor": [1, 2, 0, 1]}}])", "[]", "[]",
         "baseColorFactor[1]: VALUE_NOT_IN_RANGE: 2 is not in [0, 1]"},
        {R"([{"pbrMetallicRoughness": {"metallicFactor": 1.5}}])", "[]", "[]",
         "metallicFactor: VALUE_NOT_IN_RANGE"},
        {R"([{"pbrMetallicRoughness": {"roughnessFactor": -1}}])", "[]", "[]",
         "roughnessFactor: VALUE_NOT_IN_RANGE"},
        {R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 3}}}])", R"([{"source": 0}])",
         "[]", "baseColorTexture.index: UNRESOLVED_REFERENCE: texture 3 does not exist"},
        {textured, R"([{"source": 7}])", "[]",
         "textures[0].source: UNRESOLVED_REFERENCE: image 7 does not exist"},
        {textured, R"([{"source": 0, "sampler": 2}])", "[]",
         "textures[0].sampler: UNRESOLVED_REFERENCE: sampler 2 does not exist"},
        {textured, R"([{"source": 0, "sampler": 0}])", R"([{"wrapS": 1234}])",
         "samplers[0].wrapS: VALUE_NOT_IN_LIST: 1234"},
        {textured, R"([{"source": 0, "sampler": 0}])", R"([{"minFilter": 9000}])",
         "samplers[0].minFilter: VALUE_NOT_IN_LIST"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.expected);
        TexturedDoc t;
        t.images = imageUri("x.png");
        t.materials = c.materials;
        t.textures = c.textures;
        t.samplers = c.samplers;
        expectTexturedFatal(dir, t, c.expected);
    }
    TexturedDoc noSuchMaterial;
    noSuchMaterial.textures = "[]";
    noSuchMaterial.materials = "[]";
    noSuchMaterial.material = R"(, "material": 4)";
    expectTexturedFatal(
        dir, noSuchMaterial,
        "mesh 0 primitive 0 material: UNRESOLVED_REFERENCE: material 4 does not exist");
}

}  // namespace
}  // namespace morph::io
