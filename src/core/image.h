// An RGBA8 image in memory: what the renderer reads back and what io writes as PNG.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace morph {

struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba;  // width * height * 4 bytes, rows top to bottom

    bool empty() const { return width == 0 || height == 0; }
};

// Turns a frame drawn over a translucent background into straight alpha, as PNG stores it. A
// pixel resolved from samples that cover an opaque surface by a fraction m and show the
// background (colour B, alpha A) elsewhere holds c = m s + (1 - m) B and a = m + (1 - m) A;
// the surface over the translucent background, in straight alpha, is
//     colour = (c - (1 - a) B) / a,   alpha a,
// which for A = 0 is the surface colour itself (no dark or light fringe), and for A = 1 leaves
// the pixel as it is. A pixel with a = 0 shows nothing and keeps B's colour. background in
// [0, 1]; an opaque background (A = 1) leaves the image unchanged.
void unmixBackground(Image& image, const std::array<float, 4>& background);

}  // namespace morph
