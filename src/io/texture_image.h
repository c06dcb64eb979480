// Texture images in memory (a glTF image's bytes, an OBJ map_Kd file) decoded to core's RGBA8
// Image. Only PNG and JPEG, the two formats glTF 2.0 allows (§3.8.3), are decoded; the size the
// header states is checked against io/input_limits.h before any pixel memory is allocated.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/image.h"

namespace morph::io {

// Decodes `bytes` as PNG or JPEG (told apart by their signatures) into 4 channels: grey becomes
// R = G = B, a missing alpha is 255. `mimeType`, when not empty, must be image/png or image/jpeg.
// On failure returns nullopt and sets *problem to one line without the file's name (the caller
// names the file and image), e.g. "not a PNG or JPEG (it starts with 'GIF89a')".
std::optional<Image> decodeTextureImage(std::span<const uint8_t> bytes, std::string_view mimeType,
                                        std::string* problem);

}  // namespace morph::io
