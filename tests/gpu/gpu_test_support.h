// Shared set-up for tests that touch Vulkan: every one runs with VK_LAYER_KHRONOS_validation and
// synchronization validation, and fails on any validation warning or error. Without a device the
// tests skip with the reason, unless VKMORPH_REQUIRE_GPU=1 (set by tools/test.sh in CI), where a
// missing device is a failure.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "vk/context.h"

namespace morph::test {

inline bool gpuRequired() {
    const char* value = std::getenv("VKMORPH_REQUIRE_GPU");
    return value && std::string(value) == "1";
}

// A validated context, or nullptr with the reason in *reason.
inline std::unique_ptr<vk::Context> createValidatedContext(std::string* reason) {
    vk::ContextOptions options;
    options.validation = true;
    return vk::Context::createHeadless(options, reason);
}

// Whether the golden images apply on the device named `gpuName`. They are lavapipe renders, so
// other drivers (their rasterization and float rounding) draw slightly different pictures: the
// golden tests skip there, unless VKMORPH_GOLDEN_ANY_DEVICE=1 asks them to compare anyway and
// report the differences (tools/gpu_check.sh, which expects them and does not fail on them).
inline bool goldensApplyTo(const std::string& gpuName) {
    const char* anyDevice = std::getenv("VKMORPH_GOLDEN_ANY_DEVICE");
    return gpuName.find("llvmpipe") != std::string::npos ||
           (anyDevice != nullptr && std::string(anyDevice) == "1");
}

// For a fixture's SetUp: the validated context in *context, or, without a device, the test
// skipped with the reason (failed under VKMORPH_REQUIRE_GPU=1) and *context left empty.
inline void openContextOrSkip(std::unique_ptr<vk::Context>* context) {
    std::string reason;
    *context = createValidatedContext(&reason);
    if (!*context) {
        if (gpuRequired()) {
            FAIL() << "VKMORPH_REQUIRE_GPU=1 but no validated Vulkan device: " << reason;
        }
        GTEST_SKIP() << "no validated Vulkan device: " << reason;
    }
}

// Destroys the context (device, then instance) and returns the validation messages counted from
// instance creation through that teardown: objects left alive are reported only at
// vkDestroyDevice, so a count taken while the device is open misses them.
inline uint32_t destroyAndCountValidationMessages(std::unique_ptr<vk::Context>& context) {
    if (!context) {
        return 0;
    }
    const std::shared_ptr<const vk::Context::DebugState> log = context->validationLog();
    context.reset();
    return log->messageCount.load();
}

// Fixture: SetUp creates the context (skipping or failing as above); TearDown destroys it and
// asserts that the validation layer stayed silent, teardown included. Everything a test creates
// on the context must be gone by then (locals of the test body are).
class GpuTest : public ::testing::Test {
protected:
    void SetUp() override { openContextOrSkip(&mContext); }
    void TearDown() override {
        EXPECT_EQ(destroyAndCountValidationMessages(mContext), 0u)
            << "validation messages were reported (printed above)";
    }
    bool isLavapipe() const { return mContext->gpu().name.find("llvmpipe") != std::string::npos; }
    bool goldensApply() const { return goldensApplyTo(mContext->gpu().name); }

    std::unique_ptr<vk::Context> mContext;
};

}  // namespace morph::test
