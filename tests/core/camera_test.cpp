#include "core/camera.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include <random>
#include <tuple>
#include <utility>

#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec4.hpp>

#include "core/image.h"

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

// ---------------------------------------------------------------------------------------------
// Up axes, orbits and the exact framing of drawn points.

TEST(UpAxis, everyAxisIsTurnedOntoPositiveYByARotation) {
    const std::pair<UpAxis, glm::vec3> cases[] = {{UpAxis::PositiveY, {0, 1, 0}},
                                                  {UpAxis::PositiveZ, {0, 0, 1}},
                                                  {UpAxis::NegativeY, {0, -1, 0}},
                                                  {UpAxis::NegativeZ, {0, 0, -1}}};
    for (const auto& [up, axis] : cases) {
        const glm::mat4 m = upAxisRotation(up);
        const glm::vec3 turned(m * glm::vec4(axis, 0.0f));
        EXPECT_NEAR(glm::length(turned - glm::vec3(0, 1, 0)), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::determinant(glm::mat3(m)), 1.0f, 1e-6f);  // no mirror
        // X stays: the turn is about X, so the model's left and right are kept.
        EXPECT_NEAR(glm::length(glm::vec3(m * glm::vec4(1, 0, 0, 0)) - glm::vec3(1, 0, 0)), 0.0f,
                    1e-6f);
    }
}

TEST(OrbitBasis, isOrthonormalAtEveryAngleIncludingThePoles) {
    for (double yaw : {-720.0, -90.0, 0.0, 30.0, 135.0, 400.0}) {
        for (double pitch : {-90.0, -45.0, 0.0, 20.0, 89.9, 90.0}) {
            SCOPED_TRACE(testing::Message() << "yaw " << yaw << " pitch " << pitch);
            const ViewBasis b = orbitBasis(yaw, pitch);
            EXPECT_NEAR(glm::length(b.right), 1.0, 1e-12);
            EXPECT_NEAR(glm::length(b.up), 1.0, 1e-12);
            EXPECT_NEAR(glm::length(b.forward), 1.0, 1e-12);
            EXPECT_NEAR(glm::dot(b.right, b.up), 0.0, 1e-12);
            EXPECT_NEAR(glm::dot(b.right, b.forward), 0.0, 1e-12);
            EXPECT_NEAR(glm::dot(b.up, b.forward), 0.0, 1e-12);
            // Right-handed view: right x up = -forward (the view looks down -Z).
            EXPECT_NEAR(glm::length(glm::cross(b.right, b.up) + b.forward), 0.0, 1e-12);
            // Screen up never points below the horizon: the picture is not upside down.
            EXPECT_GE(b.up.y, -1e-12);
        }
    }
    const ViewBasis front = orbitBasis(0.0, 0.0);
    EXPECT_NEAR(glm::length(front.forward - glm::dvec3(0, 0, -1)), 0.0, 1e-12);
    const ViewBasis side = orbitBasis(90.0, 0.0);  // from +X
    EXPECT_NEAR(glm::length(side.forward - glm::dvec3(-1, 0, 0)), 0.0, 1e-12);
    const ViewBasis top = orbitBasis(0.0, 90.0);  // from above
    EXPECT_NEAR(glm::length(top.forward - glm::dvec3(0, -1, 0)), 0.0, 1e-12);
}

glm::dvec3 toNdc(const Camera& camera, const glm::vec3& p) {
    const glm::dvec4 clip = glm::dmat4(camera.viewProjection()) * glm::dvec4(glm::dvec3(p), 1.0);
    return glm::dvec3(clip) / clip.w;
}

struct NdcExtent {
    glm::dvec2 min{1e300};
    glm::dvec2 max{-1e300};
    bool allInFront = true;
    bool allWithinDepth = true;
};

NdcExtent extentOf(const Camera& camera, const std::vector<glm::vec3>& points) {
    NdcExtent e;
    for (const glm::vec3& p : points) {
        const glm::dvec4 clip =
            glm::dmat4(camera.viewProjection()) * glm::dvec4(glm::dvec3(p), 1.0);
        e.allInFront = e.allInFront && clip.w > 0.0;
        const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
        e.allWithinDepth = e.allWithinDepth && ndc.z > 0.0 && ndc.z < 1.0;
        e.min = glm::min(e.min, glm::dvec2(ndc));
        e.max = glm::max(e.max, glm::dvec2(ndc));
    }
    return e;
}

// A lopsided cloud: a dense blob, a long thin arm to one side and a few far points behind, so
// that neither the box centre nor the mean is the centre of the picture.
std::vector<glm::vec3> lopsidedCloud(uint32_t seed, size_t count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::vector<glm::vec3> points;
    for (size_t i = 0; i < count; ++i) {
        const glm::vec3 p(unit(rng), unit(rng), unit(rng));
        switch (i % 3) {
            case 0:
                points.push_back(glm::vec3(3, -1, 2) + 0.5f * p);
                break;
            case 1:
                points.push_back(glm::vec3(3 + 4.0f * (p.x + 1.0f), -1 + 0.1f * p.y, 2 + p.z));
                break;
            default:
                points.push_back(glm::vec3(3, 1.5f, -4) + 2.0f * p);
                break;
        }
    }
    return points;
}

