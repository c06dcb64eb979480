#include "render/morph_renderer.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "core/morph.h"
#include "core/skin.h"
#include "vk/check.h"
#include "vk/descriptor_writer.h"
#include "vk/pipeline.h"

namespace morph::render {

namespace {

constexpr VkShaderStageFlags kPushStages =
    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
// The timestamps of a frame, in the order they are written.
enum FrameTimestamp : uint32_t { kFrameStart, kMorphDone, kDrawDone, kFrameTimestampCount };

}  // namespace

MorphRenderer::MorphRenderer(const vk::Context& context, const RendererOptions& options)
    : mContext(context), mOptions(options), mCommands(context) {
    static_assert(static_cast<uint32_t>(ToneMap::Neutral) == MORPH_TONE_MAP_NEUTRAL &&
                  static_cast<uint32_t>(ToneMap::Aces) == MORPH_TONE_MAP_ACES &&
                  static_cast<uint32_t>(ToneMap::None) == MORPH_TONE_MAP_NONE);
    mLitConstants = {static_cast<uint32_t>(options.toneMap), exposureScale(options.exposureEv)};
    mLitEntries = {{{MORPH_SPEC_TONE_MAP, offsetof(LitConstants, toneMap), sizeof(uint32_t)},
                    {MORPH_SPEC_EXPOSURE, offsetof(LitConstants, exposureScale), sizeof(float)}}};
    mLitSpecialization = {static_cast<uint32_t>(mLitEntries.size()), mLitEntries.data(),
                          sizeof(LitConstants), &mLitConstants};
}

MorphRenderer::~MorphRenderer() {
    // Nothing to report from a destructor; a failed wait (lost device) still lets the members
    // be destroyed, which is all that is left to do.
    (void)vkDeviceWaitIdle(mContext.device());
}

std::unique_ptr<MorphRenderer> MorphRenderer::create(const vk::Context& context,
                                                     std::span<const MorphMesh* const> instances,
                                                     const RendererOptions& options,
                                                     std::string* error,
                                                     std::span<const uint32_t> jointCounts) {
    std::unique_ptr<MorphRenderer> renderer(new MorphRenderer(context, options));
    if (!renderer->init(instances, jointCounts, error)) {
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
                                      uint64_t targetCount, uint32_t deltaBytes, std::string* error,
                                      uint64_t jointCount) {
    const StoreLimits limits = storeLimits(context);
    // Every buffer of a one-instance renderer on the path that needs most (the CPU paths' extra
    // vertex buffer), with dense position-only targets, one texel per vertex and target (what
    // bench generates). Device memory first: it is the one limit that splitting the store
    // cannot work around.
    const uint64_t vertexBytes = vertexCount * sizeof(Vertex);
    DeviceMemoryBudget other;
    other.addMesh(vertexCount, vertexCount * 6);
    other.addInstance(vertexCount, targetCount, 0, true);
    other.addSkinInfluences(vertexCount, jointCount > 0 ? 4 : 0);
    other.addJoints(jointCount);
    other.addFrame(64, 64, 1);
    const uint64_t storeBytes = vertexCount * targetCount * deltaBytes;
    const uint64_t otherBytes = other.heapBytes(context);
    if (limits.heapBytes > 0 && storeBytes + otherBytes > limits.heapBytes) {
        *error = deviceMemoryMessage(context, targetCount, vertexCount, storeBytes, otherBytes,
                                     limits.heapBytes);
        return false;
    }
    if (vertexBytes > limits.maxStorageBytes) {
        *error = std::to_string(vertexCount) + " vertices need " + std::to_string(vertexBytes) +
                 " bytes of vertex storage, more than the " +
                 std::to_string(limits.maxStorageBytes) + "-byte storage-buffer range of " +
                 context.gpu().name;
        return false;
    }
    // MorphTargetBuffers::create splits the real mesh's store the same way.
    return deltaBytes == 0 ||
           splitDenseSlots(context, vertexCount, targetCount, 0, deltaBytes == 12 ? 12 : 8, error)
               .has_value();
}

bool MorphRenderer::init(std::span<const MorphMesh* const> instances,
                         std::span<const uint32_t> jointCounts, std::string* error) {
    if (!checkCanDraw(instances, jointCounts, error)) {
        return false;
    }
    // Every buffer besides the delta stores, counted before the first allocation; each store
    // then checks its deltas with these and the stores before it against the heap.
    uint64_t plannedBytes = otherDeviceBytes(instances, jointCounts);
    for (size_t i = 0; i < instances.size(); ++i) {
        const MorphMesh* mesh = instances[i];
        size_t meshIndex = 0;
        while (meshIndex < mMeshes.size() && mMeshes[meshIndex].mesh != mesh) {
            ++meshIndex;
        }
        if (meshIndex == mMeshes.size() && !createMesh(*mesh, plannedBytes, error)) {
            return false;
        }
        createInstance(*mesh, meshIndex, jointCounts.empty() ? 0 : jointCounts[i]);
    }
    std::vector<const MorphMesh*> distinct;
    for (const MeshGpu& mesh : mMeshes) {
        distinct.push_back(mesh.mesh);
    }
    // A shading view replaces the colour, not the surface: it culls as the lit picture does.
    const MaterialUse use = !mOptions.materials                ? MaterialUse::Off
                            : mOptions.shading == Shading::Lit ? MaterialUse::Full
                                                               : MaterialUse::SidesOnly;
    std::optional<MaterialResources> materials =
        MaterialResources::create(mContext, mCommands, distinct, use, error);
    if (!materials) {
        return false;
    }
    mMaterials = std::move(*materials);
    size_t blendDraws = 0;
    for (const InstanceGpu& instance : mInstances) {
        blendDraws += mMaterials.blendDrawCount(instance.mesh);
    }
    mBlendDraws.reserve(blendDraws);
    mCamera = vk::createBuffer(mContext, sizeof(CameraUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                               vk::MemoryKind::HostVisible);
    mTarget = OffscreenTarget(mContext, mOptions.width, mOptions.height, mOptions.multisample);
    createDescriptors();
    createPipelines();
    mTimestamps = vk::TimestampQueries(mContext, kFrameTimestampCount);
    // Frame the first instance's every pose; callers with several instances set their own.
    const MorphMesh& first = *instances.front();
    const glm::vec3 center = morphBounds(first).center();
    setCamera(
        frameSphere(center, morphRadius(first, center),
                    static_cast<float>(mOptions.width) / static_cast<float>(mOptions.height)));
    // After the camera: the warm-up draws read its uniform block (valgrind saw lavapipe's
    // rasterizer branch on the uninitialised block when they ran before it).
    warmPipelines();
    return true;
}

bool MorphRenderer::checkCanDraw(std::span<const MorphMesh* const> instances,
                                 std::span<const uint32_t> jointCounts, std::string* error) const {
    const uint32_t maxSide =
        std::min(kMaxImageSide, mContext.properties().limits.maxImageDimension2D);
    if (mOptions.width == 0 || mOptions.height == 0 || mOptions.width > maxSide ||
        mOptions.height > maxSide) {
        *error = "image size " + std::to_string(mOptions.width) + "x" +
                 std::to_string(mOptions.height) + " is out of range (1.." +
                 std::to_string(maxSide) + " per side)";
        return false;
    }
    if (mOptions.shading == Shading::Wireframe && !mContext.fillModeNonSolid()) {
        *error = "device " + mContext.gpu().name +
                 " lacks fillModeNonSolid, which the wireframe view (polygonMode LINE) needs";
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
        // The compute path writes its output as a storage buffer, and so does the vertex
        // path's capture for read-back.
        const uint64_t vertexBytes = uint64_t{mesh->vertexCount()} * sizeof(Vertex);
        const uint64_t maxRange = storeLimits(mContext).maxStorageBytes;
        if (vertexBytes > maxRange) {
            *error = std::to_string(mesh->vertexCount()) + " vertices need " +
                     std::to_string(vertexBytes) + " bytes of vertex storage, more than the " +
                     std::to_string(maxRange) + "-byte storage-buffer range of " +
                     mContext.gpu().name;
            return false;
        }
        // The morphed extra attributes are one storage buffer too.
        const uint64_t extraBytes = extraAttributeOffsets(*mesh).back() * sizeof(float);
        if (extraBytes > maxRange) {
            *error = std::to_string(mesh->extras.size()) + " extra attributes of " +
                     std::to_string(mesh->vertexCount()) + " vertices need " +
                     std::to_string(extraBytes) + " bytes of storage, more than the " +
                     std::to_string(maxRange) + "-byte storage-buffer range of " +
                     mContext.gpu().name;
            return false;
        }
    }
    // The skins' influences as texels and each instance's joint matrices as one storage buffer.
    assert(jointCounts.empty() || jointCounts.size() == instances.size());
    for (size_t i = 0; i < jointCounts.size(); ++i) {
        if (jointCounts[i] > 0 &&
            !checkSkinLimits(mContext, *instances[i], jointCounts[i], error)) {
            return false;
        }
    }
    return true;
}

uint64_t MorphRenderer::otherDeviceBytes(std::span<const MorphMesh* const> instances,
                                         std::span<const uint32_t> jointCounts) const {
    DeviceMemoryBudget other;
    std::vector<const MorphMesh*> distinctMeshes;
    for (size_t i = 0; i < instances.size(); ++i) {
        const MorphMesh* mesh = instances[i];
        if (std::find(distinctMeshes.begin(), distinctMeshes.end(), mesh) == distinctMeshes.end()) {
            distinctMeshes.push_back(mesh);
            other.addMesh(mesh->vertexCount(), mesh->triangleIndices.size());
            other.addSkinInfluences(mesh->vertexCount(), mesh->skin.influencesPerVertex);
        }
        const uint32_t joints = jointCounts.empty() || mesh->skin.empty() ? 0 : jointCounts[i];
        other.addInstance(mesh->vertexCount(), mesh->targetCount(),
                          extraAttributeOffsets(*mesh).back(), blendsOnHost());
        other.addJoints(joints);
        // The Cpu path keeps a skinned instance's unskinned morph on the host, not the device.
    }
    other.addFrame(mOptions.width, mOptions.height, mOptions.multisample ? 4 : 1);
    return other.heapBytes(mContext);
}

bool MorphRenderer::createMesh(const MorphMesh& mesh, uint64_t& plannedBytes, std::string* error) {
    MeshGpu gpu;
    gpu.mesh = &mesh;
    // Only the GPU paths read deltas on the device; the others need the weights' side.
    const bool gpuMorph = morphsInVertexShader() || morphsInCompute();
    gpu.targets = MorphTargetBuffers::create(mContext, mCommands, mesh, mOptions.targetStorage,
                                             error, gpuMorph, plannedBytes);
    if (!gpu.targets) {
        return false;
    }
    plannedBytes += gpu.targets->deltaBytes();
    if (blendsOnHost() && mOptions.hostBlend == nullptr) {
        gpu.cpuMorph = std::make_unique<CpuMorph>(mesh);
    }
    gpu.neutral = vk::createBufferWithData(
        mContext, mCommands,
        VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
        mesh.neutral.data(), uint64_t{mesh.vertexCount()} * sizeof(Vertex));
    static_assert(sizeof(Vertex) == MORPH_FLOATS_PER_VERTEX * sizeof(float));
    gpu.neutralView = vk::createBufferView(
        mContext.device(), gpu.neutral,
        neutralTexelWords(mContext) == 3 ? VK_FORMAT_R32G32B32_UINT : VK_FORMAT_R32_UINT);
    // Pipelines are shared by the meshes of one store shape and skin set count.
    const StoreShape shape = gpu.targets->shape();
    const uint32_t skinSets = mesh.skin.influencesPerVertex / 4;
    gpu.shape = 0;
    while (gpu.shape < mShapes.size() &&
           !(mShapes[gpu.shape].shape == shape && mShapes[gpu.shape].skinSets == skinSets)) {
        ++gpu.shape;
    }
    if (gpu.shape == mShapes.size()) {
        ShapePipelines& added = mShapes.emplace_back();
        added.shape = shape;
        added.skinSets = skinSets;
    }
    mShapes[gpu.shape].maxTargets = std::max(mShapes[gpu.shape].maxTargets, mesh.targetCount());
    gpu.indices = vk::createBufferWithData(mContext, mCommands, VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                                           mesh.triangleIndices.data(),
                                           mesh.triangleIndices.size() * sizeof(uint32_t));
    gpu.center = morphBounds(mesh).center();
    gpu.skin = SkinInfluenceBuffer::create(mContext, mCommands, mesh);
    mMeshes.push_back(std::move(gpu));
    return true;
}

void MorphRenderer::createInstance(const MorphMesh& mesh, size_t meshIndex, uint32_t jointCount) {
    const VkDeviceSize vertexBytes = VkDeviceSize{mesh.vertexCount()} * sizeof(Vertex);
    InstanceGpu instance;
    instance.mesh = meshIndex;
    instance.skinned = jointCount > 0 && !mesh.skin.empty();
    instance.joints = JointMatrixBuffer::create(mContext, instance.skinned ? jointCount : 0);
    if (instance.skinned && blendsOnHost()) {
        instance.unskinned.resize(mesh.vertexCount());
    }
    instance.weights = mMeshes[meshIndex].targets->createWeightBuffer(mContext);
    instance.morphed =
        vk::createBuffer(mContext, vertexBytes,
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                             VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                         vk::MemoryKind::DeviceLocal);
    instance.blendedWeights.assign(mesh.targetCount(), 0.0f);
    if (blendsOnHost()) {
        // TRANSFER_SRC: readBackMorph copies it back on the device.
        instance.cpuVertices =
            vk::createBuffer(mContext, vertexBytes,
                             VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                             vk::MemoryKind::HostVisible);
    }
    // The morphed extra attributes: written by the compute pass or the vertex capture on
    // the device, by the host on the CPU paths; read by mesh.vert. At least one float, as a
    // binding cannot be empty.
    const uint64_t extraValues = mMeshes[meshIndex].targets->extraValueCount();
    instance.extras = vk::createBuffer(
        mContext, std::max<uint64_t>(extraValues, 1) * sizeof(float),
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
        blendsOnHost() ? vk::MemoryKind::HostVisible : vk::MemoryKind::DeviceLocal);
    mInstances.push_back(std::move(instance));
}

void MorphRenderer::createDescriptors() {
    const VkDevice device = mContext.device();
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    bindings.push_back({MORPH_BINDING_CAMERA, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
                        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr});
    MorphTargetBuffers::appendLayoutBindings(
        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_COMPUTE_BIT, bindings);
    bindings.push_back({MORPH_BINDING_NEUTRAL, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1,
                        VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    bindings.push_back({MORPH_BINDING_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    bindings.push_back({MORPH_BINDING_EXTRA_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                        VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    appendSkinLayoutBindings(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_COMPUTE_BIT, bindings);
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
    vk::DescriptorWriter writer;
    for (InstanceGpu& instance : mInstances) {
        const MeshGpu& mesh = mMeshes[instance.mesh];
        VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        allocate.descriptorPool = pool;
        allocate.descriptorSetCount = 1;
        allocate.pSetLayouts = &setLayout;
        MORPH_VK_CHECK(vkAllocateDescriptorSets(device, &allocate, &instance.set));
        writer
            .buffer(instance.set, MORPH_BINDING_CAMERA, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                    mCamera.get())
            .texelView(instance.set, MORPH_BINDING_NEUTRAL, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                       mesh.neutralView.get())
            .buffer(instance.set, MORPH_BINDING_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    instance.morphed.get())
            .buffer(instance.set, MORPH_BINDING_EXTRA_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    instance.extras.get());
        mesh.targets->writeDescriptors(writer, instance.set, instance.weights);
        writeSkinDescriptors(writer, instance.set, mesh.skin, instance.joints);
    }
    writer.update(device);

    const VkDescriptorSetLayout setLayouts[] = {setLayout, mMaterials.setLayout()};
    mPipelineLayout =
        vk::createPipelineLayout(device, setLayouts, kPushStages, sizeof(MorphPushConstants));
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
        weights, std::span<VkBuffer>(buffers + 1, kStreamVariants[mMaxStreamVariant]),
        std::span<VkDeviceSize>(offsets + 1, kStreamVariants[mMaxStreamVariant]));
    size_t variant = mMaxStreamVariant;
    while (kStreamVariants[variant] > leading) {
        --variant;
    }
    const uint32_t streams = kStreamVariants[variant];
    vkCmdBindVertexBuffers(cmd, 0, 1 + streams, buffers, offsets);
    return variant;
}

void MorphRenderer::setCamera(const Camera& camera) {
    CameraUniforms uniforms;
    uniforms.viewProjection = camera.viewProjection();
    uniforms.eye = glm::vec4(camera.eye, 1.0f);
    // A key light above, left of and in front of the default three-quarter view, and a dimmer
    // fill from the right, lower, that materials are lit by too.
    uniforms.lightDirection = glm::vec4(glm::normalize(glm::vec3(-0.45f, 0.8f, 0.6f)), 0.0f);
    uniforms.fillLightDirection = glm::vec4(glm::normalize(glm::vec3(0.8f, 0.15f, 0.45f)), 0.0f);
    mView = camera.view;
    std::memcpy(mCamera.mapped(), &uniforms, sizeof(uniforms));
}

MorphPushConstants MorphRenderer::pushConstants(const InstanceGpu& instance,
                                                std::span<const float> weights,
                                                const glm::mat4& model) const {
    MorphPushConstants push{};
    setModelTransform(model, push);
    mMeshes[instance.mesh].targets->setWeights(weights, push, instance.weights);
    push.flags |= skinFlags(mMeshes[instance.mesh].skin, instance.skinned);
    return push;
}

void MorphRenderer::pushAll(VkCommandBuffer cmd, const MorphPushConstants& push) {
    vkCmdPushConstants(cmd, mPipelineLayout.get(), kPushStages, 0, sizeof(push), &push);
}

void MorphRenderer::recordComputeMorph(VkCommandBuffer cmd, const InstanceGpu& instance,
                                       std::span<const float> weights,
                                       const MorphPushConstants& push) {
    // The previous frame's draw read the output as vertices and a read-back may have copied it;
    // both must finish before the shader overwrites it (write-after-read needs only an
    // execution dependency; the write-after-write on the last dispatch needs the access too).
    const VkBufferMemoryBarrier outputs[] = {
        vk::bufferBarrier(instance.morphed.get(), VK_ACCESS_SHADER_WRITE_BIT,
                          VK_ACCESS_SHADER_WRITE_BIT),
        vk::bufferBarrier(instance.extras.get(), VK_ACCESS_SHADER_WRITE_BIT,
                          VK_ACCESS_SHADER_WRITE_BIT)};
    vk::pipelineBarrier(cmd,
                        VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, outputs);
    // The pipeline with the most straight-line leading terms that these weights fill.
    const MeshGpu& mesh = mMeshes[instance.mesh];
    const ShapePipelines& shape = mShapes[mesh.shape];
    VkDeviceSize offsets[kStreamVariants[kStreamVariantCount - 1]];
    const uint32_t leading = mesh.targets->leadingDenseTerms(
        weights, {}, std::span<VkDeviceSize>(offsets, kStreamVariants[shape.maxComputeVariant]));
    size_t variant = shape.maxComputeVariant;
    while (kStreamVariants[variant] > leading) {
        --variant;
    }
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, shape.compute[variant].get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelineLayout.get(), 0, 1,
                            &instance.set, 0, nullptr);
    pushAll(cmd, push);
    const uint32_t groups = (meshOf(instance).vertexCount() + kWorkgroupSize - 1) / kWorkgroupSize;
    vkCmdDispatch(cmd, groups, 1, 1);
}

void MorphRenderer::beginRenderPass(VkCommandBuffer cmd) {
    mTarget.beginRenderPass(cmd, {{mOptions.background[0], mOptions.background[1],
                                   mOptions.background[2], mOptions.background[3]}});
}

Image MorphRenderer::renderFrame(std::span<const float> weights, const glm::mat4& model) {
    const InstanceFrame frame{weights, model, {}};
    return renderFrame(std::span<const InstanceFrame>(&frame, 1));
}

void MorphRenderer::writeJoints(const InstanceGpu& instance,
                                std::span<const glm::mat4> joints) const {
    if (instance.skinned) {
        instance.joints.write(joints);
    }
}

void MorphRenderer::blendOnHost(InstanceGpu& instance, std::span<const float> weights,
                                std::span<const glm::mat4> joints) {
    const MeshGpu& mesh = mMeshes[instance.mesh];
    const size_t count = std::min<size_t>(weights.size(), mesh.mesh->targetCount());
    Vertex* const drawn = static_cast<Vertex*>(instance.cpuVertices.mapped());
    // A skinned instance morphs into its own host array, which then holds the last morph for
    // blendOver, and is skinned from there into the drawn buffer; every vertex of that is
    // rewritten each frame, since joints move vertices that no weight does.
    Vertex* out = instance.skinned ? instance.unskinned.data() : drawn;
    if (mOptions.hostBlend != nullptr) {
        mOptions.hostBlend(*mesh.mesh, weights.data(), count, out);
    } else {
        // Only this instance's blends write its buffer, so it holds the last one's result.
        if (instance.blended) {
            mesh.cpuMorph->blendOver(weights, instance.blendedWeights, out);
        } else {
            mesh.cpuMorph->blend(weights, out);
        }
        std::fill(std::copy(weights.begin(), weights.begin() + static_cast<std::ptrdiff_t>(count),
                            instance.blendedWeights.begin()),
                  instance.blendedWeights.end(), 0.0f);
        instance.blended = true;
    }
    // The extra attributes through the reference itself (their cost is small beside the
    // positions'), into the buffer mesh.vert reads.
    auto* extras = static_cast<float*>(instance.extras.mapped());
    blendExtraAttributes(*mesh.mesh, weights.data(), count, extras);
    // Then the skin, by the reference (core/skin.h), as the shaders do after their morph.
    if (instance.skinned) {
        skinVertices(mesh.mesh->skin, joints, instance.unskinned,
                     {drawn, instance.unskinned.size()});
        skinExtraAttributes(*mesh.mesh, joints,
                            {extras, static_cast<size_t>(mesh.targets->extraValueCount())});
    }
}

size_t MorphRenderer::bindInstance(VkCommandBuffer cmd, size_t i, std::span<const float> weights) {
    const InstanceGpu& instance = mInstances[i];
    const MeshGpu& mesh = mMeshes[instance.mesh];
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mPipelineLayout.get(), 0, 1,
                            &instance.set, 0, nullptr);
    pushAll(cmd, mLastPush[i]);
    size_t streamVariant = 0;
    if (morphsInVertexShader()) {
        streamVariant = bindMorphVertexBuffers(cmd, instance, weights);
    } else {
        const VkBuffer vertexBuffer = morphsInCompute() ? instance.morphed.get()
                                      : blendsOnHost()  ? instance.cpuVertices.get()
                                                        : mesh.neutral.get();
        // The shading views' mesh.vert also reads the neutral vertices, for the displacement.
        const VkBuffer buffers[] = {vertexBuffer, mesh.neutral.get()};
        const VkDeviceSize offsets[] = {0, 0};
        const uint32_t count = mOptions.shading != Shading::Lit ? 2 : 1;
        vkCmdBindVertexBuffers(cmd, 0, count, buffers, offsets);
    }
    vkCmdBindIndexBuffer(cmd, mesh.indices.get(), 0, VK_INDEX_TYPE_UINT32);
    return streamVariant;
}

void MorphRenderer::recordDraw(VkCommandBuffer cmd, size_t shape, size_t streamVariant,
                               bool mirrored, const MaterialDraw& draw, VkPipeline& bound) {
    size_t variant = kBothSides;
    if (draw.cullBack) {
        variant = mirrored ? kCullClockwiseFront : kCullCounterClockwiseFront;
    }
    variant += draw.blend ? size_t{kBlendOffset} : 0;
    const VkPipeline pipeline = morphsInVertexShader()
                                    ? mShapes[shape].morph[streamVariant][variant].get()
                                    : mShapes[shape].mesh[variant].get();
    assert(pipeline != VK_NULL_HANDLE);
    if (pipeline != bound) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        bound = pipeline;
    }
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mPipelineLayout.get(),
                            MORPH_SET_MATERIAL, 1, &draw.set, 0, nullptr);
    vkCmdDrawIndexed(cmd, draw.indexCount, 1, draw.firstIndex, 0, 0);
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
        // The previous frame's fence was waited for, so nothing reads these buffers now.
        writeJoints(instance, frames[i].joints);
        if (blendsOnHost()) {
            const auto start = std::chrono::steady_clock::now();
            blendOnHost(mInstances[i], frames[i].weights, frames[i].joints);
            mLastTimings.hostMorphMs +=
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
        }
    }

    VkCommandBuffer cmd = mCommands.begin();
    mTimestamps.reset(cmd);
    mTimestamps.write(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, kFrameStart);
    if (morphsInCompute()) {
        for (size_t i = 0; i < mInstances.size(); ++i) {
            recordComputeMorph(cmd, mInstances[i], frames[i].weights, mLastPush[i]);
            // The vertices are read as vertex attributes, the extras by mesh.vert's loads.
            const VkBufferMemoryBarrier written[] = {
                vk::bufferBarrier(mInstances[i].morphed.get(), VK_ACCESS_SHADER_WRITE_BIT,
                                  VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT),
                vk::bufferBarrier(mInstances[i].extras.get(), VK_ACCESS_SHADER_WRITE_BIT,
                                  VK_ACCESS_SHADER_READ_BIT)};
            vk::pipelineBarrier(
                cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, written);
        }
    }
    // Bottom of pipe: written once every earlier command has finished.
    mTimestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, kMorphDone);

    beginRenderPass(cmd);
    // Every opaque and masked run of every instance first, then the blended runs over them,
    // farthest instance first (by the view depth of its world-space centre).
    VkPipeline bound = VK_NULL_HANDLE;
    mBlendDraws.clear();
    for (size_t i = 0; i < mInstances.size(); ++i) {
        const size_t streamVariant = bindInstance(cmd, i, frames[i].weights);
        const bool mirrored = glm::determinant(glm::mat3(frames[i].model)) < 0.0f;
        const std::span<const MaterialDraw> draws = mMaterials.draws(mInstances[i].mesh);
        for (size_t d = 0; d < draws.size(); ++d) {
            if (draws[d].blend) {
                const glm::vec4 center =
                    mView * frames[i].model * glm::vec4(mMeshes[mInstances[i].mesh].center, 1.0f);
                // The view looks down -Z: the depth ahead of the eye is -z.
                mBlendDraws.push_back(
                    {-center.z, static_cast<uint32_t>(i), static_cast<uint32_t>(d)});
            } else {
                recordDraw(cmd, mMeshes[mInstances[i].mesh].shape, streamVariant, mirrored,
                           draws[d], bound);
            }
        }
    }
    // In-place sort (no allocation); ties keep instance and run order.
    std::sort(mBlendDraws.begin(), mBlendDraws.end(), [](const BlendDraw& a, const BlendDraw& b) {
        if (a.depth != b.depth) {
            return a.depth > b.depth;
        }
        return a.instance != b.instance ? a.instance < b.instance : a.draw < b.draw;
    });
    size_t boundInstance = mInstances.size();
    size_t streamVariant = 0;
    for (const BlendDraw& blend : mBlendDraws) {
        if (blend.instance != boundInstance) {
            boundInstance = blend.instance;
            streamVariant = bindInstance(cmd, boundInstance, frames[boundInstance].weights);
        }
        const bool mirrored = glm::determinant(glm::mat3(frames[boundInstance].model)) < 0.0f;
        recordDraw(cmd, mMeshes[mInstances[boundInstance].mesh].shape, streamVariant, mirrored,
                   mMaterials.draws(mInstances[boundInstance].mesh)[blend.draw], bound);
    }
    vkCmdEndRenderPass(cmd);
    mTimestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, kDrawDone);

    mTarget.recordReadback(cmd);
    mCommands.submitAndWait();
    double ms[kFrameTimestampCount];
    if (mTimestamps.readMilliseconds(ms)) {
        if (morphsInCompute()) {
            mLastTimings.gpuMorphMs = ms[kMorphDone] - ms[kFrameStart];
        }
        mLastTimings.gpuDrawMs = ms[kDrawDone] - ms[kMorphDone];
    }

    mTarget.readback(image);
    unmixBackground(image, mOptions.background);
}

}  // namespace morph::render
