// How a shader reads the morph targets: the one place that knows the delta layout and binding
// scheme (its C++ side is morph::render::MorphTargetBuffers). Include after morph_common.glsl.
//
// Layout: target-major, deltas[(k * vertexCount + v) * 6 + c], c = position xyz, normal xyz.
// Target-major keeps each target's deltas contiguous, so targets with weight zero are skipped
// without touching their memory.

layout(std430, set = 0, binding = MORPH_BINDING_DELTAS) readonly buffer DeltaBlock {
    float deltas[];
};

// For more than MORPH_MAX_PUSHED_WEIGHTS targets: the active list, the targets whose weight is
// not zero, in increasing target order, as (target index, weight bits) pairs. pc.targetCount
// then counts the entries, so 1024 targets of which 3 are active cost 3 iterations.
layout(std430, set = 0, binding = MORPH_BINDING_WEIGHTS) readonly buffer ActiveTargetBlock {
    uvec2 activeTargets[];
};

// The (target, weight) of loop step i.
void morphTerm(uint i, out uint k, out float w) {
    if (pc.weightsInBuffer != 0u) {
        k = activeTargets[i].x;
        w = uintBitsToFloat(activeTargets[i].y);
        return;
    }
    k = i;
    // The clamp never changes a value (i < MORPH_MAX_PUSHED_WEIGHTS here), but keeps the index
    // in range even where a compiler evaluates this load speculatively: on lavapipe, an
    // out-of-range dynamic index into the push-constant block from the untaken side of this
    // branch made the invocation write nothing (caught by tests/gpu/morph_paths_test.cpp, K=5).
    w = pc.pushedWeights[min(i, uint(MORPH_MAX_PUSHED_WEIGHTS - 1))];
}

// p_out = p1 + sum_k w_k d_k, n_out = normalize(n1 + sum_k w_k dn_k): the blend of docs/FORMULAS.md,
// summed in target order exactly as morph::blendMorphTargets does on the CPU (which also skips
// zero weights, so both add the same terms in the same order).
void applyMorphTargets(uint v, inout vec3 position, inout vec3 normal) {
    vec3 neutralNormal = normal;
    for (uint i = 0u; i < pc.targetCount; ++i) {
        uint k;
        float w;
        morphTerm(i, k, w);
        if (w == 0.0) {
            continue;  // uniform across the draw: no divergence, and no memory traffic
        }
        uint base = (k * pc.vertexCount + v) * MORPH_FLOATS_PER_VERTEX;
        position += w * vec3(deltas[base], deltas[base + 1u], deltas[base + 2u]);
        normal += w * vec3(deltas[base + 3u], deltas[base + 4u], deltas[base + 5u]);
    }
    float lengthSquared = dot(normal, normal);
    normal = lengthSquared > MORPH_MIN_NORMAL_LENGTH_SQ ? normal / sqrt(lengthSquared)
                                                        : neutralNormal;
}
