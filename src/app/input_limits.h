// Limits on what an input file may ask for, checked by the loaders before anything of that size
// is allocated: the loaders' defaults, or what the global flags --max-file-mib, --max-vertices
// and --max-targets set. The weight bound is core's kMaxAbsWeight (core/morph.h).
#pragma once

#include <cstdint>

#include "io/gltf_loader.h"
#include "io/obj_loader.h"

namespace morph::app {

struct InputLimits {
    io::ObjLimits obj;
    io::GltfLimits gltf;
};

// The flags' values (0: not given) applied to the defaults. Limits derived from them (an OBJ's
// face corners, a glTF primitive's vertices x targets) grow by the same factor when a flag
// raises a limit above its default, and keep their default otherwise, so raising one limit is
// never defeated by another.
InputLimits inputLimits(uint64_t maxFileMiB, uint64_t maxVertices, uint64_t maxTargets);

}  // namespace morph::app
