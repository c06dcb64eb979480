// MorphRenderer's pipelines: the graphics pipeline variants each path draws with (the morphing
// vertex shader with its delta streams, mesh.vert over morphed vertices, the shading views), the
// compute morph, and the warm-up draws that compile them before the first frame.
#include <algorithm>
#include <cassert>

#include "render/morph_renderer.h"
#include "shaders/mesh_frag.h"
#include "shaders/mesh_vert.h"
#include "shaders/mesh_vert_shading.h"
#include "shaders/morph_comp.h"
#include "shaders/morph_vert.h"
#include "shaders/morph_vert_no_stores.h"
#include "shaders/morph_vert_shading.h"
#include "shaders/morph_vert_streams1.h"
#include "shaders/morph_vert_streams2.h"
#include "shaders/morph_vert_streams4.h"
#include "shaders/morph_vert_streams8.h"
#include "shaders/shading_frag.h"
#include "vk/check.h"
#include "vk/pipeline.h"

namespace morph::render {

void MorphRenderer::specializeShape(size_t shape, vk::SpecializationConstants& constants) const {
    mShapes[shape].shape.specialize(constants);
    constants.set(MORPH_SPEC_SKIN_SETS, mShapes[shape].skinSets);
}

vk::GraphicsPipelineDesc MorphRenderer::vertexInputDesc() const {
    vk::GraphicsPipelineDesc desc;
    desc.bindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    desc.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                       {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)}};
    desc.samples = mTarget.samples();
    desc.layout = mPipelineLayout.get();
    desc.renderPass = mTarget.renderPass();
    return desc;
}

void MorphRenderer::applyPipelineVariant(size_t variant, vk::GraphicsPipelineDesc& desc) {
    const size_t faces = variant % kBlendOffset;
    desc.alphaBlend = variant >= kBlendOffset;
    desc.cullMode = faces == kBothSides ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT;
    // The projection keeps the picture upright in Vulkan's Y-down framebuffer, so a triangle
    // counter-clockwise seen from its front (glTF's front) stays counter-clockwise on screen,
    // unless the instance's transform mirrors it (negative determinant, glTF §3.7.4).
    desc.frontFace =
        faces == kCullClockwiseFront ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE;
}

uint32_t MorphRenderer::neededPipelineVariants() const {
    uint32_t needed = 0;
    for (size_t m = 0; m < mMeshes.size(); ++m) {
        for (const MaterialDraw& draw : mMaterials.draws(m)) {
            const size_t blend = draw.blend ? size_t{kBlendOffset} : 0;
            if (draw.cullBack) {
                // Whether an instance mirrors is known per frame, so both windings are ready.
                needed |= 1u << (kCullCounterClockwiseFront + blend);
                needed |= 1u << (kCullClockwiseFront + blend);
            } else {
                needed |= 1u << (kBothSides + blend);
            }
        }
    }
    return needed;
}

void MorphRenderer::createPipelines() {
    if (morphsInVertexShader() && mOptions.shading == Shading::Lit) {
        // Delta streams need the capture-capable binaries (the streams variants are built from
        // them) and one attribute format for every mesh drawn.
        uint32_t maxTargets = 0;
        bool sameFormat = true;
        for (const MeshGpu& mesh : mMeshes) {
            maxTargets = std::max(maxTargets, mesh.targets->targetCount());
            sameFormat = sameFormat && mesh.targets->streamFormat() != VK_FORMAT_UNDEFINED &&
                         mesh.targets->streamFormat() == mMeshes[0].targets->streamFormat() &&
                         mesh.targets->streamStride() == mMeshes[0].targets->streamStride();
        }
        if (mContext.vertexPipelineStores() && sameFormat) {
            mStreamFormat = mMeshes[0].targets->streamFormat();
            mStreamStride = mMeshes[0].targets->streamStride();
            while (mMaxStreamVariant + 1 < kStreamVariantCount &&
                   kStreamVariants[mMaxStreamVariant + 1] <= maxTargets) {
                ++mMaxStreamVariant;
            }
        }
    }
    const uint32_t needed = neededPipelineVariants();
    for (size_t shape = 0; shape < mShapes.size(); ++shape) {
        createShapePipelines(shape, needed);
    }
}

