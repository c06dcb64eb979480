// The shading views (render::Shading) on every morph path, on a flat grid facing the camera
// whose two targets are known: target 0 pushes the right half (x >= 0.25) 0.3 towards the
// camera; target 1 turns every normal from +X to +Z and shifts TEXCOORD_0 by +0.25 in u, moving
// no position. So each view's colour at a pixel is known: normals 0.5 + 0.5 n, uv = fract(uv) in
// R, G, weights black where nothing moves and the colour map's top where the largest
// displacement is, wireframe light edges with the background between them.
#include <cmath>
#include <cstdlib>
#include <tuple>

#include <gtest/gtest.h>
#include <glm/ext/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include "core/camera.h"
#include "gpu/gpu_test_support.h"
#include "render/morph_renderer.h"

namespace morph::test {
namespace {

using render::MorphPath;
using render::Shading;

constexpr uint32_t kSize = 64;
constexpr int kGrid = 9;  // vertices per side: x, y = -1 + 0.25 i
constexpr float kPush = 0.3f;

MorphMesh shadingGrid(bool withTexcoord) {
    MorphMesh mesh;
    MorphTarget push;
    MorphTarget turn;
    ExtraAttribute texcoord;
    texcoord.semantic = "TEXCOORD_0";
    texcoord.components = 2;
    texcoord.targetDeltas.resize(2);
    for (int j = 0; j < kGrid; ++j) {
        for (int i = 0; i < kGrid; ++i) {
            const float x = -1.0f + 0.25f * static_cast<float>(i);
            const float y = -1.0f + 0.25f * static_cast<float>(j);
            mesh.neutral.push_back({{x, y, 0.0f}, {1.0f, 0.0f, 0.0f}});
            push.deltas.push_back({{0.0f, 0.0f, x >= 0.25f ? kPush : 0.0f}, {0.0f, 0.0f, 0.0f}});
            turn.deltas.push_back({{0.0f, 0.0f, 0.0f}, {-1.0f, 0.0f, 1.0f}});
            // u, v in [0.05, 0.95] over the grid: away from fract's wrap.
            texcoord.neutral.push_back(0.5f + 0.45f * x);
            texcoord.neutral.push_back(0.5f + 0.45f * y);
            texcoord.targetDeltas[1].push_back(0.25f);
            texcoord.targetDeltas[1].push_back(0.0f);
        }
    }
    for (int j = 0; j + 1 < kGrid; ++j) {
        for (int i = 0; i + 1 < kGrid; ++i) {
            const uint32_t a = static_cast<uint32_t>(j * kGrid + i);
            const uint32_t b = a + 1;
            const uint32_t c = a + kGrid;
            const uint32_t d = c + 1;
            mesh.triangleIndices.insert(mesh.triangleIndices.end(), {a, b, d, a, d, c});
            mesh.faceSizes.insert(mesh.faceSizes.end(), {3, 3});
        }
    }
    mesh.faceIndices = mesh.triangleIndices;
    mesh.targets = {push, turn};
    if (withTexcoord) {
        mesh.extras.push_back(texcoord);
    }
    return mesh;
}

// Looking down -Z from (0, 0, 4): the grid's x grows to the right of the image, y upwards.
Camera frontCamera() {
    const glm::dmat4 world = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, 4.0));
    return perspectiveAt(world, 0.9, 1.0, 0.1, 100.0);
}

// The pixel where the grid point (x, y, 0) lands.
glm::u8vec4 pixelAt(const Image& image, const Camera& camera, float x, float y) {
    const glm::vec4 clip = camera.viewProjection() * glm::vec4(x, y, 0.0f, 1.0f);
    const float u = 0.5f + 0.5f * clip.x / clip.w;
    const float v = 0.5f + 0.5f * clip.y / clip.w;
    const uint32_t px = static_cast<uint32_t>(u * static_cast<float>(image.width));
    const uint32_t py = static_cast<uint32_t>(v * static_cast<float>(image.height));
    const uint8_t* p = &image.rgba[(size_t{py} * image.width + px) * 4];
    return {p[0], p[1], p[2], p[3]};
}

uint8_t unorm(float value) {
    return static_cast<uint8_t>(std::lround(value * 255.0f));
}

void expectColor(glm::u8vec4 actual, glm::vec3 expected, int tolerance = 2) {
    for (int c = 0; c < 3; ++c) {
        EXPECT_LE(std::abs(int{actual[c]} - int{unorm(expected[c])}), tolerance)
            << "channel " << c << ": " << int{actual[c]} << " vs " << int{unorm(expected[c])};
    }
}

