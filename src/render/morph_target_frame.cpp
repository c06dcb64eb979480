// What a frame binds and pushes for a MorphTargetBuffers store: its descriptor bindings and
// writes, the weight buffer, the active list and pushed weights (setWeights), the vertex path's
// delta streams and the model transform. The store itself is built in morph_target_buffers.cpp.
#include "render/morph_target_buffers.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <iterator>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace morph::render {

void setModelTransform(const glm::mat4& model, MorphPushConstants& push) {
    // glm is column-major: model[c][r]. The shader wants rows.
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(model)));
    for (int r = 0; r < 3; ++r) {
        push.modelRows[r] = glm::vec4(model[0][r], model[1][r], model[2][r], model[3][r]);
        push.normalRows[r] =
            glm::vec4(normalMatrix[0][r], normalMatrix[1][r], normalMatrix[2][r], 0.0f);
    }
}

void MorphTargetBuffers::appendLayoutBindings(VkShaderStageFlags stages,
                                              std::vector<VkDescriptorSetLayoutBinding>& bindings) {
    for (uint32_t binding :
         {MORPH_BINDING_DELTAS, MORPH_BINDING_DELTA_NORMALS, MORPH_BINDING_SPARSE_INDEX,
          MORPH_BINDING_SPARSE_POSITIONS, MORPH_BINDING_SPARSE_NORMALS, MORPH_BINDING_EXTRA_TABLE,
          MORPH_BINDING_EXTRA_NEUTRAL, MORPH_BINDING_EXTRA_DELTAS}) {
        bindings.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, stages, nullptr});
    }
    for (uint32_t view = 1; view < MORPH_MAX_DENSE_VIEWS; ++view) {
        for (uint32_t first : {MORPH_BINDING_DELTAS_MORE, MORPH_BINDING_DELTA_NORMALS_MORE}) {
            bindings.push_back(
                {first + view - 1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, stages, nullptr});
        }
    }
    bindings.push_back(
        {MORPH_BINDING_WEIGHTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, stages, nullptr});
    bindings.push_back(
        {MORPH_BINDING_WEIGHTS_OVERFLOW, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages, nullptr});
}

vk::Buffer MorphTargetBuffers::createWeightBuffer(const vk::Context& context) const {
    // The whole uniform block of the active list (the shader declares its full size).
    vk::Buffer buffer = vk::createBuffer(
        context, kActiveEntryBytes * (MORPH_MAX_ACTIVE_TARGETS + overflowEntries()),
        VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
        vk::MemoryKind::HostVisible);
    std::memset(buffer.mapped(), 0, buffer.sizeInBytes());
    return buffer;
}

void MorphTargetBuffers::writeDescriptors(vk::DescriptorWriter& writer, VkDescriptorSet set,
                                          const vk::Buffer& weights) const {
    // Views a mesh does not have point at its first: every binding needs a valid view.
    auto denseView = [](const std::vector<TexelBuffer>& views, uint32_t view) {
        return &views[view < views.size() ? view : 0];
    };
    for (uint32_t view = 1; view < MORPH_MAX_DENSE_VIEWS; ++view) {
        writer.texelView(set, MORPH_BINDING_DELTAS_MORE + view - 1,
                         VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                         denseView(mPositionViews, view)->view.get());
        writer.texelView(set, MORPH_BINDING_DELTA_NORMALS_MORE + view - 1,
                         VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                         denseView(mNormalViews, view)->view.get());
    }
    const struct {
        uint32_t binding;
        const TexelBuffer* texels;
    } texelBindings[] = {{MORPH_BINDING_DELTAS, &mPositionViews[0]},
                         {MORPH_BINDING_DELTA_NORMALS, &mNormalViews[0]},
                         {MORPH_BINDING_SPARSE_INDEX, &mSparseIndex},
                         {MORPH_BINDING_SPARSE_POSITIONS, &mSparsePositions},
                         {MORPH_BINDING_SPARSE_NORMALS, &mSparseNormals},
                         {MORPH_BINDING_EXTRA_TABLE, &mExtraTable},
                         {MORPH_BINDING_EXTRA_NEUTRAL, &mExtraNeutral},
                         {MORPH_BINDING_EXTRA_DELTAS, &mExtraDeltas}};
    static_assert(std::size(texelBindings) + 2 * (MORPH_MAX_DENSE_VIEWS - 1) ==
                  kTexelBufferBindings);
    for (const auto& texel : texelBindings) {
        writer.texelView(set, texel.binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                         texel.texels->view.get());
    }
    // One buffer, two views: the uniform block, then the overflow entries after it (16 KiB in,
    // a multiple of every device's storage-buffer offset alignment, at most 256).
    constexpr VkDeviceSize kBlockBytes = kActiveEntryBytes * MORPH_MAX_ACTIVE_TARGETS;
    writer.buffer(set, MORPH_BINDING_WEIGHTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, weights.get(), 0,
                  kBlockBytes);
    writer.buffer(set, MORPH_BINDING_WEIGHTS_OVERFLOW, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                  weights.get(), kBlockBytes, VK_WHOLE_SIZE);
}

