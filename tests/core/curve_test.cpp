#include "core/curve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

namespace morph {
namespace {

using glm::dvec3;

Curve makeCurve(PathKind kind, const std::vector<dvec3>& points, bool closed = false,
                const std::vector<BezierControls>& controls = {}) {
    std::string error;
    std::optional<Curve> curve = Curve::create(kind, points, closed, controls, &error);
    EXPECT_TRUE(curve.has_value()) << error;
    return curve ? *curve : Curve{};
}

std::string createError(PathKind kind, const std::vector<dvec3>& points, bool closed = false,
                        const std::vector<BezierControls>& controls = {}) {
    std::string error;
    EXPECT_FALSE(Curve::create(kind, points, closed, controls, &error).has_value());
    EXPECT_FALSE(error.empty());
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    return error;
}

double angleDegrees(const dvec3& a, const dvec3& b) {
    const double c = glm::dot(a, b) / (glm::length(a) * glm::length(b));
    return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// A zig-zag with sharp turns and uneven legs: the hard case for tangents and arc length.
const std::vector<dvec3> kZigZag = {{0, 0, 0},   {1, 2, 0}, {2, 0, 0.5},  {5, 1, 0},
                                    {5.5, 3, 0}, {8, 0, 0}, {8.2, 0.2, 0}};

// A closed loop (the last point repeats the first), not symmetric, in 3D.
const std::vector<dvec3> kLoop = {{0, 0, 0},  {2, 0, 1},  {3, 2, 0},
                                  {1, 3, -1}, {-1, 1, 0}, {0, 0, 0}};

const PathKind kAllKinds[] = {PathKind::Linear, PathKind::CatmullRom, PathKind::Bezier};

// ---------------------------------------------------------------------------------------------
// Names

TEST(CurvePathKind, namesRoundTrip) {
    for (PathKind kind : kAllKinds) {
        EXPECT_EQ(parsePathKind(toString(kind)), kind);
    }
    EXPECT_STREQ(toString(PathKind::CatmullRom), "catmull-rom");
    EXPECT_FALSE(parsePathKind("catmullrom").has_value());
    EXPECT_FALSE(parsePathKind("").has_value());
}

// ---------------------------------------------------------------------------------------------
// Validation: one clear line each

TEST(CurveCreate, rejectsBadInput) {
    EXPECT_NE(createError(PathKind::Linear, {{0, 0, 0}}).find("at least 2"), std::string::npos);
    EXPECT_NE(createError(PathKind::Linear, {{0, 0, 0}, {NAN, 0, 0}}).find("point 1"),
              std::string::npos);
    EXPECT_NE(createError(PathKind::Linear, {{0, 0, 0}, {INFINITY, 0, 0}}).find("finite"),
              std::string::npos);
    // Closed but the ends differ by 1e-6 of the size (the tolerance is 1e-9).
    EXPECT_NE(
        createError(PathKind::CatmullRom, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-6, 0, 0}}, true)
            .find("closed"),
        std::string::npos);
    // Controls: one per segment, Bezier only.
    const BezierControls c{{0, 1, 0}, {1, 1, 0}};
    EXPECT_NE(createError(PathKind::Bezier, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, false, {c})
                  .find("1 given for 2 segments"),
              std::string::npos);
    EXPECT_NE(createError(PathKind::Linear, {{0, 0, 0}, {1, 0, 0}}, false, {c}).find("linear"),
              std::string::npos);
    // A repeated point makes the centripetal knot interval zero.
    const std::string repeated =
        createError(PathKind::CatmullRom, {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}});
    EXPECT_NE(repeated.find("point 2 repeats point 1"), std::string::npos) << repeated;
    // ... which linear and Bézier paths allow (a pause in space).
    EXPECT_TRUE(Curve::create(PathKind::Linear, std::vector<dvec3>{{0, 0, 0}, {0, 0, 0}}, false, {},
                              nullptr)
                    .has_value());
}

TEST(CurveCreate, closedWithinToleranceIsSnappedShut) {
    std::vector<dvec3> points = kLoop;
    points.back() = dvec3(1e-12, 0, 0);  // 1e-12 of a size ~5: inside 1e-9 relative
    const Curve curve = makeCurve(PathKind::CatmullRom, points, true);
    EXPECT_EQ(curve.evaluate(curve.segmentCount() - 1, 1.0), curve.evaluate(0, 0.0));
}

// ---------------------------------------------------------------------------------------------
// Geometry

