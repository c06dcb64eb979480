// Errors that help: typos get the nearest known name with the words in the user's order; a file
// whose content decides another kind than its name says gets a message naming the kind found;
// each command checks --out against what it writes; `info` shows instances by name, the world
// bounds and the weights at --time; `plan` reports the analytic speed and every weight.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "cli/cli_support.h"
#include "io/obj_loader.h"
#include "test_data.h"

namespace morph::test {
namespace {

TEST_F(CliTest, typosSuggestTheNearestCommandOrOptionInTheWordsOrder) {
    const std::string n = asset("blob_neutral.obj");
    const std::string t = asset("blob_cube.obj");
    const std::string png = (mDir / "x.png").string();
    expectOneErrorLine(run({"rendr", n}), "unknown command 'rendr'; did you mean render?");
    expectOneErrorLine(run({"--gpu", "0", "plna", n}),
                       "unknown command 'plna'; did you mean plan?");
    const RunResult weights = run({"render", n, "--target", t, "--wieghts", "0.5", "--out", png});
    expectOneErrorLine(weights, "unknown option --wieghts for render; did you mean --weights?");
    EXPECT_EQ(weights.err.find("0.5"), std::string::npos) << weights.err;
    expectOneErrorLine(run({"plan", asset("bounce.json"), "--frame", "3"}),
                       "unknown option --frame for plan; did you mean --frames?");
    expectOneErrorLine(run({"--valdation", "info", n}),
                       "unknown option --valdation; did you mean --validation?");
    // The program's own options are known after the command too (a command passes them up).
    expectOneErrorLine(run({"info", n, "--strct"}), "did you mean --strict?");
    // Nothing near: no guess.
    const RunResult far = run({"frobnicate"});
    expectOneErrorLine(far, "unknown command 'frobnicate'");
    EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
    const RunResult option = run({"info", n, "--colour", "red"});
    expectOneErrorLine(option, "unknown option --colour for info");
    EXPECT_EQ(option.err.find("did you mean"), std::string::npos) << option.err;
    // An option of another command is unknown here, and named so.
    expectOneErrorLine(run({"info", n, "--size", "8x8"}), "unknown option --size for info");
    EXPECT_FALSE(fs::exists(png));
}

TEST_F(CliTest, aKindFoundByContentIsNamedInTheMessage) {
    // JSON named .obj: read as a scene, and the message says so instead of a raw parser tag.
    const fs::path json = mDir / "x.obj";
    std::ofstream(json) << "{\"mesh\": ";
    const RunResult info = run({"info", json.string()});
    expectOneErrorLine(info, "x.obj (read by content as a scene file: the content is JSON");
    EXPECT_NE(info.err.find("not valid JSON"), std::string::npos) << info.err;
    EXPECT_EQ(info.err.find("json.exception"), std::string::npos) << info.err;

    // A glTF asset named .bin takes --time like any glTF asset, and info names what it found.
    const fs::path bin = mDir / "x.bin";
    fs::copy_file(asset("gltf/weights_animation.gltf"), bin);
    const RunResult gltf = run({"info", bin.string(), "--time", "0"});
    EXPECT_EQ(gltf.exitCode, 0) << gltf.err;
    EXPECT_NE(gltf.out.find("read by content as a glTF asset: the content is glTF JSON"),
              std::string::npos)
        << gltf.out;
    expectOneErrorLine(run({"info", bin.string(), "--ping-pong"}),
                       "x.bin is a glTF asset (read by content as a glTF asset");

    // OBJ text named .json.
    const fs::path text = mDir / "y.json";
    fs::copy_file(asset("blob_neutral.obj"), text);
    expectOneErrorLine(
        run({"info", text.string()}),
        "y.json (read as a scene file by its name, but the content is text, not JSON)");
}

TEST_F(CliTest, listedMessagesSayWhatIsWrong) {
    const std::string n = asset("blob_neutral.obj");
    const std::string t = asset("blob_cube.obj");
    // --out is checked against what the command writes.
    const fs::path png = mDir / "x.png";
    expectOneErrorLine(run({"export", n, "--target", t, "--weights", "1", "--out", png.string()}),
                       "--out " + png.string() + ": export writes an OBJ mesh; name it .obj");
    EXPECT_FALSE(fs::exists(png));
    const fs::path obj = mDir / "x.obj";
    expectOneErrorLine(run({"render", n, "--target", t, "--weights", "1", "--out", obj.string()}),
                       "a still image needs a FILE.png");
    EXPECT_FALSE(fs::exists(obj));
    // Both: then it is the one to drop.
    expectOneErrorLine(run({"render", n, "--target", t, "--weights", "1", "--frames", "2", "--out",
                            (mDir / "frames").string()}),
                       "not both");
}

// The numbers after "label (" on the line that starts with `prefix`, e.g. the min and max of the
// world bounds.
std::vector<double> numbersAfter(const std::string& text, const std::string& prefix,
                                 const std::string& label) {
    std::istringstream lines(text);
    std::vector<double> values;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind(prefix, 0) != 0) {
            continue;
        }
        const size_t at = line.find(label + " (");
        if (at == std::string::npos) {
            continue;
        }
        std::istringstream numbers(line.substr(at + label.size() + 2));
        for (double v; numbers >> v;) {
            values.push_back(v);
            numbers.ignore(2, ',');
        }
    }
    return values;
}

