// The GPU side of skinning (core/skin.h, shaders/shared/skin.glsl), kept apart from the
// morph-target store: a skin changes nothing of how deltas are stored. Per mesh, the vertices'
// influences as one uniform texel buffer (RGBA32UI: per vertex and JOINTS_n set, the four joint
// indices, then the four weights' float bits); per drawn instance, its joint matrices in a
// host-visible storage buffer, rewritten each frame (a character has tens to hundreds of
// joints, far more than push constants hold).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "core/mesh.h"
#include "render/gpu_layout.h"
#include "render/store_limits.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/descriptor_writer.h"

namespace morph::render {

// Whether the device can hold the mesh's influences and `jointCount` joint matrices: the texel
// buffer against maxTexelBufferElements, the matrices against maxStorageBufferRange (as
// storeLimits gives them). On failure says why in one line naming the device.
bool checkSkinLimits(const vk::Context& context, const MorphMesh& mesh, uint64_t jointCount,
                     std::string* error);

// A mesh's influences on the device; one zero texel pair for a mesh without them, since every
// binding needs a valid view.
struct SkinInfluenceBuffer {
    vk::Buffer buffer;
    vk::BufferView view;
    uint32_t setCount = 0;  // JOINTS_n sets: influencesPerVertex / 4

    static SkinInfluenceBuffer create(const vk::Context& context, vk::CommandRunner& commands,
                                      const MorphMesh& mesh);
};

// One instance's joint matrices, at least one (identity until the first write).
struct JointMatrixBuffer {
    vk::Buffer buffer;
    uint32_t jointCount = 0;

    static JointMatrixBuffer create(const vk::Context& context, uint32_t jointCount);
    // Called between frames (every submission is waited for, so the device reads none of it).
    // matrices.size() must equal jointCount.
    void write(std::span<const glm::mat4> matrices) const;
};

// The bindings skin.glsl declares, for the stages that morph or draw.
void appendSkinLayoutBindings(VkShaderStageFlags stages,
                              std::vector<VkDescriptorSetLayoutBinding>& bindings);
void writeSkinDescriptors(vk::DescriptorWriter& writer, VkDescriptorSet set,
                          const SkinInfluenceBuffer& influences, const JointMatrixBuffer& joints);

// MORPH_FLAG_SKINNED for an instance a skin moves, 0 otherwise. The set count travels as the
// pipeline's MORPH_SPEC_SKIN_SETS (setCount), so a mesh without a skin runs no skinning code.
uint32_t skinFlags(const SkinInfluenceBuffer& influences, bool skinned);

}  // namespace morph::render
