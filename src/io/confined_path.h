// The rule for every file that an input names by a relative path (a glTF buffer or image URI,
// an OBJ's mtllib, an MTL's map_Kd): it must be a relative path to something inside the input's
// own folder, after resolving symbolic links (CVE-2022-3008 and friends), so a file cannot make
// vkmorph read /etc/passwd or ~/.ssh.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace morph::io {

// The canonical form of the folder holding `file` (its parent, or "."): what confinedPath
// checks against. False with *problem when it cannot be resolved.
bool canonicalFolderOf(const std::filesystem::path& file, std::filesystem::path* folder,
                       std::string* problem);

// True when `path` is `folder` or lies below it; both canonical.
bool isInsideFolder(const std::filesystem::path& folder, const std::filesystem::path& path);

// Resolves `relative` (already decoded: a plain path, no URI escapes) against `base`, a folder at
// or below the canonical `folder`. False with *why ("absolute paths are not allowed", "'..' path
// components are not allowed", ...) when the rule refuses it; the file need not exist.
bool confinedPath(const std::filesystem::path& folder, const std::filesystem::path& base,
                  std::string_view relative, std::filesystem::path* resolved, std::string* why);

}  // namespace morph::io
