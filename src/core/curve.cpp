#include "core/curve.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace morph {

namespace {

using glm::dvec3;

// A closed curve's first and last points must agree to this fraction of the curve's size; the
// same tolerance decides when two consecutive Catmull-Rom points count as one.
constexpr double kCoincidentTolerance = 1e-9;

// Samples per segment in an ArcLength table: locate() brackets in the table, then refines with
// Newton, so the table only has to make the start guess good (a cubic's speed varies little over
// 1/64 of a segment) and keep each refinement integral short.
constexpr size_t kTableIntervals = 64;

// Relative tolerance of the arc-length integration (the header's contract).
constexpr double kIntegrationTolerance = 1e-10;

// Enough halvings for any tolerance a double can resolve; a cusp (|C'| = 0, where the integrand
// has a kink) is the only place that needs more than a few.
constexpr int kMaxIntegrationDepth = 40;

bool isFinite(const dvec3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The diagonal of the axis-aligned bounding box: the length scale for relative tolerances.
double boundingSize(std::span<const dvec3> points) {
    dvec3 lo = points.front();
    dvec3 hi = points.front();
    for (const dvec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

void setError(std::string* error, std::string message) {
    if (error != nullptr) {
        *error = std::move(message);
    }
}

// The neighbours of segment i (points i and i+1) for tangent estimates: across the seam on a
// closed curve (p_{-1} = p_{n-2}, p_{n} = p_1, as the last point repeats the first), else a
// reflected phantom point (p_{-1} = 2 p_0 - p_1), which makes the end tangent the chord direction.
dvec3 previousPoint(std::span<const dvec3> p, bool closed, size_t i) {
    const size_t n = p.size();
    if (i > 0) {
        return p[i - 1];
    }
    return closed ? p[n - 2] : 2.0 * p[0] - p[1];
}

dvec3 nextPoint(std::span<const dvec3> p, bool closed, size_t i) {
    const size_t n = p.size();
    if (i + 1 < n) {
        return p[i + 1];
    }
    return closed ? p[1] : 2.0 * p[n - 1] - p[n - 2];
}

// Centripetal Catmull-Rom (alpha = 1/2) through p1 -> p2 with neighbours p0 and p3, as a cubic
// Bézier. The Barry-Goldman pyramid with knots t_{j+1} = t_j + |p_{j+1} - p_j|^alpha is a cubic in
// t, so its end tangents define it exactly in Hermite form (Yuksel, Schaefer, Keyser 2011, "On the
// parameterization of Catmull-Rom curves"):
//   m1 = (p1 - p0)/(t1 - t0) - (p2 - p0)/(t2 - t0) + (p2 - p1)/(t2 - t1)
//   m2 = (p2 - p1)/(t2 - t1) - (p3 - p1)/(t3 - t1) + (p3 - p2)/(t3 - t2)
// Mapping t in [t1, t2] onto u in [0, 1] scales both by (t2 - t1); a Hermite tangent m gives the
// Bézier handle at a third of it. alpha = 1/2 is the value that guarantees no cusp and no
// self-intersection within a segment (ibid.). Consecutive points must differ (checked in create).
std::array<dvec3, 4> centripetalToBezier(const dvec3& p0, const dvec3& p1, const dvec3& p2,
                                         const dvec3& p3) {
    const double d01 = std::sqrt(glm::length(p1 - p0));
    const double d12 = std::sqrt(glm::length(p2 - p1));
    const double d23 = std::sqrt(glm::length(p3 - p2));
    const dvec3 m1 = (p1 - p0) / d01 - (p2 - p0) / (d01 + d12) + (p2 - p1) / d12;
    const dvec3 m2 = (p2 - p1) / d12 - (p3 - p1) / (d12 + d23) + (p3 - p2) / d23;
    return {p1, p1 + m1 * (d12 / 3.0), p2 - m2 * (d12 / 3.0), p2};
}

// Speed |C'(u)| of one Bézier segment given by its 4 control points.
double bezierSpeed(const dvec3* b, double u) {
    const double v = 1.0 - u;
    return glm::length(
        3.0 * (v * v * (b[1] - b[0]) + 2.0 * u * v * (b[2] - b[1]) + u * u * (b[3] - b[2])));
}

// 5-point Gauss-Legendre on [a, b]: exact for polynomials up to degree 9, so a few halvings
// reach 1e-10 on the smooth speed of a cubic.
double gaussLegendre5(const dvec3* b, double a, double c) {
    static constexpr std::array<double, 5> kNodes = {0.0, -0.5384693101056830910,
                                                     0.5384693101056830910, -0.9061798459386639928,
                                                     0.9061798459386639928};
    static constexpr std::array<double, 5> kWeights = {0.5688888888888888889, 0.4786286704993664680,
                                                       0.4786286704993664680, 0.2369268850561890875,
                                                       0.2369268850561890875};
    const double half = 0.5 * (c - a);
    const double mid = 0.5 * (a + c);
    double sum = 0.0;
    for (size_t k = 0; k < kNodes.size(); ++k) {
        sum += kWeights[k] * bezierSpeed(b, mid + half * kNodes[k]);
    }
    return sum * half;
}

double adaptiveLength(const dvec3* b, double a, double c, double whole, double tolerance,
                      int depth) {
    const double mid = 0.5 * (a + c);
    const double left = gaussLegendre5(b, a, mid);
    const double right = gaussLegendre5(b, mid, c);
    if (depth <= 0 || std::abs(left + right - whole) <= tolerance) {
        return left + right;
    }
    return adaptiveLength(b, a, mid, left, 0.5 * tolerance, depth - 1) +
           adaptiveLength(b, mid, c, right, 0.5 * tolerance, depth - 1);
}

// The control polygon's length bounds the segment's arc length from above: the scale for the
// relative integration tolerance.
double controlPolygonLength(const dvec3* b) {
    return glm::length(b[1] - b[0]) + glm::length(b[2] - b[1]) + glm::length(b[3] - b[2]);
}

// Arc length of one Bézier segment over [a, c], to kIntegrationTolerance relative to the segment
// (apportioned by the width of [a, c], so a table's intervals add up within the tolerance).
double segmentLength(const dvec3* b, double a, double c) {
    if (c <= a) {
        return 0.0;
    }
    const double tolerance = kIntegrationTolerance * controlPolygonLength(b) * (c - a);
    return adaptiveLength(b, a, c, gaussLegendre5(b, a, c), tolerance, kMaxIntegrationDepth);
}

}  // namespace

const char* toString(PathKind kind) {
    switch (kind) {
        case PathKind::Linear:
            return "linear";
        case PathKind::CatmullRom:
            return "catmull-rom";
        case PathKind::Bezier:
            return "bezier";
    }
    return "unknown";
}

std::optional<PathKind> parsePathKind(std::string_view name) {
    for (PathKind kind : {PathKind::Linear, PathKind::CatmullRom, PathKind::Bezier}) {
        if (name == toString(kind)) {
            return kind;
        }
    }
    return std::nullopt;
}

std::optional<Curve> Curve::create(PathKind kind, std::span<const glm::dvec3> points, bool closed,
                                   std::span<const BezierControls> controls, std::string* error) {
    if (points.size() < 2) {
        setError(error, "a path needs at least 2 points, got " + std::to_string(points.size()));
        return std::nullopt;
    }
    for (size_t i = 0; i < points.size(); ++i) {
        if (!isFinite(points[i])) {
            setError(error, "point " + std::to_string(i) + " is not finite");
            return std::nullopt;
        }
    }
    const size_t segments = points.size() - 1;
    const double size = boundingSize(points);
    const double coincident = kCoincidentTolerance * size;
    if (closed && glm::length(points.back() - points.front()) > coincident) {
        setError(error, "a closed path must end at its first point (point " +
                            std::to_string(segments) + " differs from point 0)");
        return std::nullopt;
    }
    if (!controls.empty() && kind != PathKind::Bezier) {
        setError(error, std::string("bezier controls given for a ") + toString(kind) + " path");
        return std::nullopt;
    }
    if (!controls.empty() && controls.size() != segments) {
        setError(error, "bezier controls: " + std::to_string(controls.size()) + " given for " +
                            std::to_string(segments) + " segments (need none or one per segment)");
        return std::nullopt;
    }
    for (size_t i = 0; i < controls.size(); ++i) {
        if (!isFinite(controls[i].out) || !isFinite(controls[i].in)) {
            setError(error, "bezier controls " + std::to_string(i) + " are not finite");
            return std::nullopt;
        }
    }
    if (kind == PathKind::CatmullRom) {
        // Centripetal knots grow by sqrt(|p_{i+1} - p_i|); a repeated point gives a zero knot
        // interval and the tangent formula divides by it.
        for (size_t i = 1; i < points.size(); ++i) {
            if (glm::length(points[i] - points[i - 1]) <= coincident) {
                setError(error, "point " + std::to_string(i) + " repeats point " +
                                    std::to_string(i - 1) +
                                    " (catmull-rom needs distinct consecutive points)");
                return std::nullopt;
            }
        }
    }

    Curve curve;
    curve.mKind = kind;
    curve.mClosed = closed;
    curve.mPoints.assign(points.begin(), points.end());
    if (closed) {
        // Within tolerance is not equal: snap, so the seam has no jump at all.
        curve.mPoints.back() = curve.mPoints.front();
    }
    const std::span<const dvec3> p = curve.mPoints;
    curve.mBezier.reserve(4 * segments);
    for (size_t i = 0; i < segments; ++i) {
        const dvec3& a = p[i];
        const dvec3& b = p[i + 1];
        std::array<dvec3, 4> c;
        switch (kind) {
            case PathKind::Linear:
                // Evenly spaced handles: the Bézier is then a + u (b - a) exactly.
                c = {a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b};
                break;
            case PathKind::CatmullRom:
                c = centripetalToBezier(previousPoint(p, closed, i), a, b,
                                        nextPoint(p, closed, i + 1));
                break;
            case PathKind::Bezier:
                if (!controls.empty()) {
                    c = {a, controls[i].out, controls[i].in, b};
                } else {
                    // Uniform Catmull-Rom tangents m_i = (p_{i+1} - p_{i-1}) / 2, shared by both
                    // segments at a point, so the curve is C1 there (and across a closed seam).
                    const dvec3 mA = 0.5 * (b - previousPoint(p, closed, i));
                    const dvec3 mB = 0.5 * (nextPoint(p, closed, i + 1) - a);
                    c = {a, a + mA / 3.0, b - mB / 3.0, b};
                }
                break;
        }
        curve.mBezier.insert(curve.mBezier.end(), c.begin(), c.end());
    }
    return curve;
}

size_t Curve::segmentCount() const {
    return mPoints.size() - 1;
}

glm::dvec3 Curve::evaluate(size_t segment, double u) const {
    assert(segment < segmentCount());
    const dvec3* b = &mBezier[4 * std::min(segment, segmentCount() - 1)];
    // de Casteljau: numerically stable and exact at u = 0 and u = 1 (the points themselves).
    const dvec3 b01 = glm::mix(b[0], b[1], u);
    const dvec3 b12 = glm::mix(b[1], b[2], u);
    const dvec3 b23 = glm::mix(b[2], b[3], u);
    const dvec3 b012 = glm::mix(b01, b12, u);
    const dvec3 b123 = glm::mix(b12, b23, u);
    return glm::mix(b012, b123, u);
}

glm::dvec3 Curve::derivative(size_t segment, double u) const {
    assert(segment < segmentCount());
    const dvec3* b = &mBezier[4 * std::min(segment, segmentCount() - 1)];
    // C'(u) = 3 Σ B²_k(u) (b_{k+1} - b_k): the quadratic Bernstein form of the differences.
    const double v = 1.0 - u;
    return 3.0 * (v * v * (b[1] - b[0]) + 2.0 * u * v * (b[2] - b[1]) + u * u * (b[3] - b[2]));
}

glm::dvec3 Curve::secondDerivative(size_t segment, double u) const {
    assert(segment < segmentCount());
    const dvec3* b = &mBezier[4 * std::min(segment, segmentCount() - 1)];
    // C''(u) = 6 ((1 - u)(b_2 - 2 b_1 + b_0) + u (b_3 - 2 b_2 + b_1)).
    return 6.0 * ((1.0 - u) * (b[2] - 2.0 * b[1] + b[0]) + u * (b[3] - 2.0 * b[2] + b[1]));
}

// ---------------------------------------------------------------------------------------------

namespace {

// The 4 control points of a segment, recovered through the public interface (ArcLength holds no
// reference to the curve and may not reach into it): a cubic is fixed by its values and
// derivatives at both ends.
std::array<dvec3, 4> bezierOf(const Curve& curve, size_t segment) {
    const dvec3 p0 = curve.evaluate(segment, 0.0);
    const dvec3 p3 = curve.evaluate(segment, 1.0);
    return {p0, p0 + curve.derivative(segment, 0.0) / 3.0,
            p3 - curve.derivative(segment, 1.0) / 3.0, p3};
}

}  // namespace

ArcLength::ArcLength(const Curve& curve) {
    const size_t segments = curve.segmentCount();
    mSegmentStarts.assign(segments + 1, 0.0);
    mTables.resize(segments);
    for (size_t i = 0; i < segments; ++i) {
        const std::array<dvec3, 4> b = bezierOf(curve, i);
        std::vector<double>& table = mTables[i];
        table.assign(kTableIntervals + 1, 0.0);
        for (size_t k = 0; k < kTableIntervals; ++k) {
            const double u0 = static_cast<double>(k) / kTableIntervals;
            const double u1 = static_cast<double>(k + 1) / kTableIntervals;
            table[k + 1] = table[k] + segmentLength(b.data(), u0, u1);
        }
        mSegmentStarts[i + 1] = mSegmentStarts[i] + table.back();
    }
}

double ArcLength::lengthAt(const Curve& curve, size_t segment, double u) const {
    assert(segment < mTables.size());
    segment = std::min(segment, mTables.size() - 1);
    u = std::clamp(u, 0.0, 1.0);
    const std::vector<double>& table = mTables[segment];
    const size_t k = std::min(static_cast<size_t>(u * kTableIntervals), kTableIntervals - 1);
    const double u0 = static_cast<double>(k) / kTableIntervals;
    const std::array<dvec3, 4> b = bezierOf(curve, segment);
    return mSegmentStarts[segment] + table[k] + segmentLength(b.data(), u0, u);
}

ArcLength::Location ArcLength::locate(const Curve& curve, double s) const {
    const double total = totalLength();
    if (!(total > 0.0)) {
        return {0, 0.0};
    }
    s = std::clamp(s, 0.0, total);
    // The last segment that starts at or before s; zero-length segments are skipped because the
    // next start equals theirs.
    const auto after = std::upper_bound(mSegmentStarts.begin(), mSegmentStarts.end(), s);
    size_t segment = static_cast<size_t>(after - mSegmentStarts.begin());
    segment = std::clamp<size_t>(segment, 1, mTables.size()) - 1;
    const std::vector<double>& table = mTables[segment];
    const double local = s - mSegmentStarts[segment];
    if (local >= table.back()) {
        return {segment, 1.0};
    }
    const auto above = std::upper_bound(table.begin(), table.end(), local);
    size_t k = static_cast<size_t>(above - table.begin());
    k = std::clamp<size_t>(k, 1, kTableIntervals) - 1;

    // Solve L(u) = local on [u_k, u_{k+1}], L(u) = table[k] + ∫_{u_k}^{u} |C'|: Newton (L' = |C'|)
    // kept inside a bracket, falling back to bisection where Newton would leave it (|C'| ≈ 0).
    const std::array<dvec3, 4> b = bezierOf(curve, segment);
    const double uBase = static_cast<double>(k) / kTableIntervals;
    double lo = uBase;
    double hi = static_cast<double>(k + 1) / kTableIntervals;
    const double target = local - table[k];
    const double width = table[k + 1] - table[k];
    double u = width > 0.0 ? lo + (hi - lo) * (target / width) : 0.5 * (lo + hi);
    // Far tighter than the contract's 1e-9 · total, so finite differences of located positions
    // (velocity, acceleration) see no solver noise; Newton gets there in two or three steps.
    const double tolerance = 1e-14 * total;
    for (int iteration = 0; iteration < 60; ++iteration) {
        const double residual = segmentLength(b.data(), uBase, u) - target;
        if (std::abs(residual) <= tolerance) {
            break;
        }
        if (residual < 0.0) {
            lo = u;
        } else {
            hi = u;
        }
        if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon()) {
            break;
        }
        const double speed = bezierSpeed(b.data(), u);
        const double newton = speed > 0.0 ? u - residual / speed : lo - 1.0;
        u = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
    }
    return {segment, u};
}

std::vector<glm::dvec3> supportingPointsOnLine(double a, double b, double x0, double velocity,
                                               double dt, size_t count) {
    // The derivation for a line y = a·x + b: (x2 - x1)² + (y2 - y1)² = v²Δt² with y2 - y1 = a (x2 -
    // x1) gives (1 + a²) Δx² = v²Δt², so Δx = v·Δt / sqrt(1 + a²) (the root towards +x for v·Δt >
    // 0).
    const double dx = velocity * dt / std::sqrt(1.0 + a * a);
    std::vector<glm::dvec3> points;
    points.reserve(count);
    for (size_t k = 0; k < count; ++k) {
        // x0 + k·Δx rather than a running sum, so rounding does not accumulate.
        const double x = x0 + static_cast<double>(k) * dx;
        points.emplace_back(x, a * x + b, 0.0);
    }
    return points;
}

}  // namespace morph
