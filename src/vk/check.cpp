#include "vk/check.h"

#include <cstdio>
#include <cstdlib>

namespace morph::vk {

const char* toString(VkResult result) {
    switch (result) {
#define MORPH_CASE(name) \
    case name:           \
        return #name
        MORPH_CASE(VK_SUCCESS);
        MORPH_CASE(VK_NOT_READY);
        MORPH_CASE(VK_TIMEOUT);
        MORPH_CASE(VK_EVENT_SET);
        MORPH_CASE(VK_EVENT_RESET);
        MORPH_CASE(VK_INCOMPLETE);
        MORPH_CASE(VK_ERROR_OUT_OF_HOST_MEMORY);
        MORPH_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY);
        MORPH_CASE(VK_ERROR_INITIALIZATION_FAILED);
        MORPH_CASE(VK_ERROR_DEVICE_LOST);
        MORPH_CASE(VK_ERROR_MEMORY_MAP_FAILED);
        MORPH_CASE(VK_ERROR_LAYER_NOT_PRESENT);
        MORPH_CASE(VK_ERROR_EXTENSION_NOT_PRESENT);
        MORPH_CASE(VK_ERROR_FEATURE_NOT_PRESENT);
        MORPH_CASE(VK_ERROR_INCOMPATIBLE_DRIVER);
        MORPH_CASE(VK_ERROR_TOO_MANY_OBJECTS);
        MORPH_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED);
        MORPH_CASE(VK_ERROR_FRAGMENTED_POOL);
        MORPH_CASE(VK_ERROR_UNKNOWN);
        MORPH_CASE(VK_ERROR_OUT_OF_POOL_MEMORY);
        MORPH_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE);
        MORPH_CASE(VK_ERROR_FRAGMENTATION);
        MORPH_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS);
#undef MORPH_CASE
        default:
            return "VK_ERROR_(unrecognized)";
    }
}

void reportFatal(const char* expression, VkResult result, const char* file, int line) {
    std::fprintf(stderr, "vkmorph: fatal Vulkan error: %s returned %s (%s:%d)\n", expression,
                 toString(result), file, line);
    std::fflush(stderr);
    std::abort();
}

}  // namespace morph::vk
