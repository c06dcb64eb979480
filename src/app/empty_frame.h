// A frame that draws no pixel of the model: an image the user cannot tell from a failure, so
// `render` says so once, naming the likely cause, and `--strict` makes it an error.
#pragma once

#include <array>
#include <string>

#include "app/morph_source.h"
#include "core/camera.h"
#include "core/image.h"

namespace morph::app {

// Whether every pixel of `image` is the clear colour `background` (RGBA in [0, 1], as the
// renderer stores it in the UNORM image), within 1 in each channel.
bool drawsNothing(const Image& image, const std::array<float, 4>& background);

// Why the frame `input` shows nothing through `camera`, found on the CPU from the morphed
// vertices (core/morph.h, the reference blend): "outside the view" when no vertex of any
// instance lies in the camera's view volume; "culled back faces" when every triangle with a
// vertex in view turns its back to the camera and its material is single sided (doubleSided
// false) while `materials` is on; otherwise the faces in view cover no pixel centre.
std::string emptyFrameCause(const MorphSource& source, const FrameInput& input,
                            const Camera& camera, bool materials);

}  // namespace morph::app
