// Materials on the device (render/material_resources.h, shaders/mesh.frag), on every morph path:
// two materials split a sheet into red and green, MASK cuts out, BLEND lies over what is opaque
// and blended runs draw back to front across instances, single-sided back faces are culled and
// double-sided ones drawn, a mirroring instance is not culled, the base-colour texture is sampled
// at the morphed TEXCOORD_0, glTF's default material reads as a light grey, and
// RendererOptions::materials = false (--no-materials) draws exactly the classic picture.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include <gtest/gtest.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>

#include "core/asset.h"
#include "gpu/golden_check.h"
#include "gpu/gpu_test_support.h"
#include "gpu/image_checks.h"
#include "gpu/lit_reference.h"
#include "io/gltf_loader.h"
#include "io/image_io.h"
#include "render/morph_renderer.h"
#include "test_data.h"

namespace morph::test {
namespace {

using render::MorphPath;

constexpr uint32_t kSize = 64;

struct Rgba {
    int r, g, b, a;
};

Rgba pixel(const Image& image, uint32_t x, uint32_t y) {
    const size_t i = (size_t{y} * image.width + x) * 4;
    return {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2], image.rgba[i + 3]};
}

// A quad with corners c, c + u, c + u + v, c + v, wound counter-clockwise seen from the side
// u x v points to; its vertices' normals point there too. `uv` per corner goes to TEXCOORD_0
// when the mesh has one.
void addQuad(MorphMesh& mesh, glm::vec3 c, glm::vec3 u, glm::vec3 v) {
    const uint32_t first = mesh.vertexCount();
    const glm::vec3 n = glm::normalize(glm::cross(u, v));
    for (const glm::vec3& p : {c, c + u, c + u + v, c + v}) {
        mesh.neutral.push_back({p, n});
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) {
        mesh.triangleIndices.push_back(first + i);
    }
    mesh.faceSizes.push_back(4);
    for (uint32_t i = 0; i < 4; ++i) {
        mesh.faceIndices.push_back(first + i);
    }
}

// One zero target, so every path has a morph to run.
void finish(MorphMesh& mesh) {
    MorphTarget target;
    target.name = "none";
    target.deltas.assign(mesh.vertexCount(), VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
    mesh.targets.push_back(std::move(target));
}

Material flat(glm::vec4 color, AlphaMode mode = AlphaMode::Opaque, bool doubleSided = false) {
    Material m;
    m.baseColorFactor = color;
    m.metallicFactor = 0.0f;
    m.roughnessFactor = 1.0f;
    m.alphaMode = mode;
    m.doubleSided = doubleSided;
    return m;
}

// A 2 x 2 sheet in the z = z0 plane facing +Z (the camera), split into a left and a right half
// quad: material 0 on the left, 1 on the right.
MorphMesh splitSheet(Material left, Material right, float z0 = 0.0f) {
    MorphMesh mesh;
    addQuad(mesh, {-1.0f, -1.0f, z0}, {1.0f, 0.0f, 0.0f}, {0.0f, 2.0f, 0.0f});
    addQuad(mesh, {0.0f, -1.0f, z0}, {1.0f, 0.0f, 0.0f}, {0.0f, 2.0f, 0.0f});
    mesh.materials = {std::move(left), std::move(right)};
    mesh.materialRanges = {{0, 6, 0}, {6, 6, 1}};
    finish(mesh);
    return mesh;
}

// Looks down -Z at the origin from z = 4, the sheet filling most of the picture.
Camera frontCamera() {
    Camera camera;
    camera.eye = glm::vec3(0.0f, 0.0f, 4.0f);
    camera.view = glm::lookAt(camera.eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    camera.projection = glm::perspectiveRH_ZO(glm::radians(35.0f), 1.0f, 1.0f, 8.0f);
    camera.projection[1][1] *= -1.0f;
    return camera;
}

const std::array<float, 4> kBlack = {0.0f, 0.0f, 0.0f, 1.0f};

class MaterialRenderTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {
protected:
    // Renders the instances (one frame, identity transforms unless given) from frontCamera.
    Image render(std::vector<const MorphMesh*> meshes, std::vector<glm::mat4> models = {},
                 bool materials = true, std::vector<float> weights = {0.0f},
                 std::array<float, 4> background = kBlack) {
        render::RendererOptions options;
        options.width = kSize;
        options.height = kSize;
        options.path = GetParam();
        options.multisample = false;
        options.materials = materials;
        options.background = background;
        // The colours these tests predict (lit_reference.h) are the shaded values as they are,
        // with no tone map, which the renderer applies by default.
        options.toneMap = ToneMap::None;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, meshes, options, &error);
        EXPECT_TRUE(renderer) << error;
        if (!renderer) {
            return {};
        }
        renderer->setCamera(frontCamera());
        models.resize(meshes.size(), glm::mat4(1.0f));
        std::vector<render::InstanceFrame> frames;
        for (const glm::mat4& model : models) {
            frames.push_back({weights, model});
        }
        return renderer->renderFrame(frames);
    }
};

// Pixel columns a quarter in from each side: the middle of the left and right halves.
constexpr uint32_t kLeft = kSize / 4;
constexpr uint32_t kRight = kSize * 3 / 4;
constexpr uint32_t kMiddle = kSize / 2;

TEST_P(MaterialRenderTest, twoMaterialsSplitTheSheetIntoTheirColours) {
    const MorphMesh mesh =
        splitSheet(flat({0.8f, 0.05f, 0.05f, 1.0f}), flat({0.05f, 0.8f, 0.05f, 1.0f}));
    const Image image = render({&mesh});
    ASSERT_FALSE(image.empty());
    const Rgba left = pixel(image, kLeft, kMiddle);
    const Rgba right = pixel(image, kRight, kMiddle);
    std::printf("left %d %d %d, right %d %d %d\n", left.r, left.g, left.b, right.r, right.g,
                right.b);
    EXPECT_GT(left.r, 100);
    EXPECT_GT(left.r, 2 * left.g);
    EXPECT_GT(left.r, 2 * left.b);
    EXPECT_GT(right.g, 100);
    EXPECT_GT(right.g, 2 * right.r);
    EXPECT_GT(right.g, 2 * right.b);
}

TEST_P(MaterialRenderTest, maskDiscardsBelowTheCutoffAndIsOpaqueAbove) {
    Material cut = flat({0.8f, 0.8f, 0.8f, 0.3f}, AlphaMode::Mask);
    Material kept = flat({0.8f, 0.8f, 0.8f, 0.7f}, AlphaMode::Mask);
    const MorphMesh mesh = splitSheet(cut, kept);
    const std::array<float, 4> clear = {0.0f, 0.0f, 1.0f, 0.0f};  // transparent blue
    const Image image = render({&mesh}, {}, true, {0.0f}, clear);
    ASSERT_FALSE(image.empty());
    const Rgba left = pixel(image, kLeft, kMiddle);
    const Rgba right = pixel(image, kRight, kMiddle);
    EXPECT_EQ(left.a, 0) << "alpha 0.3 < cutoff 0.5 must be discarded";
    EXPECT_EQ(right.a, 255) << "a masked surface that passes is opaque";
    EXPECT_GT(right.r, 80);
    // The cutoff is the material's: at 0.2 the left half is drawn too.
    MorphMesh lowCutoff = mesh;
    lowCutoff.materials[0].alphaCutoff = 0.2f;
    const Image drawn = render({&lowCutoff}, {}, true, {0.0f}, clear);
    EXPECT_EQ(pixel(drawn, kLeft, kMiddle).a, 255);
}

TEST_P(MaterialRenderTest, blendedRunsLieOverOpaqueOnesAndSortBackToFront) {
    // Listed first, drawn last: a half-transparent red sheet in front of an opaque green one.
    MorphMesh glass = splitSheet(flat({1.0f, 0.0f, 0.0f, 0.5f}, AlphaMode::Blend),
                                 flat({1.0f, 0.0f, 0.0f, 0.5f}, AlphaMode::Blend), 0.5f);
    MorphMesh wall = splitSheet(flat({0.0f, 0.8f, 0.0f, 1.0f}), flat({0.0f, 0.8f, 0.0f, 1.0f}));
    const Image over = render({&glass, &wall});
    ASSERT_FALSE(over.empty());
    const Rgba mixed = pixel(over, kMiddle, kMiddle);
    std::printf("red over green: %d %d %d %d\n", mixed.r, mixed.g, mixed.b, mixed.a);
    EXPECT_GT(mixed.r, 80) << "the blended sheet shows";
    EXPECT_GT(mixed.g, 80) << "the opaque sheet behind it shows through (drawn first)";
    EXPECT_EQ(mixed.a, 255);

    // Two blended sheets, the near (red) one listed first: back to front puts red on top,
    // so red outweighs blue; drawn in list order blue would.
    MorphMesh far = splitSheet(flat({0.0f, 0.0f, 1.0f, 0.6f}, AlphaMode::Blend),
                               flat({0.0f, 0.0f, 1.0f, 0.6f}, AlphaMode::Blend), -0.5f);
    MorphMesh near = splitSheet(flat({1.0f, 0.0f, 0.0f, 0.6f}, AlphaMode::Blend),
                                flat({1.0f, 0.0f, 0.0f, 0.6f}, AlphaMode::Blend), 0.5f);
    const Image sorted = render({&near, &far});
    const Rgba top = pixel(sorted, kMiddle, kMiddle);
    std::printf("red near, blue far: %d %d %d\n", top.r, top.g, top.b);
    EXPECT_GT(top.r, top.b + 30);
    // Moved by its transform behind the blue one, the red sheet is drawn first instead.
    const Image moved =
        render({&near, &far}, {glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -1.5f))});
    const Rgba behind = pixel(moved, kMiddle, kMiddle);
    EXPECT_GT(behind.b, behind.r + 30);
}

