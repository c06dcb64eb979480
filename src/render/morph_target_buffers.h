// The GPU side of a MorphMesh's targets: the difference vectors in uniform texel buffers, plus
// the weights of one drawn instance (push constants for small K, an active-target list for
// larger K). This type is the one place on the C++ side that knows the delta layout and binding
// scheme (shaders/shared/morph_targets.glsl is the other), so a faster scheme can replace it
// without the renderer or the tests noticing.
//
// Each target is stored the cheapest way its data allows:
//   - dense: one delta per vertex, target-major, in the mesh's DeltaFormat;
//   - sparse: only the vertices it moves, in per-vertex entry lists (chosen when a target moves
//     at most kSparseDensity of the vertices, so its cost follows its non-zero deltas);
//   - normal deltas only for targets that move normals (glTF POSITION-only targets do not);
//   - nothing at all for a target that moves nothing.
// A target held sparse on the host (MorphTarget::sparse) is read entry by entry into either
// layout, never densified on the host: its cost at load follows its entries, not N.
// The mesh's extra attributes (TANGENT, TEXCOORD_n, COLOR_n) live in the same store: their
// neutral values in one f32 array, each (target, attribute) pair that moves something as one
// dense f32 block of one delta array, found through the extra table (shaders/shared/layout.h),
// and their weights in the same push constants or active list as the positions'. They stay f32
// whatever the DeltaFormat (which quantizes position and normal deltas).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "render/gpu_layout.h"
#include "render/store_limits.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/descriptor_writer.h"
#include "vk/pipeline.h"

namespace morph::render {

// How targets are stored: by their density (the default), or all one way (tests and benchmarks
// compare the two layouts on the same mesh).
enum class TargetStorage { Auto, Dense, Sparse };

// A target that moves at most this fraction of the vertices is stored sparse under Auto: its
// entries (a target index and a delta each) then cost less than the dense array's N deltas even
// with the per-vertex list heads that all sparse targets share.
inline constexpr double kSparseDensity = 0.25;

// The texel format a dense delta of `format` is stored in, and its 32-bit words: RGB32_UINT (3)
// for f32 (RGBA32_UINT, 4, where the device lacks RGB32 texel buffers), RG32_UINT (2) for the
// 16-bit formats. morph_targets.glsl's decodeDelta reads them back.
struct DenseTexel {
    VkFormat format = VK_FORMAT_R32G32B32_UINT;
    uint32_t words = 3;
};
DenseTexel denseTexelFormat(const vk::Context& context, DeltaFormat format);
// morph.comp reads the neutral vertices as RGB32 texels where the device offers them as
// uniform texel buffers (optional in Vulkan), else one word per texel: 3 or 1.
uint32_t neutralTexelWords(const vk::Context& context);

// What the shaders are specialized for (layout.h, MORPH_SPEC_*): pipelines are built per shape,
// so a mesh's draws run only the code its store needs.
struct StoreShape {
    uint32_t deltaFormat = MORPH_DELTA_F32;
    bool activeList = true;
    bool sparse = false;
    bool denseNormals = false;
    bool extras = false;
    uint32_t denseViews = 1;
    uint32_t slotsPerView = MORPH_SLOT_NONE;
    bool operator==(const StoreShape&) const = default;
    // Sets the store's MORPH_SPEC_* constants (DELTA_FORMAT to SLOTS_PER_VIEW).
    void specialize(vk::SpecializationConstants& constants) const;
};

class MorphTargetBuffers {
public:
    // Uploads the deltas of `mesh` (device-local where the device has it), in the mesh's
    // DeltaFormat, the dense ones split into as many views as the device's limits require
    // (splitDenseSlots). Fails with a clear message, before allocating, if they exceed the
    // device's memory or the views the shaders have, or if an extra attribute is malformed
    // (components outside 1..4, arrays of the wrong size). With `uploadDeltas` false (paths that
    // morph on the CPU) only the weights' side and the extra table are set up: the same push
    // constants, no delta memory. `otherDeviceBytes`: what the caller's other buffers take of
    // the same heap (the renderer counts them all before it allocates any); 0 counts the
    // neutral vertices alone.
    static std::optional<MorphTargetBuffers> create(const vk::Context& context,
                                                    vk::CommandRunner& commands,
                                                    const MorphMesh& mesh, TargetStorage storage,
                                                    std::string* error, bool uploadDeltas = true,
                                                    uint64_t otherDeviceBytes = 0);

