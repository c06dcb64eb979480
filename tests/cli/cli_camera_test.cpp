// `render`'s camera and view through the real binary: the framing of what is drawn (random
// weights in [-2, 3] on every bundled model: nothing touches the border, the drawn bounds are
// centred and fill the frame), --up and --camera against golden images, the glTF file's own
// cameras against the projection of the exported vertices, a transparent background, and a
// single OBJ as input. Drawn pixels are found against a background colour no model has.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>

#include "cli/animated_camera_gltf.h"
#include "cli/cli_gpu_support.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"
#include "test_data.h"

namespace morph::test {
namespace {

class CliCameraTest : public CliGpuTest {
protected:
    void SetUp() override {
        CliGpuTest::SetUp();
        mExe = VKMORPH_PLAIN_EXE;  // cli_support.h: framing, whose arithmetic is tested sanitized
    }
};

std::string bundledGltf(const char* name) {
    return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / name).string();
}

// Magenta: no bundled model is drawn in it.
const char* const kBackground = "1,0,1";

struct DrawnBounds {
    int minX = 1 << 30, minY = 1 << 30, maxX = -1, maxY = -1;
    bool empty() const { return maxX < 0; }
};

// The pixels that differ from the magenta background by more than a rounding step.
DrawnBounds drawnBounds(const Image& image) {
    DrawnBounds b;
    for (uint32_t y = 0; y < image.height; ++y) {
        for (uint32_t x = 0; x < image.width; ++x) {
            const uint8_t* p = &image.rgba[(size_t{y} * image.width + x) * 4];
            if (std::abs(p[0] - 255) > 2 || p[1] > 2 || std::abs(p[2] - 255) > 2) {
                b.minX = std::min(b.minX, static_cast<int>(x));
                b.maxX = std::max(b.maxX, static_cast<int>(x));
                b.minY = std::min(b.minY, static_cast<int>(y));
                b.maxY = std::max(b.maxY, static_cast<int>(y));
            }
        }
    }
    return b;
}

void unite(DrawnBounds& into, const DrawnBounds& b) {
    into.minX = std::min(into.minX, b.minX);
    into.minY = std::min(into.minY, b.minY);
    into.maxX = std::max(into.maxX, b.maxX);
    into.maxY = std::max(into.maxY, b.maxY);
}

// The framing contract on drawn bounds in a W x H image: no drawn pixel on the border, the
// bounds centred within 1.5 pixels on both axes, and one axis filling kFramingFill (0.9) of the
// image within 3 pixels, which an inexact fit (a bounding sphere, a box's corners) misses.
void expectFramed(const DrawnBounds& b, uint32_t width, uint32_t height) {
    ASSERT_FALSE(b.empty()) << "nothing was drawn";
    EXPECT_GT(b.minX, 0);
    EXPECT_GT(b.minY, 0);
    EXPECT_LT(b.maxX, static_cast<int>(width) - 1);
    EXPECT_LT(b.maxY, static_cast<int>(height) - 1);
    EXPECT_NEAR(0.5 * (b.minX + b.maxX), 0.5 * (width - 1.0), 1.5)
        << "x " << b.minX << ".." << b.maxX;
    EXPECT_NEAR(0.5 * (b.minY + b.maxY), 0.5 * (height - 1.0), 1.5)
        << "y " << b.minY << ".." << b.maxY;
    const double fillX = (b.maxX - b.minX + 1.0) / width;
    const double fillY = (b.maxY - b.minY + 1.0) / height;
    const double fill = std::max(fillX, fillY);
    const double tolerance = 3.0 / std::min(width, height);
    EXPECT_NEAR(fill, 0.9, tolerance) << "fills " << fillX << " x " << fillY;
}

struct Model {
    std::vector<std::string> input;  // the file and its --target poses
    size_t targets;
};

std::vector<Model> bundledModels() {
    const auto obj = [](const char* name) {
        return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / name).string();
    };
    return {
        {{obj("blob_neutral.obj"), "--target", obj("blob_cube.obj"), "--target",
          obj("blob_star.obj"), "--target", obj("blob_twist.obj")},
         3},
        {{obj("default.json")}, 3},
        {{bundledGltf("weights_animation.gltf")}, 3},
        {{bundledGltf("hierarchy.glb")}, 1},
        {{khronosSample("AnimatedMorphCube/glTF/AnimatedMorphCube.gltf").string()}, 2},
        {{khronosSample("MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf").string()}, 1},
        {{khronosSample("SimpleMorph/glTF/SimpleMorph.gltf").string()}, 2},
    };
}

