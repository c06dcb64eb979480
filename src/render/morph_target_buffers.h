// The GPU side of a MorphMesh's targets: the difference vectors in a storage buffer and, for
// more than kMaxPushedWeights targets, a weight buffer. This type is the one place on the C++
// side that knows the delta layout and binding scheme (shaders/shared/morph_targets.glsl is the
// other), so a faster scheme can replace it without the renderer or the tests noticing.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "render/gpu_layout.h"
#include "vk/buffer.h"
#include "vk/commands.h"

namespace morph::render {

class MorphTargetBuffers {
public:
    // Uploads the deltas of `mesh` (device-local where the device has it). Fails with a clear
    // message if they exceed the device's storage-buffer range.
    static std::optional<MorphTargetBuffers> create(const vk::Context& context,
                                                    vk::CommandRunner& commands,
                                                    const MorphMesh& mesh, std::string* error);

    // The descriptor bindings this scheme reads, for the stages given.
    static void appendLayoutBindings(VkShaderStageFlags stages,
                                     std::vector<VkDescriptorSetLayoutBinding>& bindings);

    // Descriptor writes for `set`; the buffer infos live in this object, so it must outlive the
    // vkUpdateDescriptorSets call that consumes them.
    void appendDescriptorWrites(VkDescriptorSet set, std::vector<VkWriteDescriptorSet>& writes);

    // Puts the weights where the shaders look for them: push constants for small K, the weight
    // buffer for larger K. weights.size() must not exceed the target count (missing ones are
    // zero). Call only while no submitted work reads the weight buffer.
    void setWeights(std::span<const float> weights, MorphPushConstants& push);

    uint32_t targetCount() const { return mTargetCount; }
    uint32_t vertexCount() const { return mVertexCount; }

private:
    uint32_t mTargetCount = 0;
    uint32_t mVertexCount = 0;
    vk::Buffer mDeltas;
    vk::Buffer mWeights;  // host visible, one float per target
    VkDescriptorBufferInfo mDeltaInfo{};
    VkDescriptorBufferInfo mWeightInfo{};
};

}  // namespace morph::render
