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
}  // namespace

void setUnmorphedVerticesForTests(uint32_t count) {
    gUnmorphedVerticesForTests.store(count);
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

uint32_t neutralTexelWords(const vk::Context& context) {
    VkFormatProperties properties;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), VK_FORMAT_R32G32B32_UINT,
                                        &properties);
    return properties.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT ? 3 : 1;
}

DenseTexel denseTexelFormat(const vk::Context& context, DeltaFormat format) {
    const TexelEncoding encoding = encodingFor(context, format);
    return {encoding.format, encoding.words};
}

// What create() decides about a mesh before it allocates anything, and its steps share.
struct MorphTargetBuffers::Plan {
    const MorphMesh& mesh;
    TexelEncoding encoding;
    bool uploadDeltas = true;
    bool snorm = false;
    uint32_t unmorphed = 0;  // the planted bug's vertices (setUnmorphedVerticesForTests)
    uint32_t densePositionSlots = 0;
    uint32_t denseNormalSlots = 0;
    uint64_t sparseEntries = 0;
    bool sparseNormals = false;
    ExtraStore extras;
    // Texels of each part; zero where nothing is uploaded.
    uint64_t densePositionTexels = 0;
    uint64_t denseNormalTexels = 0;
    uint64_t sparseIndexTexels = 0;
    uint64_t sparseNormalTexels = 0;
    // How the dense slots split into views (splitDenseSlots); one view where nothing is uploaded.
    DenseSplit split;
    // What the caller's other buffers take of the heap the deltas go to.
    uint64_t otherDeviceBytes = 0;

    // The entries a target moves (position or normal): what a sparse target stores. Entry e is
    // vertex e of a dense target, or the e-th listed vertex of a target held sparse, whose
    // entries are read as they are: no densified copy, no scan over the unlisted vertices.
    bool moves(const MorphTarget& target, size_t e) const {
        return target.vertexOf(e) >= unmorphed &&
               !(isZero(target.deltas[e].position) && isZero(target.deltas[e].normal));
    }
};

std::optional<MorphTargetBuffers> MorphTargetBuffers::create(
    const vk::Context& context, vk::CommandRunner& commands, const MorphMesh& mesh,
    TargetStorage storage, std::string* error, bool uploadDeltas, uint64_t otherDeviceBytes) {
    MorphTargetBuffers result;
    const uint32_t vertexCount = mesh.vertexCount();
    const uint32_t targetCount = mesh.targetCount();
    result.mTargetCount = targetCount;
    result.mVertexCount = vertexCount;
    Plan plan{mesh, encodingFor(context, mesh.deltaFormat)};
    plan.uploadDeltas = uploadDeltas;
    plan.otherDeviceBytes =
        otherDeviceBytes != 0 ? otherDeviceBytes : uint64_t{vertexCount} * sizeof(Vertex);
    plan.snorm = mesh.deltaFormat == DeltaFormat::Snorm16;
    plan.unmorphed = std::min(gUnmorphedVerticesForTests.load(), vertexCount);
    for (const MorphTarget& target : mesh.targets) {
        if (!targetShapeIsValid(target, vertexCount, error)) {
            return std::nullopt;
        }
    }
    // Decide each target's storage and count what it needs, before allocating anything.
    if ((plan.snorm && uploadDeltas && !checkInt16Codes(mesh, error)) ||
        !result.planStorage(plan, storage, error) ||
        !result.checkDeviceFits(context, plan, error)) {
        return std::nullopt;
    }
    result.uploadDense(context, commands, plan);
    result.uploadSparse(context, commands, plan);
    result.uploadExtras(context, commands, plan);

    result.mFlags |= static_cast<uint32_t>(mesh.deltaFormat) << MORPH_FLAG_FORMAT_SHIFT;
    // Pushed weights need slot k == target k and one weight for positions and normals alike.
    result.mPushable = targetCount <= kMaxPushedWeights && !plan.snorm;
    for (uint32_t k = 0; k < targetCount; ++k) {
        result.mPushable = result.mPushable && result.mSlots[k].position == k;
    }
    StoreShape& shape = result.mShape;
    shape.deltaFormat = static_cast<uint32_t>(mesh.deltaFormat);
    shape.activeList = !result.mPushable;
    shape.sparse = (result.mFlags & MORPH_FLAG_SPARSE) != 0;
    shape.denseNormals = plan.denseNormalSlots > 0;
    shape.extras = (result.mFlags & MORPH_FLAG_EXTRAS) != 0;
    shape.denseViews =
        static_cast<uint32_t>(std::max(result.mPositionViews.size(), result.mNormalViews.size()));
    shape.slotsPerView = shape.denseViews > 1 ? plan.split.slotsPerView : MORPH_SLOT_NONE;
    for (uint32_t k = 0; k < std::min(targetCount, kMaxPushedWeights); ++k) {
        if (result.mSlots[k].normal != MORPH_SLOT_NONE) {
            result.mPushedNormalMask |= 1u << k;
        }
    }
    return result;
}

