// `vkmorph view` for real: a window on an Xvfb server the suite starts itself, lavapipe
// presenting to it, validation (synchronization included) on. Each run draws frames, reads the
// last one back from the swapchain (--screenshot) and must match `render` of the same frame
// within the golden-image tolerance; resizes, a minimize/restore and path switches come from a
// --script of timed events.
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "app/view/orbit_camera.h"
#include "cli/animated_camera_gltf.h"
#include "cli/cli_gpu_support.h"
#include "cli/xvfb_support.h"
#include "gpu/image_checks.h"
#include "io/image_io.h"

namespace morph::test {
namespace {

struct ViewInput {
    const char* name;
    std::vector<std::string> args;  // relative to assets/
};

const ViewInput kViewInputs[] = {
    {"obj_pair", {"blob_neutral.obj", "--target", "blob_star.obj"}},
    {"scene", {"default.json"}},
    {"gltf", {"gltf/weights_animation.gltf"}},
};

const char* const kViewPaths[] = {"vertex", "compute", "cpu"};

// The frames the comparisons use: `render --frames N` frame N/4 against `view` paused at its
// time, with N the frame count the view frames its camera on (so both see the same camera).
constexpr uint32_t kRenderFrames = morph::app::view::kViewFramingFrames;
constexpr uint32_t kComparedFrame = kRenderFrames / 4;
constexpr const char* kSize = "96x96";

class CliViewTest : public CliGpuTest {
protected:
    static void SetUpTestSuite() {
        std::string reason;
        sServer = XvfbServer::start(&reason);
        sReason = reason;
    }
    static void TearDownTestSuite() { sServer.reset(); }

    void SetUp() override {
        CliGpuTest::SetUp();
        if (IsSkipped() || HasFailure()) {
            return;
        }
        if (!sServer) {
            if (inContinuousIntegration()) {
                FAIL() << "CI needs Xvfb for the view tests: " << sReason;
            }
            GTEST_SKIP() << "no X server for the window: " << sReason;
        }
    }

    std::vector<std::string> inputArgs(const ViewInput& input) const {
        std::vector<std::string> args;
        for (const std::string& a : input.args) {
            args.push_back(a.rfind("--", 0) == 0 ? a : asset(a.c_str()));
        }
        return args;
    }

    RunResult view(const std::vector<std::string>& args) {
        std::vector<std::string> all = {"--validation", "view"};
        all.insert(all.end(), args.begin(), args.end());
        return runWithEnv({"DISPLAY=" + sServer->display()}, all);
    }

    fs::path writeScript(const std::string& name, const std::string& text) {
        const fs::path path = mDir / name;
        std::ofstream(path) << text;
        return path;
    }

    // The time of frame j of `render --frames N`, as `plan` prints it (its second column).
    std::string frameTime(const std::vector<std::string>& input, uint32_t frame) {
        std::vector<std::string> args = {"plan"};
        args.insert(args.end(), input.begin(), input.end());
        args.insert(args.end(), {"--frames", std::to_string(kRenderFrames)});
        const RunResult r = run(args);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        std::istringstream lines(r.out);
        std::string line;
        std::getline(lines, line);  // the header
        for (uint32_t j = 0; j <= frame && std::getline(lines, line); ++j) {
        }
        const size_t first = line.find(',');
        return line.substr(first + 1, line.find(',', first + 1) - first - 1);
    }

    // `render`'s frame kComparedFrame of kRenderFrames at the view's size.
    Image renderReference(const std::vector<std::string>& input, const std::string& path,
                          const std::string& size, const std::string& label = "") {
        std::vector<std::string> args = {"--validation", "render"};
        args.insert(args.end(), input.begin(), input.end());
        const fs::path out = mDir / ("render_" + path + "_" + size + label);
        args.insert(args.end(), {"--frames", std::to_string(kRenderFrames), "--size", size,
                                 "--path", path, "--out", out.string()});
        const RunResult r = run(args);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04u.png", kComparedFrame);
        return readImage(out / name);
    }

    static Image readImage(const fs::path& path) {
        std::string error;
        std::optional<Image> image = io::readPng(path, &error);
        EXPECT_TRUE(image) << error;
        return image ? *image : Image{};
    }

    static void expectCleanRun(const RunResult& r) {
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
        EXPECT_NE(r.out.find("view: drew"), std::string::npos) << r.out;
    }