TEST_F(CliTest, infoShowsInstancesWorldBoundsAndTheWeightsAtTime) {
    // An OBJ pose set at weight 1 is the target pose: its bounds are the cube's own.
    const RunResult cube = run(
        {"info", asset("blob_neutral.obj"), "--target", asset("blob_cube.obj"), "--weights", "1"});
    ASSERT_EQ(cube.exitCode, 0) << cube.err;
    std::string error;
    const std::optional<Mesh> mesh = io::loadObj(asset("blob_cube.obj"), &error);
    ASSERT_TRUE(mesh) << error;
    glm::vec3 lo(INFINITY);
    glm::vec3 hi(-INFINITY);
    for (const glm::vec3& p : mesh->positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const std::vector<double> minimum = numbersAfter(cube.out, "world bounds", "min");
    const std::vector<double> maximum = numbersAfter(cube.out, "world bounds", "max");
    ASSERT_EQ(minimum.size(), 3u) << cube.out;
    ASSERT_EQ(maximum.size(), 3u) << cube.out;
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(minimum[c], lo[c], 1e-5 * (1.0 + std::abs(lo[c]))) << cube.out;
        EXPECT_NEAR(maximum[c], hi[c], 1e-5 * (1.0 + std::abs(hi[c]))) << cube.out;
    }

    // glTF: every drawn instance by node name, and the weights at --time.
    const RunResult glb = run({"info", asset("gltf/hierarchy.glb")});
    ASSERT_EQ(glb.exitCode, 0) << glb.err;
    EXPECT_NE(glb.out.find("instances: 5"), std::string::npos) << glb.out;
    EXPECT_NE(glb.out.find("  instance 1 child_a1.quad.0: 4 vertices, 1 target"), std::string::npos)
        << glb.out;
    EXPECT_NE(glb.out.find("world bounds at t = 0 s: min ("), std::string::npos) << glb.out;
    const RunResult timed = run({"info", asset("gltf/weights_animation.gltf"), "--time", "0.5"});
    ASSERT_EQ(timed.exitCode, 0) << timed.err;
    EXPECT_NE(timed.out.find("at t = 0.5 s:"), std::string::npos) << timed.out;
    EXPECT_NE(timed.out.find("weights ["), std::string::npos) << timed.out;

    // Each instance's materials, after its line: MorphPrimitivesTest's two primitives are red and
    // green, both with the 512 x 512 JPEG.
    const RunResult textured =
        run({"info", khronosSample("MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf").string()});
    ASSERT_EQ(textured.exitCode, 0) << textured.err;
    EXPECT_NE(
        textured.out.find(" mesh.mesh.0: 21 vertices, 1 target\n    material 0 'red': OPAQUE, "
                          "single-sided, base colour (1, 0, 0, 1), texture 512 x 512\n"),
        std::string::npos)
        << textured.out;
    EXPECT_NE(textured.out.find("    material 0 'green': OPAQUE, single-sided, base colour "
                                "(0, 1, 0, 1), texture 512 x 512\n"),
              std::string::npos)
        << textured.out;
    // A primitive without a material draws with the spec's default, and says so.
    EXPECT_NE(glb.out.find("    material 0 '': OPAQUE, single-sided, base colour (1, 1, 1, 1), "
                           "no texture\n"),
              std::string::npos)
        << glb.out;
}

// The plan's rows as name -> value maps.
std::vector<std::map<std::string, double>> parsePlan(const std::string& csv,
                                                     std::vector<std::string>* header) {
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    std::istringstream names(line);
    for (std::string name; std::getline(names, name, ',');) {
        header->push_back(name);
    }
    std::vector<std::map<std::string, double>> rows;
    while (std::getline(lines, line)) {
        std::istringstream cells(line);
        std::map<std::string, double> row;
        size_t c = 0;
        for (std::string cell; std::getline(cells, cell, ',') && c < header->size(); ++c) {
            row[(*header)[c]] = std::stod(cell);
        }
        rows.push_back(row);
    }
    return rows;
}

