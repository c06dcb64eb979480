// A tiny built-in 5x7 pixel font for labels drawn into images (contact-sheet cells): digits,
// '.', ':', '-', '#', ' ', and the letters of time units and frame labels (f, s). Characters it
// lacks are drawn as blanks.
#pragma once

#include <cstdint>
#include <string_view>

#include "core/image.h"

namespace morph::io {

inline constexpr uint32_t kGlyphWidth = 5;
inline constexpr uint32_t kGlyphHeight = 7;
// Each character advances by one glyph plus a pixel of spacing, times the scale.
inline constexpr uint32_t kGlyphAdvance = kGlyphWidth + 1;

// Draws text with its top-left corner at (x, y), each font pixel a scale x scale square, on a
// dark box one font pixel wider on every side, so it reads on any background. Clipped to the
// image and to the box (x, y) + (maxWidth, maxHeight).
void drawLabel(Image* image, std::string_view text, uint32_t x, uint32_t y, uint32_t scale,
               uint32_t maxWidth, uint32_t maxHeight);

// The width and height in pixels drawLabel covers for text at scale, box included.
uint32_t labelWidth(std::string_view text, uint32_t scale);
uint32_t labelHeight(uint32_t scale);

}  // namespace morph::io
