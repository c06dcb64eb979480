#include "core/camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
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

glm::mat4 upAxisRotation(UpAxis up) {
    glm::mat4 m(1.0f);
    switch (up) {
        case UpAxis::PositiveY:
            break;
        case UpAxis::PositiveZ:  // y' = z, z' = -y
            m[1] = glm::vec4(0.0f, 0.0f, -1.0f, 0.0f);
            m[2] = glm::vec4(0.0f, 1.0f, 0.0f, 0.0f);
            break;
        case UpAxis::NegativeZ:  // y' = -z, z' = y
            m[1] = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
            m[2] = glm::vec4(0.0f, -1.0f, 0.0f, 0.0f);
            break;
        case UpAxis::NegativeY:  // y' = -y, z' = -z
            m[1] = glm::vec4(0.0f, -1.0f, 0.0f, 0.0f);
            m[2] = glm::vec4(0.0f, 0.0f, -1.0f, 0.0f);
            break;
    }
    return m;
}

ViewBasis orbitBasis(double yawDegrees, double pitchDegrees) {
    const double yaw = glm::radians(yawDegrees);
    const double pitch = glm::radians(pitchDegrees);
    const glm::dvec3 toEye(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                           std::cos(pitch) * std::cos(yaw));
    ViewBasis basis;
    basis.forward = -toEye;
    basis.right = glm::dvec3(std::cos(yaw), 0.0, -std::sin(yaw));
    basis.up = glm::cross(basis.right, basis.forward);
    return basis;
}

ViewBasis lookAtBasis(const glm::dvec3& eye, const glm::dvec3& target) {
    ViewBasis basis;
    basis.forward = glm::normalize(target - eye);
    const glm::dvec3 side = glm::cross(basis.forward, glm::dvec3(0.0, 1.0, 0.0));
    basis.right = glm::length(side) > 1e-9 ? glm::normalize(side) : glm::dvec3(1.0, 0.0, 0.0);
    basis.up = glm::cross(basis.right, basis.forward);
    return basis;
}

