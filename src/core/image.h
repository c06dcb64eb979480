// An RGBA8 image in memory: what the renderer reads back and what io writes as PNG.
#pragma once

#include <cstdint>
#include <vector>

namespace morph {

struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba;  // width * height * 4 bytes, rows top to bottom

    bool empty() const { return width == 0 || height == 0; }
};

}  // namespace morph
