// libFuzzer harness for the glTF/GLB parser (tinygltf plus our validation). The fake path lies
// in an empty temp folder: external buffers and images then resolve to missing files, which
// exercises the error paths without reading anything outside that folder.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_common.h"
#include "io/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path path = morph::fuzz::emptyTempDir() / "fuzz.gltf";
    // Limits far below the defaults, so a few header bytes cannot ask for gigabytes that the
    // loader would rightly allocate; what is fuzzed is that the limits hold.
    morph::io::GltfLimits limits;
    limits.maxFileBytes = 1 << 20;
    limits.maxVertices = 1 << 16;
    limits.maxTargets = 64;
    limits.maxVertexTargets = 1 << 18;
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    std::string error;
    const auto asset = morph::io::parseGltf(bytes, path, &error, limits);
    if (!asset && error.empty()) {
        __builtin_trap();
    }
    return 0;
}
