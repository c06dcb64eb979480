// What a command does with the least the user gives: a still without --time is the pose at the
// start of the input's time range (the first key of an animation, the file's own weights for a
// glTF without animation, the neutral for OBJ poses), for render, export and bench FILE alike;
// the lit picture is tone mapped unless --tone-map none; -o is --out and -q is --quiet.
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

// --tone-map and --exposure reach the picture: white_sphere.gltf (base colour 1) blows out when
// clamped, keeps its shading under the default (Khronos PBR Neutral), and darkens by the
// exposure. Also the short options: -o writes the file, -q silences the summary.
TEST_F(CliDefaultsTest, litPictureIsToneMappedByDefaultAndTheOptionsChooseHow) {
    const std::string sphere = generated("white_sphere.gltf");
    const auto render = [&](const std::string& name, std::vector<std::string> args) {
        const fs::path out = mDir / (name + ".png");
        args.insert(args.begin(), {"render", sphere});
        args.insert(args.end(), {"--size", "32x32", "-q", "-o", out.string()});
        const RunResult r = run(args);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(r.out, "");  // -q
        return readImage(out);
    };
    const Image neutral = render("default", {});
    const Image none = render("none", {"--tone-map", "none"});
    const Image aces = render("aces", {"--tone-map", "aces"});
    const Image darker = render("darker", {"--exposure", "-1"});
    ASSERT_EQ(neutral.rgba.size(), 32u * 32u * 4u);
    EXPECT_EQ(render("neutral", {"--tone-map", "neutral"}).rgba, neutral.rgba);
    EXPECT_NE(aces.rgba, neutral.rgba);
    // The sphere's pixels: those that are not the background's colour (28, 31, 38).
    std::vector<size_t> pixels;
    for (size_t p = 0; p < 32u * 32u; ++p) {
        if (neutral.rgba[p * 4] != 28 || neutral.rgba[p * 4 + 1] != 31) {
            pixels.push_back(p);
        }
    }
    ASSERT_GT(pixels.size(), 32u * 32u / 6u);
    const auto blownShare = [&](const Image& image) {
        size_t blown = 0;
        for (size_t p : pixels) {
            blown += image.rgba[p * 4] >= 250 && image.rgba[p * 4 + 1] >= 250 &&
                     image.rgba[p * 4 + 2] >= 250;
        }
        return static_cast<double>(blown) / static_cast<double>(pixels.size());
    };
    EXPECT_GT(blownShare(none), 0.4);
    EXPECT_LT(blownShare(neutral), 0.05);
    EXPECT_LT(blownShare(aces), 0.05);
    // One stop down: no pixel brighter, the sphere's mean green at least 15 levels lower.
    double sumNeutral = 0.0;
    double sumDarker = 0.0;
    for (size_t p : pixels) {
        EXPECT_LE(darker.rgba[p * 4 + 1], neutral.rgba[p * 4 + 1]) << p;
        sumNeutral += neutral.rgba[p * 4 + 1];
        sumDarker += darker.rgba[p * 4 + 1];
    }
    EXPECT_GT((sumNeutral - sumDarker) / static_cast<double>(pixels.size()), 15.0);

    // Without -q the summary names the file; export takes -o too.
    const fs::path loud = mDir / "loud.png";
    const RunResult said = run({"render", sphere, "--size", "16x16", "-o", loud.string()});
    EXPECT_EQ(said.exitCode, 0) << said.err;
    EXPECT_NE(said.out.find("loud.png"), std::string::npos) << said.out;
    const fs::path obj = mDir / "sphere.obj";
    EXPECT_EQ(run({"export", sphere, "-o", obj.string()}).exitCode, 0);
    EXPECT_TRUE(fs::exists(obj));
}

}  // namespace
}  // namespace morph::test