TEST_F(CliTest, planSpeedAtABounceImpactIsTheAnalyticSpeed) {
    // assets/bounce.json: 2.5 -> 1.0 in 0.6 s with ease "in"; frame 18 of 36 is the impact.
    const RunResult r = run({"plan", asset("bounce.json"), "--frames", "36"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::vector<std::string> header;
    const auto rows = parsePlan(r.out, &header);
    ASSERT_EQ(rows.size(), 36u);
    const double analytic = 1.5 * (std::numbers::pi / 2.0) / 0.6;
    EXPECT_NEAR(rows[18].at("time"), 0.6, 1e-9);
    EXPECT_NEAR(rows[18].at("speed"), analytic, 1e-6 * analytic);
    EXPECT_LT(rows[18].at("stretch"), 1.0);  // squashed at the impact
    // Mid-fall: 1.5 · (π/2) sin(f·π/2) / 0.6 at f = 0.3 / 0.6.
    const double midFall = 1.5 * (std::numbers::pi / 2.0) * std::sin(0.25 * std::numbers::pi) / 0.6;
    EXPECT_NEAR(rows[9].at("speed"), midFall, 1e-6 * midFall);
}

TEST_F(CliTest, planSpeedAtALinearTurnaroundIsTheAnalyticSpeed) {
    fs::copy_file(asset("blob_neutral.obj"), mDir / "blob.obj");
    const fs::path scene = mDir / "turn.json";
    std::ofstream(scene) << R"({
    "mesh": {"neutral": "blob.obj"},
    "duration": 2, "path": "linear", "ease": "linear",
    "keyframes": [{"t": 0, "position": [0, 0, 0]}, {"t": 1, "position": [4, 0, 0]},
                  {"t": 2, "position": [0, 0, 0]}]
})";
    const RunResult r = run({"plan", scene.string(), "--frames", "5"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::vector<std::string> header;
    const auto rows = parsePlan(r.out, &header);
    ASSERT_EQ(rows.size(), 5u);
    for (const auto& row : rows) {
        EXPECT_NEAR(row.at("speed"), 4.0, 4e-6) << "t = " << row.at("time");
    }
    EXPECT_NEAR(rows[2].at("time"), 1.0, 1e-12);
    EXPECT_NEAR(rows[2].at("x"), 4.0, 1e-9);
}

TEST_F(CliTest, planCarriesEveryTargetsWeightAfterF) {
    const std::string gltf = asset("gltf/weights_animation.gltf");  // 3 targets
    const RunResult csv = run({"plan", gltf, "--frames", "4"});
    ASSERT_EQ(csv.exitCode, 0) << csv.err;
    EXPECT_EQ(csv.out.rfind("frame,time,x,y,z,qx,qy,qz,qw,f,w0,w1,w2,speed,stretch\n", 0), 0u)
        << csv.out;
    std::vector<std::string> header;
    const auto rows = parsePlan(csv.out, &header);
    ASSERT_EQ(rows.size(), 4u);
    bool otherWeightMoves = false;
    for (const auto& row : rows) {
        EXPECT_EQ(row.at("w0"), row.at("f"));
        otherWeightMoves = otherWeightMoves || row.at("w1") != rows[0].at("w1") ||
                           row.at("w2") != rows[0].at("w2");
    }
    EXPECT_TRUE(otherWeightMoves) << csv.out;
    // --weights is what every frame pushes, so it is what the columns carry.
    const RunResult fixed = run({"plan", gltf, "--frames", "2", "--weights", "0.25,0.5,0.75"});
    ASSERT_EQ(fixed.exitCode, 0) << fixed.err;
    EXPECT_NE(fixed.out.find(",0.25,0.25,0.5,0.75,"), std::string::npos) << fixed.out;
    const RunResult json = run({"plan", gltf, "--frames", "2", "--format", "json"});
    ASSERT_EQ(json.exitCode, 0) << json.err;
    const size_t f = json.out.find("\"f\": ");
    const size_t w0 = json.out.find("\"w0\": ");
    const size_t w2 = json.out.find("\"w2\": ");
    const size_t speed = json.out.find("\"speed\": ");
    ASSERT_NE(w2, std::string::npos) << json.out;
    EXPECT_LT(f, w0);
    EXPECT_LT(w2, speed);
    EXPECT_EQ(json.out.find("\"w3\""), std::string::npos);
}

// --weights is one rule for every input kind: the same count check (one weight per target of
// every morphed mesh; glTF names the mesh) and the same override of every instance's weights.
TEST_F(CliTest, weightsOverrideIsCheckedAndAppliedAlikeForEveryKind) {
    const std::string obj = asset("blob_neutral.obj");
    const std::string cube = asset("blob_cube.obj");
    const std::string scene = asset("default.json");                // 3 targets
    const std::string gltf = asset("gltf/weights_animation.gltf");  // mesh 'animated_grid', 3
    expectOneErrorLine(run({"info", obj, "--target", cube, "--weights", "1,2"}),
                       "vkmorph: error: --weights has 2 value(s) but there are 1 target(s)");
    expectOneErrorLine(run({"info", scene, "--weights", "0.5"}),
                       "vkmorph: error: --weights has 1 value(s) but there are 3 target(s)");
    expectOneErrorLine(run({"info", gltf, "--weights", "0.5,0.5,0.5,0.5"}),
                       "weights_animation.gltf: --weights has 4 values but mesh 'animated_grid' "
                       "has 3 targets");
    const std::vector<std::pair<std::vector<std::string>, std::string>> applied = {
        {{"info", obj, "--target", cube, "--weights", "0.5", "--time", "0.3"}, "[0.5]"},
        {{"info", scene, "--weights", "0.125,0.25,0.75", "--time", "1"}, "[0.125,0.25,0.75]"},
        {{"info", gltf, "--weights", "0.25,0.5,0.75", "--time", "0.5"}, "[0.25,0.5,0.75]"},
    };
    for (const auto& [args, weights] : applied) {
        SCOPED_TRACE(args[1]);
        const RunResult r = run(args);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_NE(r.out.find(": weights " + weights + ", origin"), std::string::npos) << r.out;
    }
}

}  // namespace
}  // namespace morph::test

