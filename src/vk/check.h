// Error handling for Vulkan calls. Calls that must succeed go through MORPH_VK_CHECK, which in
// every build reports a failure as one line and exits with status 1:
//   vkmorph: error: Vulkan: out of memory (vkAllocateMemory(...) returned
//   VK_ERROR_OUT_OF_DEVICE_MEMORY, buffer.cpp:22)
// A failure there is a driver fault, memory exhaustion or a lost device, not bad user input; it
// is not recoverable within the run, but it is not a crash either, so there is no abort (no core
// dump, no signal for scripts to misread). Files already written stay complete: every output
// goes through io::writeFileAtomically, so an exit can leave no partial or temporary file.
// Expected failures (no device, missing feature) are reported through std::optional +
// std::string* error by the functions that can have them.
//
// Fault injection (tests only): VKMORPH_FAULT, read once per process, is a comma-separated list of
//   alloc-fail-after=N    the (N+1)-th and later vkAllocateMemory calls fail with
//                         VK_ERROR_OUT_OF_DEVICE_MEMORY (before Vulkan is called)
//   device-lost-after=N   the (N+1)-th and later CommandRunner::submitAndWait calls fail as if
//                         vkWaitForFences returned VK_ERROR_DEVICE_LOST
//   no-vertex-stores      the device is treated as lacking vertexPipelineStoresAndAtomics
// See vk/fault_injection.h.
#pragma once

#include <vulkan/vulkan.h>

namespace morph::vk {

const char* toString(VkResult result);

[[noreturn]] void reportFatal(const char* expression, VkResult result, const char* file, int line);

}  // namespace morph::vk

#define MORPH_VK_CHECK(expr)                                                     \
    do {                                                                         \
        const VkResult morphVkResult_ = (expr);                                  \
        if (morphVkResult_ != VK_SUCCESS) {                                      \
            ::morph::vk::reportFatal(#expr, morphVkResult_, __FILE__, __LINE__); \
        }                                                                        \
    } while (0)
