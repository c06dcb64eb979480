// Sparse accessors (glTF 2.0 spec §3.6.2.3): a count of substitutions, with tightly packed
// indices and values in buffer views of their own, applied over the dense data or over zeros.
#include "io/gltf/accessors.h"

namespace morph::io::gltf {

bool layoutSparse(Context& ctx, int index, const tinygltf::Accessor& accessor, uint64_t elementSize,
                  AccessorLayout* layout) {
    const std::string name = "accessor " + std::to_string(index);
    const auto& sparse = accessor.sparse;
    if (sparse.count < 1 || static_cast<uint64_t>(sparse.count) > accessor.count) {
        return ctx.fail(name + ": ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE: sparse count " +
                        std::to_string(sparse.count) +
                        " must be between 1 and the accessor's count " + str(accessor.count));
    }
    const auto sparseCount = static_cast<uint64_t>(sparse.count);
    const int indexType = sparse.indices.componentType;
    if (indexType != kUnsignedByte && indexType != kUnsignedShort && indexType != kUnsignedInt) {
        return ctx.fail(
            name +
            ": VALUE_NOT_IN_LIST: sparse indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or "
            "UNSIGNED_INT, not " +
            std::string(componentName(indexType)));
    }
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
        return ctx.fail(name + ": negative sparse byteOffset");
    }
    const uint32_t indexSize = gltfComponentSize(indexType);
    const uint32_t valueSize = gltfComponentSize(accessor.componentType);
    const std::string sparseName = "accessors[" + std::to_string(index) + "].sparse";
    const auto aligned = [&](const char* part, int viewIndex, int byteOffset,
                             uint32_t componentSize) {
        const std::string where = sparseName + "." + part;
        if (byteOffset % componentSize != 0) {
            return ctx.fail(
                where + ".byteOffset: ACCESSOR_OFFSET_ALIGNMENT: " + std::to_string(byteOffset) +
                " is not a multiple of " + str(componentSize));
        }
        if (viewIndex >= 0 && static_cast<size_t>(viewIndex) < ctx.model.bufferViews.size() &&
            (ctx.model.bufferViews[static_cast<size_t>(viewIndex)].byteOffset +
             static_cast<uint64_t>(byteOffset)) %
                    componentSize !=
                0) {
            return ctx.fail(where + ": ACCESSOR_TOTAL_OFFSET_ALIGNMENT: bufferView " +
                            std::to_string(viewIndex) + " byteOffset + byteOffset " +
                            std::to_string(byteOffset) + " is not a multiple of " +
                            str(componentSize));
        }
        return true;
    };
    if (!aligned("indices", sparse.indices.bufferView, sparse.indices.byteOffset, indexSize) ||
        !aligned("values", sparse.values.bufferView, sparse.values.byteOffset, valueSize)) {
        return false;
    }

    // Sparse index and value views are tightly packed (§3.6.2.3): `count` elements of `size`
    // bytes from the part's byteOffset must lie inside its view.
    const auto partBytes = [&](const char* part, int viewIndex, int byteOffset, uint64_t size,
                               const uint8_t** data) {
        uint64_t length = 0;
        uint64_t ignoredStride = 0;
        if (!viewBytes(ctx, viewIndex, name + " sparse " + part, data, &length, &ignoredStride)) {
            return false;
        }
        uint64_t needed = 0;
        if (!checkedMulAdd(sparseCount, size, static_cast<uint64_t>(byteOffset), &needed) ||
            needed > length) {
            return ctx.fail(name + ": ACCESSOR_TOO_LONG: sparse " + part + " bufferView " +
                            std::to_string(viewIndex) + " is " + str(length) + " bytes but the " +
                            part + " need " + str(needed));
        }
        *data += byteOffset;
        return true;
    };
    const uint8_t* indexData = nullptr;
    const uint8_t* valueData = nullptr;
    if (!partBytes("indices", sparse.indices.bufferView, sparse.indices.byteOffset, indexSize,
                   &indexData) ||
        !partBytes("values", sparse.values.bufferView, sparse.values.byteOffset, elementSize,
                   &valueData)) {
        return false;
    }

    // §3.6.2.3: indices MUST strictly increase and be below the accessor's count.
    uint64_t previous = 0;
    for (uint64_t s = 0; s < sparseCount; ++s) {
        const uint64_t value = readUnsigned(indexData + s * indexSize, indexType);
        if (value >= accessor.count) {
            return ctx.fail(name + ": ACCESSOR_SPARSE_INDEX_OOB: sparse index " + str(s) + " is " +
                            str(value) + ", but the accessor has " + str(accessor.count) +
                            " elements");
        }
        if (s > 0 && value <= previous) {
            return ctx.fail(name +
                            ": ACCESSOR_SPARSE_INDICES_NON_INCREASING: sparse indices must "
                            "strictly increase, but index " +
                            str(s) + " is " + str(value) + " after " + str(previous));
        }
        previous = value;
    }
    layout->sparseCount = sparseCount;
    layout->sparseIndices = indexData;
    layout->sparseIndexType = indexType;
    layout->sparseValues = valueData;
    return true;
}

}  // namespace morph::io::gltf
