#include "render/morph_renderer.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "core/morph.h"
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
#include "vk/descriptor_writer.h"
#include "vk/pipeline.h"

namespace morph::render {

namespace {

constexpr VkShaderStageFlags kPushStages =
    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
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

const char* toString(Shading shading) {
    switch (shading) {
        case Shading::Lit:
            return "lit";
        case Shading::Normals:
            return "normals";
        case Shading::Wireframe:
            return "wireframe";
        case Shading::Uv:
            return "uv";
        case Shading::Weights:
            return "weights";
    }
    return "?";
}

std::optional<Shading> parseShading(std::string_view name) {
    for (Shading shading : kShadings) {
        if (name == toString(shading)) {
            return shading;
        }
    }
    return std::nullopt;
}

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
            gpu.center = morphBounds(*mesh).center();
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
    std::vector<const MorphMesh*> distinct;
    for (const MeshGpu& mesh : mMeshes) {
        distinct.push_back(mesh.mesh);
    }
    std::optional<MaterialResources> materials =
        MaterialResources::create(mContext, mCommands, distinct,
                                  mOptions.materials && mOptions.shading == Shading::Lit, error);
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
    bindings.push_back({MORPH_BINDING_EXTRA_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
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
            .buffer(instance.set, MORPH_BINDING_NEUTRAL, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    mesh.neutral.get())
            .buffer(instance.set, MORPH_BINDING_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    instance.morphed.get())
            .buffer(instance.set, MORPH_BINDING_EXTRA_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    instance.extras.get());
        mesh.targets->writeDescriptors(writer, instance.set, instance.weights);
    }
    writer.update(device);

    const VkDescriptorSetLayout setLayouts[] = {setLayout, mMaterials.setLayout()};
    mPipelineLayout =
        vk::createPipelineLayout(device, setLayouts, kPushStages, sizeof(MorphPushConstants));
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
    const VkDevice device = mContext.device();
    const uint32_t needed = neededPipelineVariants();
    const bool shadingView = mOptions.shading != Shading::Lit;
    if (mOptions.path == MorphPath::Vertex && shadingView) {
        // A view, not a measurement: no delta streams, so one binary serves every mesh. A
        // view ignores materials (MaterialResources drew them classic): both sides, no blend.
        mMorphPipelines[0][kBothSides] =
            createShadingPipeline(vk::spirvOf(morph_vert_shading_spv), false);
    } else if (mOptions.path == MorphPath::Vertex) {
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
            for (size_t p = 0; p < kPipelineVariantCount; ++p) {
                if ((needed >> p) & 1u) {
                    mMorphPipelines[variant][p] = createMorphPipeline(variant, false, p);
                }
            }
        }
    } else if (shadingView) {
        mMeshPipelines[kBothSides] =
            createShadingPipeline(vk::spirvOf(mesh_vert_shading_spv), true);
    } else {
        vk::ShaderModule vertex = vk::createShaderModule(device, vk::spirvOf(mesh_vert_spv));
        vk::ShaderModule fragment = vk::createShaderModule(device, vk::spirvOf(mesh_frag_spv));
        for (size_t p = 0; p < kPipelineVariantCount; ++p) {
            if ((needed >> p) & 1u) {
                vk::GraphicsPipelineDesc desc = vertexInputDesc();
                desc.vertexShader = vertex.get();
                setLitFragment(fragment.get(), desc);
                applyPipelineVariant(p, desc);
                mMeshPipelines[p] = vk::createGraphicsPipeline(device, desc);
            }
        }
    }
    if (mOptions.path == MorphPath::Compute) {
        vk::ShaderModule compute = vk::createShaderModule(device, vk::spirvOf(morph_comp_spv));
        mComputePipeline = vk::createComputePipeline(device, mPipelineLayout.get(), compute.get());
    }
}

void MorphRenderer::setLitFragment(VkShaderModule fragment, vk::GraphicsPipelineDesc& desc) const {
    desc.fragmentShader = fragment;
    desc.fragmentSpecialization = &mLitSpecialization;
}

vk::Pipeline MorphRenderer::createMorphPipeline(size_t streamVariant, bool capture,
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
    const VkBool32 captureOn = VK_TRUE;
    const VkSpecializationMapEntry entry{MORPH_SPEC_CAPTURE, 0, sizeof(captureOn)};
    const VkSpecializationInfo specialization{1, &entry, sizeof(captureOn), &captureOn};
    if (capture) {
        desc.vertexSpecialization = &specialization;
        desc.fragmentShader = VK_NULL_HANDLE;
        desc.fragmentSpecialization = nullptr;
        desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
        desc.rasterizerDiscard = true;
    }
    return vk::createGraphicsPipeline(device, desc);
}

vk::Pipeline MorphRenderer::createShadingPipeline(std::span<const uint32_t> vertexSpirv,
                                                  bool neutralStream) const {
    const VkDevice device = mContext.device();
    vk::ShaderModule vertex = vk::createShaderModule(device, vertexSpirv);
    vk::ShaderModule fragment = vk::createShaderModule(device, vk::spirvOf(shading_frag_spv));
    vk::GraphicsPipelineDesc desc = vertexInputDesc();
    desc.vertexShader = vertex.get();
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
    const VkBufferMemoryBarrier outputs[] = {
        vk::bufferBarrier(instance.morphed.get(), VK_ACCESS_SHADER_WRITE_BIT,
                          VK_ACCESS_SHADER_WRITE_BIT),
        vk::bufferBarrier(instance.extras.get(), VK_ACCESS_SHADER_WRITE_BIT,
                          VK_ACCESS_SHADER_WRITE_BIT)};
    vk::pipelineBarrier(cmd,
                        VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, outputs);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mComputePipeline.get());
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
    const InstanceFrame frame{weights, model};
    return renderFrame(std::span<const InstanceFrame>(&frame, 1));
}

