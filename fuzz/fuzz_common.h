// Shared by the fuzz harnesses: a private, empty folder that fake input paths point into, so a
// loader that resolves relative paths (glTF buffers, scene meshes) finds nothing there instead of
// reading whatever happens to sit in the current directory.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace morph::fuzz {

inline const std::filesystem::path& emptyTempDir() {
    // A trivially destructible buffer, so the atexit clean-up below can still read the name
    // after function-local statics (destroyed in reverse order of construction) are gone.
    static char name[4096];
    static const std::filesystem::path dir = [] {
        std::error_code ec;
        std::filesystem::path base = std::filesystem::temp_directory_path(ec);
        if (ec) {
            base = "/tmp";
        }
        const std::string pattern = (base / "vkmorph-fuzz-XXXXXX").string();
        if (pattern.size() >= sizeof(name)) {
            std::abort();  // no folder means the harness would test the wrong thing
        }
        pattern.copy(name, pattern.size());
        // mkdtemp gives a fresh folder per process, so parallel fuzz jobs do not share one.
        if (mkdtemp(name) == nullptr) {
            std::abort();
        }
        std::atexit([] {
            std::error_code ignored;
            std::filesystem::remove_all(name, ignored);
        });
        return std::filesystem::path(name);
    }();
    return dir;
}

}  // namespace morph::fuzz
