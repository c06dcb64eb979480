#pragma once

// VKMORPH_ADDRESS_SANITIZED is defined in builds with AddressSanitizer (gcc spells the test
// __SANITIZE_ADDRESS__, clang __has_feature; gcc 12 has no __has_feature, hence the nesting).
#if defined(__SANITIZE_ADDRESS__)
#define VKMORPH_ADDRESS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VKMORPH_ADDRESS_SANITIZED 1
#endif
#endif

namespace morph::vk {

// In AddressSanitizer builds, whose LeakSanitizer checks at exit, marks every shared library
// loaded so far (the Vulkan loader, the driver with its LLVM, the validation layer) as never to
// be unloaded. By exit vkDestroyInstance has dlclose'd the driver and the layers, so their
// frames in a leak's stack would print as "<unknown module>" and no suppression
// (tools/lsan.supp) could match them. Keeping them mapped costs nothing, because a later
// instance loads the same libraries again anyway. In other builds this does nothing.
void keepLoadedLibrariesForLeakReports();

// Runs `plant` with LeakSanitizer's recording paused, in AddressSanitizer builds: for the leaks
// tests plant on purpose (a VkBuffer never destroyed, to prove the validation verdict waits for
// teardown), whose memory the driver would otherwise report at exit. Elsewhere it just runs it.
template <typename Plant>
void withoutLeakRecording(Plant&& plant);

}  // namespace morph::vk

#if defined(VKMORPH_ADDRESS_SANITIZED)
#include <sanitizer/lsan_interface.h>
#endif

namespace morph::vk {

template <typename Plant>
void withoutLeakRecording(Plant&& plant) {
#if defined(VKMORPH_ADDRESS_SANITIZED)
    __lsan_disable();
    plant();
    __lsan_enable();
#else
    plant();
#endif
}

}  // namespace morph::vk
