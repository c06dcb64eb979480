// `vkmorph view`: the input in a window (GLFW, Dear ImGui panel), drawn by the same renderer as
// `render`; the automation options make it scriptable for tests (app/view/viewer.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "app/device_options.h"
#include "app/morph_source.h"
#include "app/view_settings.h"
#include "render/draw_options.h"

namespace morph::app {

struct ViewCommand {
    SourceArgs source;  // --time T: where playback starts
    ViewSettings view;  // the initial camera, the background and the shading, as `render`
    render::MorphPath path = render::MorphPath::Vertex;
    uint32_t width = 960;  // the window's initial size
    uint32_t height = 640;
    bool multisample = true;
    bool materials = true;  // false with --no-materials
    bool vsync = true;
    bool showPanel = true;
    std::optional<uint32_t> frameCount;  // --frames N: run N frames, then exit
    std::string screenshotPath;          // --screenshot FILE.png: the last frame
    std::string scriptPath;              // --script FILE: timed events (app/view/view_script.h)
};

int runView(const DeviceOptions& device, const ViewCommand& command);

}  // namespace morph::app