    // The descriptor bindings this scheme reads, for the stages given, and how many of each
    // descriptor type one set holds (for pool sizes).
    static void appendLayoutBindings(VkShaderStageFlags stages,
                                     std::vector<VkDescriptorSetLayoutBinding>& bindings);
    static constexpr uint32_t kTexelBufferBindings = 8 + 2 * (MORPH_MAX_DENSE_VIEWS - 1);
    static constexpr uint32_t kStorageBufferBindings = 1;
    static constexpr uint32_t kActiveEntryBytes = 16;  // one uvec4

    // A host-visible buffer for one instance's active list. Each drawn instance has its own, so
    // two instances of one mesh can differ in one frame.
    vk::Buffer createWeightBuffer(const vk::Context& context) const;

    // Adds the writes that point `set`'s delta and weight bindings at this mesh's deltas and
    // `weights`.
    void writeDescriptors(vk::DescriptorWriter& writer, VkDescriptorSet set,
                          const vk::Buffer& weights) const;

    // Puts the weights where the shaders look for them: push constants for up to
    // kMaxPushedWeights dense f32/f16 targets; otherwise the active list (the targets with a
    // nonzero weight, with their slots and scaled weights) in `weightBuffer`, so a change of
    // weights never touches a pipeline and zero-weight targets cost nothing. O(K), touches no
    // vertex. weights.size() may be below the target count (missing ones are zero). Call only
    // while no submitted work reads `weightBuffer`.
    void setWeights(std::span<const float> weights, MorphPushConstants& push,
                    const vk::Buffer& weightBuffer) const;

    // Delta streams (morph.vert) and straight-line terms (morph.comp): how many of the terms
    // that setWeights put first have dense position deltas, up to streamOffsets.size(), and for
    // each the buffer and byte offset of its slot, where the vertex path binds it as a vertex
    // attribute stream. streamBuffers may be empty (the count alone).
    uint32_t leadingDenseTerms(std::span<const float> weights, std::span<VkBuffer> streamBuffers,
                               std::span<VkDeviceSize> streamOffsets) const;
    // The vertex-attribute format that decodes one stored position delta exactly, and its
    // stride; VK_FORMAT_UNDEFINED where the device cannot fetch it as a vertex attribute.
    VkFormat streamFormat() const { return mStreamFormat; }
    uint32_t streamStride() const { return mStreamStride; }

    StoreShape shape() const { return mShape; }
    uint32_t densePositionViews() const { return static_cast<uint32_t>(mPositionViews.size()); }
    uint32_t targetCount() const { return mTargetCount; }
    uint32_t vertexCount() const { return mVertexCount; }
    // How target k ended up stored, and the device bytes of all delta storage.
    bool isSparse(uint32_t target) const { return mSlots[target].position == MORPH_SLOT_SPARSE; }
    bool hasNormalDeltas(uint32_t target) const { return mSlots[target].normal != MORPH_SLOT_NONE; }
    uint64_t deltaBytes() const { return mDeltaBytes; }
    // The floats of the morphed extra attributes (core's extraAttributeOffsets total), and
    // whether target k stores deltas of any of them.
    uint64_t extraValueCount() const { return mExtraValueCount; }
    bool movesExtras(uint32_t target) const { return mMovesExtras[target]; }

private:
    bool storesScales() const {
        return (mFlags >> MORPH_FLAG_FORMAT_SHIFT & MORPH_FLAG_FORMAT_MASK) == MORPH_DELTA_SNORM16;
    }
    // Where the extra terms start in an active list of `terms` position/normal terms.
    uint32_t extraTermsStart(uint32_t terms) const { return storesScales() ? 2 * terms : terms; }
    // The most active-list entries one frame can write: the position/normal terms, their
    // scales for snorm16, then with extra attributes their terms and the end marker.
    uint32_t activeListCapacity() const {
        return extraTermsStart(mTargetCount) + (mExtraValueCount != 0 ? mTargetCount + 1 : 0);
    }
    // Active-list entries beyond the uniform block (at least one: the view must not be empty).
    uint32_t overflowEntries() const {
        return activeListCapacity() > MORPH_MAX_ACTIVE_TARGETS
                   ? activeListCapacity() - MORPH_MAX_ACTIVE_TARGETS
                   : 1;
    }

