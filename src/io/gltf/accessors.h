// Accessor decoding (glTF 2.0 spec §3.6.2 "Accessors"), sparse substitution included
// (§3.6.2.3, sparse.cpp): every count, offset and stride is checked against its buffer view and
// buffer before a byte is read, and every decoded float is finite.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/gltf/context.h"

namespace morph::io::gltf {

const char* componentName(int componentType);  // "UNSIGNED_SHORT"
const char* typeName(int type);                // "VEC3"
uint32_t typeComponents(int type);             // 1 to 4 for SCALAR to VEC4, 16 for MAT4; else 0

// An accessor decoded to floats: `count` elements of `components` floats. Kept sparse
// (`sparse`, see decodeFloats): `values` holds the elements listed in sparseIndices (strictly
// increasing), and every other element is +0.0.
struct FloatData {
    std::vector<float> values;
    uint32_t components = 0;
    uint64_t count = 0;
    bool sparse = false;
    std::vector<uint32_t> sparseIndices;
};

// False (UNRESOLVED_REFERENCE, named after `user`) when accessor `index` does not exist.
bool checkAccessorIndex(Context& ctx, int index, const std::string& user);

// Decodes accessor `index` (already range-checked) to floats: normalized integers as the spec's
// table says, unnormalized ones as their value. `maxCount` bounds the element count before
// anything is allocated. Checks min/max (§5.1) once per accessor, as recoverable errors.
// With `keepSparse`, a sparse accessor (§3.6.2.3) whose base is all +0.0 (no bufferView, or one
// holding only zero bytes) is decoded to its substitutions alone (FloatData::sparse), so its
// cost follows its sparse count, not its element count; any other accessor is decoded dense.
bool decodeFloats(Context& ctx, int index, uint64_t maxCount, FloatData* out,
                  bool keepSparse = false);

// Decodes a primitive's index accessor exactly (floats cannot hold every uint32); `user` names
// the primitive.
bool decodeIndices(Context& ctx, int index, const std::string& user, std::vector<uint32_t>* out);

// Buffer views of indices and of animation data MUST NOT have a byteStride (§5.11): a
// recoverable error with `code`.
bool checkNoStride(Context& ctx, int index, const char* code);

// ---------------------------------------------------------------------------------------------
// Shared with sparse.cpp.

// Where an accessor's bytes are, after every offset and length has been checked.
struct AccessorLayout {
    const uint8_t* data = nullptr;  // element 0, or null: zeros (§5.1 accessor.bufferView)
    uint64_t stride = 0;
    uint64_t count = 0;
    uint32_t components = 0;
    uint32_t componentSize = 0;
    int componentType = 0;
    bool normalized = false;
    // Sparse substitution (§3.6.2.3): indices validated strictly increasing and below count;
    // values tightly packed, one element each.
    uint64_t sparseCount = 0;
    const uint8_t* sparseIndices = nullptr;
    int sparseIndexType = 0;
    const uint8_t* sparseValues = nullptr;
};

// Overflow-safe a * b + c and a + b: offsets, counts and strides come straight from the file,
// so they must not wrap before they are compared with a buffer length.
bool checkedMulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t* out);
bool checkedAdd(uint64_t a, uint64_t b, uint64_t* out);

// One little-endian unsigned component of an integer component type.
uint32_t readUnsigned(const uint8_t* p, int componentType);

// The bytes of buffer view `viewIndex`, checked against its buffer; `user` names the referrer.
bool viewBytes(Context& ctx, int viewIndex, const std::string& user, const uint8_t** data,
               uint64_t* length, uint64_t* stride);

// Validates accessor `index`'s sparse part and fills the sparse fields of *layout.
bool layoutSparse(Context& ctx, int index, const tinygltf::Accessor& accessor, uint64_t elementSize,
                  AccessorLayout* layout);

}  // namespace morph::io::gltf
