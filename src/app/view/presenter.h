// Puts frames on the window: each frame the renderer's RGBA8 image (the very pixels `render`
// writes to PNG) is copied into the acquired swapchain image, a second pass draws the Dear ImGui
// panel on top, and the image is presented. A screenshot reads the presented image back from the
// swapchain. One frame in flight: the renderer already waits for its own frame, so the window's
// work is waited for too, which keeps every reuse of a buffer or semaphore trivially ordered.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/image.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/handle.h"
#include "vk/swapchain.h"

struct ImDrawData;

namespace morph::app::view {

class Presenter {
public:
    // Creates the swapchain for the framebuffer size, the panel's render pass and Dear ImGui's
    // Vulkan backend (whose GLFW side the caller set up). nullptr with *error on failure.
    static std::unique_ptr<Presenter> create(const vk::Context& context, VkExtent2D size,
                                             bool vsync, std::string* error);
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    // The size frames must have: the swapchain's extent.
    VkExtent2D extent() const { return mSwapchain.extent(); }
    VkPresentModeKHR presentMode() const { return mSwapchain.presentMode(); }
    // Rebuilds the swapchain for a new framebuffer size (not zero).
    void recreate(VkExtent2D size);

    // Presented: shown. Stale: shown (and any screenshot taken), but the swapchain no longer
    // fits the window: recreate before the next frame. OutOfDate: nothing was shown; recreate
    // and draw the frame again.
    enum class Result { Presented, Stale, OutOfDate };
    // Shows `frame` (extent-sized RGBA8) with `panel` drawn on it (nullptr: no panel); with
    // `screenshot`, also reads the presented pixels back into it as RGBA8.
    Result present(const Image& frame, ImDrawData* panel, Image* screenshot);

private:
    explicit Presenter(const vk::Context& context, bool vsync);
    void createFramebuffers();
    void createRenderPass();

    const vk::Context& mContext;
    bool mVsync;
    vk::CommandRunner mCommands;  // the font upload
    vk::CommandPool mPool;
    VkCommandBuffer mCommandBuffer = VK_NULL_HANDLE;
    vk::Fence mFence;
    vk::Semaphore mImageAcquired;
    vk::DescriptorPool mImguiPool;
    vk::RenderPass mRenderPass;
    vk::Swapchain mSwapchain;
    std::vector<vk::Framebuffer> mFramebuffers;
    vk::Buffer mUpload;    // the frame on its way in
    vk::Buffer mReadback;  // the screenshot on its way out
    bool mImguiReady = false;
};

}  // namespace morph::app::view
