// A move-only owner for one Vulkan object that is destroyed through its VkDevice: the RAII of
// vk::raii without vulkan.hpp. Declaration order is destruction order, so a struct that holds
// handles must declare the objects they depend on (pools, devices) first.
#pragma once

#include <utility>

#include <vulkan/vulkan.h>

namespace morph::vk {

template <typename T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)>
class DeviceHandle {
public:
    DeviceHandle() = default;
    DeviceHandle(VkDevice device, T handle) : mDevice(device), mHandle(handle) {}
    ~DeviceHandle() { reset(); }

    DeviceHandle(DeviceHandle&& other) noexcept
        : mDevice(other.mDevice), mHandle(std::exchange(other.mHandle, VK_NULL_HANDLE)) {}
    DeviceHandle& operator=(DeviceHandle&& other) noexcept {
        if (this != &other) {
            reset();
            mDevice = other.mDevice;
            mHandle = std::exchange(other.mHandle, VK_NULL_HANDLE);
        }
        return *this;
    }
    DeviceHandle(const DeviceHandle&) = delete;
    DeviceHandle& operator=(const DeviceHandle&) = delete;

    T get() const { return mHandle; }
    explicit operator bool() const { return mHandle != VK_NULL_HANDLE; }

    void reset() {
        if (mHandle != VK_NULL_HANDLE) {
            Destroy(mDevice, mHandle, nullptr);
            mHandle = VK_NULL_HANDLE;
        }
    }

private:
    VkDevice mDevice = VK_NULL_HANDLE;
    T mHandle = VK_NULL_HANDLE;
};

using ShaderModule = DeviceHandle<VkShaderModule, vkDestroyShaderModule>;
using PipelineLayout = DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout>;
using Pipeline = DeviceHandle<VkPipeline, vkDestroyPipeline>;
using DescriptorSetLayout = DeviceHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using DescriptorPool = DeviceHandle<VkDescriptorPool, vkDestroyDescriptorPool>;
using RenderPass = DeviceHandle<VkRenderPass, vkDestroyRenderPass>;
using Framebuffer = DeviceHandle<VkFramebuffer, vkDestroyFramebuffer>;
using CommandPool = DeviceHandle<VkCommandPool, vkDestroyCommandPool>;
using Fence = DeviceHandle<VkFence, vkDestroyFence>;
using QueryPool = DeviceHandle<VkQueryPool, vkDestroyQueryPool>;
using ImageView = DeviceHandle<VkImageView, vkDestroyImageView>;
using Sampler = DeviceHandle<VkSampler, vkDestroySampler>;
using DeviceMemory = DeviceHandle<VkDeviceMemory, vkFreeMemory>;
using BufferHandle = DeviceHandle<VkBuffer, vkDestroyBuffer>;
using BufferView = DeviceHandle<VkBufferView, vkDestroyBufferView>;
using ImageHandle = DeviceHandle<VkImage, vkDestroyImage>;
using Semaphore = DeviceHandle<VkSemaphore, vkDestroySemaphore>;
using SwapchainHandle = DeviceHandle<VkSwapchainKHR, vkDestroySwapchainKHR>;

}  // namespace morph::vk