bool MorphTargetBuffers::planStorage(Plan& plan, TargetStorage storage, std::string* error) {
    const MorphMesh& mesh = plan.mesh;
    mSlots.resize(mTargetCount);
    for (uint32_t k = 0; k < mTargetCount; ++k) {
        const MorphTarget& target = mesh.targets[k];
        uint64_t moved = 0;
        bool movesPositions = false;
        bool movesNormals = false;
        for (size_t e = 0; e < target.deltas.size(); ++e) {
            if (plan.moves(target, e)) {
                ++moved;
                movesPositions = movesPositions || !isZero(target.deltas[e].position);
                movesNormals = movesNormals || !isZero(target.deltas[e].normal);
            }
        }
        Slots& slots = mSlots[k];
        slots.positionScale = plan.snorm ? target.positionScale : 1.0f;
        slots.normalScale = plan.snorm ? target.normalScale : 1.0f;
        if (moved == 0) {
            continue;  // a target that moves nothing stores nothing and is never visited
        }
        const bool sparse =
            storage == TargetStorage::Sparse ||
            (storage == TargetStorage::Auto &&
             static_cast<double>(moved) <= kSparseDensity * static_cast<double>(mVertexCount));
        if (sparse) {
            slots.position = MORPH_SLOT_SPARSE;
            slots.normal = movesNormals ? MORPH_SLOT_SPARSE : MORPH_SLOT_NONE;
            plan.sparseEntries += moved;
            plan.sparseNormals = plan.sparseNormals || movesNormals;
            continue;
        }
        slots.position =
            movesPositions || !movesNormals ? plan.densePositionSlots++ : MORPH_SLOT_NONE;
        slots.normal = movesNormals ? plan.denseNormalSlots++ : MORPH_SLOT_NONE;
    }
    if (!layOutExtras(mesh, &plan.extras, error)) {
        return false;
    }
    mExtraValueCount = plan.extras.values;
    mMovesExtras = plan.extras.movesExtras;
    // Targets are named by 16-bit slots in the active list and by a 32-bit index the sparse
    // cursor compares with its end marker; the paths that morph on the CPU need neither.
    if (plan.uploadDeltas && mTargetCount >= MORPH_SLOT_SPARSE) {
        *error = "a mesh has " + std::to_string(mTargetCount) + " morph targets, more than the " +
                 std::to_string(MORPH_SLOT_SPARSE - 1) +
                 " the GPU paths can name (16-bit slots in the active list)";
        return false;
    }
    return true;
}

bool MorphTargetBuffers::checkDeviceFits(const vk::Context& context, Plan& plan,
                                         std::string* error) {
    const uint32_t vertexCount = mVertexCount;
    const ExtraStore& extras = plan.extras;
    const uint64_t texelBytes = uint64_t{plan.encoding.words} * 4;
    plan.densePositionTexels = uint64_t{plan.densePositionSlots} * vertexCount;
    plan.denseNormalTexels = uint64_t{plan.denseNormalSlots} * vertexCount;
    plan.sparseIndexTexels = plan.sparseEntries == 0 ? 0 : vertexCount + 1 + plan.sparseEntries;
    plan.sparseNormalTexels = plan.sparseNormals ? plan.sparseEntries : 0;
    if (plan.uploadDeltas) {
        std::optional<DenseSplit> dense =
            splitDenseSlots(context, vertexCount, plan.densePositionSlots, plan.denseNormalSlots,
                            static_cast<uint32_t>(texelBytes), error);
        if (!dense) {
            return false;
        }
        plan.split = *dense;
    }
    // The other parts are one view each.
    const StoreLimits limits = storeLimits(context);
    const struct {
        const char* what;
        uint64_t texels;
        uint64_t bytes;
    } views[] = {{"sparse delta entries", plan.sparseIndexTexels, plan.sparseEntries * texelBytes},
                 {"extra attribute values", extras.values, extras.values * 4},
                 {"extra attribute deltas", extras.deltaValues, extras.deltaValues * 4},
                 {"extra attribute table entries", extras.table.size(), extras.table.size() * 4}};
    for (const auto& view : views) {
        if (plan.uploadDeltas &&
            (view.texels > limits.maxTexels || view.bytes > limits.maxBufferBytes)) {
            *error = std::to_string(view.texels) + " texels of " + view.what + " (" +
                     std::to_string(vertexCount) + " vertices, " + std::to_string(mTargetCount) +
                     " targets) exceed the " + std::to_string(limits.maxTexels) +
                     "-texel buffer limit or the " + std::to_string(limits.maxBufferBytes) +
                     "-byte allocation limit of " + context.gpu().name;
            return false;
        }
    }
    mDeltaBytes = (plan.densePositionTexels + plan.denseNormalTexels + plan.sparseEntries +
                   plan.sparseNormalTexels) *
                      texelBytes +
                  (plan.sparseIndexTexels + extras.values + extras.deltaValues) * 4;
    const uint64_t otherBytes = plan.otherDeviceBytes;
    if (!plan.uploadDeltas) {
        mDeltaBytes = 0;
        plan.densePositionSlots = plan.denseNormalSlots = 0;
        plan.densePositionTexels = plan.denseNormalTexels = plan.sparseEntries = 0;
        plan.sparseNormalTexels = plan.sparseIndexTexels = 0;
    } else if (limits.heapBytes != 0 && mDeltaBytes + otherBytes > limits.heapBytes) {
        *error = deviceMemoryMessage(context, mTargetCount, vertexCount, mDeltaBytes, otherBytes,
                                     limits.heapBytes);
        return false;
    }
    return true;
}

