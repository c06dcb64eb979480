// Wavefront OBJ reading, for morph poses: `v`, `vn`, `vt` and `f` (triangles and polygons,
// 1-based and negative indices, v, v/vt, v//vn, v/vt/vn corners); `mtllib` and `usemtl` are
// recorded (ObjMaterialUse) for loadObjMorphSet, which reads the neutral's materials
// (io/obj_materials.h); `o`, `g`, `s` and comments are tolerated and ignored.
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

// What an OBJ says about materials: its `mtllib` files and its `usemtl` runs, with line numbers
// for messages.
struct ObjMaterialUse {
    struct Library {
        std::string name;  // as written, relative to the OBJ's folder
        uint64_t line = 0;
    };
    struct Run {
        uint32_t firstFace = 0;  // the faces from here to the next run use the material
        std::string name;
        uint64_t line = 0;
    };
    std::vector<Library> libraries;
    std::vector<Run> runs;
};

// Reads `path`. On failure returns nullopt and sets *error to one line naming the file (and the
// line number where it applies) and the problem, e.g. "pose.obj:12: face index 40 is out of
// range (the file has 38 vertices)".
std::optional<Mesh> loadObj(const std::filesystem::path& path, std::string* error,
                            const ObjLimits& limits = {}, ObjMaterialUse* materialUse = nullptr);

// The same parser on text in memory; `fileName` only labels error messages.
std::optional<Mesh> parseObj(std::string_view text, std::string_view fileName, std::string* error,
                             const ObjLimits& limits = {}, ObjMaterialUse* materialUse = nullptr);

// A neutral OBJ and its target OBJs (same vertex order and faces) as one MorphMesh: the
// difference vectors of core's buildMorphMesh, with the neutral's materials
// (io/obj_materials.h). Errors name the file (loading) or both files and
// both counts (a mismatch).
std::optional<MorphMesh> loadObjMorphSet(const std::filesystem::path& neutralPath,
                                         std::span<const std::string> targetPaths,
                                         std::string* error, const ObjLimits& limits = {});

}  // namespace morph::io