std::optional<Image> readImage(const fs::path& path) {
    std::string error;
    std::optional<Image> image = io::readPng(path, &error);
    EXPECT_TRUE(image) << error;
    return image;
}

TEST_F(CliCameraTest, aStillIsFramedOnItsPoseForRandomWeights) {
    std::mt19937 rng(20261215);
    std::uniform_real_distribution<float> weight(-2.0f, 3.0f);
    // A wide and a tall image: the fit is for the aspect ratio of --size.
    const std::pair<uint32_t, uint32_t> sizes[] = {{96, 64}, {56, 88}};
    size_t index = 0;
    for (const Model& model : bundledModels()) {
        for (int trial = 0; trial < 2; ++trial) {
            std::string weights;
            for (size_t k = 0; k < model.targets; ++k) {
                char value[32];
                std::snprintf(value, sizeof(value), "%s%.3f", k ? "," : "",
                              static_cast<double>(weight(rng)));
                weights += value;
            }
            const auto [width, height] = sizes[trial % 2];
            SCOPED_TRACE(model.input[0] + " --weights " + weights);
            const fs::path out = mDir / ("still" + std::to_string(index++) + ".png");
            std::vector<std::string> args = {"--validation", "render"};
            args.insert(args.end(), model.input.begin(), model.input.end());
            const std::string size = std::to_string(width) + "x" + std::to_string(height);
            args.insert(args.end(), {"--weights", weights, "--time", "0.5", "--background",
                                     kBackground, "--size", size, "--out", out.string()});
            const RunResult r = run(args);
            ASSERT_EQ(r.exitCode, 0) << r.err;
            const std::optional<Image> image = readImage(out);
            ASSERT_TRUE(image);
            expectFramed(drawnBounds(*image), width, height);
        }
    }
}

// An animation is framed once on the union of its frames: every frame stays inside, and the
// union of the drawn bounds is centred and fills the frame.
TEST_F(CliCameraTest, anAnimationIsFramedOnTheUnionOfItsFrames) {
    const std::vector<std::vector<std::string>> inputs = {
        {khronosSample("AnimatedMorphCube/glTF/AnimatedMorphCube.gltf").string()},
        {bundledGltf("weights_animation.gltf"), "--animation", "cubic"},
        {asset("default.json")},
    };
    for (const std::vector<std::string>& input : inputs) {
        SCOPED_TRACE(input[0]);
        const fs::path out = mDir / fs::path(input[0]).stem();
        std::vector<std::string> args = {"--validation", "render"};
        args.insert(args.end(), input.begin(), input.end());
        args.insert(args.end(), {"--frames", "7", "--background", kBackground, "--size", "80x60",
                                 "--out", out.string()});
        const RunResult r = run(args);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        DrawnBounds all;
        for (int frame = 0; frame < 7; ++frame) {
            char name[32];
            std::snprintf(name, sizeof(name), "frame_%04d.png", frame);
            const std::optional<Image> image = readImage(out / name);
            ASSERT_TRUE(image);
            const DrawnBounds b = drawnBounds(*image);
            ASSERT_FALSE(b.empty()) << name;
            EXPECT_GT(b.minX, 0) << name;
            EXPECT_GT(b.minY, 0) << name;
            EXPECT_LT(b.maxX, 79) << name;
            EXPECT_LT(b.maxY, 59) << name;
            unite(all, b);
        }
        expectFramed(all, 80, 60);
    }
}

// Writes the OBJ at `from` turned by `turn` (positions and normals), under `name`.
fs::path writeTurned(const fs::path& dir, const std::string& from, const char* name,
                     const glm::mat3& turn) {
    std::string error;
    std::optional<Mesh> mesh = io::loadObj(from, &error);
    EXPECT_TRUE(mesh) << error;
    for (glm::vec3& p : mesh->positions) {
        p = turn * p;
    }
    for (glm::vec3& n : mesh->normals) {
        n = turn * n;
    }
    const fs::path path = dir / name;
    EXPECT_TRUE(io::writeObj(path, *mesh, "", &error)) << error;
    return path;
}

