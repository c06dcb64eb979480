// The validation verdict waits for teardown: the layer reports a Vulkan object left alive only at
// vkDestroyDevice, so a count taken while the device is open misses it. Every GPU fixture
// (GpuTest) and every command (closeSession in src/app) counts after destroying the context.
#include <gtest/gtest.h>

#include "gpu/gpu_test_support.h"
#include "vk/leak_check_support.h"

namespace morph::test {
namespace {

TEST(ValidationTeardown, anUndestroyedBufferIsCountedOnlyAtTeardown) {
    std::unique_ptr<vk::Context> context;
    openContextOrSkip(&context);
    if (!context) {
        return;
    }
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 256;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer leaked = VK_NULL_HANDLE;
    VkResult result = VK_ERROR_UNKNOWN;
    vk::withoutLeakRecording(
        [&] { result = vkCreateBuffer(context->device(), &info, nullptr, &leaked); });
    ASSERT_EQ(result, VK_SUCCESS);
    // The planted leak: `leaked` is never destroyed.
    EXPECT_EQ(context->validationMessageCount(), 0u) << "reported before teardown";
    EXPECT_GE(destroyAndCountValidationMessages(context), 1u)
        << "the leaked buffer was not reported at vkDestroyDevice";
}

}  // namespace
}  // namespace morph::test
