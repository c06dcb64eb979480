#include "render/morph_target_buffers.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>

#include <glm/gtc/packing.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "core/delta_format.h"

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

namespace {

// One stored delta as raw texel words. f32: three floats' bits in an RGB32 texel (RGBA32 where
// the device lacks RGB32 texel buffers). The 16-bit formats: xy in the first word, z in the
// second, in an RG32 texel. morph_targets.glsl's decodeDelta reads them back.
struct TexelEncoding {
    VkFormat format = VK_FORMAT_R32G32B32_UINT;
    uint32_t words = 3;  // 32-bit words per texel
    DeltaFormat deltaFormat = DeltaFormat::F32;

    void encode(const glm::vec3& delta, float scale, uint32_t* out) const {
        switch (deltaFormat) {
            case DeltaFormat::F32:
                std::memcpy(out, &delta, sizeof(glm::vec3));
                if (words == 4) {
                    out[3] = 0;
                }
                return;
            case DeltaFormat::F16:
                out[0] = glm::packHalf1x16(delta.x) | (uint32_t{glm::packHalf1x16(delta.y)} << 16);
                out[1] = glm::packHalf1x16(delta.z);
                return;
            case DeltaFormat::Snorm16: {
                // The deltas are decoded values already (quantizeDeltas): delta / scale is the
                // exact code, as the scale is a power of two.
                auto code = [scale](float value) {
                    const float c = scale == 0.0f ? 0.0f : value / scale;
                    return static_cast<uint32_t>(static_cast<uint16_t>(static_cast<int16_t>(c)));
                };
                out[0] = code(delta.x) | (code(delta.y) << 16);
                out[1] = code(delta.z);
                return;
            }
        }
    }
};

bool supportsUniformTexels(const vk::Context& context, VkFormat format) {
    VkFormatProperties properties;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), format, &properties);
    return (properties.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT) != 0;
}

TexelEncoding encodingFor(const vk::Context& context, DeltaFormat format) {
    TexelEncoding encoding;
    encoding.deltaFormat = format;
    if (format != DeltaFormat::F32) {
        encoding.format = VK_FORMAT_R32G32_UINT;  // a format every device offers for texel buffers
        encoding.words = 2;
    } else if (!supportsUniformTexels(context, VK_FORMAT_R32G32B32_UINT)) {
        encoding.format = VK_FORMAT_R32G32B32A32_UINT;
        encoding.words = 4;
    }
    return encoding;
}

bool isZero(const glm::vec3& v) {
    return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

}  // namespace

