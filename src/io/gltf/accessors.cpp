#include "io/gltf/accessors.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace morph::io {

uint32_t gltfComponentSize(int componentType) {
    switch (componentType) {
        case gltf::kByte:
        case gltf::kUnsignedByte:
            return 1;
        case gltf::kShort:
        case gltf::kUnsignedShort:
            return 2;
        case gltf::kUnsignedInt:
        case gltf::kFloat:
            return 4;
        default:
            return 0;  // INT (5124) and DOUBLE are not glTF 2.0 component types
    }
}

}  // namespace morph::io

namespace morph::io::gltf {
namespace {

constexpr uint64_t kMaxU64 = std::numeric_limits<uint64_t>::max();

// glTF buffer data is little-endian (§3.6.2.2); assembling bytes explicitly
// is correct on any host and needs no alignment.
uint32_t readLittleEndian(const uint8_t* p, uint32_t size) {
    uint32_t value = 0;
    for (uint32_t i = 0; i < size; ++i) {
        value |= uint32_t{p[i]} << (8 * i);
    }
    return value;
}

// One component as float. Normalized integers follow the spec's table (§3.11 "Animations",
// also used for KHR_mesh_quantization): signed max(c / (2^(n-1) - 1), -1), unsigned
// c / (2^n - 1). Unnormalized integers are their value: KHR_mesh_quantization puts the
// dequantization scale in the node transform, which the evaluator applies.
float readComponent(const uint8_t* p, int componentType, bool normalized) {
    switch (componentType) {
        case kByte: {
            const auto c = static_cast<int8_t>(p[0]);
            return normalized ? static_cast<float>(std::max(c / 127.0, -1.0))
                              : static_cast<float>(c);
        }
        case kUnsignedByte:
            return normalized ? static_cast<float>(p[0] / 255.0) : static_cast<float>(p[0]);
        case kShort: {
            const auto c = static_cast<int16_t>(static_cast<uint16_t>(readLittleEndian(p, 2)));
            return normalized ? static_cast<float>(std::max(c / 32767.0, -1.0))
                              : static_cast<float>(c);
        }
        case kUnsignedShort: {
            const uint32_t c = readLittleEndian(p, 2);
            return normalized ? static_cast<float>(c / 65535.0) : static_cast<float>(c);
        }
        case kUnsignedInt:
            return static_cast<float>(readLittleEndian(p, 4));
        default:
            return std::bit_cast<float>(readLittleEndian(p, 4));
    }
}

// Decodes a laid-out accessor, `convert` turning one component's bytes into a T.
template <typename T, typename Convert>
void readAccessor(const AccessorLayout& layout, Convert convert, std::vector<T>* out) {
    const uint32_t components = layout.components;
    out->assign(static_cast<size_t>(layout.count * components), T{});
    if (layout.data != nullptr) {
        for (uint64_t i = 0; i < layout.count; ++i) {
            const uint8_t* element = layout.data + i * layout.stride;
            for (uint32_t c = 0; c < components; ++c) {
                (*out)[i * components + c] = convert(element + c * layout.componentSize);
            }
        }
    }
    const uint32_t indexSize = gltfComponentSize(layout.sparseIndexType);
    const uint64_t elementSize = uint64_t{components} * layout.componentSize;
    for (uint64_t s = 0; s < layout.sparseCount; ++s) {
        const uint64_t target =
            readUnsigned(layout.sparseIndices + s * indexSize, layout.sparseIndexType);
        const uint8_t* element = layout.sparseValues + s * elementSize;
        for (uint32_t c = 0; c < components; ++c) {
            (*out)[target * components + c] = convert(element + c * layout.componentSize);
        }
    }
}

// Whether every component of the accessor's base (its bufferView's data, or the zeros of an
// accessor without one) converts to +0.0, so that only the substitutions differ from zero.
template <typename Convert>
bool baseIsPositiveZero(const AccessorLayout& layout, Convert convert) {
    if (layout.data == nullptr) {
        return true;
    }
    for (uint64_t i = 0; i < layout.count; ++i) {
        const uint8_t* element = layout.data + i * layout.stride;
        for (uint32_t c = 0; c < layout.components; ++c) {
            if (std::bit_cast<uint32_t>(convert(element + c * layout.componentSize)) != 0) {
                return false;
            }
        }
    }
    return true;
}

// The substitutions alone: sparseCount elements and their indices (validated strictly
// increasing by layoutSparse).
template <typename Convert>
void readSparseEntries(const AccessorLayout& layout, Convert convert, FloatData* out) {
    const uint32_t components = layout.components;
    const uint32_t indexSize = gltfComponentSize(layout.sparseIndexType);
    const uint64_t elementSize = uint64_t{components} * layout.componentSize;
    out->sparse = true;
    out->sparseIndices.resize(static_cast<size_t>(layout.sparseCount));
    out->values.resize(static_cast<size_t>(layout.sparseCount * components));
    for (uint64_t s = 0; s < layout.sparseCount; ++s) {
        out->sparseIndices[s] =
            readUnsigned(layout.sparseIndices + s * indexSize, layout.sparseIndexType);
        const uint8_t* element = layout.sparseValues + s * elementSize;
        for (uint32_t c = 0; c < components; ++c) {
            out->values[s * components + c] = convert(element + c * layout.componentSize);
        }
    }
}

// accessor.min / max (§5.1) against the data, once per accessor. vkmorph computes its own
// bounds, so a wrong declaration changes nothing it reads. Normalized accessors declare raw
// integers, which the decoded floats no longer are; they are not compared.
bool checkBounds(Context& ctx, int index, const AccessorLayout& layout,
                 const std::vector<float>& values) {
    const auto a = static_cast<size_t>(index);
    ctx.boundsChecked.resize(ctx.model.accessors.size(), 0);
    if (ctx.boundsChecked[a] != 0 || layout.normalized) {
        return true;
    }
    ctx.boundsChecked[a] = 1;
    const tinygltf::Accessor& accessor = ctx.model.accessors[a];
    const std::string name = "accessors[" + std::to_string(index) + "]";
    const uint32_t components = layout.components;
    for (const auto* declared : {&accessor.minValues, &accessor.maxValues}) {
        const bool isMin = declared == &accessor.minValues;
        const char* key = isMin ? ".min" : ".max";
        if (declared->empty()) {
            continue;
        }
        if (declared->size() != components) {
            if (!ctx.recoverable(name + key, "ARRAY_LENGTH_NOT_IN_LIST",
                                 "has " + str(declared->size()) + " numbers for " +
                                     str(components) + " components")) {
                return false;
            }
            continue;
        }
        for (uint32_t c = 0; c < components; ++c) {
            float actual = values[c];
            uint64_t beyond = 0;
            const auto bound = static_cast<float>((*declared)[c]);
            for (size_t i = c; i < values.size(); i += components) {
                actual = isMin ? std::min(actual, values[i]) : std::max(actual, values[i]);
                beyond += isMin ? values[i] < bound : values[i] > bound;
            }
            const std::string where = name + key + "[" + str(c) + "]";
            if (beyond > 0) {
                if (!ctx.recoverable(where,
                                     isMin ? "ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND"
                                           : "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND",
                                     str(beyond) + " element(s) lie beyond the declared " +
                                         formatNumber((*declared)[c]))) {
                    return false;
                }
            } else if (actual != bound &&
                       !ctx.recoverable(where,
                                        isMin ? "ACCESSOR_MIN_MISMATCH" : "ACCESSOR_MAX_MISMATCH",
                                        "declared " + formatNumber((*declared)[c]) +
                                            ", but the data's is " + formatNumber(actual))) {
                return false;
            }
        }
    }
    return true;
}

// Validates accessor `index` for reading and describes where its bytes are. `maxCount`
// bounds the element count before anything is allocated.
bool layoutAccessor(Context& ctx, int index, uint64_t maxCount, AccessorLayout* layout) {
    const tinygltf::Accessor& accessor = ctx.model.accessors[static_cast<size_t>(index)];
    const std::string name = "accessor " + std::to_string(index);
    layout->components = typeComponents(accessor.type);
    if (layout->components == 0) {
        return ctx.fail(name + ": VALUE_NOT_IN_LIST: type " + typeName(accessor.type) +
                        " is not vertex or animation data");
    }
    layout->componentType = accessor.componentType;
    layout->componentSize = gltfComponentSize(accessor.componentType);
    if (layout->componentSize == 0) {
        return ctx.fail(name + ": VALUE_NOT_IN_LIST: component type " +
                        std::to_string(accessor.componentType) +
                        " is not a glTF 2.0 component type");
    }
    // §5.1 accessor.normalized: MUST NOT be true for FLOAT or UNSIGNED_INT.
    if (accessor.normalized &&
        (accessor.componentType == kFloat || accessor.componentType == kUnsignedInt)) {
        return ctx.fail(name + ": ACCESSOR_NORMALIZED_INVALID: " +
                        componentName(accessor.componentType) + " components cannot be normalized");
    }
    layout->normalized = accessor.normalized;
    if (accessor.count == 0) {
        return ctx.fail(name + ": VALUE_NOT_IN_RANGE: count is 0 (glTF requires at least 1)");
    }
    if (accessor.count > maxCount) {
        return ctx.fail(name + ": " + str(accessor.count) + " elements, more than the limit of " +
                        str(maxCount));
    }
    layout->count = accessor.count;
    const uint64_t elementSize = uint64_t{layout->components} * layout->componentSize;

    if (accessor.bufferView >= 0) {
        const uint8_t* data = nullptr;
        uint64_t viewLength = 0;
        uint64_t viewStride = 0;
        if (!viewBytes(ctx, accessor.bufferView, name, &data, &viewLength, &viewStride)) {
            return false;
        }
        // §3.6.2.4: byteStride 0 (undefined) means tightly packed; otherwise elements must
        // not overlap and components stay aligned to their size.
        layout->stride = viewStride == 0 ? elementSize : viewStride;
        if (viewStride != 0 &&
            (viewStride < elementSize || viewStride % layout->componentSize != 0)) {
            return ctx.fail(name + ": ACCESSOR_SMALL_BYTESTRIDE: bufferView " +
                            std::to_string(accessor.bufferView) + " has byteStride " +
                            str(viewStride) + ", but " + typeName(accessor.type) + " of " +
                            componentName(accessor.componentType) + " needs a stride of at least " +
                            str(elementSize) + " that is a multiple of " +
                            str(layout->componentSize));
        }
        // §3.6.2.4: the accessor's offset, and its offset within the buffer, MUST be
        // multiples of the component size.
        const std::string accessorName = "accessors[" + std::to_string(index) + "]";
        if (accessor.byteOffset % layout->componentSize != 0) {
            return ctx.fail(accessorName +
                            ".byteOffset: ACCESSOR_OFFSET_ALIGNMENT: " + str(accessor.byteOffset) +
                            " is not a multiple of " + str(layout->componentSize) +
                            " (the size of " + componentName(accessor.componentType) + ")");
        }
        const uint64_t viewOffset =
            ctx.model.bufferViews[static_cast<size_t>(accessor.bufferView)].byteOffset;
        if ((viewOffset + accessor.byteOffset) % layout->componentSize != 0) {
            return ctx.fail(accessorName + ": ACCESSOR_TOTAL_OFFSET_ALIGNMENT: bufferView " +
                            std::to_string(accessor.bufferView) + " byteOffset " + str(viewOffset) +
                            " + accessor byteOffset " + str(accessor.byteOffset) +
                            " is not a multiple of " + str(layout->componentSize));
        }
        // byteOffset + (count - 1) * stride + elementSize <= byteLength, without wrapping.
        uint64_t elementsEnd = 0;
        uint64_t needed = 0;
        const bool fits =
            checkedMulAdd(accessor.count - 1, layout->stride, elementSize, &elementsEnd) &&
            checkedAdd(elementsEnd, accessor.byteOffset, &needed);
        if (!fits || needed > viewLength) {
            return ctx.fail(name + ": ACCESSOR_TOO_LONG: bufferView " +
                            std::to_string(accessor.bufferView) + " is " + str(viewLength) +
                            " bytes but the accessor needs " +
                            (fits ? str(needed) : std::string("more than 2^64")));
        }
        layout->data = data + accessor.byteOffset;
    } else {
        layout->data = nullptr;
        layout->stride = elementSize;
    }

    if (accessor.sparse.isSparse) {
        if (!layoutSparse(ctx, index, accessor, elementSize, layout)) {
            return false;
        }
    }
    return true;
}

}  // namespace

const char* componentName(int componentType) {
    switch (componentType) {
        case kByte:
            return "BYTE";
        case kUnsignedByte:
            return "UNSIGNED_BYTE";
        case kShort:
            return "SHORT";
        case kUnsignedShort:
            return "UNSIGNED_SHORT";
        case kUnsignedInt:
            return "UNSIGNED_INT";
        case kFloat:
            return "FLOAT";
        default:
            return "an unknown component type";
    }
}

// Components of the vector types, and of MAT4: a skin's inverse bind matrices, which are FLOAT
// (§3.7.3.1), so their columns need no padding. MAT2 and MAT3 of 1- or 2-byte components would
// need the column padding rules of §3.6.2.4; nothing vkmorph reads uses them, so they are not
// decoded.
uint32_t typeComponents(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        case TINYGLTF_TYPE_MAT4:
            return 16;
        default:
            return 0;
    }
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "an unknown type";
    }
}

