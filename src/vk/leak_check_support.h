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

}  // namespace morph::vk
