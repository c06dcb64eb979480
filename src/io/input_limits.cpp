#include "io/input_limits.h"

#include <limits>

namespace morph::io {

namespace {

// value * factor, saturating instead of wrapping: a limit can only end up too generous for the
// loaders' own hard caps, which still apply.
uint64_t saturatingProduct(uint64_t value, uint64_t factor) {
    return factor != 0 && value > std::numeric_limits<uint64_t>::max() / factor
               ? std::numeric_limits<uint64_t>::max()
               : value * factor;
}

// How many times `requested` exceeds `fallback`, rounded up; 1 when it does not exceed it.
uint64_t growthFactor(uint64_t requested, uint64_t fallback) {
    return requested > fallback ? (requested + fallback - 1) / fallback : 1;
}

}  // namespace

InputLimits inputLimits(uint64_t maxFileMiB, uint64_t maxVertices, uint64_t maxTargets) {
    const ObjLimits objDefaults;
    const GltfLimits gltfDefaults;
    InputLimits limits;
    if (maxFileMiB != 0) {
        limits.obj.maxFileBytes = saturatingProduct(maxFileMiB, uint64_t{1} << 20);
        limits.gltf.maxFileBytes = limits.obj.maxFileBytes;
    }
    if (maxVertices != 0) {
        limits.obj.maxVertices = maxVertices;
        limits.gltf.maxVertices = maxVertices;
        limits.obj.maxFaceCorners = saturatingProduct(
            objDefaults.maxFaceCorners, growthFactor(maxVertices, objDefaults.maxVertices));
    }
    if (maxTargets != 0) {
        limits.gltf.maxTargets = maxTargets;
    }
    limits.gltf.maxVertexTargets = saturatingProduct(
        saturatingProduct(gltfDefaults.maxVertexTargets,
                          growthFactor(limits.gltf.maxVertices, gltfDefaults.maxVertices)),
        growthFactor(limits.gltf.maxTargets, gltfDefaults.maxTargets));
    return limits;
}

}  // namespace morph::io
