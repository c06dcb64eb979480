// The device limits that bound the renderer's buffers, in one place: how many texels one texel
// view may hold, how big one allocation may be, a storage buffer's range and the device-local
// heap; how the dense delta store is split to stay within them; and the wording of a refusal
// for memory. Tests lower the limits to exercise the split and the refusals at small sizes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "vk/context.h"

namespace morph::render {

// The device limits the store and the renderer's buffers are sized against, in one place.
struct StoreLimits {
    uint64_t maxTexels = 0;        // maxTexelBufferElements, at most 2^31 - 1 (shaders use int)
    uint64_t maxBufferBytes = 0;   // maxMemoryAllocationSize: one buffer is one allocation
    uint64_t maxStorageBytes = 0;  // maxStorageBufferRange
    uint64_t heapBytes = 0;        // the largest device-local heap; 0 where the device has none
};
StoreLimits storeLimits(const vk::Context& context);
// Tests lower the limits to exercise the split and the refusals at small sizes: every nonzero
// field replaces the device's value (when smaller) until it is reset with StoreLimits{}.
void setStoreLimitsForTests(const StoreLimits& limits);

// How the dense slots are split into texel views: slot s lives in view s / slotsPerView. Every
// view but the last holds slotsPerView slots; each is one buffer of at most maxBufferBytes and
// at most maxTexels texels.
struct DenseSplit {
    uint32_t slotsPerView = 1;
    uint32_t positionViews = 1;
    uint32_t normalViews = 1;
};
// The split for `positionSlots` and `normalSlots` dense slots of `vertexCount` texels of
// `texelBytes`, or nullopt (and *error names the limit and the device) where it needs more than
// MORPH_MAX_DENSE_VIEWS views of a kind, or one slot exceeds a view.
std::optional<DenseSplit> splitDenseSlots(const vk::Context& context, uint64_t vertexCount,
                                          uint64_t positionSlots, uint64_t normalSlots,
                                          uint32_t texelBytes, std::string* error);

// What a renderer's buffers and images other than its delta stores take of the device-local
// heap, added up before any is allocated (MorphRenderer::init and checkDeviceLimits count the
// same buffers the same way).
struct DeviceMemoryBudget {
    uint64_t deviceBytes = 0;
    uint64_t hostBytes = 0;  // host-visible buffers
    // A distinct mesh: its neutral vertices and its indices.
    void addMesh(uint64_t vertexCount, uint64_t indexCount);
    // One drawn instance: its active list, its morphed output, the CPU paths' vertex buffer and
    // the morphed extra attributes.
    void addInstance(uint64_t vertexCount, uint64_t targetCount, uint64_t extraValues,
                     bool blendsOnHost);
    // The offscreen target: colour and depth at `samples`, the resolve image, the read-back
    // buffer and the camera's uniform block.
    void addFrame(uint64_t width, uint64_t height, uint64_t samples);
    // The device-local bytes, and the host-visible ones where that memory is device local too
    // (lavapipe, integrated GPUs, ReBAR).
    uint64_t heapBytes(const vk::Context& context) const;
};

// The one wording of a refusal for device memory: "K targets x N vertices need T bytes of device
// memory (D of deltas, O of vertices, indices, per-instance outputs and the frame), more than
// the H bytes of DEVICE".
std::string deviceMemoryMessage(const vk::Context& context, uint64_t targetCount,
                                uint64_t vertexCount, uint64_t deltaBytes, uint64_t otherBytes,
                                uint64_t heapBytes);

}  // namespace morph::render