void MorphRenderer::createShapePipelines(size_t shapeIndex, uint32_t needed) {
    const VkDevice device = mContext.device();
    ShapePipelines& shape = mShapes[shapeIndex];
    const bool shadingView = mOptions.shading != Shading::Lit;
    vk::SpecializationConstants constants;
    specializeShape(shapeIndex, constants);
    if (shadingView) {
        // A view, not a measurement: on the vertex path no delta streams, so one binary per
        // shape serves its meshes. A view takes only the materials' culling
        // (MaterialUse::SidesOnly), never their blending.
        const bool vertexPath = morphsInVertexShader();
        const std::span<const uint32_t> spirv =
            vertexPath ? vk::spirvOf(morph_vert_shading_spv) : vk::spirvOf(mesh_vert_shading_spv);
        for (size_t p = 0; p < kPipelineVariantCount; ++p) {
            if ((needed >> p) & 1u) {
                (vertexPath ? shape.morph[0][p] : shape.mesh[p]) =
                    createShadingPipeline(shapeIndex, spirv, !vertexPath, p);
            }
        }
    } else if (morphsInVertexShader()) {
        for (size_t variant = 0; variant <= mMaxStreamVariant; ++variant) {
            for (size_t p = 0; p < kPipelineVariantCount; ++p) {
                if ((needed >> p) & 1u) {
                    shape.morph[variant][p] = createMorphPipeline(shapeIndex, variant, false, p);
                }
            }
        }
    } else {
        vk::ShaderModule vertex = vk::createShaderModule(device, vk::spirvOf(mesh_vert_spv));
        vk::ShaderModule fragment = vk::createShaderModule(device, vk::spirvOf(mesh_frag_spv));
        for (size_t p = 0; p < kPipelineVariantCount; ++p) {
            if ((needed >> p) & 1u) {
                vk::GraphicsPipelineDesc desc = vertexInputDesc();
                desc.vertexShader = vertex.get();
                desc.vertexSpecialization = constants.info();
                setLitFragment(fragment.get(), desc);
                applyPipelineVariant(p, desc);
                shape.mesh[p] = vk::createGraphicsPipeline(device, desc);
            }
        }
    }
    if (morphsInCompute()) {
        // One pipeline per count of straight-line leading terms that this shape's meshes can
        // fill (MORPH_SPEC_LEADING_TERMS).
        while (shape.maxComputeVariant + 1 < kStreamVariantCount &&
               kStreamVariants[shape.maxComputeVariant + 1] <= shape.maxTargets) {
            ++shape.maxComputeVariant;
        }
        vk::ShaderModule compute = vk::createShaderModule(device, vk::spirvOf(morph_comp_spv));
        for (size_t variant = 0; variant <= shape.maxComputeVariant; ++variant) {
            constants.set(MORPH_SPEC_LEADING_TERMS, kStreamVariants[variant])
                .set(MORPH_SPEC_NEUTRAL_TEXEL_WORDS, neutralTexelWords(mContext));
            shape.compute[variant] = vk::createComputePipeline(device, mPipelineLayout.get(),
                                                               compute.get(), constants.info());
        }
    }
}

