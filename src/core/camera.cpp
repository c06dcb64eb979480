#include "core/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace morph {

Camera frameBounds(const Bounds& bounds, float aspectRatio) {
    return frameSphere(bounds.empty() ? glm::vec3(0.0f) : bounds.center(), bounds.radius(),
                       aspectRatio);
}

Camera frameSphere(const glm::vec3& center, float sphereRadius, float aspectRatio) {
    const float radius = std::max(sphereRadius, 1e-3f);
    const float verticalFov = glm::radians(40.0f);
    // The narrower of the two fields of view decides the distance; 1.05 leaves a margin.
    const float horizontalFov = 2.0f * std::atan(std::tan(verticalFov * 0.5f) * aspectRatio);
    const float halfFov = 0.5f * std::min(verticalFov, horizontalFov);
    const float distance = 1.05f * radius / std::sin(halfFov);
    const glm::vec3 direction = glm::normalize(glm::vec3(0.55f, 0.45f, 1.0f));

    Camera camera;
    camera.eye = center + direction * distance;
    camera.view = glm::lookAt(camera.eye, center, glm::vec3(0.0f, 1.0f, 0.0f));
    camera.projection = glm::perspectiveRH_ZO(
        verticalFov, aspectRatio,
        distance - radius * 1.5f > 0.0f ? distance - radius * 1.5f : distance * 0.01f,
        distance + radius * 1.5f);
    camera.projection[1][1] *= -1.0f;  // Vulkan's framebuffer Y points down
    return camera;
}

Camera frameSpheres(std::span<const glm::vec3> centers, std::span<const float> radii,
                    float aspectRatio) {
    Bounds bounds;
    for (const glm::vec3& c : centers) {
        bounds.add(c);
    }
    const glm::vec3 center = bounds.empty() ? glm::vec3(0.0f) : bounds.center();
    float radius = 0.0f;
    for (size_t i = 0; i < centers.size() && i < radii.size(); ++i) {
        radius = std::max(radius, glm::length(centers[i] - center) + radii[i]);
    }
    return frameSphere(center, radius, aspectRatio);
}

}  // namespace morph