    static std::unique_ptr<XvfbServer> sServer;
    static std::string sReason;
};

std::unique_ptr<XvfbServer> CliViewTest::sServer;
std::string CliViewTest::sReason;

class CliViewPathTest : public CliViewTest,
                        public ::testing::WithParamInterface<std::tuple<const char*, ViewInput>> {};

TEST_P(CliViewPathTest, windowFrameMatchesHeadlessRender) {
    const std::string path = std::get<0>(GetParam());
    const std::vector<std::string> input = inputArgs(std::get<1>(GetParam()));
    const std::string time = frameTime(input, kComparedFrame);
    // Paused before the first frame, so every frame shows the same time.
    const fs::path script = writeScript("pause.txt", "0 key space\n");
    const fs::path shot = mDir / "shot.png";
    std::vector<std::string> args = input;
    args.insert(args.end(),
                {"--path", path, "--time", time, "--frames", "4", "--size", kSize, "--no-ui",
                 "--script", script.string(), "--screenshot", shot.string()});
    const RunResult r = view(args);
    expectCleanRun(r);
    EXPECT_NE(r.out.find("drew 4 frame(s)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(path + " path"), std::string::npos) << r.out;
    const Image window = readImage(shot);
    const ImageVerdict verdict = goldenVerdict(renderReference(input, path, kSize), window);
    EXPECT_TRUE(verdict.ok) << verdict.message;
}

std::string pathCaseName(const ::testing::TestParamInfo<CliViewPathTest::ParamType>& info) {
    return std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(EveryPathEveryKind, CliViewPathTest,
                         ::testing::Combine(::testing::ValuesIn(kViewPaths),
                                            ::testing::ValuesIn(kViewInputs)),
                         pathCaseName);

// render's view options mean the same in view: --camera and --fov place the initial orbit
// camera, --background is the clear colour, --shading picks the view, --tone-map and
// --exposure map the lit picture's light; the window's frame
// matches render's with the same options, and differs from render's without them.
class CliViewShadingTest : public CliViewTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(CliViewShadingTest, viewOptionsMatchRenderWithTheSameOptions) {
    const std::vector<std::string> input = inputArgs(kViewInputs[2]);
    // The tone map and exposure change the lit picture only; the other views show data. The
    // camera sees the front of the file's single-sided sheet (from 120,35 every view culls it).
    const std::vector<std::string> options = {
        "--camera",  "30,35",    "--fov",      "60",   "--background", "0.9,0.8,0.1",
        "--shading", GetParam(), "--tone-map", "aces", "--exposure",   "0.5"};
    const std::string time = frameTime(input, kComparedFrame);
    const fs::path script = writeScript("pause.txt", "0 key space\n");
    const fs::path shot = mDir / "shot.png";
    std::vector<std::string> args = input;
    args.insert(args.end(), options.begin(), options.end());
    args.insert(args.end(), {"--time", time, "--frames", "4", "--size", kSize, "--no-ui",
                             "--script", script.string(), "--screenshot", shot.string()});
    const RunResult r = view(args);
    expectCleanRun(r);
    std::vector<std::string> withOptions = input;
    withOptions.insert(withOptions.end(), options.begin(), options.end());
    const Image window = readImage(shot);
    const ImageVerdict same =
        goldenVerdict(renderReference(withOptions, "vertex", kSize, "_options"), window);
    EXPECT_TRUE(same.ok) << same.message;
    EXPECT_FALSE(goldenVerdict(renderReference(input, "vertex", kSize), window).ok);
}

INSTANTIATE_TEST_SUITE_P(EveryShading, CliViewShadingTest,
                         ::testing::Values("lit", "normals", "wireframe", "uv", "weights"));

// --gltf-camera: the view looks through the file's camera, following its animated node: paused
// at t = 1 the window shows what render's still at t = 1 shows (the node's place then, not at
// the start).
TEST_F(CliViewTest, gltfCameraFollowsItsAnimatedNode) {
    const fs::path file = mDir / "moving_camera.gltf";
    writeAnimatedCameraGltf(file);
    const fs::path script = writeScript("pause.txt", "0 key space\n");
    const fs::path shot = mDir / "shot.png";
    const RunResult r =
        view({file.string(), "--gltf-camera", "0", "--time", "1", "--frames", "3", "--size", kSize,
              "--no-ui", "--script", script.string(), "--screenshot", shot.string()});
    expectCleanRun(r);
    const fs::path still = mDir / "still.png";
    const auto renderAt = [&](const char* t, const fs::path& out) {
        const RunResult rendered = run({"--validation", "render", file.string(), "--gltf-camera",
                                        "0", "--time", t, "--size", kSize, "--out", out.string()});
        EXPECT_EQ(rendered.exitCode, 0) << rendered.err;
        return readImage(out);
    };
    const Image window = readImage(shot);
    const ImageVerdict atOne = goldenVerdict(renderAt("1", still), window);
    EXPECT_TRUE(atOne.ok) << atOne.message;
    EXPECT_FALSE(goldenVerdict(renderAt("0", mDir / "start.png"), window).ok);
}

TEST_F(CliViewTest, resizeAndMinimizeKeepRendering) {
    const std::vector<std::string> input = inputArgs(kViewInputs[1]);
    const std::string time = frameTime(input, kComparedFrame);
    const fs::path script = writeScript("events.txt",
                                        "0 key space\n"
                                        "2 resize 150x90\n"
                                        "5 minimize\n"
                                        "8 restore\n"
                                        "10 resize 120x72\n");
    const fs::path shot = mDir / "shot.png";
    std::vector<std::string> args = input;
    args.insert(args.end(), {"--time", time, "--frames", "14", "--size", kSize, "--no-ui",
                             "--script", script.string(), "--screenshot", shot.string()});
    const RunResult r = view(args);
    expectCleanRun(r);
    // Frames 5..7 had no framebuffer; the rest were drawn, across two resizes.
    EXPECT_NE(r.out.find("drew 11 frame(s), skipped 3 while minimized"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("120x72"), std::string::npos) << r.out;
    const Image window = readImage(shot);
    EXPECT_EQ(window.width, 120u);
    EXPECT_EQ(window.height, 72u);
    const ImageVerdict verdict = goldenVerdict(renderReference(input, "vertex", "120x72"), window);
    EXPECT_TRUE(verdict.ok) << verdict.message;
}

TEST_F(CliViewTest, pathSwitchMidRunKeepsThePicture) {
    const std::vector<std::string> input = inputArgs(kViewInputs[2]);
    const std::string time = frameTime(input, kComparedFrame);
    // P cycles vertex -> compute -> cpu; the screenshot is of the cpu path's frame.
    const fs::path script = writeScript("switch.txt", "0 key space\n3 key p\n6 key p\n");
    const fs::path shot = mDir / "shot.png";
    std::vector<std::string> args = input;
    args.insert(args.end(), {"--time", time, "--frames", "9", "--size", kSize, "--no-ui",
                             "--script", script.string(), "--screenshot", shot.string()});
    const RunResult r = view(args);
    expectCleanRun(r);
    EXPECT_NE(r.out.find("cpu path"), std::string::npos) << r.out;
    const ImageVerdict verdict =
        goldenVerdict(renderReference(input, "vertex", kSize), readImage(shot));
    EXPECT_TRUE(verdict.ok) << verdict.message;
}

TEST_F(CliViewTest, upAxisKeyTurnsTheModelAndTurnsItBack) {
    const std::vector<std::string> input = inputArgs(kViewInputs[0]);
    const std::string time = frameTime(input, kComparedFrame);
    const Image reference = renderReference(input, "vertex", kSize);
    auto shotWith = [&](const std::string& events, const std::string& name) {
        const fs::path script = writeScript(name + ".txt", events);
        const fs::path shot = mDir / (name + ".png");
        std::vector<std::string> args = input;
        args.insert(args.end(), {"--time", time, "--frames", "4", "--size", kSize, "--no-ui",
                                 "--script", script.string(), "--screenshot", shot.string()});
        expectCleanRun(view(args));
        return readImage(shot);
    };
    // Z up turns the Y-up blob on its side; a second press (Y up again) is the render frame.
    EXPECT_FALSE(goldenVerdict(reference, shotWith("0 key space\n1 key y\n", "z_up")).ok);
    const ImageVerdict back =
        goldenVerdict(reference, shotWith("0 key space\n1 key y\n2 key y\n", "y_up"));
    EXPECT_TRUE(back.ok) << back.message;
}

TEST_F(CliViewTest, panelIsDrawnOverTheFrame) {
    const std::vector<std::string> input = inputArgs(kViewInputs[0]);
    const fs::path withPanel = mDir / "panel.png";
    const fs::path without = mDir / "bare.png";
    std::vector<std::string> args = input;
    args.insert(args.end(), {"--time", "0.5", "--frames", "2", "--size", "320x240"});
    std::vector<std::string> panelArgs = args;
    panelArgs.insert(panelArgs.end(), {"--screenshot", withPanel.string()});
    expectCleanRun(view(panelArgs));
    args.insert(args.end(), {"--no-ui", "--screenshot", without.string()});
    expectCleanRun(view(args));
    const std::optional<io::ImageComparison> comparison =
        io::compareImages(readImage(without), readImage(withPanel), 8);
    ASSERT_TRUE(comparison);
    // The panel covers a good part of a small window.
    EXPECT_GT(comparison->differingFraction, 0.05);
}

// With the panel shown the model is framed in the columns beside it, at the 640x480 as
// at any size: no model pixel touches the panel's side, and the model's horizontal centre is
// the free part's. The panel shows the time of the frame it is drawn over (the summary line
// prints both).
TEST_F(CliViewTest, modelIsFramedBesideThePanelWhichShowsItsFrame) {
    const fs::path shot = mDir / "panel.png";
    std::vector<std::string> args = inputArgs(kViewInputs[2]);
    args.insert(args.end(), {"--time", "0.5", "--frames", "3", "--size", "640x480", "--screenshot",
                             shot.string()});
    const RunResult r = view(args);
    expectCleanRun(r);
    std::smatch match;
    ASSERT_TRUE(
        std::regex_search(r.out, match,
                          std::regex("last frame: t=([0-9.]+) s,.*panel shown \\(t=([0-9.]+) "
                                     "s\\), model framed in columns ([0-9]+)\\.\\.([0-9]+)")))
        << r.out;
    EXPECT_EQ(match[1].str(), match[2].str()) << r.out;
    const int left = std::stoi(match[3]);
    const int right = std::stoi(match[4]);
    EXPECT_GT(left, 300);  // the panel's width and its margins
    EXPECT_EQ(right, 640);

    const Image image = readImage(shot);
    ASSERT_EQ(image.width, 640u);
    const auto at = [&](uint32_t x, uint32_t y, int c) {
        return int{image.rgba[(size_t{y} * image.width + x) * 4 + static_cast<size_t>(c)]};
    };
    // The bottom right corner is background (the framing leaves 5 % of each side free).
    double sumX = 0.0;
    size_t count = 0;
    uint32_t minX = image.width;
    for (uint32_t y = 0; y < image.height; ++y) {
        for (uint32_t x = static_cast<uint32_t>(left); x < image.width; ++x) {
            bool model = false;
            for (int c = 0; c < 3; ++c) {
                model =
                    model || std::abs(at(x, y, c) - at(image.width - 1, image.height - 1, c)) > 2;
            }
            if (model) {
                sumX += x;
                ++count;
                minX = std::min(minX, x);
            }
        }
    }
    ASSERT_GT(count, 1000u);
    EXPECT_GT(minX, static_cast<uint32_t>(left) + 4) << "the model runs under the panel";
    EXPECT_NEAR(sumX / static_cast<double>(count), 0.5 * (left + right), 0.1 * (right - left));
}

TEST_F(CliViewTest, badScriptLineIsOneUsageError) {
    const fs::path script = writeScript("bad.txt", "0 key space\n3 jump\n");
    std::vector<std::string> args = inputArgs(kViewInputs[0]);
    args.insert(args.end(), {"--frames", "2", "--script", script.string()});
    expectOneErrorLine(view(args), "bad.txt:2");
}

}  // namespace

// Needs no display and no device: the one line that says why and points to `render`.
TEST_F(CliTest, viewWithoutDisplaySaysSoAndSuggestsRender) {
    const RunResult r = runWithEnv({"DISPLAY=", "WAYLAND_DISPLAY="},
                                   {"view", asset("default.json"), "--frames", "1"});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("no window can be opened"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("render"), std::string::npos) << r.err;
}

}  // namespace morph::test
