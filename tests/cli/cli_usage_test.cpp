// The CLI contract without a device: usage and input errors exit 2 with one line on stderr and
// leave no output file; they are caught before any Vulkan object exists.
#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>

#include "cli/cli_support.h"

namespace morph::test {
namespace {

TEST_F(CliTest, helpExitsZero) {
    const RunResult r = run({"--help"});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("render"), std::string::npos);
    EXPECT_NE(r.out.find("--list-gpus"), std::string::npos);
}

TEST_F(CliTest, mismatchedVertexCountsExitTwoNamingBothFilesAndCounts) {
    const fs::path neutral = writeGridPose("neutral.obj", 9, 0.0f);
    // A 6-vertex pose (the grid's first two rows) with faces that fit it.
    const fs::path target = mDir / "short.obj";
    Mesh small;
    for (int i = 0; i < 6; ++i) {
        small.positions.push_back(glm::vec3(float(i % 3), float(i / 3), 0.0f));
    }
    small.faceSizes = {4};
    small.faceIndices = {0, 1, 4, 3};
    triangulateFaces(small);
    computeVertexNormals(small);
    std::string error;
    ASSERT_TRUE(io::writeObj(target, small, "", &error)) << error;
    for (const char* path : {"vertex", "compute", "cpu"}) {
        SCOPED_TRACE(path);
        const fs::path out = mDir / "out.obj";
        const RunResult r = run({"export", neutral.string(), "--target", target.string(),
                                 "--weights", "0.5", "--path", path, "--out", out.string()});
        expectOneErrorLine(r, "short.obj has 6 vertices");
        EXPECT_NE(r.err.find("neutral.obj has 9"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
    }
}

TEST_F(CliTest, mismatchedTopologyExitsTwo) {
    const fs::path neutral = writeGridPose("neutral.obj", 9, 0.0f);
    Mesh other;
    for (int i = 0; i < 9; ++i) {
        other.positions.push_back(glm::vec3(float(i % 3), float(i / 3), 0.0f));
    }
    other.faceSizes = {4, 4};
    other.faceIndices = {0, 1, 4, 3, 1, 2, 5, 8};  // second face uses vertex 8, not 4
    triangulateFaces(other);
    computeVertexNormals(other);
    const fs::path target = mDir / "rewired.obj";
    std::string error;
    ASSERT_TRUE(io::writeObj(target, other, "", &error)) << error;
    const fs::path out = mDir / "out.png";
    const RunResult r = run({"render", neutral.string(), "--target", target.string(), "--weights",
                             "1", "--out", out.string()});
    expectOneErrorLine(r, "rewired.obj: face 2");
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, badArgumentsExitTwoWithOneLine) {
    const std::string n = asset("blob_neutral.obj");
    const std::string t = asset("blob_cube.obj");
    const std::string png = (mDir / "x.png").string();
    struct Case {
        std::vector<std::string> args;
        std::string needle;
    };
    const std::vector<Case> cases = {
        {{"render", n, "--target", t, "--weights", "1", "--size", "0x5", "--out", png}, "--size"},
        {{"render", n, "--target", t, "--weights", "1", "--size", "abc", "--out", png}, "--size"},
        {{"render", n, "--target", t, "--weights", "1", "--size", "9000x10", "--out", png},
         "--size"},
        {{"render", n, "--target", t, "--weights", "0.5,x", "--out", png}, "'x' is not a number"},
        {{"render", n, "--target", t, "--weights", "nan", "--out", png}, "--weights"},
        {{"render", n, "--target", t, "--weights", "0.5,0.5", "--out", png}, "1 target"},
        {{"render", n, "--target", t, "--frames", "0", "--out", png}, "--frames"},
        {{"render", n, "--target", t, "--frames", "3", "--out", png}, "must be a directory"},
        {{"render", n, "--target", t, "--weights", "1", "--frames", "2", "--out",
          (mDir / "frames").string()},
         "not both"},
        {{"render", n, "--target", t, "--weights", "1", "--path", "gpu", "--out", png}, "--path"},
        {{"render", n, "--target", t, "--weights", "1"}, "--out"},
        {{"render", n, "--weights", "1", "--out", png}, "--target"},
        {{"render", (mDir / "missing.obj").string(), "--target", t, "--weights", "1", "--out", png},
         "missing.obj"},
        {{"frobnicate"}, "frobnicate"},
    };
    for (const Case& c : cases) {
        std::string joined;
        for (const std::string& a : c.args) {
            joined += a + " ";
        }
        SCOPED_TRACE(joined);
        expectOneErrorLine(run(c.args), c.needle);
        EXPECT_FALSE(fs::exists(png));
    }
}

// The view options of `render` and `view`: every malformed or out-of-range value, every
// combination that contradicts itself, and every input that has no camera to give, is one line
// naming the option (view's before any window opens).
TEST_F(CliTest, viewOptionBadValuesExitTwoWithOneLineNamingTheOption) {
    const std::string n = asset("blob_neutral.obj");
    const std::string gltf = (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf").string();
    const std::string png = (mDir / "x.png").string();
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--up", "x"}, "--up"},
        {{"--up", "Z"}, "--up"},
        {{"--camera", "30"}, "--camera"},
        {{"--camera", "30,20,5,1"}, "--camera"},
        {{"--camera", "a,20"}, "--camera '"},
        {{"--camera", "30,"}, "--camera"},
        {{"--camera", "nan,20"}, "not a finite number"},
        {{"--camera", "inf,20"}, "not a finite number"},
        {{"--camera", "1e7,20"}, "YAW"},
        {{"--camera", "30,90.5"}, "PITCH"},
        {{"--camera", "30,-91"}, "PITCH"},
        {{"--camera", "30,20,0"}, "DISTANCE"},
        {{"--camera", "30,20,-2"}, "DISTANCE"},
        {{"--camera", "30,20,1e300"}, "DISTANCE"},
        {{"--look-at", "1,2,3"}, "--look-at"},
        {{"--look-at", "1,2,3:4,5,6:7,8,9"}, "--look-at"},
        {{"--look-at", "1,2:3,4,5"}, "EYE"},
        {{"--look-at", "1,2,3:4,5,x"}, "TARGET"},
        {{"--look-at", "1,2,3:1,2,3"}, "the same point"},
        {{"--look-at", "1e16,0,0:0,0,0"}, "--look-at"},
        {{"--camera", "30,20", "--look-at", "0,0,5:0,0,0"}, "--camera"},
        {{"--fov", "0"}, "--fov"},
        {{"--fov", "180"}, "--fov"},
        {{"--fov", "-10"}, "--fov"},
        {{"--fov", "nan"}, "--fov"},
        {{"--fov", "wide"}, "--fov"},
        {{"--background", "1,1"}, "--background"},
        {{"--background", "1,1,1,1,1"}, "--background"},
        {{"--background", "1.5,0,0"}, "outside 0..1"},
        {{"--background", "0,-0.1,0"}, "outside 0..1"},
        {{"--background", "0,0,0,2"}, "outside 0..1"},
        {{"--background", "0,0,x"}, "--background"},
        {{"--gltf-camera", "-1"}, "--gltf-camera"},
        {{"--gltf-camera", "x"}, "--gltf-camera"},
        {{"--gltf-camera", "0"}, "--gltf-camera applies to glTF input"},
        {{"--gltf-camera", "0", "--fov", "30"}, "--gltf-camera"},
        {{"--gltf-camera", "0", "--camera", "1,2"}, "--gltf-camera"},
        {{"--shading", "flat"}, "--shading"},
        {{"--shading", "Normals"}, "--shading"},
        {{"--shading"}, "--shading"},
    };
    for (const char* command : {"render", "view"}) {
        for (const auto& [extra, needle] : cases) {
            std::vector<std::string> args = {command, n, "--time", "0"};
            if (command == std::string("render")) {
                args.insert(args.end(), {"--out", png});
            }
            args.insert(args.end(), extra.begin(), extra.end());
            std::string joined = std::string(command) + " ";
            for (const std::string& a : extra) {
                joined += a + " ";
            }
            SCOPED_TRACE(joined);
            expectOneErrorLine(run(args), needle);
            EXPECT_FALSE(fs::exists(png));
        }
    }
    // A camera index the file cannot give: out of range, or a file without cameras.
    expectOneErrorLine(run({"render", gltf + "/weights_animation.gltf", "--time", "0",
                            "--gltf-camera", "1", "--out", png}),
                       "--gltf-camera 1 is out of range (the asset has 1 camera(s), 0..0)");
    expectOneErrorLine(run({"render", gltf + "/node_weights.gltf", "--time", "0", "--gltf-camera",
                            "0", "--out", png}),
                       "--gltf-camera 0: the glTF asset has no cameras");
    EXPECT_FALSE(fs::exists(png));
    // The view options are render's and view's: the other commands reject them by name.
    const std::string obj = (mDir / "x.obj").string();
    const std::vector<std::vector<std::string>> commands = {
        {"export", n, "--time", "0", "--out", obj}, {"plan", n, "--frames", "2"}, {"info", n}};
    for (const std::vector<std::string>& command : commands) {
        for (const char* option : {"--up", "--camera", "--look-at", "--fov", "--background",
                                   "--gltf-camera", "--shading"}) {
            SCOPED_TRACE(command[0] + " " + option);
            std::vector<std::string> args = command;
            args.insert(args.end(), {option, "1"});
            expectOneErrorLine(run(args), option);
            EXPECT_FALSE(fs::exists(obj));
        }
    }
}

// --max-file-mib, --max-vertices and --max-targets bound what a file may ask for; a file over a
// limit is an input error like any other. Only commands that stop before a device is needed run
// here (a rejected input, or `info`), so this needs no GPU.
TEST_F(CliTest, inputLimitFlagsBoundWhatAFileMayAsk) {
    const std::string n = asset("blob_neutral.obj");  // 2562 vertices
    const std::string t = asset("blob_cube.obj");
    const std::string targets1024 = asset("gltf/targets_1024.gltf");
    const fs::path out = mDir / "x.obj";
    const auto exportArgs = [&](std::vector<std::string> flags, const std::string& neutral) {
        for (const std::string& a :
             {std::string("export"), neutral, std::string("--target"), t, std::string("--weights"),
              std::string("0.5"), std::string("--path"), std::string("cpu"), std::string("--out"),
              out.string()}) {
            flags.push_back(a);
        }
        return flags;
    };

    expectOneErrorLine(run(exportArgs({"--max-vertices", "2561"}, n)),
                       "blob_neutral.obj:2565: more than 2561 vertices (the limit)");
    EXPECT_FALSE(fs::exists(out));

    // A 1.5 MiB OBJ (comment lines, then the blob's lines) against a 1 MiB file limit.
    const fs::path big = mDir / "big.obj";
    {
        std::ofstream file(big, std::ios::binary);
        const std::string comment = "# " + std::string(1022, 'x') + "\n";
        for (int i = 0; i < 1536; ++i) {
            file << comment;
        }
        file << readFile(n);
    }
    expectOneErrorLine(run(exportArgs({"--max-file-mib", "1"}, big.string())),
                       "over the limit of 1048576");
    EXPECT_FALSE(fs::exists(out));

    expectOneErrorLine(
        run({"--max-targets", "1023", "info", targets1024}),
        "targets_1024.gltf: mesh 0: 1024 morph targets, more than the limit of 1023");
    EXPECT_EQ(run({"--max-targets", "1024", "info", targets1024}).exitCode, 0);
    expectOneErrorLine(run({"--max-vertices", "3", "info", targets1024}),
                       "vertices, more than the limit of 3");
    // Raised to their largest values the limits, and those derived from them, still admit a
    // normal file: no product wraps around to a small number.
    const RunResult raised = run({"--max-file-mib", "1048576", "--max-vertices", "4294967293",
                                  "--max-targets", "1048576", "info", targets1024});
    EXPECT_EQ(raised.exitCode, 0) << raised.err;
    EXPECT_EQ(raised.err, "");

    for (const std::vector<std::string>& flags : {std::vector<std::string>{"--max-vertices", "0"},
                                                  {"--max-vertices", "4294967294"},
                                                  {"--max-targets", "-1"},
                                                  {"--max-targets", "2000000"},
                                                  {"--max-file-mib", "1.5"},
                                                  {"--max-file-mib", "0"}}) {
        SCOPED_TRACE(flags[0] + " " + flags[1]);
        std::vector<std::string> args = flags;
        args.insert(args.end(), {"info", targets1024});
        expectOneErrorLine(run(args), flags[0]);
    }
}

TEST_F(CliTest, sceneCommandErrorsExitTwoWithOneLine) {
    const std::string scene = asset("bounce.json");
    const fs::path bad = mDir / "bad.json";
    {
        std::ofstream out(bad);
        out << R"({"mesh": {"neutral": "blob_neutral.obj"}, "keyframes": [{"t": 0}]})";
    }
    const std::string png = (mDir / "x.png").string();
    struct Case {
        std::vector<std::string> args;
        std::string needle;
    };
    const std::vector<Case> cases = {
        {{"plan", (mDir / "missing.json").string(), "--frames", "3"}, "missing.json"},
        {{"plan", bad.string(), "--frames", "3"}, "bad.json"},
        {{"plan", scene, "--frames", "0"}, "--frames"},
        {{"plan", scene, "--frames", "3", "--format", "xml"}, "--format"},
        {{"plan", scene, "--frames", "3", "--plot", (mDir / "plot.jpg").string()}, "--plot"},
        {{"render", scene, "--target", asset("blob_cube.obj"), "--frames", "2", "--out",
          (mDir / "d").string()},
         "--target"},
        {{"render", scene, "--time", "0.5", "--frames", "2", "--out", png}, "--frames"},
        {{"render", scene, "--ping-pong", "--frames", "2", "--out", (mDir / "d").string()},
         "--ping-pong"},
        {{"render", bad.string(), "--time", "0", "--out", png}, "bad.json"},
    };
    for (const Case& c : cases) {
        std::string joined;
        for (const std::string& a : c.args) {
            joined += a + " ";
        }
        SCOPED_TRACE(joined);
        expectOneErrorLine(run(c.args), c.needle);
        EXPECT_FALSE(fs::exists(png));
        EXPECT_FALSE(fs::exists(mDir / "plot.jpg"));
    }
}

TEST_F(CliTest, planPrintsTheContractColumns) {
    const RunResult r = run({"plan", asset("bounce.json"), "--frames", "4"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out.rfind("frame,time,x,y,z,qx,qy,qz,qw,f,", 0), 0u) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5);
    const RunResult json = run({"plan", asset("bounce.json"), "--frames", "2", "--format", "json",
                                "--plot", (mDir / "plot.png").string()});
    ASSERT_EQ(json.exitCode, 0) << json.err;
    EXPECT_NE(json.out.find("\"frames\""), std::string::npos);
    EXPECT_NE(json.out.find("\"qw\""), std::string::npos);
    EXPECT_TRUE(fs::exists(mDir / "plot.png"));
}

TEST_F(CliTest, benchBadValuesExitTwoWithOneLineNamingTheOption) {
    const fs::path json = mDir / "bench.json";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--vertices", "3"}, "--vertices"},
        {{"--vertices", "1e4,abc"}, "--vertices"},
        {{"--vertices", "1000.5"}, "--vertices"},
        {{"--vertices", ""}, "--vertices"},
        {{"--targets", "0"}, "--targets"},
        {{"--targets", "1,5000"}, "--targets"},
        {{"--active", "-1"}, "--active"},
        {{"--density", "0"}, "--density"},
        {{"--density", "1.5"}, "--density"},
        {{"--density", "nan"}, "--density"},
        {{"--delta-format", "f8"}, "--delta-format"},
        {{"--paths", "vertex,gpu"}, "--paths"},
        {{"--repeat", "0"}, "--repeat"},
        {{"--size", "64"}, "--size"},
        {{"--plot", (mDir / "plot.jpg").string()}, "--plot"},
        {{"--csv", (mDir / "missing" / "b.csv").string()}, "--csv"},
        {{"--time", "1"}, "--time"},
        {{"--weights", "0.5"}, "--weights"},
        {{"--target", asset("blob_cube.obj")}, "--target"},
        {{asset("blob_neutral.obj"), "--vertices", "1000"}, "--vertices"},
        {{asset("blob_neutral.obj"), "--density", "0.5"}, "--density"},
        {{"--bogus"}, "--bogus"},
    };
    for (const auto& [args, option] : cases) {
        std::vector<std::string> all = {"bench", "--json", json.string()};
        all.insert(all.end(), args.begin(), args.end());
        SCOPED_TRACE(all.back());
        expectOneErrorLine(run(all), option);
        EXPECT_FALSE(fs::exists(json));
    }
}

}  // namespace
}  // namespace morph::test
