// Where a frame is drawn when there is no window: the colour and depth attachments (multisampled
// where the device offers it), the single-sample image the colour resolves into, the render pass
// and framebuffer over them, and a host-visible buffer the frame is read back through. A
// window's swapchain path blits from resolvedColor() instead of reading back.
#pragma once

#include <cstdint>

#include "core/image.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/handle.h"
#include "vk/image.h"

namespace morph::render {

class OffscreenTarget {
public:
    // RGBA8 UNORM colour; depth D32 where offered, else D16 (the one the spec requires).
    static constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;
    // The layout resolvedColor() is in after each render pass, ready to be copied or blitted;
    // the pass's outgoing dependency makes its writes visible to the transfer stage.
    static constexpr VkImageLayout kResolvedLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;

    OffscreenTarget() = default;
    // width x height pixels (the caller checks them against the device); `multisample` asks
    // for 4x MSAA, which is used where the device offers it. Vulkan failures throw
    // vk::FatalError, as everywhere in vk/.
    OffscreenTarget(const vk::Context& context, uint32_t width, uint32_t height, bool multisample);

    uint32_t width() const { return mWidth; }
    uint32_t height() const { return mHeight; }
    VkSampleCountFlagBits samples() const { return mSamples; }
    VkRenderPass renderPass() const { return mRenderPass.get(); }

    // Begins the render pass (colour cleared to `clear`, depth to 1) and sets the viewport and
    // scissor to the whole target. Every draw's pipeline must use renderPass() and samples().
    void beginRenderPass(VkCommandBuffer cmd, const VkClearColorValue& clear) const;

    // The single-sample image holding the finished frame (the resolve image with MSAA, the
    // colour attachment without), in kResolvedLayout once the render pass has ended.
    VkImage resolvedColor() const;

    // Records, after the render pass, the copy of the frame into the read-back buffer and its
    // visibility to the host.
    void recordReadback(VkCommandBuffer cmd) const;
    // Once that submission has completed: the frame as RGBA8 rows, top row first. `image`'s
    // storage is reused when its size matches, so a frame loop allocates nothing.
    void readback(Image& image) const;

private:
    uint32_t mWidth = 0;
    uint32_t mHeight = 0;
    VkSampleCountFlagBits mSamples = VK_SAMPLE_COUNT_1_BIT;
    vk::Buffer mReadback;  // host visible
    vk::DeviceImage mColor;
    vk::DeviceImage mDepth;
    vk::DeviceImage mResolve;  // only with MSAA
    vk::RenderPass mRenderPass;
    vk::Framebuffer mFramebuffer;  // after the render pass and images it refers to
};

}  // namespace morph::render