vk::Pipeline MorphRenderer::createMorphPipeline(size_t shape, size_t streamVariant, bool capture,
                                                size_t pipelineVariant) const {
    const VkDevice device = mContext.device();
    const uint32_t streams = kStreamVariants[streamVariant];
    // One binary draws and captures where the device allows vertex-stage stores, so the
    // read-back tests test the drawn code; the capture only switches the store on.
    const std::span<const uint32_t> spirv[] = {
        mContext.vertexPipelineStores() ? vk::spirvOf(morph_vert_spv)
                                        : vk::spirvOf(morph_vert_no_stores_spv),
        vk::spirvOf(morph_vert_streams1_spv), vk::spirvOf(morph_vert_streams2_spv),
        vk::spirvOf(morph_vert_streams4_spv), vk::spirvOf(morph_vert_streams8_spv)};
    static_assert(std::size(spirv) == kStreamVariantCount);
    vk::ShaderModule vertex = vk::createShaderModule(device, spirv[streamVariant]);
    vk::ShaderModule fragment = vk::createShaderModule(device, vk::spirvOf(mesh_frag_spv));

    vk::GraphicsPipelineDesc desc = vertexInputDesc();
    desc.vertexShader = vertex.get();
    setLitFragment(fragment.get(), desc);
    for (uint32_t j = 0; j < streams; ++j) {
        desc.bindings.push_back({1 + j, mStreamStride, VK_VERTEX_INPUT_RATE_VERTEX});
        desc.attributes.push_back({2 + j, 1 + j, mStreamFormat, 0});
    }
    applyPipelineVariant(pipelineVariant, desc);
    vk::SpecializationConstants constants;
    specializeShape(shape, constants);
    constants.set(MORPH_SPEC_CAPTURE, capture ? VK_TRUE : VK_FALSE);
    desc.vertexSpecialization = constants.info();
    if (capture) {
        desc.fragmentShader = VK_NULL_HANDLE;
        desc.fragmentSpecialization = nullptr;
        desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
        desc.rasterizerDiscard = true;
    }
    return vk::createGraphicsPipeline(device, desc);
}

void MorphRenderer::setLitFragment(VkShaderModule fragment, vk::GraphicsPipelineDesc& desc) const {
    desc.fragmentShader = fragment;
    desc.fragmentSpecialization = &mLitSpecialization;
}

vk::Pipeline MorphRenderer::createShadingPipeline(size_t shape,
                                                  std::span<const uint32_t> vertexSpirv,
                                                  bool neutralStream,
                                                  size_t pipelineVariant) const {
    const VkDevice device = mContext.device();
    vk::ShaderModule vertex = vk::createShaderModule(device, vertexSpirv);
    vk::ShaderModule fragment = vk::createShaderModule(device, vk::spirvOf(shading_frag_spv));
    vk::GraphicsPipelineDesc desc = vertexInputDesc();
    desc.vertexShader = vertex.get();
    vk::SpecializationConstants vertexConstants;
    specializeShape(shape, vertexConstants);
    desc.vertexSpecialization = vertexConstants.info();
    desc.fragmentShader = fragment.get();
    if (neutralStream) {
        desc.bindings.push_back({1, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX});
        desc.attributes.push_back({2, 1, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)});
    }
    // polygonMode LINE rather than edges from barycentrics in the fragment shader: the latter
    // needs every triangle's corners apart (no shared indexed vertices) or the
    // fragment-shader-barycentric extension, while LINE draws the same indexed mesh, on every
    // path, with the device's own line rasterization.
    if (mOptions.shading == Shading::Wireframe) {
        desc.polygonMode = VK_POLYGON_MODE_LINE;
    }
    applyPipelineVariant(pipelineVariant, desc);
    struct {
        uint32_t shading;
        float displacementScale;
    } constants{static_cast<uint32_t>(mOptions.shading), mOptions.displacementScale};
    static_assert(static_cast<uint32_t>(Shading::Normals) == MORPH_SHADING_NORMALS &&
                  static_cast<uint32_t>(Shading::Wireframe) == MORPH_SHADING_WIREFRAME &&
                  static_cast<uint32_t>(Shading::Uv) == MORPH_SHADING_UV &&
                  static_cast<uint32_t>(Shading::Weights) == MORPH_SHADING_WEIGHTS);
    const VkSpecializationMapEntry entries[] = {
        {MORPH_SPEC_SHADING, 0, sizeof(uint32_t)},
        {MORPH_SPEC_DISPLACEMENT_SCALE, sizeof(uint32_t), sizeof(float)}};
    const VkSpecializationInfo specialization{2, entries, sizeof(constants), &constants};
    desc.fragmentSpecialization = &specialization;
    return vk::createGraphicsPipeline(device, desc);
}

