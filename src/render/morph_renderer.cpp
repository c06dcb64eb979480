#include "render/morph_renderer.h"

#include <cassert>
#include <chrono>
#include <cstring>

#include <glm/geometric.hpp>

#include "core/morph.h"
#include "shaders/mesh_frag.h"
#include "shaders/mesh_vert.h"
#include "shaders/morph_comp.h"
#include "shaders/morph_vert.h"
#include "shaders/morph_vert_no_stores.h"
#include "shaders/morph_vert_streams1.h"
#include "shaders/morph_vert_streams2.h"
#include "shaders/morph_vert_streams4.h"
#include "shaders/morph_vert_streams8.h"
#include "vk/check.h"
#include "vk/pipeline.h"

namespace morph::render {

namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;
constexpr VkShaderStageFlags kPushStages =
    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
// Four samples: every device that offers MSAA offers 4x, and lavapipe offers nothing else.
constexpr VkSampleCountFlagBits kPreferredSamples = VK_SAMPLE_COUNT_4_BIT;
// The timestamps of a frame, in the order they are written.
enum FrameTimestamp : uint32_t { kFrameStart, kMorphDone, kDrawDone, kFrameTimestampCount };

}  // namespace

const char* toString(MorphPath path) {
    switch (path) {
        case MorphPath::Vertex:
            return "vertex";
        case MorphPath::Compute:
            return "compute";
        case MorphPath::Cpu:
            return "cpu";
        case MorphPath::Seed:
            return "seed";
        case MorphPath::Unmorphed:
            return "unmorphed";
    }
    return "?";
}

std::optional<MorphPath> parseMorphPath(std::string_view name) {
    for (MorphPath path : {MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu}) {
        if (name == toString(path)) {
            return path;
        }
    }
    return std::nullopt;
}

MorphRenderer::MorphRenderer(const vk::Context& context, const RendererOptions& options)
    : mContext(context), mOptions(options), mCommands(context) {}

MorphRenderer::~MorphRenderer() {
    // Nothing to report from a destructor; a failed wait (lost device) still lets the members
    // be destroyed, which is all that is left to do.
    (void)vkDeviceWaitIdle(mContext.device());
}

std::unique_ptr<MorphRenderer> MorphRenderer::create(const vk::Context& context,
                                                     std::span<const MorphMesh* const> instances,
                                                     const RendererOptions& options,
                                                     std::string* error) {
    std::unique_ptr<MorphRenderer> renderer(new MorphRenderer(context, options));
    if (!renderer->init(instances, error)) {
        return nullptr;
    }
    return renderer;
}

std::unique_ptr<MorphRenderer> MorphRenderer::create(const vk::Context& context,
                                                     const MorphMesh& mesh,
                                                     const RendererOptions& options,
                                                     std::string* error) {
    const MorphMesh* const instances[] = {&mesh};
    return create(context, instances, options, error);
}

bool MorphRenderer::checkDeviceLimits(const vk::Context& context, uint64_t vertexCount,
                                      uint64_t targetCount, std::string* error) {
    const VkPhysicalDeviceLimits& limits = context.properties().limits;
    const uint64_t vertexBytes = vertexCount * sizeof(Vertex);
    if (vertexBytes > limits.maxStorageBufferRange) {
        *error = std::to_string(vertexCount) + " vertices need " + std::to_string(vertexBytes) +
                 " bytes of vertex storage, more than the " +
                 std::to_string(limits.maxStorageBufferRange) + "-byte storage-buffer range of " +
                 context.gpu().name;
        return false;
    }
    // Dense position-only f32 targets, one 12-byte texel per vertex and target (what bench
    // generates); MorphTargetBuffers::create checks the real mesh's layout exactly.
    const uint64_t texels = vertexCount * targetCount;
    if (texels > limits.maxTexelBufferElements) {
        *error = std::to_string(texels) + " texels of dense position deltas (" +
                 std::to_string(vertexCount) + " vertices, " + std::to_string(targetCount) +
                 " targets) exceed the " + std::to_string(limits.maxTexelBufferElements) +
                 "-texel buffer limit of " + context.gpu().name;
        return false;
    }
    // The deltas, the neutral, the morphed output and the CPU paths' vertex buffer, against the
    // largest device-local heap: an allocation beyond it would fail mid-upload instead.
    const uint64_t neededBytes = texels * 12 + 3 * vertexBytes;
    const uint64_t heapBytes = vk::largestDeviceLocalHeap(context);
    if (heapBytes > 0 && neededBytes > heapBytes) {
        *error = std::to_string(targetCount) + " targets x " + std::to_string(vertexCount) +
                 " vertices need " + std::to_string(neededBytes) +
                 " bytes of device memory, more than the " + std::to_string(heapBytes) +
                 " bytes of " + context.gpu().name;
        return false;
    }
    return true;
}

