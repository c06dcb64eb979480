// GPU timestamps for one command buffer at a time: a move-only owner of a VkQueryPool of
// timestamp queries, with the device's support and tick length read once. Where the queue
// cannot write timestamps (timestampValidBits == 0, or the device lacks
// timestampComputeAndGraphics) it is empty and every call is a no-op, so callers fall back to
// wall time without branching on the device.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace morph::vk {

class TimestampQueries {
public:
    TimestampQueries() = default;
    // `count` timestamps per command buffer, written by index.
    TimestampQueries(const Context& context, uint32_t count);

    bool supported() const { return static_cast<bool>(mPool); }

    // Outside a render pass, before the first write of a recording.
    void reset(VkCommandBuffer cmd) const;
    // Writes timestamp `index` once every earlier command has passed `stage`.
    void write(VkCommandBuffer cmd, VkPipelineStageFlagBits stage, uint32_t index) const;
    // After the submission was waited for: every timestamp in milliseconds since the first, or
    // nullopt when unsupported or a result is not available.
    std::optional<std::vector<double>> readMilliseconds() const;

private:
    VkDevice mDevice = VK_NULL_HANDLE;
    QueryPool mPool;
    uint32_t mCount = 0;
    double mNanosecondsPerTick = 0.0;
    uint64_t mValidMask = 0;
};

}  // namespace morph::vk
