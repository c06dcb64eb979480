// GPU timestamps for one command buffer at a time: a move-only owner of a VkQueryPool of
// timestamp queries, with the device's support and tick length read once. Where the queue
// cannot write timestamps (timestampValidBits == 0, or the device lacks
// timestampComputeAndGraphics) it is empty and every call is a no-op, so callers fall back to
// wall time without branching on the device.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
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
    // After the submission was waited for: writes every timestamp, in milliseconds since the
    // first, to out[0 .. count); false when unsupported or a result is not available. Allocates
    // nothing (it runs every frame).
    bool readMilliseconds(std::span<double> out) const;

private:
    VkDevice mDevice = VK_NULL_HANDLE;
    QueryPool mPool;
    uint32_t mCount = 0;
    double mNanosecondsPerTick = 0.0;
    uint64_t mValidMask = 0;
    mutable std::vector<uint64_t> mRaw;  // each result followed by its availability word
};

}  // namespace morph::vk
