#include "core/image.h"

#include <algorithm>
#include <cmath>

namespace morph {

void unmixBackground(Image& image, const std::array<float, 4>& background) {
    if (background[3] >= 1.0f) {
        return;
    }
    for (size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
        const float a = static_cast<float>(image.rgba[i + 3]) / 255.0f;
        if (a >= 1.0f) {
            continue;
        }
        for (size_t c = 0; c < 3; ++c) {
            const float value = static_cast<float>(image.rgba[i + c]) / 255.0f;
            const float straight =
                a > 0.0f ? (value - (1.0f - a) * background[c]) / a : background[c];
            image.rgba[i + c] =
                static_cast<uint8_t>(std::lround(std::clamp(straight, 0.0f, 1.0f) * 255.0f));
        }
    }
}

}  // namespace morph
