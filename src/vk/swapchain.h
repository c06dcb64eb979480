// A window's swapchain: the VkSwapchainKHR on the Context's surface, a view of each of its images
// and, per image, the semaphore that its presentation waits for. Move-only like every owner in
// vk/; recreated whole (with the old one handed to the new) when the window changes size.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace morph::vk {

struct SwapchainOptions {
    uint32_t width = 0;  // the window's framebuffer size; the surface may override it
    uint32_t height = 0;
    // FIFO (the one mode every device has: waits for the display's refresh) or, off, MAILBOX or
    // IMMEDIATE where the surface offers them.
    bool vsync = true;
};

class Swapchain {
public:
    Swapchain() = default;
    // The images carry COLOR_ATTACHMENT (the panel pass) and TRANSFER_DST (the frame is copied
    // in) and TRANSFER_SRC (screenshots). Returns nullopt with *error set when the surface
    // offers no usable format or size (a zero-size window is the caller's to skip).
    static std::optional<Swapchain> create(const Context& context, const SwapchainOptions& options,
                                           VkSwapchainKHR oldSwapchain, std::string* error);

    VkSwapchainKHR get() const { return mSwapchain.get(); }
    VkFormat format() const { return mFormat; }
    VkExtent2D extent() const { return mExtent; }
    uint32_t imageCount() const { return static_cast<uint32_t>(mImages.size()); }
    uint32_t minImageCount() const { return mMinImageCount; }
    VkImage image(uint32_t index) const { return mImages[index]; }
    VkImageView view(uint32_t index) const { return mViews[index].get(); }
    // Signalled by the frame's submission, waited for by the image's presentation. One per
    // image: a presentation may still hold its semaphore until that image is acquired again.
    VkSemaphore renderDone(uint32_t index) const { return mRenderDone[index].get(); }
    VkPresentModeKHR presentMode() const { return mPresentMode; }

private:
    SwapchainHandle mSwapchain;  // the images belong to it
    std::vector<VkImage> mImages;
    std::vector<ImageView> mViews;
    std::vector<Semaphore> mRenderDone;
    VkFormat mFormat = VK_FORMAT_UNDEFINED;
    VkExtent2D mExtent{0, 0};
    uint32_t mMinImageCount = 0;
    VkPresentModeKHR mPresentMode = VK_PRESENT_MODE_FIFO_KHR;
};

Semaphore createSemaphore(VkDevice device);

}  // namespace morph::vk
