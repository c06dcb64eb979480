// Paths through keyframe positions (supporting points), piecewise: segment i
// runs from point i to point i+1 with a local parameter u in [0, 1].
//   Linear      straight segments (a polyline)
//   CatmullRom  centripetal Catmull-Rom (alpha = 0.5: no cusps or self-intersections within a
//               segment, Yuksel et al. 2011); passes through every point
//   Bezier      cubic Bézier segments; control points are given, or derived from the
//               neighbours (Catmull-Rom tangents / 3) so the curve is C1 through every point
// A closed curve (first point == last point) takes its end tangents from across the seam, so
// position and direction are continuous there: a smooth loop.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace morph {

enum class PathKind { Linear, CatmullRom, Bezier };

// "linear", "catmull-rom", "bezier".
const char* toString(PathKind kind);
std::optional<PathKind> parsePathKind(std::string_view name);

// Explicit Bézier handles for the segment from point i to point i+1.
struct BezierControls {
    glm::dvec3 out;  // second control point of the segment (leaving point i)
    glm::dvec3 in;   // third control point of the segment (arriving at point i+1)
};

class Curve {
public:
    // points.size() >= 2. `closed`: the caller asserts points.front() == points.back() (checked,
    // within 1e-9 relative to the curve's size); tangents then wrap across the seam. `controls`
    // (Bezier only, optional): one entry per segment. Returns nullopt + *error on bad input.
    static std::optional<Curve> create(PathKind kind, std::span<const glm::dvec3> points,
                                       bool closed, std::span<const BezierControls> controls,
                                       std::string* error);

    PathKind kind() const { return mKind; }
    bool closed() const { return mClosed; }
    size_t segmentCount() const;
    const std::vector<glm::dvec3>& points() const { return mPoints; }

    // Position, first and second derivative with respect to u, in segment `segment`.
    glm::dvec3 evaluate(size_t segment, double u) const;
    glm::dvec3 derivative(size_t segment, double u) const;
    glm::dvec3 secondDerivative(size_t segment, double u) const;

private:
    PathKind mKind = PathKind::Linear;
    bool mClosed = false;
    std::vector<glm::dvec3> mPoints;
    // Every segment as a cubic Bézier (linear and Catmull-Rom segments converted exactly), so
    // evaluation and derivatives have one implementation: 4 control points per segment.
    std::vector<glm::dvec3> mBezier;
};

// Arc length s along a curve, and its inverse, so that equal steps in s are equal distances in
// space (|p1-p0|/(t1-t0) = |p2-p1|/(t2-t1) = ...).
class ArcLength {
public:
    // Integrates |dC/du| per segment (adaptive Gauss-Legendre to a relative tolerance of 1e-10).
    // Holds no reference to the curve, so both can live side by side and move freely.
    explicit ArcLength(const Curve& curve);

    double totalLength() const { return mSegmentStarts.back(); }
    // Arc length from the curve's start to the start of segment i (i = 0..segmentCount).
    double lengthAtSegmentStart(size_t segment) const { return mSegmentStarts[segment]; }

    struct Location {
        size_t segment;
        double u;
    };
    // The point at arc length s (clamped to [0, totalLength]): the segment and the local u with
    // the curve's length from the start to (segment, u) equal to s within 1e-9 · totalLength.
    Location locate(const Curve& curve, double s) const;

    // Arc length from the curve's start to (segment, u).
    double lengthAt(const Curve& curve, size_t segment, double u) const;

private:
    std::vector<double> mSegmentStarts;  // segmentCount + 1 entries
    // Per segment, a table of (u, s) samples that locate() brackets before Newton refinement.
    std::vector<std::vector<double>> mTables;
};

// Equidistant supporting points (Radkowski, "Animations", "Calculating Supporting Points")
// for an explicit function y(x): points
// (x_k, y(x_k)), k = 0..count-1, with |p_{k+1} - p_k| = velocity · dt, starting at x0 and
// moving towards +x. For y = a·x + b the step is closed-form, Δx = v·dt / sqrt(1 + a²); other
// functions are solved numerically (the distance is monotonic in x_{k+1} for functions without
// vertical tangents).
std::vector<glm::dvec3> supportingPointsOnLine(double a, double b, double x0, double velocity,
                                               double dt, size_t count);
template <typename Function>
std::vector<glm::dvec3> supportingPointsOnFunction(Function y, double x0, double velocity,
                                                   double dt, size_t count);

}  // namespace morph

#include "core/curve_inl.h"