bool checkedMulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t* out) {
    if (b != 0 && a > (kMaxU64 - c) / b) {
        return false;
    }
    *out = a * b + c;
    return true;
}

bool checkedAdd(uint64_t a, uint64_t b, uint64_t* out) {
    if (a > kMaxU64 - b) {
        return false;
    }
    *out = a + b;
    return true;
}

uint32_t readUnsigned(const uint8_t* p, int componentType) {
    return readLittleEndian(p, gltfComponentSize(componentType));
}

bool checkAccessorIndex(Context& ctx, int index, const std::string& user) {
    if (index < 0 || static_cast<size_t>(index) >= ctx.model.accessors.size()) {
        return ctx.fail(user + ": UNRESOLVED_REFERENCE: refers to accessor " +
                        std::to_string(index) + ", but the file has " +
                        str(ctx.model.accessors.size()) + " accessors");
    }
    return true;
}

bool viewBytes(Context& ctx, int viewIndex, const std::string& user, const uint8_t** data,
               uint64_t* length, uint64_t* stride) {
    if (viewIndex < 0 || static_cast<size_t>(viewIndex) >= ctx.model.bufferViews.size()) {
        return ctx.fail(user + ": UNRESOLVED_REFERENCE: bufferView " + std::to_string(viewIndex) +
                        " does not exist (the file has " + str(ctx.model.bufferViews.size()) + ")");
    }
    const tinygltf::BufferView& view = ctx.model.bufferViews[static_cast<size_t>(viewIndex)];
    const std::string name = "bufferView " + std::to_string(viewIndex);
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= ctx.model.buffers.size()) {
        return ctx.fail(name + ": UNRESOLVED_REFERENCE: buffer " + std::to_string(view.buffer) +
                        " does not exist (the file has " + str(ctx.model.buffers.size()) + ")");
    }
    const tinygltf::Buffer& buffer = ctx.model.buffers[static_cast<size_t>(view.buffer)];
    uint64_t end = 0;
    if (!checkedAdd(view.byteOffset, view.byteLength, &end) || end > buffer.data.size()) {
        return ctx.fail(name + ": BUFFER_VIEW_TOO_LONG: bytes " + str(view.byteOffset) + " + " +
                        str(view.byteLength) + " do not fit in buffer " +
                        std::to_string(view.buffer) + " (" + str(buffer.data.size()) + " bytes)");
    }
    *data = buffer.data.data() + view.byteOffset;
    *length = view.byteLength;
    *stride = view.byteStride;
    return true;
}

