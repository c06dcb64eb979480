// The keyframes, the Bezier controls, the duration and the loop rules of a scene file
// (docs/SCENES.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "io/scene_parser.h"

namespace morph::io::scene {

using namespace json;  // the location and message helpers

bool SceneParser::parseKeyframes(const Json& root) {
    const Json* keyframes = find(root, "keyframes");
    if (keyframes == nullptr) {
        return true;
    }
    if (!keyframes->is_array()) {
        return fail("keyframes",
                    "expected a list of keyframes {\"t\": ..., \"position\": "
                    "[x, y, z]}, got " +
                        describe(*keyframes));
    }
    if (keyframes->size() < 2) {
        return fail("keyframes",
                    "expected at least 2 keyframes, got " + std::to_string(keyframes->size()));
    }
    if (keyframes->size() > kMaxKeyframes) {
        return fail("keyframes", std::to_string(keyframes->size()) +
                                     " keyframes, over the limit of " +
                                     std::to_string(kMaxKeyframes));
    }
    mKeyframes.resize(keyframes->size());
    for (size_t i = 0; i < keyframes->size(); ++i) {
        const Json& key = (*keyframes)[i];
        const std::string location = element("keyframes", i);
        const Json* t = nullptr;
        const Json* position = nullptr;
        Keyframe& out = mKeyframes[i];
        if (!expectObject(key, location,
                          "{\"t\": ..., \"position\": [x, y, z], \"orientation\": "
                          "[x, y, z, w]}") ||
            !checkKeys(key, location, {"t", "position", "orientation"}) ||
            !require(key, "t", location, &t) || !require(key, "position", location, &position) ||
            !readTime(*t, member(location, "t"), &out.time) ||
            !readVec3(*position, member(location, "position"), &out.position)) {
            return false;
        }
        if (const Json* q = find(key, "orientation");
            q != nullptr && !readQuat(*q, member(location, "orientation"), &out.orientation)) {
            return false;
        }
        if (i > 0 && !checkIncreasing(out.time, mKeyframes[i - 1].time, member(location, "t"))) {
            return false;
        }
    }
    mHasKeyframes = true;
    return true;
}

bool SceneParser::parseBezierControls(const Json& root) {
    const Json* controls = find(root, "bezier_controls");
    if (controls == nullptr) {
        return true;
    }
    if (mSettings.path != PathKind::Bezier) {
        return fail("bezier_controls", "only used with \"path\": \"bezier\"");
    }
    if (!mHasKeyframes) {
        return fail("bezier_controls", "one pair per segment, but there are no keyframes");
    }
    const size_t segments = mKeyframes.size() - 1;
    if (!controls->is_array()) {
        return fail(
            "bezier_controls",
            "expected a list of pairs [[ox, oy, oz], [ix, iy, iz]], got " + describe(*controls));
    }
    if (controls->size() != segments) {
        return fail("bezier_controls", "expected " + plural(segments, "pair", "pairs") +
                                           " (one per segment), got " +
                                           std::to_string(controls->size()));
    }
    mSettings.bezierControls.resize(segments);
    for (size_t i = 0; i < segments; ++i) {
        const Json& pair = (*controls)[i];
        const std::string location = element("bezier_controls", i);
        if (!pair.is_array() || pair.size() != 2) {
            return fail(location,
                        "expected a pair [[ox, oy, oz], [ix, iy, iz]], got " + describe(pair));
        }
        if (!readVec3(pair[0], element(location, 0), &mSettings.bezierControls[i].out) ||
            !readVec3(pair[1], element(location, 1), &mSettings.bezierControls[i].in)) {
            return false;
        }
    }
    return true;
}

// The duration when the file leaves it out: the keyframes' span; without keyframes, up to
// the last weight key; with fractions (or nothing else to go by), 1 second.
bool SceneParser::resolveDuration() {
    if (mDuration) {
        return true;
    }
    double duration = 1.0;
    if (mTimeUnits == TimeUnits::Seconds) {
        if (mHasKeyframes) {
            duration = mKeyframes.back().time - mKeyframes.front().time;
        } else {
            double end = 0.0;
            for (const RawWeightTrack& track : mWeightTracks) {
                end = std::max(end, track.keys.back().time);
            }
            if (end > 0.0) {
                duration = end;
            }
        }
    }
    if (duration > kMaxDuration) {
        return fail(mHasKeyframes ? "keyframes" : "weights",
                    "the keys span " + formatNumber(duration) + " s, over the limit of " +
                        formatNumber(kMaxDuration) + " s for a scene");
    }
    mDuration = duration;
    return true;
}

void SceneParser::toSeconds() {
    if (mTimeUnits != TimeUnits::Fraction) {
        return;
    }
    for (Keyframe& key : mKeyframes) {
        key.time *= *mDuration;
    }
    for (RawWeightTrack& track : mWeightTracks) {
        for (WeightKey& key : track.keys) {
            key.time *= *mDuration;
        }
    }
}

std::string SceneParser::timeText(double seconds) const {
    if (mTimeUnits == TimeUnits::Fraction) {
        return "t = " + formatNumber(seconds / *mDuration);
    }
    return "t = " + formatNumber(seconds);
}

// A loop repeats one period without a jump: the keyframes span exactly the duration and end
// where they start, and every weight track covers the same period and ends where it starts.
bool SceneParser::checkLoop() {
    if (!mLoop) {
        return true;
    }
    const double duration = *mDuration;
    const double tolerance = 1e-9 * std::max(1.0, duration);
    const double start = mHasKeyframes ? mKeyframes.front().time : 0.0;
    if (mHasKeyframes) {
        const Keyframe& first = mKeyframes.front();
        const Keyframe& last = mKeyframes.back();
        const double span = last.time - first.time;
        if (std::abs(span - duration) > tolerance) {
            if (mTimeUnits == TimeUnits::Fraction) {
                return fail("keyframes",
                            "a looping scene's keyframes must run from t = 0 to "
                            "t = 1 (time_units \"fraction\"); these run from " +
                                timeText(first.time) + " to " + timeText(last.time));
            }
            return fail("duration", formatNumber(duration) +
                                        " s does not match the keyframes' span of " +
                                        formatNumber(span) +
                                        " s; a looping scene's keyframes define its period (leave "
                                        "\"duration\" out, or make them agree)");
        }
        // That the last keyframe repeats the first is TransformTrack::create's check: it
        // knows the path's tolerance, and its message names the key.
    }
    for (const RawWeightTrack& track : mWeightTracks) {
        const std::string location = member(element("weights", track.entry), "keyframes");
        const WeightKey& first = track.keys.front();
        const WeightKey& last = track.keys.back();
        if (std::abs(first.time - start) > tolerance ||
            std::abs(last.time - (start + duration)) > tolerance) {
            return fail(location, "in a looping scene a weight track covers one period, from " +
                                      timeText(start) + " to " + timeText(start + duration) +
                                      "; this one runs from " + timeText(first.time) + " to " +
                                      timeText(last.time));
        }
        // The tolerance WeightTrack::create uses, so the two checks cannot disagree.
        const double scale = std::max({1.0, std::abs(first.weight), std::abs(last.weight)});
        if (std::abs(last.weight - first.weight) > 1e-9 * scale) {
            return fail(member(element(location, track.keys.size() - 1), "w"),
                        "a looping scene's weight track must end where it starts (w = " +
                            formatNumber(first.weight) + " at the start, " +
                            formatNumber(last.weight) + " at the end)");
        }
    }
    return true;
}

}  // namespace morph::io::scene
