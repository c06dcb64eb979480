// The bundled default morph set (assets/blob_*.obj) as one MorphMesh, for GPU tests.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/morph.h"
#include "io/obj_loader.h"

namespace morph::test {

inline std::optional<MorphMesh> loadDefaultMorphSet(std::string* error) {
    const std::filesystem::path assets = std::filesystem::path(VKMORPH_SOURCE_DIR) / "assets";
    const char* names[] = {"blob_neutral.obj", "blob_cube.obj", "blob_star.obj", "blob_twist.obj"};
    std::vector<Mesh> meshes;
    std::vector<std::string> labels;
    for (const char* name : names) {
        std::optional<Mesh> mesh = io::loadObj(assets / name, error);
        if (!mesh) {
            return std::nullopt;
        }
        meshes.push_back(std::move(*mesh));
        labels.push_back(name);
    }
    return buildMorphMesh(meshes[0], std::span<const Mesh>(meshes).subspan(1), labels, error);
}

}  // namespace morph::test
