// Scene files (JSON): one body, its mesh, and its animation. See docs/SCENES.md for the format.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/scene.h"

namespace morph::io {

struct SceneFile {
    std::filesystem::path path;  // the scene file itself
    // The mesh, with paths resolved against the scene file's folder.
    std::string neutralPath;               // OBJ neutral, or
    std::vector<std::string> targetPaths;  // OBJ targets (may be empty)
    std::string gltfPath;                  // a glTF/GLB file instead of OBJs
    SceneAnimation animation;
};

// Reads and validates a scene. On failure returns nullopt and sets *error to one line naming the
// file, the JSON location and the problem, e.g.
//   "ball.json: keyframes[2].orientation: expected 4 numbers [x, y, z, w]".
std::optional<SceneFile> loadScene(const std::filesystem::path& path, std::string* error);

// The same on text in memory; `path` names the file in messages and anchors relative paths.
std::optional<SceneFile> parseScene(std::string_view json, const std::filesystem::path& path,
                                    std::string* error);

}  // namespace morph::io
