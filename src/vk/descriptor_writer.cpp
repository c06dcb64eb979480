#include "vk/descriptor_writer.h"

namespace morph::vk {

VkWriteDescriptorSet& DescriptorWriter::add(VkDescriptorSet set, uint32_t binding,
                                            VkDescriptorType type) {
    VkWriteDescriptorSet& write = mWrites.emplace_back();
    write = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set;
    write.dstBinding = binding;
    write.descriptorCount = 1;
    write.descriptorType = type;
    return write;
}

DescriptorWriter& DescriptorWriter::buffer(VkDescriptorSet set, uint32_t binding,
                                           VkDescriptorType type, VkBuffer buffer,
                                           VkDeviceSize offset, VkDeviceSize range) {
    mBufferInfos.push_back({buffer, offset, range});
    add(set, binding, type).pBufferInfo = &mBufferInfos.back();
    return *this;
}

DescriptorWriter& DescriptorWriter::texelView(VkDescriptorSet set, uint32_t binding,
                                              VkDescriptorType type, VkBufferView view) {
    mTexelViews.push_back(view);
    add(set, binding, type).pTexelBufferView = &mTexelViews.back();
    return *this;
}

DescriptorWriter& DescriptorWriter::image(VkDescriptorSet set, uint32_t binding,
                                          VkDescriptorType type, VkImageView view,
                                          VkImageLayout layout, VkSampler sampler) {
    mImageInfos.push_back({sampler, view, layout});
    add(set, binding, type).pImageInfo = &mImageInfos.back();
    return *this;
}

void DescriptorWriter::update(VkDevice device) {
    if (!mWrites.empty()) {
        vkUpdateDescriptorSets(device, static_cast<uint32_t>(mWrites.size()), mWrites.data(), 0,
                               nullptr);
    }
    mWrites.clear();
    mBufferInfos.clear();
    mTexelViews.clear();
    mImageInfos.clear();
}

}  // namespace morph::vk
