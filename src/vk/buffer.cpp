#include "vk/buffer.h"

#include <algorithm>
#include <cstring>

#include "vk/check.h"
#include "vk/commands.h"
#include "vk/fault_injection.h"

namespace morph::vk {

DeviceMemory allocateMemory(const Context& context, const VkMemoryRequirements& requirements,
                            VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                            VkMemoryPropertyFlags* chosenFlags) {
    const uint32_t type = context.findMemoryType(requirements.memoryTypeBits, required, preferred);
    if (type == UINT32_MAX) {
        reportFatal("findMemoryType", VK_ERROR_OUT_OF_DEVICE_MEMORY, __FILE__, __LINE__);
    }
    VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    allocate.allocationSize = requirements.size;
    allocate.memoryTypeIndex = type;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    // An injected failure stands in for the driver's: the same result, the same report.
    const VkResult allocated =
        fault::failNextAllocation()
            ? VK_ERROR_OUT_OF_DEVICE_MEMORY
            : vkAllocateMemory(context.device(), &allocate, nullptr, &memory);
    if (allocated != VK_SUCCESS) {
        reportFatal("vkAllocateMemory(context.device(), &allocate, nullptr, &memory)", allocated,
                    __FILE__, __LINE__);
    }
    if (chosenFlags) {
        *chosenFlags = context.memoryProperties().memoryTypes[type].propertyFlags;
    }
    return DeviceMemory(context.device(), memory);
}

Buffer createBuffer(const Context& context, VkDeviceSize sizeInBytes, VkBufferUsageFlags usage,
                    MemoryKind kind) {
    const VkDevice device = context.device();
    Buffer result;
    result.mSizeInBytes = std::max<VkDeviceSize>(sizeInBytes, 4);

    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = result.mSizeInBytes;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer buffer = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateBuffer(device, &info, nullptr, &buffer));
    result.mBuffer = BufferHandle(device, buffer);

    VkMemoryRequirements requirements;
    vkGetBufferMemoryRequirements(device, buffer, &requirements);
    const VkMemoryPropertyFlags required =
        kind == MemoryKind::HostVisible
            ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
            : 0;
    // Read-backs prefer cached memory; device-local buffers simply want device-local memory.
    const VkMemoryPropertyFlags preferred = kind == MemoryKind::HostVisible
                                                ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT
                                                : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    VkMemoryPropertyFlags flags = 0;
    result.mMemory = allocateMemory(context, requirements, required, preferred, &flags);
    const VkDeviceMemory memory = result.mMemory.get();
    MORPH_VK_CHECK(vkBindBufferMemory(device, buffer, memory, 0));

    if (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        MORPH_VK_CHECK(vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &result.mMapped));
        // Without HOST_COHERENT the mapping would need explicit flushes; only use it then if it
        // was asked for as HostVisible (which requires coherent), else fall back to staging.
        if (!(flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)) {
            vkUnmapMemory(device, memory);
            result.mMapped = nullptr;
        }
    }
    return result;
}

Buffer createBufferWithData(const Context& context, CommandRunner& commands,
                            VkBufferUsageFlags usage, const void* bytes, VkDeviceSize sizeInBytes) {
    Buffer buffer = createBuffer(context, sizeInBytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 MemoryKind::DeviceLocal);
    if (sizeInBytes == 0) {
        return buffer;
    }
    if (buffer.mapped()) {
        std::memcpy(buffer.mapped(), bytes, sizeInBytes);
        return buffer;
    }
    Buffer staging = createBuffer(context, sizeInBytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                  MemoryKind::HostVisible);
    std::memcpy(staging.mapped(), bytes, sizeInBytes);
    VkCommandBuffer cmd = commands.begin();
    const VkBufferCopy region{0, 0, sizeInBytes};
    vkCmdCopyBuffer(cmd, staging.get(), buffer.get(), 1, &region);
    // Make the copy visible to every later reader; uploads happen once, so a broad barrier
    // costs nothing measurable and keeps callers free of upload details.
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0,
                         1, &barrier, 0, nullptr, 0, nullptr);
    commands.submitAndWait();
    return buffer;
}

VkDeviceSize largestDeviceLocalHeap(const Context& context) {
    const VkPhysicalDeviceMemoryProperties& memory = context.memoryProperties();
    VkDeviceSize largest = 0;
    for (uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
        if (memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) {
            largest = std::max(largest, memory.memoryHeaps[h].size);
        }
    }
    return largest;
}

BufferView createBufferView(VkDevice device, const Buffer& buffer, VkFormat format) {
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer.get();
    info.format = format;
    info.offset = 0;
    info.range = VK_WHOLE_SIZE;
    VkBufferView view = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateBufferView(device, &info, nullptr, &view));
    return BufferView(device, view);
}

}  // namespace morph::vk