bool MorphRenderer::init(std::span<const MorphMesh* const> instances, std::string* error) {
    const uint32_t maxSide =
        std::min(kMaxImageSide, mContext.properties().limits.maxImageDimension2D);
    if (mOptions.width == 0 || mOptions.height == 0 || mOptions.width > maxSide ||
        mOptions.height > maxSide) {
        *error = "image size " + std::to_string(mOptions.width) + "x" +
                 std::to_string(mOptions.height) + " is out of range (1.." +
                 std::to_string(maxSide) + " per side)";
        return false;
    }
    if (instances.empty()) {
        *error = "nothing to draw: the scene has no meshes";
        return false;
    }
    for (const MorphMesh* mesh : instances) {
        if (mesh->vertexCount() == 0 || mesh->triangleIndices.empty()) {
            *error = "a mesh has no triangles to draw";
            return false;
        }
        // The compute path reads the neutral vertices and writes its output as storage
        // buffers, and so does the vertex path's capture for read-back.
        const uint64_t vertexBytes = uint64_t{mesh->vertexCount()} * sizeof(Vertex);
        const uint64_t maxRange = mContext.properties().limits.maxStorageBufferRange;
        if (vertexBytes > maxRange) {
            *error = std::to_string(mesh->vertexCount()) + " vertices need " +
                     std::to_string(vertexBytes) + " bytes of vertex storage, more than the " +
                     std::to_string(maxRange) + "-byte storage-buffer range of " +
                     mContext.gpu().name;
            return false;
        }
    }
    mSamples = mOptions.multisample && (mContext.maxColorDepthSamples() >= kPreferredSamples)
                   ? kPreferredSamples
                   : VK_SAMPLE_COUNT_1_BIT;
    VkFormatProperties depthProperties;
    vkGetPhysicalDeviceFormatProperties(mContext.physicalDevice(), VK_FORMAT_D32_SFLOAT,
                                        &depthProperties);
    // D16 is the one depth format the spec requires; D32 is preferred where it is offered.
    mDepthFormat =
        (depthProperties.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT)
            ? VK_FORMAT_D32_SFLOAT
            : VK_FORMAT_D16_UNORM;

    for (const MorphMesh* mesh : instances) {
        size_t meshIndex = 0;
        while (meshIndex < mMeshes.size() && mMeshes[meshIndex].mesh != mesh) {
            ++meshIndex;
        }
        if (meshIndex == mMeshes.size()) {
            MeshGpu gpu;
            gpu.mesh = mesh;
            // Only the GPU paths read deltas on the device; the others need the weights' side.
            const bool gpuMorph =
                mOptions.path == MorphPath::Vertex || mOptions.path == MorphPath::Compute;
            gpu.targets = MorphTargetBuffers::create(mContext, mCommands, *mesh,
                                                     mOptions.targetStorage, error, gpuMorph);
            if (!gpu.targets) {
                return false;
            }
            if (mOptions.path == MorphPath::Cpu) {
                gpu.cpuMorph = std::make_unique<CpuMorph>(*mesh);
            }
            gpu.neutral = vk::createBufferWithData(
                mContext, mCommands,
                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                mesh->neutral.data(), uint64_t{mesh->vertexCount()} * sizeof(Vertex));
            gpu.indices = vk::createBufferWithData(
                mContext, mCommands, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, mesh->triangleIndices.data(),
                mesh->triangleIndices.size() * sizeof(uint32_t));
            mMeshes.push_back(std::move(gpu));
        }
        const VkDeviceSize vertexBytes = VkDeviceSize{mesh->vertexCount()} * sizeof(Vertex);
        InstanceGpu instance;
        instance.mesh = meshIndex;
        instance.weights = mMeshes[meshIndex].targets->createWeightBuffer(mContext);
        instance.morphed = vk::createBuffer(mContext, vertexBytes,
                                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                                                VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                            vk::MemoryKind::DeviceLocal);
        if (blendsOnHost()) {
            // TRANSFER_SRC: readBackMorph copies it back on the device.
            instance.cpuVertices = vk::createBuffer(
                mContext, vertexBytes,
                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                vk::MemoryKind::HostVisible);
        }
        mInstances.push_back(std::move(instance));
    }
    mCamera = vk::createBuffer(mContext, sizeof(CameraUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                               vk::MemoryKind::HostVisible);
    mReadback = vk::createBuffer(mContext, VkDeviceSize{mOptions.width} * mOptions.height * 4,
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryKind::HostVisible);
    createTargets();
    createDescriptors();
    createPipelines();
    mTimestamps = vk::TimestampQueries(mContext, kFrameTimestampCount);
    // Frame the first instance's every pose; callers with several instances set their own.
    const MorphMesh& first = *instances.front();
    const glm::vec3 center = morphBounds(first).center();
    setCamera(
        frameSphere(center, morphRadius(first, center),
                    static_cast<float>(mOptions.width) / static_cast<float>(mOptions.height)));
    return true;
}

void MorphRenderer::createTargets() {
    const VkDevice device = mContext.device();
    const bool msaa = mSamples != VK_SAMPLE_COUNT_1_BIT;
    mColor = vk::createImage2D(
        mContext, mOptions.width, mOptions.height, kColorFormat,
        msaa ? VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT
             : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
        mSamples);
    mDepth = vk::createImage2D(
        mContext, mOptions.width, mOptions.height, mDepthFormat,
        VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
        mSamples);
    if (msaa) {
        mResolve =
            vk::createImage2D(mContext, mOptions.width, mOptions.height, kColorFormat,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              VK_SAMPLE_COUNT_1_BIT);
    }

    VkAttachmentDescription attachments[3]{};
    attachments[0].format = kColorFormat;
    attachments[0].samples = mSamples;
    attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    attachments[0].storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    attachments[0].finalLayout =
        msaa ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    attachments[1].format = mDepthFormat;
    attachments[1].samples = mSamples;
    attachments[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    attachments[2] = attachments[0];
    attachments[2].samples = VK_SAMPLE_COUNT_1_BIT;
    attachments[2].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[2].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachments[2].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;

    const VkAttachmentReference colorRef{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    const VkAttachmentReference depthRef{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    const VkAttachmentReference resolveRef{2, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &colorRef;
    subpass.pResolveAttachments = msaa ? &resolveRef : nullptr;
    subpass.pDepthStencilAttachment = &depthRef;

    // In: the previous frame's attachment writes and its copy out of the image must finish
    // before this frame clears and writes them again (write-after-write, write-after-read).
    // Out: the resolved colour must be written before the copy to the read-back buffer.
    VkSubpassDependency dependencies[2]{};
    dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[0].dstSubpass = 0;
    dependencies[0].srcStageMask =
        VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
        VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
    dependencies[0].srcAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                   VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    dependencies[0].dstAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
        VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    dependencies[1].srcSubpass = 0;
    dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;

    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = msaa ? 3 : 2;
    info.pAttachments = attachments;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 2;
    info.pDependencies = dependencies;
    VkRenderPass renderPass = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateRenderPass(device, &info, nullptr, &renderPass));
    mRenderPass = vk::RenderPass(device, renderPass);

    const VkImageView views[3] = {mColor.view(), mDepth.view(), msaa ? mResolve.view() : nullptr};
    VkFramebufferCreateInfo framebufferInfo{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    framebufferInfo.renderPass = renderPass;
    framebufferInfo.attachmentCount = info.attachmentCount;
    framebufferInfo.pAttachments = views;
    framebufferInfo.width = mOptions.width;
    framebufferInfo.height = mOptions.height;
    framebufferInfo.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateFramebuffer(device, &framebufferInfo, nullptr, &framebuffer));
    mFramebuffer = vk::Framebuffer(device, framebuffer);
}

void MorphRenderer::createDescriptors() {
    const VkDevice device = mContext.device();
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    bindings.push_back({MORPH_BINDING_CAMERA, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
                        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr});
    MorphTargetBuffers::appendLayoutBindings(
        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_COMPUTE_BIT, bindings);
    bindings.push_back({MORPH_BINDING_NEUTRAL, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                        VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    bindings.push_back({MORPH_BINDING_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    VkDescriptorSetLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    layoutInfo.bindingCount = static_cast<uint32_t>(bindings.size());
    layoutInfo.pBindings = bindings.data();
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorSetLayout(device, &layoutInfo, nullptr, &setLayout));
    mSetLayout = vk::DescriptorSetLayout(device, setLayout);

    const uint32_t setCount = static_cast<uint32_t>(mInstances.size());
    VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 0},
                                    {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 0},
                                    {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 0}};
    for (const VkDescriptorSetLayoutBinding& b : bindings) {
        for (VkDescriptorPoolSize& size : sizes) {
            size.descriptorCount += size.type == b.descriptorType ? setCount : 0;
        }
    }
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = setCount;
    poolInfo.poolSizeCount = 3;
    poolInfo.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    MORPH_VK_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &pool));
    mDescriptorPool = vk::DescriptorPool(device, pool);

    // One set per instance: the camera is shared, the rest is the instance's (and its mesh's).
    for (InstanceGpu& instance : mInstances) {
        const MeshGpu& mesh = mMeshes[instance.mesh];
        VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        allocate.descriptorPool = pool;
        allocate.descriptorSetCount = 1;
        allocate.pSetLayouts = &setLayout;
        MORPH_VK_CHECK(vkAllocateDescriptorSets(device, &allocate, &instance.set));

        const VkDescriptorBufferInfo cameraInfo{mCamera.get(), 0, VK_WHOLE_SIZE};
        const VkDescriptorBufferInfo neutralInfo{mesh.neutral.get(), 0, VK_WHOLE_SIZE};
        const VkDescriptorBufferInfo outputInfo{instance.morphed.get(), 0, VK_WHOLE_SIZE};
        VkWriteDescriptorSet writes[3]{};
        for (VkWriteDescriptorSet& write : writes) {
            write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            write.dstSet = instance.set;
            write.descriptorCount = 1;
            write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        }
        writes[0].dstBinding = MORPH_BINDING_CAMERA;
        writes[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        writes[0].pBufferInfo = &cameraInfo;
        writes[1].dstBinding = MORPH_BINDING_NEUTRAL;
        writes[1].pBufferInfo = &neutralInfo;
        writes[2].dstBinding = MORPH_BINDING_OUTPUT;
        writes[2].pBufferInfo = &outputInfo;
        vkUpdateDescriptorSets(device, 3, writes, 0, nullptr);
        mesh.targets->writeDescriptors(device, instance.set, instance.weights);
    }

    mPipelineLayout =
        vk::createPipelineLayout(device, setLayout, kPushStages, sizeof(MorphPushConstants));
}

vk::GraphicsPipelineDesc MorphRenderer::vertexInputDesc() const {
    vk::GraphicsPipelineDesc desc;
    desc.bindings = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    desc.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                       {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)}};
    desc.samples = mSamples;
    desc.layout = mPipelineLayout.get();
    desc.renderPass = mRenderPass.get();
    return desc;
}

void MorphRenderer::createPipelines() {
    const VkDevice device = mContext.device();
    if (mOptions.path == MorphPath::Vertex) {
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
        for (size_t variant = 0; variant <= mMaxStreamVariant; ++variant) {
            mMorphPipelines[variant] = createMorphPipeline(variant, false);
        }
    } else {
        vk::ShaderModule vertex = vk::createShaderModule(device, vk::spirvOf(mesh_vert_spv));
        vk::ShaderModule fragment = vk::createShaderModule(device, vk::spirvOf(mesh_frag_spv));
        vk::GraphicsPipelineDesc desc = vertexInputDesc();
        desc.vertexShader = vertex.get();
        desc.fragmentShader = fragment.get();
        mMeshPipeline = vk::createGraphicsPipeline(device, desc);
    }
    if (mOptions.path == MorphPath::Compute) {
        vk::ShaderModule compute = vk::createShaderModule(device, vk::spirvOf(morph_comp_spv));
        mComputePipeline = vk::createComputePipeline(device, mPipelineLayout.get(), compute.get());
    }
}

vk::Pipeline MorphRenderer::createMorphPipeline(size_t streamVariant, bool capture) const {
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
    desc.fragmentShader = fragment.get();
    for (uint32_t j = 0; j < streams; ++j) {
        desc.bindings.push_back({1 + j, mStreamStride, VK_VERTEX_INPUT_RATE_VERTEX});
        desc.attributes.push_back({2 + j, 1 + j, mStreamFormat, 0});
    }
    const VkBool32 captureOn = VK_TRUE;
    const VkSpecializationMapEntry entry{MORPH_SPEC_CAPTURE, 0, sizeof(captureOn)};
    const VkSpecializationInfo specialization{1, &entry, sizeof(captureOn), &captureOn};
    if (capture) {
        desc.vertexSpecialization = &specialization;
        desc.fragmentShader = VK_NULL_HANDLE;
        desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
        desc.rasterizerDiscard = true;
    }
    return vk::createGraphicsPipeline(device, desc);
}

size_t MorphRenderer::bindMorphVertexBuffers(VkCommandBuffer cmd, const InstanceGpu& instance,
                                             std::span<const float> weights) const {
    const MeshGpu& mesh = mMeshes[instance.mesh];
    VkBuffer buffers[1 + 8];
    VkDeviceSize offsets[1 + 8];
    static_assert(kStreamVariants[kStreamVariantCount - 1] == 8);
    buffers[0] = mesh.neutral.get();
    offsets[0] = 0;
    const uint32_t leading = mesh.targets->leadingDenseTerms(
        weights, std::span<VkDeviceSize>(offsets + 1, kStreamVariants[mMaxStreamVariant]));
    size_t variant = mMaxStreamVariant;
    while (kStreamVariants[variant] > leading) {
        --variant;
    }
    const uint32_t streams = kStreamVariants[variant];
    for (uint32_t j = 0; j < streams; ++j) {
        buffers[1 + j] = mesh.targets->densePositions();
    }
    vkCmdBindVertexBuffers(cmd, 0, 1 + streams, buffers, offsets);
    return variant;
}

void MorphRenderer::setCamera(const Camera& camera) {
    CameraUniforms uniforms;
    uniforms.viewProjection = camera.viewProjection();
    uniforms.eye = glm::vec4(camera.eye, 1.0f);
    // A key light above, left of and in front of the default three-quarter view.
    uniforms.lightDirection = glm::vec4(glm::normalize(glm::vec3(-0.45f, 0.8f, 0.6f)), 0.0f);
    std::memcpy(mCamera.mapped(), &uniforms, sizeof(uniforms));
}

MorphPushConstants MorphRenderer::pushConstants(const InstanceGpu& instance,
                                                std::span<const float> weights,
                                                const glm::mat4& model) const {
    MorphPushConstants push{};
    setModelTransform(model, push);
    mMeshes[instance.mesh].targets->setWeights(weights, push, instance.weights);
    return push;
}

void MorphRenderer::pushAll(VkCommandBuffer cmd, const MorphPushConstants& push) {
    vkCmdPushConstants(cmd, mPipelineLayout.get(), kPushStages, 0, sizeof(push), &push);
}

void MorphRenderer::recordComputeMorph(VkCommandBuffer cmd, const InstanceGpu& instance,
                                       const MorphPushConstants& push) {
    // The previous frame's draw read the output as vertices and a read-back may have copied it;
    // both must finish before the shader overwrites it (write-after-read needs only an
    // execution dependency; the write-after-write on the last dispatch needs the access too).
    vk::pipelineBarrier(cmd,
                        VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                        vk::bufferBarrier(instance.morphed.get(), VK_ACCESS_SHADER_WRITE_BIT,
                                          VK_ACCESS_SHADER_WRITE_BIT));
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mComputePipeline.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelineLayout.get(), 0, 1,
                            &instance.set, 0, nullptr);
    pushAll(cmd, push);
    const uint32_t groups = (meshOf(instance).vertexCount() + kWorkgroupSize - 1) / kWorkgroupSize;
    vkCmdDispatch(cmd, groups, 1, 1);
}

void MorphRenderer::beginRenderPass(VkCommandBuffer cmd) {
    VkClearValue clears[2];
    clears[0].color = {{mOptions.background[0], mOptions.background[1], mOptions.background[2],
                        mOptions.background[3]}};
    clears[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = mRenderPass.get();
    begin.framebuffer = mFramebuffer.get();
    begin.renderArea = {{0, 0}, {mOptions.width, mOptions.height}};
    begin.clearValueCount = 2;
    begin.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    const VkViewport viewport{
        0.0f, 0.0f, static_cast<float>(mOptions.width), static_cast<float>(mOptions.height),
        0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {mOptions.width, mOptions.height}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

Image MorphRenderer::renderFrame(std::span<const float> weights, const glm::mat4& model) {
    const InstanceFrame frame{weights, model};
    return renderFrame(std::span<const InstanceFrame>(&frame, 1));
}

void MorphRenderer::blendOnHost(const InstanceGpu& instance, std::span<const float> weights,
                                Vertex* out) const {
    const MeshGpu& mesh = mMeshes[instance.mesh];
    if (mOptions.path == MorphPath::Seed) {
        const size_t count = std::min<size_t>(weights.size(), mesh.mesh->targetCount());
        blendSeed(*mesh.mesh, weights.data(), count, out);
    } else {
        mesh.cpuMorph->blend(weights, out);
    }
}

Image MorphRenderer::renderFrame(std::span<const InstanceFrame> frames) {
    Image image;
    renderFrame(frames, image);
    return image;
}

void MorphRenderer::renderFrame(std::span<const InstanceFrame> frames, Image& image) {
    assert(frames.size() == mInstances.size());
    mLastPush.resize(mInstances.size());
    mLastTimings = {};
    for (size_t i = 0; i < mInstances.size(); ++i) {
        const InstanceGpu& instance = mInstances[i];
        mLastPush[i] = pushConstants(instance, frames[i].weights, frames[i].model);
        if (blendsOnHost()) {
            // The previous frame's fence was waited for, so nothing reads this buffer now.
            const auto start = std::chrono::steady_clock::now();
            blendOnHost(instance, frames[i].weights,
                        static_cast<Vertex*>(instance.cpuVertices.mapped()));
            mLastTimings.hostMorphMs +=
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
        }
    }

    VkCommandBuffer cmd = mCommands.begin();
    mTimestamps.reset(cmd);
    mTimestamps.write(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, kFrameStart);
    if (mOptions.path == MorphPath::Compute) {
        for (size_t i = 0; i < mInstances.size(); ++i) {
            recordComputeMorph(cmd, mInstances[i], mLastPush[i]);
            vk::pipelineBarrier(
                cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_VERTEX_INPUT_BIT,
                vk::bufferBarrier(mInstances[i].morphed.get(), VK_ACCESS_SHADER_WRITE_BIT,
                                  VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT));
        }
    }
    // Bottom of pipe: written once every earlier command has finished.
    mTimestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, kMorphDone);

    beginRenderPass(cmd);
    if (mOptions.path != MorphPath::Vertex) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mMeshPipeline.get());
    }
    for (size_t i = 0; i < mInstances.size(); ++i) {
        const InstanceGpu& instance = mInstances[i];
        const MeshGpu& mesh = mMeshes[instance.mesh];
        VkBuffer vertexBuffer = mesh.neutral.get();
        if (mOptions.path == MorphPath::Compute) {
            vertexBuffer = instance.morphed.get();
        } else if (blendsOnHost()) {
            vertexBuffer = instance.cpuVertices.get();
        }
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mPipelineLayout.get(), 0, 1,
                                &instance.set, 0, nullptr);
        pushAll(cmd, mLastPush[i]);
        if (mOptions.path == MorphPath::Vertex) {
            const size_t variant = bindMorphVertexBuffers(cmd, instance, frames[i].weights);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mMorphPipelines[variant].get());
        } else {
            const VkDeviceSize offset = 0;
            vkCmdBindVertexBuffers(cmd, 0, 1, &vertexBuffer, &offset);
        }
        vkCmdBindIndexBuffer(cmd, mesh.indices.get(), 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, static_cast<uint32_t>(mesh.mesh->triangleIndices.size()), 1, 0, 0, 0);
    }
    vkCmdEndRenderPass(cmd);
    mTimestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, kDrawDone);

    VkBufferImageCopy region{};
    region.imageSubresource.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT;
    region.imageSubresource.layerCount = 1;
    region.imageExtent = {mOptions.width, mOptions.height, 1};
    const VkImage source = mSamples != VK_SAMPLE_COUNT_1_BIT ? mResolve.get() : mColor.get();
    vkCmdCopyImageToBuffer(cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, mReadback.get(), 1,
                           &region);
    vk::pipelineBarrier(
        cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT,
        vk::bufferBarrier(mReadback.get(), VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT));
    mCommands.submitAndWait();
    double ms[kFrameTimestampCount];
    if (mTimestamps.readMilliseconds(ms)) {
        if (mOptions.path == MorphPath::Compute) {
            mLastTimings.gpuMorphMs = ms[kMorphDone] - ms[kFrameStart];
        }
        mLastTimings.gpuDrawMs = ms[kDrawDone] - ms[kMorphDone];
    }

    image.width = mOptions.width;
    image.height = mOptions.height;
    image.rgba.resize(size_t{mOptions.width} * mOptions.height * 4);
    std::memcpy(image.rgba.data(), mReadback.mapped(), image.rgba.size());
    unmixBackground(image, mOptions.background);
}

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
                                                                size_t instanceIndex) {
    assert(instanceIndex < mInstances.size());
    const InstanceGpu& instance = mInstances[instanceIndex];
    const MorphMesh& mesh = meshOf(instance);
    const uint32_t vertexCount = mesh.vertexCount();
    std::vector<Vertex> vertices(vertexCount);
    if (mOptions.path == MorphPath::Unmorphed) {
        *error = "the unmorphed path draws the neutral mesh and has no morph to read back";
        return std::nullopt;
    }
    if (mOptions.path == MorphPath::Vertex && !mContext.vertexPipelineStores()) {
        *error = "device " + mContext.gpu().name +
                 " lacks vertexPipelineStoresAndAtomics, which reading back the vertex-shader "
                 "morph needs; use --path compute";
        return std::nullopt;
    }

    vk::Buffer host =
        vk::createBuffer(mContext, instance.morphed.sizeInBytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         vk::MemoryKind::HostVisible);
    const MorphPushConstants push = pushConstants(instance, weights, glm::mat4(1.0f));
    if (blendsOnHost()) {
        // The CPU path's frame writes this buffer on the host and the vertex stage reads it; no
        // submitted work uses it now (every submission is waited for).
        blendOnHost(instance, weights, static_cast<Vertex*>(instance.cpuVertices.mapped()));
    }
    VkCommandBuffer cmd = mCommands.begin();
    if (blendsOnHost()) {
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_WRITE_BIT,
                          instance.cpuVertices, host);
    } else if (mOptions.path == MorphPath::Compute) {
        recordComputeMorph(cmd, instance, push);
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                          instance.morphed, host);
    } else {
        // Earlier readers of the output (a read-back copy) finish before the vertex shader
        // stores into it.
        vk::pipelineBarrier(cmd,
                            VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT,
                            VK_PIPELINE_STAGE_VERTEX_SHADER_BIT,
                            vk::bufferBarrier(instance.morphed.get(), VK_ACCESS_SHADER_WRITE_BIT,
                                              VK_ACCESS_SHADER_WRITE_BIT));
        beginRenderPass(cmd);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mPipelineLayout.get(), 0, 1,
                                &instance.set, 0, nullptr);
        pushAll(cmd, push);
        const size_t variant = bindMorphVertexBuffers(cmd, instance, weights);
        if (!mCapturePipelines[variant]) {
            mCapturePipelines[variant] = createMorphPipeline(variant, true);
        }
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mCapturePipelines[variant].get());
        // Non-indexed points: gl_VertexIndex runs over 0..vertexCount-1 exactly once each, so
        // every vertex is captured, also those that no triangle references.
        vkCmdDraw(cmd, vertexCount, 1, 0, 0);
        vkCmdEndRenderPass(cmd);
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                          instance.morphed, host);
    }
    mCommands.submitAndWait();
    std::memcpy(vertices.data(), host.mapped(), size_t{vertexCount} * sizeof(Vertex));
    return vertices;
}

}  // namespace morph::render
