// How a shader reads the morph targets: the one place that knows the delta layout and binding
// scheme (its C++ side is morph::render::MorphTargetBuffers). Include after morph_common.glsl.
//
// Layout: target-major, deltas[(k * vertexCount + v) * 6 + c], c = position xyz, normal xyz.
// Target-major keeps each target's deltas contiguous, so targets with weight zero are skipped
// without touching their memory.

layout(std430, set = 0, binding = MORPH_BINDING_DELTAS) readonly buffer DeltaBlock {
    float deltas[];
};

layout(std430, set = 0, binding = MORPH_BINDING_WEIGHTS) readonly buffer WeightBlock {
    float weights[];
};

float morphWeight(uint k) {
    if (pc.weightsInBuffer != 0u) {
        return weights[k];
    }
    // The clamp never changes a value (k < MORPH_MAX_PUSHED_WEIGHTS here), but keeps the index
    // in range even where a compiler evaluates this load speculatively: on lavapipe, an
    // out-of-range dynamic index into the push-constant block from the untaken side of this
    // branch made the invocation write nothing (caught by tests/gpu/morph_paths_test.cpp, K=5).
    return pc.pushedWeights[min(k, uint(MORPH_MAX_PUSHED_WEIGHTS - 1))];
}

// p_out = p1 + sum_k w_k d_k, n_out = normalize(n1 + sum_k w_k dn_k): the lecture's blend,
// summed in target order exactly as morph::blendMorphTargets does on the CPU.
void applyMorphTargets(uint v, inout vec3 position, inout vec3 normal) {
    vec3 neutralNormal = normal;
    for (uint k = 0u; k < pc.targetCount; ++k) {
        float w = morphWeight(k);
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
