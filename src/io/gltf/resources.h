// Buffers and the URI sandbox (glTF 2.0 spec §3.6.1 "Buffers and Buffer Views", §5.10): tinygltf
// resolves a buffer URI by joining it to the base directory and asking file callbacks. The
// callbacks installed here refuse everything that is not a relative path to a regular file inside
// the asset's own folder, after resolving symbolic links (CVE-2022-3008 and friends), so a file
// cannot make vkmorph read /etc/passwd or ~/.ssh through its buffers.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/gltf/context.h"

namespace morph::io::gltf {

struct ResourceGuard {
    std::filesystem::path folder;  // the asset's folder, canonical: tinygltf's base directory
    std::string prefix;            // folder as tinygltf joins it, ending in '/'
    uint64_t maxFileBytes = 0;
    std::string rejection;  // the first refusal, reported instead of tinygltf's "not found"
    // The bytes of each image given as a data: URI, by image index, with the media type the
    // URI states ("" for application/octet-stream and the like): tinygltf decodes the base64
    // and hands the bytes to the image callback, which keeps them here for io/gltf/materials.cpp
    // (tinygltf keeps no uri for such an image).
    struct EmbeddedImage {
        std::vector<uint8_t> bytes;
        std::string mimeType;
    };
    std::map<int, EmbeddedImage> embeddedImages;

    void reject(std::string_view uri, std::string_view why);
};

// Resolves the folder of `path` into *guard and points the loader's file and image callbacks at
// it; *guard must outlive every load through `loader`. False with *problem when the folder
// cannot be resolved.
bool guardResources(const std::filesystem::path& path, uint64_t maxFileBytes, ResourceGuard* guard,
                    tinygltf::TinyGLTF* loader, std::string* problem);

// Reads a file the asset refers to by `uri` (percent-encoded, relative to the asset's folder)
// through the same sandbox and size limit as its buffers. False with *problem (the sandbox's
// refusal, or why the file cannot be read) otherwise.
bool readResource(ResourceGuard& guard, std::string_view uri, std::vector<uint8_t>* bytes,
                  std::string* problem);

// Buffer rules tinygltf does not check: a data: URI's media type (§5.10), and in a GLB
// (glbBinBytes: the BIN chunk's length, 0 without one; nullopt for .gltf) which buffer may be the
// BIN chunk and how much longer than its byteLength that chunk may be (§4.4.3.3).
bool checkBuffers(Context& ctx, std::optional<uint64_t> glbBinBytes);

}  // namespace morph::io::gltf
