#include "app/view/presenter.h"

#include <cstring>

#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "vk/check.h"

namespace morph::app::view {

namespace {

void checkImguiResult(VkResult result) {
    if (result != VK_SUCCESS) {
        vk::reportFatal("Dear ImGui's Vulkan backend", result, __FILE__, __LINE__);
    }
}

// RGBA8 <-> the swapchain's byte order: B8G8R8A8 swaps red and blue, R8G8B8A8 copies.
void copyPixels(const uint8_t* from, uint8_t* to, size_t pixels, bool swapRedBlue) {
    if (!swapRedBlue) {
        std::memcpy(to, from, pixels * 4);
        return;
    }
    for (size_t i = 0; i < pixels; ++i) {
        to[4 * i + 0] = from[4 * i + 2];
        to[4 * i + 1] = from[4 * i + 1];
        to[4 * i + 2] = from[4 * i + 0];
        to[4 * i + 3] = from[4 * i + 3];
    }
}

}  // namespace

Presenter::Presenter(const vk::Context& context, bool vsync)
    : mContext(context), mVsync(vsync), mCommands(context) {}

std::unique_ptr<Presenter> Presenter::create(const vk::Context& context, VkExtent2D size,
                                             bool vsync, std::string* error) {
    std::unique_ptr<Presenter> presenter(new Presenter(context, vsync));
    const VkDevice device = context.device();
    std::optional<vk::Swapchain> swapchain =
        vk::Swapchain::create(context, {size.width, size.height, vsync}, VK_NULL_HANDLE, error);
    if (!swapchain) {
        return nullptr;
    }
    presenter->mSwapchain = std::move(*swapchain);

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = context.queueFamily();
    VkCommandPool pool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateCommandPool(device, &poolInfo, nullptr, &pool));
    presenter->mPool = vk::CommandPool(device, pool);
    VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    allocate.commandPool = pool;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    MORPH_VK_CHECK(vkAllocateCommandBuffers(device, &allocate, &presenter->mCommandBuffer));
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateFence(device, &fenceInfo, nullptr, &fence));
    presenter->mFence = vk::Fence(device, fence);
    presenter->mImageAcquired = vk::createSemaphore(device);

    // The panel needs one combined image sampler (the font atlas); a few spare sets are cheap.
    const VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8};
    VkDescriptorPoolCreateInfo descriptorInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    descriptorInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    descriptorInfo.maxSets = 8;
    descriptorInfo.poolSizeCount = 1;
    descriptorInfo.pPoolSizes = &poolSize;
    VkDescriptorPool descriptorPool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorPool(device, &descriptorInfo, nullptr, &descriptorPool));
    presenter->mImguiPool = vk::DescriptorPool(device, descriptorPool);

    presenter->createRenderPass();
    presenter->createFramebuffers();

    ImGui_ImplVulkan_InitInfo init{};
    init.Instance = context.instance();
    init.PhysicalDevice = context.physicalDevice();
    init.Device = device;
    init.QueueFamily = context.queueFamily();
    init.Queue = context.queue();
    init.DescriptorPool = descriptorPool;
    init.Subpass = 0;
    init.MinImageCount = std::max(2u, presenter->mSwapchain.minImageCount());
    init.ImageCount = std::max(init.MinImageCount, presenter->mSwapchain.imageCount());
    init.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    init.CheckVkResultFn = checkImguiResult;
    if (!ImGui_ImplVulkan_Init(&init, presenter->mRenderPass.get())) {
        *error = "cannot set up Dear ImGui's Vulkan backend";
        return nullptr;
    }
    presenter->mImguiReady = true;
    VkCommandBuffer cmd = presenter->mCommands.begin();
    ImGui_ImplVulkan_CreateFontsTexture(cmd);
    presenter->mCommands.submitAndWait();
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    return presenter;
}

Presenter::~Presenter() {
    (void)vkDeviceWaitIdle(mContext.device());
    if (mImguiReady) {
        ImGui_ImplVulkan_Shutdown();
    }
}

