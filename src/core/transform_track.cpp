// TransformTrack: keyframe animation k_i = {t_i, p_i, q_i} (docs/FORMULAS.md, "Keyframes") of a
// body's position and orientation.
//
// Validation (create): at least 2 keyframes; finite times that strictly increase; finite
// positions; quaternions of nonzero finite length, normalized here; settings.ease holds one entry
// (for every segment) or one per segment; frameRate > 0; with loop the last keyframe repeats the
// first (position within 1e-9 of the path's bounding-box diagonal, orientation equal up to sign,
// since q and -q are the same rotation) and the path is built closed, so the seam is smooth (a
// smooth loop: the first supporting point is also the last, and the direction does not jump).
// Errors are one line naming the field ("keyframes[3].t: times must increase"); the scene loader
// prefixes the file.
//
// Timing (evaluate): findInterval over the segment times gives the interval i = the key before t
// and the fraction f; the segment's ease gives u = E_i(f). Without constantSpeed the segment times
// are the key times and the position is the curve at (i, u). With constantSpeed the key times are
// first retimed so each segment lasts in proportion to its arc length (equidistant supporting
// points: |p1 - p0|/(t1 - t0) = |p2 - p1|/(t2 - t1) = ...; start, end and duration unchanged), and
// u maps to arc length s = s_i + u·(s_{i+1} - s_i): with linear ease the speed is then constant
// along the whole path, and easing shapes the speed along the arc rather than the curve parameter.
// A zero-length segment takes no time then. The orientation is slerpShortest(q_i, q_{i+1}, u) with
// the same i and u.
//
// Sampling (sample): a looping track wraps t into [start, end); an open one clamps t to
// [start, end] and reports the state at the clamped time (so past the end, the arrival velocity).
// Velocity and acceleration are the analytic derivatives of the eased path (pathDerivatives,
// docs/FORMULAS.md): at a key, one-sided, from the interval the key starts (at an open track's
// end, the interval it ends), so a reversal keeps its full speed instead of a difference across
// it cancelling. Where the velocity jumps at a key (an impact, a corner), the acceleration adds
// the jump spread over one frame (h = 1/frameRate): the impulse a frame-rate camera sees, which
// squash and stretch squashes along.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/animation.h"
#include "core/messages.h"
#include "core/timing.h"

