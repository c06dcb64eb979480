// How the difference vectors are stored on the GPU: 32-bit floats, half floats, or 16-bit
// integers with a per-target power-of-two scale ("snorm16"). Quantizing a MorphMesh replaces its
// deltas with the values the GPU will decode, so the CPU reference and every GPU path blend the
// very same numbers and stay bit-exact with each other; the error of the quantization itself is
// measured against the original mesh (quantizationError), not hidden between the paths.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/mesh.h"

namespace morph {

const char* toString(DeltaFormat format);
std::optional<DeltaFormat> parseDeltaFormat(std::string_view name);

// Bytes one stored xyz delta takes on the GPU: 12 for f32 (three floats), 8 for the 16-bit
// formats (three halves or int16s plus one unused, as texel buffers have no 48-bit formats).
uint32_t storedDeltaBytes(DeltaFormat format);

// The one decode of the 16-bit integer store, shared by the CPU reference (a Snorm16 mesh's
// deltas are these values) and every GPU path (morph_targets.glsl's decodeDelta times the term's
// scale, morph.vert's SSCALED delta streams likewise): delta = float(code) * scale, one IEEE
// multiply, which Vulkan rounds correctly, so every path blends the same bits. For a power-of-two
// scale the product is exact; for KHR_mesh_quantization's 1 / 32767 it is within half an ulp of
// the glTF formula code / 32767.
inline float decodeInt16Delta(int code, float scale) {
    return static_cast<float>(code) * scale;
}

// The code that decodeInt16Delta turns into `delta` with `scale`, if there is one: int16's range
// (-32768 included) and float(code) * scale == delta bit for bit. How the store recovers the
// codes of a Snorm16 mesh, and checks that the CPU's deltas are what the GPU will decode.
std::optional<int16_t> int16DeltaCode(float delta, float scale);

// The largest code of snorm16: codes run over [-32767, 32767], so zero is exact and the range is
// symmetric (-32768 is never produced).
inline constexpr int kSnorm16MaxCode = 32767;

// The per-target scale of snorm16: the smallest power of two s with maxAbs <= 32767 * s. A power
// of two makes code * s exact in float, so (w * s) * code, which a shader computes with w * s
// taken once per frame, rounds exactly like w * (code * s), the CPU's blend of the decoded delta.
// Zero for maxAbs == 0 (a target that does not move that attribute).
float snorm16Scale(float maxAbs);

// Replaces every delta of `mesh` by its decoded value in `format` and records the format and the
// snorm16 scales in the mesh. F32 leaves the values alone. A mesh already in Snorm16 (a
// KHR_mesh_quantization file's codes and scales) stays as it is for Snorm16: requantizing would
// only lose bits. Fails (false, *error set) when a
// delta is not representable: beyond 65504 in f16, or non-finite.
bool quantizeDeltas(MorphMesh& mesh, DeltaFormat format, std::string* error);

// The largest distance between a position delta of `quantized` and of `original` (same mesh
// before quantization), over every vertex and target: the per-unit-weight error bound.
float maxPositionDeltaError(const MorphMesh& original, const MorphMesh& quantized);

}  // namespace morph
