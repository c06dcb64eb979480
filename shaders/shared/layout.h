// Shared between C++ (src/render/gpu_layout.h) and GLSL: bindings, sizes and thresholds. Only
// #defines, so both languages read it unchanged.
#ifndef MORPH_SHARED_LAYOUT_H
#define MORPH_SHARED_LAYOUT_H

// Descriptor set 0.
#define MORPH_BINDING_CAMERA 0         // uniform: view-projection, eye, light
#define MORPH_BINDING_DELTAS 1         // uniform texel buffer: dense position deltas, target-major
#define MORPH_BINDING_WEIGHTS 2        // uniform: the active-target list, when K is large
#define MORPH_BINDING_NEUTRAL 3        // uniform texel buffer: neutral vertices (compute input)
#define MORPH_BINDING_OUTPUT 4         // storage: morphed vertices (compute output, vertex capture)
#define MORPH_BINDING_DELTA_NORMALS 5  // uniform texel buffer: dense normal deltas
#define MORPH_BINDING_SPARSE_INDEX 6   // uniform texel buffer: per-vertex entry lists
#define MORPH_BINDING_SPARSE_POSITIONS 7  // uniform texel buffer: position delta per entry
#define MORPH_BINDING_SPARSE_NORMALS 8    // uniform texel buffer: normal delta per entry
#define MORPH_BINDING_WEIGHTS_OVERFLOW \
    9                                   // storage, read-only: active-list entries beyond the
                                        // uniform block's MORPH_MAX_ACTIVE_TARGETS
#define MORPH_BINDING_EXTRA_TABLE 10    // uniform texel buffer: where the extra attributes live
#define MORPH_BINDING_EXTRA_NEUTRAL 11  // uniform texel buffer: neutral extra attribute values
#define MORPH_BINDING_EXTRA_DELTAS 12   // uniform texel buffer: extra deltas per target/attribute
#define MORPH_BINDING_EXTRA_OUTPUT \
    13  // storage: morphed extra attributes (compute output,
        // vertex capture, the CPU paths' blend)
// Dense position and normal deltas beyond the first view (MORPH_BINDING_DELTAS and
// MORPH_BINDING_DELTA_NORMALS are view 0): views 1 .. MORPH_MAX_DENSE_VIEWS - 1 of each kind.
#define MORPH_BINDING_DELTAS_MORE 14         // uniform texel buffers: position views 1, 2, 3
#define MORPH_BINDING_DELTA_NORMALS_MORE 17  // uniform texel buffers: normal views 1, 2, 3
// Skinning (glTF 2.0 section 3.7.3, shaders/shared/skin.glsl), applied after the morph: the
// instance's joint matrices of the frame, a read-only storage buffer, and the mesh's joints and
// weights per vertex, a uniform texel buffer.
#define MORPH_BINDING_JOINTS 20
#define MORPH_BINDING_SKIN_INFLUENCES 21

// A dense store is split by target slot into at most this many texel views per kind, each in
// its own buffer, so that no view exceeds maxTexelBufferElements and no buffer exceeds
// maxMemoryAllocationSize (render::MorphTargetBuffers chooses the split). Four of each keeps
// the vertex stage's uniform texel buffers, with the other bindings (the skin's influences
// included: 15 in all), within the 16 sampled images per stage that every Vulkan device offers
// (maxPerStageDescriptorSampledImages).
#define MORPH_MAX_DENSE_VIEWS 4

// Descriptor set 1: the material of the range being drawn (mesh.frag), one set per material.
#define MORPH_SET_MATERIAL 1
#define MORPH_MATERIAL_BINDING_FACTORS 0  // uniform: MaterialBlock (render::MaterialUniforms)
#define MORPH_MATERIAL_BINDING_BASE_COLOR \
    1  // combined image sampler: the base-colour texture
       // (sRGB), a 1x1 white one where there is none

// MaterialBlock.modes.x: how mesh.frag shades and what it does with alpha. CLASSIC is the look
// of a mesh without materials (and of --no-materials): one fixed colour, both sides lit.
#define MORPH_SHADING_CLASSIC 0u
#define MORPH_SHADING_OPAQUE 1u  // alpha ignored, written as 1
#define MORPH_SHADING_MASK 2u    // discarded where alpha < alphaCutoff, else written as 1
#define MORPH_SHADING_BLEND 3u   // alpha written for the blending pipeline

