// The view's orbit camera: at rest it is exactly the framing camera `render` uses; orbiting keeps
// the eye's distance to the framed centre; zoom scales it; reset returns to the framing.
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "app/view/orbit_camera.h"
#include "core/camera.h"

namespace morph::test {
namespace {

using app::view::OrbitCamera;
using app::view::UpAxis;

const glm::vec3 kCenter(1.0f, -2.0f, 0.5f);
constexpr float kRadius = 3.0f;

void expectSameMatrix(const glm::mat4& a, const glm::mat4& b, float tolerance) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_NEAR(a[c][r], b[c][r], tolerance) << "column " << c << " row " << r;
        }
    }
}

TEST(ViewOrbitCamera, atRestItIsTheFramingCamera) {
    const Camera framing = frameSphere(kCenter, kRadius, 1.5f);
    OrbitCamera orbit;
    orbit.setFraming(framing);
    const Camera camera = orbit.camera();
    expectSameMatrix(camera.view, framing.view, 1e-5f);
    expectSameMatrix(camera.projection, framing.projection, 1e-5f);
}

TEST(ViewOrbitCamera, orbitTurnsAboutTheFramedCentre) {
    const Camera framing = frameSphere(kCenter, kRadius, 1.0f);
    OrbitCamera orbit;
    orbit.setFraming(framing);
    const float distance = glm::length(framing.eye - kCenter);
    orbit.orbit(120.0f, -40.0f, 480.0f);
    const Camera turned = orbit.camera();
    EXPECT_NEAR(glm::length(turned.eye - kCenter), distance, 1e-3f * distance);
    EXPECT_GT(glm::length(turned.eye - framing.eye), 0.1f * distance);
    // The centre stays in the middle of the picture.
    const glm::vec4 clip = turned.viewProjection() * glm::vec4(kCenter, 1.0f);
    EXPECT_NEAR(clip.x / clip.w, 0.0f, 1e-4f);
    EXPECT_NEAR(clip.y / clip.w, 0.0f, 1e-4f);
    orbit.reset();
    expectSameMatrix(orbit.camera().view, framing.view, 1e-5f);
}

TEST(ViewOrbitCamera, zoomAndPanMoveTheEye) {
    const Camera framing = frameSphere(kCenter, kRadius, 1.0f);
    OrbitCamera orbit;
    orbit.setFraming(framing);
    const float distance = glm::length(framing.eye - kCenter);
    orbit.zoom(2.0f);  // two steps closer: 0.9^2 of the distance
    EXPECT_NEAR(glm::length(orbit.camera().eye - kCenter), 0.81f * distance, 1e-3f * distance);
    // The centre stays within the depth range.
    const glm::vec4 clip = orbit.camera().viewProjection() * glm::vec4(kCenter, 1.0f);
    EXPECT_GT(clip.z / clip.w, 0.0f);
    EXPECT_LT(clip.z / clip.w, 1.0f);
    orbit.reset();
    orbit.pan(100.0f, 0.0f, 400.0f);
    const glm::vec4 panned = orbit.camera().viewProjection() * glm::vec4(kCenter, 1.0f);
    EXPECT_GT(std::abs(panned.x / panned.w), 0.1f);
}

TEST(ViewOrbitCamera, zUpTurnsTheWorldSoZPointsUpTheScreen) {
    const Camera framing = frameSphere(kCenter, kRadius, 1.0f);
    OrbitCamera orbit;
    orbit.setFraming(framing);
    orbit.setUpAxis(UpAxis::Z);
    const Camera camera = orbit.camera();
    // +Z from the centre projects upwards: framebuffer Y points down in Vulkan, so y decreases.
    const glm::vec4 center = camera.viewProjection() * glm::vec4(kCenter, 1.0f);
    const glm::vec4 up =
        camera.viewProjection() * glm::vec4(kCenter + glm::vec3(0.0f, 0.0f, 1.0f), 1.0f);
    EXPECT_LT(up.y / up.w, center.y / center.w - 0.05f);
    EXPECT_NEAR(up.x / up.w, center.x / center.w, 0.05f);
}

}  // namespace
}  // namespace morph::test