TEST(CurveEvaluate, passesThroughEveryPoint) {
    for (PathKind kind : kAllKinds) {
        for (bool closed : {false, true}) {
            const std::vector<dvec3>& points = closed ? kLoop : kZigZag;
            const Curve curve = makeCurve(kind, points, closed);
            ASSERT_EQ(curve.segmentCount(), points.size() - 1);
            for (size_t i = 0; i < curve.segmentCount(); ++i) {
                // de Casteljau returns the end control points exactly; 1e-12 leaves room.
                EXPECT_LT(glm::length(curve.evaluate(i, 0.0) - points[i]), 1e-12)
                    << toString(kind) << " segment " << i;
                EXPECT_LT(glm::length(curve.evaluate(i, 1.0) - points[i + 1]), 1e-12)
                    << toString(kind) << " segment " << i;
            }
        }
    }
}

TEST(CurveEvaluate, linearSegmentsAreStraightAndUniform) {
    const Curve curve = makeCurve(PathKind::Linear, kZigZag);
    for (size_t i = 0; i < curve.segmentCount(); ++i) {
        for (int j = 0; j <= 20; ++j) {
            const double u = j / 20.0;
            const dvec3 expected = kZigZag[i] + u * (kZigZag[i + 1] - kZigZag[i]);
            EXPECT_LT(glm::length(curve.evaluate(i, u) - expected), 1e-12);
            // Constant derivative: the chord itself.
            EXPECT_LT(glm::length(curve.derivative(i, u) - (kZigZag[i + 1] - kZigZag[i])), 1e-12);
        }
    }
}

TEST(CurveDerivative, matchesCentralDifferences) {
    for (PathKind kind : kAllKinds) {
        for (bool closed : {false, true}) {
            const Curve curve = makeCurve(kind, closed ? kLoop : kZigZag, closed);
            for (size_t i = 0; i < curve.segmentCount(); ++i) {
                for (double u : {0.05, 0.3, 0.5, 0.77, 0.95}) {
                    const double h = 1e-5;
                    const dvec3 numeric =
                        (curve.evaluate(i, u + h) - curve.evaluate(i, u - h)) / (2.0 * h);
                    const dvec3 analytic = curve.derivative(i, u);
                    // Truncation O(h² |C'''|) ~ 1e-9 here, rounding ~1e-16/h ~ 1e-11.
                    EXPECT_LT(glm::length(numeric - analytic), 1e-7 * (1.0 + glm::length(analytic)))
                        << toString(kind) << " segment " << i << " u " << u;
                }
            }
        }
    }
}

TEST(CurveCatmullRom, centripetalHasNoCuspWhereUniformLoops) {
    // A short segment between two far neighbours that double back: uniform Catmull-Rom (here
    // the Bézier path's derived tangents) overshoots and runs backwards, a loop; the centripetal
    // parameterization does not (Yuksel et al. 2011). "Backwards" = the derivative's component
    // along the segment's chord turns negative.
    const std::vector<dvec3> points = {{0, 0, 0}, {10, 1, 0}, {10.5, 1, 0}, {0.5, 0, 0}};
    const dvec3 chord = glm::normalize(points[2] - points[1]);
    const auto minimumAlongChord = [&](const Curve& curve) {
        double minimum = INFINITY;
        for (int j = 0; j <= 2000; ++j) {
            minimum = std::min(minimum, glm::dot(curve.derivative(1, j / 2000.0), chord));
        }
        return minimum;
    };
    EXPECT_GT(minimumAlongChord(makeCurve(PathKind::CatmullRom, points)), 0.0);
    EXPECT_LT(minimumAlongChord(makeCurve(PathKind::Bezier, points)), -1.0);  // the test can fail
}

TEST(CurveCatmullRom, openEndTangentsFollowTheEndChords) {
    // The reflected phantom point p_{-1} = 2 p0 - p1 makes the end tangent the chord itself.
    const Curve curve = makeCurve(PathKind::CatmullRom, kZigZag);
    const size_t last = curve.segmentCount() - 1;
    const dvec3 startChord = kZigZag[1] - kZigZag[0];
    const dvec3 endChord = kZigZag[last + 1] - kZigZag[last];
    EXPECT_LT(glm::length(curve.derivative(0, 0.0) - startChord), 1e-12);
    EXPECT_LT(glm::length(curve.derivative(last, 1.0) - endChord), 1e-12);
}

TEST(CurveClosed, seamHasNoJumpAndNoKinkForCatmullRomAndBezier) {
    for (PathKind kind : {PathKind::CatmullRom, PathKind::Bezier}) {
        const Curve curve = makeCurve(kind, kLoop, true);
        const size_t last = curve.segmentCount() - 1;
        EXPECT_LT(glm::length(curve.evaluate(last, 1.0) - curve.evaluate(0, 0.0)), 1e-12);
        // The lecture's smooth loop: the direction must not change suddenly. Limit 1°; it is 0
        // up to rounding.
        const double angle = angleDegrees(curve.derivative(last, 1.0), curve.derivative(0, 0.0));
        EXPECT_LT(angle, 1.0) << toString(kind);

        // The same points as an open curve kink at the seam: the test can fail.
        const Curve open = makeCurve(kind, kLoop, false);
        EXPECT_GT(angleDegrees(open.derivative(last, 1.0), open.derivative(0, 0.0)), 30.0);
    }
}

