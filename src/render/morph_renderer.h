// Renders a MorphMesh offscreen and reads the frame back, through one of three morph paths that
// share every input and output, so tests and benchmarks compare like with like:
//   Vertex  - the vertex shader adds the weighted deltas (morph.vert)
//   Compute - a compute shader writes morphed vertices that a plain vertex shader draws
//   Cpu     - morph::CpuMorph (bit-exact with blendMorphTargets) every frame, then drawn
// A caller that measures (`vkmorph bench`) may give the Cpu path another host blend with the same
// contract (RendererOptions::hostBlend), or draw the neutral mesh with no morph at all
// (RendererOptions::morph), the floor every path adds to.
#pragma once

#include <array>
#include <iterator>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>

#include "core/camera.h"
#include "core/cpu_morph.h"
#include "core/image.h"
#include "core/mesh.h"
#include "core/tone_map.h"
#include "render/draw_options.h"
#include "render/material_resources.h"
#include "render/morph_target_buffers.h"
#include "render/offscreen_target.h"
#include "render/skin_buffers.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/image.h"
#include "vk/pipeline.h"
#include "vk/timestamp_queries.h"

namespace morph::render {

// What the last renderFrame cost, as the host and the device measured it. The GPU times come
// from timestamp queries and are nullopt where the queue has no timestamps.
struct FrameTimings {
    double hostMorphMs = 0.0;  // the host blend (Cpu); zero on the other paths
    // The compute dispatches (Compute only): from the frame's start to the end of the morph.
    std::optional<double> gpuMorphMs;
    // The render pass: every draw, and on the Vertex path the morph that runs inside it.
    std::optional<double> gpuDrawMs;
};

// A host blend with blendMorphTargets's contract (core/morph.h): out = neutral + sum_k w_k d_k
// for the first weightCount targets, every vertex.
using HostBlendFunction = void (*)(const MorphMesh& mesh, const float* weights, size_t weightCount,
                                   Vertex* out);

struct RendererOptions {
    uint32_t width = 512;
    uint32_t height = 512;
    MorphPath path = MorphPath::Vertex;
    // Up to 4x MSAA where the device offers it; off gives one sample per pixel.
    bool multisample = true;
    // How the GPU paths store each target (render/morph_target_buffers.h); Auto picks per target.
    TargetStorage targetStorage = TargetStorage::Auto;
    // Where alpha is below 1, the frame read back has straight (not premultiplied) alpha: see
    // unmixBackground.
    std::array<float, 4> background = kDefaultBackground;
    Shading shading = Shading::Lit;
    // Shading::Weights: the object-space displacement drawn at the top of the colour map (a
    // caller fixes it for a whole animation, e.g. largestDisplacement over its frames); 0 draws
    // every vertex at the bottom.
    float displacementScale = 0.0f;
    // Draw what the meshes' materials say (render/material_resources.h); false draws every mesh
    // in the classic single colour with both sides lit, as a mesh without materials is drawn.
    bool materials = true;
    // Shading::Lit only: the exposure (the linear colour times 2^exposureEv) and the operator
    // that maps it into [0, 1] (core/tone_map.h). ToneMap::None with 0 EV draws the clamped
    // colour. The shading views show data and are never tone mapped.
    ToneMap toneMap = ToneMap::Neutral;
    float exposureEv = 0.0f;
    // The Cpu path's per-frame blend: nullptr is CpuMorph (bit-exact with blendMorphTargets). A
    // caller that measures another host blend passes it here (bench's seed: morph::blendSeed),
    // and its vertices are uploaded and drawn as CpuMorph's are.
    HostBlendFunction hostBlend = nullptr;
    // false draws the neutral mesh with no morph on any path, the weights ignored: the floor a
    // morph adds to. Such a renderer has no morph to read back.
    bool morph = true;
};

// One drawn object per frame: which instance (see MorphRenderer::create), its weights (index k =
// target k; fewer than K means zero for the rest) and its object -> world transform. For an
// instance created with joints (create's jointCounts), `joints` holds its skin's joint matrices
// this frame, one per joint: the morphed vertices are skinned by them (core/skin.h) before
// `model` is applied.
struct InstanceFrame {
    std::span<const float> weights;
    glm::mat4 model{1.0f};
    std::span<const glm::mat4> joints;
};

// One instance's morph as a path computed it: the vertices, and every extra attribute
// (TANGENT, TEXCOORD_n, COLOR_n) at its morph::extraAttributeOffsets offset.
struct MorphedMesh {
    std::vector<Vertex> vertices;
    std::vector<float> extras;
};

class MorphRenderer {
public:
    // `instances` lists the meshes drawn each frame, in order; a mesh may appear more than once
    // (glTF nodes sharing a mesh) and is uploaded once. `context` and the meshes must outlive the
    // renderer. Fails with a clear message for sizes out of range or meshes the device cannot
    // hold. `jointCounts`, empty or one per instance, says how many joint matrices skin each
    // instance after its morph (0: none; a mesh without JOINTS_0 is never skinned).
    static std::unique_ptr<MorphRenderer> create(const vk::Context& context,
                                                 std::span<const MorphMesh* const> instances,
                                                 const RendererOptions& options, std::string* error,
                                                 std::span<const uint32_t> jointCounts = {});
    // One mesh, one instance.
    static std::unique_ptr<MorphRenderer> create(const vk::Context& context, const MorphMesh& mesh,
                                                 const RendererOptions& options,
                                                 std::string* error);
    ~MorphRenderer();
    MorphRenderer(const MorphRenderer&) = delete;
    MorphRenderer& operator=(const MorphRenderer&) = delete;

