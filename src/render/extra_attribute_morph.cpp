#include "render/extra_attribute_morph.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "render/gpu_layout.h"
#include "shaders/morph_extra_comp.h"
#include "vk/check.h"
#include "vk/pipeline.h"

namespace morph::render {

namespace {

// Bindings of shaders/morph_extra.comp: its own set, so it shares nothing with the renderer's.
constexpr uint32_t kBindingNeutral = 0;
constexpr uint32_t kBindingDeltas = 1;
constexpr uint32_t kBindingActive = 2;
constexpr uint32_t kBindingOutput = 3;
constexpr uint32_t kBindingCount = 4;

// Must equal EXTRA_FLAG_* in shaders/morph_extra.comp.
constexpr uint32_t kExtraFlagClamp = 1;
constexpr uint32_t kExtraFlagTangent = 2;

constexpr uint32_t kNoSlot = std::numeric_limits<uint32_t>::max();

// Mirrors ExtraPush in shaders/morph_extra.comp.
struct ExtraPushConstants {
    uint32_t vertexCount;
    uint32_t components;
    uint32_t activeCount;
    uint32_t flags;
};
static_assert(sizeof(ExtraPushConstants) == 16, "must match ExtraPush");

}  // namespace

ExtraAttributeMorph::ExtraAttributeMorph(const vk::Context& context)
    : mContext(context), mCommands(context) {}

// morph() waits for every submission it makes, so nothing in flight can still use the handles.
ExtraAttributeMorph::~ExtraAttributeMorph() = default;

std::unique_ptr<ExtraAttributeMorph> ExtraAttributeMorph::create(const vk::Context& context,
                                                                 const ExtraAttribute& attribute,
                                                                 std::string* error) {
    std::unique_ptr<ExtraAttributeMorph> result(new ExtraAttributeMorph(context));
    if (!result->init(attribute, error)) {
        return nullptr;
    }
    return result;
}

bool ExtraAttributeMorph::init(const ExtraAttribute& attribute, std::string* error) {
    const std::string name = attribute.semantic.empty() ? "extra attribute" : attribute.semantic;
    // The shader holds one vertex's value in a float[4]; glTF's are 2 to 4 wide.
    if (attribute.components == 0 || attribute.components > 4) {
        *error = name + " has " + std::to_string(attribute.components) +
                 " components per vertex; expected 1 to 4";
        return false;
    }
    const size_t valueCount = attribute.neutral.size();
    if (valueCount % attribute.components != 0) {
        *error = name + " has " + std::to_string(valueCount) +
                 " neutral values, not a multiple of its " + std::to_string(attribute.components) +
                 " components";
        return false;
    }
    const size_t vertexCount = valueCount / attribute.components;
    if (vertexCount > std::numeric_limits<uint32_t>::max()) {
        *error = name + " has " + std::to_string(vertexCount) + " vertices, more than 2^32 - 1";
        return false;
    }
    mSemantic = attribute.semantic;
    mComponents = attribute.components;
    mVertexCount = static_cast<uint32_t>(vertexCount);
    if (attribute.semantic.starts_with("COLOR_")) {
        mFlags = kExtraFlagClamp;
    } else if (attribute.semantic == "TANGENT" && mComponents >= 3) {
        mFlags = kExtraFlagTangent;
    }

    // Compact target-major deltas: only the targets that move this attribute get a slot, so a
    // primitive whose targets mostly move positions pays nothing for them here.
    mSlotOfTarget.assign(attribute.targetDeltas.size(), kNoSlot);
    uint32_t slotCount = 0;
    for (size_t k = 0; k < attribute.targetDeltas.size(); ++k) {
        const size_t size = attribute.targetDeltas[k].size();
        if (size == 0) {
            continue;
        }
        if (size != valueCount) {
            *error = name + " target " + std::to_string(k) + " has " + std::to_string(size) +
                     " delta values; expected " + std::to_string(valueCount) +
                     " (one per neutral value) or none";
            return false;
        }
        mSlotOfTarget[k] = slotCount++;
    }

    // Every binding is a whole-buffer storage descriptor, so each buffer must fit the device's
    // storage-buffer range; and one invocation per vertex must fit one dispatch's group count.
    const VkPhysicalDeviceLimits& limits = mContext.properties().limits;
    const uint64_t valueBytes = uint64_t{valueCount} * sizeof(float);
    const uint64_t deltaBytes = uint64_t{slotCount} * valueBytes;
    const uint64_t maxRange = limits.maxStorageBufferRange;
    if (valueBytes > maxRange || deltaBytes > maxRange) {
        *error = name + ": " + std::to_string(slotCount) + " targets x " +
                 std::to_string(mVertexCount) + " vertices x " + std::to_string(mComponents) +
                 " components need " + std::to_string(std::max(valueBytes, deltaBytes)) +
                 " bytes in one buffer, more than the " + std::to_string(maxRange) +
                 "-byte storage-buffer range of " + mContext.gpu().name;
        return false;
    }
    const uint64_t groups = (uint64_t{mVertexCount} + kWorkgroupSize - 1) / kWorkgroupSize;
    if (groups > limits.maxComputeWorkGroupCount[0]) {
        *error = name + ": " + std::to_string(mVertexCount) + " vertices need " +
                 std::to_string(groups) + " workgroups in one dispatch, more than the " +
                 std::to_string(limits.maxComputeWorkGroupCount[0]) + " of " + mContext.gpu().name;
        return false;
    }

    mNeutral = vk::createBufferWithData(mContext, mCommands, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                        attribute.neutral.data(), valueBytes);
    std::vector<float> packed;
    packed.reserve(static_cast<size_t>(deltaBytes / sizeof(float)));
    for (size_t k = 0; k < attribute.targetDeltas.size(); ++k) {
        if (mSlotOfTarget[k] != kNoSlot) {
            packed.insert(packed.end(), attribute.targetDeltas[k].begin(),
                          attribute.targetDeltas[k].end());
        }
    }
    mDeltas = vk::createBufferWithData(mContext, mCommands, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                       packed.data(), deltaBytes);
    // Room for every slot in the active list, and at least one entry so the binding always
    // covers a whole uvec2 even when no target moves the attribute.
    mActive =
        vk::createBuffer(mContext, 2 * sizeof(uint32_t) * std::max<VkDeviceSize>(slotCount, 1),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryKind::HostVisible);
    std::memset(mActive.mapped(), 0, mActive.sizeInBytes());
    mOutput = vk::createBuffer(
        mContext, valueBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
        vk::MemoryKind::DeviceLocal);
    mHost = vk::createBuffer(mContext, valueBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryKind::HostVisible);
    createDescriptors();
    createPipeline();
    return true;
}

void ExtraAttributeMorph::createDescriptors() {
    const VkDevice device = mContext.device();
    VkDescriptorSetLayoutBinding bindings[kBindingCount]{};
    for (uint32_t b = 0; b < kBindingCount; ++b) {
        bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT,
                       nullptr};
    }
    VkDescriptorSetLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    layoutInfo.bindingCount = kBindingCount;
    layoutInfo.pBindings = bindings;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorSetLayout(device, &layoutInfo, nullptr, &setLayout));
    mSetLayout = vk::DescriptorSetLayout(device, setLayout);

    const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindingCount};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &size;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &pool));
    mDescriptorPool = vk::DescriptorPool(device, pool);

    VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    allocate.descriptorPool = pool;
    allocate.descriptorSetCount = 1;
    allocate.pSetLayouts = &setLayout;
    MORPH_VK_CHECK(vkAllocateDescriptorSets(device, &allocate, &mSet));

    const VkDescriptorBufferInfo infos[kBindingCount] = {{mNeutral.get(), 0, VK_WHOLE_SIZE},
                                                         {mDeltas.get(), 0, VK_WHOLE_SIZE},
                                                         {mActive.get(), 0, VK_WHOLE_SIZE},
                                                         {mOutput.get(), 0, VK_WHOLE_SIZE}};
    static_assert(
        kBindingNeutral == 0 && kBindingDeltas == 1 && kBindingActive == 2 && kBindingOutput == 3,
        "infos[] is indexed by binding");
    VkWriteDescriptorSet writes[kBindingCount]{};
    for (uint32_t b = 0; b < kBindingCount; ++b) {
        writes[b].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[b].dstSet = mSet;
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[b].pBufferInfo = &infos[b];
    }
    vkUpdateDescriptorSets(device, kBindingCount, writes, 0, nullptr);

    mPipelineLayout = vk::createPipelineLayout(device, setLayout, VK_SHADER_STAGE_COMPUTE_BIT,
                                               sizeof(ExtraPushConstants));
}

