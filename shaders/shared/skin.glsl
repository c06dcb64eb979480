// Linear blend skinning after the morph (glTF 2.0 §3.7.3), as morph::skinVertices computes it
// (src/core/skin.h): S_v = sum_i w_i J[j_i] over the vertex's influences in order, zero weights
// skipped; p' = S_v (p, 1); n' = normalize(sign(det) cof(S_v) n); t' = normalize(S_v t). Every
// sum and product is `precise` and written in the C++ reference's order, so nothing is fused
// or reassociated.
//
// The vertex's influences are render::SkinInfluenceBuffer's texel buffer: per vertex and JOINTS_n set,
// one RGBA32UI texel of joint indices, then one of the weights' float bits. The joint matrices
// of the instance, one mat4 each, are a storage buffer written per frame.
#include "layout.h"

layout(set = 0, binding = MORPH_BINDING_SKIN_INFLUENCES) uniform usamplerBuffer skinInfluences;
layout(std430, set = 0, binding = MORPH_BINDING_JOINTS) readonly buffer JointBlock {
    mat4 jointMatrices[];
};

layout(constant_id = MORPH_SPEC_SKIN_SETS) const uint kSkinSets = 0u;

// A constant false for a mesh without a skin, so the compiler drops every skinning branch.
bool isSkinned() {
    return kSkinSets != 0u && (pc.flags & MORPH_FLAG_SKINNED) != 0u;
}

mat4 skinMatrix(uint v) {
    uint sets = kSkinSets;
    // The loader checked every weighted joint against the skin; the clamp keeps a read in the
    // buffer whatever the data.
    uint lastJoint = uint(jointMatrices.length()) - 1u;
    precise vec4 sum[4] = vec4[4](vec4(0.0), vec4(0.0), vec4(0.0), vec4(0.0));
    for (uint s = 0u; s < sets; ++s) {
        int texel = int(2u * (v * sets + s));
        uvec4 joints = texelFetch(skinInfluences, texel);
        vec4 weights = uintBitsToFloat(texelFetch(skinInfluences, texel + 1));
        for (uint i = 0u; i < 4u; ++i) {
            float w = weights[i];
            if (w != 0.0) {
                mat4 m = jointMatrices[min(joints[i], lastJoint)];
                for (int c = 0; c < 4; ++c) {
                    sum[c] = sum[c] + w * m[c];
                }
            }
        }
    }
    return mat4(sum[0], sum[1], sum[2], sum[3]);
}

vec3 skinPosition(mat4 s, vec3 p) {
    precise vec3 result = s[0].xyz * p.x + s[1].xyz * p.y + s[2].xyz * p.z + s[3].xyz;
    return result;
}

// v / |v| as v * (1 / sqrt(v.v)); `fallback` when |v|^2 is at most the normals' threshold.
vec3 skinNormalized(vec3 v, vec3 fallback) {
    precise float lengthSquared = v.x * v.x + v.y * v.y + v.z * v.z;
    if (!(lengthSquared > MORPH_MIN_NORMAL_LENGTH_SQ)) {
        return fallback;
    }
    float inverseLength = 1.0 / sqrt(lengthSquared);
    precise vec3 result = v * inverseLength;
    return result;
}

vec3 skinCross(vec3 a, vec3 b) {
    precise vec3 result =
        vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
    return result;
}

vec3 skinNormal(mat4 s, vec3 n) {
    vec3 a = s[0].xyz;
    vec3 b = s[1].xyz;
    vec3 c = s[2].xyz;
    vec3 bc = skinCross(b, c);
    vec3 ca = skinCross(c, a);
    vec3 ab = skinCross(a, b);
    precise float det = a.x * bc.x + a.y * bc.y + a.z * bc.z;
    precise vec3 result = bc * n.x + ca * n.y + ab * n.z;
    if (det < 0.0) {
        result = -result;
    }
    return skinNormalized(result, n);
}

vec3 skinTangent(mat4 s, vec3 t) {
    precise vec3 result = s[0].xyz * t.x + s[1].xyz * t.y + s[2].xyz * t.z;
    return skinNormalized(result, t);
}
