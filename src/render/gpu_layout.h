// C++ mirrors of the blocks declared in shaders/shared/morph_common.glsl. The static_asserts
// pin the sizes that the std140 / push-constant rules give the GLSL side.
#pragma once

#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "shared/layout.h"

namespace morph::render {

inline constexpr uint32_t kMaxPushedWeights = MORPH_MAX_PUSHED_WEIGHTS;
inline constexpr uint32_t kWorkgroupSize = MORPH_WORKGROUP_SIZE;

struct MorphPushConstants {
    glm::vec4 modelRows[3];   // object -> world as the rows of a 3x4 affine matrix
    glm::vec4 normalRows[3];  // inverse transpose of its 3x3 part
    glm::vec4 pushedWeights;  // weights of the first kMaxPushedWeights targets
    uint32_t targetCount;     // K, or the active-list length with MORPH_FLAG_ACTIVE_LIST
    uint32_t vertexCount;
    uint32_t flags;             // MORPH_FLAG_*: active list, delta format, sparse targets
    uint32_t pushedNormalMask;  // pushed weights: bit k set when target k has normal deltas

    bool usesActiveList() const { return (flags & MORPH_FLAG_ACTIVE_LIST) != 0; }
};
static_assert(sizeof(MorphPushConstants) == 128, "must fit the guaranteed push-constant size");

struct CameraUniforms {
    glm::mat4 viewProjection;
    glm::vec4 eye;
    glm::vec4 lightDirection;
    glm::vec4 fillLightDirection;
};
static_assert(sizeof(CameraUniforms) == 112, "must match CameraBlock (std140)");

// Mirrors MaterialBlock in shaders/mesh.frag (std140).
struct MaterialUniforms {
    glm::vec4 baseColorFactor;  // linear RGBA
    glm::vec4 factors;          // metallic, roughness, alphaCutoff, 0
    uint32_t modes[4];          // MORPH_SHADING_*, doubleSided, 0, 0
};
static_assert(sizeof(MaterialUniforms) == 48, "must match MaterialBlock (std140)");

// Fills modelRows and normalRows from an object -> world matrix (its last row is ignored: the
// keyframe transforms vkmorph pushes are affine).
void setModelTransform(const glm::mat4& model, MorphPushConstants& push);

}  // namespace morph::render
