// Materials (glTF 2.0 spec §3.9 "Materials", §3.8 "Textures, Images and Samplers"): the
// metallic-roughness core that core/material.h holds, with the base colour texture's image
// decoded (io/texture_image.h) from an external file inside the asset's folder, a data: URI or
// a buffer view.
#pragma once

#include <string>

#include "core/material.h"
#include "io/gltf/context.h"

namespace morph::io::gltf {

// Checks every material, texture, sampler and image entry of the model for what vkmorph reads
// (index ranges, factor ranges, alphaMode, wrap and filter values) without decoding an image.
bool checkMaterials(Context& ctx);

// The material a primitive is drawn with: materials[index], or Material{} (the spec's default)
// for index -1. Its base colour texture's image is decoded on first use and shared. A texture
// that cannot apply (texCoord other than 0, no TEXCOORD_0 on the primitive, no source) is
// dropped with a warning. Requires checkMaterials first.
bool primitiveMaterial(Context& ctx, int index, bool hasTexcoord0, const std::string& where,
                       Material* out);

}  // namespace morph::io::gltf