// Compares with assets/golden/view/NAME_128x128.png (written when missing under
// VKMORPH_UPDATE_GOLDEN=1).
void expectGolden(const fs::path& actualPath, const std::string& name) {
    const std::optional<Image> actual = readImage(actualPath);
    ASSERT_TRUE(actual);
    const fs::path goldenDir = fs::path(VKMORPH_SOURCE_DIR) / "assets" / "golden" / "view";
    const fs::path goldenPath = goldenDir / (name + "_128x128.png");
    std::string error;
    if (std::getenv("VKMORPH_UPDATE_GOLDEN") != nullptr && !fs::exists(goldenPath)) {
        fs::create_directories(goldenDir);
        ASSERT_TRUE(io::writePng(goldenPath, *actual, &error)) << error;
    }
    const std::optional<Image> golden = io::readPng(goldenPath, &error);
    ASSERT_TRUE(golden) << error << " (regenerate with VKMORPH_UPDATE_GOLDEN=1)";
    const ImageVerdict verdict = goldenVerdict(*golden, *actual);
    EXPECT_TRUE(verdict.ok) << name << ": " << verdict.message;
}

// A copy of the blob with its up axis on +Z, -Z or -Y, rendered with that --up, is the upright
// blob: the same picture as the original, which is the --up z golden.
TEST_F(CliCameraTest, upAxisTurnsAModelOfThatConventionUpright) {
    if (!goldensApplyTo(mContext->gpu().name)) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    const auto render = [&](const std::string& neutral, const std::string& target,
                            std::vector<std::string> view, const std::string& name) {
        const fs::path out = mDir / (name + ".png");
        std::vector<std::string> args = {"--validation", "render",    neutral,     "--target",
                                         target,         "--weights", "0.6",       "--size",
                                         "128x128",      "--out",     out.string()};
        args.insert(args.end(), view.begin(), view.end());
        const RunResult r = run(args);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return out;
    };
    const fs::path upright =
        render(asset("blob_neutral.obj"), asset("blob_twist.obj"), {}, "upright");
    // The inverse of each --up turn: (x, y, z) -> (x, -z, y) makes +Y the file's +Z.
    const std::tuple<const char*, glm::mat3> turns[] = {
        {"z", glm::mat3(1, 0, 0, 0, 0, 1, 0, -1, 0)},
        {"-z", glm::mat3(1, 0, 0, 0, 0, -1, 0, 1, 0)},
        {"-y", glm::mat3(1, 0, 0, 0, -1, 0, 0, 0, -1)},
    };
    const std::optional<Image> expected = readImage(upright);
    ASSERT_TRUE(expected);
    for (const auto& [axis, turn] : turns) {
        SCOPED_TRACE(std::string("--up ") + axis);
        const std::string stem = std::string("up") + axis;
        const fs::path neutral =
            writeTurned(mDir, asset("blob_neutral.obj"), (stem + "_neutral.obj").c_str(), turn);
        const fs::path target =
            writeTurned(mDir, asset("blob_twist.obj"), (stem + "_twist.obj").c_str(), turn);
        const fs::path turned = render(neutral.string(), target.string(), {"--up", axis}, stem);
        const std::optional<Image> actual = readImage(turned);
        ASSERT_TRUE(actual);
        const ImageVerdict verdict = goldenVerdict(*expected, *actual);
        EXPECT_TRUE(verdict.ok) << verdict.message;
        // Without --up the copy lies on its side: a different picture.
        const fs::path lying = render(neutral.string(), target.string(), {}, stem + "_lying");
        const std::optional<Image> side = readImage(lying);
        ASSERT_TRUE(side);
        EXPECT_FALSE(goldenVerdict(*expected, *side).ok);
        if (std::string(axis) == "z") {
            expectGolden(turned, "up_z");
        }
    }
}

