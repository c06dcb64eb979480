// One primary command buffer, its pool and a fence: headless frames record, submit, then wait
// on the fence before the CPU touches what the GPU wrote.
#pragma once

#include <span>

#include "vk/context.h"
#include "vk/handle.h"

namespace morph::vk {

// A barrier on a whole buffer, queue family unchanged.
VkBufferMemoryBarrier bufferBarrier(VkBuffer buffer, VkAccessFlags src, VkAccessFlags dst);

// Records buffer barriers between two stage masks.
void pipelineBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                     std::span<const VkBufferMemoryBarrier> barriers);
inline void pipelineBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                            const VkBufferMemoryBarrier& barrier) {
    pipelineBarrier(cmd, src, dst, std::span<const VkBufferMemoryBarrier>(&barrier, 1));
}

// A layout transition of a whole single-mip colour image, queue family unchanged.
VkImageMemoryBarrier colorImageBarrier(VkImage image, VkImageLayout from, VkImageLayout to,
                                       VkAccessFlags src, VkAccessFlags dst);

// Records one image barrier between two stage masks.
void pipelineBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                     const VkImageMemoryBarrier& barrier);

class CommandRunner {
public:
    explicit CommandRunner(const Context& context);

    // Resets the pool and begins recording (one-time submit). The previous submission must
    // have been waited for, which submitAndWait guarantees.
    VkCommandBuffer begin();
    // Ends, submits and waits for completion.
    void submitAndWait();

private:
    const Context* mContext;
    CommandPool mPool;  // declared before the fence; the command buffer is freed with the pool
    Fence mFence;
    VkCommandBuffer mCommandBuffer = VK_NULL_HANDLE;
};

}  // namespace morph::vk
