// Cameras with Vulkan's clip conventions (depth in [0, 1], +Y down in framebuffer space), so the
// renderer can use the matrices unchanged: a quick bounding-sphere framing (the renderer's
// default), the exact framing of what is drawn that `render` uses, and glTF's cameras.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/mesh.h"

namespace morph {

struct Camera {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::vec3 eye{0.0f};
    // How far ahead of the eye, along the view axis, the framed points' depths are centred: the
    // pivot an interactive camera orbits (0 where no points were framed).
    float focusDistance = 0.0f;

    glm::mat4 viewProjection() const { return projection * view; }
};

// Looks at the bounds' centre from a three-quarter view above and to the right, far enough that
// the bounding sphere fits the vertical and the horizontal field of view.
Camera frameBounds(const Bounds& bounds, float aspectRatio);

// The same for a sphere: the tighter fit when the points' bounding sphere is known.
Camera frameSphere(const glm::vec3& center, float radius, float aspectRatio);

// Which model axis points up. The renderer's world is Y-up (its light and sky come from +Y), so
// a model of another convention is turned by upAxisRotation before it is drawn.
enum class UpAxis { PositiveY, PositiveZ, NegativeY, NegativeZ };

// The rotation about X that carries `up` onto +Y and keeps the model right-handed:
//     +Z up: (x, y, z) -> (x, z, -y)     -Z up: (x, y, z) -> (x, -z, y)
//     -Y up: (x, y, z) -> (x, -y, -z)    +Y up: identity
glm::mat4 upAxisRotation(UpAxis up);

// The default view of a framed camera, in degrees: a three-quarter view from above and to the
// right, and the vertical field of view.
inline constexpr float kDefaultYawDegrees = 30.0f;
inline constexpr float kDefaultPitchDegrees = 20.0f;
inline constexpr float kDefaultFovDegrees = 40.0f;

// The share of the image's half-width and half-height that a framed camera fills with the drawn
// points: 0.9 leaves 5% of each side free, so no drawn pixel touches the border.
inline constexpr float kFramingFill = 0.9f;

// A camera's orientation: right, up and forward (the viewing direction), orthonormal, in world
// space. The view matrix maps them to +X, +Y and -Z of view space.
struct ViewBasis {
    glm::dvec3 right{1.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    glm::dvec3 forward{0.0, 0.0, -1.0};
};

// The orientation of an eye that orbits the target at `yaw` degrees about +Y (0 looks from +Z,
// 90 from +X) and `pitch` degrees above the horizon (90 looks straight down). The eye sits in
// the direction d = (cos p sin y, sin p, cos p cos y) from the target; forward = -d,
// right = (cos y, 0, -sin y) (perpendicular to d at every pitch, so the poles are no special
// case), up = right x forward.
ViewBasis orbitBasis(double yawDegrees, double pitchDegrees);

// The orientation of an eye at `eye` looking at `target` with world +Y up on screen; looking
// straight up or down, the screen's right is world +X. eye must differ from target.
ViewBasis lookAtBasis(const glm::dvec3& eye, const glm::dvec3& target);

// The points a camera must show (every morphed vertex of every drawn instance, of every frame),
// held in the coordinates of one view orientation: a = right, b = up, c = forward. Only the
// points that can decide a fit are kept: the vertices of the convex hulls of the (a, c) and the
// (b, c) projections. Every fit below is a maximum of a linear-fractional function such as
// (a - e) / (c - ec), which over a convex set is reached at a vertex of the hull, so the
// reduction changes no result and keeps memory bounded for any number of frames.
class FramingPoints {
public:
    explicit FramingPoints(const ViewBasis& basis);

    void add(const glm::vec3& worldPoint);
    bool empty() const { return mBounds.empty(); }
    // The world-space bounding box of every point added.
    const Bounds& bounds() const { return mBounds; }
    const ViewBasis& basis() const { return mBasis; }
    // The kept points in view coordinates (a, b, c), hulls reduced.
    std::span<const glm::dvec3> viewPoints();

private:
    void reduce();

    ViewBasis mBasis;
    Bounds mBounds;
    std::vector<glm::dvec3> mPoints;
    size_t mReducedSize = 0;
    // The reduction's scratch, kept so that repeated reductions allocate nothing.
    std::vector<char> mFlags;
    std::vector<uint32_t> mOrder;
    std::vector<uint32_t> mHull;
};

// Frames the points exactly for a perspective camera of vertical field of view `fovDegrees` and
// the image's aspect ratio, looking along points.basis(). With t_x, t_y the tangents of the half
// fields of view times kFramingFill, a point (a, b, c) seen from the eye (e_a, e_b, e_c) is
// inside the filled part of the image when |a - e_a| <= t_x (c - e_c) and likewise for b. The
// nearest eye depth that holds every point is e_c = min over the axes of
// (min(a + t_x c) - max(a - t_x c)) / (2 t_x); along the axis that decides it, both extremes
// touch the filled edge. Along each axis e_a then centres the points' image: it solves
// max (a - e_a) / (c - e_c) = max (e_a - a) / (c - e_c) (by bisection; both sides are
// monotonic in e_a), so the drawn extent is symmetric about the image centre. Where the fit
// would put the eye within 5% of the points' radius of a point (a single point, or a very wide
// field of view around a corner pointing at the eye) the eye stays that far back instead.
Camera fitPerspective(FramingPoints& points, float fovDegrees, float aspectRatio);

// An eye at `distance` from the centre of the points' bounding box, looking along
// points.basis(); near and far hold every point in front of the eye.
Camera orbitAtDistance(FramingPoints& points, float distance, float fovDegrees, float aspectRatio);

// An eye at `eye` looking at `target` (points framed with lookAtBasis(eye, target)); near and
// far hold every point in front of the eye.
Camera lookAtCamera(const glm::dvec3& eye, FramingPoints& points, float fovDegrees,
                    float aspectRatio);

// A camera placed by a world matrix (a glTF camera node: it looks along its local -Z with +Y
// up; scale is divided out). zfar empty: an infinite far plane.
Camera perspectiveAt(const glm::dmat4& cameraWorld, double yfovRadians, double aspectRatio,
                     double znear, std::optional<double> zfar);
// xmag and ymag are the half-width and half-height of the view volume.
Camera orthographicAt(const glm::dmat4& cameraWorld, double xmag, double ymag, double znear,
                      double zfar);

}  // namespace morph
