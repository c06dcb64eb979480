// Shader modules and pipelines. SPIR-V comes from arrays compiled in at build time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace morph::vk {

ShaderModule createShaderModule(VkDevice device, std::span<const uint32_t> spirv);

// A compiled-in SPIR-V array (from build/generated/shaders/*.h) as a span.
template <size_t N>
std::span<const uint32_t> spirvOf(const uint32_t (&code)[N]) {
    return {code, N};
}

PipelineLayout createPipelineLayout(VkDevice device,
                                    std::span<const VkDescriptorSetLayout> setLayouts,
                                    VkShaderStageFlags pushStages, uint32_t pushSizeInBytes);
inline PipelineLayout createPipelineLayout(VkDevice device, VkDescriptorSetLayout setLayout,
                                           VkShaderStageFlags pushStages,
                                           uint32_t pushSizeInBytes) {
    return createPipelineLayout(device, std::span<const VkDescriptorSetLayout>(&setLayout, 1),
                                pushStages, pushSizeInBytes);
}

// Specialization constants of 32 bits each (uint, VkBool32 or float bits), by constant id:
// the VkSpecializationInfo a pipeline stage takes. Copying is safe; info() points into *this.
class SpecializationConstants {
public:
    SpecializationConstants& set(uint32_t id, uint32_t value);
    // Null when no constant is set.
    const VkSpecializationInfo* info();

private:
    std::vector<VkSpecializationMapEntry> mEntries;
    std::vector<uint32_t> mValues;
    VkSpecializationInfo mInfo{};
};

// `specialization` may be null (the constants' defaults).
Pipeline createComputePipeline(VkDevice device, VkPipelineLayout layout, VkShaderModule shader,
                               const VkSpecializationInfo* specialization = nullptr);

// The fixed-function state vkmorph's draws vary; everything else is the same for all of them.
struct GraphicsPipelineDesc {
    VkShaderModule vertexShader = VK_NULL_HANDLE;
    const VkSpecializationInfo* vertexSpecialization = nullptr;  // null: the constants' defaults
    VkShaderModule fragmentShader = VK_NULL_HANDLE;  // may be null with rasterizerDiscard
    const VkSpecializationInfo* fragmentSpecialization = nullptr;
    std::vector<VkVertexInputBindingDescription> bindings;
    std::vector<VkVertexInputAttributeDescription> attributes;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    bool depthTest = true;
    bool rasterizerDiscard = false;
    // LINE draws triangle edges and needs the device's fillModeNonSolid (Context).
    VkPolygonMode polygonMode = VK_POLYGON_MODE_FILL;
    // VK_CULL_MODE_NONE draws both sides; with BACK, frontFace says which winding is the front.
    VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
    VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    // Alpha blending "over" (colour: src alpha, one minus src alpha; alpha: one, one minus src
    // alpha, so the stored alpha is a_s + (1 - a_s) a_d), with depth writes off.
    bool alphaBlend = false;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkRenderPass renderPass = VK_NULL_HANDLE;
};

// Viewport and scissor are dynamic, so one pipeline serves every --size.
Pipeline createGraphicsPipeline(VkDevice device, const GraphicsPipelineDesc& desc);

}  // namespace morph::vk