void MorphRenderer::warmPipelines() {
    // llvmpipe (lavapipe) compiles a fragment shader for the sampler state it is first drawn
    // with, at that draw: one triangle per pipeline and material run now keeps those compiles
    // out of the frames, whichever stream variant a later frame's weights pick. The next
    // frame clears what these draws leave.
    VkCommandBuffer cmd = mCommands.begin();
    // llvmpipe compiles a compute pipeline at its first dispatch: one empty dispatch of each
    // (vertexCount 0, so no invocation writes) keeps that out of the frames too.
    for (size_t m = 0; m < mMeshes.size() && morphsInCompute(); ++m) {
        size_t instanceIndex = 0;
        while (mInstances[instanceIndex].mesh != m) {
            ++instanceIndex;
        }
        const ShapePipelines& shape = mShapes[mMeshes[m].shape];
        MorphPushConstants push = pushConstants(mInstances[instanceIndex], {}, glm::mat4(1.0f));
        push.vertexCount = 0;
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelineLayout.get(), 0, 1,
                                &mInstances[instanceIndex].set, 0, nullptr);
        pushAll(cmd, push);
        for (size_t variant = 0; variant <= shape.maxComputeVariant; ++variant) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, shape.compute[variant].get());
            vkCmdDispatch(cmd, 1, 1, 1);
        }
    }
    if (morphsInCompute()) {
        // Synchronization validation counts the empty dispatches as writes of the outputs that
        // the warm-up draws read.
        VkMemoryBarrier written{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        written.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        written.dstAccessMask = VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_SHADER_READ_BIT;
        vkCmdPipelineBarrier(
            cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
            VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, 0, 1,
            &written, 0, nullptr, 0, nullptr);
    }
    beginRenderPass(cmd);
    VkPipeline bound = VK_NULL_HANDLE;
    for (size_t m = 0; m < mMeshes.size(); ++m) {
        const MeshGpu& mesh = mMeshes[m];
        size_t instanceIndex = 0;
        while (mInstances[instanceIndex].mesh != m) {
            ++instanceIndex;
        }
        const InstanceGpu& instance = mInstances[instanceIndex];
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mPipelineLayout.get(), 0, 1,
                                &instance.set, 0, nullptr);
        pushAll(cmd, pushConstants(instance, {}, glm::mat4(1.0f)));
        vkCmdBindIndexBuffer(cmd, mesh.indices.get(), 0, VK_INDEX_TYPE_UINT32);
        const size_t streamVariants = morphsInVertexShader() ? mMaxStreamVariant + 1 : 1;
        for (size_t streamVariant = 0; streamVariant < streamVariants; ++streamVariant) {
            VkBuffer buffers[1 + 8];
            VkDeviceSize offsets[1 + 8] = {};
            buffers[0] = morphsInCompute() ? instance.morphed.get()
                         : blendsOnHost()  ? instance.cpuVertices.get()
                                           : mesh.neutral.get();
            uint32_t streams = morphsInVertexShader() ? kStreamVariants[streamVariant] : 0;
            for (uint32_t j = 0; j < streams; ++j) {
                buffers[1 + j] = mesh.neutral.get();  // any buffer: one triangle of the first
            }
            if (!morphsInVertexShader() && mOptions.shading != Shading::Lit) {
                buffers[1] = mesh.neutral.get();  // the shading views' neutral stream
                streams = 1;
            }
            vkCmdBindVertexBuffers(cmd, 0, 1 + streams, buffers, offsets);
            for (const MaterialDraw& draw : mMaterials.draws(m)) {
                for (const bool mirrored : {false, true}) {
                    if (!mirrored || draw.cullBack) {
                        MaterialDraw first = draw;
                        first.indexCount = 3;
                        recordDraw(cmd, mesh.shape, streamVariant, mirrored, first, bound);
                    }
                }
            }
        }
    }
    vkCmdEndRenderPass(cmd);
    mCommands.submitAndWait();
}

}  // namespace morph::render