// Empty parts get one zero texel: every binding needs a valid view.
MorphTargetBuffers::TexelBuffer MorphTargetBuffers::upload(const vk::Context& context,
                                                           vk::CommandRunner& commands,
                                                           std::vector<uint32_t>& words,
                                                           VkFormat format, uint32_t texelWords,
                                                           VkBufferUsageFlags extraUsage) {
    if (words.empty()) {
        words.assign(texelWords, 0u);
    }
    TexelBuffer texels;
    texels.buffer = vk::createBufferWithData(context, commands,
                                             VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | extraUsage,
                                             words.data(), words.size() * sizeof(uint32_t));
    texels.view = vk::createBufferView(context.device(), texels.buffer, format);
    std::vector<uint32_t>().swap(words);  // one packed copy in host memory at a time
    return texels;
}

// Slots [firstSlot, endSlot) of one attribute, target-major; the planted unmorphed vertices
// stay zero.
std::vector<uint32_t> MorphTargetBuffers::packDense(const Plan& plan, uint32_t firstSlot,
                                                    uint32_t endSlot, uint32_t Slots::*slotOf,
                                                    glm::vec3 VertexDelta::*delta,
                                                    float MorphTarget::*scale) const {
    const uint32_t words = plan.encoding.words;
    std::vector<uint32_t> packed(uint64_t{endSlot - firstSlot} * mVertexCount * words);
    for (uint32_t k = 0; k < mTargetCount; ++k) {
        const uint32_t slot = mSlots[k].*slotOf;
        if (!plan.uploadDeltas || slot < firstSlot || slot >= endSlot) {
            continue;
        }
        const MorphTarget& target = plan.mesh.targets[k];
        uint32_t* out = packed.data() + uint64_t{slot - firstSlot} * mVertexCount * words;
        // The packed words start zero, which decodes to +0.0 in every format: what a sparse
        // target's unlisted vertices hold.
        for (size_t e = 0; e < target.deltas.size(); ++e) {
            const uint32_t v = target.vertexOf(e);
            if (v >= plan.unmorphed) {
                plan.encoding.encode(target.deltas[e].*delta, target.*scale,
                                     out + uint64_t{v} * words);
            }
        }
    }
    return packed;
}

