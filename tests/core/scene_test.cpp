#include "core/scene.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

namespace morph {
namespace {

using glm::dquat;
using glm::dvec3;

TransformTrack makeTrack(std::vector<Keyframe> keys, TrackSettings settings = {}) {
    std::string error;
    std::optional<TransformTrack> track =
        TransformTrack::create(std::move(keys), std::move(settings), &error);
    EXPECT_TRUE(track.has_value()) << error;
    return *track;
}

WeightTrack makeWeights(std::vector<WeightKey> keys, Ease ease = Ease::Linear, bool loop = false) {
    std::string error;
    std::optional<WeightTrack> track = WeightTrack::create(std::move(keys), {ease}, loop, &error);
    EXPECT_TRUE(track.has_value()) << error;
    return *track;
}

// Two keys, one second apart: (0, 0, 0) at t = 0 and (2, 4, 6) at t = 1.
SceneAnimation twoKeyScene(TrackSettings settings = {}) {
    SceneAnimation scene;
    scene.duration = 1.0;
    scene.transform = makeTrack(
        {{0.0, dvec3(0.0), dquat(1, 0, 0, 0)}, {1.0, dvec3(2.0, 4.0, 6.0), dquat(1, 0, 0, 0)}},
        std::move(settings));
    return scene;
}

void expectVec3(const dvec3& actual, const dvec3& expected, double tolerance = 1e-12) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// ---------------------------------------------------------------------------------------------
// evaluateScene

TEST(EvaluateScene, linearTrackIsHalfwayAtHalfTime) {
    const SceneAnimation scene = twoKeyScene();
    const FrameState state = evaluateScene(scene, 1, 0.5);
    EXPECT_EQ(state.time, 0.5);
    expectVec3(state.transform.position, dvec3(1.0, 2.0, 3.0));
    // The model matrix is the sample's: here a pure translation.
    const glm::dmat4 expected = state.transform.model();
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_EQ(state.model[c][r], expected[c][r]);
        }
    }
    expectVec3(dvec3(state.model[3]), dvec3(1.0, 2.0, 3.0));
    EXPECT_NEAR(state.model[0][0], 1.0, 1e-12);
}

TEST(EvaluateScene, withoutWeightTracksTargetZeroTakesTheEasedFraction) {
    TrackSettings settings;
    settings.ease = {Ease::In};
    const SceneAnimation scene = twoKeyScene(settings);
    const FrameState state = evaluateScene(scene, 3, 0.5);
    const double eased = applyEase(Ease::In, 0.5);
    EXPECT_NEAR(state.transform.fraction, eased, 1e-12);
    ASSERT_EQ(state.weights.size(), 3u);
    EXPECT_FLOAT_EQ(state.weights[0], static_cast<float>(eased));
    EXPECT_EQ(state.weights[1], 0.0f);
    EXPECT_EQ(state.weights[2], 0.0f);
    // f is target 0's weight.
    EXPECT_EQ(state.f, static_cast<double>(state.weights[0]));
}

TEST(EvaluateScene, withoutTargetsFIsTheEasedFraction) {
    TrackSettings settings;
    settings.ease = {Ease::Smoothstep};
    const SceneAnimation scene = twoKeyScene(settings);
    const FrameState state = evaluateScene(scene, 0, 0.25);
    EXPECT_TRUE(state.weights.empty());
    EXPECT_NEAR(state.f, applyEase(Ease::Smoothstep, 0.25), 1e-12);
    EXPECT_EQ(state.f, state.transform.fraction);
}

