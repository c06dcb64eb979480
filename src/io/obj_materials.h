// An OBJ's materials (`mtllib` and `usemtl`) onto its MorphMesh: MorphMesh::materials and
// materialRanges, and for textured materials the per-vertex TEXCOORD_0 the renderer samples.
//
// - mtllib files are resolved relative to the OBJ's folder and must lie inside it
//   (io/confined_path.h), as must their map_Kd textures; a missing or unreadable one is an
//   error. An OBJ without mtllib draws in the classic look (no materials), whatever its usemtl.
// - Faces before the first usemtl use defaultObjMaterial(); each run of faces under one usemtl
//   becomes one MaterialRange, in face order. A usemtl naming a material that no mtllib file
//   defines is an error: the file promises a look that cannot be honoured, and drawing it some
//   other way would hide the mistake.
// - A material's map_Kd image is decoded (io/texture_image.h) only when a face uses it, once
//   per file. When a used material has a texture and the OBJ has `vt`, TEXCOORD_0 is added:
//   (u, 1 - v), since glTF's (and the renderer's) texture origin is the top left and OBJ's the
//   bottom left. A corner without `vt` gets (0, 0). Where one `v` is used with different `vt`s
//   the vertex is split for drawing (MorphMesh::seamCopyOf). Without `vt` a texture has nothing
//   to map and is dropped.
#pragma once

#include <filesystem>
#include <string>

#include "core/mesh.h"
#include "io/input_limits.h"
#include "io/obj_loader.h"

namespace morph::io {

// False with *error (one line naming the OBJ or MTL file and line) on failure.
bool attachObjMaterials(const std::filesystem::path& objPath, const ObjMaterialUse& use,
                        const ObjLimits& limits, MorphMesh* mesh, std::string* error);

}  // namespace morph::io