namespace {

// Points kept unreduced before the hulls are taken again; bounds memory and sorting work.
constexpr size_t kReduceAbove = size_t{1} << 16;

double cross2(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Marks the points whose (u, v) = (p[axis], p.z) is a vertex of the 2D convex hull (Andrew's
// monotone chain; collinear points on an edge are not vertices and are left unmarked).
// `order` and `hull` are scratch, kept by the caller so that repeated calls allocate nothing.
void markHull(const std::vector<glm::dvec3>& points, int axis, std::vector<char>& keep,
              std::vector<uint32_t>& order, std::vector<uint32_t>& hull) {
    order.resize(points.size());
    for (size_t i = 0; i < order.size(); ++i) {
        order[i] = static_cast<uint32_t>(i);
    }
    const auto uv = [&](size_t i) { return glm::dvec2(points[i][axis], points[i].z); };
    std::sort(order.begin(), order.end(), [&](uint32_t l, uint32_t r) {
        const glm::dvec2 a = uv(l);
        const glm::dvec2 b = uv(r);
        return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    if (order.size() <= 2) {
        for (size_t i : order) {
            keep[i] = 1;
        }
        return;
    }
    hull.resize(2 * order.size());
    size_t k = 0;
    for (size_t i = 0; i < order.size(); ++i) {  // lower chain
        while (k >= 2 && cross2(uv(hull[k - 2]), uv(hull[k - 1]), uv(order[i])) <= 0.0) {
            --k;
        }
        hull[k++] = order[i];
    }
    for (size_t i = order.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
        while (k >= lower && cross2(uv(hull[k - 2]), uv(hull[k - 1]), uv(order[i])) <= 0.0) {
            --k;
        }
        hull[k++] = order[i];
    }
    for (size_t i = 0; i < k; ++i) {
        keep[hull[i]] = 1;
    }
}

// Marks the points whose (u, v) = (p[axis], p.z) is not strictly inside the polygon of the
// points extreme along the directions k * 45 degrees (which, in angular order, is convex and
// counter-clockwise, and lies inside the convex hull).
void markOutsideOctagon(const std::vector<glm::dvec3>& points, int axis,
                        std::vector<char>& outside) {
    if (points.empty()) {
        return;
    }
    constexpr double h = 0.70710678118654752;
    const glm::dvec2 directions[8] = {{1, 0},  {h, h},   {0, 1},  {-h, h},
                                      {-1, 0}, {-h, -h}, {0, -1}, {h, -h}};
    const auto uv = [&](size_t i) { return glm::dvec2(points[i][axis], points[i].z); };
    size_t extreme[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    double best[8];
    for (int k = 0; k < 8; ++k) {
        best[k] = glm::dot(uv(0), directions[k]);
    }
    for (size_t i = 1; i < points.size(); ++i) {
        const glm::dvec2 q = uv(i);
        for (int k = 0; k < 8; ++k) {
            const double d = glm::dot(q, directions[k]);
            if (d > best[k]) {
                best[k] = d;
                extreme[k] = i;
            }
        }
    }
    std::array<glm::dvec2, 8> polygon;
    size_t corners = 0;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec2 v = uv(extreme[k]);
        if (corners == 0 || v != polygon[corners - 1]) {
            polygon[corners++] = v;
        }
    }
    while (corners > 1 && polygon[corners - 1] == polygon[0]) {
        --corners;
    }
    if (corners < 3) {
        std::fill(outside.begin(), outside.end(), char{1});
        return;
    }
    for (size_t i = 0; i < points.size(); ++i) {
        if (outside[i] != 0) {
            continue;
        }
        const glm::dvec2 q = uv(i);
        for (size_t e = 0; e < corners; ++e) {
            if (cross2(polygon[e], polygon[(e + 1) % corners], q) <= 0.0) {
                outside[i] = 1;
                break;
            }
        }
    }
}

// Vulkan's clip conventions: depth in [0, 1], framebuffer Y down.
glm::mat4 vulkanPerspective(double yfov, double aspect, double znear, std::optional<double> zfar) {
    glm::dmat4 p;
    if (zfar) {
        p = glm::perspectiveRH_ZO(yfov, aspect, znear, *zfar);
    } else {
        // The limit of perspectiveRH_ZO as far -> infinity: depth = 1 - near / distance.
        const double f = 1.0 / std::tan(0.5 * yfov);
        p = glm::dmat4(0.0);
        p[0][0] = f / aspect;
        p[1][1] = f;
        p[2][2] = -1.0;
        p[2][3] = -1.0;
        p[3][2] = -znear;
    }
    p[1][1] *= -1.0;
    return glm::mat4(p);
}

glm::mat4 viewMatrix(const ViewBasis& basis, const glm::dvec3& eye) {
    glm::dmat4 view(1.0);
    for (int c = 0; c < 3; ++c) {
        view[c][0] = basis.right[c];
        view[c][1] = basis.up[c];
        view[c][2] = -basis.forward[c];
    }
    view[3][0] = -glm::dot(basis.right, eye);
    view[3][1] = -glm::dot(basis.up, eye);
    view[3][2] = glm::dot(basis.forward, eye);
    return glm::mat4(view);
}

// Near and far planes around the points' depths seen from an eye at depth eyeDepth (along
// forward): half the nearest and twice the farthest, or a small near plane when points lie at
// or behind the eye (those are not drawn, as any camera would show them).
std::pair<double, double> depthRange(std::span<const glm::dvec3> points, double eyeDepth,
                                     double scale) {
    if (points.empty()) {
        return {0.01 * scale, 100.0 * scale};
    }
    double nearest = std::numeric_limits<double>::infinity();
    double farthest = 0.0;
    for (const glm::dvec3& p : points) {
        nearest = std::min(nearest, p.z - eyeDepth);
        farthest = std::max(farthest, p.z - eyeDepth);
    }
    const double minimumNear = 1e-4 * std::max(scale, 1e-6);
    const double znear = nearest > minimumNear * 2.0 ? 0.5 * nearest : minimumNear;
    return {znear, std::max(2.0 * farthest, 4.0 * znear)};
}

Camera makeCamera(const ViewBasis& basis, const glm::dvec3& eye, std::span<const glm::dvec3> points,
                  double scale, float fovDegrees, float aspectRatio) {
    const auto [znear, zfar] = depthRange(points, glm::dot(eye, basis.forward), scale);
    Camera camera;
    camera.eye = glm::vec3(eye);
    camera.view = viewMatrix(basis, eye);
    camera.projection =
        vulkanPerspective(glm::radians(static_cast<double>(fovDegrees)), aspectRatio, znear, zfar);
    if (!points.empty()) {
        const double eyeDepth = glm::dot(eye, basis.forward);
        double nearest = std::numeric_limits<double>::infinity();
        double farthest = -nearest;
        for (const glm::dvec3& p : points) {
            nearest = std::min(nearest, p.z - eyeDepth);
            farthest = std::max(farthest, p.z - eyeDepth);
        }
        camera.focusDistance = static_cast<float>(0.5 * (nearest + farthest));
    }
    return camera;
}

// The size of the points, for tolerances and the planes of degenerate sets: their bounding
// radius, or 1 for a single point (or none).
double boundsScale(const Bounds& bounds) {
    const double radius = bounds.empty() ? 0.0 : static_cast<double>(bounds.radius());
    return radius > 0.0 ? radius : 1.0;
}

// The e that makes max (u - e) / (c - ec) equal max (e - u) / (c - ec) over the points, with
// u the coordinate `axis` (0: a, 1: b); every c - ec is positive.
double centredOffset(std::span<const glm::dvec3> points, int axis, double eyeDepth) {
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (const glm::dvec3& p : points) {
        low = std::min(low, p[axis]);
        high = std::max(high, p[axis]);
    }
    for (int iteration = 0; iteration < 200 && high - low > 0.0; ++iteration) {
        const double e = 0.5 * (low + high);
        if (e <= low || e >= high) {
            break;
        }
        double positive = -std::numeric_limits<double>::infinity();
        double negative = positive;
        for (const glm::dvec3& p : points) {
            const double depth = p.z - eyeDepth;
            positive = std::max(positive, (p[axis] - e) / depth);
            negative = std::max(negative, (e - p[axis]) / depth);
        }
        // More extent on the positive side: move the eye towards it.
        (positive > negative ? low : high) = e;
    }
    return 0.5 * (low + high);
}

}  // namespace

FramingPoints::FramingPoints(const ViewBasis& basis) : mBasis(basis) {
    // Room for the points between two reductions and for the reduction's scratch, so that adding
    // allocates nothing (unless the hulls themselves keep more than kReduceAbove points).
    mPoints.reserve(2 * kReduceAbove);
    mFlags.reserve(2 * kReduceAbove);
    mOrder.reserve(2 * kReduceAbove);
    mHull.reserve(4 * kReduceAbove);
}

void FramingPoints::add(const glm::vec3& worldPoint) {
    mBounds.add(worldPoint);
    const glm::dvec3 p(worldPoint);
    mPoints.emplace_back(glm::dot(p, mBasis.right), glm::dot(p, mBasis.up),
                         glm::dot(p, mBasis.forward));
    if (mPoints.size() > mReducedSize + kReduceAbove) {
        reduce();
    }
}

void FramingPoints::reduce() {
    // A linear pass first (Akl and Toussaint's heuristic): per plane, the points extreme along
    // eight directions span a polygon inside the hull, and a point strictly inside it is no hull
    // vertex. It leaves few points of a dense mesh for the sort of the exact hulls.
    std::vector<char>& outside = mFlags;
    outside.assign(mPoints.size(), 0);
    markOutsideOctagon(mPoints, 0, outside);
    markOutsideOctagon(mPoints, 1, outside);
    size_t candidates = 0;
    for (size_t i = 0; i < mPoints.size(); ++i) {
        if (outside[i] != 0) {
            mPoints[candidates++] = mPoints[i];
        }
    }
    mPoints.resize(candidates);
    std::vector<char>& keep = mFlags;
    keep.assign(mPoints.size(), 0);
    markHull(mPoints, 0, keep, mOrder, mHull);
    markHull(mPoints, 1, keep, mOrder, mHull);
    size_t kept = 0;
    for (size_t i = 0; i < mPoints.size(); ++i) {
        if (keep[i] != 0) {
            mPoints[kept++] = mPoints[i];
        }
    }
    mPoints.resize(kept);
    mReducedSize = kept;
}

std::span<const glm::dvec3> FramingPoints::viewPoints() {
    if (mPoints.size() != mReducedSize) {
        reduce();
    }
    return mPoints;
}

Camera fitPerspective(FramingPoints& framing, float fovDegrees, float aspectRatio) {
    const std::span<const glm::dvec3> points = framing.viewPoints();
    const ViewBasis& basis = framing.basis();
    const double scale = boundsScale(framing.bounds());
    if (points.empty()) {
        return makeCamera(basis, -basis.forward * 3.0, points, 1.0, fovDegrees, aspectRatio);
    }
    const double ty = std::tan(0.5 * glm::radians(static_cast<double>(fovDegrees))) *
                      static_cast<double>(kFramingFill);
    const double tangents[2] = {ty * static_cast<double>(aspectRatio), ty};
    double eyeDepth = std::numeric_limits<double>::infinity();
    double nearestDepth = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 2; ++axis) {
        const double t = tangents[axis];
        double lowerBound = -std::numeric_limits<double>::infinity();  // max(u - t c)
        double upperBound = std::numeric_limits<double>::infinity();   // min(u + t c)
        for (const glm::dvec3& p : points) {
            lowerBound = std::max(lowerBound, p[axis] - t * p.z);
            upperBound = std::min(upperBound, p[axis] + t * p.z);
            nearestDepth = std::min(nearestDepth, p.z);
        }
        eyeDepth = std::min(eyeDepth, (upperBound - lowerBound) / (2.0 * t));
    }
    // A single point, or a very wide field of view around a corner that points at the eye, can
    // put the eye on a point: keep it 5% of the points' radius in front of them.
    eyeDepth = std::min(eyeDepth, nearestDepth - 0.05 * scale);
    const double ea = centredOffset(points, 0, eyeDepth);
    const double eb = centredOffset(points, 1, eyeDepth);
    const glm::dvec3 eye = ea * basis.right + eb * basis.up + eyeDepth * basis.forward;
    return makeCamera(basis, eye, points, scale, fovDegrees, aspectRatio);
}

Camera orbitAtDistance(FramingPoints& framing, float distance, float fovDegrees,
                       float aspectRatio) {
    const std::span<const glm::dvec3> points = framing.viewPoints();
    const glm::dvec3 center =
        framing.empty() ? glm::dvec3(0.0) : glm::dvec3(framing.bounds().center());
    const glm::dvec3 eye = center - framing.basis().forward * static_cast<double>(distance);
    return makeCamera(framing.basis(), eye, points, static_cast<double>(distance), fovDegrees,
                      aspectRatio);
}

Camera lookAtCamera(const glm::dvec3& eye, FramingPoints& framing, float fovDegrees,
                    float aspectRatio) {
    const std::span<const glm::dvec3> points = framing.viewPoints();
    return makeCamera(framing.basis(), eye, points, boundsScale(framing.bounds()), fovDegrees,
                      aspectRatio);
}

namespace {

// The eye and orientation of a camera node: its origin, and its local axes with scale divided
// out (-Z forward, +Y up).
std::pair<ViewBasis, glm::dvec3> placement(const glm::dmat4& world) {
    ViewBasis basis;
    basis.right = glm::normalize(glm::dvec3(world[0]));
    basis.up = glm::normalize(glm::dvec3(world[1]));
    basis.forward = -glm::normalize(glm::dvec3(world[2]));
    return {basis, glm::dvec3(world[3])};
}

}  // namespace

Camera perspectiveAt(const glm::dmat4& cameraWorld, double yfovRadians, double aspectRatio,
                     double znear, std::optional<double> zfar) {
    const auto [basis, eye] = placement(cameraWorld);
    Camera camera;
    camera.eye = glm::vec3(eye);
    camera.view = viewMatrix(basis, eye);
    camera.projection = vulkanPerspective(yfovRadians, aspectRatio, znear, zfar);
    return camera;
}

Camera orthographicAt(const glm::dmat4& cameraWorld, double xmag, double ymag, double znear,
                      double zfar) {
    const auto [basis, eye] = placement(cameraWorld);
    Camera camera;
    camera.eye = glm::vec3(eye);
    camera.view = viewMatrix(basis, eye);
    glm::dmat4 p = glm::orthoRH_ZO(-xmag, xmag, -ymag, ymag, znear, zfar);
    p[1][1] *= -1.0;
    camera.projection = glm::mat4(p);
    return camera;
}

}  // namespace morph