// Decodes accessor `index` (already range-checked) to floats.
bool decodeFloats(Context& ctx, int index, uint64_t maxCount, FloatData* out, bool keepSparse) {
    AccessorLayout layout;
    if (!layoutAccessor(ctx, index, maxCount, &layout)) {
        return false;
    }
    const int type = layout.componentType;
    const bool normalized = layout.normalized;
    const auto convert = [type, normalized](const uint8_t* p) {
        return readComponent(p, type, normalized);
    };
    out->sparse = false;
    out->sparseIndices.clear();
    if (keepSparse && layout.sparseCount > 0 && baseIsPositiveZero(layout, convert)) {
        readSparseEntries(layout, convert, out);
    } else {
        readAccessor(layout, convert, &out->values);
    }
    out->components = layout.components;
    out->count = layout.count;
    // NaN or infinity would poison bounds, blending and animation alike; the glTF
    // validator reports them as errors too.
    for (size_t i = 0; i < out->values.size(); ++i) {
        if (!std::isfinite(out->values[i])) {
            const uint64_t element =
                out->sparse ? out->sparseIndices[i / layout.components] : i / layout.components;
            return ctx.fail("accessor " + std::to_string(index) +
                            ": ACCESSOR_INVALID_FLOAT: element " + str(element) +
                            " is not a finite number");
        }
    }
    if (!out->sparse || out->sparseIndices.size() == layout.count) {
        return checkBounds(ctx, index, layout, out->values);
    }
    // The unlisted elements are zeros, and count for min and max like the listed ones.
    std::vector<float> listedAndZero = out->values;
    listedAndZero.resize(listedAndZero.size() + layout.components, 0.0f);
    return checkBounds(ctx, index, layout, listedAndZero);
}

