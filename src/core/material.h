// What a surface looks like: the core of glTF 2.0's metallic-roughness material (spec §3.9) and
// the Wavefront MTL statements that map onto it (Kd -> baseColorFactor.rgb, d -> alpha,
// map_Kd -> baseColorTexture). Vulkan-free: io fills these in, render draws them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "core/image.h"

namespace morph {

// glTF §3.9.4 "Alpha Coverage".
enum class AlphaMode {
    Opaque,  // alpha is ignored
    Mask,    // a fragment is drawn where alpha >= alphaCutoff, discarded elsewhere
    Blend,   // alpha-blended over what is behind, drawn after every opaque surface
};

const char* toString(AlphaMode mode);  // "OPAQUE", "MASK", "BLEND" as glTF spells them

// glTF sampler wrap modes (§5.26, 33071 / 33648 / 10497).
enum class TextureWrap { Repeat, ClampToEdge, MirroredRepeat };

// A decoded texture image and how it is sampled. The image is shared: glTF materials and OBJ
// materials that name one file decode it once.
struct Texture {
    std::shared_ptr<const Image> image;  // RGBA8, rows top to bottom, sRGB-encoded colour
    TextureWrap wrapS = TextureWrap::Repeat;
    TextureWrap wrapT = TextureWrap::Repeat;
    bool nearestMagnification = false;  // glTF magFilter NEAREST (9728); otherwise linear
    bool nearestMinification = false;   // glTF minFilter NEAREST or NEAREST_MIPMAP_*
};

// glTF's defaults (§5.19, §5.22) are the member initialisers, so a glTF primitive without a
// `material` gets Material{} exactly as the spec's default material.
struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1.0f};  // linear RGBA
    // Sampled at TEXCOORD_0 (after morphing) and multiplied into baseColorFactor; COLOR_0 (after
    // morphing) multiplies as well.
    std::optional<Texture> baseColorTexture;
    float metallicFactor = 1.0f;
    float roughnessFactor = 1.0f;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;  // Mask only
    // False: back faces are culled (counter-clockwise is front, glTF §3.7.2.1). True: both sides
    // are drawn, and a back face is lit with its normal flipped.
    bool doubleSided = false;
};

// A run of MorphMesh::triangleIndices drawn with one material: indices [firstIndex,
// firstIndex + indexCount) of the index buffer, a multiple of three each.
struct MaterialRange {
    uint32_t firstIndex = 0;
    uint32_t indexCount = 0;
    uint32_t material = 0;  // into MorphMesh::materials
};

}  // namespace morph