    void setCamera(const Camera& camera);

    // Whether meshes of this size fit the device's limits and memory, checked from the sizes
    // alone so a caller (bench) can ask before it builds the mesh. Assumes dense position-only
    // targets of `deltaBytes` per stored delta (core::storedDeltaBytes; 0 where no path stores
    // deltas on the device); create() checks the real mesh's layout exactly, with the same
    // wording. `jointCount` > 0: the mesh is skinned by that many joints, 4 influences a vertex.
    static bool checkDeviceLimits(const vk::Context& context, uint64_t vertexCount,
                                  uint64_t targetCount, uint32_t deltaBytes, std::string* error,
                                  uint64_t jointCount = 0);

    // One frame: morph every instance, draw them all, and read back the resolved RGBA8 image.
    // frames.size() must equal the instance count.
    Image renderFrame(std::span<const InstanceFrame> frames);
    // The same into `reuse`, whose storage is kept when the size matches: no allocation per
    // frame, for loops that measure.
    void renderFrame(std::span<const InstanceFrame> frames, Image& reuse);
    // The single-instance form.
    Image renderFrame(std::span<const float> weights, const glm::mat4& model);

    // The morphed vertices of one instance (object space, before its transform) as the selected
    // path computes them, read back from the device: the vertex path captures what its vertex
    // shader computed (the drawing binary with its capture constant on), the compute path reads
    // its output buffer, the CPU path blends into the vertex buffer it draws from and copies
    // that buffer back on the device. Fails if the vertex path's capture needs a feature the
    // device lacks. A skinned instance is skinned by `joints` (one per joint of its skin) after
    // the morph.
    std::optional<std::vector<Vertex>> readBackMorph(std::span<const float> weights,
                                                     std::string* error, size_t instance = 0,
                                                     std::span<const glm::mat4> joints = {});
    // The same with the morphed extra attributes, computed by the same path the same way:
    // in the shader that morphs the vertices (captured, or written by the compute pass), or by
    // morph::blendExtraAttributes on the CPU paths (and a skinned TANGENT by the skin).
    std::optional<MorphedMesh> readBackMorphed(std::span<const float> weights, std::string* error,
                                               size_t instance = 0,
                                               std::span<const glm::mat4> joints = {});

    // The push constants of the last renderFrame, one per instance: what the shaders received,
    // for --push-log and for tests that check the pushed transform and weights.
    const std::vector<MorphPushConstants>& lastPushConstants() const { return mLastPush; }

    const FrameTimings& lastFrameTimings() const { return mLastTimings; }
    bool hasTimestamps() const { return mTimestamps.supported(); }

    size_t instanceCount() const { return mInstances.size(); }
    MorphPath path() const { return mOptions.path; }
    VkSampleCountFlagBits samples() const { return mTarget.samples(); }
    // The images the frames are drawn into, for a presenter that blits the resolved colour.
    const OffscreenTarget& target() const { return mTarget; }

private:
    // Uploaded once per distinct mesh.
    struct MeshGpu {
        const MorphMesh* mesh = nullptr;
        vk::Buffer neutral;          // vertex buffer (vertex path), texel buffer (compute input)
        vk::BufferView neutralView;  // 12-byte texels, two per vertex (morph.comp)
        size_t shape = 0;            // into mShapes: the pipelines built for its store
        vk::Buffer indices;
        std::optional<MorphTargetBuffers> targets;
        std::unique_ptr<CpuMorph> cpuMorph;  // the Cpu path's per-frame blend
        glm::vec3 center{0.0f};    // of morphBounds: where an instance's blended runs sort by
        SkinInfluenceBuffer skin;  // JOINTS_n / WEIGHTS_n (a placeholder without them)
    };
    // Per drawn instance: what differs between two draws of one mesh within a frame.
    struct InstanceGpu {
        size_t mesh = 0;
        vk::Buffer weights;      // host visible; read when K > kMaxPushedWeights
        vk::Buffer morphed;      // compute output / vertex capture; vertex buffer of mesh.vert
        vk::Buffer cpuVertices;  // host-visible vertex buffer the Cpu path writes per frame
        vk::Buffer extras;       // morphed extra attributes (host visible on the Cpu path)
        // The Cpu path: the weights whose blend cpuVertices holds (K entries, sized at create),
        // once it holds one, so a frame rewrites only the tiles that change (CpuMorph::blendOver).
        std::vector<float> blendedWeights;
        bool blended = false;
        JointMatrixBuffer joints;  // this frame's joint matrices where a skin moves it
        bool skinned = false;
        // The Cpu path of a skinned instance: the morph before the skin, which blendOver diffs
        // against (cpuVertices then holds the skinned vertices, rewritten every frame).
        std::vector<Vertex> unskinned;
        VkDescriptorSet set = VK_NULL_HANDLE;  // freed with the pool
    };

