// Collects descriptor writes (buffers, texel-buffer views, images), for any number of sets, and
// issues them in one vkUpdateDescriptorSets. It owns the VkDescriptor*Info structures the writes
// point at, so callers need not keep arrays alive by hand.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include <vulkan/vulkan.h>

namespace morph::vk {

class DescriptorWriter {
public:
    // A uniform or storage buffer, [offset, offset + range).
    DescriptorWriter& buffer(VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                             VkBuffer buffer, VkDeviceSize offset = 0,
                             VkDeviceSize range = VK_WHOLE_SIZE);
    // A uniform or storage texel buffer.
    DescriptorWriter& texelView(VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                                VkBufferView view);
    // A sampled or storage image, or a combined image sampler (`sampler` then not null).
    DescriptorWriter& image(VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                            VkImageView view, VkImageLayout layout,
                            VkSampler sampler = VK_NULL_HANDLE);

    // Issues every collected write at once and forgets them.
    void update(VkDevice device);

    size_t pendingWrites() const { return mWrites.size(); }

private:
    VkWriteDescriptorSet& add(VkDescriptorSet set, uint32_t binding, VkDescriptorType type);

    // Deques: growing them never moves an element, so the writes' pointers stay valid.
    std::deque<VkDescriptorBufferInfo> mBufferInfos;
    std::deque<VkBufferView> mTexelViews;
    std::deque<VkDescriptorImageInfo> mImageInfos;
    std::vector<VkWriteDescriptorSet> mWrites;
};

}  // namespace morph::vk