void MorphTargetBuffers::setWeights(std::span<const float> weights, MorphPushConstants& push,
                                    const vk::Buffer& weightBuffer) const {
    const size_t count = std::min<size_t>(weights.size(), mTargetCount);
    push.vertexCount = mVertexCount;
    // The first weights are pushed in every mode: the shaders read them only when the mesh is
    // pushable, but --push-log reports them either way.
    push.pushedWeights = glm::vec4(0.0f);
    for (size_t k = 0; k < std::min<size_t>(count, kMaxPushedWeights); ++k) {
        push.pushedWeights[static_cast<glm::length_t>(k)] = weights[k];
    }
    push.pushedNormalMask = mPushedNormalMask;
    if (mPushable) {
        push.flags = mFlags;
        push.targetCount = mTargetCount;
        return;
    }
    // The active list: zero weights add nothing (the CPU reference skips them too), and neither
    // do targets that store nothing, so only the others are listed, in target order, and the
    // shader's loop runs over those alone.
    push.flags = mFlags | MORPH_FLAG_ACTIVE_LIST;
    uint32_t* entries = static_cast<uint32_t*>(weightBuffer.mapped());
    uint32_t active = 0;
    for (size_t k = 0; k < count; ++k) {
        const Slots& slots = mSlots[k];
        if (weights[k] == 0.0f ||
            (slots.position == MORPH_SLOT_NONE && slots.normal == MORPH_SLOT_NONE)) {
            continue;
        }
        uint32_t* entry = entries + kActiveEntryBytes / sizeof(uint32_t) * active;
        entry[0] = static_cast<uint32_t>(k);
        entry[1] = slots.position | (slots.normal << 16);
        std::memcpy(&entry[2], &weights[k], sizeof(float));
        std::memcpy(&entry[3], &weights[k], sizeof(float));
        ++active;
    }
    push.targetCount = active;
    constexpr uint32_t kEntryWords = kActiveEntryBytes / sizeof(uint32_t);
    if (storesScales()) {
        // Snorm16: term i's scales follow the terms, in entry active + i (layout.h).
        uint32_t* scales = entries + kEntryWords * active;
        for (size_t k = 0; k < count; ++k) {
            const Slots& slots = mSlots[k];
            if (weights[k] == 0.0f ||
                (slots.position == MORPH_SLOT_NONE && slots.normal == MORPH_SLOT_NONE)) {
                continue;
            }
            std::memcpy(&scales[0], &slots.positionScale, sizeof(float));
            std::memcpy(&scales[1], &slots.normalScale, sizeof(float));
            scales[2] = scales[3] = 0;
            scales += kEntryWords;
        }
    }
    if (mExtraValueCount == 0) {
        return;
    }
    // The extra terms, after the others: the plain weights of the targets that move an extra
    // attribute, in target order, then the end marker.
    uint32_t* extra = entries + kEntryWords * extraTermsStart(active);
    for (size_t k = 0; k < count; ++k) {
        if (weights[k] == 0.0f || !mMovesExtras[k]) {
            continue;
        }
        extra[0] = static_cast<uint32_t>(k);
        extra[1] = 0;
        std::memcpy(&extra[2], &weights[k], sizeof(float));
        extra[3] = 0;
        extra += kEntryWords;
    }
    extra[0] = MORPH_NO_TARGET;
}

uint32_t MorphTargetBuffers::leadingDenseTerms(std::span<const float> weights,
                                               std::span<VkBuffer> streamBuffers,
                                               std::span<VkDeviceSize> streamOffsets) const {
    const uint64_t slotBytes = uint64_t{mVertexCount} * mStreamStride;
    auto stream = [&](uint32_t leading, uint32_t slot) {
        if (!streamBuffers.empty()) {
            streamBuffers[leading] = mPositionViews[slot / mSlotsPerView].buffer.get();
        }
        streamOffsets[leading] = (slot % mSlotsPerView) * slotBytes;
    };
    const size_t count = std::min<size_t>(weights.size(), mTargetCount);
    uint32_t leading = 0;
    if (mPushable) {
        // Pushed terms are targets 0 .. K-1 in order, each dense at slot k. A zero weight adds
        // w * d = 0 through its stream where the texel loop would skip the term: the same value
        // (at most a -0 neutral coordinate turns +0, as the CPU reference's own + w * 0 does).
        for (uint32_t k = 0; k < mTargetCount && leading < streamOffsets.size(); ++k) {
            stream(leading++, k);
        }
        return leading;
    }
    // The active list's order: setWeights' loop, stopping at the first term without a dense
    // position slot.
    for (size_t k = 0; k < count && leading < streamOffsets.size(); ++k) {
        const Slots& slots = mSlots[k];
        if (weights[k] == 0.0f ||
            (slots.position == MORPH_SLOT_NONE && slots.normal == MORPH_SLOT_NONE)) {
            continue;
        }
        if (slots.position >= MORPH_SLOT_SPARSE) {
            break;
        }
        stream(leading++, slots.position);
    }
    return leading;
}

}  // namespace morph::render