    // The graphics pipeline variants a material run may need: which faces are culled (none;
    // back faces with counter-clockwise or with clockwise fronts, the latter for instances whose
    // transform mirrors) times opaque or alpha-blended.
    enum PipelineVariant : size_t {
        kBothSides,
        kCullCounterClockwiseFront,
        kCullClockwiseFront,
        kBlendOffset = 3,
        kPipelineVariantCount = 6
    };
    // A blended run waiting for the back-to-front pass: its instance's view depth.
    struct BlendDraw {
        float depth = 0.0f;
        uint32_t instance = 0;
        uint32_t draw = 0;  // into the mesh's MaterialResources::draws
    };

    MorphRenderer(const vk::Context& context, const RendererOptions& options);
    bool init(std::span<const MorphMesh* const> instances, std::span<const uint32_t> jointCounts,
              std::string* error);
    // init's steps: the options and meshes against the device's limits; what every buffer but
    // the delta stores takes of the device-local heap; a distinct mesh's buffers (its delta
    // store checked against plannedBytes, which it then adds to); one instance's buffers.
    bool checkCanDraw(std::span<const MorphMesh* const> instances,
                      std::span<const uint32_t> jointCounts, std::string* error) const;
    uint64_t otherDeviceBytes(std::span<const MorphMesh* const> instances,
                              std::span<const uint32_t> jointCounts) const;
    bool createMesh(const MorphMesh& mesh, uint64_t& plannedBytes, std::string* error);
    void createInstance(const MorphMesh& mesh, size_t meshIndex, uint32_t jointCount);
    void createDescriptors();
    void createPipelines();
    void warmPipelines();
    // The neutral vertex buffer's bindings and the pass state every graphics pipeline shares.
    vk::GraphicsPipelineDesc vertexInputDesc() const;
    // A shading view's pipeline (shading.frag): `vertexSpirv` is a *_shading vertex shader;
    // `neutralStream` adds the neutral vertices as binding 1 (mesh.vert's inNeutralPosition);
    // `pipelineVariant` says which faces it culls (never blended).
    vk::Pipeline createShadingPipeline(size_t shape, std::span<const uint32_t> vertexSpirv,
                                       bool neutralStream, size_t pipelineVariant) const;
    vk::Pipeline createMorphPipeline(size_t shape, size_t streamVariant, bool capture,
                                     size_t pipelineVariant = kBothSides) const;
    // mesh.frag's and its tone map constants (MORPH_SPEC_TONE_MAP, MORPH_SPEC_EXPOSURE) on a desc;
    // the desc points into mLitConstants.
    void setLitFragment(VkShaderModule fragment, vk::GraphicsPipelineDesc& desc) const;
    void createShapePipelines(size_t shape, uint32_t needed);
    // Sets the culling and blending state of `variant` on a desc.
    static void applyPipelineVariant(size_t variant, vk::GraphicsPipelineDesc& desc);
    // Which variants the meshes' runs use, as a bit mask.
    uint32_t neededPipelineVariants() const;
    // Binds instance i's set 0, push constants and vertex and index buffers; returns the
    // vertex path's stream variant (0 on the other paths).
    size_t bindInstance(VkCommandBuffer cmd, size_t i, std::span<const float> weights);
    // Records one material run of a mesh of store shape `shape`, binding its pipeline and set 1
    // as needed.
    void recordDraw(VkCommandBuffer cmd, size_t shape, size_t streamVariant, bool mirrored,
                    const MaterialDraw& draw, VkPipeline& bound);
    // Binds the vertex path's vertex buffers for one instance (the neutral vertices, then one
    // stream per leading dense term) and returns the stream variant they fit.
    size_t bindMorphVertexBuffers(VkCommandBuffer cmd, const InstanceGpu& instance,
                                  std::span<const float> weights) const;
    MorphPushConstants pushConstants(const InstanceGpu& instance, std::span<const float> weights,
                                     const glm::mat4& model) const;
    void recordComputeMorph(VkCommandBuffer cmd, const InstanceGpu& instance,
                            std::span<const float> weights, const MorphPushConstants& push);
    void pushAll(VkCommandBuffer cmd, const MorphPushConstants& push);
    void beginRenderPass(VkCommandBuffer cmd);
    void copyMorphedToHost(VkCommandBuffer cmd, VkPipelineStageFlags writerStage,
                           VkAccessFlags writerAccess, const vk::Buffer& source,
                           const vk::Buffer& destination);
    // Where this renderer morphs: in the vertex shader, in a compute pass, or on the host; none
    // of them when it draws without a morph (RendererOptions::morph).
    bool morphsInVertexShader() const {
        return mOptions.morph && mOptions.path == MorphPath::Vertex;
    }
    bool morphsInCompute() const { return mOptions.morph && mOptions.path == MorphPath::Compute; }
    bool blendsOnHost() const { return mOptions.morph && mOptions.path == MorphPath::Cpu; }
    // Blends into the instance's cpuVertices (and extras), which only these blends write, and
    // skins the result by `joints` where a skin moves the instance.
    void blendOnHost(InstanceGpu& instance, std::span<const float> weights,
                     std::span<const glm::mat4> joints);
    // Writes a skinned instance's joint matrices for the next submission.
    void writeJoints(const InstanceGpu& instance, std::span<const glm::mat4> joints) const;
    // Sets every specialization constant of pipeline shape `shape` (the store's and the skin's).
    void specializeShape(size_t shape, vk::SpecializationConstants& constants) const;
    const MorphMesh& meshOf(const InstanceGpu& instance) const {
        return *mMeshes[instance.mesh].mesh;
    }