void MorphTargetBuffers::uploadDense(const vk::Context& context, vk::CommandRunner& commands,
                                     const Plan& plan) {
    const TexelEncoding& encoding = plan.encoding;
    const uint32_t words = encoding.words;
    // Each view its own buffer of at most slotsPerView slots.
    auto uploadViews = [&](uint32_t slots, uint32_t Slots::*slotOf, glm::vec3 VertexDelta::*delta,
                           float MorphTarget::*scale, VkBufferUsageFlags usage) {
        std::vector<TexelBuffer> views;
        for (uint32_t first = 0; first == 0 || first < slots; first += plan.split.slotsPerView) {
            const uint32_t end = std::min(slots, first + plan.split.slotsPerView);
            std::vector<uint32_t> packed = packDense(plan, first, end, slotOf, delta, scale);
            views.push_back(upload(context, commands, packed, encoding.format, words, usage));
        }
        return views;
    };
    mSlotsPerView = plan.split.slotsPerView;
    // Also vertex buffers: the vertex path's delta streams read them as attributes.
    mPositionViews = uploadViews(plan.densePositionSlots, &Slots::position, &VertexDelta::position,
                                 &MorphTarget::positionScale, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    const VkFormat streamFormats[] = {VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                      VK_FORMAT_R16G16B16A16_SSCALED};
    const VkFormat streamFormat = streamFormats[static_cast<int>(plan.mesh.deltaFormat)];
    VkFormatProperties streamProperties;
    vkGetPhysicalDeviceFormatProperties(context.physicalDevice(), streamFormat, &streamProperties);
    if (streamProperties.bufferFeatures & VK_FORMAT_FEATURE_VERTEX_BUFFER_BIT) {
        mStreamFormat = streamFormat;
        mStreamStride = words * 4;
    }
    mNormalViews = uploadViews(plan.denseNormalSlots, &Slots::normal, &VertexDelta::normal,
                               &MorphTarget::normalScale, 0);
}

// Sparse entries, vertex by vertex, targets in increasing order within a vertex.
void MorphTargetBuffers::uploadSparse(const vk::Context& context, vk::CommandRunner& commands,
                                      const Plan& plan) {
    const MorphMesh& mesh = plan.mesh;
    const TexelEncoding& encoding = plan.encoding;
    const uint32_t words = encoding.words;
    const uint32_t vertexCount = mVertexCount;
    std::vector<uint32_t> index;
    std::vector<uint32_t> positions;
    std::vector<uint32_t> normals;
    if (plan.sparseEntries != 0 && plan.uploadDeltas) {
        index.reserve(plan.sparseIndexTexels);
        positions.resize(plan.sparseEntries * words);
        normals.resize(plan.sparseNormalTexels * words);
        index.resize(vertexCount + 1);
        // The targets stored sparse, each with a cursor: its next entry (a dense target's
        // entry is its vertex; a sparse one's cursor walks its list as v goes up).
        std::vector<uint32_t> sparseTargets;
        for (uint32_t k = 0; k < mTargetCount; ++k) {
            if (mSlots[k].position == MORPH_SLOT_SPARSE) {
                sparseTargets.push_back(k);
            }
        }
        std::vector<size_t> cursors(mTargetCount, 0);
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
                if (!plan.moves(target, e)) {
                    continue;
                }
                index.push_back(k);
                encoding.encode(target.deltas[e].position, target.positionScale,
                                positions.data() + entry * words);
                if (plan.sparseNormals) {
                    encoding.encode(target.deltas[e].normal, target.normalScale,
                                    normals.data() + entry * words);
                }
                ++entry;
            }
        }
        index[vertexCount] = static_cast<uint32_t>(entry);
        mFlags |= MORPH_FLAG_SPARSE;
    }
    mSparseIndex = upload(context, commands, index, VK_FORMAT_R32_UINT, 1);
    mSparsePositions = upload(context, commands, positions, encoding.format, words);
    mSparseNormals = upload(context, commands, normals, encoding.format, words);
}

// The extra attributes: the table always (the CPU paths' mesh.vert reads it to find TEXCOORD_0
// and COLOR_0), the values only where the device morphs.
void MorphTargetBuffers::uploadExtras(const vk::Context& context, vk::CommandRunner& commands,
                                      Plan& plan) {
    const MorphMesh& mesh = plan.mesh;
    ExtraStore& extras = plan.extras;
    mExtraTable = upload(context, commands, extras.table, VK_FORMAT_R32_UINT, 1);
    std::vector<uint32_t> extraNeutral;
    std::vector<uint32_t> extraDeltas;
    if (plan.uploadDeltas) {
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
            for (uint32_t k = 0; k < mTargetCount; ++k) {
                if (k < attribute.targetDeltas.size() && !attribute.targetDeltas[k].empty()) {
                    std::memcpy(extraDeltas.data() + deltaAt, attribute.targetDeltas[k].data(),
                                attribute.targetDeltas[k].size() * sizeof(float));
                    deltaAt += attribute.targetDeltas[k].size();
                }
            }
        }
    }
    mExtraNeutral = upload(context, commands, extraNeutral, VK_FORMAT_R32_UINT, 1);
    mExtraDeltas = upload(context, commands, extraDeltas, VK_FORMAT_R32_UINT, 1);
    if (extras.values != 0) {
        mFlags |= MORPH_FLAG_EXTRAS;
    }
}

}  // namespace morph::render
