// The GPU morph of one extra glTF attribute (TANGENT, TEXCOORD_n, COLOR_n) of one primitive.
// MorphRenderer draws with positions and normals only, so this compute pass
// (shaders/morph_extra.comp) is how the device morphs the other attributes, and what `export`
// and the tests read back. It matches morph::blendExtraAttribute, the CPU reference: the same
// terms summed in the same target order, COLOR clamped to [0, 1], TANGENT renormalized with w
// kept.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/asset.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/handle.h"

namespace morph::render {

class ExtraAttributeMorph {
public:
    // Uploads the attribute's neutral values and the deltas of the targets that move it
    // (device-local where the device has it). `context` must outlive the result. Fails with a
    // clear message for a malformed attribute (components outside 1..4, arrays of the wrong
    // size) or one the device cannot hold (storage-buffer range, dispatch size).
    static std::unique_ptr<ExtraAttributeMorph> create(const vk::Context& context,
                                                       const ExtraAttribute& attribute,
                                                       std::string* error);
    ~ExtraAttributeMorph();
    ExtraAttributeMorph(const ExtraAttributeMorph&) = delete;
    ExtraAttributeMorph& operator=(const ExtraAttributeMorph&) = delete;

    // Morphs on the device with `weights` (index k = target k; fewer than the target count means
    // zero for the rest, more are ignored, as in blendExtraAttribute) and reads the result back:
    // vertexCount() * components() floats. Waits for the device. The optional mirrors
    // MorphRenderer::readBackMorph; nothing fails here today.
    std::optional<std::vector<float>> morph(std::span<const float> weights, std::string* error);

    const std::string& semantic() const { return mSemantic; }
    uint32_t components() const { return mComponents; }
    uint32_t vertexCount() const { return mVertexCount; }
    uint32_t targetCount() const { return static_cast<uint32_t>(mSlotOfTarget.size()); }

private:
    explicit ExtraAttributeMorph(const vk::Context& context);
    bool init(const ExtraAttribute& attribute, std::string* error);
    void createDescriptors();
    void createPipeline();

    const vk::Context& mContext;
    std::string mSemantic;
    uint32_t mComponents = 0;
    uint32_t mVertexCount = 0;
    uint32_t mFlags = 0;
    // Per target: its slot in mDeltas, or kNoSlot when it does not move this attribute.
    std::vector<uint32_t> mSlotOfTarget;

    // Declaration order is destruction order in reverse: the pipeline and the pool (which frees
    // the set) go before the buffers the set points at, and everything before the command
    // runner, whose fence every submission was waited on.
    vk::CommandRunner mCommands;
    vk::Buffer mNeutral;  // storage, V * C floats
    vk::Buffer mDeltas;   // storage, slots * V * C floats, target-major
    vk::Buffer mActive;   // host visible: (slot, weight bits) pairs, rewritten by every morph()
    vk::Buffer mOutput;   // storage, the morphed values
    vk::Buffer mHost;     // host-visible copy of mOutput for the read-back

    vk::DescriptorSetLayout mSetLayout;
    vk::DescriptorPool mDescriptorPool;
    VkDescriptorSet mSet = VK_NULL_HANDLE;  // freed with the pool
    vk::PipelineLayout mPipelineLayout;
    vk::Pipeline mPipeline;
};

}  // namespace morph::render
