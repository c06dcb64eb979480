#include "render/store_limits.h"

#include <algorithm>
#include <atomic>

#include "core/mesh.h"
#include "render/gpu_layout.h"
#include "shared/layout.h"
#include "vk/buffer.h"

namespace morph::render {

namespace {

std::atomic<uint64_t> gMaxTexelsForTests{0};
std::atomic<uint64_t> gMaxBufferBytesForTests{0};
std::atomic<uint64_t> gMaxStorageBytesForTests{0};
std::atomic<uint64_t> gHeapBytesForTests{0};

uint64_t lowered(uint64_t deviceValue, const std::atomic<uint64_t>& forTests) {
    const uint64_t value = forTests.load();
    return value != 0 && (deviceValue == 0 || value < deviceValue) ? value : deviceValue;
}

}  // namespace

void setStoreLimitsForTests(const StoreLimits& limits) {
    gMaxTexelsForTests.store(limits.maxTexels);
    gMaxBufferBytesForTests.store(limits.maxBufferBytes);
    gMaxStorageBytesForTests.store(limits.maxStorageBytes);
    gHeapBytesForTests.store(limits.heapBytes);
}

StoreLimits storeLimits(const vk::Context& context) {
    const VkPhysicalDeviceLimits& device = context.properties().limits;
    StoreLimits limits;
    limits.maxTexels =
        lowered(std::min<uint64_t>(device.maxTexelBufferElements, INT32_MAX), gMaxTexelsForTests);
    // A device that reports no maximum (0) is bounded by its heap alone.
    const uint64_t allocation =
        context.maxMemoryAllocationSize() != 0 ? context.maxMemoryAllocationSize() : UINT64_MAX;
    limits.maxBufferBytes = lowered(allocation, gMaxBufferBytesForTests);
    limits.maxStorageBytes = lowered(device.maxStorageBufferRange, gMaxStorageBytesForTests);
    limits.heapBytes = lowered(vk::largestDeviceLocalHeap(context), gHeapBytesForTests);
    return limits;
}

std::optional<DenseSplit> splitDenseSlots(const vk::Context& context, uint64_t vertexCount,
                                          uint64_t positionSlots, uint64_t normalSlots,
                                          uint32_t texelBytes, std::string* error) {
    const StoreLimits limits = storeLimits(context);
    const uint64_t slotBytes = vertexCount * texelBytes;
    // One slot is vertexCount texels; a view holds whole slots (the shaders address slot s of
    // view s / slotsPerView at (s % slotsPerView) * vertexCount + v).
    const uint64_t byTexels = vertexCount == 0 ? UINT32_MAX : limits.maxTexels / vertexCount;
    const uint64_t byBytes = slotBytes == 0 ? UINT32_MAX : limits.maxBufferBytes / slotBytes;
    const uint64_t perView = std::min<uint64_t>({byTexels, byBytes, MORPH_SLOT_SPARSE});
    if (perView == 0) {
        *error = std::to_string(vertexCount) + " vertices make one target's dense deltas " +
                 std::to_string(vertexCount) + " texels of " + std::to_string(slotBytes) +
                 " bytes, more than one texel view of " + context.gpu().name + " holds (" +
                 std::to_string(limits.maxTexels) + " texels, maxTexelBufferElements; " +
                 std::to_string(limits.maxBufferBytes) + " bytes, maxMemoryAllocationSize)";
        return std::nullopt;
    }
    DenseSplit split;
    split.slotsPerView = static_cast<uint32_t>(perView);
    const uint64_t positionViews = std::max<uint64_t>((positionSlots + perView - 1) / perView, 1);
    const uint64_t normalViews = std::max<uint64_t>((normalSlots + perView - 1) / perView, 1);
    const uint64_t views = std::max(positionViews, normalViews);
    if (views > MORPH_MAX_DENSE_VIEWS) {
        *error = std::to_string(std::max(positionSlots, normalSlots)) + " dense targets of " +
                 std::to_string(vertexCount) + " vertices need " + std::to_string(views) +
                 " texel views of at most " + std::to_string(perView) + " targets on " +
                 context.gpu().name + " (" + std::to_string(limits.maxTexels) +
                 " texels, maxTexelBufferElements; " + std::to_string(limits.maxBufferBytes) +
                 " bytes, maxMemoryAllocationSize); the shaders have " +
                 std::to_string(MORPH_MAX_DENSE_VIEWS);
        return std::nullopt;
    }
    split.positionViews = static_cast<uint32_t>(positionViews);
    split.normalViews = static_cast<uint32_t>(normalViews);
    return split;
}

void DeviceMemoryBudget::addMesh(uint64_t vertexCount, uint64_t indexCount) {
    deviceBytes += vertexCount * sizeof(Vertex) + indexCount * sizeof(uint32_t);
}

void DeviceMemoryBudget::addInstance(uint64_t vertexCount, uint64_t targetCount,
                                     uint64_t extraValues, bool blendsOnHost) {
    const uint64_t vertexBytes = vertexCount * sizeof(Vertex);
    // The active list: the uniform block and the overflow entries (at most 3 per target and an
    // end marker; MorphTargetBuffers::createWeightBuffer).
    hostBytes += 16 * (MORPH_MAX_ACTIVE_TARGETS + 3 * targetCount + 1);
    deviceBytes += vertexBytes;
    hostBytes += blendsOnHost ? vertexBytes : 0;
    (blendsOnHost ? hostBytes : deviceBytes) += std::max<uint64_t>(extraValues, 1) * sizeof(float);
}

void DeviceMemoryBudget::addFrame(uint64_t width, uint64_t height, uint64_t samples) {
    const uint64_t pixelBytes = width * height * 4;
    deviceBytes += pixelBytes * (2 * samples + (samples > 1 ? 1 : 0));
    hostBytes += pixelBytes + sizeof(CameraUniforms);  // the read-back and the camera
}

uint64_t DeviceMemoryBudget::heapBytes(const vk::Context& context) const {
    const uint32_t type = context.findMemoryType(
        ~0u, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
        VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    const VkPhysicalDeviceMemoryProperties& memory = context.memoryProperties();
    const bool hostIsDeviceLocal =
        type != UINT32_MAX && (memory.memoryHeaps[memory.memoryTypes[type].heapIndex].flags &
                               VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0;
    return deviceBytes + (hostIsDeviceLocal ? hostBytes : 0);
}

std::string deviceMemoryMessage(const vk::Context& context, uint64_t targetCount,
                                uint64_t vertexCount, uint64_t deltaBytes, uint64_t otherBytes,
                                uint64_t heapBytes) {
    return std::to_string(targetCount) + " targets x " + std::to_string(vertexCount) +
           " vertices need " + std::to_string(deltaBytes + otherBytes) +
           " bytes of device memory (" + std::to_string(deltaBytes) + " of deltas, " +
           std::to_string(otherBytes) +
           " of vertices, indices, per-instance outputs and the frame), more than the " +
           std::to_string(heapBytes) + " bytes of " + context.gpu().name;
}

}  // namespace morph::render