void ExtraAttributeMorph::createPipeline() {
    const VkDevice device = mContext.device();
    vk::ShaderModule shader = vk::createShaderModule(device, vk::spirvOf(morph_extra_comp_spv));
    mPipeline = vk::createComputePipeline(device, mPipelineLayout.get(), shader.get());
}

std::optional<std::vector<float>> ExtraAttributeMorph::morph(std::span<const float> weights,
                                                             std::string* error) {
    (void)error;  // nothing can fail after create(); kept for the read-back calling convention
    std::vector<float> values(size_t{mVertexCount} * mComponents);
    if (values.empty()) {
        return values;  // no vertices: nothing to dispatch
    }

    // The active list, in increasing target order like blendExtraAttribute's loop: zero weights
    // and targets without deltas add nothing there, so they are left out here. The previous
    // morph() waited for its submission, so no device work reads the buffer now.
    const size_t count = std::min(weights.size(), mSlotOfTarget.size());
    uint32_t* entries = static_cast<uint32_t*>(mActive.mapped());
    uint32_t active = 0;
    for (size_t k = 0; k < count; ++k) {
        if (weights[k] != 0.0f && mSlotOfTarget[k] != kNoSlot) {
            entries[2 * active] = mSlotOfTarget[k];
            std::memcpy(&entries[2 * active + 1], &weights[k], sizeof(float));
            ++active;
        }
    }
    const ExtraPushConstants push{mVertexCount, mComponents, active, mFlags};

    VkCommandBuffer cmd = mCommands.begin();
    // The previous call's copy read mOutput and wrote mHost; both finish before this call's
    // shader rewrites mOutput and its copy rewrites mHost (the fence wait orders the host, not
    // the device's own accesses across submissions).
    const VkBufferMemoryBarrier before[] = {
        vk::bufferBarrier(mOutput.get(), VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_SHADER_WRITE_BIT),
        vk::bufferBarrier(mHost.get(), VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_WRITE_BIT)};
    vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                        before);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipeline.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelineLayout.get(), 0, 1, &mSet,
                            0, nullptr);
    vkCmdPushConstants(cmd, mPipelineLayout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push),
                       &push);
    vkCmdDispatch(cmd, (mVertexCount + kWorkgroupSize - 1) / kWorkgroupSize, 1, 1);

    // Shader write -> transfer read, copy, transfer write -> host read.
    const VkBufferMemoryBarrier written[] = {
        vk::bufferBarrier(mOutput.get(), VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT)};
    vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                        written);
    const VkBufferCopy region{0, 0, values.size() * sizeof(float)};
    vkCmdCopyBuffer(cmd, mOutput.get(), mHost.get(), 1, &region);
    const VkBufferMemoryBarrier copied[] = {
        vk::bufferBarrier(mHost.get(), VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT)};
    vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, copied);
    mCommands.submitAndWait();

    std::memcpy(values.data(), mHost.mapped(), values.size() * sizeof(float));
    return values;
}

}  // namespace morph::render
