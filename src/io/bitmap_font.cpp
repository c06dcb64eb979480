#include "io/bitmap_font.h"

#include <algorithm>
#include <array>

namespace morph::io {
namespace {

// Rows top to bottom; bit 4 is the leftmost pixel.
struct Glyph {
    char character;
    std::array<uint8_t, kGlyphHeight> rows;
};

constexpr Glyph kGlyphs[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
    {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
};

const Glyph* findGlyph(char c) {
    for (const Glyph& glyph : kGlyphs) {
        if (glyph.character == c) {
            return &glyph;
        }
    }
    return nullptr;
}

constexpr uint8_t kBoxGrey = 16;
constexpr uint8_t kInkGrey = 240;

}  // namespace

uint32_t labelWidth(std::string_view text, uint32_t scale) {
    // One font pixel of box on the left, the glyphs with their spacing, one more on the right
    // (the last glyph's spacing pixel).
    return (1 + static_cast<uint32_t>(text.size()) * kGlyphAdvance + 1) * scale;
}

uint32_t labelHeight(uint32_t scale) {
    return (kGlyphHeight + 2) * scale;
}

void drawLabel(Image* image, std::string_view text, uint32_t x, uint32_t y, uint32_t scale,
               uint32_t maxWidth, uint32_t maxHeight) {
    const uint32_t right =
        std::min({image->width, x + std::min(maxWidth, labelWidth(text, scale))});
    const uint32_t bottom = std::min({image->height, y + std::min(maxHeight, labelHeight(scale))});
    const auto put = [&](uint32_t px, uint32_t py, uint8_t grey) {
        if (px < right && py < bottom) {
            uint8_t* p = &image->rgba[(size_t{py} * image->width + px) * 4];
            p[0] = p[1] = p[2] = grey;
            p[3] = 255;
        }
    };
    for (uint32_t py = y; py < bottom; ++py) {
        for (uint32_t px = x; px < right; ++px) {
            put(px, py, kBoxGrey);
        }
    }
    for (size_t i = 0; i < text.size(); ++i) {
        const Glyph* glyph = findGlyph(text[i]);
        if (glyph == nullptr) {
            continue;
        }
        const uint32_t gx = x + (1 + static_cast<uint32_t>(i) * kGlyphAdvance) * scale;
        const uint32_t gy = y + scale;
        for (uint32_t row = 0; row < kGlyphHeight; ++row) {
            for (uint32_t column = 0; column < kGlyphWidth; ++column) {
                if ((glyph->rows[row] >> (kGlyphWidth - 1 - column) & 1u) == 0) {
                    continue;
                }
                for (uint32_t sy = 0; sy < scale; ++sy) {
                    for (uint32_t sx = 0; sx < scale; ++sx) {
                        put(gx + column * scale + sx, gy + row * scale + sy, kInkGrey);
                    }
                }
            }
        }
    }
}

}  // namespace morph::io