std::optional<MorphTargetBuffers> MorphTargetBuffers::create(
    const vk::Context& context, vk::CommandRunner& commands, const MorphMesh& mesh,
    TargetStorage storage, std::string* error, bool uploadDeltas) {
    MorphTargetBuffers result;
    const uint32_t vertexCount = mesh.vertexCount();
    const uint32_t targetCount = mesh.targetCount();
    result.mTargetCount = targetCount;
    result.mVertexCount = vertexCount;
    const uint32_t unmorphed = std::min(gUnmorphedVerticesForTests.load(), vertexCount);
    // The vertices a target moves (position or normal): what a sparse target stores.
    auto moves = [&](const MorphTarget& target, uint32_t v) {
        return v >= unmorphed &&
               !(isZero(target.deltas[v].position) && isZero(target.deltas[v].normal));
    };

    // Decide each target's storage and count what it needs, before allocating anything.
    const TexelEncoding encoding = encodingFor(context, mesh.deltaFormat);
    const bool snorm = mesh.deltaFormat == DeltaFormat::Snorm16;
    uint32_t densePositionSlots = 0;
    uint32_t denseNormalSlots = 0;
    uint64_t sparseEntries = 0;
    bool sparseNormals = false;
    result.mSlots.resize(targetCount);
    for (uint32_t k = 0; k < targetCount; ++k) {
        const MorphTarget& target = mesh.targets[k];
        uint64_t moved = 0;
        bool movesPositions = false;
        bool movesNormals = false;
        for (uint32_t v = 0; v < vertexCount; ++v) {
            if (moves(target, v)) {
                ++moved;
                movesPositions = movesPositions || !isZero(target.deltas[v].position);
                movesNormals = movesNormals || !isZero(target.deltas[v].normal);
            }
        }
        Slots& slots = result.mSlots[k];
        slots.positionScale = snorm ? target.positionScale : 1.0f;
        slots.normalScale = snorm ? target.normalScale : 1.0f;
        if (moved == 0) {
            continue;  // a target that moves nothing stores nothing and is never visited
        }
        const bool sparse =
            storage == TargetStorage::Sparse ||
            (storage == TargetStorage::Auto &&
             static_cast<double>(moved) <= kSparseDensity * static_cast<double>(vertexCount));
        if (sparse) {
            slots.position = MORPH_SLOT_SPARSE;
            slots.normal = movesNormals ? MORPH_SLOT_SPARSE : MORPH_SLOT_NONE;
            sparseEntries += moved;
            sparseNormals = sparseNormals || movesNormals;
            continue;
        }
        slots.position = movesPositions || !movesNormals ? densePositionSlots++ : MORPH_SLOT_NONE;
        slots.normal = movesNormals ? denseNormalSlots++ : MORPH_SLOT_NONE;
    }
    // Targets are named by 16-bit slots in the active list and by a 32-bit index the sparse
    // cursor compares with its end marker; the paths that morph on the CPU need neither.
    if (uploadDeltas && targetCount >= MORPH_SLOT_SPARSE) {
        *error = "a mesh has " + std::to_string(targetCount) + " morph targets, more than the " +
                 std::to_string(MORPH_SLOT_SPARSE - 1) +
                 " the GPU paths can name (16-bit slots in the active list)";
        return std::nullopt;
    }

    const uint64_t texelBytes = uint64_t{encoding.words} * 4;
    uint64_t densePositionTexels = uint64_t{densePositionSlots} * vertexCount;
    uint64_t denseNormalTexels = uint64_t{denseNormalSlots} * vertexCount;
    uint64_t sparseIndexTexels = sparseEntries == 0 ? 0 : vertexCount + 1 + sparseEntries;
    uint64_t sparseNormalTexels = sparseNormals ? sparseEntries : 0;
    // Capped at 2^31 - 1: the shaders address texels with a signed int.
    const uint64_t maxTexels =
        std::min<uint64_t>(context.properties().limits.maxTexelBufferElements, uint64_t{INT32_MAX});
    const struct {
        const char* what;
        uint64_t texels;
    } views[] = {{"dense position deltas", densePositionTexels},
                 {"dense normal deltas", denseNormalTexels},
                 {"sparse delta entries", sparseIndexTexels}};
    for (const auto& view : views) {
        if (uploadDeltas && view.texels > maxTexels) {
            *error = std::to_string(view.texels) + " texels of " + view.what + " (" +
                     std::to_string(vertexCount) + " vertices, " + std::to_string(targetCount) +
                     " targets) exceed the " + std::to_string(maxTexels) +
                     "-texel buffer limit of " + context.gpu().name;
            return std::nullopt;
        }
    }
    result.mDeltaBytes =
        (densePositionTexels + denseNormalTexels + sparseEntries + sparseNormalTexels) *
            texelBytes +
        sparseIndexTexels * 4;
    const uint64_t neutralBytes = uint64_t{vertexCount} * sizeof(Vertex);
    const VkDeviceSize heapBytes = vk::largestDeviceLocalHeap(context);
    if (!uploadDeltas) {
        result.mDeltaBytes = 0;
        densePositionTexels = denseNormalTexels = sparseEntries = sparseNormalTexels = 0;
        sparseIndexTexels = 0;
    } else if (heapBytes != 0 && result.mDeltaBytes + neutralBytes > heapBytes) {
        *error = std::to_string(targetCount) + " targets x " + std::to_string(vertexCount) +
                 " vertices need " + std::to_string(result.mDeltaBytes + neutralBytes) +
                 " bytes of device memory, more than the " + std::to_string(heapBytes) +
                 " bytes of " + context.gpu().name;
        return std::nullopt;
    }

    // Pack and upload. Empty parts get one zero texel: every binding needs a valid view.
    const VkDevice device = context.device();
    auto upload = [&](std::vector<uint32_t>& words, VkFormat format, uint32_t texelWords,
                      VkBufferUsageFlags extraUsage = 0) {
        if (words.empty()) {
            words.assign(texelWords, 0u);
        }
        TexelBuffer texels;
        texels.buffer = vk::createBufferWithData(
            context, commands, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | extraUsage, words.data(),
            words.size() * sizeof(uint32_t));
        texels.view = vk::createBufferView(device, texels.buffer, format);
        std::vector<uint32_t>().swap(words);  // one packed copy in host memory at a time
        return texels;
    };
    const uint32_t words = encoding.words;
    // One attribute's dense slots, target-major; the planted unmorphed vertices stay zero.
    auto packDense = [&](uint64_t texels, uint32_t Slots::*slotOf, glm::vec3 VertexDelta::*delta,
                         float MorphTarget::*scale) {
        std::vector<uint32_t> packed(texels * words);
        for (uint32_t k = 0; k < targetCount; ++k) {
            const uint32_t slot = result.mSlots[k].*slotOf;
            if (!uploadDeltas || slot >= MORPH_SLOT_SPARSE) {
                continue;
            }
            const MorphTarget& target = mesh.targets[k];
            uint32_t* out = packed.data() + uint64_t{slot} * vertexCount * words;
            for (uint32_t v = unmorphed; v < vertexCount; ++v) {
                encoding.encode(target.deltas[v].*delta, target.*scale, out + uint64_t{v} * words);
            }
        }
        return packed;
    };
    std::vector<uint32_t> packed = packDense(densePositionTexels, &Slots::position,
                                             &VertexDelta::position, &MorphTarget::positionScale);
    // Also a vertex buffer: the vertex path's delta streams read it as attributes.
    result.mDensePositions =
        upload(packed, encoding.format, words, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    const VkFormat streamFormats[] = {VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                      VK_FORMAT_R16G16B16A16_SSCALED};
    const VkFormat streamFormat = streamFormats[static_cast<int>(mesh.deltaFormat)];
    VkFormatProperties streamProperties;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), streamFormat, &streamProperties);
    if (streamProperties.bufferFeatures & VK_FORMAT_FEATURE_VERTEX_BUFFER_BIT) {
        result.mStreamFormat = streamFormat;
        result.mStreamStride = words * 4;
    }
    packed = packDense(denseNormalTexels, &Slots::normal, &VertexDelta::normal,
                       &MorphTarget::normalScale);
    result.mDenseNormals = upload(packed, encoding.format, words);

    // Sparse entries, vertex by vertex, targets in increasing order within a vertex.
    std::vector<uint32_t> index;
    std::vector<uint32_t> positions;
    std::vector<uint32_t> normals;
    if (sparseEntries != 0 && uploadDeltas) {
        index.reserve(sparseIndexTexels);
        positions.resize(sparseEntries * words);
        normals.resize(sparseNormalTexels * words);
        index.resize(vertexCount + 1);
        uint64_t entry = 0;
        for (uint32_t v = 0; v < vertexCount; ++v) {
            index[v] = static_cast<uint32_t>(entry);
            for (uint32_t k = 0; k < targetCount; ++k) {
                const MorphTarget& target = mesh.targets[k];
                if (result.mSlots[k].position != MORPH_SLOT_SPARSE || !moves(target, v)) {
                    continue;
                }
                index.push_back(k);
                encoding.encode(target.deltas[v].position, target.positionScale,
                                positions.data() + entry * words);
                if (sparseNormals) {
                    encoding.encode(target.deltas[v].normal, target.normalScale,
                                    normals.data() + entry * words);
                }
                ++entry;
            }
        }
        index[vertexCount] = static_cast<uint32_t>(entry);
        result.mFlags |= MORPH_FLAG_SPARSE;
    }
    result.mSparseIndex = upload(index, VK_FORMAT_R32_UINT, 1);
    result.mSparsePositions = upload(positions, encoding.format, words);
    result.mSparseNormals = upload(normals, encoding.format, words);

    result.mFlags |= static_cast<uint32_t>(mesh.deltaFormat) << MORPH_FLAG_FORMAT_SHIFT;
    // Pushed weights need slot k == target k and one weight for positions and normals alike.
    result.mPushable = targetCount <= kMaxPushedWeights && !snorm;
    for (uint32_t k = 0; k < targetCount; ++k) {
        result.mPushable = result.mPushable && result.mSlots[k].position == k;
    }
    for (uint32_t k = 0; k < std::min(targetCount, kMaxPushedWeights); ++k) {
        if (result.mSlots[k].normal != MORPH_SLOT_NONE) {
            result.mPushedNormalMask |= 1u << k;
        }
    }
    return result;
}

