// The GLB container (glTF 2.0 spec §4.4 "Binary glTF Layout"), checked against the spec before
// tinygltf sees it: a 12-byte header (magic "glTF", version 2, length = the whole file), then
// the JSON chunk, then at most one BIN chunk, then chunks of unknown types, which a loader
// ignores. Each chunk is a 4-byte length, a 4-byte type and the data; lengths are multiples of 4
// so that every chunk starts aligned. Problems carry the Khronos glTF-Validator's codes
// (GLB_LENGTH_MISMATCH, GLB_CHUNK_TOO_BIG, ...; see docs/GLTF.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace morph::io {

inline constexpr size_t kGlbHeaderBytes = 12;
inline constexpr size_t kGlbChunkHeaderBytes = 8;

struct GlbChunks {
    std::string_view json;                // the JSON chunk's data (never empty)
    size_t jsonOffset = 0;                // where it starts in the file
    std::optional<std::string_view> bin;  // the BIN chunk's data, when there is one
    // True when the file is exactly header, JSON chunk and (non-empty) BIN chunk, so tinygltf
    // can read it as it is; otherwise packGlb makes that container from the parts.
    bool canonical = true;
    std::vector<std::string> warnings;  // unknown chunk types, skipped (spec: MUST be ignored)
};

// Reads the container. On a violation returns nullopt and sets *error to one line,
// "<where>: <CODE>: <problem>", e.g. "GLB header: GLB_LENGTH_MISMATCH: the header's length is
// 1000 but the file is 1012 bytes"; the caller prefixes the file name.
std::optional<GlbChunks> readGlbContainer(std::string_view bytes, std::string* error);

// The canonical container for a JSON chunk (padded with spaces) and an optional BIN chunk
// (padded with zeros).
std::string packGlb(std::string_view json, std::optional<std::string_view> bin);

}  // namespace morph::io
