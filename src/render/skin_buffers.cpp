#include "render/skin_buffers.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstring>

namespace morph::render {

bool checkSkinLimits(const vk::Context& context, const MorphMesh& mesh, uint64_t jointCount,
                     std::string* error) {
    const StoreLimits limits = storeLimits(context);
    const uint64_t sets = mesh.skin.influencesPerVertex / 4;
    const uint64_t texels = 2 * sets * mesh.vertexCount();
    if (texels > limits.maxTexels) {
        *error = std::to_string(mesh.vertexCount()) + " skinned vertices of " +
                 std::to_string(mesh.skin.influencesPerVertex) + " influences need " +
                 std::to_string(texels) + " texels, more than the " +
                 std::to_string(limits.maxTexels) + "-texel buffer limit of " + context.gpu().name;
        return false;
    }
    const uint64_t matrixBytes = jointCount * sizeof(glm::mat4);
    if (matrixBytes > limits.maxStorageBytes) {
        *error = std::to_string(jointCount) + " joints need " + std::to_string(matrixBytes) +
                 " bytes of joint matrices, more than the " +
                 std::to_string(limits.maxStorageBytes) + "-byte storage-buffer range of " +
                 context.gpu().name;
        return false;
    }
    return true;
}

SkinInfluenceBuffer SkinInfluenceBuffer::create(const vk::Context& context,
                                                vk::CommandRunner& commands,
                                                const MorphMesh& mesh) {
    const SkinInfluences& skin = mesh.skin;
    SkinInfluenceBuffer result;
    result.setCount = skin.influencesPerVertex / 4;
    std::vector<uint32_t> words;
    if (result.setCount == 0) {
        words.assign(8, 0u);
    } else {
        const uint32_t n = skin.influencesPerVertex;
        words.reserve(size_t{mesh.vertexCount()} * 2 * n);
        for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
            for (uint32_t s = 0; s < result.setCount; ++s) {
                const size_t first = size_t{v} * n + 4 * s;
                for (uint32_t i = 0; i < 4; ++i) {
                    words.push_back(skin.joints[first + i]);
                }
                for (uint32_t i = 0; i < 4; ++i) {
                    words.push_back(std::bit_cast<uint32_t>(skin.weights[first + i]));
                }
            }
        }
    }
    result.buffer =
        vk::createBufferWithData(context, commands, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                                 words.data(), words.size() * sizeof(uint32_t));
    result.view =
        vk::createBufferView(context.device(), result.buffer, VK_FORMAT_R32G32B32A32_UINT);
    return result;
}

JointMatrixBuffer JointMatrixBuffer::create(const vk::Context& context, uint32_t jointCount) {
    JointMatrixBuffer result;
    result.jointCount = jointCount;
    const uint32_t stored = std::max(jointCount, 1u);
    result.buffer =
        vk::createBuffer(context, VkDeviceSize{stored} * sizeof(glm::mat4),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryKind::HostVisible);
    // Identity until the first frame: a warm-up draw reads defined values.
    auto* matrices = static_cast<glm::mat4*>(result.buffer.mapped());
    std::fill(matrices, matrices + stored, glm::mat4(1.0f));
    return result;
}

void JointMatrixBuffer::write(std::span<const glm::mat4> matrices) const {
    assert(matrices.size() == jointCount);
    if (!matrices.empty()) {
        std::memcpy(buffer.mapped(), matrices.data(), matrices.size_bytes());
    }
}

void appendSkinLayoutBindings(VkShaderStageFlags stages,
                              std::vector<VkDescriptorSetLayoutBinding>& bindings) {
    bindings.push_back({MORPH_BINDING_SKIN_INFLUENCES, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1,
                        stages, nullptr});
    bindings.push_back(
        {MORPH_BINDING_JOINTS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr});
}

void writeSkinDescriptors(vk::DescriptorWriter& writer, VkDescriptorSet set,
                          const SkinInfluenceBuffer& influences, const JointMatrixBuffer& joints) {
    writer
        .texelView(set, MORPH_BINDING_SKIN_INFLUENCES, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                   influences.view.get())
        .buffer(set, MORPH_BINDING_JOINTS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, joints.buffer.get());
}

uint32_t skinFlags(const SkinInfluenceBuffer& influences, bool skinned) {
    return skinned && influences.setCount > 0 ? MORPH_FLAG_SKINNED : 0;
}

}  // namespace morph::render
