// The bundled default morph set (assets/blob_*.obj) as one MorphMesh, for GPU tests.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/obj_loader.h"

namespace morph::test {

inline std::optional<MorphMesh> loadDefaultMorphSet(std::string* error) {
    const std::filesystem::path assets = std::filesystem::path(VKMORPH_SOURCE_DIR) / "assets";
    const std::vector<std::string> targets = {(assets / "blob_cube.obj").string(),
                                              (assets / "blob_star.obj").string(),
                                              (assets / "blob_twist.obj").string()};
    return io::loadObjMorphSet(assets / "blob_neutral.obj", targets, error);
}

}  // namespace morph::test