TEST_P(MaterialRenderTest, blendingOverATransparentBackgroundKeepsStraightAlpha) {
    MorphMesh glass = splitSheet(flat({1.0f, 1.0f, 1.0f, 0.5f}, AlphaMode::Blend),
                                 flat({1.0f, 1.0f, 1.0f, 0.5f}, AlphaMode::Blend));
    const Image image = render({&glass}, {}, true, {0.0f}, {0.0f, 0.0f, 0.0f, 0.0f});
    const Rgba p = pixel(image, kMiddle, kMiddle);
    // alpha = 0.5 over alpha 0; the colour, unmixed from the black background, is the
    // surface's own (no darkening towards the background).
    EXPECT_NEAR(p.a, 128, 2);
    const Image opaque = render({&glass}, {}, true, {0.0f}, {0.0f, 0.0f, 0.0f, 1.0f});
    const Rgba q = pixel(opaque, kMiddle, kMiddle);
    EXPECT_NEAR(p.r, std::min(255, q.r * 2), 6) << "straight colour = premultiplied / alpha";
}

// A sheet folded along x = 0: the left half faces the camera, the right half is folded back so
// that its back faces the camera.
MorphMesh foldedSheet(bool doubleSided) {
    MorphMesh mesh;
    addQuad(mesh, {-1.0f, -1.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 2.0f, 0.0f});
    // Wound from the top edge down: its front faces away from the camera (normal -Z side).
    addQuad(mesh, {0.0f, 1.0f, 0.0f}, {1.0f, 0.0f, -0.3f}, {0.0f, -2.0f, 0.0f});
    mesh.materials = {flat({0.7f, 0.7f, 0.7f, 1.0f}, AlphaMode::Opaque, doubleSided)};
    mesh.materialRanges = {{0, 12, 0}};
    finish(mesh);
    return mesh;
}

