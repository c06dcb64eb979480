// Animations (glTF 2.0 spec §3.11): channels and samplers decoded and validated, after the nodes
// and meshes they target; core/asset.cpp samples and applies them.
#pragma once

#include "io/gltf/context.h"

namespace morph::io::gltf {

// Fills ctx.asset.animations. A sampler's output is checked against what its channels need: 3
// components for translation and scale, 4 for rotation, the mesh's target count for weights.
bool convertAnimations(Context& ctx);

}  // namespace morph::io::gltf
