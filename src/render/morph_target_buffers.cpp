#include "render/morph_target_buffers.h"

#include <algorithm>
#include <atomic>
#include <cstring>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace morph::render {

namespace {
std::atomic<uint32_t> gUnmorphedVerticesForTests{0};
}  // namespace

void setUnmorphedVerticesForTests(uint32_t count) {
    gUnmorphedVerticesForTests.store(count);
}

void setModelTransform(const glm::mat4& model, MorphPushConstants& push) {
    // glm is column-major: model[c][r]. The shader wants rows.
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(model)));
    for (int r = 0; r < 3; ++r) {
        push.modelRows[r] = glm::vec4(model[0][r], model[1][r], model[2][r], model[3][r]);
        push.normalRows[r] =
            glm::vec4(normalMatrix[0][r], normalMatrix[1][r], normalMatrix[2][r], 0.0f);
    }
}

std::optional<MorphTargetBuffers> MorphTargetBuffers::create(const vk::Context& context,
                                                             vk::CommandRunner& commands,
                                                             const MorphMesh& mesh,
                                                             std::string* error) {
    MorphTargetBuffers result;
    result.mTargetCount = mesh.targetCount();
    result.mVertexCount = mesh.vertexCount();
    const VkDeviceSize deltaBytes =
        VkDeviceSize{result.mTargetCount} * result.mVertexCount * sizeof(VertexDelta);
    const uint32_t maxRange = context.properties().limits.maxStorageBufferRange;
    if (deltaBytes > maxRange) {
        *error = std::to_string(result.mTargetCount) + " targets x " +
                 std::to_string(result.mVertexCount) + " vertices need " +
                 std::to_string(deltaBytes) + " bytes of difference vectors, more than the " +
                 std::to_string(maxRange) + "-byte storage-buffer range of " + context.gpu().name;
        return std::nullopt;
    }

    // Concatenate target-major: target k's deltas start at k * vertexCount.
    std::vector<VertexDelta> packed;
    packed.reserve(static_cast<size_t>(result.mTargetCount) * result.mVertexCount);
    for (const MorphTarget& target : mesh.targets) {
        packed.insert(packed.end(), target.deltas.begin(), target.deltas.end());
        const uint32_t unmorphed = std::min(gUnmorphedVerticesForTests.load(), result.mVertexCount);
        std::fill(packed.end() - result.mVertexCount,
                  packed.end() - result.mVertexCount + unmorphed,
                  VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
    }
    result.mDeltas = vk::createBufferWithData(context, commands, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                              packed.data(), deltaBytes);
    return result;
}

void MorphTargetBuffers::appendLayoutBindings(VkShaderStageFlags stages,
                                              std::vector<VkDescriptorSetLayoutBinding>& bindings) {
    bindings.push_back(
        {MORPH_BINDING_DELTAS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr});
    bindings.push_back(
        {MORPH_BINDING_WEIGHTS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr});
}

vk::Buffer MorphTargetBuffers::createWeightBuffer(const vk::Context& context) const {
    // Room for every target in the active list: (index, weight bits) pairs.
    vk::Buffer buffer =
        vk::createBuffer(context, 2 * sizeof(uint32_t) * std::max<uint32_t>(mTargetCount, 1),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryKind::HostVisible);
    std::memset(buffer.mapped(), 0, buffer.sizeInBytes());
    return buffer;
}

void MorphTargetBuffers::writeDescriptors(VkDevice device, VkDescriptorSet set,
                                          const vk::Buffer& weights) const {
    const VkDescriptorBufferInfo deltaInfo{mDeltas.get(), 0, VK_WHOLE_SIZE};
    const VkDescriptorBufferInfo weightInfo{weights.get(), 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet writes[2]{};
    for (VkWriteDescriptorSet& write : writes) {
        write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        write.dstSet = set;
        write.descriptorCount = 1;
        write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    }
    writes[0].dstBinding = MORPH_BINDING_DELTAS;
    writes[0].pBufferInfo = &deltaInfo;
    writes[1].dstBinding = MORPH_BINDING_WEIGHTS;
    writes[1].pBufferInfo = &weightInfo;
    vkUpdateDescriptorSets(device, 2, writes, 0, nullptr);
}

void MorphTargetBuffers::setWeights(std::span<const float> weights, MorphPushConstants& push,
                                    const vk::Buffer& weightBuffer) const {
    const size_t count = std::min<size_t>(weights.size(), mTargetCount);
    push.targetCount = mTargetCount;
    push.vertexCount = mVertexCount;
    push.pushedWeights = glm::vec4(0.0f);
    if (mTargetCount <= kMaxPushedWeights) {
        push.weightsInBuffer = 0;
        for (size_t k = 0; k < count; ++k) {
            push.pushedWeights[static_cast<glm::length_t>(k)] = weights[k];
        }
        return;
    }
    // The active list: zero weights add nothing (the CPU reference skips them too), so only the
    // others are listed, in target order, and the shader's loop runs over those alone.
    push.weightsInBuffer = 1;
    uint32_t* entries = static_cast<uint32_t*>(weightBuffer.mapped());
    uint32_t active = 0;
    for (size_t k = 0; k < count; ++k) {
        if (weights[k] != 0.0f) {
            entries[2 * active] = static_cast<uint32_t>(k);
            std::memcpy(&entries[2 * active + 1], &weights[k], sizeof(float));
            ++active;
        }
    }
    push.targetCount = active;
}

}  // namespace morph::render