namespace morph {

namespace {

// Loop closure tolerance, relative to the path's size (as Curve::create checks it).
constexpr double kLoopTolerance = 1e-9;

// Samples for the mean |acceleration| that makes squash and stretch's impact test dimensionless.
constexpr size_t kReferenceSamples = 256;

bool isFinite(const glm::dvec3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

bool isFinite(const glm::dquat& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

std::string keyField(size_t index, const char* field) {
    return "keyframes[" + std::to_string(index) + "]." + field;
}

bool validate(std::vector<Keyframe>& keyframes, const TrackSettings& settings, std::string* error) {
    if (keyframes.size() < 2) {
        return fail(error, "keyframes: need at least 2, got " + std::to_string(keyframes.size()));
    }
    for (size_t i = 0; i < keyframes.size(); ++i) {
        Keyframe& key = keyframes[i];
        if (!std::isfinite(key.time)) {
            return fail(error, keyField(i, "t") + ": expected a finite number");
        }
        if (i > 0 && !(key.time > keyframes[i - 1].time)) {
            return fail(error, keyField(i, "t") + ": times must increase");
        }
        if (!isFinite(key.position)) {
            return fail(error, keyField(i, "position") + ": expected finite numbers");
        }
        const double length = isFinite(key.orientation) ? glm::length(key.orientation) : 0.0;
        if (!(length > std::numeric_limits<double>::min() && std::isfinite(length))) {
            return fail(error, keyField(i, "orientation") + ": expected a nonzero finite length");
        }
        key.orientation = key.orientation / length;
    }
    const size_t segments = keyframes.size() - 1;
    if (settings.ease.size() != 1 && settings.ease.size() != segments) {
        // Worded as WeightTrack words it, so a scene's tracks read alike.
        std::string expected = "1 entry";
        if (segments != 1) {
            expected += " or " + std::to_string(segments) + " (one per segment)";
        }
        return fail(error,
                    "ease: expected " + expected + ", got " + std::to_string(settings.ease.size()));
    }
    if (!(settings.frameRate > 0.0) || !std::isfinite(settings.frameRate)) {
        return fail(error, "frameRate: must be a positive number");
    }
    if (settings.loop) {
        glm::dvec3 lo = keyframes.front().position;
        glm::dvec3 hi = lo;
        for (const Keyframe& key : keyframes) {
            lo = glm::min(lo, key.position);
            hi = glm::max(hi, key.position);
        }
        const Keyframe& first = keyframes.front();
        Keyframe& last = keyframes.back();
        const size_t lastIndex = keyframes.size() - 1;
        if (glm::length(last.position - first.position) > kLoopTolerance * glm::length(hi - lo)) {
            return fail(error, keyField(lastIndex, "position") +
                                   ": a loop must end where it starts (keyframes[0].position)");
        }
        const double sameSign = glm::length(last.orientation - first.orientation);
        const double flipped = glm::length(last.orientation + first.orientation);
        if (std::min(sameSign, flipped) > kLoopTolerance) {
            return fail(error, keyField(lastIndex, "orientation") +
                                   ": a loop must end as it starts (keyframes[0].orientation)");
        }
        // Exactly equal, so sampling at the end and at the start agree bit for bit.
        last.position = first.position;
    }
    return true;
}

}  // namespace

std::optional<TransformTrack> TransformTrack::create(std::vector<Keyframe> keyframes,
                                                     TrackSettings settings, std::string* error) {
    if (!validate(keyframes, settings, error)) {
        return std::nullopt;
    }
    std::vector<glm::dvec3> positions;
    positions.reserve(keyframes.size());
    for (const Keyframe& key : keyframes) {
        positions.push_back(key.position);
    }
    std::string curveError;
    std::optional<Curve> curve = Curve::create(settings.path, positions, settings.loop,
                                               settings.bezierControls, &curveError);
    if (!curve) {
        fail(error, "path: " + curveError);
        return std::nullopt;
    }

    TransformTrack track;
    track.mKeyframes = std::move(keyframes);
    track.mSettings = std::move(settings);
    track.mArcLength.emplace(*curve);
    track.mCurve = std::move(curve);

    const double start = track.startTime();
    const double duration = track.duration();
    const double length = track.mArcLength->totalLength();
    track.mSegmentTimes.reserve(track.mKeyframes.size());
    for (size_t i = 0; i < track.mKeyframes.size(); ++i) {
        double t = track.mKeyframes[i].time;
        if (track.mSettings.constantSpeed && length > 0.0) {
            // Durations proportional to arc length: the same speed in every segment.
            t = start + duration * (track.mArcLength->lengthAtSegmentStart(i) / length);
        }
        track.mSegmentTimes.push_back(t);
    }
    // Exact ends, whatever the rounding above did.
    track.mSegmentTimes.front() = start;
    track.mSegmentTimes.back() = track.endTime();

    // The velocity jump at every key: out of the interval it starts minus into the interval it
    // ends (for a loop, key 0 is entered from the last interval across the seam).
    const size_t keyCount = track.mKeyframes.size();
    track.mKeyJumps.assign(keyCount, glm::dvec3(0.0));
    for (size_t k = 0; k + 1 < keyCount; ++k) {
        if (k == 0 && !track.mSettings.loop) {
            continue;
        }
        glm::dvec3 outgoing{0.0};
        glm::dvec3 incoming{0.0};
        glm::dvec3 unused{0.0};
        track.pathDerivatives(k, 0.0, &outgoing, &unused);
        track.pathDerivatives(k == 0 ? keyCount - 2 : k - 1, 1.0, &incoming, &unused);
        track.mKeyJumps[k] = outgoing - incoming;
    }

    track.mReferenceSpeed = length > 0.0 ? length / duration : 1.0;
    // The mean |a| over the track, sampled at interval midpoints. sample() uses the reference
    // only for squash and stretch, which is not read here.
    double sum = 0.0;
    for (size_t k = 0; k < kReferenceSamples; ++k) {
        const double t = start + duration * ((static_cast<double>(k) + 0.5) / kReferenceSamples);
        sum += glm::length(track.sample(t).acceleration);
    }
    const double meanAcceleration = sum / kReferenceSamples;
    // "~0": a straight path at constant speed leaves only rounding noise in the second
    // difference; against the track's own scale (speed / duration) that is far below 1e-6.
    const double scale = track.mReferenceSpeed / duration;
    track.mReferenceAcceleration =
        (std::isfinite(meanAcceleration) && meanAcceleration > 1e-6 * scale) ? meanAcceleration
                                                                             : 1.0;
    return track;
}

double TransformTrack::startTime() const {
    return mKeyframes.front().time;
}

double TransformTrack::endTime() const {
    return mKeyframes.back().time;
}

void TransformTrack::evaluate(double t, TransformSample& out) const {
    const IntervalLookup lookup = findInterval(mSegmentTimes, t);
    const size_t i = std::min(lookup.interval, mKeyframes.size() - 2);
    double f = lookup.fraction;
    if (!(mSegmentTimes[i + 1] > mSegmentTimes[i]) || !std::isfinite(f)) {
        // A zero-length segment under constantSpeed has no time of its own: it is already done.
        f = 1.0;
    }
    const Ease ease = mSettings.ease.size() == 1 ? mSettings.ease.front() : mSettings.ease[i];
    const double u = applyEase(ease, f);

    const double length = mArcLength->totalLength();
    if (mSettings.constantSpeed && length > 0.0) {
        const double s0 = mArcLength->lengthAtSegmentStart(i);
        const double s1 = mArcLength->lengthAtSegmentStart(i + 1);
        const ArcLength::Location at = mArcLength->locate(*mCurve, s0 + u * (s1 - s0));
        out.position = mCurve->evaluate(at.segment, at.u);
    } else {
        out.position = mCurve->evaluate(i, u);
    }
    out.orientation = slerpShortest(mKeyframes[i].orientation, mKeyframes[i + 1].orientation, u);
    out.segment = i;
    out.fraction = u;
    pathDerivatives(i, f, &out.velocity, &out.acceleration);
}

// With u = E(f), f = (t - t_i) / T_i and T_i = t_{i+1} - t_i:
//   du/dt = E'(f) / T_i,  d²u/dt² = E''(f) / T_i²
// Along the curve parameter: p = C_i(u), so
//   v = C'(u) du/dt,  a = C''(u) (du/dt)² + C'(u) d²u/dt²
// With constantSpeed the eased u runs along arc length, s = s_i + u L_i, p = C(σ(s)); with the
// unit tangent τ = C'/|C'| and the curvature vector κ = (C'' - (C''·τ) τ) / |C'|²:
//   v = τ ds/dt,  a = κ (ds/dt)² + τ d²s/dt²,  ds/dt = L_i du/dt,  d²s/dt² = L_i d²u/dt²
void TransformTrack::pathDerivatives(size_t i, double f, glm::dvec3* velocity,
                                     glm::dvec3* acceleration) const {
    *velocity = glm::dvec3(0.0);
    *acceleration = glm::dvec3(0.0);
    const double span = mSegmentTimes[i + 1] - mSegmentTimes[i];
    if (!(span > 0.0)) {
        return;  // a zero-length segment under constantSpeed takes no time
    }
    const Ease ease = mSettings.ease.size() == 1 ? mSettings.ease.front() : mSettings.ease[i];
    const double u = applyEase(ease, f);
    const double du = easeDerivative(ease, f) / span;
    const double d2u = easeSecondDerivative(ease, f) / (span * span);
    const double length = mArcLength->totalLength();
    if (mSettings.constantSpeed && length > 0.0) {
        const double s0 = mArcLength->lengthAtSegmentStart(i);
        const double segmentLength = mArcLength->lengthAtSegmentStart(i + 1) - s0;
        const ArcLength::Location at = mArcLength->locate(*mCurve, s0 + u * segmentLength);
        const glm::dvec3 c1 = mCurve->derivative(at.segment, at.u);
        const glm::dvec3 c2 = mCurve->secondDerivative(at.segment, at.u);
        const double rate = glm::length(c1);
        if (!(rate > 0.0)) {
            return;
        }
        const glm::dvec3 tangent = c1 / rate;
        const glm::dvec3 curvature = (c2 - glm::dot(c2, tangent) * tangent) / (rate * rate);
        const double ds = segmentLength * du;
        const double d2s = segmentLength * d2u;
        *velocity = tangent * ds;
        *acceleration = curvature * (ds * ds) + tangent * d2s;
        return;
    }
    const glm::dvec3 c1 = mCurve->derivative(i, u);
    const glm::dvec3 c2 = mCurve->secondDerivative(i, u);
    *velocity = c1 * du;
    *acceleration = c2 * (du * du) + c1 * d2u;
}

glm::dvec3 TransformTrack::keyImpulses(double t, double h) const {
    const double duration = this->duration();
    glm::dvec3 sum{0.0};
    for (size_t k = 0; k < mKeyJumps.size(); ++k) {
        double distance = t - mSegmentTimes[k];
        if (mSettings.loop) {
            // The nearest copy of the key in a looping track, across the seam.
            distance -= duration * std::round(distance / duration);
        }
        const double weight = 1.0 - std::abs(distance) / h;
        if (weight > 0.0) {
            sum += mKeyJumps[k] * (weight / h);
        }
    }
    return sum;
}

TransformSample TransformTrack::sample(double t) const {
    const double start = startTime();
    const double end = endTime();
    const double duration = end - start;
    const auto wrap = [&](double time) {
        if (!std::isfinite(time)) {
            return start;
        }
        if (!mSettings.loop) {
            return std::clamp(time, start, end);
        }
        return wrapLoopTime(time, start, duration);
    };

    TransformSample out;
    out.time = wrap(t);
    evaluate(out.time, out);
    // One frame, but at most half the track.
    const double h = std::min(1.0 / mSettings.frameRate, 0.5 * duration);
    out.acceleration += keyImpulses(out.time, h);
    out.squashStretch = computeSquashStretch(out.velocity, out.acceleration, mReferenceSpeed,
                                             mReferenceAcceleration, mSettings.squashStretch);
    return out;
}

glm::dmat4 TransformSample::model() const {
    // Squash and stretch acts in world axes (along the velocity), so it sits between the
    // translation and the body's own rotation.
    return glm::translate(glm::dmat4(1.0), position) * glm::dmat4(squashStretch.matrix()) *
           glm::mat4_cast(orientation);
}

}  // namespace morph
