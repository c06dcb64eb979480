// How a shader reads the morph targets: the one place that knows the delta layout and binding
// scheme (its C++ side is morph::render::MorphTargetBuffers). Include after morph_common.glsl.
//
// Why texel buffers: a uniform texel buffer may hold maxTexelBufferElements texels (2^27 on
// most devices, lavapipe included) where a storage buffer stops at maxStorageBufferRange
// (128 MiB on lavapipe), and on lavapipe a texel fetch loads a whole xyz delta at once where a
// storage-buffer read loads one 32-bit word per lane at a time. The texels are raw uints, so
// one sampler type serves every stored format and the shader decodes them exactly.
//
// Dense targets: target-major, texel slot * vertexCount + v, so a target with weight zero is
// skipped without touching its memory. Only targets that move normals have a normal slot. A
// store too big for one texel view (maxTexelBufferElements) or one buffer
// (maxMemoryAllocationSize) is split by slot: view s / kSlotsPerView holds slot s at
// (s % kSlotsPerView) * vertexCount + v.
// Sparse targets: per vertex v, sparseIndex[v] .. sparseIndex[v + 1] are its entries, sorted
// by target; entry e's target is sparseIndex[vertexCount + 1 + e], its deltas are
// sparsePositions[e] and sparseNormals[e]. The cost is one entry per moved vertex.
// Extra attributes (TANGENT, TEXCOORD_n, COLOR_n): f32 values in one neutral array and one
// delta array, each attribute and each (target, attribute) block at the offset the extra table
// gives (layout.h); only the blocks of targets that move an attribute are stored.

// The store's shape (layout.h, MORPH_SPEC_*): the pipeline is built for the mesh it draws.
layout(constant_id = MORPH_SPEC_DELTA_FORMAT) const uint kDeltaFormat = MORPH_DELTA_F32;
layout(constant_id = MORPH_SPEC_ACTIVE_LIST) const bool kActiveList = true;
layout(constant_id = MORPH_SPEC_SPARSE) const bool kSparse = false;
layout(constant_id = MORPH_SPEC_DENSE_NORMALS) const bool kDenseNormals = false;
layout(constant_id = MORPH_SPEC_EXTRAS) const bool kExtras = false;
layout(constant_id = MORPH_SPEC_DENSE_VIEWS) const uint kDenseViews = 1u;
// Slots per dense view when kDenseViews > 1 (each view but the last is full).
layout(constant_id = MORPH_SPEC_SLOTS_PER_VIEW) const uint kSlotsPerView = 65535u;

layout(set = 0, binding = MORPH_BINDING_DELTAS) uniform usamplerBuffer deltaPositions;
layout(set = 0, binding = MORPH_BINDING_DELTAS_MORE) uniform usamplerBuffer deltaPositions1;
layout(set = 0, binding = MORPH_BINDING_DELTAS_MORE + 1) uniform usamplerBuffer deltaPositions2;
layout(set = 0, binding = MORPH_BINDING_DELTAS_MORE + 2) uniform usamplerBuffer deltaPositions3;
layout(set = 0, binding = MORPH_BINDING_DELTA_NORMALS) uniform usamplerBuffer deltaNormals;
layout(set = 0, binding = MORPH_BINDING_DELTA_NORMALS_MORE) uniform usamplerBuffer deltaNormals1;
layout(set = 0, binding = MORPH_BINDING_DELTA_NORMALS_MORE + 1) uniform usamplerBuffer deltaNormals2;
layout(set = 0, binding = MORPH_BINDING_DELTA_NORMALS_MORE + 2) uniform usamplerBuffer deltaNormals3;
layout(set = 0, binding = MORPH_BINDING_SPARSE_INDEX) uniform usamplerBuffer sparseIndex;
layout(set = 0, binding = MORPH_BINDING_SPARSE_POSITIONS) uniform usamplerBuffer sparsePositions;
layout(set = 0, binding = MORPH_BINDING_SPARSE_NORMALS) uniform usamplerBuffer sparseNormals;

