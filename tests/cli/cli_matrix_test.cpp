// Every command x every input kind x every input option, through the real binary with
// --validation. Where an option applies (the command takes it and the input kind has a use for
// it), the command succeeds and its output differs from the same command without the option, so
// an option that parses but is never wired into a command fails here. Where it does not apply,
// the command exits 2 with one error line that names the option, and writes nothing.
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_gpu_support.h"
#include "cli/xvfb_support.h"

namespace morph::test {
namespace {

enum class Kind { Obj, Scene, SceneOnGltf, Gltf, Glb };

struct Input {
    const char* name;
    Kind kind;
    bool animated;        // glTF: has an animation (the others always have a time range)
    const char* weights;  // one weight per target, different from any pose the base shows
    // Only the options that pose, time or frame the input (kPoseOptions): the skinned file's
    // case checks that the skin follows each of them, while the output options' wiring, the
    // same for every glTF file, is the plain glTF case's.
    bool poseOptionsOnly = false;
};

// weights_animation.gltf: 3 targets, animations 'cubic' and 'step' over [0, 2] s.
// hierarchy.glb: three meshes of 1 target each, no animation.
// skinned_morph.gltf: a skinned mesh of 1 target, animations 'bend' and 'reach', a camera.
const Input kInputs[] = {
    {"obj", Kind::Obj, true, "0.37"},
    {"scene", Kind::Scene, true, "0.37,0.21,0.6"},
    {"scene_on_gltf", Kind::SceneOnGltf, true, "0.37,0.21,0.6"},
    {"gltf", Kind::Gltf, true, "0.37,0.21,0.6"},
    {"glb", Kind::Glb, false, "0.37"},
    {"skinned_gltf", Kind::Gltf, true, "0.37", true},
};

const std::set<std::string> kPoseOptions = {
    "--scene", "--animation", "--loop",        "--weights", "--time",        "--frames",
    "--up",    "--camera",    "--gltf-camera", "--shading", "--no-materials"};

const char* const kCommands[] = {"render", "export", "plan", "info", "bench", "view"};

struct Option {
    const char* name;
    std::vector<std::string> args;
    // Which kinds take it; commands that do not declare it reject it at parse time.
    std::set<Kind> kinds;
    std::set<std::string> commands;
    // Whether the output must change. --scene 0 names the default scene, and --time moves
    // nothing in an asset without animation (but `info` prints the pose it asks for).
    bool changesOutput = true;
    // Options that shape an animation's outputs: they apply only to animated inputs, and both
    // runs compared (with and without the option) add `base`. "@OUT@" in an argument stands for
    // the run's output path.
    bool needsAnimation = false;
    std::vector<std::string> base = {};
};

const std::set<Kind> kAllKinds = {Kind::Obj, Kind::Scene, Kind::SceneOnGltf, Kind::Gltf, Kind::Glb};
const std::set<Kind> kGltfKinds = {Kind::Gltf, Kind::Glb};
const std::set<std::string> kAllCommands = {"render", "export", "plan", "info", "bench", "view"};

// The base pose is at t = 100.25 s, past the end of every time range: loops wrap it (OBJ to
// 0.25 s of its 2 s period), open glTF animations clamp it to their end, so --loop, --time,
// --period and --ping-pong each move the pose.
const char* const kBaseTime = "100.25";
const std::vector<std::string> kAnimation = {"--frames", "3"};

std::vector<Option> options(const Input& input) {
    return {
        {"--target", {"--target", ""}, {Kind::Obj}, kAllCommands},
        {"--scene", {"--scene", "0"}, kGltfKinds, kAllCommands, false},
        {"--animation", {"--animation", "1"}, {Kind::Gltf}, kAllCommands},
        {"--loop", {"--loop"}, {Kind::Gltf}, kAllCommands},
        {"--weights", {"--weights", input.weights}, kAllKinds, kAllCommands},
        {"--ping-pong", {"--ping-pong"}, {Kind::Obj}, kAllCommands},
        {"--period", {"--period", "1.5"}, {Kind::Obj}, kAllCommands},
        {"--time",
         {"--time", "0.7"},
         kAllKinds,
         {"render", "export", "info", "bench", "view"},
         input.animated},
        {"--frames", {"--frames", "5"}, kAllKinds, {"render", "plan", "bench", "view"}},
        // view's own: the summary line names the present mode, the panel and the path, and
        // --screenshot adds the file.
        {"--no-vsync", {"--no-vsync"}, kAllKinds, {"view"}},
        {"--no-ui", {"--no-ui"}, kAllKinds, {"view"}},
        // Every kind can carry materials (glTF's, OBJ's mtllib, a scene's meshes). The matrix's
        // inputs give none, so render's picture stays the same (MaterialRenderTest draws the
        // difference); view's summary line says whether materials are on.
        {"--no-materials", {"--no-materials"}, kAllKinds, {"render", "view"}, false},
        {"--script", {"--script", ""}, kAllKinds, {"view"}},
        {"--screenshot", {"--screenshot", ""}, kAllKinds, {"view"}},
        // The view options are render's and view's; every input kind has a picture to turn,
        // orbit, clear or shade, and the glTF files of the matrix carry a camera each
        // (tools/make_gltf_assets). view's picture is its --screenshot (kPictureOptions).
        {"--up", {"--up", "z"}, kAllKinds, {"render", "view"}},
        {"--camera", {"--camera", "120,35"}, kAllKinds, {"render", "view"}},
        {"--look-at", {"--look-at", "2,3,9:0,0,0"}, kAllKinds, {"render", "view"}},
        {"--fov", {"--fov", "90"}, kAllKinds, {"render", "view"}},
        {"--background", {"--background", "1,1,1,0"}, kAllKinds, {"render", "view"}},
        {"--gltf-camera", {"--gltf-camera", "0"}, kGltfKinds, {"render", "view"}},
        {"--shading", {"--shading", "normals"}, kAllKinds, {"render", "view"}},
        // The lit picture's tone map and exposure (the default is Khronos PBR Neutral at 0 EV).
        {"--tone-map", {"--tone-map", "aces"}, kAllKinds, {"render", "view"}},
        {"--exposure", {"--exposure", "-1"}, kAllKinds, {"render", "view"}},
        {"--png-compression", {"--png-compression", "0"}, kAllKinds, {"render"}},
        // render's --quiet drops the summary line; bench's only the progress line, which a test
        // never sees (it is drawn on terminals: CliOutputTest checks it on a pseudo-terminal).
        {"--quiet", {"--quiet"}, kAllKinds, {"render", "bench"}},
        {"--gif", {"--gif", "@OUT@.gif"}, kAllKinds, {"render"}, true, true, kAnimation},
        {"--y4m", {"--y4m", "@OUT@.y4m"}, kAllKinds, {"render"}, true, true, kAnimation},
        {"--fps",
         {"--fps", "7"},
         kAllKinds,
         {"render"},
         true,
         true,
         {"--frames", "3", "--gif", "@OUT@.gif"}},
        {"--no-frames", {"--no-frames"}, kAllKinds, {"render"}, true, true, kAnimation},
        {"--frame-range", {"--frame-range", "1:3"}, kAllKinds, {"render"}, true, true, kAnimation},
        // On a fresh folder there is nothing to remove (CliOutputTest removes stale frames).
        {"--overwrite", {"--overwrite"}, kAllKinds, {"render"}, false, true, kAnimation},
    };
}

// The options whose effect on `view` is in the picture alone: both view runs compared (with and
// without the option) write a --screenshot.
const std::set<std::string> kPictureOptions = {
    "--up", "--camera", "--look-at", "--fov", "--background", "--gltf-camera", "--shading"};

// Whether an option makes `render` write an animation (a folder) rather than a still.
bool rendersAnimation(const std::string& option) {
    return option == "--frames" || option == "--gif" || option == "--y4m" || option == "--fps" ||
           option == "--no-frames" || option == "--frame-range" || option == "--overwrite";
}

class CliMatrixTest : public CliGpuTest,
                      public ::testing::WithParamInterface<std::tuple<const char*, Input>> {
protected:
    static void TearDownTestSuite() { sXvfb.reset(); }
    // view's X server, started by the first view case.
    static std::unique_ptr<XvfbServer> sXvfb;

    void SetUp() override {
        CliGpuTest::SetUp();
        mExe = VKMORPH_PLAIN_EXE;  // cli_support.h: the option wiring, not new code
        if (IsSkipped() || HasFailure()) {
            return;
        }
        // A scene that moves and morphs a glTF mesh: the asset is copied beside it, because a
        // scene names only files in its own folder.
        fs::copy_file(gltf("weights_animation.gltf"), mDir / "body.gltf");
        std::ofstream(mDir / "on_gltf.json") << R"({
    "mesh": {"gltf": "body.gltf"},
    "duration": 2.0, "loop": true, "path": "linear",
    "keyframes": [{"t": 0, "position": [0, 0, 0]}, {"t": 1, "position": [1, 0.5, 0]},
                  {"t": 2, "position": [0, 0, 0]}],
    "weights": [{"target": 1, "keyframes": [{"t": 0, "w": 0}, {"t": 1, "w": 1}, {"t": 2, "w": 0}]}]
})";
    }

