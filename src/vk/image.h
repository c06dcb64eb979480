// 2D images with one view each: the renderer's color, depth and resolve targets.
#pragma once

#include "vk/context.h"
#include "vk/handle.h"

namespace morph::vk {

class DeviceImage {
public:
    DeviceImage() = default;

    VkImage get() const { return mImage.get(); }
    VkImageView view() const { return mView.get(); }
    VkFormat format() const { return mFormat; }

private:
    friend DeviceImage createImage2D(const Context&, uint32_t, uint32_t, VkFormat,
                                     VkImageUsageFlags, VkSampleCountFlagBits);

    DeviceMemory mMemory;  // destroyed last: the image and its view depend on it
    ImageHandle mImage;
    ImageView mView;
    VkFormat mFormat = VK_FORMAT_UNDEFINED;
};

// Device-local, optimal tiling; the view covers the color or depth aspect by format.
DeviceImage createImage2D(const Context& context, uint32_t width, uint32_t height, VkFormat format,
                          VkImageUsageFlags usage, VkSampleCountFlagBits samples);

}  // namespace morph::vk
