// Wavefront OBJ reading, for morph poses: `v`, `vn`, `vt` and `f` (triangles and polygons,
// 1-based and negative indices, v, v/vt, v//vn, v/vt/vn corners); `o`, `g`, `s`, `usemtl`,
// `mtllib` and comments are tolerated and ignored.
//
// Vertex i of the result is the i-th `v` line: exporters of morph poses keep that order in every
// pose, so it is what identifies a vertex across files. Normals are per vertex: the `vn`s that a
// vertex's corners reference are averaged; if any corner has no `vn`, normals are computed from
// the faces for the whole mesh (area-weighted). Texture coordinates are kept with each corner's
// `vt` index (Mesh::texcoords, faceTexcoordIndices), and `v x y z r g b` colours per vertex.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <span>
#include <vector>

#include "core/mesh.h"
#include "io/input_limits.h"

namespace morph::io {

// Reads `path`. On failure returns nullopt and sets *error to one line naming the file (and the
// line number where it applies) and the problem, e.g. "pose.obj:12: face index 40 is out of
// range (the file has 38 vertices)".
std::optional<Mesh> loadObj(const std::filesystem::path& path, std::string* error,
                            const ObjLimits& limits = {});

// The same parser on text in memory; `fileName` only labels error messages.
std::optional<Mesh> parseObj(std::string_view text, std::string_view fileName, std::string* error,
                             const ObjLimits& limits = {});

// A neutral OBJ and its target OBJs (same vertex order and faces) as one MorphMesh: the
// difference vectors of core's buildMorphMesh. Errors name the file (loading) or both files and
// both counts (a mismatch).
std::optional<MorphMesh> loadObjMorphSet(const std::filesystem::path& neutralPath,
                                         std::span<const std::string> targetPaths,
                                         std::string* error, const ObjLimits& limits = {});

}  // namespace morph::io