class ShadingTest : public GpuTest, public ::testing::WithParamInterface<MorphPath> {
protected:
    std::unique_ptr<render::MorphRenderer> rendererFor(const MorphMesh& mesh, Shading shading,
                                                       float scale = kPush) {
        render::RendererOptions options;
        options.width = kSize;
        options.height = kSize;
        options.path = GetParam();
        options.multisample = false;
        options.shading = shading;
        options.displacementScale = scale;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
        EXPECT_TRUE(renderer) << error;
        if (renderer) {
            renderer->setCamera(frontCamera());
        }
        return renderer;
    }
};

TEST_P(ShadingTest, normalsShowTheMorphedWorldNormal) {
    const MorphMesh mesh = shadingGrid(true);
    auto renderer = rendererFor(mesh, Shading::Normals);
    ASSERT_TRUE(renderer);
    const Camera camera = frontCamera();
    const float neutral[] = {0.0f, 0.0f};
    const Image plusX = renderer->renderFrame(neutral, glm::mat4(1.0f));
    expectColor(pixelAt(plusX, camera, -0.5f, 0.1f), {1.0f, 0.5f, 0.5f});
    // Target 1 turns +X into +Z (the normal is renormalized).
    const float turned[] = {0.0f, 1.0f};
    const Image plusZ = renderer->renderFrame(turned, glm::mat4(1.0f));
    expectColor(pixelAt(plusZ, camera, -0.5f, 0.1f), {0.5f, 0.5f, 1.0f});
    // World space: a model turned 45 degrees about Y carries +Z to (sin 45, 0, cos 45); the
    // grid point (0, 0.1, 0) stays where it was.
    const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(45.0f), glm::vec3(0, 1, 0));
    const Image rotated = renderer->renderFrame(turned, turn);
    const float diagonal = 0.5f + 0.5f * std::sqrt(0.5f);
    expectColor(pixelAt(rotated, camera, 0.0f, 0.1f), {diagonal, 0.5f, diagonal});
}

TEST_P(ShadingTest, uvShowsTheMorphedTexcoord) {
    const MorphMesh mesh = shadingGrid(true);
    auto renderer = rendererFor(mesh, Shading::Uv);
    ASSERT_TRUE(renderer);
    const Camera camera = frontCamera();
    for (const float shift : {0.0f, 1.0f}) {
        SCOPED_TRACE(shift);
        const float weights[] = {0.0f, shift};
        const Image image = renderer->renderFrame(weights, glm::mat4(1.0f));
        for (const auto& [x, y] : {std::pair{-0.6f, -0.4f}, std::pair{0.3f, 0.7f}}) {
            const glm::u8vec4 p = pixelAt(image, camera, x, y);
            // R, G: the texcoord at that point (within a pixel's change of it); B: the checker.
            const float u = 0.5f + 0.45f * x + 0.25f * shift;
            const float v = 0.5f + 0.45f * y;
            EXPECT_LE(std::abs(int{p.r} - int{unorm(u)}), 5) << int{p.r};
            EXPECT_LE(std::abs(int{p.g} - int{unorm(v)}), 5) << int{p.g};
            EXPECT_TRUE(p.b == 0 || p.b == unorm(0.25f)) << int{p.b};
        }
    }
}

TEST_P(ShadingTest, uvWithoutTexcoordIsFlatGrey) {
    const MorphMesh mesh = shadingGrid(false);
    auto renderer = rendererFor(mesh, Shading::Uv);
    ASSERT_TRUE(renderer);
    const float weights[] = {0.0f, 0.0f};
    const Image image = renderer->renderFrame(weights, glm::mat4(1.0f));
    for (const auto& [x, y] : {std::pair{-0.6f, -0.4f}, std::pair{0.3f, 0.7f}}) {
        expectColor(pixelAt(image, frontCamera(), x, y), glm::vec3(0.5f), 1);
    }
}

TEST_P(ShadingTest, weightsAreBlackWhereNothingMovesAndHotWhereTheTargetActs) {
    const MorphMesh mesh = shadingGrid(true);
    auto renderer = rendererFor(mesh, Shading::Weights);
    ASSERT_TRUE(renderer);
    const Camera camera = frontCamera();
    const glm::vec3 black(0.0f);
    const glm::vec3 top(1.0f, 0.95f, 0.65f);  // shading.frag's last stop
    // Weights 0: nothing moves anywhere; target 1 moves normals and UVs, no position.
    for (const std::array<float, 2>& weights :
         {std::array<float, 2>{0.0f, 0.0f}, std::array<float, 2>{0.0f, 1.0f}}) {
        const Image image = renderer->renderFrame(weights, glm::mat4(1.0f));
        expectColor(pixelAt(image, camera, -0.6f, 0.0f), black, 0);
        expectColor(pixelAt(image, camera, 0.6f, 0.0f), black, 0);
    }
    // Target 0 at 1: the left half stays, the right half moved kPush, the top of the scale.
    const float full[] = {1.0f, 0.0f};
    const Image hot = renderer->renderFrame(full, glm::mat4(1.0f));
    expectColor(pixelAt(hot, camera, -0.6f, 0.0f), black, 0);
    // The pushed half is nearer the camera, so it lands farther out: sample well inside it.
    expectColor(pixelAt(hot, camera, 0.55f, 0.0f), top, 3);
    // Half the weight: half the scale, the colour map's middle stop (0.75, 0.15, 0.30).
    const float half[] = {0.5f, 0.0f};
    const Image warm = renderer->renderFrame(half, glm::mat4(1.0f));
    expectColor(pixelAt(warm, camera, 0.55f, 0.0f), {0.75f, 0.15f, 0.30f}, 3);
}