TEST_F(CliCameraTest, cameraOrbitsMatchGoldens) {
    if (!goldensApplyTo(mContext->gpu().name)) {
        GTEST_SKIP() << "the goldens are lavapipe renders; this device is " << mContext->gpu().name;
    }
    // Fitted from yaw 120, pitch 35; and from below at a distance of 6.
    const std::pair<const char*, const char*> cases[] = {{"120,35", "camera_120_35"},
                                                         {"200,-30,6", "camera_200_-30_6"}};
    for (const auto& [camera, name] : cases) {
        SCOPED_TRACE(camera);
        const fs::path out = mDir / (std::string(name) + ".png");
        const RunResult r = run({"--validation", "render", asset("blob_neutral.obj"), "--target",
                                 asset("blob_star.obj"), "--weights", "0.8", "--camera", camera,
                                 "--size", "128x128", "--out", out.string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        expectGolden(out, name);
    }
}

// The exported world-space vertices, all groups.
std::vector<glm::dvec3> exportedVertices(const fs::path& obj) {
    std::vector<glm::dvec3> vertices;
    std::istringstream in(readFile(obj));
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("v ", 0) == 0) {
            std::istringstream words(line.substr(2));
            glm::dvec3 p;
            words >> p.x >> p.y >> p.z;
            vertices.push_back(p);
        }
    }
    return vertices;
}

// The pixel bounds of view-space points projected by `project` (to NDC x, y; y up).
DrawnBounds projectedBounds(const std::vector<glm::dvec3>& viewPoints, uint32_t size,
                            const std::function<glm::dvec2(const glm::dvec3&)>& project) {
    DrawnBounds b;
    for (const glm::dvec3& q : viewPoints) {
        const glm::dvec2 ndc = project(q);
        const int x = static_cast<int>(std::floor((ndc.x + 1.0) * 0.5 * size));
        const int y = static_cast<int>(std::floor((1.0 - ndc.y) * 0.5 * size));
        b.minX = std::min(b.minX, x);
        b.maxX = std::max(b.maxX, x);
        b.minY = std::min(b.minY, y);
        b.maxY = std::max(b.maxY, y);
    }
    return b;
}

void expectBoundsNear(const DrawnBounds& drawn, const DrawnBounds& expected) {
    ASSERT_FALSE(drawn.empty());
    EXPECT_NEAR(drawn.minX, expected.minX, 1);
    EXPECT_NEAR(drawn.maxX, expected.maxX, 1);
    EXPECT_NEAR(drawn.minY, expected.minY, 1);
    EXPECT_NEAR(drawn.maxY, expected.maxY, 1);
}

