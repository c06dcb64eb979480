// The GPU side of a MorphMesh's targets: the difference vectors in a storage buffer, plus the
// weights of one drawn instance (push constants for small K, a weight buffer for larger K).
// This type is the one place on the C++ side that knows the delta layout and binding scheme
// (shaders/shared/morph_targets.glsl is the other), so a faster scheme can replace it without
// the renderer or the tests noticing.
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

    // A host-visible buffer for one instance's weights (one float per target). Each drawn
    // instance has its own, so two instances of one mesh can differ in one frame.
    vk::Buffer createWeightBuffer(const vk::Context& context) const;

    // Points `set`'s delta and weight bindings at this mesh's deltas and `weights`.
    void writeDescriptors(VkDevice device, VkDescriptorSet set, const vk::Buffer& weights) const;

    // Puts the weights where the shaders look for them: push constants for small K; for larger K
    // the active list (the targets with a nonzero weight) in `weightBuffer` (from
    // createWeightBuffer), so a change of weights never touches a pipeline and zero-weight
    // targets cost nothing. weights.size() may be below the target count (missing ones are
    // zero). Call only while no submitted work reads `weightBuffer`.
    void setWeights(std::span<const float> weights, MorphPushConstants& push,
                    const vk::Buffer& weightBuffer) const;

    uint32_t targetCount() const { return mTargetCount; }
    uint32_t vertexCount() const { return mVertexCount; }

private:
    uint32_t mTargetCount = 0;
    uint32_t mVertexCount = 0;
    vk::Buffer mDeltas;
};

// A planted bug for the tests that prove the image checks see small geometry errors: while the
// count is not zero, every MorphTargetBuffers created uploads zero deltas for the first `count`
// vertices, so the GPU paths leave them unmorphed while the CPU path (which blends the MorphMesh
// itself) stays right. Zero, the default, uploads the deltas as they are.
void setUnmorphedVerticesForTests(uint32_t count);

}  // namespace morph::render
