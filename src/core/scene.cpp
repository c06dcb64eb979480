#include "core/scene.h"

#include <cmath>

namespace morph {
namespace {

// Where the scene's time axis starts: the transform track's first key, so that frame 0 shows
// the first keyframe even when the keys do not start at t = 0.
double sceneStart(const SceneAnimation& scene) {
    return scene.transform ? scene.transform->startTime() : 0.0;
}

// t wrapped into [start, start + duration) for a looping scene, so weight tracks repeat with the
// same period as the transform track (the loader makes both cover exactly one period).
double wrapSceneTime(const SceneAnimation& scene, double t) {
    if (!scene.loop || !(scene.duration > 0.0) || !std::isfinite(t)) {
        return t;
    }
    const double start = sceneStart(scene);
    double local = std::fmod(t - start, scene.duration);
    if (local < 0.0) {
        local += scene.duration;
    }
    // fmod of a value just below a multiple of the period can round up to the period itself.
    if (local >= scene.duration) {
        local = 0.0;
    }
    return start + local;
}

}  // namespace

FrameState evaluateScene(const SceneAnimation& scene, uint32_t targetCount, double t) {
    FrameState state;
    state.time = t;
    const double wrapped = wrapSceneTime(scene, t);
    if (scene.transform) {
        state.transform = scene.transform->sample(t);
        state.model = state.transform.model();
    } else {
        state.transform.time = wrapped;
    }

    state.weights.assign(targetCount, 0.0f);
    for (uint32_t k = 0; k < targetCount; ++k) {
        if (k < scene.weights.size() && scene.weights[k]) {
            state.weights[k] = static_cast<float>(scene.weights[k]->weightAt(wrapped));
        } else if (k == 0) {
            // The lecture's default: the first target follows the keyframe interval's eased f.
            state.weights[k] = static_cast<float>(state.transform.fraction);
        }
    }
    state.f = targetCount > 0 ? static_cast<double>(state.weights[0]) : state.transform.fraction;
    return state;
}

double sceneFrameTime(const SceneAnimation& scene, uint32_t frame, uint32_t frameCount) {
    const double start = sceneStart(scene);
    if (frameCount <= 1) {
        return start;
    }
    // A loop's frame N would be frame 0 of the next period, so it is left out; an open scene
    // shows both its first and its last moment.
    const double divisions =
        scene.loop ? static_cast<double>(frameCount) : static_cast<double>(frameCount - 1);
    return start + static_cast<double>(frame) * scene.duration / divisions;
}

}  // namespace morph
