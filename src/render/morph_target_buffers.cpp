#include "render/morph_target_buffers.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <iterator>

#include <glm/gtc/packing.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "core/delta_format.h"
#include "core/morph.h"

namespace morph::render {

namespace {
std::atomic<uint32_t> gUnmorphedVerticesForTests{0};
std::atomic<uint64_t> gMaxTexelsForTests{0};
std::atomic<uint64_t> gMaxBufferBytesForTests{0};
std::atomic<uint64_t> gMaxStorageBytesForTests{0};
std::atomic<uint64_t> gHeapBytesForTests{0};

uint64_t lowered(uint64_t deviceValue, const std::atomic<uint64_t>& forTests) {
    const uint64_t value = forTests.load();
    return value != 0 && (deviceValue == 0 || value < deviceValue) ? value : deviceValue;
}
}  // namespace

void setUnmorphedVerticesForTests(uint32_t count) {
    gUnmorphedVerticesForTests.store(count);
}

void setStoreLimitsForTests(const StoreLimits& limits) {
    gMaxTexelsForTests.store(limits.maxTexels);
    gMaxBufferBytesForTests.store(limits.maxBufferBytes);
    gMaxStorageBytesForTests.store(limits.maxStorageBytes);
    gHeapBytesForTests.store(limits.heapBytes);
}

StoreLimits storeLimits(const vk::Context& context) {
    const VkPhysicalDeviceLimits& device = context.properties().limits;
    StoreLimits limits;
    limits.maxTexels =
        lowered(std::min<uint64_t>(device.maxTexelBufferElements, INT32_MAX), gMaxTexelsForTests);
    // A device that reports no maximum (0) is bounded by its heap alone.
    const uint64_t allocation =
        context.maxMemoryAllocationSize() != 0 ? context.maxMemoryAllocationSize() : UINT64_MAX;
    limits.maxBufferBytes = lowered(allocation, gMaxBufferBytesForTests);
    limits.maxStorageBytes = lowered(device.maxStorageBufferRange, gMaxStorageBytesForTests);
    limits.heapBytes = lowered(vk::largestDeviceLocalHeap(context), gHeapBytesForTests);
    return limits;
}

std::optional<DenseSplit> splitDenseSlots(const vk::Context& context, uint64_t vertexCount,
                                          uint64_t positionSlots, uint64_t normalSlots,
                                          uint32_t texelBytes, std::string* error) {
    const StoreLimits limits = storeLimits(context);
    const uint64_t slotBytes = vertexCount * texelBytes;
    // One slot is vertexCount texels; a view holds whole slots (the shaders address slot s of
    // view s / slotsPerView at (s % slotsPerView) * vertexCount + v).
    const uint64_t byTexels = vertexCount == 0 ? UINT32_MAX : limits.maxTexels / vertexCount;
    const uint64_t byBytes = slotBytes == 0 ? UINT32_MAX : limits.maxBufferBytes / slotBytes;
    const uint64_t perView = std::min<uint64_t>({byTexels, byBytes, MORPH_SLOT_SPARSE});
    if (perView == 0) {
        *error = std::to_string(vertexCount) + " vertices make one target's dense deltas " +
                 std::to_string(vertexCount) + " texels of " + std::to_string(slotBytes) +
                 " bytes, more than one texel view of " + context.gpu().name + " holds (" +
                 std::to_string(limits.maxTexels) + " texels, maxTexelBufferElements; " +
                 std::to_string(limits.maxBufferBytes) + " bytes, maxMemoryAllocationSize)";
        return std::nullopt;
    }
    DenseSplit split;
    split.slotsPerView = static_cast<uint32_t>(perView);
    const uint64_t positionViews = std::max<uint64_t>((positionSlots + perView - 1) / perView, 1);
    const uint64_t normalViews = std::max<uint64_t>((normalSlots + perView - 1) / perView, 1);
    const uint64_t views = std::max(positionViews, normalViews);
    if (views > MORPH_MAX_DENSE_VIEWS) {
        *error = std::to_string(std::max(positionSlots, normalSlots)) + " dense targets of " +
                 std::to_string(vertexCount) + " vertices need " + std::to_string(views) +
                 " texel views of at most " + std::to_string(perView) + " targets on " +
                 context.gpu().name + " (" + std::to_string(limits.maxTexels) +
                 " texels, maxTexelBufferElements; " + std::to_string(limits.maxBufferBytes) +
                 " bytes, maxMemoryAllocationSize); the shaders have " +
                 std::to_string(MORPH_MAX_DENSE_VIEWS);
        return std::nullopt;
    }
    split.positionViews = static_cast<uint32_t>(positionViews);
    split.normalViews = static_cast<uint32_t>(normalViews);
    return split;
}

void StoreShape::specialize(vk::SpecializationConstants& constants) const {
    constants.set(MORPH_SPEC_DELTA_FORMAT, deltaFormat)
        .set(MORPH_SPEC_ACTIVE_LIST, activeList ? VK_TRUE : VK_FALSE)
        .set(MORPH_SPEC_SPARSE, sparse ? VK_TRUE : VK_FALSE)
        .set(MORPH_SPEC_DENSE_NORMALS, denseNormals ? VK_TRUE : VK_FALSE)
        .set(MORPH_SPEC_EXTRAS, extras ? VK_TRUE : VK_FALSE)
        .set(MORPH_SPEC_DENSE_VIEWS, denseViews)
        .set(MORPH_SPEC_SLOTS_PER_VIEW, slotsPerView);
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
                // The deltas are decoded values already (quantizeDeltas, or a quantized glTF's
                // codes times their scale), checked by checkInt16Codes before anything is packed.
                auto code = [scale](float value) {
                    return static_cast<uint32_t>(
                        static_cast<uint16_t>(int16DeltaCode(value, scale).value_or(0)));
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

// Every delta of a Snorm16 mesh must be decodeInt16Delta(code, scale) for an int16 code, or the
// GPU would blend other numbers than the CPU reference does.
bool checkInt16Codes(const MorphMesh& mesh, std::string* error) {
    for (const MorphTarget& target : mesh.targets) {
        for (size_t v = 0; v < target.deltas.size(); ++v) {
            for (int c = 0; c < 3; ++c) {
                if (!int16DeltaCode(target.deltas[v].position[c], target.positionScale) ||
                    !int16DeltaCode(target.deltas[v].normal[c], target.normalScale)) {
                    *error = "target " + target.name + ", vertex " + std::to_string(v) +
                             ": a delta is not a 16-bit code times the target's snorm16 scale";
                    return false;
                }
            }
        }
    }
    return true;
}

bool isZero(const glm::vec3& v) {
    return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

// The extra attributes' table (shaders/shared/layout.h) and the sizes it implies.
struct ExtraStore {
    std::vector<uint32_t> table;
    uint64_t values = 0;       // V * sum of components: the neutral and output arrays
    uint64_t deltaValues = 0;  // the delta array: one block per (target, attribute) stored
    std::vector<bool> movesExtras;
};

uint32_t extraKind(const ExtraAttribute& attribute) {
    if (attribute.semantic.starts_with("COLOR_")) {
        return MORPH_EXTRA_KIND_COLOR;
    }
    return attribute.semantic == "TANGENT" && attribute.components >= 3 ? MORPH_EXTRA_KIND_TANGENT
                                                                        : MORPH_EXTRA_KIND_PLAIN;
}

// Checks each attribute's shape and lays the store out; offsets are in floats.
bool layOutExtras(const MorphMesh& mesh, ExtraStore* store, std::string* error) {
    const uint64_t vertexCount = mesh.vertexCount();
    const uint32_t targetCount = mesh.targetCount();
    const uint32_t count = static_cast<uint32_t>(mesh.extras.size());
    store->movesExtras.assign(targetCount, false);
    std::vector<uint32_t>& table = store->table;
    table.assign(MORPH_EXTRA_TABLE_HEADER + 2 * uint64_t{count} + uint64_t{targetCount} * count,
                 MORPH_NO_EXTRA);
    table[0] = count;
    table[3] = 0;
    // Offsets address texels with 32 bits; create() checks the totals against the device.
    constexpr uint64_t kMaxOffset = MORPH_NO_EXTRA - 1;
    for (uint32_t a = 0; a < count; ++a) {
        const ExtraAttribute& attribute = mesh.extras[a];
        const std::string name =
            attribute.semantic.empty() ? "extra attribute" : attribute.semantic;
        // The shaders hold one vertex's value in a vec4; glTF's are 2 to 4 wide.
        if (attribute.components == 0 || attribute.components > 4) {
            *error = name + " has " + std::to_string(attribute.components) +
                     " components per vertex; expected 1 to 4";
            return false;
        }
        const uint64_t valueCount = vertexCount * attribute.components;
        if (attribute.neutral.size() != valueCount) {
            *error = name + " has " + std::to_string(attribute.neutral.size()) +
                     " neutral values; expected " + std::to_string(valueCount) + " (" +
                     std::to_string(vertexCount) + " vertices x " +
                     std::to_string(attribute.components) + " components)";
            return false;
        }
        if (attribute.semantic == "TEXCOORD_0") {
            table[MORPH_EXTRA_TEXCOORD0] = a;
        } else if (attribute.semantic == "COLOR_0") {
            table[MORPH_EXTRA_COLOR0] = a;
        }
        table[MORPH_EXTRA_TABLE_HEADER + 2 * a] = attribute.components | extraKind(attribute) << 8;
        table[MORPH_EXTRA_TABLE_HEADER + 2 * a + 1] =
            static_cast<uint32_t>(std::min(store->values, kMaxOffset));
        store->values += valueCount;
        for (uint32_t k = 0; k < targetCount; ++k) {
            const size_t size =
                k < attribute.targetDeltas.size() ? attribute.targetDeltas[k].size() : 0;
            if (size == 0) {
                continue;  // target k does not move this attribute
            }
            if (size != valueCount) {
                *error = name + " target " + std::to_string(k) + " has " + std::to_string(size) +
                         " delta values; expected " + std::to_string(valueCount) +
                         " (one per neutral value) or none";
                return false;
            }
            table[MORPH_EXTRA_TABLE_HEADER + 2 * count + uint64_t{k} * count + a] =
                static_cast<uint32_t>(std::min(store->deltaValues, kMaxOffset));
            store->deltaValues += valueCount;
            store->movesExtras[k] = true;
        }
    }
    return true;
}

}  // namespace

DenseTexel denseTexelFormat(const vk::Context& context, DeltaFormat format) {
    const TexelEncoding encoding = encodingFor(context, format);
    return {encoding.format, encoding.words};
}

std::optional<MorphTargetBuffers> MorphTargetBuffers::create(
    const vk::Context& context, vk::CommandRunner& commands, const MorphMesh& mesh,
    TargetStorage storage, std::string* error, bool uploadDeltas, uint64_t otherDeviceBytes) {
    MorphTargetBuffers result;
    const uint32_t vertexCount = mesh.vertexCount();
    const uint32_t targetCount = mesh.targetCount();
    result.mTargetCount = targetCount;
    result.mVertexCount = vertexCount;
    const uint32_t unmorphed = std::min(gUnmorphedVerticesForTests.load(), vertexCount);
    // The entries a target moves (position or normal): what a sparse target stores. Entry e is
    // vertex e of a dense target, or the e-th listed vertex of a target held sparse, whose
    // entries are read as they are: no densified copy, no scan over the unlisted vertices.
    auto moves = [&](const MorphTarget& target, size_t e) {
        return target.vertexOf(e) >= unmorphed &&
               !(isZero(target.deltas[e].position) && isZero(target.deltas[e].normal));
    };
    for (const MorphTarget& target : mesh.targets) {
        if (!targetShapeIsValid(target, vertexCount, error)) {
            return std::nullopt;
        }
    }

    // Decide each target's storage and count what it needs, before allocating anything.
    const TexelEncoding encoding = encodingFor(context, mesh.deltaFormat);
    const bool snorm = mesh.deltaFormat == DeltaFormat::Snorm16;
    if (snorm && uploadDeltas && !checkInt16Codes(mesh, error)) {
        return std::nullopt;
    }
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
        for (size_t e = 0; e < target.deltas.size(); ++e) {
            if (moves(target, e)) {
                ++moved;
                movesPositions = movesPositions || !isZero(target.deltas[e].position);
                movesNormals = movesNormals || !isZero(target.deltas[e].normal);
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
    ExtraStore extras;
    if (!layOutExtras(mesh, &extras, error)) {
        return std::nullopt;
    }
    result.mExtraValueCount = extras.values;
    result.mMovesExtras = extras.movesExtras;
    // Targets are named by 16-bit slots in the active list and by a 32-bit index the sparse
    // cursor compares with its end marker; the paths that morph on the CPU need neither.
    if (uploadDeltas && targetCount >= MORPH_SLOT_SPARSE) {
        *error = "a mesh has " + std::to_string(targetCount) + " morph targets, more than the " +
                 std::to_string(MORPH_SLOT_SPARSE - 1) +
                 " the GPU paths can name (16-bit slots in the active list)";
        return std::nullopt;
    }

    const uint64_t texelBytes = uint64_t{encoding.words} * 4;
    uint64_t sparseIndexTexels = sparseEntries == 0 ? 0 : vertexCount + 1 + sparseEntries;
    uint64_t sparseNormalTexels = sparseNormals ? sparseEntries : 0;
    DenseSplit split;
    if (uploadDeltas) {
        std::optional<DenseSplit> dense =
            splitDenseSlots(context, vertexCount, densePositionSlots, denseNormalSlots,
                            static_cast<uint32_t>(texelBytes), error);
        if (!dense) {
            return std::nullopt;
        }
        split = *dense;
    }
    // The other parts are one view each.
    const StoreLimits limits = storeLimits(context);
    const struct {
        const char* what;
        uint64_t texels;
        uint64_t bytes;
    } views[] = {{"sparse delta entries", sparseIndexTexels, sparseEntries * texelBytes},
                 {"extra attribute values", extras.values, extras.values * 4},
                 {"extra attribute deltas", extras.deltaValues, extras.deltaValues * 4},
                 {"extra attribute table entries", extras.table.size(), extras.table.size() * 4}};
    for (const auto& view : views) {
        if (uploadDeltas &&
            (view.texels > limits.maxTexels || view.bytes > limits.maxBufferBytes)) {
            *error = std::to_string(view.texels) + " texels of " + view.what + " (" +
                     std::to_string(vertexCount) + " vertices, " + std::to_string(targetCount) +
                     " targets) exceed the " + std::to_string(limits.maxTexels) +
                     "-texel buffer limit or the " + std::to_string(limits.maxBufferBytes) +
                     "-byte allocation limit of " + context.gpu().name;
            return std::nullopt;
        }
    }
    const uint64_t densePositionTexels = uint64_t{densePositionSlots} * vertexCount;
    const uint64_t denseNormalTexels = uint64_t{denseNormalSlots} * vertexCount;
    result.mDeltaBytes =
        (densePositionTexels + denseNormalTexels + sparseEntries + sparseNormalTexels) *
            texelBytes +
        (sparseIndexTexels + extras.values + extras.deltaValues) * 4;
    const uint64_t otherBytes =
        otherDeviceBytes != 0 ? otherDeviceBytes : uint64_t{vertexCount} * sizeof(Vertex);
    if (!uploadDeltas) {
        result.mDeltaBytes = 0;
        densePositionSlots = denseNormalSlots = 0;
        sparseEntries = sparseNormalTexels = sparseIndexTexels = 0;
    } else if (limits.heapBytes != 0 && result.mDeltaBytes + otherBytes > limits.heapBytes) {
        *error = std::to_string(targetCount) + " targets x " + std::to_string(vertexCount) +
                 " vertices need " + std::to_string(result.mDeltaBytes + otherBytes) +
                 " bytes of device memory (" + std::to_string(result.mDeltaBytes) + " of deltas, " +
                 std::to_string(otherBytes) +
                 " of vertices, indices, per-instance outputs and the frame), more than the " +
                 std::to_string(limits.heapBytes) + " bytes of " + context.gpu().name;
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
    // Slots [firstSlot, endSlot) of one attribute, target-major; the planted unmorphed vertices
    // stay zero.
    auto packDense = [&](uint32_t firstSlot, uint32_t endSlot, uint32_t Slots::*slotOf,
                         glm::vec3 VertexDelta::*delta, float MorphTarget::*scale) {
        std::vector<uint32_t> packed(uint64_t{endSlot - firstSlot} * vertexCount * words);
        for (uint32_t k = 0; k < targetCount; ++k) {
            const uint32_t slot = result.mSlots[k].*slotOf;
            if (!uploadDeltas || slot < firstSlot || slot >= endSlot) {
                continue;
            }
            const MorphTarget& target = mesh.targets[k];
            uint32_t* out = packed.data() + uint64_t{slot - firstSlot} * vertexCount * words;
            // The packed words start zero, which decodes to +0.0 in every format: what a sparse
            // target's unlisted vertices hold.
            for (size_t e = 0; e < target.deltas.size(); ++e) {
                const uint32_t v = target.vertexOf(e);
                if (v >= unmorphed) {
                    encoding.encode(target.deltas[e].*delta, target.*scale,
                                    out + uint64_t{v} * words);
                }
            }
        }
        return packed;
    };
    // Each view its own buffer of at most slotsPerView slots.
    auto uploadDense = [&](uint32_t slots, uint32_t Slots::*slotOf, glm::vec3 VertexDelta::*delta,
                           float MorphTarget::*scale, VkBufferUsageFlags usage) {
        std::vector<TexelBuffer> viewsOfKind;
        for (uint32_t first = 0; first == 0 || first < slots; first += split.slotsPerView) {
            const uint32_t end = std::min(slots, first + split.slotsPerView);
            std::vector<uint32_t> packed = packDense(first, end, slotOf, delta, scale);
            viewsOfKind.push_back(upload(packed, encoding.format, words, usage));
        }
        return viewsOfKind;
    };
    result.mSlotsPerView = split.slotsPerView;
    // Also vertex buffers: the vertex path's delta streams read them as attributes.
    result.mPositionViews =
        uploadDense(densePositionSlots, &Slots::position, &VertexDelta::position,
                    &MorphTarget::positionScale, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    const VkFormat streamFormats[] = {VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                      VK_FORMAT_R16G16B16A16_SSCALED};
    const VkFormat streamFormat = streamFormats[static_cast<int>(mesh.deltaFormat)];
    VkFormatProperties streamProperties;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), streamFormat, &streamProperties);
    if (streamProperties.bufferFeatures & VK_FORMAT_FEATURE_VERTEX_BUFFER_BIT) {
        result.mStreamFormat = streamFormat;
        result.mStreamStride = words * 4;
    }
    result.mNormalViews = uploadDense(denseNormalSlots, &Slots::normal, &VertexDelta::normal,
                                      &MorphTarget::normalScale, 0);

    // Sparse entries, vertex by vertex, targets in increasing order within a vertex.
    std::vector<uint32_t> index;
    std::vector<uint32_t> positions;
    std::vector<uint32_t> normals;
    if (sparseEntries != 0 && uploadDeltas) {
        index.reserve(sparseIndexTexels);
        positions.resize(sparseEntries * words);
        normals.resize(sparseNormalTexels * words);
        index.resize(vertexCount + 1);
        // The targets stored sparse, each with a cursor: its next entry (a dense target's
        // entry is its vertex; a sparse one's cursor walks its list as v goes up).
        std::vector<uint32_t> sparseTargets;
        for (uint32_t k = 0; k < targetCount; ++k) {
            if (result.mSlots[k].position == MORPH_SLOT_SPARSE) {
                sparseTargets.push_back(k);
            }
        }
        std::vector<size_t> cursors(targetCount, 0);
        uint64_t entry = 0;
        for (uint32_t v = 0; v < vertexCount; ++v) {
            index[v] = static_cast<uint32_t>(entry);
            for (const uint32_t k : sparseTargets) {
                const MorphTarget& target = mesh.targets[k];
                size_t e = v;
                if (target.sparse) {
                    size_t& cursor = cursors[k];
                    if (cursor >= target.sparseIndices.size() ||
                        target.sparseIndices[cursor] != v) {
                        continue;
                    }
                    e = cursor++;
                }
                if (!moves(target, e)) {
                    continue;
                }
                index.push_back(k);
                encoding.encode(target.deltas[e].position, target.positionScale,
                                positions.data() + entry * words);
                if (sparseNormals) {
                    encoding.encode(target.deltas[e].normal, target.normalScale,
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

    // The extra attributes: the table always (the CPU paths' mesh.vert reads it to find
    // TEXCOORD_0 and COLOR_0), the values only where the device morphs.
    result.mExtraTable = upload(extras.table, VK_FORMAT_R32_UINT, 1);
    std::vector<uint32_t> extraNeutral;
    std::vector<uint32_t> extraDeltas;
    if (uploadDeltas) {
        extraNeutral.resize(extras.values);
        extraDeltas.resize(extras.deltaValues);
        size_t neutralAt = 0;
        for (const ExtraAttribute& attribute : mesh.extras) {
            std::memcpy(extraNeutral.data() + neutralAt, attribute.neutral.data(),
                        attribute.neutral.size() * sizeof(float));
            neutralAt += attribute.neutral.size();
        }
        // Target-major within the attribute, as the table's block offsets were assigned.
        size_t deltaAt = 0;
        for (const ExtraAttribute& attribute : mesh.extras) {
            for (uint32_t k = 0; k < targetCount; ++k) {
                if (k < attribute.targetDeltas.size() && !attribute.targetDeltas[k].empty()) {
                    std::memcpy(extraDeltas.data() + deltaAt, attribute.targetDeltas[k].data(),
                                attribute.targetDeltas[k].size() * sizeof(float));
                    deltaAt += attribute.targetDeltas[k].size();
                }
            }
        }
    }
    result.mExtraNeutral = upload(extraNeutral, VK_FORMAT_R32_UINT, 1);
    result.mExtraDeltas = upload(extraDeltas, VK_FORMAT_R32_UINT, 1);
    if (extras.values != 0) {
        result.mFlags |= MORPH_FLAG_EXTRAS;
    }

    result.mFlags |= static_cast<uint32_t>(mesh.deltaFormat) << MORPH_FLAG_FORMAT_SHIFT;
    // Pushed weights need slot k == target k and one weight for positions and normals alike.
    result.mPushable = targetCount <= kMaxPushedWeights && !snorm;
    for (uint32_t k = 0; k < targetCount; ++k) {
        result.mPushable = result.mPushable && result.mSlots[k].position == k;
    }
    StoreShape& shape = result.mShape;
    shape.deltaFormat = static_cast<uint32_t>(mesh.deltaFormat);
    shape.activeList = !result.mPushable;
    shape.sparse = (result.mFlags & MORPH_FLAG_SPARSE) != 0;
    shape.denseNormals = denseNormalSlots > 0;
    shape.extras = (result.mFlags & MORPH_FLAG_EXTRAS) != 0;
    shape.denseViews =
        static_cast<uint32_t>(std::max(result.mPositionViews.size(), result.mNormalViews.size()));
    shape.slotsPerView = shape.denseViews > 1 ? split.slotsPerView : MORPH_SLOT_NONE;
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