    struct Slots {
        uint32_t position = MORPH_SLOT_NONE;  // dense slot, MORPH_SLOT_SPARSE or MORPH_SLOT_NONE
        uint32_t normal = MORPH_SLOT_NONE;
        float positionScale = 1.0f;  // what a decoded code is multiplied by (snorm16's scale)
        float normalScale = 1.0f;
    };
    struct TexelBuffer {
        vk::Buffer buffer;
        vk::BufferView view;
    };

    // create()'s steps over one plan (morph_target_buffers.cpp), in order: each target's
    // storage and the extra attributes' layout; the device's limits and memory against what
    // that needs (before anything is allocated); then the dense deltas, the sparse entries and
    // the extra attributes, packed and uploaded.
    struct Plan;
    bool planStorage(Plan& plan, TargetStorage storage, std::string* error);
    bool checkDeviceFits(const vk::Context& context, Plan& plan, std::string* error);
    void uploadDense(const vk::Context& context, vk::CommandRunner& commands, const Plan& plan);
    void uploadSparse(const vk::Context& context, vk::CommandRunner& commands, const Plan& plan);
    void uploadExtras(const vk::Context& context, vk::CommandRunner& commands, Plan& plan);
    std::vector<uint32_t> packDense(const Plan& plan, uint32_t firstSlot, uint32_t endSlot,
                                    uint32_t Slots::*slotOf, glm::vec3 VertexDelta::*delta,
                                    float MorphTarget::*scale) const;
    // Uploads `words` (then freed) as a texel buffer with its view.
    static TexelBuffer upload(const vk::Context& context, vk::CommandRunner& commands,
                              std::vector<uint32_t>& words, VkFormat format, uint32_t texelWords,
                              VkBufferUsageFlags extraUsage = 0);

    uint32_t mTargetCount = 0;
    uint32_t mVertexCount = 0;
    std::vector<Slots> mSlots;
    uint32_t mFlags = 0;  // format and sparse bits of MorphPushConstants::flags
    bool mPushable = false;
    StoreShape mShape;
    uint32_t mPushedNormalMask = 0;
    uint64_t mDeltaBytes = 0;
    VkFormat mStreamFormat = VK_FORMAT_UNDEFINED;
    uint32_t mStreamStride = 0;
    uint32_t mSlotsPerView = 1;
    std::vector<TexelBuffer> mPositionViews;  // at least one (a one-texel view when empty)
    std::vector<TexelBuffer> mNormalViews;
    TexelBuffer mSparseIndex;
    TexelBuffer mSparsePositions;
    TexelBuffer mSparseNormals;
    uint64_t mExtraValueCount = 0;
    std::vector<bool> mMovesExtras;  // per target
    TexelBuffer mExtraTable;
    TexelBuffer mExtraNeutral;
    TexelBuffer mExtraDeltas;
};

// A planted bug for the tests that prove the image checks see small geometry errors: while the
// count is not zero, every MorphTargetBuffers created uploads zero deltas for the first `count`
// vertices, so the GPU paths leave them unmorphed while the CPU path (which blends the MorphMesh
// itself) stays right. Zero, the default, uploads the deltas as they are.
void setUnmorphedVerticesForTests(uint32_t count);

}  // namespace morph::render
