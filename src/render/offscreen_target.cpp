#include "render/offscreen_target.h"

#include <cstring>

#include "vk/check.h"
#include "vk/commands.h"

namespace morph::render {

namespace {
// Four samples: every device that offers MSAA offers 4x, and lavapipe offers nothing else.
constexpr VkSampleCountFlagBits kPreferredSamples = VK_SAMPLE_COUNT_4_BIT;
}  // namespace

OffscreenTarget::OffscreenTarget(const vk::Context& context, uint32_t width, uint32_t height,
                                 bool multisample)
    : mWidth(width), mHeight(height) {
    const VkDevice device = context.device();
    mSamples = multisample && (context.maxColorDepthSamples() >= kPreferredSamples)
                   ? kPreferredSamples
                   : VK_SAMPLE_COUNT_1_BIT;
    VkFormatProperties depthProperties;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), VK_FORMAT_D32_SFLOAT,
                                        &depthProperties);
    // D16 is the one depth format the spec requires; D32 is preferred where it is offered.
    const VkFormat depthFormat =
        (depthProperties.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT)
            ? VK_FORMAT_D32_SFLOAT
            : VK_FORMAT_D16_UNORM;
    mReadback = vk::createBuffer(context, VkDeviceSize{width} * height * 4,
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryKind::HostVisible);
    const bool msaa = mSamples != VK_SAMPLE_COUNT_1_BIT;
    mColor = vk::createImage2D(
        context, mWidth, mHeight, kColorFormat,
        msaa ? VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT
             : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
        mSamples);
    mDepth = vk::createImage2D(
        context, mWidth, mHeight, depthFormat,
        VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
        mSamples);
    if (msaa) {
        mResolve =
            vk::createImage2D(context, mWidth, mHeight, kColorFormat,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              VK_SAMPLE_COUNT_1_BIT);
    }

    VkAttachmentDescription attachments[3]{};
    attachments[0].format = kColorFormat;
    attachments[0].samples = mSamples;
    attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    attachments[0].storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    attachments[0].finalLayout = msaa ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : kResolvedLayout;
    attachments[1].format = depthFormat;
    attachments[1].samples = mSamples;
    attachments[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    attachments[2] = attachments[0];
    attachments[2].samples = VK_SAMPLE_COUNT_1_BIT;
    attachments[2].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[2].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachments[2].finalLayout = kResolvedLayout;

    const VkAttachmentReference colorRef{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    const VkAttachmentReference depthRef{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    const VkAttachmentReference resolveRef{2, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &colorRef;
    subpass.pResolveAttachments = msaa ? &resolveRef : nullptr;
    subpass.pDepthStencilAttachment = &depthRef;

    // In: the previous frame's attachment writes and its copy out of the image must finish
    // before this frame clears and writes them again (write-after-write, write-after-read).
    // Out: the resolved colour must be written before the copy to the read-back buffer.
    VkSubpassDependency dependencies[2]{};
    dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[0].dstSubpass = 0;
    dependencies[0].srcStageMask =
        VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
        VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
    dependencies[0].srcAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                   VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    dependencies[0].dstAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
        VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    dependencies[1].srcSubpass = 0;
    dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;

    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = msaa ? 3 : 2;
    info.pAttachments = attachments;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 2;
    info.pDependencies = dependencies;
    VkRenderPass renderPass = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateRenderPass(device, &info, nullptr, &renderPass));
    mRenderPass = vk::RenderPass(device, renderPass);

    const VkImageView views[3] = {mColor.view(), mDepth.view(), msaa ? mResolve.view() : nullptr};
    VkFramebufferCreateInfo framebufferInfo{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    framebufferInfo.renderPass = renderPass;
    framebufferInfo.attachmentCount = info.attachmentCount;
    framebufferInfo.pAttachments = views;
    framebufferInfo.width = mWidth;
    framebufferInfo.height = mHeight;
    framebufferInfo.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateFramebuffer(device, &framebufferInfo, nullptr, &framebuffer));
    mFramebuffer = vk::Framebuffer(device, framebuffer);
}

void OffscreenTarget::beginRenderPass(VkCommandBuffer cmd, const VkClearColorValue& clear) const {
    VkClearValue clears[2];
    clears[0].color = clear;
    clears[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = mRenderPass.get();
    begin.framebuffer = mFramebuffer.get();
    begin.renderArea = {{0, 0}, {mWidth, mHeight}};
    begin.clearValueCount = 2;
    begin.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    const VkViewport viewport{0.0f, 0.0f, static_cast<float>(mWidth), static_cast<float>(mHeight),
                              0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {mWidth, mHeight}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

VkImage OffscreenTarget::resolvedColor() const {
    return mSamples != VK_SAMPLE_COUNT_1_BIT ? mResolve.get() : mColor.get();
}

void OffscreenTarget::recordReadback(VkCommandBuffer cmd) const {
    VkBufferImageCopy region{};
    region.imageSubresource.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT;
    region.imageSubresource.layerCount = 1;
    region.imageExtent = {mWidth, mHeight, 1};
    vkCmdCopyImageToBuffer(cmd, resolvedColor(), kResolvedLayout, mReadback.get(), 1, &region);
    vk::pipelineBarrier(
        cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT,
        vk::bufferBarrier(mReadback.get(), VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT));
}

void OffscreenTarget::readback(Image& image) const {
    image.width = mWidth;
    image.height = mHeight;
    image.rgba.resize(size_t{mWidth} * mHeight * 4);
    std::memcpy(image.rgba.data(), mReadback.mapped(), image.rgba.size());
}

}  // namespace morph::render
