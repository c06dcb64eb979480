// glTF 2.0 loading (.gltf with external or embedded buffers, and .glb) through tinygltf, into
// core's Asset. Every count, offset and stride is validated against its buffer before use;
// resources are read only from the asset's own folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/asset.h"
#include "io/input_limits.h"

namespace morph::io {

// The size in bytes of one component of a glTF accessor's componentType (glTF 2.0 spec
// §3.6.2.2): 1, 2 or 4; 0 for a number that is not a glTF 2.0 component type.
uint32_t gltfComponentSize(int componentType);

// On failure returns nullopt and sets *error to one line naming the file, the object (e.g.
// "accessor 7" or "accessors[7].byteOffset"), the Khronos glTF-Validator's code where it has one
// (docs/GLTF.md lists them) and the problem. Unsupported but ignorable features (points and
// lines, Draco when not required) become Asset::warnings; a required extension that
// cannot be honoured is an error.
std::optional<Asset> loadGltf(const std::filesystem::path& path, std::string* error,
                              const GltfLimits& limits = {});

// The same on the file's bytes in memory (.gltf text or .glb, told apart by the GLB magic):
// `path` names the file in messages, and external resources (buffers, images) are read from its
// folder, as loadGltf would.
std::optional<Asset> parseGltf(std::string_view bytes, const std::filesystem::path& path,
                               std::string* error, const GltfLimits& limits = {});

}  // namespace morph::io
