// `vkmorph render`: a still (--time or --weights) as FILE.png, or an animation (--frames) as a
// folder of frames with a contact sheet, and optionally as an animated GIF and y4m video.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "app/device_options.h"
#include "app/morph_source.h"
#include "app/view_settings.h"
#include "io/image_io.h"
#include "render/draw_options.h"

namespace morph::app {

struct RenderCommand {
    SourceArgs source;
    ViewSettings view;
    render::MorphPath path = render::MorphPath::Vertex;
    uint32_t width = 512;
    uint32_t height = 512;
    bool multisample = true;
    bool materials = true;  // false with --no-materials
    std::string out;        // FILE.png for a still, a directory for --frames
    std::string pushLog;    // optional CSV of the push constants of every frame
    int pngCompression = io::kDefaultPngCompression;  // --png-compression, zlib's 0..9
    std::string gifPath;                              // --gif FILE.gif
    std::string y4mPath;                              // --y4m FILE.y4m, or "-" for standard output
    std::optional<double> fps;  // --fps for --gif and --y4m; default: the input's rate
    bool writeFrames = true;    // false with --no-frames
    bool overwrite = false;     // --overwrite: remove frames of another render first
    bool quiet = false;         // --quiet: no progress line, no summary
    // --frame-range A:B: frames A..B-1 of the --frames sequence.
    std::optional<std::pair<uint32_t, uint32_t>> frameRange;
};

int runRender(const DeviceOptions& device, const RenderCommand& command);

}  // namespace morph::app
