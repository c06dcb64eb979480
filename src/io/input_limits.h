// Every limit on what an input may ask for, in one place: checked by the loaders before anything
// of that size is allocated, and printed with its value in every message that enforces one. The
// OBJ and glTF limits are configurable (the CLI's --max-file-mib, --max-vertices and
// --max-targets, through inputLimits); scene files, hand-written text of a few kilobytes, have
// fixed ones.
#pragma once

#include <cstddef>
#include <cstdint>

namespace morph::io {

// The largest |weight| any input may give (--weights, scene weight tracks): far outside [0, 1] a
// morph extrapolates the shape into nonsense, and the bound keeps p1 + sum_k w_k d_k far from
// overflow for the deltas real files hold (every frame is still checked, core/morph.h).
inline constexpr float kMaxAbsWeight = 1000.0f;

// OBJ files, checked while parsing.
struct ObjLimits {
    uint64_t maxFileBytes = uint64_t{1} << 30;
    uint64_t maxVertices = uint64_t{1} << 24;
    uint64_t maxFaceCorners = uint64_t{1} << 26;
    uint32_t maxCornersPerFace = 4096;
    uint64_t maxLineBytes = uint64_t{1} << 20;
};

// glTF and GLB files.
struct GltfLimits {
    uint64_t maxFileBytes = uint64_t{1} << 30;
    uint64_t maxVertices = uint64_t{1} << 24;       // per primitive
    uint64_t maxTargets = 4096;                     // per mesh
    uint64_t maxVertexTargets = uint64_t{1} << 26;  // vertices x targets, per primitive
    // Nesting levels of the JSON (the root object is level 1), checked before tinygltf, whose
    // reader recurses once per level. Real assets stay below 10, even with deep `extras`.
    uint32_t maxJsonDepth = 64;
    // Joints per skin: JOINTS_n holds UNSIGNED_SHORT indices at most, so no vertex can reach a
    // joint past 65535. Each joint is a matrix per frame, on the host and on the device.
    uint64_t maxSkinJoints = 65536;
    // Recoverable validator errors (docs/GLTF.md: declared min/max that do not match the data,
    // a rotation slightly off unit length, ...) are warnings, read as the table says; strict
    // makes each of them fatal instead. The CLI's --strict sets it.
    bool strict = false;
};

// Joint influences per vertex of a skinned glTF primitive: two JOINTS_n / WEIGHTS_n sets of four
// (what Babylon.js and Filament read), which the shaders unroll.
inline constexpr uint32_t kMaxSkinInfluences = 8;

// Scene files (docs/SCENES.md).
namespace scene_limits {
// These leave room for generated scenes and stop hostile ones early.
inline constexpr uintmax_t kMaxFileBytes = uintmax_t{16} << 20;
inline constexpr size_t kMaxKeyframes = 100000;  // per track
inline constexpr size_t kMaxTargets = 4096;
// The deepest real scene is 5 levels (bezier_controls[i][j][k] inside the root); the limit only
// keeps a file of 16 MiB of '[' from building a 16-million-level document.
inline constexpr size_t kMaxDepth = 32;
inline constexpr double kMaxFrameRate = 1000.0;
// Keeps duration · frame_rate <= 10^9, so a frame count always fits a uint32_t.
inline constexpr double kMaxDuration = 1e6;
inline constexpr double kMaxAbsTime = 1e6;
// Far beyond any scene (the bundled body has radius 1), and small enough that squared lengths,
// arc lengths and finite differences cannot overflow.
inline constexpr double kMaxAbsCoordinate = 1e6;
}  // namespace scene_limits

// Texture images (glTF images, OBJ map_Kd), checked against the width and height a PNG or JPEG
// header states before a pixel is decoded, since decoding allocates width * height * 4 bytes at
// once: a 20-byte header may claim 100000 x 100000.
namespace texture_limits {
// Vulkan guarantees maxImageDimension2D >= 4096; desktop GPUs and lavapipe offer 16384.
inline constexpr uint32_t kMaxSide = 16384;
// 64 Mpixel, 256 MiB of RGBA8: a 8192 x 8192 texture fits, a hostile header cannot ask for more.
inline constexpr uint64_t kMaxPixels = uint64_t{1} << 26;
}  // namespace texture_limits

// The limits of both configurable loaders.
struct InputLimits {
    ObjLimits obj;
    GltfLimits gltf;
};

// The flags' values (0: not given) applied to the defaults. Limits derived from them (an OBJ's
// face corners, a glTF primitive's vertices x targets) grow by the same factor when a flag
// raises a limit above its default, and keep their default otherwise, so raising one limit is
// never defeated by another.
InputLimits inputLimits(uint64_t maxFileMiB, uint64_t maxVertices, uint64_t maxTargets);

}  // namespace morph::io