TEST_P(MaterialRenderTest, singleSidedBackFacesAreCulledAndDoubleSidedDrawn) {
    const MorphMesh single = foldedSheet(false);
    const MorphMesh both = foldedSheet(true);
    const Image culled = render({&single});
    const Image drawn = render({&both});
    ASSERT_FALSE(culled.empty());
    ASSERT_FALSE(drawn.empty());
    const Rgba background = pixel(culled, kRight, kMiddle);
    EXPECT_EQ(background.r + background.g + background.b, 0) << "the back face is culled";
    EXPECT_GT(pixel(culled, kLeft, kMiddle).r, 60) << "the front face is drawn";
    const Rgba back = pixel(drawn, kRight, kMiddle);
    EXPECT_GT(back.r, 20) << "double-sided: the back face is drawn, lit from its side";
    // Lit with the flipped normal (towards the camera), not the one pointing away.
    const Rgba front = pixel(drawn, kLeft, kMiddle);
    EXPECT_GT(back.r, front.r / 3);
}

TEST_P(MaterialRenderTest, aMirroringInstanceIsNotCulled) {
    const MorphMesh sheet =
        splitSheet(flat({0.7f, 0.7f, 0.7f, 1.0f}), flat({0.7f, 0.7f, 0.7f, 1.0f}));
    // x -> -x reverses the winding but the sheet still faces the camera (glTF §3.7.4).
    const glm::mat4 mirror = glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f));
    const Image plain = render({&sheet});
    const Image mirrored = render({&sheet}, {mirror});
    EXPECT_GT(pixel(plain, kMiddle, kMiddle).r, 60);
    EXPECT_GT(pixel(mirrored, kMiddle, kMiddle).r, 60) << "culled as if it faced away";
    // Turned away without mirroring, it is culled.
    const Image turned =
        render({&sheet},
               {glm::rotate(glm::mat4(1.0f), glm::radians(180.0f), glm::vec3(0.0f, 1.0f, 0.0f))});
    EXPECT_EQ(pixel(turned, kMiddle, kMiddle).r, 0);
}

