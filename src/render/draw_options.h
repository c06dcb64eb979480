// What a caller chooses about a draw without needing Vulkan: the morph path, the shading view,
// the background and the largest image side. The renderer (render/morph_renderer.h) takes them
// in its RendererOptions; the command layer parses and checks them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace morph::render {

// Where the morph runs (render/morph_renderer.h describes each path).
enum class MorphPath { Vertex, Compute, Cpu };

const char* toString(MorphPath path);
std::optional<MorphPath> parseMorphPath(std::string_view name);
inline constexpr MorphPath kMorphPaths[] = {MorphPath::Vertex, MorphPath::Compute, MorphPath::Cpu};

// What the fragment stage shows: the lit picture (mesh.frag), or one quantity as colour
// (shading.frag): the world-space normal as 0.5 + 0.5 n; the triangle edges; TEXCOORD_0 as
// fract(uv) in R, G with a checker in B (flat grey without one); the displacement
// |p_morphed - p_neutral| through a black-to-yellow colour map, 0 at black and
// RendererOptions::displacementScale at the top. The same on every path. Every view culls as
// the lit picture does: a single-sided material's back faces are not drawn (with materials off,
// both sides are).
enum class Shading { Lit, Normals, Wireframe, Uv, Weights };

const char* toString(Shading shading);
std::optional<Shading> parseShading(std::string_view name);
inline constexpr Shading kShadings[] = {Shading::Lit, Shading::Normals, Shading::Wireframe,
                                        Shading::Uv, Shading::Weights};

// The clear colour, RGBA in [0, 1] as stored in the UNORM image: a dark slate, opaque.
inline constexpr std::array<float, 4> kDefaultBackground = {0.11f, 0.12f, 0.15f, 1.0f};

// Largest --size side accepted; every Vulkan device supports 4096 (maxImageDimension2D).
inline constexpr uint32_t kMaxImageSide = 4096;

}  // namespace morph::render
