// The sanitizer stage's own check: a process that leaks one block of our own on purpose, while a
// validated Vulkan device is open, must fail LeakSanitizer with a report that names the block.
// Built only in AddressSanitizer builds (tools/sanitize.sh), where ctest passes it when the
// report appears. It proves that leak checking is really on for the GPU tests, and that
// tools/lsan.supp and the libraries kept mapped for it hide nothing of ours.
//
// Exits 77 (ctest's skip) without a Vulkan device, unless VKMORPH_REQUIRE_GPU=1.
#include <cstdio>
#include <cstring>
#include <string>

#include "gpu/gpu_test_support.h"

namespace {

// noinline and volatile: the pointer must really be dropped, not kept in a register or folded.
[[gnu::noinline]] void leakOneBlockOnPurpose() {
    char* volatile block = new char[123];
    std::memset(block, 1, 123);
    block = nullptr;
}

}  // namespace

int main() {
    std::string reason;
    const auto context = morph::test::createValidatedContext(&reason);
    if (!context) {
        std::printf("no validated Vulkan device: %s\n", reason.c_str());
        return morph::test::gpuRequired() ? 1 : 77;
    }
    leakOneBlockOnPurpose();
    std::printf("leaked 123 bytes on purpose; LeakSanitizer must report them at exit\n");
    return 0;
}