    const vk::Context& mContext;
    RendererOptions mOptions;
    // mesh.frag's specialization data, from mOptions' tone map and exposure.
    struct LitConstants {
        uint32_t toneMap = 0;
        float exposureScale = 1.0f;
    } mLitConstants;
    std::array<VkSpecializationMapEntry, 2> mLitEntries{};
    VkSpecializationInfo mLitSpecialization{};
    std::vector<MorphPushConstants> mLastPush;
    FrameTimings mLastTimings;

    vk::CommandRunner mCommands;
    std::vector<MeshGpu> mMeshes;
    std::vector<InstanceGpu> mInstances;
    vk::Buffer mCamera;  // host-visible uniform
    OffscreenTarget mTarget;

    MaterialResources mMaterials;
    std::vector<BlendDraw> mBlendDraws;  // reserved for every blended run: no per-frame growth
    glm::mat4 mView{1.0f};               // the camera's, for the blended runs' depth order
    vk::DescriptorSetLayout mSetLayout;
    vk::DescriptorPool mDescriptorPool;
    vk::PipelineLayout mPipelineLayout;
    // The vertex path's pipelines, one per delta-stream count of kStreamVariants (morph.vert):
    // a draw uses the largest that its leading dense terms fill. Drawing ones are built at
    // create() for every count the meshes can use; capture ones (morph.vert with its capture
    // constant on, rasterizer discard, for read-back) on first use. The compute path likewise
    // has one pipeline per count of straight-line leading terms (morph.comp).
    static constexpr uint32_t kStreamVariants[] = {0, 1, 2, 4, 8};
    static constexpr size_t kStreamVariantCount = std::size(kStreamVariants);
    // Every pipeline is built per store shape (MorphTargetBuffers::shape) and skin set count,
    // the specialization its meshes' shaders need; meshes of one shape share them.
    struct ShapePipelines {
        StoreShape shape;
        uint32_t skinSets = 0;    // MORPH_SPEC_SKIN_SETS: the meshes' JOINTS_n sets
        uint32_t maxTargets = 0;  // over the meshes of this shape
        // Indexed [stream variant][pipeline variant]; only the variants the runs need are built.
        std::array<std::array<vk::Pipeline, kPipelineVariantCount>, kStreamVariantCount> morph;
        std::array<vk::Pipeline, kStreamVariantCount> capture;
        // mesh.vert + mesh.frag, by pipeline variant.
        std::array<vk::Pipeline, kPipelineVariantCount> mesh;
        std::array<vk::Pipeline, kStreamVariantCount> compute;  // by leading-term variant
        size_t maxComputeVariant = 0;
    };
    std::vector<ShapePipelines> mShapes;
    size_t mMaxStreamVariant = 0;  // index into kStreamVariants
    VkFormat mStreamFormat = VK_FORMAT_UNDEFINED;
    uint32_t mStreamStride = 0;
    vk::TimestampQueries mTimestamps;  // frame start, morph done, render pass done
};

}  // namespace morph::render