// MorphPush.flags. ACTIVE_LIST: the terms come from the active list in MORPH_BINDING_WEIGHTS
// (else from pushedWeights); the delta format (bits 1-2); SPARSE: some targets are sparse.
#define MORPH_FLAG_ACTIVE_LIST 1u
#define MORPH_FLAG_FORMAT_SHIFT 1u
#define MORPH_FLAG_FORMAT_MASK 3u
#define MORPH_FLAG_SPARSE 8u
// EXTRAS: the mesh has extra attributes (TANGENT, TEXCOORD_n, COLOR_n), laid out as the extra
// table says; without it the shaders read none of the extra bindings.
#define MORPH_FLAG_EXTRAS 16u
// SKINNED: a skin moves this instance after the morph (shaders/shared/skin.glsl). Only
// pipelines specialized for a skinned mesh (MORPH_SPEC_SKIN_SETS > 0) read it.
#define MORPH_FLAG_SKINNED 32u

// The extra table, one uint per texel, for A attributes and K targets:
//   [0] A; [1] the attribute index of TEXCOORD_0 and [2] of COLOR_0, or MORPH_NO_EXTRA; [3] 0;
//   [4 + 2a] components | kind << 8, [5 + 2a] the attribute's first value in the neutral and
//   output arrays (per-attribute offsets: attribute a, vertex v, component c is value
//   first_a + v * components_a + c);
//   [4 + 2A + k * A + a] where target k's deltas of attribute a start in the delta array (laid
//   out like the values), or MORPH_NO_EXTRA when target k does not move attribute a.
#define MORPH_EXTRA_TABLE_HEADER 4u
#define MORPH_EXTRA_TEXCOORD0 1u
#define MORPH_EXTRA_COLOR0 2u
#define MORPH_NO_EXTRA 0xffffffffu
// Kinds: what follows the blend (morph::blendExtraAttribute).
#define MORPH_EXTRA_KIND_PLAIN 0u    // TEXCOORD_n and anything else: the sum as it is
#define MORPH_EXTRA_KIND_COLOR 1u    // COLOR_n: every component clamped to [0, 1]
#define MORPH_EXTRA_KIND_TANGENT 2u  // TANGENT: xyz renormalized, w kept

// The stored delta formats (core::DeltaFormat, in this order).
#define MORPH_DELTA_F32 0u
#define MORPH_DELTA_F16 1u
#define MORPH_DELTA_SNORM16 2u

// The active-target list. With pushed weights there is none. Otherwise entries
// [0, MorphPush.targetCount) are the position/normal terms; when the mesh has extra attributes,
// the extra terms follow: (target, 0, weight bits, 0) for each target with a nonzero weight that
// moves an extra attribute, in target order, ended by an entry whose target is MORPH_NO_TARGET.
// Every term carries the plain weight w (position and normal alike). For snorm16 the
// position/normal terms are followed by as many scale entries, term i's at entry
// MorphPush.targetCount + i: (position scale bits, normal scale bits, 0, 0), what the term's
// decoded int16 codes are multiplied by (morph::decodeInt16Delta); the extra terms then start at
// 2 * MorphPush.targetCount.
//
// Entries of the active-target list, a uniform block of this many uvec4s: 16 KiB, the
// uniform-buffer range every Vulkan device guarantees. A uniform block rather than a storage
// buffer because lavapipe loads storage buffers one lane and one word at a time, while a uniform
// entry indexed by the (uniform) loop counter is read once for the whole SIMD group: measured
// 162 vs 256 ms for N = 1e6, K = 8 on the compute path. Entries beyond it (more than 1024
// targets active at once) continue in a storage buffer, MORPH_BINDING_WEIGHTS_OVERFLOW.
#define MORPH_MAX_ACTIVE_TARGETS 1024

// The sparse cursor's target past the end of a vertex's entries: above every target index.
#define MORPH_NO_TARGET 0xffffffffu

