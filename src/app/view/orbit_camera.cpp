#include "app/view/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/constants.hpp>

namespace morph::app::view {

void OrbitCamera::setFraming(const Camera& framing) {
    mFraming = framing;
    // perspectiveRH_ZO: P[2][2] = f / (n - f), P[3][2] = -f n / (f - n), so n = P32 / P22 and
    // f = P32 / (P22 + 1). A glTF camera may be orthographic (P[2][3] = 0) or have no far plane
    // (P[2][2] = -1): its depth range is kept as the file gives it.
    const float p22 = framing.projection[2][2];
    const float p32 = framing.projection[3][2];
    mFinitePerspective = framing.projection[2][3] == -1.0f && p22 != -1.0f;
    mNear = mFinitePerspective ? p32 / p22 : std::abs(p32);
    mFar = mFinitePerspective ? p32 / (p22 + 1.0f) : 100.0f * std::max(mNear, 1e-3f);
    // The pivot: the framed points' depth centre; a camera framed on nothing (an empty mesh)
    // or a file's camera turns about the middle of its depth range instead.
    mDistance = framing.focusDistance > 0.0f ? framing.focusDistance : 0.5f * (mNear + mFar);
}

void OrbitCamera::reset() {
    mYaw = mPitch = mPanX = mPanY = 0.0f;
    mZoom = 1.0f;
}

void OrbitCamera::orbit(float dxPixels, float dyPixels, float viewHeight) {
    const float radiansPerPixel = glm::pi<float>() / std::max(viewHeight, 1.0f);
    mYaw += dxPixels * radiansPerPixel;
    mPitch = std::clamp(mPitch + dyPixels * radiansPerPixel, -1.5f, 1.5f);
}

void OrbitCamera::pan(float dxPixels, float dyPixels, float viewHeight) {
    // |P[1][1]| = 1 / tan(fov / 2), and the pivot's plane shows 2 d tan(fov / 2) vertically.
    const float tanHalfFov = 1.0f / std::abs(mFraming.projection[1][1]);
    const float unitsPerPixel = 2.0f * mDistance * mZoom * tanHalfFov / std::max(viewHeight, 1.0f);
    mPanX += dxPixels * unitsPerPixel;
    mPanY -= dyPixels * unitsPerPixel;
}

void OrbitCamera::zoom(float steps) {
    mZoom = std::clamp(mZoom * std::pow(0.9f, steps), 0.02f, 50.0f);
}

void OrbitCamera::setScreenColumns(float left, float right) {
    mLeft = left;
    mRight = right;
}

Camera OrbitCamera::camera() const {
    // The pivot in world space: on the framing view's axis, mDistance ahead of the eye.
    const glm::mat4 inverseView = glm::inverse(mFraming.view);
    const glm::vec3 pivot = glm::vec3(inverseView * glm::vec4(0.0f, 0.0f, -mDistance, 1.0f));
    // World about the pivot: the up-axis turn, then the yaw about the (new) up axis.
    glm::mat4 world(1.0f);
    world = glm::translate(world, pivot);
    world = glm::rotate(world, mYaw, glm::vec3(0.0f, 1.0f, 0.0f));
    if (mUp == UpAxis::Z) {
        world = glm::rotate(world, -glm::half_pi<float>(), glm::vec3(1.0f, 0.0f, 0.0f));
    }
    world = glm::translate(world, -pivot);
    // In view space the pivot sits at (0, 0, -d): pitch about it, then pan and zoom.
    const glm::vec3 pivotView(0.0f, 0.0f, -mDistance);
    glm::mat4 viewSpace(1.0f);
    viewSpace = glm::translate(viewSpace, glm::vec3(mPanX, mPanY, mDistance - mDistance * mZoom));
    viewSpace = glm::translate(viewSpace, pivotView);
    viewSpace = glm::rotate(viewSpace, mPitch, glm::vec3(1.0f, 0.0f, 0.0f));
    viewSpace = glm::translate(viewSpace, -pivotView);

    Camera camera = mFraming;
    camera.view = viewSpace * mFraming.view * world;
    camera.eye = glm::vec3(glm::inverse(camera.view) * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    if (mLeft != 0.0f || mRight != 1.0f) {
        glm::mat4 columns(1.0f);
        columns[0][0] = mRight - mLeft;
        columns[3][0] = mLeft + mRight - 1.0f;
        camera.projection = columns * camera.projection;
    }
    if (!mFinitePerspective) {
        return camera;
    }
    // Zoom moves the eye along the view axis: the depth range moves with it (and keeps
    // near at least 1 % of the distance).
    const float shift = mDistance * mZoom - mDistance;
    const float nearPlane = std::max(mNear + shift, 0.01f * mDistance * mZoom);
    const float farPlane = mFar + shift;
    camera.projection[2][2] = farPlane / (nearPlane - farPlane);
    camera.projection[3][2] = -(farPlane * nearPlane) / (farPlane - nearPlane);
    return camera;
}

}  // namespace morph::app::view
