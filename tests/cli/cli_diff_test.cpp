// `vkmorph diff`: identical images, differences within and outside the tolerance, mismatched
// sizes and bad input, with the exit status a CI job reads (0 within, 1 outside, 2 bad input)
// and the heat map written only where asked.
#include <cmath>

#include <gtest/gtest.h>

#include "cli/cli_support.h"
#include "io/image_io.h"

namespace morph::test {
namespace {

class CliDiffTest : public CliTest {
protected:
    // A 20x10 gradient, so every pixel differs from its neighbours.
    static Image gradient(uint32_t width = 20, uint32_t height = 10) {
        Image image;
        image.width = width;
        image.height = height;
        for (uint32_t y = 0; y < height; ++y) {
            for (uint32_t x = 0; x < width; ++x) {
                image.rgba.insert(image.rgba.end(), {static_cast<uint8_t>(10 * x),
                                                     static_cast<uint8_t>(20 * y), 100, 255});
            }
        }
        return image;
    }

    fs::path write(const char* name, const Image& image) {
        const fs::path path = mDir / name;
        std::string error;
        EXPECT_TRUE(io::writePng(path, image, &error)) << error;
        return path;
    }
};

TEST_F(CliDiffTest, identicalImagesPassWithInfinitePsnr) {
    const fs::path a = write("a.png", gradient());
    const fs::path heat = mDir / "heat.png";
    const RunResult r = run({"diff", a.string(), a.string(), "--out", heat.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("max difference per channel: R 0, G 0, B 0, A 0"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("differing pixels: 0 of 200"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("PSNR: inf dB"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("within tolerance"), std::string::npos) << r.out;
    std::string error;
    const std::optional<Image> map = io::readPng(heat, &error);
    ASSERT_TRUE(map) << error;
    EXPECT_EQ(map->width, 20u);
    EXPECT_EQ(map->height, 10u);
    for (size_t i = 0; i < map->rgba.size(); i += 4) {
        ASSERT_EQ(map->rgba[i], 0);  // equal everywhere: black
    }
}

TEST_F(CliDiffTest, withinAndOutsideTheTolerance) {
    const Image expected = gradient();
    Image actual = expected;
    // Five pixels off: four by 3 in green, one by 40 in blue (2.5 % of 200 pixels).
    for (size_t pixel : {0, 1, 2, 3}) {
        actual.rgba[pixel * 4 + 1] = static_cast<uint8_t>(actual.rgba[pixel * 4 + 1] + 3);
    }
    actual.rgba[150 * 4 + 2] = 140;
    const fs::path a = write("expected.png", expected);
    const fs::path b = write("actual.png", actual);
    // The per-channel maxima and the PSNR of MSE = (4·3² + 40²) / 800 channel values.
    const RunResult strict = run({"diff", a.string(), b.string()});
    EXPECT_EQ(strict.exitCode, 1) << strict.err;
    EXPECT_NE(strict.out.find("R 0, G 3, B 40, A 0"), std::string::npos) << strict.out;
    EXPECT_NE(strict.out.find("differing pixels: 5 of 200 (fraction 0.025)"), std::string::npos)
        << strict.out;
    char psnr[64];
    std::snprintf(psnr, sizeof(psnr), "PSNR: %.2f dB",
                  10.0 * std::log10(255.0 * 255.0 / ((4.0 * 9.0 + 1600.0) / 800.0)));
    EXPECT_NE(strict.out.find(psnr), std::string::npos) << strict.out;
    EXPECT_NE(strict.out.find("outside tolerance"), std::string::npos) << strict.out;

    // A channel tolerance of 3 leaves only the blue pixel: 0.5 %, within --max-fraction 0.005.
    const RunResult within =
        run({"diff", a.string(), b.string(), "--tolerance", "3", "--max-fraction", "0.005"});
    EXPECT_EQ(within.exitCode, 0) << within.out << within.err;
    EXPECT_NE(within.out.find("differing pixels: 1 of 200"), std::string::npos) << within.out;
    // The same fraction just under the cap fails.
    const RunResult outside =
        run({"diff", a.string(), b.string(), "--tolerance", "3", "--max-fraction", "0.004"});
    EXPECT_EQ(outside.exitCode, 1) << outside.out;
    // Tolerant enough for every pixel.
    EXPECT_EQ(run({"diff", a.string(), b.string(), "--tolerance", "40"}).exitCode, 0);

    // The heat map: black where equal, grey within tolerance, red to white beyond it.
    const fs::path heat = mDir / "heat.png";
    ASSERT_EQ(run({"diff", a.string(), b.string(), "--tolerance", "3", "--max-fraction", "0.005",
                   "--out", heat.string()})
                  .exitCode,
              0);
    std::string error;
    const std::optional<Image> map = io::readPng(heat, &error);
    ASSERT_TRUE(map) << error;
    EXPECT_EQ(map->rgba[0], 128);  // d = 3 of tolerance 3: mid grey
    EXPECT_EQ(map->rgba[4 * 4], 0);
    EXPECT_EQ(map->rgba[150 * 4], 255);  // d = 40 beyond tolerance 3: red into orange
    EXPECT_GT(map->rgba[150 * 4 + 1], 0);
    EXPECT_EQ(map->rgba[150 * 4 + 2], 0);
}

TEST_F(CliDiffTest, mismatchedSizesExitOneWithoutAHeatMap) {
    const fs::path a = write("a.png", gradient(20, 10));
    const fs::path b = write("b.png", gradient(10, 20));
    const fs::path heat = mDir / "heat.png";
    const RunResult r = run({"diff", a.string(), b.string(), "--out", heat.string()});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.out.find("is 20x10"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("is 10x20"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("differ in size"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(heat));
}

TEST_F(CliDiffTest, badInputExitsTwoWithOneLine) {
    const fs::path a = write("a.png", gradient());
    const fs::path corrupt = mDir / "corrupt.png";
    std::ofstream(corrupt) << "not a png";
    const fs::path heat = mDir / "heat.png";
    struct Case {
        std::vector<std::string> args;
        std::string needle;
    };
    const std::vector<Case> cases = {
        {{"diff", a.string(), (mDir / "missing.png").string()}, "missing.png"},
        {{"diff", corrupt.string(), a.string()}, "corrupt.png: cannot decode PNG"},
        {{"diff", a.string()}, "actual"},
        {{"diff", a.string(), a.string(), "--tolerance", "256"}, "--tolerance"},
        {{"diff", a.string(), a.string(), "--tolerance", "-1"}, "--tolerance"},
        {{"diff", a.string(), a.string(), "--max-fraction", "1.5"}, "--max-fraction"},
        {{"diff", a.string(), a.string(), "--out", (mDir / "heat.jpg").string()}, "--out"},
        {{"diff", a.string(), a.string(), "--out", (mDir / "no" / "heat.png").string()},
         "heat.png"},
        {{"diff", a.string(), a.string(), "--tolerence", "3"}, "did you mean --tolerance?"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args.back());
        expectOneErrorLine(run(c.args), c.needle);
        EXPECT_FALSE(fs::exists(heat));
        EXPECT_FALSE(fs::exists(mDir / "heat.jpg"));
    }
}

}  // namespace
}  // namespace morph::test
