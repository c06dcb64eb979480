#include "core/scene.h"

#include "core/timing.h"

namespace morph {
namespace {

// t wrapped into [start, start + duration) for a looping scene, so weight tracks repeat with the
// same period as the transform track (the loader makes both cover exactly one period).
double wrapSceneTime(const SceneAnimation& scene, double t) {
    return scene.loop ? wrapLoopTime(t, sceneStartTime(scene), scene.duration) : t;
}

}  // namespace

double sceneStartTime(const SceneAnimation& scene) {
    return scene.transform ? scene.transform->startTime() : 0.0;
}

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
            // Without a weight track, target 0 follows the keyframe interval's eased fraction f =
            // E(t_c / t_interval) (docs/FORMULAS.md), the other targets stay at 0.
            state.weights[k] = static_cast<float>(state.transform.fraction);
        }
    }
    state.f = targetCount > 0 ? static_cast<double>(state.weights[0]) : state.transform.fraction;
    return state;
}

double sceneFrameTime(const SceneAnimation& scene, uint32_t frame, uint32_t frameCount) {
    return sequenceFrameTime(frame, frameCount, sceneStartTime(scene), scene.duration, scene.loop);
}

}  // namespace morph