namespace morph::test {
namespace {

// --animation all plays every animation on one clock (core/asset.h, kAllAnimations); a name the
// file does not have lists the ones it has. weights_animation.gltf's "cubic" and "step" both
// drive node 0's weights over [0, 2]: the later in the file, "step", wins where both animate.
TEST_F(CliTest, animationAllPlaysEveryAnimationAndUnknownNamesListThem) {
    const std::string file =
        (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / "weights_animation.gltf").string();
    const RunResult all = run({"info", file, "--animation", "all", "--time", "1.5"});
    ASSERT_EQ(all.exitCode, 0) << all.err;
    EXPECT_NE(all.out.find("animation 0 'cubic': 0 s to 2 s (2 s), 1 channel(s) (selected)"),
              std::string::npos)
        << all.out;
    EXPECT_NE(all.out.find("animation 1 'step': 0 s to 2 s (2 s), 1 channel(s) (selected)"),
              std::string::npos)
        << all.out;
    EXPECT_NE(all.out.find("time range: 0 s to 2 s"), std::string::npos) << all.out;
    const RunResult step = run({"info", file, "--animation", "step", "--time", "1.5"});
    const std::string weights = "weights [0,1,0]";
    EXPECT_NE(step.out.find(weights), std::string::npos) << step.out;
    EXPECT_NE(all.out.find(weights), std::string::npos) << all.out;
    const RunResult cubic = run({"info", file, "--animation", "cubic", "--time", "1.5"});
    EXPECT_EQ(cubic.out.find(weights), std::string::npos) << cubic.out;

    expectOneErrorLine(run({"info", file, "--animation", "walk"}),
                       file +
                           ": no animation named 'walk'; the asset has 2: 'cubic', 'step' "
                           "(give a name, an index 0..1, or all)");
    expectOneErrorLine(
        run({"info",
             (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / "sparse_targets.gltf").string(),
             "--animation", "all"}),
        "--animation all: the glTF asset has no animations");
}

}  // namespace
}  // namespace morph::test

namespace morph::test {
namespace {

// An output that cannot be written is a runtime failure, exit 1, whatever it is: a still, a
// frames folder, an exported mesh. Each is checked before the device is opened (so this needs
// none), under a path whose folder is a plain file (which even root cannot write into).
TEST_F(CliTest, unwritableOutputIsExitOneForStillsFoldersAndMeshes) {
    const fs::path blocker = mDir / "blocker";
    std::ofstream(blocker) << "a file, not a folder\n";
    const std::string n = asset("blob_neutral.obj");
    const auto expectFailure = [](const RunResult& r, const std::string& needle) {
        EXPECT_EQ(r.exitCode, 1) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    };
    expectFailure(run({"render", n, "--out", (blocker / "still.png").string()}),
                  "still.png: cannot write: " + blocker.string() + " is not a directory");
    expectFailure(run({"render", n, "--target", asset("blob_cube.obj"), "--frames", "2", "--out",
                       (blocker / "frames").string()}),
                  "frames: cannot create directory");
    expectFailure(
        run({"export", n, "--out", (mDir / "missing" / "x.obj").string()}),
        "x.obj: cannot write: the folder " + (mDir / "missing").string() + " does not exist");
}

}  // namespace
}  // namespace morph::test
