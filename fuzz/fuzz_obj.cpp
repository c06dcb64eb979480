// libFuzzer harness for the OBJ parser: any bytes must give a mesh or an error, never a crash,
// a sanitizer report or a hang.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "io/obj_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // Limits far below the defaults, so the fuzzer spends its time on parsing paths instead of
    // on legitimately huge allocations (the limits themselves are what is checked).
    morph::io::ObjLimits limits;
    limits.maxFileBytes = 1 << 20;
    limits.maxVertices = 1 << 16;
    limits.maxFaceCorners = 1 << 18;
    limits.maxCornersPerFace = 256;
    limits.maxLineBytes = 1 << 16;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::string error;
    const auto mesh = morph::io::parseObj(text, "fuzz.obj", &error, limits);
    // Failure must always explain itself.
    if (!mesh && error.empty()) {
        __builtin_trap();
    }
    return 0;
}
