// Buffers and their memory, one allocation each: a memory-type picker is all vkmorph needs.
#pragma once

#include <cstddef>

#include "vk/context.h"
#include "vk/handle.h"

namespace morph::vk {

enum class MemoryKind {
    DeviceLocal,  // fastest for the GPU; filled through a staging copy when not host visible
    HostVisible,  // mapped and coherent: per-frame uploads and read-backs
};

// Allocates memory for `requirements` from a type with all `required` flags, preferring one with
// the `preferred` flags too; when none fits or allocation fails, throws vk::FatalError through
// reportFatal (the CLI catches it once, after every Vulkan object has unwound: one line, exit 1).
// Returns the memory and the chosen type's flags.
DeviceMemory allocateMemory(const Context& context, const VkMemoryRequirements& requirements,
                            VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                            VkMemoryPropertyFlags* chosenFlags = nullptr);

// The size of the device's largest device-local memory heap (0 if it reports none): the bound
// the size checks that run before big allocations compare against.
VkDeviceSize largestDeviceLocalHeap(const Context& context);

class Buffer {
public:
    Buffer() = default;

    VkBuffer get() const { return mBuffer.get(); }
    VkDeviceSize sizeInBytes() const { return mSizeInBytes; }
    // Non-null for host-visible memory (mapped once, for the buffer's lifetime).
    void* mapped() const { return mMapped; }
    explicit operator bool() const { return static_cast<bool>(mBuffer); }

private:
    friend Buffer createBuffer(const Context&, VkDeviceSize, VkBufferUsageFlags, MemoryKind);

    DeviceMemory mMemory;  // declared first: destroyed after the buffer that is bound to it
    BufferHandle mBuffer;
    VkDeviceSize mSizeInBytes = 0;
    void* mMapped = nullptr;
};

// Throws vk::FatalError through MORPH_VK_CHECK if the allocation fails. Sizes of zero are rounded
// up to 4 bytes so an empty mesh part still has a valid buffer to bind.
Buffer createBuffer(const Context& context, VkDeviceSize sizeInBytes, VkBufferUsageFlags usage,
                    MemoryKind kind);

class CommandRunner;

// A device-local buffer holding `bytes`: written through the mapping where the device-local
// memory is host visible (lavapipe, integrated GPUs, ReBAR), else through a staging copy.
Buffer createBufferWithData(const Context& context, CommandRunner& commands,
                            VkBufferUsageFlags usage, const void* bytes, VkDeviceSize sizeInBytes);

// A view of `buffer` as `format` texels, for uniform or storage texel buffers (the range is
// VK_WHOLE_SIZE from offset 0). Throws vk::FatalError through MORPH_VK_CHECK on failure.
BufferView createBufferView(VkDevice device, const Buffer& buffer, VkFormat format);

}  // namespace morph::vk