// A pixel's colour against the colour the formulas predict (lit_reference.h): within 3 of 255 per
// channel, for shader arithmetic in float against the host's double.
constexpr double kLitTolerance = 3.0;

void expectColour(const Rgba& actual, const glm::dvec3& expected, const char* what) {
    EXPECT_NEAR(actual.r, expected.r, kLitTolerance) << what;
    EXPECT_NEAR(actual.g, expected.g, kLitTolerance) << what;
    EXPECT_NEAR(actual.b, expected.b, kLitTolerance) << what;
}

// The displayed colour of an untextured `material` on a sheet facing +Z in the plane z = z0, at
// pixel (x, y) of frontCamera's picture.
glm::dvec3 litSheetAt(const Material& material, uint32_t x, uint32_t y, double z0 = 0.0) {
    const Camera camera = frontCamera();
    return litDisplayed(material, glm::dvec3(material.baseColorFactor), glm::dvec3(0.0, 0.0, 1.0),
                        pixelOnPlaneZ(camera, x, y, kSize, kSize, z0), glm::dvec3(camera.eye));
}

// x -> -x: the instance's transform reverses the winding (glTF §3.7.4: its fronts are then
// clockwise), so single-sided runs must be culled with the other winding, in every alpha mode.
TEST_P(MaterialRenderTest, mirroredInstancesAreDrawnOpaqueMaskedAndBlendedInTheirColours) {
    const glm::mat4 mirror = glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f));
    const Material red = flat({0.8f, 0.05f, 0.05f, 1.0f});
    const Material green = flat({0.05f, 0.8f, 0.05f, 1.0f});
    // Opaque: the left half's red lands on the right, the right half's green on the left.
    const MorphMesh opaque = splitSheet(red, green);
    const Image mirrored = render({&opaque}, {mirror});
    ASSERT_FALSE(mirrored.empty());
    expectColour(pixel(mirrored, kLeft, kMiddle), litSheetAt(green, kLeft, kMiddle), "opaque");
    expectColour(pixel(mirrored, kRight, kMiddle), litSheetAt(red, kRight, kMiddle), "opaque");
    // Mirrored and turned away (x -> -x, then half a turn about Y: z -> -z), it faces away.
    const glm::mat4 away =
        glm::rotate(glm::mat4(1.0f), glm::radians(180.0f), glm::vec3(0.0f, 1.0f, 0.0f)) * mirror;
    const Rgba culled = pixel(render({&opaque}, {away}), kMiddle, kMiddle);
    EXPECT_EQ(culled.r + culled.g + culled.b, 0) << "a mirrored sheet facing away is culled";

    // Masked: the half under the cutoff (left, alpha 0.3) is cut out and, mirrored, the right
    // half of the picture shows the background; the half above it is opaque and lit.
    const Material cut = flat({0.8f, 0.8f, 0.8f, 0.3f}, AlphaMode::Mask);
    const Material kept = flat({0.8f, 0.8f, 0.8f, 0.7f}, AlphaMode::Mask);
    const MorphMesh masked = splitSheet(cut, kept);
    const std::array<float, 4> slate = {0.1f, 0.2f, 0.3f, 1.0f};
    const Image mask = render({&masked}, {mirror}, true, {0.0f}, slate);
    const Rgba inside = pixel(mask, kLeft, kMiddle);
    expectColour(inside, litSheetAt(kept, kLeft, kMiddle), "masked, kept");
    EXPECT_EQ(inside.a, 255);
    expectColour(pixel(mask, kRight, kMiddle), glm::dvec3(0.1, 0.2, 0.3) * 255.0, "masked, cut");

    // Blended over an opaque wall: out = alpha S + (1 - alpha) D, in the target's encoded
    // values, with S the glass's own lit colour at z = 0.5 and D the wall's at z = 0.
    const Material wall = flat({0.05f, 0.6f, 0.05f, 1.0f});
    const Material redGlass = flat({0.9f, 0.05f, 0.05f, 0.5f}, AlphaMode::Blend);
    const Material blueGlass = flat({0.05f, 0.05f, 0.9f, 0.5f}, AlphaMode::Blend);
    const MorphMesh glass = splitSheet(redGlass, blueGlass, 0.5f);
    const MorphMesh back = splitSheet(wall, wall);
    const Image blended = render({&glass, &back}, {mirror});
    for (const auto& [x, material] : {std::pair{kLeft, &blueGlass}, std::pair{kRight, &redGlass}}) {
        const glm::dvec3 over = litSheetAt(*material, x, kMiddle, 0.5);
        const glm::dvec3 under = litSheetAt(wall, x, kMiddle);
        const Rgba p = pixel(blended, x, kMiddle);
        expectColour(p, 0.5 * over + 0.5 * under, "blended");
        EXPECT_EQ(p.a, 255);
    }
}

