// A look-at camera that frames a bounding sphere, with Vulkan's clip conventions (depth in
// [0, 1], +Y down in framebuffer space), so the renderer can use the matrices unchanged.
#pragma once

#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/mesh.h"

namespace morph {

struct Camera {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::vec3 eye{0.0f};

    glm::mat4 viewProjection() const { return projection * view; }
};

// Looks at the bounds' centre from a three-quarter view above and to the right, far enough that
// the bounding sphere fits the vertical and the horizontal field of view.
Camera frameBounds(const Bounds& bounds, float aspectRatio);

// The same for a sphere: the tighter fit when the points' bounding sphere is known.
Camera frameSphere(const glm::vec3& center, float radius, float aspectRatio);

// Frames a set of spheres (e.g. a mesh's bounding sphere at every frame of an animation): the
// sphere around the centres' bounding-box centre that holds them all.
Camera frameSpheres(std::span<const glm::vec3> centers, std::span<const float> radii,
                    float aspectRatio);

}  // namespace morph