    static std::string gltf(const char* name) {
        return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / name).string();
    }

    std::vector<std::string> inputArgs(const Input& input) const {
        switch (input.kind) {
            case Kind::Obj:
                return {asset("blob_neutral.obj"), "--target", asset("blob_cube.obj")};
            case Kind::Scene:
                return {asset("default.json")};
            case Kind::SceneOnGltf:
                return {(mDir / "on_gltf.json").string()};
            case Kind::Gltf:
                return {gltf(input.name == std::string("skinned_gltf") ? "skinned_morph.gltf"
                                                                       : "weights_animation.gltf")};
            case Kind::Glb:
                return {gltf("hierarchy.glb")};
        }
        return {};
    }

    // The command's base arguments: the pose or frame count it needs, and where it writes.
    std::vector<std::string> baseArgs(const std::string& command, const std::string& option,
                                      const fs::path& out) const {
        std::vector<std::string> args;
        const bool timing = option == "--time" || rendersAnimation(option);
        if ((command == "render" || command == "export" || command == "bench" ||
             command == "view") &&
            !timing) {
            args = {"--time", kBaseTime};
        }
        if (command == "plan" && option != "--frames") {
            args = {"--frames", "3"};
        }
        if (command == "render") {
            args.insert(args.end(),
                        {"--size", "24x24", "--no-msaa", "--out",
                         rendersAnimation(option) ? out.string() : out.string() + ".png"});
        }
        if (command == "export") {
            args.insert(args.end(), {"--out", out.string() + ".obj"});
        }
        if (command == "bench") {
            args.insert(args.end(), {"--repeat", "1", "--paths", "compute", "--size", "16x16",
                                     "--json", out.string() + ".json"});
        }
        if (command == "view") {
            if (option != "--frames") {
                args.insert(args.end(), {"--frames", "2"});
            }
            args.insert(args.end(), {"--size", "32x32", "--no-msaa"});
        }
        return args;
    }

    // What the command produced: the files it wrote (in name order) and its stdout, with the
    // export comment lines left out (they name the time and weights even when the mesh is the
    // same).
    static std::string outputOf(const fs::path& out, const RunResult& r) {
        if (fs::exists(out.string() + ".json")) {
            // bench: its times differ on every run; what it measured (the frames' weights and
            // transforms) is what an option must change. The times of the frames are left out
            // like export's comments: a still of an unanimated asset is the same at any time.
            nlohmann::json input =
                nlohmann::json::parse(readFile(out.string() + ".json"), nullptr, false)["input"];
            for (nlohmann::json& frame : input["frames"]) {
                frame.erase("time");
            }
            return input.dump();
        }
        std::string text = r.out;
        // Frames by name; the files beside the folder by their role, since each run names its
        // own.
        std::vector<std::pair<std::string, fs::path>> files;
        if (fs::is_directory(out)) {
            for (const auto& entry : fs::directory_iterator(out)) {
                files.emplace_back(entry.path().filename().string(), entry.path());
            }
        }
        for (const char* ext : {".png", ".obj", ".gif", ".y4m"}) {
            if (fs::exists(out.string() + ext)) {
                files.emplace_back(std::string("file") + ext, out.string() + ext);
            }
        }
        std::sort(files.begin(), files.end());
        for (const auto& [label, file] : files) {
            std::istringstream lines(readFile(file));
            text += "\n== " + label + "\n";
            for (std::string line; std::getline(lines, line);) {
                if (line.rfind("#", 0) != 0) {
                    text += line + "\n";
                }
            }
        }
        // The paths of this run's outputs appear in "wrote ..." lines; compare content only.
        for (std::string stem : {out.string() + ".png", out.string() + ".obj",
                                 out.string() + ".gif", out.string() + ".y4m", out.string()}) {
            for (size_t at; (at = text.find(stem)) != std::string::npos;) {
                text.replace(at, stem.size(), "OUT");
            }
        }
        return text;
    }
};

