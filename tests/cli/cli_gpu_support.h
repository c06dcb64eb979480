// The CLI fixture for tests that run the binary on a device: it skips with the reason when no
// validated Vulkan device exists, and fails instead under VKMORPH_REQUIRE_GPU=1 (CI).
#pragma once

#include "cli/cli_support.h"
#include "gpu/gpu_test_support.h"

namespace morph::test {

class CliGpuTest : public CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        openContextOrSkip(&mContext);
    }
    std::unique_ptr<vk::Context> mContext;
};

}  // namespace morph::test
