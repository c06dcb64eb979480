// Every file writer read back by a decoder of the test's own, on content chosen so that a wrong
// encoding shows: PNG rows that each make a different filter the cheapest (png_decode.h
// unfilters them as the specification says), GIF frames of disjoint colours at a rate whose
// delays differ frame to frame (giflib reads them), y4m frames of saturated colours whose planes
// and BT.601 values the test decodes itself, and OBJ groups whose `v`/`vt`/`vn`/`f` numbering
// runs across groups, parsed line by line here rather than by the project's OBJ reader.
// The PNG encoder writes 8-bit RGBA only (IHDR is checked), so there is no 16-bit file to read.
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gif_decode.h"
#include "io/file_read.h"
#include "io/gif_writer.h"
#include "io/image_io.h"
#include "io/obj_writer.h"
#include "io/temp_dir.h"
#include "io/y4m_writer.h"
#include "png_decode.h"

namespace morph::io {
namespace {

std::string bytesOf(const std::filesystem::path& path) {
    std::string error;
    const std::optional<std::string> bytes = readFileBounded(path, uint64_t{1} << 30, &error);
    EXPECT_TRUE(bytes) << error;
    return bytes.value_or("");
}

// ---------------------------------------------------------------------------------------------
// PNG

// A small linear congruential generator: the same bytes on every run and platform.
struct Lcg {
    uint32_t state;
    uint8_t next() {
        state = state * 1664525u + 1013904223u;
        return static_cast<uint8_t>(state >> 24);
    }
};

constexpr uint32_t kPngWidth = 24;
constexpr size_t kPngRowBytes = kPngWidth * 4;

// Nine rows; the encoder keeps, per row, the filter whose residuals (as signed bytes) have the
// smallest sum of magnitudes, ties to the lower type. Rows 0, 2, 4, 6 and 8 are built so that
// filter None, Up, Sub, Average and Paeth respectively leaves the smallest residuals:
//   0: bytes +1..3 and -1..3 (as signed bytes) alternating pixel by pixel, over the zero row
//      above: Sub and Paeth (which is Sub here) double them, Average adds about 127, Up ties.
//   2: a copy of row 1 (random): Up's residuals are all zero.
//   4: a ramp (+5 per pixel) under a random row: Sub's residuals are all 5.
//   6: each byte (left + up) / 2 under a random row: Average's residuals are all zero.
//   8: after its first pixel, each byte the Paeth prediction of its neighbours: Paeth's
//      residuals are zero there, while Sub and Up miss wherever Paeth chose another neighbour.
// Every channel, alpha included, takes part, so alpha runs over 0..255; pixel 0 of row 1 is
// colour under alpha 0, which a premultiplying writer would zero.
Image everyFilterImage() {
    Image image;
    image.width = kPngWidth;
    image.height = 9;
    image.rgba.assign(kPngRowBytes * image.height, 0);
    Lcg random{12345};
    const auto row = [&](uint32_t y) { return &image.rgba[y * kPngRowBytes]; };
    for (size_t i = 0; i < kPngRowBytes; ++i) {
        const int v = 1 + random.next() % 3;
        row(0)[i] = static_cast<uint8_t>((i / 4) % 2 == 0 ? v : 256 - v);
    }
    for (uint32_t y : {1u, 3u, 5u}) {
        for (size_t i = 0; i < kPngRowBytes; ++i) {
            row(y)[i] = random.next();
        }
    }
    const uint8_t hidden[4] = {200, 100, 50, 0};
    std::copy(hidden, hidden + 4, row(1));
    std::copy(row(1), row(1) + kPngRowBytes, row(2));
    for (size_t i = 0; i < kPngRowBytes; ++i) {
        row(4)[i] = static_cast<uint8_t>(20 + 5 * (i / 4) + 40 * (i % 4));
    }
    for (size_t i = 0; i < kPngRowBytes; ++i) {
        const int a = i >= 4 ? row(6)[i - 4] : 0;
        row(6)[i] = static_cast<uint8_t>((a + row(5)[i]) / 2);
    }
    for (size_t i = 0; i < kPngRowBytes; ++i) {
        row(7)[i] = random.next();
    }
    // Row 8's first pixel is row 7's plus 128: without it every Paeth prediction would be the
    // byte above (left = up-left) and the row a copy of row 7, which Up encodes as well.
    for (size_t i = 0; i < kPngRowBytes; ++i) {
        const int a = i >= 4 ? row(8)[i - 4] : 0;
        const int c = i >= 4 ? row(7)[i - 4] : 0;
        row(8)[i] = i < 4 ? static_cast<uint8_t>(row(7)[i] + 128)
                          : static_cast<uint8_t>(test::pngPaeth(a, row(7)[i], c));
    }
    return image;
}

TEST(WriterDecode, pngUsesEveryFilterAndDecodesToTheImageWithItsAlpha) {
    const Image image = everyFilterImage();
    testing::TempDir dir;
    for (int level : {1, 6, 9}) {
        SCOPED_TRACE(level);
        std::string error;
        const std::optional<std::string> png = encodePng(image, level, &error);
        ASSERT_TRUE(png) << error;
        const test::DecodedPng decoded = test::decodePng(*png);
        EXPECT_EQ(decoded.chunkTypes, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
        EXPECT_EQ(decoded.width, image.width);
        EXPECT_EQ(decoded.height, image.height);
        EXPECT_EQ(decoded.bitDepth, 8);
        ASSERT_EQ(decoded.rowFilters.size(), 9u);
        const std::map<int, int> expected = {{0, 0}, {2, 2}, {4, 1}, {6, 3}, {8, 4}};
        for (const auto& [row, filter] : expected) {
            EXPECT_EQ(decoded.rowFilters[row], filter) << "row " << row;
        }
        ASSERT_EQ(decoded.samples.size(), image.rgba.size());
        EXPECT_TRUE(std::equal(image.rgba.begin(), image.rgba.end(), decoded.samples.begin()));
        EXPECT_EQ(decoded.samples[kPngRowBytes + 3], 0);
        EXPECT_EQ(decoded.samples[kPngRowBytes], 200) << "colour under alpha 0 is kept";
        // And stb, a second decoder, reads the same pixels.
        const std::filesystem::path path = dir / ("level" + std::to_string(level) + ".png");
        ASSERT_TRUE(writePng(path, image, &error, level)) << error;
        EXPECT_EQ(bytesOf(path), *png);
        const std::optional<Image> read = readPng(path, &error);
        ASSERT_TRUE(read) << error;
        EXPECT_EQ(read->rgba, image.rgba);
    }
    // Level 0 stores without filtering: every row has filter None.
    std::string error;
    const std::optional<std::string> stored = encodePng(image, 0, &error);
    ASSERT_TRUE(stored) << error;
    const test::DecodedPng decoded = test::decodePng(*stored);
    EXPECT_EQ(decoded.rowFilters, std::vector<uint8_t>(9, 0));
    EXPECT_TRUE(std::equal(image.rgba.begin(), image.rgba.end(), decoded.samples.begin()));
}

// ---------------------------------------------------------------------------------------------
// GIF

using Rgb = std::array<uint8_t, 3>;

// Frame f: four colours of its own (no colour shared between frames), in vertical bands.
const Rgb kFrameColours[3][4] = {
    {{255, 0, 0}, {0, 0, 255}, {250, 250, 250}, {10, 10, 10}},
    {{0, 200, 0}, {255, 255, 0}, {128, 0, 128}, {64, 160, 224}},
    {{255, 128, 0}, {0, 255, 255}, {96, 48, 16}, {180, 180, 90}},
};

Image bandsFrame(uint32_t frame, uint32_t width, uint32_t height) {
    Image image;
    image.width = width;
    image.height = height;
    for (uint32_t y = 0; y < height; ++y) {
        for (uint32_t x = 0; x < width; ++x) {
            const Rgb& c = kFrameColours[frame][x * 4 / width];
            image.rgba.insert(image.rgba.end(), {c[0], c[1], c[2], 255});
        }
    }
    return image;
}

TEST(WriterDecode, gifFramesKeepTheirOwnPalettesAndDelays) {
    testing::TempDir dir;
    const std::filesystem::path path = dir / "bands.gif";
    // 30 fps: frame j lasts round(100 (j + 1) / 30) - round(100 j / 30) cs: 3, 4, 3.
    GifWriter writer(path, 16, 6, 30.0);
    std::string error;
    ASSERT_TRUE(writer.open(&error)) << error;
    for (uint32_t frame = 0; frame < 3; ++frame) {
        ASSERT_TRUE(writer.addFrame(bandsFrame(frame, 16, 6), &error)) << error;
    }
    ASSERT_TRUE(writer.finish(&error)) << error;

    const test::DecodedGif gif = test::decodeGif(path);
    EXPECT_EQ(gif.width, 16);
    EXPECT_EQ(gif.height, 6);
    EXPECT_TRUE(gif.loopsForever);
    EXPECT_EQ(gif.delays, (std::vector<int>{3, 4, 3}));
    ASSERT_EQ(gif.frames.size(), 3u);
    ASSERT_EQ(gif.palettes.size(), 3u);
    for (uint32_t frame = 0; frame < 3; ++frame) {
        SCOPED_TRACE(frame);
        // Each frame's own palette holds its four colours exactly, and its pixels are them.
        const std::set<Rgb> palette(gif.palettes[frame].begin(), gif.palettes[frame].end());
        for (const Rgb& c : kFrameColours[frame]) {
            EXPECT_TRUE(palette.count(c)) << int{c[0]} << "," << int{c[1]} << "," << int{c[2]};
        }
        EXPECT_EQ(gif.frames[frame].rgba, bandsFrame(frame, 16, 6).rgba);
    }
    EXPECT_EQ(gif.transparentIndices, (std::vector<int>{-1, -1, -1}));
    EXPECT_EQ(gif.localPalettes, (std::vector<bool>{true, true, true}));
}

// ---------------------------------------------------------------------------------------------
// y4m

struct Y4mStream {
    uint32_t width = 0;
    uint32_t height = 0;
    std::string chroma;                                       // the C tag
    std::vector<std::array<std::vector<uint8_t>, 3>> frames;  // Y, Cb, Cr planes
};

// YUV4MPEG2 as its format defines it: a header line of space-separated tags (W, H, F, I, A, C),
// then per frame "FRAME" (with optional tags) and the planes in order Y, Cb, Cr; for C420*, the
// chroma planes are ceil(W / 2) x ceil(H / 2).
Y4mStream decodeY4m(const std::string& bytes) {
    Y4mStream out;
    const size_t end = bytes.find('\n');
    EXPECT_NE(end, std::string::npos);
    std::istringstream header(bytes.substr(0, end));
    std::string tag;
    header >> tag;
    EXPECT_EQ(tag, "YUV4MPEG2");
    while (header >> tag) {
        if (tag[0] == 'W') {
            out.width = static_cast<uint32_t>(std::stoul(tag.substr(1)));
        } else if (tag[0] == 'H') {
            out.height = static_cast<uint32_t>(std::stoul(tag.substr(1)));
        } else if (tag[0] == 'C') {
            out.chroma = tag.substr(1);
        }
    }
    EXPECT_EQ(out.chroma.rfind("420", 0), 0u) << "4:2:0 expected, header says C" << out.chroma;
    const size_t lumaSize = size_t{out.width} * out.height;
    const size_t chromaSize = size_t{(out.width + 1) / 2} * ((out.height + 1) / 2);
    size_t at = end + 1;
    while (at < bytes.size()) {
        const size_t line = bytes.find('\n', at);
        EXPECT_EQ(bytes.substr(at, 5), "FRAME");
        if (line == std::string::npos || bytes.substr(at, 5) != "FRAME" ||
            line + 1 + lumaSize + 2 * chromaSize > bytes.size()) {
            ADD_FAILURE() << "truncated frame at byte " << at;
            break;
        }
        at = line + 1;
        std::array<std::vector<uint8_t>, 3> planes;
        for (int p = 0; p < 3; ++p) {
            const size_t size = p == 0 ? lumaSize : chromaSize;
            planes[p].assign(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                             bytes.begin() + static_cast<std::ptrdiff_t>(at + size));
            at += size;
        }
        out.frames.push_back(std::move(planes));
    }
    return out;
}

// BT.601 studio range from R, G, B in 0..255 (ITU-R BT.601-7, the 8-bit equations).
struct Ycc {
    double y, cb, cr;
};
Ycc bt601(const Rgb& c) {
    const double r = c[0], g = c[1], b = c[2];
    return {16.0 + (65.481 * r + 128.553 * g + 24.966 * b) / 255.0,
            128.0 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255.0,
            128.0 + (112.0 * r - 93.786 * g - 18.214 * b) / 255.0};
}

// The inverse, back to R, G, B (clamped), as a player shows the pixel.
std::array<double, 3> rgbOf(double y, double cb, double cr) {
    const double l = (y - 16.0) * 255.0 / 219.0;
    const double u = (cb - 128.0) * 255.0 / 224.0;
    const double v = (cr - 128.0) * 255.0 / 224.0;
    const auto clamp = [](double x) { return std::fmin(255.0, std::fmax(0.0, x)); };
    return {clamp(l + 1.402 * v), clamp(l - 0.344136 * u - 0.714136 * v), clamp(l + 1.772 * u)};
}

TEST(WriterDecode, y4mPlanesHoldBt601OfDistinctColoursInTheirOrder) {
    // 6 x 4: six 2 x 2 blocks (2 rows of 3), each one saturated colour, so each chroma sample is
    // one colour's; red and blue have the extreme Cr and Cb, so a swapped plane shows at once.
    const Rgb blocks[2][3] = {{{255, 0, 0}, {0, 255, 0}, {0, 0, 255}},
                              {{255, 255, 0}, {255, 255, 255}, {40, 80, 120}}};
    Image image;
    image.width = 6;
    image.height = 4;
    for (uint32_t y = 0; y < 4; ++y) {
        for (uint32_t x = 0; x < 6; ++x) {
            const Rgb& c = blocks[y / 2][x / 2];
            image.rgba.insert(image.rgba.end(), {c[0], c[1], c[2], 255});
        }
    }
    // 5 x 3: the last column and row have no partner, so their chroma is their own colour.
    Image odd;
    odd.width = 5;
    odd.height = 3;
    for (uint32_t y = 0; y < 3; ++y) {
        for (uint32_t x = 0; x < 5; ++x) {
            const Rgb& c = x == 4 ? blocks[0][2] : (y == 2 ? blocks[0][0] : blocks[1][1]);
            odd.rgba.insert(odd.rgba.end(), {c[0], c[1], c[2], 255});
        }
    }
    testing::TempDir dir;
    for (const Image* frame : {&image, &odd}) {
        SCOPED_TRACE(frame->width);
        const std::filesystem::path path = dir / ("v" + std::to_string(frame->width) + ".y4m");
        Y4mWriter writer(path, frame->width, frame->height, 25.0);
        std::string error;
        ASSERT_TRUE(writer.open(&error)) << error;
        ASSERT_TRUE(writer.addFrame(*frame, &error)) << error;
        ASSERT_TRUE(writer.addFrame(*frame, &error)) << error;
        ASSERT_TRUE(writer.finish(&error)) << error;
        const Y4mStream stream = decodeY4m(bytesOf(path));
        EXPECT_EQ(stream.width, frame->width);
        EXPECT_EQ(stream.height, frame->height);
        EXPECT_EQ(stream.chroma, "420jpeg");
        ASSERT_EQ(stream.frames.size(), 2u);
        const auto& [luma, cb, cr] = stream.frames[1];
        const uint32_t cw = (frame->width + 1) / 2;
        const uint32_t ch = (frame->height + 1) / 2;
        // Each plane's mean, against the means of BT.601 over the pixels (luma) and over each
        // chroma sample's 2 x 2 block of the pixels that exist (chroma).
        double lumaMean = 0.0;
        double expectedLumaMean = 0.0;
        for (uint32_t y = 0; y < frame->height; ++y) {
            for (uint32_t x = 0; x < frame->width; ++x) {
                const uint8_t* p = &frame->rgba[(size_t{y} * frame->width + x) * 4];
                const double expected = bt601({p[0], p[1], p[2]}).y;
                EXPECT_NEAR(luma[size_t{y} * frame->width + x], expected, 0.5 + 1e-9)
                    << x << "," << y;
                lumaMean += luma[size_t{y} * frame->width + x];
                expectedLumaMean += expected;
            }
        }
        EXPECT_NEAR(lumaMean, expectedLumaMean, 0.5 * frame->width * frame->height);
        double cbMean = 0.0;
        double crMean = 0.0;
        double expectedCbMean = 0.0;
        double expectedCrMean = 0.0;
        for (uint32_t cy = 0; cy < ch; ++cy) {
            for (uint32_t cx = 0; cx < cw; ++cx) {
                double rgb[3] = {0.0, 0.0, 0.0};
                int count = 0;
                for (uint32_t y = 2 * cy; y < std::min(frame->height, 2 * cy + 2); ++y) {
                    for (uint32_t x = 2 * cx; x < std::min(frame->width, 2 * cx + 2); ++x) {
                        for (int c = 0; c < 3; ++c) {
                            rgb[c] += frame->rgba[(size_t{y} * frame->width + x) * 4 + c];
                        }
                        ++count;
                    }
                }
                const Ycc expected = bt601({static_cast<uint8_t>(std::lround(rgb[0] / count)),
                                            static_cast<uint8_t>(std::lround(rgb[1] / count)),
                                            static_cast<uint8_t>(std::lround(rgb[2] / count))});
                const size_t i = size_t{cy} * cw + cx;
                EXPECT_NEAR(cb[i], expected.cb, 1.0) << "Cb at " << cx << "," << cy;
                EXPECT_NEAR(cr[i], expected.cr, 1.0) << "Cr at " << cx << "," << cy;
                cbMean += cb[i];
                crMean += cr[i];
                expectedCbMean += expected.cb;
                expectedCrMean += expected.cr;
            }
        }
        EXPECT_NEAR(cbMean, expectedCbMean, 1.0 * cw * ch);
        EXPECT_NEAR(crMean, expectedCrMean, 1.0 * cw * ch);
    }
    // Decoded as a player does (BT.601 inverse), a block of one colour comes back as that colour.
    const Y4mStream stream = decodeY4m(bytesOf(dir / "v6.y4m"));
    const auto& [luma, cb, cr] = stream.frames[0];
    for (uint32_t by = 0; by < 2; ++by) {
        for (uint32_t bx = 0; bx < 3; ++bx) {
            const std::array<double, 3> rgb =
                rgbOf(luma[size_t{2 * by} * 6 + 2 * bx], cb[size_t{by} * 3 + bx],
                      cr[size_t{by} * 3 + bx]);
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(rgb[c], blocks[by][bx][c], 3.0)
                    << "block " << bx << "," << by << " channel " << c;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// OBJ

struct ObjCorner {
    long v = 0, vt = 0, vn = 0;  // 1-based; 0 where the corner has none
};

struct ParsedObj {
    std::vector<std::string> objects;
    std::vector<std::vector<double>> v, vt, vn;
    std::vector<std::vector<ObjCorner>> faces;
};

// The Wavefront OBJ lines this writer uses, read independently of io/obj_loader: `o`, `v` (3 or
// 6 numbers), `vt`, `vn`, and `f` corners v, v/vt, v//vn or v/vt/vn.
ParsedObj parseObjText(const std::string& text) {
    ParsedObj out;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
        std::istringstream in(line);
        std::string keyword;
        in >> keyword;
        if (keyword == "o") {
            std::string name;
            in >> name;
            out.objects.push_back(name);
        } else if (keyword == "v" || keyword == "vt" || keyword == "vn") {
            std::vector<double> values;
            double value = 0.0;
            while (in >> value) {
                values.push_back(value);
            }
            (keyword == "v" ? out.v : keyword == "vt" ? out.vt : out.vn).push_back(values);
        } else if (keyword == "f") {
            std::vector<ObjCorner> face;
            std::string corner;
            while (in >> corner) {
                ObjCorner c;
                const size_t first = corner.find('/');
                c.v = std::stol(corner.substr(0, first));
                if (first != std::string::npos) {
                    const size_t second = corner.find('/', first + 1);
                    const std::string vt = corner.substr(first + 1, second - first - 1);
                    c.vt = vt.empty() ? 0 : std::stol(vt);
                    if (second != std::string::npos) {
                        c.vn = std::stol(corner.substr(second + 1));
                    }
                }
                face.push_back(c);
            }
            out.faces.push_back(face);
        } else {
            EXPECT_TRUE(keyword.empty() || keyword[0] == '#') << "unexpected line: " << line;
        }
    }
    return out;
}

TEST(WriterDecode, objGroupsNumberVerticesTexcoordsAndNormalsAcrossGroups) {
    // Two groups, each a quad and a triangle with texture coordinates and vertex colours; the
    // second group's corners must point past the first group's v, vt and vn lines.
    const std::vector<Vertex> first = {{{0, 0, 0}, {0, 0, 1}},
                                       {{1, 0, 0}, {0, 0, 1}},
                                       {{1, 1, 0}, {0, 1, 0}},
                                       {{0, 1, 0.5f}, {1, 0, 0}}};
    const std::vector<Vertex> second = {
        {{2, 0, 0}, {0, -1, 0}}, {{3, 0, 0}, {0, 0, -1}}, {{2.5f, 1, 0}, {-1, 0, 0}}};
    const std::vector<uint32_t> firstSizes = {4};
    const std::vector<uint32_t> firstIndices = {0, 1, 2, 3};
    const std::vector<glm::vec2> firstUv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5f, 0.5f}};
    const std::vector<uint32_t> firstUvIndices = {0, 1, 2, 4};
    const std::vector<glm::vec3> firstColours = {
        {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.25f, 0.5f, 0.75f}};
    const std::vector<uint32_t> secondSizes = {3};
    const std::vector<uint32_t> secondIndices = {2, 0, 1};
    const std::vector<glm::vec2> secondUv = {{0.125f, 0.25f}, {0.75f, 0.5f}};
    const std::vector<uint32_t> secondUvIndices = {1, kNoTexcoord, 0};
    const std::vector<glm::vec3> secondColours = {{0.5f, 0.5f, 0.5f}, {1, 1, 0}, {0, 1, 1}};
    const ObjGroup groups[] = {
        {"front", first, firstSizes, firstIndices, firstUv, firstUvIndices, firstColours},
        {"back", second, secondSizes, secondIndices, secondUv, secondUvIndices, secondColours}};
    testing::TempDir dir;
    const std::filesystem::path path = dir / "groups.obj";
    std::string error;
    ASSERT_TRUE(writeObjGroups(path, groups, "two groups", &error)) << error;
    const ParsedObj obj = parseObjText(bytesOf(path));

    EXPECT_EQ(obj.objects, (std::vector<std::string>{"front", "back"}));
    ASSERT_EQ(obj.v.size(), 7u);
    ASSERT_EQ(obj.vn.size(), 7u);
    ASSERT_EQ(obj.vt.size(), 7u);
    for (size_t i = 0; i < 7; ++i) {
        const Vertex& vertex = i < 4 ? first[i] : second[i - 4];
        const glm::vec3& colour = i < 4 ? firstColours[i] : secondColours[i - 4];
        ASSERT_EQ(obj.v[i].size(), 6u) << "v x y z r g b";
        ASSERT_EQ(obj.vn[i].size(), 3u);
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(obj.v[i][a], vertex.position[a]) << i;
            EXPECT_EQ(obj.v[i][3 + a], colour[a]) << i;
            EXPECT_EQ(obj.vn[i][a], vertex.normal[a]) << i;
        }
    }
    for (size_t i = 0; i < 7; ++i) {
        const glm::vec2& uv = i < 5 ? firstUv[i] : secondUv[i - 5];
        ASSERT_EQ(obj.vt[i].size(), 2u);
        EXPECT_EQ(obj.vt[i][0], uv.x);
        EXPECT_EQ(obj.vt[i][1], uv.y);
    }
    ASSERT_EQ(obj.faces.size(), 2u);
    ASSERT_EQ(obj.faces[0].size(), 4u);
    ASSERT_EQ(obj.faces[1].size(), 3u);
    const long firstVt[] = {1, 2, 3, 5};
    for (size_t c = 0; c < 4; ++c) {
        EXPECT_EQ(obj.faces[0][c].v, static_cast<long>(c) + 1);
        EXPECT_EQ(obj.faces[0][c].vt, firstVt[c]);
        EXPECT_EQ(obj.faces[0][c].vn, obj.faces[0][c].v) << "vertex i's normal is vn i";
    }
    // The second group: v from 5, vt from 6; the corner without a texture coordinate has none.
    const long secondV[] = {7, 5, 6};
    const long secondVt[] = {7, 0, 6};
    for (size_t c = 0; c < 3; ++c) {
        EXPECT_EQ(obj.faces[1][c].v, secondV[c]) << c;
        EXPECT_EQ(obj.faces[1][c].vt, secondVt[c]) << c;
        EXPECT_EQ(obj.faces[1][c].vn, secondV[c]) << c;
    }
}

}  // namespace
}  // namespace morph::io
