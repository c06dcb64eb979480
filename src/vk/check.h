// Error handling for Vulkan calls. Calls that must succeed go through MORPH_VK_CHECK, which in
// every build prints the expression, file:line and the VkResult's name, then aborts: a failure
// there is a driver fault or a bug, not bad user input. Expected failures (no device, missing
// feature) are reported through std::optional + std::string* error by the functions that can
// have them.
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
