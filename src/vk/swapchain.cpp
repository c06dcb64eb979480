#include "vk/swapchain.h"

#include <algorithm>

#include "vk/check.h"

namespace morph::vk {

namespace {

// 8-bit UNORM, so the renderer's RGBA8 UNORM frame copies in byte for byte (channel order aside)
// and a screenshot equals the headless PNG; an sRGB format would re-encode it.
std::optional<VkSurfaceFormatKHR> chooseFormat(VkPhysicalDevice device, VkSurfaceKHR surface) {
    uint32_t count = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(device, surface, &count, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(count);
    vkGetPhysicalDeviceSurfaceFormatsKHR(device, surface, &count, formats.data());
    for (VkFormat wanted : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM}) {
        for (const VkSurfaceFormatKHR& f : formats) {
            if (f.format == wanted && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                return f;
            }
        }
    }
    return std::nullopt;
}

VkPresentModeKHR choosePresentMode(VkPhysicalDevice device, VkSurfaceKHR surface, bool vsync) {
    if (vsync) {
        return VK_PRESENT_MODE_FIFO_KHR;
    }
    uint32_t count = 0;
    vkGetPhysicalDeviceSurfacePresentModesKHR(device, surface, &count, nullptr);
    std::vector<VkPresentModeKHR> modes(count);
    vkGetPhysicalDeviceSurfacePresentModesKHR(device, surface, &count, modes.data());
    for (VkPresentModeKHR wanted : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR}) {
        if (std::find(modes.begin(), modes.end(), wanted) != modes.end()) {
            return wanted;
        }
    }
    return VK_PRESENT_MODE_FIFO_KHR;
}

}  // namespace

Semaphore createSemaphore(VkDevice device) {
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore semaphore = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateSemaphore(device, &info, nullptr, &semaphore));
    return Semaphore(device, semaphore);
}

std::optional<Swapchain> Swapchain::create(const Context& context, const SwapchainOptions& options,
                                           VkSwapchainKHR oldSwapchain, std::string* error) {
    const VkPhysicalDevice physical = context.physicalDevice();
    const VkSurfaceKHR surface = context.surface();
    VkSurfaceCapabilitiesKHR caps;
    MORPH_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface, &caps));
    const std::optional<VkSurfaceFormatKHR> format = chooseFormat(physical, surface);
    if (!format) {
        *error = "the window's surface offers no 8-bit UNORM colour format";
        return std::nullopt;
    }
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                    VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                    VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    if ((caps.supportedUsageFlags & usage) != usage) {
        *error = "the window's swapchain images cannot be copied to and from";
        return std::nullopt;
    }
    // currentExtent is the window's size where the surface fixes it; 0xFFFFFFFF lets the
    // swapchain decide, within the limits.
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == UINT32_MAX) {
        extent.width =
            std::clamp(options.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent.height =
            std::clamp(options.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    if (extent.width == 0 || extent.height == 0) {
        *error = "the window has no area to draw into";
        return std::nullopt;
    }
    // One image more than the minimum, so acquiring never waits for the display to let go.
    uint32_t imageCount = caps.minImageCount + 1;
    if (caps.maxImageCount > 0) {
        imageCount = std::min(imageCount, caps.maxImageCount);
    }

    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface;
    info.minImageCount = imageCount;
    info.imageFormat = format->format;
    info.imageColorSpace = format->colorSpace;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    info.imageUsage = usage;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                            ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                            : caps.currentTransform;
    info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                              ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                              : VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR;
    info.presentMode = choosePresentMode(physical, surface, options.vsync);
    info.clipped = VK_TRUE;
    info.oldSwapchain = oldSwapchain;

    const VkDevice device = context.device();
    Swapchain swapchain;
    VkSwapchainKHR handle = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateSwapchainKHR(device, &info, nullptr, &handle));
    swapchain.mSwapchain = SwapchainHandle(device, handle);
    swapchain.mFormat = format->format;
    swapchain.mExtent = extent;
    swapchain.mMinImageCount = imageCount;
    swapchain.mPresentMode = info.presentMode;

    uint32_t count = 0;
    MORPH_VK_CHECK(vkGetSwapchainImagesKHR(device, handle, &count, nullptr));
    swapchain.mImages.resize(count);
    MORPH_VK_CHECK(vkGetSwapchainImagesKHR(device, handle, &count, swapchain.mImages.data()));
    for (VkImage image : swapchain.mImages) {
        VkImageViewCreateInfo viewInfo{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        viewInfo.image = image;
        viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
        viewInfo.format = format->format;
        viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        MORPH_VK_CHECK(vkCreateImageView(device, &viewInfo, nullptr, &view));
        swapchain.mViews.emplace_back(device, view);
        swapchain.mRenderDone.push_back(createSemaphore(device));
    }
    return swapchain;
}

}  // namespace morph::vk
