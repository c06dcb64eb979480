// libFuzzer harness for the scene (JSON) parser. The fake path lies in an empty temp folder, so
// the mesh paths a scene names resolve to nothing real.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_common.h"
#include "io/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path path = morph::fuzz::emptyTempDir() / "fuzz.json";
    const std::string_view json(reinterpret_cast<const char*>(data), size);
    std::string error;
    const auto scene = morph::io::parseScene(json, path, &error);
    if (!scene && error.empty()) {
        __builtin_trap();
    }
    return 0;
}
