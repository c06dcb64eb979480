// Shared between C++ (src/render/gpu_layout.h) and GLSL: bindings, sizes and thresholds. Only
// #defines, so both languages read it unchanged.
#ifndef MORPH_SHARED_LAYOUT_H
#define MORPH_SHARED_LAYOUT_H

// Descriptor set 0.
#define MORPH_BINDING_CAMERA 0   // uniform: view-projection, eye, light
#define MORPH_BINDING_DELTAS 1   // storage, read-only: difference vectors, target-major
#define MORPH_BINDING_WEIGHTS 2  // storage, read-only: one float per target, when K is large
#define MORPH_BINDING_NEUTRAL 3  // storage, read-only: neutral vertices (compute path input)
#define MORPH_BINDING_OUTPUT 4   // storage: morphed vertices (compute output, vertex capture)

// Specialization constants. MORPH_SPEC_CAPTURE: morph.vert also stores what it computed into
// MORPH_BINDING_OUTPUT (the vertex path's read-back); false when drawing.
#define MORPH_SPEC_CAPTURE 0

// Vertex and VertexDelta are six packed floats: position xyz, normal xyz.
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
