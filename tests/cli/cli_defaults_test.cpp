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

// The `v` lines of an OBJ file.
std::vector<std::string> vertexLines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("v ", 0) == 0) {
            lines.push_back(line);
        }
    }
    return lines;
}

TEST_F(CliDefaultsTest, stillWithoutTimeIsTheStartOfTheTimeRange) {
    // `render` with the input alone, against the same with the pose spelled out.
    const auto render = [&](const std::string& name, std::vector<std::string> args) {
        const fs::path out = mDir / (name + ".png");
        args.insert(args.begin(), "render");
        args.insert(args.end(), {"--size", "32x32", "--out", out.string()});
        const RunResult r = run(args);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(r.err, "");
        return readImage(out);
    };
    // No animation: the mesh's own weights [0.5, 1], not the neutral.
    const std::string sparse = generated("sparse_targets.gltf");
    EXPECT_EQ(render("unanimated", {"--validation", sparse}).rgba,
              render("unanimated_weights", {sparse, "--weights", "0.5,1"}).rgba);
    // The first animation, "cubic", from its first key at 0 s.
    const std::string animated = generated("weights_animation.gltf");
    EXPECT_EQ(render("animated", {animated}).rgba,
              render("animated_start", {animated, "--time", "0"}).rgba);
    // One OBJ without targets: the mesh as it is (drawn: no empty-picture warning).
    EXPECT_EQ(render("single_obj", {asset("blob_neutral.obj"), "--up", "z"}).width, 32u);

    // `export` of that OBJ writes its vertices unmoved.
    const fs::path obj = mDir / "single.obj";
    const RunResult exported = run({"export", asset("blob_neutral.obj"), "--out", obj.string()});
    ASSERT_EQ(exported.exitCode, 0) << exported.err;
    const std::vector<std::string> written = vertexLines(readFile(obj));
    const std::vector<std::string> neutral = vertexLines(readFile(asset("blob_neutral.obj")));
    ASSERT_EQ(written.size(), neutral.size());
    ASSERT_FALSE(written.empty());
    EXPECT_EQ(written.front(), neutral.front());
    EXPECT_EQ(written.back(), neutral.back());

    // `bench FILE` measures the same pose.
    const RunResult bench = run({"bench", sparse, "--repeat", "1", "--size", "16x16", "--paths",
                                 "cpu", "--json", (mDir / "bench.json").string()});
    ASSERT_EQ(bench.exitCode, 0) << bench.err;
    const nlohmann::json json = nlohmann::json::parse(readFile(mDir / "bench.json"));
    const nlohmann::json& frames = json.at("input").at("frames");
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].at("time"), 0.0);
    EXPECT_EQ(frames[0].at("weights"), nlohmann::json::parse("[[0.5, 1.0]]"));
}

}  // namespace
}  // namespace morph::test
