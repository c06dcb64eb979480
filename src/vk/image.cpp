#include "vk/image.h"

#include "vk/buffer.h"
#include "vk/check.h"

namespace morph::vk {

DeviceImage createImage2D(const Context& context, uint32_t width, uint32_t height, VkFormat format,
                          VkImageUsageFlags usage, VkSampleCountFlagBits samples) {
    const VkDevice device = context.device();
    DeviceImage result;
    result.mFormat = format;

    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {width, height, 1};
    info.mipLevels = 1;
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
    viewInfo.subresourceRange.levelCount = 1;
    viewInfo.subresourceRange.layerCount = 1;
    VkImageView view = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateImageView(device, &viewInfo, nullptr, &view));
    result.mView = ImageView(device, view);
    return result;
}

}  // namespace morph::vk
