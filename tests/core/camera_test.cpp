#include "core/camera.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

namespace morph {
namespace {

// An off-centre, non-cubic box so that framing cannot pass by accident at the origin.
Bounds testBounds() {
    Bounds bounds;
    bounds.add({-1.0f, 2.0f, -3.0f});
    bounds.add({3.0f, 5.0f, 1.0f});
    return bounds;
}

glm::vec4 toClip(const Camera& camera, const glm::vec3& p) {
    return camera.viewProjection() * glm::vec4(p, 1.0f);
}

std::array<glm::vec3, 8> corners(const Bounds& b) {
    return {glm::vec3{b.min.x, b.min.y, b.min.z}, {b.max.x, b.min.y, b.min.z},
            {b.min.x, b.max.y, b.min.z},          {b.max.x, b.max.y, b.min.z},
            {b.min.x, b.min.y, b.max.z},          {b.max.x, b.min.y, b.max.z},
            {b.min.x, b.max.y, b.max.z},          {b.max.x, b.max.y, b.max.z}};
}

class FrameBoundsTest : public testing::TestWithParam<float> {};

TEST_P(FrameBoundsTest, centerProjectsToTheMiddleOfClipSpace) {
    const Bounds bounds = testBounds();
    const Camera camera = frameBounds(bounds, GetParam());
    const glm::vec4 clip = toClip(camera, bounds.center());
    ASSERT_GT(clip.w, 0.0f);  // in front of the camera
    EXPECT_NEAR(clip.x / clip.w, 0.0f, 1e-5f);
    EXPECT_NEAR(clip.y / clip.w, 0.0f, 1e-5f);
    EXPECT_GT(clip.z / clip.w, 0.0f);  // Vulkan depth range [0, 1]
    EXPECT_LT(clip.z / clip.w, 1.0f);
}

TEST_P(FrameBoundsTest, allCornersAreInsideClipSpace) {
    const Bounds bounds = testBounds();
    const Camera camera = frameBounds(bounds, GetParam());
    for (const glm::vec3& corner : corners(bounds)) {
        const glm::vec4 clip = toClip(camera, corner);
        SCOPED_TRACE(testing::Message()
                     << "corner (" << corner.x << ", " << corner.y << ", " << corner.z << ")");
        ASSERT_GT(clip.w, 0.0f);
        EXPECT_LE(std::abs(clip.x), clip.w);
        EXPECT_LE(std::abs(clip.y), clip.w);
        EXPECT_GE(clip.z, 0.0f);
        EXPECT_LE(clip.z, clip.w);
    }
}

TEST_P(FrameBoundsTest, worldUpIsNegativeClipY) {
    const Bounds bounds = testBounds();
    const Camera camera = frameBounds(bounds, GetParam());
    const float r = bounds.radius();
    // Vulkan's framebuffer Y points down: a point above the centre lands in the upper half,
    // which is negative y after the perspective divide.
    const glm::vec4 above = toClip(camera, bounds.center() + glm::vec3(0.0f, 0.5f * r, 0.0f));
    ASSERT_GT(above.w, 0.0f);
    EXPECT_LT(above.y / above.w, 0.0f);
    const glm::vec4 below = toClip(camera, bounds.center() - glm::vec3(0.0f, 0.5f * r, 0.0f));
    ASSERT_GT(below.w, 0.0f);
    EXPECT_GT(below.y / below.w, 0.0f);
    // X is not mirrored: the camera looks from +X+Y+Z, so world +X is to the right.
    const glm::vec4 right = toClip(camera, bounds.center() + glm::vec3(0.5f * r, 0.0f, 0.0f));
    ASSERT_GT(right.w, 0.0f);
    EXPECT_GT(right.x / right.w, 0.0f);
}

TEST_P(FrameBoundsTest, eyeIsOutsideTheBoundingSphere) {
    const Bounds bounds = testBounds();
    const Camera camera = frameBounds(bounds, GetParam());
    EXPECT_GT(glm::length(camera.eye - bounds.center()), bounds.radius());
    // The eye sits above, to the right of and in front of the centre (a three-quarter view).
    EXPECT_GT(camera.eye.x, bounds.center().x);
    EXPECT_GT(camera.eye.y, bounds.center().y);
    EXPECT_GT(camera.eye.z, bounds.center().z);
}

INSTANTIATE_TEST_SUITE_P(AspectRatios, FrameBoundsTest, testing::Values(1.0f, 2.0f, 0.5f));

TEST(FrameBounds, emptyBoundsGiveAFiniteCamera) {
    const Camera camera = frameBounds(Bounds{}, 1.0f);
    const glm::mat4 vp = camera.viewProjection();
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_TRUE(std::isfinite(vp[c][r])) << "column " << c << ", row " << r;
        }
    }
    const glm::vec4 origin = toClip(camera, glm::vec3(0.0f));
    ASSERT_GT(origin.w, 0.0f);
    EXPECT_NEAR(origin.x / origin.w, 0.0f, 1e-4f);
    EXPECT_NEAR(origin.y / origin.w, 0.0f, 1e-4f);
}

}  // namespace
}  // namespace morph