void MorphRenderer::blendOnHost(const InstanceGpu& instance, std::span<const float> weights,
                                Vertex* out) const {
    const MeshGpu& mesh = mMeshes[instance.mesh];
    const size_t count = std::min<size_t>(weights.size(), mesh.mesh->targetCount());
    if (mOptions.path == MorphPath::Seed) {
        blendSeed(*mesh.mesh, weights.data(), count, out);
    } else {
        mesh.cpuMorph->blend(weights, out);
    }
    // The extra attributes through the reference itself (their cost is small beside the
    // positions'), into the buffer mesh.vert reads.
    blendExtraAttributes(*mesh.mesh, weights.data(), count,
                         static_cast<float*>(instance.extras.mapped()));
}

void MorphRenderer::warmPipelines() {
    // llvmpipe (lavapipe) compiles a fragment shader for the sampler state it is first drawn
    // with, at that draw: one triangle per pipeline and material run now keeps those compiles
    // out of the frames, whichever stream variant a later frame's weights pick. The next
    // frame clears what these draws leave.
    VkCommandBuffer cmd = mCommands.begin();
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
        const size_t streamVariants =
            mOptions.path == MorphPath::Vertex ? mMaxStreamVariant + 1 : 1;
        for (size_t streamVariant = 0; streamVariant < streamVariants; ++streamVariant) {
            VkBuffer buffers[1 + 8];
            VkDeviceSize offsets[1 + 8] = {};
            buffers[0] = mOptions.path == MorphPath::Compute ? instance.morphed.get()
                         : blendsOnHost()                    ? instance.cpuVertices.get()
                                                             : mesh.neutral.get();
            uint32_t streams =
                mOptions.path == MorphPath::Vertex ? kStreamVariants[streamVariant] : 0;
            for (uint32_t j = 0; j < streams; ++j) {
                buffers[1 + j] = mesh.targets->densePositions();
            }
            if (mOptions.path != MorphPath::Vertex && mOptions.shading != Shading::Lit) {
                buffers[1] = mesh.neutral.get();  // the shading views' neutral stream
                streams = 1;
            }
            vkCmdBindVertexBuffers(cmd, 0, 1 + streams, buffers, offsets);
            for (const MaterialDraw& draw : mMaterials.draws(m)) {
                for (const bool mirrored : {false, true}) {
                    if (!mirrored || draw.cullBack) {
                        MaterialDraw first = draw;
                        first.indexCount = 3;
                        recordDraw(cmd, streamVariant, mirrored, first, bound);
                    }
                }
            }
        }
    }
    vkCmdEndRenderPass(cmd);
    mCommands.submitAndWait();
}

size_t MorphRenderer::bindInstance(VkCommandBuffer cmd, size_t i, std::span<const float> weights) {
    const InstanceGpu& instance = mInstances[i];
    const MeshGpu& mesh = mMeshes[instance.mesh];
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mPipelineLayout.get(), 0, 1,
                            &instance.set, 0, nullptr);
    pushAll(cmd, mLastPush[i]);
    size_t streamVariant = 0;
    if (mOptions.path == MorphPath::Vertex) {
        streamVariant = bindMorphVertexBuffers(cmd, instance, weights);
    } else {
        const VkBuffer vertexBuffer = mOptions.path == MorphPath::Compute ? instance.morphed.get()
                                      : blendsOnHost() ? instance.cpuVertices.get()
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

void MorphRenderer::recordDraw(VkCommandBuffer cmd, size_t streamVariant, bool mirrored,
                               const MaterialDraw& draw, VkPipeline& bound) {
    size_t variant = kBothSides;
    if (draw.cullBack) {
        variant = mirrored ? kCullClockwiseFront : kCullCounterClockwiseFront;
    }
    variant += draw.blend ? size_t{kBlendOffset} : 0;
    const VkPipeline pipeline = mOptions.path == MorphPath::Vertex
                                    ? mMorphPipelines[streamVariant][variant].get()
                                    : mMeshPipelines[variant].get();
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
                recordDraw(cmd, streamVariant, mirrored, draws[d], bound);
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
        recordDraw(cmd, streamVariant, mirrored,
                   mMaterials.draws(mInstances[boundInstance].mesh)[blend.draw], bound);
    }
    vkCmdEndRenderPass(cmd);
    mTimestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, kDrawDone);

    mTarget.recordReadback(cmd);
    mCommands.submitAndWait();
    double ms[kFrameTimestampCount];
    if (mTimestamps.readMilliseconds(ms)) {
        if (mOptions.path == MorphPath::Compute) {
            mLastTimings.gpuMorphMs = ms[kMorphDone] - ms[kFrameStart];
        }
        mLastTimings.gpuDrawMs = ms[kDrawDone] - ms[kMorphDone];
    }

    mTarget.readback(image);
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
    vk::Buffer hostExtras =
        vk::createBuffer(mContext, instance.extras.sizeInBytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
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
        copyMorphedToHost(cmd, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_WRITE_BIT,
                          instance.extras, hostExtras);
    } else if (mOptions.path == MorphPath::Compute) {
        recordComputeMorph(cmd, instance, push);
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