// For more than MORPH_MAX_PUSHED_WEIGHTS targets (or snorm16, or sparse targets): the active
// list, the targets whose weight is not zero, in increasing target order. Entry: target index,
// position slot | normal slot << 16 (MORPH_SLOT_* for none and sparse), and the bits of the
// position and normal weights (both w). For snorm16, entry pc.targetCount + i holds term i's
// position and normal scales (layout.h). pc.targetCount counts the terms, so 1024 targets of
// which 3 are active cost 3 iterations.
layout(std140, set = 0, binding = MORPH_BINDING_WEIGHTS) uniform ActiveTargetBlock {
    uvec4 activeTargets[MORPH_MAX_ACTIVE_TARGETS];
};
layout(std430, set = 0, binding = MORPH_BINDING_WEIGHTS_OVERFLOW) readonly buffer ActiveOverflow {
    uvec4 overflowTargets[];
};
layout(set = 0, binding = MORPH_BINDING_EXTRA_TABLE) uniform usamplerBuffer extraTable;
layout(set = 0, binding = MORPH_BINDING_EXTRA_NEUTRAL) uniform usamplerBuffer extraNeutral;
layout(set = 0, binding = MORPH_BINDING_EXTRA_DELTAS) uniform usamplerBuffer extraDeltas;

uvec4 activeEntry(uint i) {
    return i < MORPH_MAX_ACTIVE_TARGETS ? activeTargets[i]
                                        : overflowTargets[i - MORPH_MAX_ACTIVE_TARGETS];
}

struct MorphTerm {
    uint target;
    uint positionSlot;
    uint normalSlot;
    float positionWeight;
    float normalWeight;
    float positionScale;  // what a decoded delta is multiplied by: snorm16's scale, else 1
    float normalScale;
};

uint deltaFormat() {
    return kDeltaFormat;
}

// Dense slot `slot` of vertex v, from the view that holds it. The view is uniform across the
// draw or dispatch (the slot comes from the weights), so a device branches once; lavapipe
// executes every view's fetch (masked), which is why one view is the common case.
uvec4 densePosition(uint slot, uint v) {
    if (kDenseViews == 1u) {
        return texelFetch(deltaPositions, int(slot * pc.vertexCount + v));
    }
    uint view = slot / kSlotsPerView;
    int texel = int((slot - view * kSlotsPerView) * pc.vertexCount + v);
    uvec4 value = uvec4(0u);
    if (view == 0u) {
        value = texelFetch(deltaPositions, texel);
    } else if (view == 1u) {
        value = texelFetch(deltaPositions1, texel);
    } else if (kDenseViews > 2u && view == 2u) {
        value = texelFetch(deltaPositions2, texel);
    } else if (kDenseViews > 3u) {
        value = texelFetch(deltaPositions3, texel);
    }
    return value;
}

uvec4 denseNormal(uint slot, uint v) {
    if (kDenseViews == 1u) {
        return texelFetch(deltaNormals, int(slot * pc.vertexCount + v));
    }
    uint view = slot / kSlotsPerView;
    int texel = int((slot - view * kSlotsPerView) * pc.vertexCount + v);
    uvec4 value = uvec4(0u);
    if (view == 0u) {
        value = texelFetch(deltaNormals, texel);
    } else if (view == 1u) {
        value = texelFetch(deltaNormals1, texel);
    } else if (kDenseViews > 2u && view == 2u) {
        value = texelFetch(deltaNormals2, texel);
    } else if (kDenseViews > 3u) {
        value = texelFetch(deltaNormals3, texel);
    }
    return value;
}

// The term of loop step i.
MorphTerm morphTerm(uint i) {
    MorphTerm term;
    if (kActiveList) {
        uvec4 entry = activeEntry(i);
        term.target = entry.x;
        term.positionSlot = entry.y & 0xffffu;
        term.normalSlot = entry.y >> 16;
        term.positionWeight = uintBitsToFloat(entry.z);
        term.normalWeight = uintBitsToFloat(entry.w);
        term.positionScale = 1.0;
        term.normalScale = 1.0;
        if (deltaFormat() == MORPH_DELTA_SNORM16) {
            uvec4 scales = activeEntry(pc.targetCount + i);
            term.positionScale = uintBitsToFloat(scales.x);
            term.normalScale = uintBitsToFloat(scales.y);
        }
        return term;
    }
    // Pushed weights: every target dense, slot k for its position; the normal slots count only
    // the targets that have normal deltas, so target k's is the number of such targets below k.
    term.target = i;
    term.positionSlot = i;
    uint below = pc.pushedNormalMask & ((1u << i) - 1u);
    term.normalSlot =
        ((pc.pushedNormalMask >> i) & 1u) != 0u ? uint(bitCount(below)) : MORPH_SLOT_NONE;
    // The clamp never changes a value (i < MORPH_MAX_PUSHED_WEIGHTS here), but keeps the index
    // in range even where a compiler evaluates this load speculatively: on lavapipe, an
    // out-of-range dynamic index into the push-constant block from the untaken side of this
    // branch made the invocation write nothing (caught by tests/gpu/morph_paths_test.cpp, K=5).
    term.positionWeight = pc.pushedWeights[min(i, uint(MORPH_MAX_PUSHED_WEIGHTS - 1))];
    term.normalWeight = term.positionWeight;
    term.positionScale = 1.0;  // pushed weights: f32 and f16 only
    term.normalScale = 1.0;
    return term;
}