void MorphTargetBuffers::appendLayoutBindings(VkShaderStageFlags stages,
                                              std::vector<VkDescriptorSetLayoutBinding>& bindings) {
    for (uint32_t binding :
         {MORPH_BINDING_DELTAS, MORPH_BINDING_DELTA_NORMALS, MORPH_BINDING_SPARSE_INDEX,
          MORPH_BINDING_SPARSE_POSITIONS, MORPH_BINDING_SPARSE_NORMALS}) {
        bindings.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, stages, nullptr});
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

void MorphTargetBuffers::writeDescriptors(VkDevice device, VkDescriptorSet set,
                                          const vk::Buffer& weights) const {
    const struct {
        uint32_t binding;
        const TexelBuffer* texels;
    } texelBindings[] = {{MORPH_BINDING_DELTAS, &mDensePositions},
                         {MORPH_BINDING_DELTA_NORMALS, &mDenseNormals},
                         {MORPH_BINDING_SPARSE_INDEX, &mSparseIndex},
                         {MORPH_BINDING_SPARSE_POSITIONS, &mSparsePositions},
                         {MORPH_BINDING_SPARSE_NORMALS, &mSparseNormals}};
    VkBufferView views[kTexelBufferBindings];
    VkWriteDescriptorSet writes[kTexelBufferBindings + 2]{};
    for (uint32_t i = 0; i < kTexelBufferBindings; ++i) {
        views[i] = texelBindings[i].texels->view.get();
        writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[i].dstSet = set;
        writes[i].dstBinding = texelBindings[i].binding;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        writes[i].pTexelBufferView = &views[i];
    }
    // One buffer, two views: the uniform block, then the overflow entries after it (16 KiB in,
    // a multiple of every device's storage-buffer offset alignment, at most 256).
    constexpr VkDeviceSize kBlockBytes = kActiveEntryBytes * MORPH_MAX_ACTIVE_TARGETS;
    const VkDescriptorBufferInfo weightInfo{weights.get(), 0, kBlockBytes};
    const VkDescriptorBufferInfo overflowInfo{weights.get(), kBlockBytes, VK_WHOLE_SIZE};
    VkWriteDescriptorSet& weightWrite = writes[kTexelBufferBindings];
    weightWrite.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    weightWrite.dstSet = set;
    weightWrite.dstBinding = MORPH_BINDING_WEIGHTS;
    weightWrite.descriptorCount = 1;
    weightWrite.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    weightWrite.pBufferInfo = &weightInfo;
    VkWriteDescriptorSet& overflowWrite = writes[kTexelBufferBindings + 1];
    overflowWrite = weightWrite;
    overflowWrite.dstBinding = MORPH_BINDING_WEIGHTS_OVERFLOW;
    overflowWrite.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    overflowWrite.pBufferInfo = &overflowInfo;
    vkUpdateDescriptorSets(device, kTexelBufferBindings + 2, writes, 0, nullptr);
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
        // Exact for snorm16: the scale is a power of two (core/delta_format.h).
        const float positionWeight = weights[k] * slots.positionScale;
        const float normalWeight = weights[k] * slots.normalScale;
        uint32_t* entry = entries + kActiveEntryBytes / sizeof(uint32_t) * active;
        entry[0] = static_cast<uint32_t>(k);
        entry[1] = slots.position | (slots.normal << 16);
        std::memcpy(&entry[2], &positionWeight, sizeof(float));
        std::memcpy(&entry[3], &normalWeight, sizeof(float));
        ++active;
    }
    push.targetCount = active;
}

uint32_t MorphTargetBuffers::leadingDenseTerms(std::span<const float> weights,
                                               std::span<VkDeviceSize> streamOffsets) const {
    const uint64_t slotBytes = uint64_t{mVertexCount} * mStreamStride;
    const size_t count = std::min<size_t>(weights.size(), mTargetCount);
    uint32_t leading = 0;
    if (mPushable) {
        // Pushed terms are targets 0 .. K-1 in order, each dense at slot k. A zero weight adds
        // w * d = 0 through its stream where the texel loop would skip the term: the same value
        // (at most a -0 neutral coordinate turns +0, as the CPU reference's own + w * 0 does).
        for (uint32_t k = 0; k < mTargetCount && leading < streamOffsets.size(); ++k) {
            streamOffsets[leading++] = k * slotBytes;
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
        streamOffsets[leading++] = slots.position * slotBytes;
    }
    return leading;
}

}  // namespace morph::render