TEST(EvaluateScene, weightTracksOverrideTheDefault) {
    SceneAnimation scene = twoKeyScene();
    scene.weights.resize(2);
    scene.weights[1] = makeWeights({{0.0, 0.0}, {1.0, 0.8}});
    const FrameState state = evaluateScene(scene, 2, 0.5);
    ASSERT_EQ(state.weights.size(), 2u);
    // Target 0 has no track: the lecture's f (linear ease: the plain fraction).
    EXPECT_FLOAT_EQ(state.weights[0], 0.5f);
    EXPECT_FLOAT_EQ(state.weights[1], 0.4f);

    scene.weights[0] = makeWeights({{0.0, 1.0}, {1.0, 0.0}}, Ease::InOut);
    const FrameState both = evaluateScene(scene, 2, 0.25);
    const double expected = 1.0 - applyEase(Ease::InOut, 0.25);
    EXPECT_FLOAT_EQ(both.weights[0], static_cast<float>(expected));
    EXPECT_FLOAT_EQ(both.weights[1], 0.2f);
    EXPECT_EQ(both.f, static_cast<double>(both.weights[0]));
}

TEST(EvaluateScene, moreTargetsThanTracksLeavesTheRestAtZero) {
    SceneAnimation scene;
    scene.duration = 2.0;
    scene.weights.resize(1);
    scene.weights[0] = makeWeights({{0.0, 0.0}, {2.0, 1.0}});
    const FrameState state = evaluateScene(scene, 3, 1.0);
    ASSERT_EQ(state.weights.size(), 3u);
    EXPECT_FLOAT_EQ(state.weights[0], 0.5f);
    EXPECT_EQ(state.weights[1], 0.0f);
    EXPECT_EQ(state.weights[2], 0.0f);
}

TEST(EvaluateScene, withoutATransformTrackTheBodyStaysAtTheOrigin) {
    SceneAnimation scene;
    scene.duration = 2.0;
    scene.weights.resize(2);
    scene.weights[1] = makeWeights({{0.0, 0.0}, {2.0, 1.0}});
    const FrameState state = evaluateScene(scene, 2, 1.5);
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_EQ(state.model[c][r], c == r ? 1.0 : 0.0);
        }
    }
    expectVec3(state.transform.position, dvec3(0.0));
    // No track and no transform: target 0 has no fraction to follow.
    EXPECT_EQ(state.weights[0], 0.0f);
    EXPECT_FLOAT_EQ(state.weights[1], 0.75f);
    EXPECT_EQ(state.f, 0.0);
}

TEST(EvaluateScene, weightsWrapWithALoopingScene) {
    SceneAnimation scene;
    scene.duration = 2.0;
    scene.loop = true;
    scene.weights.resize(1);
    scene.weights[0] = makeWeights({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}, Ease::Linear, true);
    EXPECT_FLOAT_EQ(evaluateScene(scene, 1, 2.5).weights[0], 0.5f);
    EXPECT_FLOAT_EQ(evaluateScene(scene, 1, -0.5).weights[0], 0.5f);
    EXPECT_FLOAT_EQ(evaluateScene(scene, 1, 5.0).weights[0], 1.0f);
    EXPECT_EQ(evaluateScene(scene, 1, 4.0).weights[0], 0.0f);
}

TEST(EvaluateScene, anOpenSceneClampsItsWeights) {
    SceneAnimation scene;
    scene.duration = 2.0;
    scene.weights.resize(1);
    scene.weights[0] = makeWeights({{0.0, 0.0}, {2.0, 1.0}});
    EXPECT_EQ(evaluateScene(scene, 1, 3.0).weights[0], 1.0f);
    EXPECT_EQ(evaluateScene(scene, 1, -1.0).weights[0], 0.0f);
}