// One stored delta as the float vector it encodes, times its term's scale. The raw decode is
// exact (bit moves, half to float, int16 to float) and the scale multiply is one correctly
// rounded IEEE product (x 1 for f32 and f16: exact), morph::decodeInt16Delta's, so the CPU
// reference, which blends the same decoded values (core/delta_format.h), agrees with the shader
// to the last bit.
vec3 decodeDelta(uvec4 texel, float scale) {
    uint format = deltaFormat();
    if (format == MORPH_DELTA_F32) {
        return uintBitsToFloat(texel.xyz);
    }
    if (format == MORPH_DELTA_F16) {
        return vec3(unpackHalf2x16(texel.x), unpackHalf2x16(texel.y).x);
    }
    return vec3(bitfieldExtract(int(texel.x), 0, 16), bitfieldExtract(int(texel.x), 16, 16),
                bitfieldExtract(int(texel.y), 0, 16)) *
           scale;
}

// The sparse entries of one vertex, walked in target order alongside the active list.
struct SparseCursor {
    uint entry;
    uint end;
    uint target;  // target of `entry`, or MORPH_NO_TARGET past the end
};

uint sparseTargetAt(uint entry, uint end) {
    return entry < end ? texelFetch(sparseIndex, int(pc.vertexCount + 1u + entry)).x
                       : MORPH_NO_TARGET;
}

// p_out = p1 + sum_k w_k d_k, n_out = normalize(n1 + sum_k w_k dn_k): the blend of docs/FORMULAS.md,
// summed in target order exactly as morph::blendMorphTargets does on the CPU (which also skips
// zero weights, and adds nothing but zeros where a target stores no delta, so both add the same
// values in the same order).
//
// firstPositionTerm: the position deltas of the terms before it were added already (morph.vert's
// delta streams); their normal deltas, and everything of the later terms, are added here.
void applyMorphTargets(uint v, uint firstPositionTerm, inout vec3 position, inout vec3 normal) {
    vec3 neutralNormal = normal;
    SparseCursor cursor = SparseCursor(0u, 0u, MORPH_NO_TARGET);
    if (kSparse) {
        cursor.entry = texelFetch(sparseIndex, int(v)).x;
        cursor.end = texelFetch(sparseIndex, int(v + 1u)).x;
        cursor.target = sparseTargetAt(cursor.entry, cursor.end);
    }
    // Without normal deltas or sparse targets the terms before firstPositionTerm have nothing
    // left to add.
    uint first = kDenseNormals || kSparse ? 0u : firstPositionTerm;
    for (uint i = first; i < pc.targetCount; ++i) {
        MorphTerm term = morphTerm(i);
        if (term.positionWeight == 0.0 && term.normalWeight == 0.0) {
            continue;  // uniform across the draw: no divergence, and no memory traffic
        }
        if (kSparse && term.positionSlot == MORPH_SLOT_SPARSE) {
            while (cursor.target < term.target) {
                ++cursor.entry;
                cursor.target = sparseTargetAt(cursor.entry, cursor.end);
            }
            if (cursor.target == term.target) {
                position += term.positionWeight *
                            decodeDelta(texelFetch(sparsePositions, int(cursor.entry)),
                                        term.positionScale);
                if (term.normalSlot == MORPH_SLOT_SPARSE) {
                    normal += term.normalWeight *
                              decodeDelta(texelFetch(sparseNormals, int(cursor.entry)),
                                            term.normalScale);
                }
            }
            continue;
        }
        if (term.positionSlot != MORPH_SLOT_NONE && i >= firstPositionTerm) {
            position += term.positionWeight *
                        decodeDelta(densePosition(term.positionSlot, v), term.positionScale);
        }
        if (kDenseNormals && term.normalSlot != MORPH_SLOT_NONE) {
            normal += term.normalWeight *
                      decodeDelta(denseNormal(term.normalSlot, v), term.normalScale);
        }
    }
    float lengthSquared = dot(normal, normal);
    normal = lengthSquared > MORPH_MIN_NORMAL_LENGTH_SQ ? normal / sqrt(lengthSquared)
                                                        : neutralNormal;
}