class FitPerspectiveTest
    : public testing::TestWithParam<std::tuple<float, float, std::pair<double, double>>> {};

TEST_P(FitPerspectiveTest, everyPointIsInsideAndTheExtentIsCentredAndTight) {
    const auto [aspect, fov, angles] = GetParam();
    // More points than one reduction holds, so the kept hull vertices decide the fit and the
    // check below runs over every original point.
    const std::vector<glm::vec3> cloud = lopsidedCloud(7, 100000);
    FramingPoints framing(orbitBasis(angles.first, angles.second));
    for (const glm::vec3& p : cloud) {
        framing.add(p);
    }
    EXPECT_LT(framing.viewPoints().size(), 20000u);  // the hulls, not the cloud
    const Camera camera = fitPerspective(framing, fov, aspect);
    const NdcExtent e = extentOf(camera, cloud);
    EXPECT_TRUE(e.allInFront);
    EXPECT_TRUE(e.allWithinDepth);
    const double fill = kFramingFill;
    for (int axis = 0; axis < 2; ++axis) {
        SCOPED_TRACE(axis == 0 ? "x" : "y");
        EXPECT_LE(e.max[axis], fill + 1e-4);
        EXPECT_GE(e.min[axis], -fill - 1e-4);
        EXPECT_NEAR(e.min[axis] + e.max[axis], 0.0, 1e-4);  // centred
    }
    // Tight: one axis fills exactly its share of the image (a 120-degree view would have to put
    // the eye on the cloud's nearest corner, so it stays back and fills less).
    const double largest = std::max(e.max.x - e.min.x, e.max.y - e.min.y);
    if (fov < 100.0f) {
        EXPECT_NEAR(largest, 2.0 * fill, 1e-4);
    } else {
        EXPECT_GT(largest, fill);
    }
}

INSTANTIATE_TEST_SUITE_P(AspectsFovsAngles, FitPerspectiveTest,
                         testing::Combine(testing::Values(1.0f, 2.5f, 0.4f),
                                          testing::Values(40.0f, 10.0f, 120.0f),
                                          testing::Values(std::make_pair(30.0, 20.0),
                                                          std::make_pair(-150.0, -60.0),
                                                          std::make_pair(0.0, 90.0))));

TEST(FitPerspective, aSinglePointOrNoPointsGiveAFiniteCamera) {
    for (size_t count : {0u, 1u, 3u}) {
        FramingPoints framing(orbitBasis(30.0, 20.0));
        for (size_t i = 0; i < count; ++i) {
            framing.add(glm::vec3(1.0f, 2.0f, 3.0f));
        }
        const Camera camera = fitPerspective(framing, 40.0f, 1.0f);
        const glm::mat4 vp = camera.viewProjection();
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                EXPECT_TRUE(std::isfinite(vp[c][r])) << count << " points";
            }
        }
        if (count > 0) {
            const glm::dvec3 ndc = toNdc(camera, glm::vec3(1.0f, 2.0f, 3.0f));
            EXPECT_NEAR(ndc.x, 0.0, 1e-4);
            EXPECT_NEAR(ndc.y, 0.0, 1e-4);
            EXPECT_GT(ndc.z, 0.0);
            EXPECT_LT(ndc.z, 1.0);
        }
    }
}

TEST(OrbitAtDistance, looksAtTheBoxCentreFromTheGivenDistance) {
    const std::vector<glm::vec3> cloud = lopsidedCloud(3, 3000);
    FramingPoints framing(orbitBasis(45.0, 10.0));
    for (const glm::vec3& p : cloud) {
        framing.add(p);
    }
    const glm::vec3 center = framing.bounds().center();
    const Camera camera = orbitAtDistance(framing, 50.0f, 30.0f, 1.5f);
    EXPECT_NEAR(glm::length(camera.eye - center), 50.0f, 1e-3f);
    const glm::dvec3 ndc = toNdc(camera, center);
    EXPECT_NEAR(ndc.x, 0.0, 1e-5);
    EXPECT_NEAR(ndc.y, 0.0, 1e-5);
    const NdcExtent e = extentOf(camera, cloud);
    EXPECT_TRUE(e.allInFront);
    EXPECT_TRUE(e.allWithinDepth);
}