void Presenter::createRenderPass() {
    // The frame was copied in (TRANSFER_DST); the panel draws over it (LOAD) and the image
    // leaves ready to present.
    VkAttachmentDescription attachment{};
    attachment.format = mSwapchain.format();
    attachment.samples = VK_SAMPLE_COUNT_1_BIT;
    attachment.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachment.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachment.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachment.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    attachment.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    const VkAttachmentReference colorRef{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &colorRef;
    // In: the copy's writes before the panel's blending reads and writes. Out: the panel's
    // writes before a screenshot's copy reads the image (presentation needs no dependency: the
    // semaphore covers it).
    VkSubpassDependency dependencies[2]{};
    dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[0].dstSubpass = 0;
    dependencies[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dependencies[0].srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[0].dstAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dependencies[1].srcSubpass = 0;
    dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = 1;
    info.pAttachments = &attachment;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 2;
    info.pDependencies = dependencies;
    VkRenderPass renderPass = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateRenderPass(mContext.device(), &info, nullptr, &renderPass));
    mRenderPass = vk::RenderPass(mContext.device(), renderPass);
}

void Presenter::createFramebuffers() {
    mFramebuffers.clear();
    const VkExtent2D extent = mSwapchain.extent();
    for (uint32_t i = 0; i < mSwapchain.imageCount(); ++i) {
        const VkImageView view = mSwapchain.view(i);
        VkFramebufferCreateInfo info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        info.renderPass = mRenderPass.get();
        info.attachmentCount = 1;
        info.pAttachments = &view;
        info.width = extent.width;
        info.height = extent.height;
        info.layers = 1;
        VkFramebuffer framebuffer = VK_NULL_HANDLE;
        MORPH_VK_CHECK(vkCreateFramebuffer(mContext.device(), &info, nullptr, &framebuffer));
        mFramebuffers.emplace_back(mContext.device(), framebuffer);
    }
    const VkDeviceSize bytes = VkDeviceSize{extent.width} * extent.height * 4;
    mUpload = vk::createBuffer(mContext, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                               vk::MemoryKind::HostVisible);
    mReadback = vk::createBuffer(mContext, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 vk::MemoryKind::HostVisible);
}

void Presenter::recreate(VkExtent2D size) {
    // Nothing may still use the old images, their framebuffers or the buffers sized for them.
    MORPH_VK_CHECK(vkDeviceWaitIdle(mContext.device()));
    const VkFormat format = mSwapchain.format();
    std::string error;
    std::optional<vk::Swapchain> swapchain = vk::Swapchain::create(
        mContext, {size.width, size.height, mVsync}, mSwapchain.get(), &error);
    if (!swapchain) {
        throw vk::FatalError(error);
    }
    mFramebuffers.clear();
    mSwapchain = std::move(*swapchain);
    if (mSwapchain.format() != format) {
        // The panel's pipeline was built for the old format's render pass.
        throw vk::FatalError("the window's surface changed its colour format");
    }
    ImGui_ImplVulkan_SetMinImageCount(std::max(2u, mSwapchain.minImageCount()));
    createFramebuffers();
}

Presenter::Result Presenter::present(const Image& frame, ImDrawData* panel, Image* screenshot) {
    const VkDevice device = mContext.device();
    const VkExtent2D extent = mSwapchain.extent();
    uint32_t index = 0;
    const VkResult acquired = vkAcquireNextImageKHR(device, mSwapchain.get(), UINT64_MAX,
                                                    mImageAcquired.get(), VK_NULL_HANDLE, &index);
    if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
        return Result::OutOfDate;
    }
    if (acquired != VK_SUBOPTIMAL_KHR) {
        MORPH_VK_CHECK(acquired);
    }
    const bool swapRedBlue = mSwapchain.format() == VK_FORMAT_B8G8R8A8_UNORM;
    const size_t pixels = size_t{extent.width} * extent.height;
    copyPixels(frame.rgba.data(), static_cast<uint8_t*>(mUpload.mapped()), pixels, swapRedBlue);

    VkCommandBuffer cmd = mCommandBuffer;
    MORPH_VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    MORPH_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    const VkImage image = mSwapchain.image(index);
    // The acquire semaphore is waited for at the transfer stage; the barrier chains on it.
    vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                        vk::colorImageBarrier(image, VK_IMAGE_LAYOUT_UNDEFINED,
                                              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                                              VK_ACCESS_TRANSFER_WRITE_BIT));
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyBufferToImage(cmd, mUpload.get(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &region);

    VkRenderPassBeginInfo pass{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    pass.renderPass = mRenderPass.get();
    pass.framebuffer = mFramebuffers[index].get();
    pass.renderArea = {{0, 0}, extent};
    vkCmdBeginRenderPass(cmd, &pass, VK_SUBPASS_CONTENTS_INLINE);
    if (panel != nullptr) {
        ImGui_ImplVulkan_RenderDrawData(panel, cmd);
    }
    vkCmdEndRenderPass(cmd);

    if (screenshot != nullptr) {
        // The render pass's outgoing dependency made the writes available to this copy.
        vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                            vk::colorImageBarrier(image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                                                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, 0,
                                                  VK_ACCESS_TRANSFER_READ_BIT));
        vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, mReadback.get(), 1,
                               &region);
        vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT,
                            vk::colorImageBarrier(image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                                  VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, 0, 0));
        vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                            vk::bufferBarrier(mReadback.get(), VK_ACCESS_TRANSFER_WRITE_BIT,
                                              VK_ACCESS_HOST_READ_BIT));
    }
    MORPH_VK_CHECK(vkEndCommandBuffer(cmd));

    const VkSemaphore acquiredSemaphore = mImageAcquired.get();
    const VkSemaphore renderDone = mSwapchain.renderDone(index);
    const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &acquiredSemaphore;
    submit.pWaitDstStageMask = &waitStage;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &renderDone;
    const VkFence fence = mFence.get();
    MORPH_VK_CHECK(vkQueueSubmit(mContext.queue(), 1, &submit, fence));

    VkPresentInfoKHR presentInfo{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    presentInfo.waitSemaphoreCount = 1;
    presentInfo.pWaitSemaphores = &renderDone;
    presentInfo.swapchainCount = 1;
    const VkSwapchainKHR swapchain = mSwapchain.get();
    presentInfo.pSwapchains = &swapchain;
    presentInfo.pImageIndices = &index;
    const VkResult presented = vkQueuePresentKHR(mContext.queue(), &presentInfo);
    MORPH_VK_CHECK(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX));
    MORPH_VK_CHECK(vkResetFences(device, 1, &fence));

    if (screenshot != nullptr) {
        screenshot->width = extent.width;
        screenshot->height = extent.height;
        screenshot->rgba.resize(pixels * 4);
        copyPixels(static_cast<const uint8_t*>(mReadback.mapped()), screenshot->rgba.data(), pixels,
                   swapRedBlue);
    }
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR ||
        acquired == VK_SUBOPTIMAL_KHR) {
        // This frame was shown (or dropped by the window system); the next one needs a new
        // swapchain.
        return Result::Stale;
    }
    MORPH_VK_CHECK(presented);
    return Result::Presented;
}

}  // namespace morph::app::view