TEST_P(CliMatrixTest, everyOptionWorksWhereItAppliesAndIsRejectedElsewhere) {
    const std::string command = std::get<0>(GetParam());
    const Input input = std::get<1>(GetParam());
    const std::vector<std::string> inputArguments = inputArgs(input);

    auto runWith = [&](const std::vector<std::string>& extra, const std::string& option,
                       const fs::path& out) {
        std::vector<std::string> args = {"--validation", command};
        args.insert(args.end(), inputArguments.begin(), inputArguments.end());
        args.insert(args.end(), extra.begin(), extra.end());
        const std::vector<std::string> base = baseArgs(command, option, out);
        args.insert(args.end(), base.begin(), base.end());
        if (command == "view") {
            return runWithEnv({"DISPLAY=" + sXvfb->display()}, args);
        }
        // bench's bandwidth triad on small arrays: these runs compare no speeds.
        return command == "bench" ? runWithEnv({"VKMORPH_BENCH_TRIAD_MIB=16"}, args) : run(args);
    };
    if (command == "view" && !sXvfb) {
        std::string reason;
        sXvfb = XvfbServer::start(&reason);
        if (!sXvfb) {
            if (inContinuousIntegration()) {
                FAIL() << "CI needs Xvfb for view: " << reason;
            }
            GTEST_SKIP() << "no X server for view's window: " << reason;
        }
    }

    const fs::path baseOut = mDir / "base";
    const RunResult base = runWith({}, "", baseOut);
    if (command == std::string("plan") && !input.animated) {
        // `plan` always has --frames, and an input without a time range has no frames.
        expectOneErrorLine(base, "--frames needs an animation");
        return;
    }
    ASSERT_EQ(base.exitCode, 0) << base.err;
    const std::string baseOutput = outputOf(baseOut, base);

    size_t applied = 0;
    for (Option option : options(input)) {
        if (input.poseOptionsOnly && kPoseOptions.count(option.name) == 0) {
            continue;
        }
        SCOPED_TRACE(command + " " + input.name + " " + option.name);
        if (option.args[0] == "--target") {
            option.args[1] = asset("blob_star.obj");
        }
        if (option.args[0] == "--script") {
            option.args[1] = (mDir / "next_path.txt").string();
            std::ofstream(option.args[1]) << "0 key p\n";
        }
        const fs::path out = mDir / (std::string("with") + option.name);
        if (option.args[0] == "--screenshot") {
            option.args[1] = out.string() + ".png";
        }
        if (command == "view" && kPictureOptions.count(option.args[0]) > 0) {
            option.base = {"--screenshot", "@OUT@.png"};
        }
        const auto withOut = [](std::vector<std::string> args, const fs::path& path) {
            for (std::string& a : args) {
                if (a.rfind("@OUT@", 0) == 0) {
                    a = path.string() + a.substr(5);
                }
            }
            return args;
        };
        const bool applies =
            option.commands.count(command) > 0 && option.kinds.count(input.kind) > 0 &&
            // Only an animated asset has something for --animation, --loop and the options of
            // animations to act on.
            (input.animated || (option.args[0] != "--loop" && !option.needsAnimation)) &&
            // view's --frames counts window frames, which a still has too.
            (input.animated || option.args[0] != "--frames" || command == "view") &&
            // An OBJ pose set moves only by its weights, so fixed --weights and frames (which
            // `plan` always has) exclude each other.
            !(input.kind == Kind::Obj && option.args[0] == "--weights" && command == "plan");
        if (!applies) {
            const RunResult r = runWith(withOut(option.args, out), option.name, out);
            expectOneErrorLine(r, option.name);
            EXPECT_FALSE(fs::exists(out)) << out;
            for (const char* ext : {".png", ".obj", ".json", ".gif", ".y4m"}) {
                EXPECT_FALSE(fs::exists(out.string() + ext)) << ext;
            }
            continue;
        }
        ++applied;
        std::string comparedOutput = baseOutput;
        std::vector<std::string> args = option.args;
        if (!option.base.empty()) {
            const fs::path optionBaseOut = mDir / (std::string("without") + option.name);
            const RunResult optionBase =
                runWith(withOut(option.base, optionBaseOut), option.name, optionBaseOut);
            ASSERT_EQ(optionBase.exitCode, 0) << optionBase.err;
            comparedOutput = outputOf(optionBaseOut, optionBase);
            args.insert(args.begin(), option.base.begin(), option.base.end());
        }
        const RunResult r = runWith(withOut(args, out), option.name, out);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::string output = outputOf(out, r);
        // `info` shows the pose only when asked for one, so --time always adds to its output.
        const bool changes =
            (option.changesOutput && !(option.args[0] == "--quiet" && command == "bench")) ||
            (option.args[0] == "--time" && command == "info") ||
            // A glTF mesh always has a material (the spec's default where it names none), so
            // --no-materials changes its picture; the bundled OBJ poses have no mtllib and draw
            // classic either way (view still says "materials off" in its summary line).
            (option.args[0] == "--no-materials" &&
             (command == "view" || input.kind == Kind::Gltf || input.kind == Kind::Glb ||
              input.kind == Kind::SceneOnGltf));
        if (changes) {
            EXPECT_NE(output, comparedOutput) << "the option left the output unchanged";
        } else {
            EXPECT_EQ(output, comparedOutput);
        }
        if (option.args[0] == "--frames" && command == "render") {
            EXPECT_TRUE(fs::exists(out / "frame_0004.png"));
            EXPECT_FALSE(fs::exists(out / "frame_0005.png"));
        }
    }
    EXPECT_GT(applied, 0u) << "no option applied: the matrix checked nothing";
}