// Texels of middle values: decoded as sRGB (what a base-colour texture is, glTF §3.9.2) they
// are far darker than read as UNORM (128 is 0.216 against 0.502), far beyond the tolerance.
TEST_P(MaterialRenderTest, baseColourTexelsAreDecodedFromSrgb) {
    auto texels = std::make_shared<Image>();
    texels->width = 1;
    texels->height = 1;
    texels->rgba = {188, 128, 64, 255};
    Material textured = flat(glm::vec4(1.0f));
    textured.baseColorTexture =
        Texture{texels, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge, true, true};
    MorphMesh mesh = splitSheet(textured, textured);
    ExtraAttribute uv;
    uv.semantic = "TEXCOORD_0";
    uv.components = 2;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        uv.neutral.insert(uv.neutral.end(), {0.5f, 0.5f});
    }
    mesh.extras.push_back(std::move(uv));
    const Camera camera = frontCamera();
    const glm::dvec3 at = pixelOnPlaneZ(camera, kMiddle, kMiddle, kSize, kSize, 0.0);
    const glm::dvec3 n(0.0, 0.0, 1.0);
    glm::dvec3 srgb;
    glm::dvec3 unorm;
    for (int c = 0; c < 3; ++c) {
        srgb[c] = srgbToLinear(texels->rgba[c] / 255.0);
        unorm[c] = texels->rgba[c] / 255.0;
    }
    const glm::dvec3 expected = litDisplayed(textured, srgb, n, at, glm::dvec3(camera.eye));
    const glm::dvec3 wrong = litDisplayed(textured, unorm, n, at, glm::dvec3(camera.eye));
    for (int c = 0; c < 3; ++c) {
        ASSERT_GT(std::fabs(expected[c] - wrong[c]), 10.0 * kLitTolerance) << "channel " << c;
    }
    expectColour(pixel(render({&mesh}), kMiddle, kMiddle), expected, "sRGB texel");
}

TEST_P(MaterialRenderTest, theTextureIsSampledAtTheMorphedTexcoord) {
    // A 2 x 1 texture, red | green, nearest, clamped; every vertex's TEXCOORD_0 starts on the
    // red texel and the target moves it onto the green one.
    auto texels = std::make_shared<Image>();
    texels->width = 2;
    texels->height = 1;
    texels->rgba = {255, 0, 0, 255, 0, 255, 0, 255};
    Material textured = flat(glm::vec4(1.0f));
    textured.baseColorTexture =
        Texture{texels, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge, true, true};
    MorphMesh mesh = splitSheet(textured, textured);
    ExtraAttribute uv;
    uv.semantic = "TEXCOORD_0";
    uv.components = 2;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        uv.neutral.insert(uv.neutral.end(), {0.25f, 0.5f});
    }
    std::vector<float> move;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        move.insert(move.end(), {0.5f, 0.0f});
    }
    uv.targetDeltas = {move};
    mesh.extras.push_back(std::move(uv));
    const Rgba red = pixel(render({&mesh}, {}, true, {0.0f}), kMiddle, kMiddle);
    const Rgba green = pixel(render({&mesh}, {}, true, {1.0f}), kMiddle, kMiddle);
    std::printf("weight 0: %d %d %d, weight 1: %d %d %d\n", red.r, red.g, red.b, green.r, green.g,
                green.b);
    // The white highlight and ambient reflection add to every channel alike.
    EXPECT_GT(red.r, 80);
    EXPECT_GT(red.r, 3 * red.g);
    EXPECT_GT(green.g, 80);
    EXPECT_GT(green.g, 3 * green.r);
}

