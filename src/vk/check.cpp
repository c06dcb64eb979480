#include "vk/check.h"

#include <cstring>
#include <string>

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

namespace {

// What a person can act on: memory and device loss in words, anything else by its name.
const char* describe(VkResult result) {
    switch (result) {
        case VK_ERROR_OUT_OF_DEVICE_MEMORY:
        case VK_ERROR_OUT_OF_HOST_MEMORY:
            return "out of memory";
        case VK_ERROR_DEVICE_LOST:
            return "the device was lost";
        default:
            return toString(result);
    }
}

// The file name alone: the build machine's source path says nothing to a user.
const char* baseName(const char* path) {
    const char* slash = std::strrchr(path, '/');
    return slash ? slash + 1 : path;
}

}  // namespace

void reportFatal(const char* expression, VkResult result, const char* file, int line) {
    throw FatalError(std::string("Vulkan: ") + describe(result) + " (" + expression + " returned " +
                     toString(result) + ", " + baseName(file) + ":" + std::to_string(line) + ")");
}

}  // namespace morph::vk