// Slot values in an active-list entry (16 bits each): the target stores no such delta, or it
// is a sparse target whose deltas are in the per-vertex entry lists.
#define MORPH_SLOT_NONE 65535u
#define MORPH_SLOT_SPARSE 65534u

// Specialization constants. MORPH_SPEC_CAPTURE: morph.vert also stores what it computed into
// MORPH_BINDING_OUTPUT (the vertex path's read-back); false when drawing.
#define MORPH_SPEC_CAPTURE 0
// The store's shape, which every shader that reads it is specialized for
// (render::StoreSpecialization): the delta format, whether the weights come from the active list,
// whether some targets are sparse, whether some have dense normal deltas, whether the mesh has
// extra attributes, and into how many views the dense deltas are split. Branches on them are
// folded away when the pipeline is built, and that matters on lavapipe, whose llvmpipe compiler
// executes both sides of every branch under a lane mask, uniform or not: unspecialized,
// morph.comp ran every format's decode and the sparse, normal and extra-attribute code for
// every vertex (docs/PERFORMANCE.md).
#define MORPH_SPEC_DELTA_FORMAT 3
#define MORPH_SPEC_ACTIVE_LIST 4
#define MORPH_SPEC_SPARSE 5
#define MORPH_SPEC_DENSE_NORMALS 6
#define MORPH_SPEC_EXTRAS 7
#define MORPH_SPEC_DENSE_VIEWS 8
#define MORPH_SPEC_SLOTS_PER_VIEW 9
// morph.comp: how many leading terms are dense position terms added in straight-line code
// before the loop over the rest (render::MorphTargetBuffers::leadingDenseTerms); the host
// picks the pipeline whose count its weights fill, as morph.vert's delta streams do. On
// lavapipe a loop iteration costs as much as the texel fetch in it.
#define MORPH_SPEC_LEADING_TERMS 10
// morph.comp: 32-bit words per texel of the neutral vertices' view, 3 (R32G32B32_UINT) or 1
// (R32_UINT, where the device lacks RGB32 uniform texel buffers).
#define MORPH_SPEC_NEUTRAL_TEXEL_WORDS 11
// The mesh's JOINTS_n / WEIGHTS_n sets (0, 1 or 2), which the skinning code loops over: 0, a
// mesh without a skin, folds skinning away entirely, so such meshes pay nothing for it. Part
// of a pipeline's shape beside the store's (render::MorphRenderer::ShapePipelines).
#define MORPH_SPEC_SKIN_SETS 12
// shading.frag: which view (MORPH_SHADING_*, render::Shading's order after Lit) and the
// weights view's top of scale.
#define MORPH_SPEC_SHADING 1
#define MORPH_SPEC_DISPLACEMENT_SCALE 2
// mesh.frag's tone map (shared/tone_map.glsl; morph::ToneMap's order) and the exposure's linear
// scale 2^EV.
#define MORPH_SPEC_TONE_MAP 3
#define MORPH_SPEC_EXPOSURE 4
#define MORPH_TONE_MAP_NEUTRAL 0u
#define MORPH_TONE_MAP_ACES 1u
#define MORPH_TONE_MAP_NONE 2u
#define MORPH_SHADING_NORMALS 1u
#define MORPH_SHADING_WIREFRAME 2u
#define MORPH_SHADING_UV 3u
#define MORPH_SHADING_WEIGHTS 4u
// The uv view's flat grey for a mesh without TEXCOORD_0.
#define MORPH_SHADING_NO_TEXCOORD_GREY 0.5

// Vertex is six packed floats: position xyz, normal xyz.
#define MORPH_FLOATS_PER_VERTEX 6

// Weights that travel in push constants; more targets than this read a weight buffer. Four
// fills the 128-byte push-constant block that every Vulkan device guarantees.
#define MORPH_MAX_PUSHED_WEIGHTS 4

// 64 invocations: a multiple of every vendor's subgroup size (32 and 64) and of lavapipe's
// SIMD width, so no lane of a full workgroup idles.
#define MORPH_WORKGROUP_SIZE 64

// Must equal morph::kMinNormalLengthSquared (src/core/morph.h).
#define MORPH_MIN_NORMAL_LENGTH_SQ 1e-12

#endif