TEST(CurveBezier, explicitControlsAreUsed) {
    const std::vector<dvec3> points = {{0, 0, 0}, {3, 0, 0}};
    const Curve curve = makeCurve(PathKind::Bezier, points, false, {{{1, 2, 0}, {2, 2, 0}}});
    // B(1/2) = (b0 + 3 b1 + 3 b2 + b3) / 8
    EXPECT_LT(glm::length(curve.evaluate(0, 0.5) - dvec3(1.5, 1.5, 0)), 1e-12);
    EXPECT_LT(glm::length(curve.derivative(0, 0.0) - dvec3(3, 6, 0)), 1e-12);
}

TEST(CurveBezier, derivedControlsAreC1ThroughInteriorPoints) {
    const Curve curve = makeCurve(PathKind::Bezier, kZigZag);
    for (size_t i = 1; i < curve.segmentCount(); ++i) {
        EXPECT_LT(glm::length(curve.derivative(i - 1, 1.0) - curve.derivative(i, 0.0)), 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Arc length

TEST(ArcLength, straightLine) {
    const Curve line = makeCurve(PathKind::Linear, {{0, 0, 0}, {3, 4, 0}});
    EXPECT_NEAR(ArcLength(line).totalLength(), 5.0, 1e-12);
    // The same line with bunched handles: the speed varies along it, the length does not.
    const Curve bunched = makeCurve(PathKind::Bezier, {{0, 0, 0}, {3, 4, 0}}, false,
                                    {{{0.3, 0.4, 0}, {0.6, 0.8, 0}}});
    EXPECT_NEAR(ArcLength(bunched).totalLength(), 5.0, 1e-9);
}

TEST(ArcLength, quarterCircleBezier) {
    // The standard cubic quarter circle, handles at k = 4/3 (√2 - 1). Its length is not π/2 but
    // 1.57101669807386 (a dense polyline, 10⁶ chords, agrees to 1e-13): within 2e-4 of π/2 as the
    // approximation's radius error (2.7e-4) allows.
    const double k = 4.0 / 3.0 * (std::sqrt(2.0) - 1.0);
    const Curve arc =
        makeCurve(PathKind::Bezier, {{1, 0, 0}, {0, 1, 0}}, false, {{{1, k, 0}, {k, 1, 0}}});
    const double length = ArcLength(arc).totalLength();
    EXPECT_NEAR(length, 1.57101669807386, 1e-12);
    EXPECT_NEAR(length, std::numbers::pi / 2.0, 2e-4 * std::numbers::pi / 2.0);

    double polyline = 0.0;
    dvec3 previous = arc.evaluate(0, 0.0);
    for (int j = 1; j <= 20000; ++j) {
        const dvec3 p = arc.evaluate(0, j / 20000.0);
        polyline += glm::length(p - previous);
        previous = p;
    }
    // Chords undershoot by ~L κ² Δs² / 24 ≈ 4e-10 at 20000 chords.
    EXPECT_NEAR(length, polyline, 1e-9);
    EXPECT_GT(length, polyline);
}

TEST(ArcLength, polylineIsTheSumOfItsChords) {
    const Curve curve = makeCurve(PathKind::Linear, kZigZag);
    const ArcLength arc(curve);
    double sum = 0.0;
    for (size_t i = 0; i < curve.segmentCount(); ++i) {
        EXPECT_NEAR(arc.lengthAtSegmentStart(i), sum, 1e-12);
        sum += glm::length(kZigZag[i + 1] - kZigZag[i]);
    }
    EXPECT_NEAR(arc.totalLength(), sum, 1e-12);
    EXPECT_EQ(arc.lengthAtSegmentStart(curve.segmentCount()), arc.totalLength());
}

TEST(ArcLength, locateInvertsLengthAt) {
    for (PathKind kind : kAllKinds) {
        const Curve curve = makeCurve(kind, kZigZag);
        const ArcLength arc(curve);
        const double total = arc.totalLength();
        for (int j = 0; j <= 500; ++j) {
            const double s = total * j / 500.0;
            const ArcLength::Location at = arc.locate(curve, s);
            ASSERT_LT(at.segment, curve.segmentCount());
            ASSERT_GE(at.u, 0.0);
            ASSERT_LE(at.u, 1.0);
            // The header's contract: within 1e-9 · total.
            EXPECT_NEAR(arc.lengthAt(curve, at.segment, at.u), s, 1e-9 * total)
                << toString(kind) << " s " << s;
        }
        // And the other way round: a point's arc length locates back onto the point.
        for (size_t i = 0; i < curve.segmentCount(); ++i) {
            EXPECT_NEAR(arc.lengthAt(curve, i, 1.0), arc.lengthAtSegmentStart(i + 1), 1e-9 * total);
            for (double u : {0.1, 0.5, 0.9}) {
                const ArcLength::Location at = arc.locate(curve, arc.lengthAt(curve, i, u));
                EXPECT_LT(glm::length(curve.evaluate(at.segment, at.u) - curve.evaluate(i, u)),
                          1e-9 * total);
            }
        }
        // Out of range clamps onto the ends.
        const ArcLength::Location before = arc.locate(curve, -1.0);
        const ArcLength::Location after = arc.locate(curve, total + 1.0);
        EXPECT_EQ(curve.evaluate(before.segment, before.u), kZigZag.front());
        EXPECT_LT(glm::length(curve.evaluate(after.segment, after.u) - kZigZag.back()), 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// The lecture's supporting points: |p_{k+1} - p_k| = v·Δt for every step

// (max - min) / mean of the step lengths.
double spread(const std::vector<dvec3>& points) {
    double lo = INFINITY;
    double hi = 0.0;
    double sum = 0.0;
    for (size_t k = 1; k < points.size(); ++k) {
        const double d = glm::length(points[k] - points[k - 1]);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
        sum += d;
    }
    return (hi - lo) / (sum / static_cast<double>(points.size() - 1));
}

TEST(SupportingPoints, onALineTheStepIsClosedForm) {
    const double a = 2.0;
    const double b = -1.0;
    const double v = 3.0;
    const double dt = 0.04;
    const std::vector<dvec3> points = supportingPointsOnLine(a, b, 0.5, v, dt, 200);
    ASSERT_EQ(points.size(), 200u);
    EXPECT_EQ(points[0], dvec3(0.5, 0.0, 0.0));
    for (size_t k = 1; k < points.size(); ++k) {
        EXPECT_NEAR(points[k].y, a * points[k].x + b, 1e-12);
        EXPECT_NEAR(points[k].x - points[k - 1].x, v * dt / std::sqrt(1.0 + a * a), 1e-12);
        EXPECT_NEAR(glm::length(points[k] - points[k - 1]), v * dt, 1e-12 * v * dt * 100);
    }
    // Constant speed: the lecture's criterion, far inside the 0.5 % bound.
    EXPECT_LT(spread(points), 1e-9);
    EXPECT_TRUE(supportingPointsOnLine(a, b, 0.0, v, dt, 0).empty());
}

TEST(SupportingPoints, onCurvedFunctionsTheStepIsSolved) {
    const double v = 2.0;
    const double dt = 0.01;
    const auto parabola = [](double x) { return x * x; };
    const auto sine = [](double x) { return std::sin(x); };
    const std::vector<dvec3> onParabola = supportingPointsOnFunction(parabola, -2.0, v, dt, 400);
    const std::vector<dvec3> onSine = supportingPointsOnFunction(sine, 0.0, v, dt, 400);
    for (const std::vector<dvec3>* points : {&onParabola, &onSine}) {
        ASSERT_EQ(points->size(), 400u);
        for (size_t k = 1; k < points->size(); ++k) {
            // Solved to 1e-12 relative; 1e-11 allows for the distance's own rounding.
            EXPECT_NEAR(glm::length((*points)[k] - (*points)[k - 1]), v * dt, 1e-11 * v * dt);
            EXPECT_GT((*points)[k].x, (*points)[k - 1].x);
        }
        EXPECT_LT(spread(*points), 1e-9);
    }
    for (const dvec3& p : onParabola) {
        EXPECT_DOUBLE_EQ(p.y, p.x * p.x);
    }
    // Equal steps along the path are unequal steps in x: short where the parabola is steep
    // (slope -4 at the start), up to v·Δt near its vertex.
    double widest = 0.0;
    for (size_t k = 1; k < onParabola.size(); ++k) {
        widest = std::max(widest, onParabola[k].x - onParabola[k - 1].x);
    }
    EXPECT_NEAR(widest, v * dt, 1e-4 * v * dt);
    EXPECT_NEAR(onParabola[1].x - onParabola[0].x, v * dt / std::sqrt(17.0), 1e-3 * v * dt);
    // The line through the numerical solver agrees with the closed form.
    const std::vector<dvec3> numeric =
        supportingPointsOnFunction([](double x) { return 2.0 * x - 1.0; }, 0.5, 3.0, 0.04, 50);
    const std::vector<dvec3> closed = supportingPointsOnLine(2.0, -1.0, 0.5, 3.0, 0.04, 50);
    for (size_t k = 0; k < closed.size(); ++k) {
        EXPECT_LT(glm::length(numeric[k] - closed[k]), 1e-11);
    }
}

}  // namespace
}  // namespace morph
