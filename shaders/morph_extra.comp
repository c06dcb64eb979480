#version 450
#extension GL_GOOGLE_include_directive : require
// The GPU morph of one extra glTF attribute (TANGENT, TEXCOORD_n, COLOR_n): one invocation per
// vertex writes neutral + sum_k w_k delta_k, then the attribute's fix-up. The renderer draws with
// positions and normals only, so this pass is what morphs the rest on the device; its C++ side
// is morph::render::ExtraAttributeMorph, its reference morph::blendExtraAttribute.
#include "layout.h"

layout(local_size_x = MORPH_WORKGROUP_SIZE) in;

// Flags: must equal kExtraFlagClamp / kExtraFlagTangent in src/render/extra_attribute_morph.cpp.
#define EXTRA_FLAG_CLAMP 1u    // COLOR_n: clamp every component to [0, 1]
#define EXTRA_FLAG_TANGENT 2u  // TANGENT: renormalize xyz, keep the neutral w

// Mirrors ExtraPushConstants in src/render/extra_attribute_morph.cpp (16 bytes): its own block,
// not MorphPush, because none of the transform or pushed-weight fields apply here.
layout(push_constant) uniform ExtraPush {
    uint vertexCount;  // V
    uint components;   // C, 1..4 (checked on the C++ side)
    uint activeCount;  // entries of the active list
    uint flags;
} pc;

// Neutral values, neutral[v * C + c].
layout(std430, set = 0, binding = 0) readonly buffer NeutralBlock {
    float neutral[];
};

// Target-major deltas of only the targets that move this attribute, in target order: slot s
// holds deltas[(s * V + v) * C + c]. Targets without deltas take no memory at all.
layout(std430, set = 0, binding = 1) readonly buffer DeltaBlock {
    float deltas[];
};

// The active list: (slot, weight bits) of the targets with a nonzero weight and deltas, in
// increasing target order, so the sum adds the same terms in the same order as the CPU.
layout(std430, set = 0, binding = 2) readonly buffer ActiveBlock {
    uvec2 activeTargets[];
};

layout(std430, set = 0, binding = 3) writeonly buffer OutputBlock {
    float morphed[];
};

void main() {
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertexCount) {
        return;
    }
    uint count = min(pc.components, 4u);
    uint base = v * pc.components;
    // `precise` forbids fusing w * d + sum into an fma: the CPU reference rounds the product and
    // then the sum, and matching that keeps the two within an ulp or so instead of drifting.
    precise float value[4] = float[4](0.0, 0.0, 0.0, 0.0);
    for (uint c = 0u; c < count; ++c) {
        value[c] = neutral[base + c];
    }
    for (uint i = 0u; i < pc.activeCount; ++i) {
        uint slot = activeTargets[i].x;
        float w = uintBitsToFloat(activeTargets[i].y);
        uint deltaBase = (slot * pc.vertexCount + v) * pc.components;
        for (uint c = 0u; c < count; ++c) {
            value[c] = value[c] + w * deltas[deltaBase + c];
        }
    }
    if ((pc.flags & EXTRA_FLAG_CLAMP) != 0u) {
        // COLOR_n is RGB or RGBA in [0, 1]; weights outside [0, 1], or summing past 1, would
        // otherwise overshoot.
        for (uint c = 0u; c < count; ++c) {
            value[c] = clamp(value[c], 0.0, 1.0);
        }
    } else if ((pc.flags & EXTRA_FLAG_TANGENT) != 0u && count >= 3u) {
        // Tangent displacements are xyz only: w is the handedness sign and stays the neutral's,
        // whatever the deltas hold in their fourth slot. A cancelled direction keeps the neutral
        // one, with the normals' threshold. 1 / sqrt then multiply, as the CPU does.
        precise float lengthSquared =
            value[0] * value[0] + value[1] * value[1] + value[2] * value[2];
        if (lengthSquared > MORPH_MIN_NORMAL_LENGTH_SQ) {
            float inverseLength = 1.0 / sqrt(lengthSquared);
            for (uint c = 0u; c < 3u; ++c) {
                value[c] = value[c] * inverseLength;
            }
        } else {
            for (uint c = 0u; c < 3u; ++c) {
                value[c] = neutral[base + c];
            }
        }
        if (count == 4u) {
            value[3] = neutral[base + 3u];
        }
    }
    for (uint c = 0u; c < count; ++c) {
        morphed[base + c] = value[c];
    }
}