TEST_P(ShadingTest, wireframeDrawsEdgesWithBackgroundBetween) {
    const MorphMesh mesh = shadingGrid(true);
    auto renderer = rendererFor(mesh, Shading::Wireframe);
    ASSERT_TRUE(renderer);
    const float weights[] = {0.0f, 0.0f};
    const Image image = renderer->renderFrame(weights, glm::mat4(1.0f));
    const glm::u8vec4 background(unorm(render::kDefaultBackground[0]),
                                 unorm(render::kDefaultBackground[1]),
                                 unorm(render::kDefaultBackground[2]), 255);
    const glm::u8vec4 edge(unorm(0.92f), unorm(0.92f), unorm(0.85f), 255);
    // Inside the grid's square on screen (x, y in [-0.9, 0.9]).
    const Camera camera = frontCamera();
    const glm::vec4 low = camera.viewProjection() * glm::vec4(-0.9f, -0.9f, 0.0f, 1.0f);
    const uint32_t from = static_cast<uint32_t>((0.5f + 0.5f * low.x / low.w) * kSize);
    const uint32_t to = kSize - from;
    uint32_t edges = 0;
    uint32_t between = 0;
    uint32_t other = 0;
    for (uint32_t y = from; y < to; ++y) {
        for (uint32_t x = from; x < to; ++x) {
            const uint8_t* p = &image.rgba[(size_t{y} * kSize + x) * 4];
            const glm::u8vec4 pixel(p[0], p[1], p[2], p[3]);
            edges += pixel == edge ? 1 : 0;
            between += pixel == background ? 1 : 0;
            other += pixel != edge && pixel != background ? 1 : 0;
        }
    }
    const uint32_t inside = (to - from) * (to - from);
    // 8 x 8 cells with a diagonal each, about 4 pixels apart: edges and gaps both abound.
    EXPECT_GT(edges, inside / 5) << edges << " of " << inside;
    EXPECT_GT(between, inside / 5) << between << " of " << inside;
    EXPECT_EQ(other, 0u);
}

