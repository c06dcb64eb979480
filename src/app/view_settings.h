// How `render` and `view` show their input: the camera (core/camera.h places it), the
// background, the shading view, and the lit picture's exposure and tone map.
#pragma once

#include <array>

#include "app/morph_source.h"
#include "core/tone_map.h"
#include "render/draw_options.h"

namespace morph::app {

struct ViewSettings {
    ViewArgs view;
    // The image's background, R, G, B, A in [0, 1] as written to the PNG (0.5 -> 128).
    std::array<float, 4> background = render::kDefaultBackground;
    render::Shading shading = render::Shading::Lit;
    // --tone-map and --exposure (core/tone_map.h): the lit picture only.
    ToneMap toneMap = ToneMap::Neutral;
    float exposureEv = 0.0f;
};

}  // namespace morph::app
