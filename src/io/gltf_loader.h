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

namespace morph::io {

struct GltfLimits {
    uint64_t maxFileBytes = uint64_t{1} << 30;
    uint64_t maxVertices = uint64_t{1} << 24;       // per primitive
    uint64_t maxTargets = 4096;                     // per mesh
    uint64_t maxVertexTargets = uint64_t{1} << 26;  // vertices x targets, per primitive
    // Nesting levels of the JSON (the root object is level 1), checked before tinygltf, whose
    // reader recurses once per level. Real assets stay below 10, even with deep `extras`.
    uint32_t maxJsonDepth = 64;
    // Recoverable validator errors (docs/GLTF.md: declared min/max that do not match the data,
    // a rotation slightly off unit length, ...) are warnings, read as the table says; strict
    // makes each of them fatal instead. The CLI's --strict sets it.
    bool strict = false;
};

// The size in bytes of one component of a glTF accessor's componentType (glTF 2.0 spec
// §3.6.2.2): 1, 2 or 4; 0 for a number that is not a glTF 2.0 component type.
uint32_t gltfComponentSize(int componentType);

// On failure returns nullopt and sets *error to one line naming the file, the object (e.g.
// "accessor 7" or "accessors[7].byteOffset"), the Khronos glTF-Validator's code where it has one
// (docs/GLTF.md lists them) and the problem. Unsupported but ignorable features (skins, cameras,
// points and lines, Draco when not required) become Asset::warnings; a required extension that
// cannot be honoured is an error.
std::optional<Asset> loadGltf(const std::filesystem::path& path, std::string* error,
                              const GltfLimits& limits = {});

// The same on the file's bytes in memory (.gltf text or .glb, told apart by the GLB magic):
// `path` names the file in messages, and external resources (buffers, images) are read from its
// folder, as loadGltf would.
std::optional<Asset> parseGltf(std::string_view bytes, const std::filesystem::path& path,
                               std::string* error, const GltfLimits& limits = {});

}  // namespace morph::io