// A sheet in z = 0 split at x = 0 into two quads, with TEXCOORD_0 = 0.5 + 0.45 (x, y) and one
// target that folds the right quad over the left one: a rotation by -160 degrees about the y
// axis carries (x, y, 0) to (x cos 160, y, x sin 160) and the normal +Z to (-sin 20, 0,
// -cos 20). At weight 1 the folded quad lies in front of the left one (up to 0.34 nearer the
// camera) and shows the camera its back, as a morph that folds a surface over itself does.
// One material over both quads, single-sided unless `doubleSided`; `leftOnly` leaves the
// folded quad's triangles out, for the picture a culled fold must give.
MorphMesh foldingSheet(bool doubleSided, bool leftOnly = false) {
    MorphMesh mesh;
    MorphTarget fold;
    ExtraAttribute texcoord;
    texcoord.semantic = "TEXCOORD_0";
    texcoord.components = 2;
    texcoord.targetDeltas.resize(1);
    const float c = std::cos(glm::radians(160.0f));
    const float s = std::sin(glm::radians(160.0f));
    for (const float x0 : {-1.0f, 0.0f}) {
        for (const glm::vec2 corner :
             {glm::vec2(0, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(0, 1)}) {
            const float x = x0 + corner.x;
            const float y = corner.y;
            mesh.neutral.push_back({{x, y, 0.0f}, {0.0f, 0.0f, 1.0f}});
            const bool folds = x0 == 0.0f;
            fold.deltas.push_back(folds ? VertexDelta{{x * c - x, 0.0f, x * s},
                                                      {-std::sin(glm::radians(20.0f)), 0.0f,
                                                       -std::cos(glm::radians(20.0f)) - 1.0f}}
                                        : VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
            texcoord.neutral.insert(texcoord.neutral.end(), {0.5f + 0.45f * x, 0.5f + 0.45f * y});
            texcoord.targetDeltas[0].insert(texcoord.targetDeltas[0].end(), {0.0f, 0.0f});
        }
    }
    for (uint32_t quad = 0; quad < (leftOnly ? 1u : 2u); ++quad) {
        for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) {
            mesh.triangleIndices.push_back(4 * quad + i);
        }
        mesh.faceSizes.push_back(4);
        for (uint32_t i = 0; i < 4; ++i) {
            mesh.faceIndices.push_back(4 * quad + i);
        }
    }
    mesh.targets = {fold};
    mesh.extras.push_back(texcoord);
    Material material;
    material.doubleSided = doubleSided;
    mesh.materials = {material};
    mesh.materialRanges = {{0, static_cast<uint32_t>(mesh.triangleIndices.size()), 0}};
    return mesh;
}

class ShadingCullingTest : public ShadingTest {
protected:
    Image foldedPicture(const MorphMesh& mesh, Shading shading, bool materials) {
        render::RendererOptions options;
        options.width = kSize;
        options.height = kSize;
        options.path = GetParam();
        options.multisample = false;
        options.shading = shading;
        options.displacementScale = 2.0f;
        options.materials = materials;
        std::string error;
        auto renderer = render::MorphRenderer::create(*mContext, mesh, options, &error);
        EXPECT_TRUE(renderer) << error;
        if (!renderer) {
            return {};
        }
        renderer->setCamera(frontCamera());
        const float folded[] = {1.0f};
        return renderer->renderFrame(folded, glm::mat4(1.0f));
    }
};

// Every view draws the faces the lit picture draws: a single-sided material's back faces are
// culled, so the folded quad leaves exactly the picture of the left quad alone, and the pixel
// at (-0.5, 0) shows the left quad's front. Double-sided, or with --no-materials, the folded
// quad's back is drawn in front of it instead.
TEST_P(ShadingCullingTest, everyViewCullsTheBackOfASingleSidedFold) {
    const MorphMesh single = foldingSheet(false);
    const MorphMesh both = foldingSheet(true);
    const MorphMesh leftOnly = foldingSheet(false, true);
    const Camera camera = frontCamera();
    for (const Shading shading : render::kShadings) {
        SCOPED_TRACE(render::toString(shading));
        const Image culled = foldedPicture(single, shading, true);
        const Image reference = foldedPicture(leftOnly, shading, true);
        const Image drawn = foldedPicture(both, shading, true);
        const Image unculled = foldedPicture(single, shading, false);
        ASSERT_FALSE(culled.empty());
        EXPECT_EQ(culled.rgba, reference.rgba) << "the folded quad's back face was drawn";
        EXPECT_NE(drawn.rgba, reference.rgba) << "double-sided: the folded quad's back is drawn";
        EXPECT_NE(unculled.rgba, reference.rgba) << "materials off: both sides are drawn";
        const glm::u8vec4 front = pixelAt(culled, camera, -0.5f, 0.0f);
        const glm::u8vec4 back = pixelAt(unculled, camera, -0.5f, 0.0f);
        if (shading == Shading::Normals) {
            // The left quad's +Z, and the folded quad's (-sin 20, 0, -cos 20).
            expectColor(front, {0.5f, 0.5f, 1.0f});
            const float sx = 0.5f - 0.5f * std::sin(glm::radians(20.0f));
            const float sz = 0.5f - 0.5f * std::cos(glm::radians(20.0f));
            expectColor(back, {sx, 0.5f, sz});
            expectColor(pixelAt(drawn, camera, -0.5f, 0.0f), {sx, 0.5f, sz});
        } else if (shading == Shading::Uv) {
            // u = 0.5 + 0.45 x: 0.275 on the left quad; over 0.5 on the folded right one.
            EXPECT_LE(std::abs(int{front.r} - int{unorm(0.275f)}), 5) << int{front.r};
            EXPECT_GT(back.r, unorm(0.5f)) << int{back.r};
        } else if (shading == Shading::Weights) {
            // The left quad does not move; the folded one moved about 1 where this ray meets it.
            expectColor(front, glm::vec3(0.0f), 0);
            EXPECT_GT(int{back.r} + back.g + back.b, 150);
        }
    }
}

// Culling is pipeline state: the vertex path's morph pipelines and the mesh pipelines that
// compute and cpu share.
INSTANTIATE_TEST_SUITE_P(BothPipelineKinds, ShadingCullingTest,
                         ::testing::Values(MorphPath::Vertex, MorphPath::Compute),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

INSTANTIATE_TEST_SUITE_P(AllPaths, ShadingTest,
                         ::testing::Values(MorphPath::Cpu, MorphPath::Vertex, MorphPath::Compute),
                         [](const ::testing::TestParamInfo<MorphPath>& param) {
                             return std::string(render::toString(param.param));
                         });

}  // namespace
}  // namespace morph::test
