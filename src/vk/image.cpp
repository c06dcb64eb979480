#include "vk/image.h"

#include <algorithm>
#include <cstring>

#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/commands.h"

namespace morph::vk {

DeviceImage createImage2D(const Context& context, uint32_t width, uint32_t height, VkFormat format,
                          VkImageUsageFlags usage, VkSampleCountFlagBits samples,
                          uint32_t mipLevels) {
    const VkDevice device = context.device();
    DeviceImage result;
    result.mFormat = format;
    result.mMipLevels = mipLevels;

    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {width, height, 1};
    info.mipLevels = mipLevels;
    info.arrayLayers = 1;
    info.samples = samples;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage image = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateImage(device, &info, nullptr, &image));
    result.mImage = ImageHandle(device, image);

    VkMemoryRequirements requirements;
    vkGetImageMemoryRequirements(device, image, &requirements);
    result.mMemory = allocateMemory(context, requirements, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    MORPH_VK_CHECK(vkBindImageMemory(device, image, result.mMemory.get(), 0));

    const bool isDepth = format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM ||
                         format == VK_FORMAT_D24_UNORM_S8_UINT ||
                         format == VK_FORMAT_D32_SFLOAT_S8_UINT;
    VkImageViewCreateInfo viewInfo{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    viewInfo.image = image;
    viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
    viewInfo.format = format;
    viewInfo.subresourceRange.aspectMask =
        isDepth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
    viewInfo.subresourceRange.levelCount = mipLevels;
    viewInfo.subresourceRange.layerCount = 1;
    VkImageView view = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateImageView(device, &viewInfo, nullptr, &view));
    result.mView = ImageView(device, view);
    return result;
}

uint32_t fullMipLevelCount(uint32_t width, uint32_t height) {
    uint32_t levels = 1;
    for (uint32_t side = std::max(width, height); side > 1; side /= 2) {
        ++levels;
    }
    return levels;
}

bool canBlitLinear(const Context& context, VkFormat format) {
    VkFormatProperties properties;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), format, &properties);
    const VkFormatFeatureFlags needed = VK_FORMAT_FEATURE_BLIT_SRC_BIT |
                                        VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                        VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    return (properties.optimalTilingFeatures & needed) == needed;
}

namespace {

// A layout transition of mip levels [firstLevel, firstLevel + levelCount) of a colour image.
void transitionLevels(VkCommandBuffer cmd, VkImage image, uint32_t firstLevel, uint32_t levelCount,
                      VkImageLayout from, VkImageLayout to, VkAccessFlags srcAccess,
                      VkAccessFlags dstAccess, VkPipelineStageFlags srcStage,
                      VkPipelineStageFlags dstStage) {
    VkImageMemoryBarrier barrier = colorImageBarrier(image, from, to, srcAccess, dstAccess);
    barrier.subresourceRange.baseMipLevel = firstLevel;
    barrier.subresourceRange.levelCount = levelCount;
    pipelineBarrier(cmd, srcStage, dstStage, barrier);
}

}  // namespace

DeviceImage createTexture2D(const Context& context, CommandRunner& commands, uint32_t width,
                            uint32_t height, VkFormat format, std::span<const uint8_t> rgba,
                            bool mipmaps) {
    const uint32_t levels =
        mipmaps && canBlitLinear(context, format) ? fullMipLevelCount(width, height) : 1;
    VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    if (levels > 1) {
        usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    }
    DeviceImage image =
        createImage2D(context, width, height, format, usage, VK_SAMPLE_COUNT_1_BIT, levels);
    Buffer staging = createBuffer(context, rgba.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                  MemoryKind::HostVisible);
    std::memcpy(staging.mapped(), rgba.data(), rgba.size());

    VkCommandBuffer cmd = commands.begin();
    const VkImage handle = image.get();
    transitionLevels(cmd, handle, 0, levels, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_HOST_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {width, height, 1};
    vkCmdCopyBufferToImage(cmd, staging.get(), handle, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &copy);
    // Level l - 1 becomes the blit source of level l, then waits in TRANSFER_SRC for the final
    // transition of all levels together.
    int32_t levelWidth = static_cast<int32_t>(width);
    int32_t levelHeight = static_cast<int32_t>(height);
    for (uint32_t level = 1; level < levels; ++level) {
        transitionLevels(cmd, handle, level - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
                         VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_TRANSFER_BIT);
        const int32_t nextWidth = std::max(levelWidth / 2, 1);
        const int32_t nextHeight = std::max(levelHeight / 2, 1);
        VkImageBlit blit{};
        blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level - 1, 0, 1};
        blit.srcOffsets[1] = {levelWidth, levelHeight, 1};
        blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
        blit.dstOffsets[1] = {nextWidth, nextHeight, 1};
        vkCmdBlitImage(cmd, handle, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, handle,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
        levelWidth = nextWidth;
        levelHeight = nextHeight;
    }
    if (levels > 1) {
        transitionLevels(cmd, handle, 0, levels - 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_READ_BIT,
                         VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
    }
    transitionLevels(cmd, handle, levels - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
                     VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                     VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
    commands.submitAndWait();
    return image;
}

Sampler createSampler(VkDevice device, const SamplerDesc& desc) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = desc.magFilter;
    info.minFilter = desc.minFilter;
    info.mipmapMode = desc.mipmapMode;
    info.addressModeU = desc.addressU;
    info.addressModeV = desc.addressV;
    info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.maxLod = VK_LOD_CLAMP_NONE;
    VkSampler sampler = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateSampler(device, &info, nullptr, &sampler));
    return Sampler(device, sampler);
}

}  // namespace morph::vk
