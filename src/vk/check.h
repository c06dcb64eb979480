// Error handling for Vulkan calls. Calls that must succeed go through MORPH_VK_CHECK, which in
// every build turns a failure into a vk::FatalError whose message is one line:
//   Vulkan: out of memory (vkAllocateMemory(...) returned VK_ERROR_OUT_OF_DEVICE_MEMORY,
//   buffer.cpp:22)
// A failure there is a driver fault, memory exhaustion or a lost device, not bad user input; it
// is not recoverable within the run, but it is not a crash either, so there is no abort (no core
// dump, no signal for scripts to misread). The CLI catches it at the top, prints
// "vkmorph: error: <message>" and exits with status 1; a test sees it as a failed test. The
// unwinding on the way destroys every Vulkan object in order (the destroy calls are valid on a
// lost device too), so a fatal error still ends in a clean exit: nothing leaks, nothing is left
// half-written. Files already written stay complete, because every output goes through
// io::writeFileAtomically. Expected failures (no device, missing feature) are reported through
// std::optional + std::string* error by the functions that can have them.
//
// Fault injection (tests only): VKMORPH_FAULT, read once per process, is a comma-separated list of
//   alloc-fail-after=N    the (N+1)-th and later vkAllocateMemory calls fail with
//                         VK_ERROR_OUT_OF_DEVICE_MEMORY (before Vulkan is called)
//   device-lost-after=N   the (N+1)-th and later CommandRunner::submitAndWait calls fail as if
//                         vkWaitForFences returned VK_ERROR_DEVICE_LOST
//   no-vertex-stores      the device is treated as lacking vertexPipelineStoresAndAtomics
//   leak-buffer           each device gets one VkBuffer that is never destroyed
// See vk/fault_injection.h.
#pragma once

#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace morph::vk {

const char* toString(VkResult result);

// A Vulkan call that had to succeed failed; what() is the one-line message, without the
// "vkmorph: error: " prefix.
class FatalError : public std::runtime_error {
public:
    explicit FatalError(const std::string& message) : std::runtime_error(message) {}
};

// Throws FatalError describing `expression` returning `result` at file:line.
[[noreturn]] void reportFatal(const char* expression, VkResult result, const char* file, int line);

}  // namespace morph::vk

#define MORPH_VK_CHECK(expr)                                                     \
    do {                                                                         \
        const VkResult morphVkResult_ = (expr);                                  \
        if (morphVkResult_ != VK_SUCCESS) {                                      \
            ::morph::vk::reportFatal(#expr, morphVkResult_, __FILE__, __LINE__); \
        }                                                                        \
    } while (0)
