// What a command does with the least the user gives: a still without --time is the pose at the
// start of the input's time range (the first key of an animation, the file's own weights for a
// glTF without animation, the neutral for OBJ poses), for render, export and bench FILE alike.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_gpu_support.h"
#include "io/image_io.h"

namespace morph::test {
namespace {

using CliDefaultsTest = CliGpuTest;

std::string generated(const char* name) {
    return (fs::path(VKMORPH_SOURCE_DIR) / "assets" / "gltf" / name).string();
}

Image readImage(const fs::path& path) {
    std::string error;
    const std::optional<Image> image = io::readPng(path, &error);
    EXPECT_TRUE(image) << error;
    return image ? *image : Image{};
}

TEST_F(CliDefaultsTest, stillWithoutTimeIsTheStartOfTheTimeRange) {
    // `render` and `export` with the input alone, against the same with the pose spelled out.
    struct Case {
        const char* name;
        std::vector<std::string> input;
        std::vector<std::string> pose;  // what the start of the range is for this input
        std::vector<std::string> view;  // render's own options
        bool alsoExport;                // the same pose written by `export`
    };
    const Case cases[] = {
        // The first animation, "cubic", starts at 0 s.
        {"animated", {generated("weights_animation.gltf")}, {"--time", "0"}, {}, false},
        // No animation: the mesh's own weights [0.5, 1], not the neutral.
        {"unanimated", {generated("sparse_targets.gltf")}, {"--weights", "0.5,1"}, {}, true},
        // One OBJ, no targets: the mesh as it is.
        {"single_obj", {asset("blob_neutral.obj")}, {"--time", "0"}, {"--up", "z"}, true},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const auto render = [&](const std::vector<std::string>& pose, const std::string& label) {
            const fs::path out = mDir / (std::string(c.name) + label + ".png");
            std::vector<std::string> args = {"--validation", "render"};
            args.insert(args.end(), c.input.begin(), c.input.end());
            args.insert(args.end(), pose.begin(), pose.end());
            args.insert(args.end(), c.view.begin(), c.view.end());
            args.insert(args.end(), {"--size", "32x32", "--out", out.string()});
            const RunResult r = run(args);
            EXPECT_EQ(r.exitCode, 0) << r.err;
            EXPECT_EQ(r.err, "");
            return readImage(out);
        };
        const Image still = render({}, "_default");
        EXPECT_EQ(still.rgba, render(c.pose, "_posed").rgba);
        if (!c.alsoExport) {
            continue;
        }
        const auto exported = [&](const std::vector<std::string>& pose, const std::string& label) {
            const fs::path out = mDir / (std::string(c.name) + label + ".obj");
            std::vector<std::string> args = {"export"};
            args.insert(args.end(), c.input.begin(), c.input.end());
            args.insert(args.end(), pose.begin(), pose.end());
            args.insert(args.end(), {"--out", out.string()});
            const RunResult r = run(args);
            EXPECT_EQ(r.exitCode, 0) << r.err;
            const std::string text = readFile(out);
            // The vertices, without the header comments (the pose is written there).
            return text.substr(std::min(text.find("\nv "), text.size()));
        };
        const std::string pose = exported({}, "_default");
        EXPECT_NE(pose, "");
        EXPECT_EQ(pose, exported(c.pose, "_posed"));
    }
    // bench FILE measures that pose too.
    const RunResult bench =
        run({"bench", generated("sparse_targets.gltf"), "--repeat", "1", "--size", "16x16",
             "--paths", "cpu", "--json", (mDir / "bench.json").string()});
    ASSERT_EQ(bench.exitCode, 0) << bench.err;
    const nlohmann::json json = nlohmann::json::parse(readFile(mDir / "bench.json"));
    const nlohmann::json& frames = json.at("input").at("frames");
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].at("time"), 0.0);
    EXPECT_EQ(frames[0].at("weights"), nlohmann::json::parse("[[0.5, 1.0]]"));
}

}  // namespace
}  // namespace morph::test
