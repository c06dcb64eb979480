// Wavefront OBJ writing: `v` and `vn` per vertex, in the order given, the `vt` lines when there
// are texture coordinates, then the faces with 1-based `v/vt/vn` corners, or `v//vn` for a corner
// without one (vertex i's normal is `vn` i). Vertex colours, where given, are written as the
// `v x y z r g b` extension that MeshLab, ZBrush and most readers take. Floats are printed with 9
// significant digits, enough to round-trip any float exactly. The file is written under a temporary
// name and renamed, so a failed write never leaves a partial file behind.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "core/mesh.h"

namespace morph::io {

// One `o` group: its vertices and its faces (indices into this group's vertices).
struct ObjGroup {
    std::string name;  // written as `o name` unless empty
    std::span<const Vertex> vertices;
    std::span<const uint32_t> faceSizes;
    std::span<const uint32_t> faceIndices;
    // Optional `vt` lines (u, v), and per face corner its index into them or kNoTexcoord; both
    // empty for a group without texture coordinates.
    std::span<const glm::vec2> texcoords = {};
    std::span<const uint32_t> faceTexcoordIndices = {};
    // Optional: one colour per vertex.
    std::span<const glm::vec3> colors = {};
};

// Groups in order, each `o`, then its `v` lines, `vn` lines and faces; vertex numbering runs on
// across groups as OBJ requires. `comment` (may be empty) becomes `# ` lines at the top.
bool writeObjGroups(const std::filesystem::path& path, std::span<const ObjGroup> groups,
                    std::string_view comment, std::string* error);

// faceSizes/faceIndices as in Mesh. `comment` (may be empty) becomes `# ` lines at the top.
bool writeObj(const std::filesystem::path& path, std::span<const Vertex> vertices,
              std::span<const uint32_t> faceSizes, std::span<const uint32_t> faceIndices,
              std::string_view comment, std::string* error);

// Convenience overload for a whole pose.
bool writeObj(const std::filesystem::path& path, const Mesh& mesh, std::string_view comment,
              std::string* error);

}  // namespace morph::io