TEST_P(MaterialRenderTest, gltfsDefaultMaterialReadsAsALightGrey) {
    MorphMesh mesh = splitSheet(Material{}, Material{});
    const Rgba p = pixel(render({&mesh}), kMiddle, kMiddle);
    std::printf("default material: %d %d %d\n", p.r, p.g, p.b);
    EXPECT_GT(p.r, 110);
    EXPECT_NEAR(p.r, p.g, 20);
    EXPECT_NEAR(p.g, p.b, 20);
}

TEST_P(MaterialRenderTest, withoutMaterialsEveryMeshDrawsTheClassicPicture) {
    const MorphMesh coloured = splitSheet(flat({0.05f, 0.8f, 0.05f, 1.0f}),
                                          flat({0.05f, 0.05f, 0.8f, 0.4f}, AlphaMode::Blend));
    MorphMesh classic = coloured;
    classic.materials.clear();
    classic.materialRanges.clear();
    const Image off = render({&coloured}, {}, false);
    const Image plain = render({&classic});
    const Image on = render({&coloured});
    ASSERT_FALSE(off.empty());
    EXPECT_EQ(off.rgba, plain.rgba);
    EXPECT_NE(on.rgba, plain.rgba);
}

INSTANTIATE_TEST_SUITE_P(AllPaths, MaterialRenderTest,
                         ::testing::Values(MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

// Golden images with materials on (assets/golden/materials/), lavapipe renders with the default
// tone map (Khronos PBR Neutral) written by the CPU path and compared on every path with the
// golden verdict (tests/gpu/image_checks.h). To
// regenerate: VKMORPH_UPDATE_GOLDEN=1 build/tests/gpu_tests --gtest_filter='MaterialGolden*'
class MaterialGoldenTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {
protected:
    void expectGolden(const std::string& name, const Image& actual) {
        expectMatchesGolden(
            std::filesystem::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "materials", name,
            GetParam(), actual);
    }
    render::RendererOptions options(uint32_t size) const {
        render::RendererOptions result;
        result.width = size;
        result.height = size;
        result.path = GetParam();
        return result;
    }
};

TEST_P(MaterialGoldenTest, animatedMorphCubeInItsGreyMaterial) {
    if (!goldensApply()) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    std::string error;
    const std::optional<Asset> asset =
        io::loadGltf(khronosSample("AnimatedMorphCube/glTF/AnimatedMorphCube.gltf"), &error);
    ASSERT_TRUE(asset) << error;
    MorphMesh mesh = asset->meshes[0].primitives[0].mesh;
    // The file's one material (materials[0]), as glTF gives it.
    Material grey;
    grey.name = "Material";
    grey.baseColorFactor = glm::vec4(0.6038274f, 0.6038274f, 0.6038274f, 1.0f);
    grey.metallicFactor = 0.0f;
    grey.roughnessFactor = 0.5f;
    mesh.materials = {grey};
    mesh.materialRanges = {{0, static_cast<uint32_t>(mesh.triangleIndices.size()), 0}};
    auto renderer = render::MorphRenderer::create(*mContext, mesh, options(192), &error);
    ASSERT_TRUE(renderer) << error;
    const std::vector<float> weights = {0.6f, 0.3f};
    expectGolden("AnimatedMorphCube_192x192", renderer->renderFrame(weights, glm::mat4(1.0f)));
}

TEST_P(MaterialGoldenTest, singleSidedFoldWithItsBackFacesCulled) {
    if (!goldensApply()) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    MorphMesh mesh = foldedSheet(false);
    mesh.materials[0].baseColorFactor = glm::vec4(0.2f, 0.45f, 0.8f, 1.0f);
    std::string error;
    auto renderer = render::MorphRenderer::create(*mContext, mesh, options(96), &error);
    ASSERT_TRUE(renderer) << error;
    const std::vector<float> weights = {0.0f};
    expectGolden("fold_single_sided_96x96", renderer->renderFrame(weights, glm::mat4(1.0f)));
}

INSTANTIATE_TEST_SUITE_P(AllPaths, MaterialGoldenTest,
                         ::testing::Values(MorphPath::Cpu, MorphPath::Vertex, MorphPath::Compute),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

}  // namespace
}  // namespace morph::test