TEST(LookAtCamera, theTargetIsInTheMiddleAndWorldUpIsUp) {
    const glm::dvec3 eye(4.0, 3.0, 8.0);
    const glm::dvec3 target(1.0, 0.5, -1.0);
    FramingPoints framing(lookAtBasis(eye, target));
    const std::vector<glm::vec3> cloud = lopsidedCloud(5, 500);
    for (const glm::vec3& p : cloud) {
        framing.add(p);
    }
    const Camera camera = lookAtCamera(eye, framing, 40.0f, 1.0f);
    const glm::dvec3 ndc = toNdc(camera, glm::vec3(target));
    EXPECT_NEAR(ndc.x, 0.0, 1e-5);
    EXPECT_NEAR(ndc.y, 0.0, 1e-5);
    // Framebuffer Y points down: a point above the target is in the upper half.
    EXPECT_LT(toNdc(camera, glm::vec3(target + glm::dvec3(0, 1, 0))).y, 0.0);
    EXPECT_TRUE(extentOf(camera, cloud).allWithinDepth);
    // Straight down is no special case.
    const ViewBasis down = lookAtBasis({0, 5, 0}, {0, 0, 0});
    EXPECT_NEAR(glm::length(down.forward - glm::dvec3(0, -1, 0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(down.right, down.up), 0.0, 1e-12);
}

TEST(GltfCameras, perspectiveNodeLooksDownItsLocalMinusZ) {
    // A node at (0, 0, 5) turned 90 degrees about Y looks along world -X.
    const glm::dmat4 world = glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 5)),
                                         glm::radians(90.0), glm::dvec3(0, 1, 0));
    const Camera camera = perspectiveAt(world, glm::radians(60.0), 1.0, 0.1, std::nullopt);
    EXPECT_NEAR(glm::length(camera.eye - glm::vec3(0, 0, 5)), 0.0f, 1e-6f);
    const glm::dvec3 ahead = toNdc(camera, glm::vec3(-10.0f, 0.0f, 5.0f));
    EXPECT_NEAR(ahead.x, 0.0, 1e-6);
    EXPECT_NEAR(ahead.y, 0.0, 1e-6);
    EXPECT_GT(ahead.z, 0.0);
    EXPECT_LT(ahead.z, 1.0);  // infinite far plane: every distance is inside
    EXPECT_LT(toNdc(camera, glm::vec3(-1e6f, 0.0f, 5.0f)).z, 1.0);
    // The edge of the vertical field of view: 30 degrees up is the top of the image.
    const double up = std::tan(glm::radians(30.0)) * 10.0;
    EXPECT_NEAR(toNdc(camera, glm::vec3(-10.0f, static_cast<float>(up), 5.0f)).y, -1.0, 1e-5);
    // A scaled node is the same camera: scale is divided out.
    const Camera scaled =
        perspectiveAt(glm::scale(world, glm::dvec3(3.0)), glm::radians(60.0), 1.0, 0.1, 100.0);
    EXPECT_NEAR(toNdc(scaled, glm::vec3(-10.0f, static_cast<float>(up), 5.0f)).y, -1.0, 1e-5);
}

TEST(GltfCameras, orthographicVolumeMapsToTheImageEdges) {
    const glm::dmat4 world = glm::translate(glm::dmat4(1.0), glm::dvec3(1, 2, 10));
    const Camera camera = orthographicAt(world, 4.0, 2.0, 1.0, 21.0);
    const glm::dvec3 corner = toNdc(camera, glm::vec3(1.0f + 4.0f, 2.0f + 2.0f, 0.0f));
    EXPECT_NEAR(corner.x, 1.0, 1e-6);
    EXPECT_NEAR(corner.y, -1.0, 1e-6);                              // up is the top of the image
    EXPECT_NEAR(toNdc(camera, glm::vec3(1, 2, 9)).z, 0.0, 1e-6);    // znear
    EXPECT_NEAR(toNdc(camera, glm::vec3(1, 2, -11)).z, 1.0, 1e-6);  // zfar
    // No perspective: the same offset at another depth lands on the same pixel.
    EXPECT_NEAR(toNdc(camera, glm::vec3(5.0f, 4.0f, -5.0f)).x, 1.0, 1e-6);
}

TEST(UnmixBackground, aTransparentBackgroundLeavesTheSurfaceColourAtEdges) {
    // An edge pixel covered half by a surface of colour (200, 100, 50), resolved over a
    // background of (255, 255, 255, 0): c = 0.5 s + 0.5 B, a = 0.5.
    Image image;
    image.width = 3;
    image.height = 1;
    image.rgba = {228, 178, 153, 128,  // the edge
                  200, 100, 50,  255,  // the surface
                  255, 255, 255, 0};   // the background
    unmixBackground(image, {1.0f, 1.0f, 1.0f, 0.0f});
    EXPECT_NEAR(image.rgba[0], 200, 2);
    EXPECT_NEAR(image.rgba[1], 100, 2);
    EXPECT_NEAR(image.rgba[2], 50, 2);
    EXPECT_EQ(image.rgba[3], 128);
    EXPECT_EQ(std::vector<uint8_t>(image.rgba.begin() + 4, image.rgba.end()),
              (std::vector<uint8_t>{200, 100, 50, 255, 255, 255, 255, 0}));
    // An opaque background changes nothing.
    Image opaque = image;
    opaque.rgba[3] = 10;
    Image copy = opaque;
    unmixBackground(copy, {0.0f, 0.0f, 0.0f, 1.0f});
    EXPECT_EQ(copy.rgba, opaque.rgba);
}

}  // namespace
}  // namespace morph