// Decodes an index accessor exactly (floats cannot hold every uint32).
bool decodeIndices(Context& ctx, int index, const std::string& user, std::vector<uint32_t>* out) {
    if (!checkAccessorIndex(ctx, index, user + " indices")) {
        return false;
    }
    const tinygltf::Accessor& accessor = ctx.model.accessors[static_cast<size_t>(index)];
    // §3.7.2.1: indices are SCALAR UNSIGNED_BYTE/SHORT/INT, not normalized.
    if (accessor.type != TINYGLTF_TYPE_SCALAR ||
        (accessor.componentType != kUnsignedByte && accessor.componentType != kUnsignedShort &&
         accessor.componentType != kUnsignedInt) ||
        accessor.normalized) {
        return ctx.fail(
            user + ": MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT: indices accessor " +
            std::to_string(index) + " is " + typeName(accessor.type) + " of " +
            componentName(accessor.componentType) + (accessor.normalized ? " (normalized)" : "") +
            "; expected SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    }
    AccessorLayout layout;
    if (!layoutAccessor(ctx, index, kMaxU64, &layout) ||
        !checkNoStride(ctx, index, "MESH_PRIMITIVE_INDICES_ACCESSOR_WITH_BYTESTRIDE")) {
        return false;
    }
    const int type = layout.componentType;
    readAccessor(
        layout, [type](const uint8_t* p) { return readUnsigned(p, type); }, out);
    return true;
}

// Buffer views of indices and of animation data MUST NOT have a byteStride (§5.11). The
// stride is honoured as written, so the data still has one reading.
bool checkNoStride(Context& ctx, int index, const char* code) {
    const tinygltf::Accessor& accessor = ctx.model.accessors[static_cast<size_t>(index)];
    if (accessor.bufferView < 0 ||
        ctx.model.bufferViews[static_cast<size_t>(accessor.bufferView)].byteStride == 0) {
        return true;
    }
    return ctx.recoverable("bufferViews[" + std::to_string(accessor.bufferView) + "].byteStride",
                           code,
                           "accessor " + std::to_string(index) +
                               " may not use a buffer view with byteStride; the stride is used");
}

}  // namespace morph::io::gltf
