#version 450
#extension GL_GOOGLE_include_directive : require
// The bench's device roofline (render::measureDeviceCopy): the bytes morph.comp moves for one
// configuration, moved through the same kinds of views and in the same code shape, with no
// arithmetic. Per vertex it reads the neutral vertex (two 12-byte texels), `terms` dense delta
// texels (target-major, texel slot * vertexCount + v, the first kLeadingTerms in straight-line
// code and the rest in a loop, as morph.comp does) and writes six words into a storage buffer.
// The deltas' raw words are XORed into the neutral position's: that keeps every load live
// without a float operation, so what it measures is the memory and view traffic alone.
#include "layout.h"

layout(local_size_x = MORPH_WORKGROUP_SIZE) in;

layout(constant_id = 0) const uint kLeadingTerms = 0u;
// 32-bit words of one delta texel: 3 (f32, RGB32) or 2 (the 16-bit formats, RG32).
layout(constant_id = 1) const uint kDeltaWords = 3u;

layout(push_constant) uniform CopyPush {
    uint vertexCount;
    uint terms;
} pc;

layout(set = 0, binding = 0) uniform usamplerBuffer neutralVertices;  // R32G32B32_UINT
layout(set = 0, binding = 1) uniform usamplerBuffer deltas;
layout(std430, set = 0, binding = 2) writeonly buffer OutputBlock {
    uint copied[];
};

uvec3 deltaWords(uint term, uint v) {
    uvec4 texel = texelFetch(deltas, int(term * pc.vertexCount + v));
    return kDeltaWords == 3u ? texel.xyz : uvec3(texel.xy, 0u);
}

void main() {
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertexCount) {
        return;
    }
    uvec3 position = texelFetch(neutralVertices, int(2u * v)).xyz;
    uvec3 normal = texelFetch(neutralVertices, int(2u * v + 1u)).xyz;
    for (uint j = 0u; j < kLeadingTerms; ++j) {
        position ^= deltaWords(j, v);
    }
    for (uint j = kLeadingTerms; j < pc.terms; ++j) {
        position ^= deltaWords(j, v);
    }
    uint base = v * MORPH_FLOATS_PER_VERTEX;
    copied[base] = position.x;
    copied[base + 1u] = position.y;
    copied[base + 2u] = position.z;
    copied[base + 3u] = normal.x;
    copied[base + 4u] = normal.y;
    copied[base + 5u] = normal.z;
}
