// Nodes and scenes (glTF 2.0 spec §3.5 "Nodes and Hierarchy", §3.5.1 "Scenes"). The hierarchy is
// validated here, once: every child and mesh index in range, no node with two parents, no cycle,
// scene roots that are roots. evaluateAsset relies on it and only asserts it.
#pragma once

#include "io/gltf/context.h"

namespace morph::io::gltf {

// Fills ctx.asset.cameras; before the nodes, which refer to them.
bool convertCameras(Context& ctx);

// Fills ctx.asset.nodes after the meshes (node weights are checked against their mesh's
// targets), then checks the hierarchy.
bool convertNodes(Context& ctx);

// Fills ctx.asset.scenes and defaultScene; a file without scenes gets one of its root nodes.
bool convertScenes(Context& ctx);

}  // namespace morph::io::gltf