std::unique_ptr<XvfbServer> CliMatrixTest::sXvfb;

// `diff` takes two PNG images, not an input: every input option is a one-line usage error naming
// it, and its own options change its output (or, --out, write the heat map). The input commands
// in turn reject diff's options by name.
using CliMatrixDiffTest = CliTest;

TEST_F(CliMatrixDiffTest, diffTakesItsOwnOptionsAndRejectsTheInputOnes) {
    const std::string expected = asset("golden/default/cube_256x256.png");
    const std::string actual = asset("golden/default/star_twist_256x256.png");
    const RunResult base = run({"diff", expected, actual});
    ASSERT_EQ(base.exitCode, 1) << base.err;  // two different poses: outside tolerance 0
    const Input anyInput = kInputs[0];
    for (Option option : options(anyInput)) {
        SCOPED_TRACE(option.name);
        if (option.args[0] == "--target") {
            option.args[1] = asset("blob_star.obj");
        }
        std::vector<std::string> args = {"diff", expected, actual};
        args.insert(args.end(), option.args.begin(), option.args.end());
        expectOneErrorLine(run(args), option.name);
    }
    const std::vector<std::vector<std::string>> own = {{"--tolerance", "200"},
                                                       {"--max-fraction", "0.9"}};
    for (const std::vector<std::string>& option : own) {
        SCOPED_TRACE(option[0]);
        std::vector<std::string> args = {"diff", expected, actual};
        args.insert(args.end(), option.begin(), option.end());
        const RunResult r = run(args);
        EXPECT_EQ(r.err.find("error"), std::string::npos) << r.err;
        EXPECT_NE(r.out, base.out) << "the option left the output unchanged";
    }
    const fs::path heat = mDir / "heat.png";
    const RunResult withOut = run({"diff", expected, actual, "--out", heat.string()});
    EXPECT_EQ(withOut.exitCode, 1);
    EXPECT_TRUE(fs::exists(heat));
    for (const char* command : kCommands) {
        for (const char* option : {"--tolerance", "--max-fraction"}) {
            SCOPED_TRACE(std::string(command) + " " + option);
            expectOneErrorLine(run({command, asset("bounce.json"), option, "1"}), option);
        }
    }
}

std::string caseName(const ::testing::TestParamInfo<CliMatrixTest::ParamType>& info) {
    return std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(AllCommandsAllInputs, CliMatrixTest,
                         ::testing::Combine(::testing::ValuesIn(kCommands),
                                            ::testing::ValuesIn(kInputs)),
                         caseName);

}  // namespace
}  // namespace morph::test
