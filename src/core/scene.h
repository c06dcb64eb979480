// A scene: one body's animation over time, as read from a scene file (io/scene_loader.h). It
// says where the body is, how it is turned and scaled, and how much of each morph target it
// shows at any time t; the renderer turns each frame's state into push constants.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/mat4x4.hpp>

#include "core/animation.h"

namespace morph {

struct SceneAnimation {
    double duration = 1.0;  // seconds; one loop when `loop`
    double frameRate = 30.0;
    bool loop = false;
    std::optional<TransformTrack> transform;          // none: the body stays at the origin
    std::vector<std::optional<WeightTrack>> weights;  // per target; see frameState
};

struct FrameState {
    double time = 0.0;
    TransformSample transform;   // identity-like when the scene has no transform track
    glm::dmat4 model{1.0};       // transform.model(), or identity
    std::vector<float> weights;  // one per target
    double f = 0.0;              // the blend value of target 0 (the `f` column of `vkmorph plan`)
};

// The state at time t. A target without a weight track follows the default rule: target 0 takes
// the transform track's eased in-interval fraction f, the others stay at 0.
FrameState evaluateScene(const SceneAnimation& scene, uint32_t targetCount, double t);

// Where the scene's time axis starts: the transform track's first key (or 0), so that frame 0
// shows the first keyframe even when the keys do not start at t = 0.
double sceneStartTime(const SceneAnimation& scene);

// The time of frame j of frameCount: a looping scene spreads the frames over one period
// without repeating the first (t_j = j·duration/N), an open one includes both ends
// (t_j = j·duration/(N-1)); times start at the transform track's start time (or 0).
double sceneFrameTime(const SceneAnimation& scene, uint32_t frame, uint32_t frameCount);

}  // namespace morph