// The files' cameras (assets/gltf: tools/make_gltf_assets.cpp): the drawn bounds are where the
// camera's projection puts the exported vertices.
TEST_F(CliCameraTest, gltfCamerasProjectAsTheFileSays) {
    constexpr uint32_t kSize = 96;
    const auto renderAndExport = [&](const std::string& file, const char* name) {
        const fs::path png = mDir / (std::string(name) + ".png");
        const fs::path obj = mDir / (std::string(name) + ".obj");
        RunResult r = run({"--validation", "render", file, "--time", "0", "--gltf-camera", "0",
                           "--background", kBackground, "--size", "96x96", "--out", png.string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        r = run({"--validation", "export", file, "--time", "0", "--out", obj.string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return std::make_pair(drawnBounds(*readImage(png)), exportedVertices(obj));
    };
    {
        // Perspective, yfov 0.6, at (0.5, 0.3, 3.5) turned 8 degrees about Y.
        SCOPED_TRACE("weights_animation.gltf");
        const auto [drawn, world] = renderAndExport(bundledGltf("weights_animation.gltf"), "persp");
        const glm::dquat turn = glm::angleAxis(glm::radians(8.0), glm::dvec3(0, 1, 0));
        std::vector<glm::dvec3> view;
        for (const glm::dvec3& p : world) {
            view.push_back(glm::inverse(turn) * (p - glm::dvec3(0.5, 0.3, 3.5)));
        }
        const double t = std::tan(0.3);
        expectBoundsNear(drawn, projectedBounds(view, kSize, [&](const glm::dvec3& q) {
                             return glm::dvec2(q.x, q.y) / (-q.z * t);
                         }));
    }
    {
        // Orthographic, ymag 5 (xmag follows the square image), at (-1.5, 1.5, 20).
        SCOPED_TRACE("hierarchy.glb");
        const auto [drawn, world] = renderAndExport(bundledGltf("hierarchy.glb"), "ortho");
        std::vector<glm::dvec3> view;
        for (const glm::dvec3& p : world) {
            view.push_back(p - glm::dvec3(-1.5, 1.5, 20.0));
        }
        expectBoundsNear(drawn, projectedBounds(view, kSize, [](const glm::dvec3& q) {
                             return glm::dvec2(q.x, q.y) / 5.0;
                         }));
    }
}

// An animated camera node is followed frame by frame: the quad of animated_camera_gltf.h lands
// where the camera of each frame's time projects it (the camera slides right, the quad left).
TEST_F(CliCameraTest, animatedGltfCameraIsFollowedPerFrame) {
    constexpr uint32_t kSize = 96;
    const fs::path file = mDir / "moving_camera.gltf";
    writeAnimatedCameraGltf(file);
    const fs::path out = mDir / "frames";
    const RunResult r =
        run({"--validation", "render", file.string(), "--frames", "3", "--gltf-camera", "0",
             "--background", kBackground, "--size", "96x96", "--no-msaa", "--out", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // An open animation over [0, 1] in 3 frames: t = 0, 0.5, 1.
    const double times[] = {0.0, 0.5, 1.0};
    for (int frame = 0; frame < 3; ++frame) {
        SCOPED_TRACE(frame);
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.png", frame);
        const std::optional<Image> image = readImage(out / name);
        ASSERT_TRUE(image);
        const glm::dvec3 eye(animatedCameraX(times[frame]), 0.0, kAnimatedCameraDistance);
        std::vector<glm::dvec3> view;
        for (const glm::dvec3 corner : {glm::dvec3(-0.5, -0.5, 0), glm::dvec3(0.5, -0.5, 0),
                                        glm::dvec3(0.5, 0.5, 0), glm::dvec3(-0.5, 0.5, 0)}) {
            view.push_back(corner - eye);
        }
        const double t = std::tan(0.5 * kAnimatedCameraYfov);
        expectBoundsNear(drawnBounds(*image),
                         projectedBounds(view, kSize, [&](const glm::dvec3& q) {
                             return glm::dvec2(q.x, q.y) / (-q.z * t);
                         }));
    }
}

// --background with A = 0: a transparent PNG whose edge pixels carry the surface's colour (no
// fringe of the background's), so two transparent backgrounds of different colours give the
// same picture; in an animation the contact sheet keeps the frames transparent inside its
// opaque border.
TEST_F(CliCameraTest, transparentBackgroundKeepsAlphaWithoutFringes) {
    const auto render = [&](const char* background, const char* name) {
        const fs::path out = mDir / name;
        const RunResult r =
            run({"--validation", "render", asset("blob_neutral.obj"), "--time", "0", "--background",
                 background, "--size", "64x64", "--out", out.string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return readImage(out);
    };
    const std::optional<Image> black = render("0,0,0,0", "black.png");
    const std::optional<Image> white = render("1,1,1,0", "white.png");
    ASSERT_TRUE(black && white);
    size_t partial = 0;
    size_t opaque = 0;
    for (size_t i = 0; i < black->rgba.size(); i += 4) {
        const uint8_t a = black->rgba[i + 3];
        ASSERT_EQ(a, white->rgba[i + 3]) << "pixel " << i / 4;
        partial += a > 0 && a < 255 ? 1 : 0;
        opaque += a == 255 ? 1 : 0;
        if (a >= 64) {
            for (size_t c = 0; c < 3; ++c) {
                EXPECT_NEAR(black->rgba[i + c], white->rgba[i + c], 8) << "pixel " << i / 4;
            }
        }
    }
    EXPECT_EQ(black->rgba[3], 0);  // the corner shows the background: transparent
    EXPECT_GT(opaque, 200u);
    EXPECT_GT(partial, 10u) << "4x MSAA edges are partly covered";

    const fs::path frames = mDir / "frames";
    const RunResult r =
        run({"--validation", "render", asset("default.json"), "--frames", "4", "--background",
             "0.2,0.4,0.6,0", "--size", "32x32", "--out", frames.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::optional<Image> sheet = readImage(frames / "contact_sheet.png");
    ASSERT_TRUE(sheet);
    EXPECT_EQ(sheet->rgba[3], 255);  // the border
    size_t transparent = 0;
    for (size_t i = 3; i < sheet->rgba.size(); i += 4) {
        transparent += sheet->rgba[i] == 0 ? 1 : 0;
    }
    EXPECT_GT(transparent, 4u * 32u * 32u / 3u);
}

// One OBJ with no --target: a mesh without targets, drawn, described and exported as it is.
TEST_F(CliCameraTest, aSingleObjIsAMeshWithoutTargets) {
    const std::string obj = asset("blob_neutral.obj");
    const fs::path png = mDir / "single.png";
    RunResult r = run({"--validation", "render", obj, "--time", "0", "--background", kBackground,
                       "--size", "64x64", "--out", png.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::optional<Image> image = readImage(png);
    ASSERT_TRUE(image);
    expectFramed(drawnBounds(*image), 64, 64);

    r = run({"--validation", "info", obj});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("0 target(s)"), std::string::npos) << r.out;

    const fs::path out = mDir / "single.obj";
    r = run({"--validation", "export", obj, "--time", "0", "--out", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::string error;
    const std::optional<Mesh> input = io::loadObj(obj, &error);
    ASSERT_TRUE(input) << error;
    const std::vector<glm::dvec3> exported = exportedVertices(out);
    ASSERT_EQ(exported.size(), input->positions.size());
    for (size_t i = 0; i < exported.size(); ++i) {
        EXPECT_NEAR(glm::length(exported[i] - glm::dvec3(input->positions[i])), 0.0, 1e-5) << i;
    }
}

// A picture with no pixel of the model says so once, with the likely cause, and --strict makes
// it an error that writes nothing. hierarchy.glb's quads face +Z and are single sided: from yaw
// 200 the camera sees their backs, which are culled; looking away from the model, nothing is in
// view. From yaw 20 below (the documented example) the model shows, and nothing is said.
TEST_F(CliCameraTest, emptyPictureWarnsWithItsCause) {
    const std::string file =
        (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / "hierarchy.glb").string();
    const auto render = [&](std::vector<std::string> view, const std::string& name) {
        std::vector<std::string> args = {"render", file,    "--time", "0",
                                         "--size", "32x24", "--out",  (mDir / name).string()};
        args.insert(args.end(), view.begin(), view.end());
        return run(args);
    };
    const RunResult shown = render({"--camera", "20,-30,16", "--fov", "35"}, "below.png");
    EXPECT_EQ(shown.exitCode, 0) << shown.err;
    EXPECT_EQ(shown.err, "");

    const RunResult behind = render({"--camera", "200,-30,12", "--fov", "30"}, "behind.png");
    EXPECT_EQ(behind.exitCode, 0) << behind.err;
    EXPECT_EQ(behind.err, "vkmorph: warning: " + file +
                              ": the still (t = 0 s) drew no pixel of the model: the camera sees "
                              "only the back of single-sided faces, which are culled (their "
                              "material says doubleSided false): move the camera to their front, "
                              "or give --no-materials to draw both sides\n");
    EXPECT_TRUE(fs::exists(mDir / "behind.png"));
    // --no-materials draws both sides: no warning.
    const RunResult bothSides =
        render({"--camera", "200,-30,12", "--fov", "30", "--no-materials"}, "both.png");
    EXPECT_EQ(bothSides.exitCode, 0) << bothSides.err;
    EXPECT_EQ(bothSides.err, "");

    const RunResult away = render({"--look-at", "0,0,30:0,0,60"}, "away.png");
    EXPECT_EQ(away.exitCode, 0) << away.err;
    EXPECT_NE(away.err.find("drew no pixel of the model: the model is outside the view"),
              std::string::npos)
        << away.err;

    // --strict: the same picture is an input error, and no file.
    const RunResult strict =
        render({"--camera", "200,-30,12", "--fov", "30", "--strict"}, "strict.png");
    expectOneErrorLine(strict, "drew no pixel of the model: the camera sees only the back");
    EXPECT_FALSE(fs::exists(mDir / "strict.png"));
    // An animation warns once for all its empty frames.
    const std::string grid =
        (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / "weights_animation.gltf").string();
    const RunResult frames = run({"render", grid, "--frames", "3", "--camera", "200,-30", "--size",
                                  "32x32", "--out", (mDir / "frames").string()});
    EXPECT_EQ(frames.exitCode, 0) << frames.err;
    EXPECT_EQ(std::count(frames.err.begin(), frames.err.end(), '\n'), 1) << frames.err;
    EXPECT_NE(frames.err.find("3 of 3 frames (0..2, the first at t = 0 s) drew no pixel"),
              std::string::npos)
        << frames.err;
}

}  // namespace
}  // namespace morph::test
