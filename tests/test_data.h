// Where the tests find the Khronos glTF sample models: tests/data/gltf/, in the repository with
// their licenses (tests/data/README.md), so no test depends on a folder outside the clone.
#pragma once

#include <filesystem>

namespace morph::test {

inline std::filesystem::path khronosSample(const char* relative) {
    return std::filesystem::path(VKMORPH_SOURCE_DIR) / "tests" / "data" / "gltf" / relative;
}

}  // namespace morph::test
