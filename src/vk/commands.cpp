#include "vk/commands.h"

#include <cstdint>

#include "vk/check.h"
#include "vk/fault_injection.h"

namespace morph::vk {

VkBufferMemoryBarrier bufferBarrier(VkBuffer buffer, VkAccessFlags src, VkAccessFlags dst) {
    VkBufferMemoryBarrier barrier{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    barrier.srcAccessMask = src;
    barrier.dstAccessMask = dst;
    barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.buffer = buffer;
    barrier.size = VK_WHOLE_SIZE;
    return barrier;
}

void pipelineBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                     std::span<const VkBufferMemoryBarrier> barriers) {
    vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, static_cast<uint32_t>(barriers.size()),
                         barriers.data(), 0, nullptr);
}

VkImageMemoryBarrier colorImageBarrier(VkImage image, VkImageLayout from, VkImageLayout to,
                                       VkAccessFlags src, VkAccessFlags dst) {
    VkImageMemoryBarrier barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    barrier.srcAccessMask = src;
    barrier.dstAccessMask = dst;
    barrier.oldLayout = from;
    barrier.newLayout = to;
    barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.image = image;
    barrier.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    return barrier;
}

void pipelineBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                     const VkImageMemoryBarrier& barrier) {
    vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, 0, nullptr, 1, &barrier);
}

CommandRunner::CommandRunner(const Context& context) : mContext(&context) {
    const VkDevice device = context.device();
    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    poolInfo.queueFamilyIndex = context.queueFamily();
    VkCommandPool pool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateCommandPool(device, &poolInfo, nullptr, &pool));
    mPool = CommandPool(device, pool);

    VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    allocate.commandPool = pool;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    MORPH_VK_CHECK(vkAllocateCommandBuffers(device, &allocate, &mCommandBuffer));

    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateFence(device, &fenceInfo, nullptr, &fence));
    mFence = Fence(device, fence);
}

VkCommandBuffer CommandRunner::begin() {
    MORPH_VK_CHECK(vkResetCommandPool(mContext->device(), mPool.get(), 0));
    VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    MORPH_VK_CHECK(vkBeginCommandBuffer(mCommandBuffer, &info));
    return mCommandBuffer;
}

void CommandRunner::submitAndWait() {
    MORPH_VK_CHECK(vkEndCommandBuffer(mCommandBuffer));
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &mCommandBuffer;
    const VkFence fence = mFence.get();
    MORPH_VK_CHECK(vkQueueSubmit(mContext->queue(), 1, &submit, fence));
    VkResult waited = vkWaitForFences(mContext->device(), 1, &fence, VK_TRUE, UINT64_MAX);
    // An injected loss replaces a successful wait, so the GPU work really finished and the exit
    // that follows leaves nothing in flight, as after a real lost device.
    if (waited == VK_SUCCESS && fault::loseDeviceOnNextWait()) {
        waited = VK_ERROR_DEVICE_LOST;
    }
    if (waited != VK_SUCCESS) {
        reportFatal("vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX)", waited, __FILE__,
                    __LINE__);
    }
    MORPH_VK_CHECK(vkResetFences(mContext->device(), 1, &fence));
}

}  // namespace morph::vk
