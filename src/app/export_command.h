// `vkmorph export`: the morphed pose at --time (and/or --weights) as computed on the device and
// read back, in world space, as OBJ.
#pragma once

#include <string>

#include "app/device_options.h"
#include "app/morph_source.h"
#include "render/draw_options.h"

namespace morph::app {

struct ExportCommand {
    SourceArgs source;
    render::MorphPath path = render::MorphPath::Vertex;
    std::string out;
};

int runExport(const DeviceOptions& device, const ExportCommand& command);

}  // namespace morph::app