TEST(EvaluateScene, loopsWrapTheTransformAndTheWeightsTogether) {
    TrackSettings settings;
    settings.loop = true;
    SceneAnimation scene;
    scene.duration = 2.0;
    scene.loop = true;
    // Keys from t = 1 to t = 3: the period starts at the first key, not at 0.
    scene.transform = makeTrack({{1.0, dvec3(0.0), dquat(1, 0, 0, 0)},
                                 {2.0, dvec3(1.0, 0.0, 0.0), dquat(1, 0, 0, 0)},
                                 {3.0, dvec3(0.0), dquat(1, 0, 0, 0)}},
                                settings);
    scene.weights.resize(2);
    scene.weights[1] = makeWeights({{1.0, 0.0}, {2.0, 1.0}, {3.0, 0.0}}, Ease::Linear, true);
    const FrameState inside = evaluateScene(scene, 2, 1.5);
    const FrameState later = evaluateScene(scene, 2, 1.5 + 2.0 * 3);
    expectVec3(later.transform.position, inside.transform.position, 1e-9);
    EXPECT_FLOAT_EQ(later.weights[1], inside.weights[1]);
    EXPECT_FLOAT_EQ(inside.weights[1], 0.5f);
    // Before the first key: one period back.
    EXPECT_FLOAT_EQ(evaluateScene(scene, 2, 0.5).weights[1], 0.5f);
    expectVec3(evaluateScene(scene, 2, 0.5).transform.position, dvec3(0.5, 0.0, 0.0), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// sceneFrameTime

TEST(SceneFrameTime, aLoopDoesNotRepeatItsFirstFrame) {
    SceneAnimation scene;
    scene.duration = 2.0;
    scene.loop = true;
    EXPECT_EQ(sceneFrameTime(scene, 0, 4), 0.0);
    EXPECT_EQ(sceneFrameTime(scene, 1, 4), 0.5);
    EXPECT_EQ(sceneFrameTime(scene, 2, 4), 1.0);
    EXPECT_EQ(sceneFrameTime(scene, 3, 4), 1.5);
}

TEST(SceneFrameTime, anOpenSceneIncludesBothEnds) {
    SceneAnimation scene;
    scene.duration = 2.0;
    EXPECT_EQ(sceneFrameTime(scene, 0, 5), 0.0);
    EXPECT_EQ(sceneFrameTime(scene, 1, 5), 0.5);
    EXPECT_EQ(sceneFrameTime(scene, 4, 5), 2.0);
}

TEST(SceneFrameTime, startsAtTheTransformTracksFirstKey) {
    SceneAnimation scene;
    scene.duration = 2.0;
    scene.transform =
        makeTrack({{1.0, dvec3(0.0), dquat(1, 0, 0, 0)}, {3.0, dvec3(1.0), dquat(1, 0, 0, 0)}});
    EXPECT_EQ(sceneFrameTime(scene, 0, 3), 1.0);
    EXPECT_EQ(sceneFrameTime(scene, 1, 3), 2.0);
    EXPECT_EQ(sceneFrameTime(scene, 2, 3), 3.0);
    scene.loop = true;
    EXPECT_EQ(sceneFrameTime(scene, 1, 4), 1.5);
}

TEST(SceneFrameTime, aSingleFrameIsTheStart) {
    SceneAnimation scene;
    scene.duration = 2.0;
    EXPECT_EQ(sceneFrameTime(scene, 0, 1), 0.0);
    scene.loop = true;
    EXPECT_EQ(sceneFrameTime(scene, 0, 1), 0.0);
    scene.transform =
        makeTrack({{0.5, dvec3(0.0), dquat(1, 0, 0, 0)}, {2.5, dvec3(1.0), dquat(1, 0, 0, 0)}});
    scene.loop = false;
    EXPECT_EQ(sceneFrameTime(scene, 0, 1), 0.5);
    EXPECT_EQ(sceneFrameTime(scene, 0, 0), 0.5);  // no frames: still a defined answer
}

TEST(SceneFrameTime, anOpenScenesFramesMatchEvaluateSceneAtTheEnds) {
    SceneAnimation scene = twoKeyScene();
    const FrameState last = evaluateScene(scene, 1, sceneFrameTime(scene, 9, 10));
    expectVec3(last.transform.position, dvec3(2.0, 4.0, 6.0));
    EXPECT_FLOAT_EQ(last.weights[0], 1.0f);
    const FrameState first = evaluateScene(scene, 1, sceneFrameTime(scene, 0, 10));
    expectVec3(first.transform.position, dvec3(0.0));
    EXPECT_EQ(first.weights[0], 0.0f);
}

}  // namespace
}  // namespace morph
