// Wavefront MTL material libraries (the files an OBJ names with `mtllib`), mapped onto core's
// metallic-roughness Material (core/material.h):
//   newmtl name       starts a material
//   Kd r g b          baseColorFactor.rgb
//   d a  /  Tr t      baseColorFactor.a = a, or 1 - t (d wins when both are given); alpha < 1
//                     makes the material Blend
//   map_Kd [opts] f   baseColorTexture from file f, relative to the .mtl's folder; of the
//                     options, -clamp on makes it ClampToEdge in both directions, the others
//                     (-blendu, -o, -s, -mm, ...) are skipped with their arguments
//   Ns n              roughnessFactor = 1 - sqrt(n) / 30, clamped to [0, 1]: the inverse of
//                     Blender's exporter (Ns = (30 (1 - roughness))^2), the most common source
// Every other statement (Ka, Ks, Ke, illum, map_Bump, ...) is skipped. A Phong material has no
// metalness, so metallicFactor is 0. OBJ has no doubleSided flag and exporters disagree on the
// winding of faces, so every OBJ material is double sided: nothing vanishes when a file winds
// its faces clockwise.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/material.h"

namespace morph::io {

struct MtlMaterial {
    Material material;    // without its texture's image: see texturePath
    std::string mtlFile;  // the .mtl file it was read from, for messages
    // map_Kd: the file as written, and where it resolved to (inside the confining folder).
    std::string textureName;
    std::filesystem::path texturePath;
    uint64_t textureLine = 0;  // the map_Kd line, for messages
};

// The material every OBJ face is drawn with when no `usemtl` precedes it: white, double sided.
Material defaultObjMaterial();

// Reads the .mtl file at `path` (resolved and confined already), in file order. map_Kd files
// must lie in `folder` (canonical: the OBJ's folder), through io/confined_path.h. On failure
// returns nullopt and *error is one line naming the file and line.
std::optional<std::vector<MtlMaterial>> loadMtl(const std::filesystem::path& path,
                                                std::string_view displayName,
                                                const std::filesystem::path& folder,
                                                uint64_t maxFileBytes, std::string* error);

}  // namespace morph::io