// ---------------------------------------------------------------------------------------------
// Extra attributes.

uint extraTableAt(uint i) {
    return texelFetch(extraTable, int(i)).x;
}

uint extraAttributeCount() {
    return kExtras ? extraTableAt(0u) : 0u;
}

// The attribute index that header slot MORPH_EXTRA_TEXCOORD0 or MORPH_EXTRA_COLOR0 names, or
// MORPH_NO_EXTRA.
uint extraIndexOf(uint headerSlot) {
    return kExtras ? extraTableAt(headerSlot) : MORPH_NO_EXTRA;
}

struct ExtraLayout {
    uint components;
    uint kind;
    uint first;  // attribute a's first value in the neutral and output arrays
};

ExtraLayout extraLayout(uint a) {
    uint descriptor = extraTableAt(MORPH_EXTRA_TABLE_HEADER + 2u * a);
    return ExtraLayout(descriptor & 0xffu, descriptor >> 8,
                       extraTableAt(MORPH_EXTRA_TABLE_HEADER + 2u * a + 1u));
}

// Where component 0 of extra attribute a of vertex v sits in the neutral and output arrays.
uint extraValueIndex(ExtraLayout extra, uint v) {
    return extra.first + v * extra.components;
}

// One extra-attribute term: value += w * delta of target k, when k moves attribute a.
// `precise` (on the caller's value) keeps w * d + sum unfused, rounding as the CPU does.
void addExtraTerm(uint k, float w, uint a, uint attributeCount, uint v, uint components,
                  inout precise vec4 value) {
    uint block = extraTableAt(MORPH_EXTRA_TABLE_HEADER + 2u * attributeCount + k * attributeCount + a);
    if (block == MORPH_NO_EXTRA) {
        return;
    }
    uint first = block + v * components;
    for (uint c = 0u; c < components; ++c) {
        value[c] = value[c] + w * uintBitsToFloat(texelFetch(extraDeltas, int(first + c)).x);
    }
}

// Extra attribute a of vertex v, morphed: x_out = x1 + sum_k w_k dx_k in target order, then
// its kind's fix-up, as morph::blendExtraAttribute computes it. Components past the
// attribute's count are 0.
vec4 morphExtra(uint a, uint v) {
    uint attributeCount = extraTableAt(0u);
    ExtraLayout extra = extraLayout(a);
    uint components = min(extra.components, 4u);
    uint first = extraValueIndex(extra, v);
    precise vec4 value = vec4(0.0);
    for (uint c = 0u; c < components; ++c) {
        value[c] = uintBitsToFloat(texelFetch(extraNeutral, int(first + c)).x);
    }
    vec4 neutral = value;
    if (kActiveList) {
        // The extra terms follow the position/normal terms (and their snorm16 scales), up to
        // the end marker.
        uint start = deltaFormat() == MORPH_DELTA_SNORM16 ? 2u * pc.targetCount : pc.targetCount;
        for (uint i = start;; ++i) {
            uvec4 entry = activeEntry(i);
            if (entry.x == MORPH_NO_TARGET) {
                break;
            }
            addExtraTerm(entry.x, uintBitsToFloat(entry.z), a, attributeCount, v, components,
                         value);
        }
    } else {
        for (uint k = 0u; k < pc.targetCount; ++k) {
            // Clamped index: see morphTerm.
            float w = pc.pushedWeights[min(k, uint(MORPH_MAX_PUSHED_WEIGHTS - 1))];
            if (w != 0.0) {
                addExtraTerm(k, w, a, attributeCount, v, components, value);
            }
        }
    }
    if (extra.kind == MORPH_EXTRA_KIND_COLOR) {
        // COLOR_n is RGB or RGBA in [0, 1]; weights outside [0, 1] would overshoot.
        value = clamp(value, 0.0, 1.0);
    } else if (extra.kind == MORPH_EXTRA_KIND_TANGENT && components >= 3u) {
        // Tangent displacements are xyz only: w, the handedness, stays the neutral's. A
        // cancelled direction keeps the neutral one (the normals' threshold); 1 / sqrt, then
        // multiply, as the CPU does.
        precise float lengthSquared =
            value.x * value.x + value.y * value.y + value.z * value.z;
        if (lengthSquared > MORPH_MIN_NORMAL_LENGTH_SQ) {
            float inverseLength = 1.0 / sqrt(lengthSquared);
            value.xyz = value.xyz * inverseLength;
        } else {
            value.xyz = neutral.xyz;
        }
        value.w = neutral.w;
    }
    return value;
}
