// MorphRenderer's read-back of a morph: what a path computed, copied back from the device, for
// export and for the tests that compare every path with the CPU reference.
#include <cassert>
#include <cstring>

#include "render/morph_renderer.h"
#include "vk/check.h"

namespace morph::render {

void MorphRenderer::copyMorphedToHost(VkCommandBuffer cmd, VkPipelineStageFlags writerStage,
                                      VkAccessFlags writerAccess, const vk::Buffer& source,
                                      const vk::Buffer& destination) {
    vk::pipelineBarrier(cmd, writerStage, VK_PIPELINE_STAGE_TRANSFER_BIT,
                        vk::bufferBarrier(source.get(), writerAccess, VK_ACCESS_TRANSFER_READ_BIT));
    const VkBufferCopy region{0, 0, source.sizeInBytes()};
    vkCmdCopyBuffer(cmd, source.get(), destination.get(), 1, &region);
    vk::pipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                        vk::bufferBarrier(destination.get(), VK_ACCESS_TRANSFER_WRITE_BIT,
                                          VK_ACCESS_HOST_READ_BIT));
}

std::optional<std::vector<Vertex>> MorphRenderer::readBackMorph(std::span<const float> weights,
                                                                std::string* error,
                                                                size_t instance) {
    std::optional<MorphedMesh> morphed = readBackMorphed(weights, error, instance);
    if (!morphed) {
        return std::nullopt;
    }
    return std::move(morphed->vertices);
}

std::optional<MorphedMesh> MorphRenderer::readBackMorphed(std::span<const float> weights,
                                                          std::string* error,
                                                          size_t instanceIndex) {
    assert(instanceIndex < mInstances.size());
    const InstanceGpu& instance = mInstances[instanceIndex];
    const MorphMesh& mesh = meshOf(instance);
    const uint32_t vertexCount = mesh.vertexCount();
    MorphedMesh result;
    result.vertices.resize(vertexCount);
    result.extras.resize(mMeshes[instance.mesh].targets->extraValueCount());
    if (!mOptions.morph) {
        *error =
            "this renderer draws the neutral mesh without a morph, so there is none to read back";
        return std::nullopt;
    }
    if (morphsInVertexShader() && !mContext.vertexPipelineStores()) {
        *error = "device " + mContext.gpu().name +
                 " lacks vertexPipelineStoresAndAtomics, which reading back the vertex-shader "
                 "morph needs";
        return std::nullopt;
    }

    vk::Buffer host =
        vk::createBuffer(mContext, instance.morphed.sizeInBytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         vk::MemoryKind::HostVisible);
    vk::Buffer hostExtras =
        vk::createBuffer(mContext, instance.extras.sizeInBytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         vk::MemoryKind::HostVisible);
    const MorphPushConstants push = pushConstants(instance, weights, glm::mat4(1.0f));
    if (blendsOnHost()) {
        // The CPU path's frame writes this buffer on the host and the vertex stage reads it; no
        // submitted work uses it now (every submission is waited for).
        blendOnHost(mInstances[instanceIndex], weights);
    }
    VkCommandBuffer cmd = mCommands.begin();
    if (blendsOnHost()) {
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_WRITE_BIT,
                          instance.cpuVertices, host);
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_WRITE_BIT,
                          instance.extras, hostExtras);
    } else if (morphsInCompute()) {
        recordComputeMorph(cmd, instance, weights, push);
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                          instance.morphed, host);
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                          instance.extras, hostExtras);
    } else {
        // Earlier readers of the output (a read-back copy) finish before the vertex shader
        // stores into it.
        const VkBufferMemoryBarrier outputs[] = {
            vk::bufferBarrier(instance.morphed.get(), VK_ACCESS_SHADER_WRITE_BIT,
                              VK_ACCESS_SHADER_WRITE_BIT),
            vk::bufferBarrier(instance.extras.get(), VK_ACCESS_SHADER_WRITE_BIT,
                              VK_ACCESS_SHADER_WRITE_BIT)};
        vk::pipelineBarrier(cmd,
                            VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT,
                            VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, outputs);
        beginRenderPass(cmd);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mPipelineLayout.get(), 0, 1,
                                &instance.set, 0, nullptr);
        pushAll(cmd, push);
        const size_t variant = bindMorphVertexBuffers(cmd, instance, weights);
        ShapePipelines& shape = mShapes[mMeshes[instance.mesh].shape];
        if (!shape.capture[variant]) {
            shape.capture[variant] =
                createMorphPipeline(mMeshes[instance.mesh].shape, variant, true);
        }
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shape.capture[variant].get());
        // Non-indexed points: gl_VertexIndex runs over 0..vertexCount-1 exactly once each, so
        // every vertex is captured, also those that no triangle references.
        vkCmdDraw(cmd, vertexCount, 1, 0, 0);
        vkCmdEndRenderPass(cmd);
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                          instance.morphed, host);
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                          instance.extras, hostExtras);
    }
    mCommands.submitAndWait();
    std::memcpy(result.vertices.data(), host.mapped(), size_t{vertexCount} * sizeof(Vertex));
    if (!result.extras.empty()) {  // memcpy's pointers must be valid even for zero bytes
        std::memcpy(result.extras.data(), hostExtras.mapped(),
                    result.extras.size() * sizeof(float));
    }
    return result;
}

}  // namespace morph::render
