// The weight tracks of a scene file (docs/SCENES.md), and the tracks built from every section.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "io/scene_parser.h"

namespace morph::io::scene {

using namespace json;  // the location and message helpers

bool SceneParser::parseWeights(const Json& root) {
    const Json* weights = find(root, "weights");
    if (weights == nullptr) {
        return true;
    }
    if (!weights->is_array()) {
        return fail("weights",
                    "expected a list of weight tracks {\"target\": 0, "
                    "\"keyframes\": [{\"t\": 0, \"w\": 0}, ...]}, got " +
                        describe(*weights));
    }
    // Each track names a different target, so no valid scene has more tracks than that.
    if (weights->size() > kMaxTargets) {
        return fail("weights", std::to_string(weights->size()) + " tracks, over the limit of " +
                                   std::to_string(kMaxTargets));
    }
    const size_t targetLimit = mHasTargetCount ? mScene.targetPaths.size() : kMaxTargets;
    std::vector<bool> seen(targetLimit, false);
    for (size_t i = 0; i < weights->size(); ++i) {
        const Json& entry = (*weights)[i];
        const std::string location = element("weights", i);
        const Json* target = nullptr;
        const Json* keys = nullptr;
        if (!expectObject(entry, location,
                          "{\"target\": 0, \"keyframes\": [{\"t\": 0, \"w\": 0}, ...]}") ||
            !checkKeys(entry, location, {"target", "keyframes", "ease"}) ||
            !require(entry, "target", location, &target) ||
            !require(entry, "keyframes", location, &keys)) {
            return false;
        }
        RawWeightTrack track;
        track.entry = i;
        if (!readTarget(*target, member(location, "target"), targetLimit, &track.target)) {
            return false;
        }
        if (seen[track.target]) {
            return fail(member(location, "target"),
                        "target " + std::to_string(track.target) +
                            " already has a weight track (each target takes one)");
        }
        seen[track.target] = true;
        if (!parseWeightKeys(*keys, member(location, "keyframes"), &track.keys)) {
            return false;
        }
        if (const Json* ease = find(entry, "ease")) {
            std::vector<Ease> eases;
            if (!readEases(*ease, member(location, "ease"), track.keys.size() - 1, &eases)) {
                return false;
            }
            track.ease = std::move(eases);
        }
        mWeightTracks.push_back(std::move(track));
    }
    return true;
}

bool SceneParser::readTarget(const Json& value, const std::string& location, size_t limit,
                             uint32_t* out) {
    if (!value.is_number_integer()) {
        return fail(location, "expected a target index (a whole number), got " + describe(value));
    }
    const std::string range = mHasTargetCount
                                  ? "the mesh has " + plural(limit, "target", "targets")
                                  : "a scene has at most " + std::to_string(limit) + " targets";
    if (!value.is_number_unsigned() || value.get<uint64_t>() >= limit) {
        return fail(location, value.dump() + " is out of range (" + range + ")");
    }
    *out = static_cast<uint32_t>(value.get<uint64_t>());
    return true;
}

bool SceneParser::parseWeightKeys(const Json& value, const std::string& location,
                                  std::vector<WeightKey>* out) {
    if (!value.is_array()) {
        return fail(location,
                    "expected a list of keys {\"t\": ..., \"w\": ...}, got " + describe(value));
    }
    if (value.empty()) {
        return fail(location, "expected at least 1 key, got 0");
    }
    if (value.size() > kMaxKeyframes) {
        return fail(location, std::to_string(value.size()) + " keys, over the limit of " +
                                  std::to_string(kMaxKeyframes));
    }
    out->resize(value.size());
    for (size_t i = 0; i < value.size(); ++i) {
        const Json& key = value[i];
        const std::string keyLocation = element(location, i);
        const Json* t = nullptr;
        const Json* w = nullptr;
        WeightKey& k = (*out)[i];
        if (!expectObject(key, keyLocation, "{\"t\": ..., \"w\": ...}") ||
            !checkKeys(key, keyLocation, {"t", "w"}) || !require(key, "t", keyLocation, &t) ||
            !require(key, "w", keyLocation, &w) ||
            !readTime(*t, member(keyLocation, "t"), &k.time) ||
            !readNumber(*w, member(keyLocation, "w"), -kMaxAbsWeight, kMaxAbsWeight, &k.weight)) {
            return false;
        }
        if (i > 0 && !checkIncreasing(k.time, (*out)[i - 1].time, member(keyLocation, "t"))) {
            return false;
        }
    }
    return true;
}

bool SceneParser::buildTracks(const Json& root) {
    // The top-level ease: for the keyframe segments, and the default of the weight tracks
    // when it is a single name.
    std::vector<Ease> defaultWeightEase{Ease::Linear};
    if (const Json* ease = find(root, "ease")) {
        if (ease->is_array() && !mHasKeyframes) {
            return fail("ease", "a list of eases needs keyframes (one ease per segment)");
        }
        const size_t segments = mHasKeyframes ? mKeyframes.size() - 1 : 0;
        if (!readEases(*ease, "ease", segments, &mSettings.ease)) {
            return false;
        }
        if (ease->is_string()) {
            defaultWeightEase = mSettings.ease;
        }
    }

    mScene.animation.duration = *mDuration;
    mScene.animation.frameRate = mFrameRate;
    mScene.animation.loop = mLoop;
    if (mHasKeyframes) {
        mSettings.loop = mLoop;
        mSettings.frameRate = mFrameRate;
        std::string trackError;
        mScene.animation.transform =
            TransformTrack::create(std::move(mKeyframes), mSettings, &trackError);
        if (!mScene.animation.transform) {
            return fileFail(trackError);
        }
    }

    size_t targetCount = mScene.targetPaths.size();
    if (!mHasTargetCount) {
        // A glTF mesh's targets are unknown here: size the list by the highest target named.
        targetCount = 0;
        for (const RawWeightTrack& track : mWeightTracks) {
            targetCount = std::max<size_t>(targetCount, size_t{track.target} + 1);
        }
    }
    mScene.animation.weights.resize(targetCount);
    for (RawWeightTrack& track : mWeightTracks) {
        std::string trackError;
        std::optional<WeightTrack> weightTrack = WeightTrack::create(
            std::move(track.keys), track.ease ? std::move(*track.ease) : defaultWeightEase, mLoop,
            &trackError);
        if (!weightTrack) {
            // Its messages start at the track's own location ("keyframes[2].t: ...").
            const bool located =
                trackError.rfind("keyframes", 0) == 0 || trackError.rfind("ease", 0) == 0;
            return fileFail(element("weights", track.entry) + (located ? "." : ": ") + trackError);
        }
        mScene.animation.weights[track.target] = std::move(weightTrack);
    }
    return true;
}

}  // namespace morph::io::scene
