#include "io/scene_loader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "io/temp_dir.h"

namespace morph::io {
namespace {

constexpr const char* kFile = "scenes/ball.json";

// The scene text with the mesh every test shares (two OBJ targets) and `body` after it.
std::string withMesh(const std::string& body) {
    return R"({"mesh": {"neutral": "n.obj", "targets": ["a.obj", "b.obj"]})" +
           (body.empty() ? std::string() : ", " + body) + "}";
}

constexpr const char* kTwoKeys =
    R"("keyframes": [{"t": 0, "position": [0, 0, 0]}, {"t": 2, "position": [2, 0, 0]}])";

std::optional<SceneFile> parse(const std::string& json, std::string* error) {
    return parseScene(json, kFile, error);
}

SceneFile parseOk(const std::string& json) {
    std::string error;
    std::optional<SceneFile> scene = parse(json, &error);
    EXPECT_TRUE(scene.has_value()) << error << "\n" << json;
    return scene ? std::move(*scene) : SceneFile{};
}

// Parses text that must fail, checks the error is one line "<file>: <location>: <problem...>"
// and contains `problem`, and returns it.
std::string expectError(const std::string& json, const std::string& location,
                        const std::string& problem) {
    std::string error;
    const std::optional<SceneFile> scene = parse(json, &error);
    EXPECT_FALSE(scene.has_value()) << json;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "errors are one line: " << error;
    const std::string prefix = std::string(kFile) + ": " + location + ": ";
    EXPECT_EQ(error.rfind(prefix, 0), 0u) << "expected the prefix '" << prefix << "': " << error;
    EXPECT_NE(error.find(problem), std::string::npos)
        << "expected '" << problem << "' in: " << error;
    return error;
}

void expectVec3(const glm::dvec3& actual, double x, double y, double z, double tolerance = 0.0) {
    EXPECT_NEAR(actual.x, x, tolerance);
    EXPECT_NEAR(actual.y, y, tolerance);
    EXPECT_NEAR(actual.z, z, tolerance);
}

// ---------------------------------------------------------------------------------------------
// Valid scenes

TEST(SceneLoader, fullSceneReadsEveryField) {
    const std::string json = R"({
        "mesh": {"neutral": "meshes/n.obj", "targets": ["meshes/a.obj", "./b.obj"]},
        "duration": 4.0,
        "frame_rate": 24,
        "time_units": "seconds",
        "keyframes": [
            {"t": 1, "position": [0, 0, 0], "orientation": [0, 0, 0, 1]},
            {"t": 3, "position": [2, 1, 0], "orientation": [0, 0.70710678, 0, 0.70710678]},
            {"t": 5, "position": [0, 0, 0], "orientation": [0, 0, 0, 2]}
        ],
        "path": "bezier",
        "bezier_controls": [[[0.5, 0, 0], [1.5, 1, 0]], [[2.5, 1, 0], [0.5, -0.5, 0]]],
        "constant_speed": true,
        "ease": ["in", "out"],
        "loop": true,
        "squash_stretch": {"enabled": true, "strength": 0.25, "max_stretch": 1.5},
        "weights": [
            {"target": 1, "keyframes": [{"t": 1, "w": 0}, {"t": 3, "w": 1}, {"t": 5, "w": 0}],
             "ease": "inout"}
        ]
    })";
    const SceneFile scene = parseOk(json);
    EXPECT_EQ(scene.path, std::filesystem::path(kFile));
    EXPECT_EQ(scene.neutralPath, "scenes/meshes/n.obj");
    EXPECT_EQ(scene.targetPaths, (std::vector<std::string>{"scenes/meshes/a.obj", "scenes/b.obj"}));
    EXPECT_TRUE(scene.gltfPath.empty());

    const SceneAnimation& animation = scene.animation;
    EXPECT_EQ(animation.duration, 4.0);
    EXPECT_EQ(animation.frameRate, 24.0);
    EXPECT_TRUE(animation.loop);

    ASSERT_TRUE(animation.transform.has_value());
    const TransformTrack& track = *animation.transform;
    const TrackSettings& settings = track.settings();
    EXPECT_EQ(settings.path, PathKind::Bezier);
    EXPECT_TRUE(settings.constantSpeed);
    EXPECT_EQ(settings.ease, (std::vector<Ease>{Ease::In, Ease::Out}));
    EXPECT_TRUE(settings.loop);
    EXPECT_TRUE(settings.squashStretch.enabled);
    EXPECT_EQ(settings.squashStretch.strength, 0.25);
    EXPECT_EQ(settings.squashStretch.maxStretch, 1.5);
    EXPECT_EQ(settings.frameRate, 24.0);
    ASSERT_EQ(settings.bezierControls.size(), 2u);
    expectVec3(settings.bezierControls[0].out, 0.5, 0, 0);
    expectVec3(settings.bezierControls[0].in, 1.5, 1, 0);
    expectVec3(settings.bezierControls[1].out, 2.5, 1, 0);
    expectVec3(settings.bezierControls[1].in, 0.5, -0.5, 0);

    const std::vector<Keyframe>& keys = track.keyframes();
    ASSERT_EQ(keys.size(), 3u);
    EXPECT_EQ(keys[0].time, 1.0);
    EXPECT_EQ(keys[1].time, 3.0);
    EXPECT_EQ(keys[2].time, 5.0);
    EXPECT_EQ(track.startTime(), 1.0);
    expectVec3(keys[1].position, 2, 1, 0);
    // The file's [x, y, z, w] arrives as glm's (w, x, y, z), normalized.
    EXPECT_NEAR(keys[1].orientation.w, std::sqrt(0.5), 1e-8);
    EXPECT_NEAR(keys[1].orientation.x, 0.0, 1e-12);
    EXPECT_NEAR(keys[1].orientation.y, std::sqrt(0.5), 1e-8);
    EXPECT_NEAR(keys[1].orientation.z, 0.0, 1e-12);
    EXPECT_NEAR(keys[2].orientation.w, 1.0, 1e-12);

    ASSERT_EQ(animation.weights.size(), 2u);  // one per target
    EXPECT_FALSE(animation.weights[0].has_value());
    ASSERT_TRUE(animation.weights[1].has_value());
    EXPECT_EQ(animation.weights[1]->startTime(), 1.0);
    EXPECT_EQ(animation.weights[1]->endTime(), 5.0);
    EXPECT_NEAR(animation.weights[1]->weightAt(3.0), 1.0, 1e-12);
    EXPECT_NEAR(animation.weights[1]->weightAt(2.0), applyEase(Ease::InOut, 0.5), 1e-12);
}

TEST(SceneLoader, defaults) {
    const SceneFile scene = parseOk(withMesh(kTwoKeys));
    const SceneAnimation& animation = scene.animation;
    EXPECT_EQ(animation.duration, 2.0);  // the keyframes' span
    EXPECT_EQ(animation.frameRate, 30.0);
    EXPECT_FALSE(animation.loop);
    ASSERT_TRUE(animation.transform.has_value());
    const TrackSettings& settings = animation.transform->settings();
    EXPECT_EQ(settings.path, PathKind::Linear);
    EXPECT_FALSE(settings.constantSpeed);
    EXPECT_EQ(settings.ease, (std::vector<Ease>{Ease::Linear}));
    EXPECT_FALSE(settings.loop);
    EXPECT_FALSE(settings.squashStretch.enabled);
    EXPECT_EQ(settings.frameRate, 30.0);
    EXPECT_TRUE(settings.bezierControls.empty());
    const Keyframe& key = animation.transform->keyframes()[0];
    EXPECT_EQ(key.orientation.w, 1.0);
    EXPECT_EQ(key.orientation.x, 0.0);
    EXPECT_EQ(key.orientation.y, 0.0);
    EXPECT_EQ(key.orientation.z, 0.0);
    // One entry per target, none with a track: the lecture's default rule applies.
    ASSERT_EQ(animation.weights.size(), 2u);
    EXPECT_FALSE(animation.weights[0].has_value());
    EXPECT_FALSE(animation.weights[1].has_value());
}

TEST(SceneLoader, targetsMayBeLeftOutOrEmpty) {
    const SceneFile none =
        parseOk(std::string(R"({"mesh": {"neutral": "n.obj"}, )") + kTwoKeys + "}");
    EXPECT_TRUE(none.targetPaths.empty());
    EXPECT_TRUE(none.animation.weights.empty());
    const SceneFile empty =
        parseOk(std::string(R"({"mesh": {"neutral": "n.obj", "targets": []}, )") + kTwoKeys + "}");
    EXPECT_TRUE(empty.targetPaths.empty());
}

TEST(SceneLoader, pathsNextToASceneInTheWorkingDirectory) {
    std::string error;
    const std::optional<SceneFile> scene = parseScene(withMesh(kTwoKeys), "ball.json", &error);
    ASSERT_TRUE(scene) << error;
    EXPECT_EQ(scene->neutralPath, "n.obj");
    EXPECT_EQ(scene->targetPaths[1], "b.obj");
}

TEST(SceneLoader, timeUnitsFractionScalesByTheDuration) {
    const SceneFile scene = parseOk(withMesh(R"(
        "duration": 4, "time_units": "fraction",
        "keyframes": [{"t": 0, "position": [0, 0, 0]}, {"t": 0.25, "position": [1, 0, 0]},
                      {"t": 1, "position": [2, 0, 0]}],
        "weights": [{"target": 0, "keyframes": [{"t": 0.5, "w": 0}, {"t": 0.75, "w": 1}]}])"));
    ASSERT_TRUE(scene.animation.transform);
    const std::vector<Keyframe>& keys = scene.animation.transform->keyframes();
    EXPECT_EQ(keys[0].time, 0.0);
    EXPECT_EQ(keys[1].time, 1.0);
    EXPECT_EQ(keys[2].time, 4.0);
    EXPECT_EQ(scene.animation.duration, 4.0);
    ASSERT_TRUE(scene.animation.weights[0]);
    EXPECT_EQ(scene.animation.weights[0]->startTime(), 2.0);
    EXPECT_EQ(scene.animation.weights[0]->endTime(), 3.0);
}

TEST(SceneLoader, timeUnitsFractionWithoutDurationIsOneSecond) {
    const SceneFile scene = parseOk(withMesh(R"("time_units": "fraction",
        "keyframes": [{"t": 0, "position": [0, 0, 0]}, {"t": 0.5, "position": [1, 0, 0]}])"));
    EXPECT_EQ(scene.animation.duration, 1.0);
    EXPECT_EQ(scene.animation.transform->endTime(), 0.5);
}

TEST(SceneLoader, anOpenSceneMayLastLongerThanItsKeys) {
    const SceneFile scene = parseOk(withMesh(std::string(R"("duration": 5, )") + kTwoKeys));
    EXPECT_EQ(scene.animation.duration, 5.0);
    EXPECT_EQ(scene.animation.transform->duration(), 2.0);
}

TEST(SceneLoader, weightsOnlyScene) {
    const SceneFile scene = parseOk(withMesh(R"("ease": "smoothstep", "weights": [
        {"target": 1, "keyframes": [{"t": 0, "w": 0}, {"t": 3, "w": 1}]},
        {"target": 0, "keyframes": [{"t": 0, "w": 1}, {"t": 1.5, "w": 0}], "ease": "linear"}])"));
    EXPECT_FALSE(scene.animation.transform.has_value());
    EXPECT_EQ(scene.animation.duration, 3.0);  // up to the last weight key
    ASSERT_TRUE(scene.animation.weights[0] && scene.animation.weights[1]);
    // Target 1 takes the top-level ease; target 0 its own.
    EXPECT_NEAR(scene.animation.weights[1]->weightAt(1.0), applyEase(Ease::Smoothstep, 1.0 / 3.0),
                1e-12);
    EXPECT_NEAR(scene.animation.weights[0]->weightAt(0.75), 0.5, 1e-12);
}

TEST(SceneLoader, aListOfEasesIsNotTheWeightsDefault) {
    const SceneFile scene = parseOk(withMesh(R"("ease": ["in", "out"],
        "keyframes": [{"t": 0, "position": [0, 0, 0]}, {"t": 1, "position": [1, 0, 0]},
                      {"t": 2, "position": [2, 0, 0]}],
        "weights": [{"target": 0, "keyframes": [{"t": 0, "w": 0}, {"t": 2, "w": 1}]}])"));
    ASSERT_TRUE(scene.animation.weights[0]);
    EXPECT_NEAR(scene.animation.weights[0]->weightAt(0.5), 0.25, 1e-12);  // linear
}

TEST(SceneLoader, weightTracksListsOfEases) {
    const SceneFile scene = parseOk(withMesh(R"("weights": [{"target": 0,
        "keyframes": [{"t": 0, "w": 0}, {"t": 1, "w": 1}, {"t": 2, "w": 0}],
        "ease": ["in", "linear"]}])"));
    ASSERT_TRUE(scene.animation.weights[0]);
    EXPECT_NEAR(scene.animation.weights[0]->weightAt(0.5), applyEase(Ease::In, 0.5), 1e-12);
    EXPECT_NEAR(scene.animation.weights[0]->weightAt(1.5), 0.5, 1e-12);
}

TEST(SceneLoader, squashStretchShorthand) {
    const SceneFile on = parseOk(withMesh(std::string(R"("squash_stretch": true, )") + kTwoKeys));
    EXPECT_TRUE(on.animation.transform->settings().squashStretch.enabled);
    const SceneFile object =
        parseOk(withMesh(std::string(R"("squash_stretch": {"strength": 1}, )") + kTwoKeys));
    EXPECT_TRUE(object.animation.transform->settings().squashStretch.enabled);
    EXPECT_EQ(object.animation.transform->settings().squashStretch.strength, 1.0);
    EXPECT_EQ(object.animation.transform->settings().squashStretch.maxStretch, 1.8);
    const SceneFile off =
        parseOk(withMesh(std::string(R"("squash_stretch": {"enabled": false}, )") + kTwoKeys));
    EXPECT_FALSE(off.animation.transform->settings().squashStretch.enabled);
}

TEST(SceneLoader, gltfMesh) {
    const SceneFile scene = parseOk(std::string(R"({"mesh": {"gltf": "body.glb"},
        "weights": [{"target": 5, "keyframes": [{"t": 0, "w": 0}, {"t": 1, "w": 1}]}], )") +
                                    kTwoKeys + "}");
    EXPECT_EQ(scene.gltfPath, "scenes/body.glb");
    EXPECT_TRUE(scene.neutralPath.empty());
    EXPECT_TRUE(scene.targetPaths.empty());
    // The glTF's target count is unknown here: the list reaches the highest target named.
    ASSERT_EQ(scene.animation.weights.size(), 6u);
    EXPECT_TRUE(scene.animation.weights[5].has_value());
    EXPECT_FALSE(scene.animation.weights[0].has_value());
}

TEST(SceneLoader, aLoopWithoutDurationTakesTheKeyframesSpan) {
    const SceneFile scene = parseOk(withMesh(R"("loop": true,
        "keyframes": [{"t": 0.5, "position": [0, 0, 0]}, {"t": 1.5, "position": [1, 0, 0]},
                      {"t": 3.5, "position": [0, 0, 0]}],
        "weights": [{"target": 0, "keyframes": [{"t": 0.5, "w": 0.2}, {"t": 3.5, "w": 0.2}]}])"));
    EXPECT_TRUE(scene.animation.loop);
    EXPECT_EQ(scene.animation.duration, 3.0);
    EXPECT_TRUE(scene.animation.transform->settings().loop);
    EXPECT_EQ(sceneFrameTime(scene.animation, 0, 10), 0.5);
}

TEST(SceneLoader, loadSceneReadsAFile) {
    testing::TempDir dir;
    const std::filesystem::path file = dir / "walk.json";
    {
        std::ofstream out(file);
        out << withMesh(kTwoKeys);
    }
    std::string error;
    const std::optional<SceneFile> scene = loadScene(file, &error);
    ASSERT_TRUE(scene) << error;
    EXPECT_EQ(scene->path, file);
    EXPECT_EQ(scene->neutralPath, (dir.path() / "n.obj").lexically_normal().string());
}

// ---------------------------------------------------------------------------------------------
// The bundled scenes

SceneFile loadBundled(const char* name) {
    std::string error;
    const std::optional<SceneFile> scene =
        loadScene(std::filesystem::path(VKMORPH_SOURCE_DIR) / "assets" / name, &error);
    EXPECT_TRUE(scene.has_value()) << error;
    if (!scene) {
        return {};
    }
    EXPECT_TRUE(std::filesystem::exists(scene->neutralPath)) << scene->neutralPath;
    for (const std::string& target : scene->targetPaths) {
        EXPECT_TRUE(std::filesystem::exists(target)) << target;
    }
    return *scene;
}

TEST(BundledScenes, defaultMorphsAlongALoop) {
    const SceneFile scene = loadBundled("default.json");
    const SceneAnimation& animation = scene.animation;
    ASSERT_TRUE(animation.transform.has_value());
    EXPECT_TRUE(animation.loop);
    EXPECT_EQ(animation.frameRate, 24.0);
    EXPECT_NEAR(animation.duration, 6.0, 1e-12);
    const TrackSettings& settings = animation.transform->settings();
    EXPECT_EQ(settings.path, PathKind::CatmullRom);
    EXPECT_TRUE(settings.constantSpeed);
    ASSERT_EQ(scene.targetPaths.size(), 3u);
    ASSERT_EQ(animation.weights.size(), 3u);
    for (const std::optional<WeightTrack>& track : animation.weights) {
        EXPECT_TRUE(track.has_value());
    }

    // Seamless: the state just before the end of the period is the state at its start.
    const double start = sceneFrameTime(animation, 0, 144);
    const FrameState first = evaluateScene(animation, 3, start);
    const FrameState wrapped = evaluateScene(animation, 3, start + animation.duration);
    const FrameState justBefore = evaluateScene(animation, 3, start + animation.duration - 1e-6);
    EXPECT_LT(glm::length(justBefore.transform.position - first.transform.position), 1e-4);
    EXPECT_LT(glm::length(wrapped.transform.position - first.transform.position), 1e-9);
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_NEAR(justBefore.weights[k], first.weights[k], 1e-5);
    }

    // Every target is shown fully at some frame, and weights stay in [0, 1].
    std::vector<float> peak(3, 0.0f);
    const uint32_t frames = 144;  // 6 s at 24 fps
    for (uint32_t j = 0; j < frames; ++j) {
        const FrameState state = evaluateScene(animation, 3, sceneFrameTime(animation, j, frames));
        for (size_t k = 0; k < 3; ++k) {
            EXPECT_GE(state.weights[k], 0.0f);
            EXPECT_LE(state.weights[k], 1.0f);
            peak[k] = std::max(peak[k], state.weights[k]);
        }
        // The path stays on a loop of radius about 2.5 around the origin.
        const double radius =
            glm::length(glm::dvec2(state.transform.position.x, state.transform.position.z));
        EXPECT_GT(radius, 1.5);
        EXPECT_LT(radius, 3.0);
    }
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_GT(peak[k], 0.99f) << "target " << k;
    }
}

TEST(BundledScenes, bounceSquashesAtTheGroundAndStretchesInFlight) {
    const SceneFile scene = loadBundled("bounce.json");
    const SceneAnimation& animation = scene.animation;
    ASSERT_TRUE(animation.transform.has_value());
    EXPECT_TRUE(animation.loop);
    EXPECT_NEAR(animation.duration, 1.2, 1e-12);
    EXPECT_EQ(animation.frameRate, 30.0);
    EXPECT_TRUE(animation.transform->settings().squashStretch.enabled);
    const uint32_t frames = 36;  // 1.2 s at 30 fps

    const FrameState top = evaluateScene(animation, 0, sceneFrameTime(animation, 0, frames));
    expectVec3(top.transform.position, 0.0, 2.5, 0.0, 1e-12);
    // Frame 18 is t = 0.6, the contact: the sphere of radius 1 touches y = 0, squashed.
    const FrameState ground = evaluateScene(animation, 0, sceneFrameTime(animation, 18, frames));
    EXPECT_NEAR(ground.time, 0.6, 1e-12);
    expectVec3(ground.transform.position, 0.0, 1.0, 0.0, 1e-12);
    EXPECT_LT(ground.transform.squashStretch.stretch, 1.0);
    // Mid-fall, moving fast: stretched along the motion.
    const FrameState falling = evaluateScene(animation, 0, sceneFrameTime(animation, 9, frames));
    EXPECT_GT(falling.transform.squashStretch.stretch, 1.0);
    EXPECT_NEAR(std::abs(falling.transform.squashStretch.axis.y), 1.0, 1e-9);
    EXPECT_LT(falling.transform.velocity.y, 0.0);
    // Falling accelerates ("in"), rising decelerates ("out"); x and z never drift.
    for (uint32_t j = 0; j < frames; ++j) {
        const FrameState state = evaluateScene(animation, 0, sceneFrameTime(animation, j, frames));
        EXPECT_EQ(state.transform.position.x, 0.0);
        EXPECT_EQ(state.transform.position.z, 0.0);
        EXPECT_GE(state.transform.position.y, 1.0 - 1e-12);
        EXPECT_LE(state.transform.position.y, 2.5 + 1e-12);
    }
    const double y1 = evaluateScene(animation, 0, 0.1).transform.position.y;
    const double y2 = evaluateScene(animation, 0, 0.2).transform.position.y;
    EXPECT_LT(2.5 - y1, y1 - y2);  // the second tenth of the fall covers more ground
}

// ---------------------------------------------------------------------------------------------
// Defects: one test each, the message names the file, the JSON location and the problem.

TEST(SceneLoaderError, notValidJson) {
    std::string error;
    EXPECT_FALSE(parse(R"({"mesh": {"neutral": "n.obj"},)", &error));
    EXPECT_EQ(error.rfind(std::string(kFile) + ": not valid JSON: ", 0), 0u) << error;
    EXPECT_NE(error.find("line 1"), std::string::npos) << error;
    EXPECT_EQ(error.find("[json.exception"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(SceneLoaderError, emptyText) {
    std::string error;
    EXPECT_FALSE(parse("", &error));
    EXPECT_EQ(error.rfind(std::string(kFile) + ": not valid JSON: ", 0), 0u) << error;
}

TEST(SceneLoaderError, multiLineJsonErrorStaysOnOneLine) {
    std::string error;
    EXPECT_FALSE(parse("{\n\"mesh\":\n  \"n.obj\"\n  \"loop\"}", &error));
    EXPECT_NE(error.find("line 4"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(SceneLoaderError, topLevelIsNotAnObject) {
    expectError("[1, 2]", "top level", "expected an object");
}

TEST(SceneLoaderError, unknownTopLevelKey) {
    expectError(withMesh(std::string(R"("frame_rte": 24, )") + kTwoKeys), "top level",
                "unknown key 'frame_rte'");
}

TEST(SceneLoaderError, unknownKeyInAKeyframe) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]},
                                          {"t": 1, "pos": [1, 0, 0]}])"),
                "keyframes[1]", "unknown key 'pos'");
}

TEST(SceneLoaderError, duplicateKey) {
    expectError(withMesh(std::string(R"("loop": true, "loop": false, )") + kTwoKeys), "top level",
                "duplicate key 'loop'");
}

TEST(SceneLoaderError, missingMesh) {
    expectError(std::string("{") + kTwoKeys + "}", "top level", "missing key 'mesh'");
}

TEST(SceneLoaderError, meshWithBothObjAndGltf) {
    expectError(
        std::string(R"({"mesh": {"neutral": "n.obj", "gltf": "b.gltf"}, )") + kTwoKeys + "}",
        "mesh", "not both");
}

TEST(SceneLoaderError, missingKeyframesAndWeights) {
    expectError(withMesh(R"("duration": 2)"), "top level",
                "a scene needs \"keyframes\" (at least 2) or \"weights\"");
}

TEST(SceneLoaderError, onlyOneKeyframe) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]}])"), "keyframes",
                "expected at least 2 keyframes, got 1");
}

TEST(SceneLoaderError, keyframeWithoutTime) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]},
                                          {"position": [1, 0, 0]}])"),
                "keyframes[1]", "missing key 't'");
}

TEST(SceneLoaderError, keyframeTimesNotIncreasing) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 1, "position": [1, 0, 0]}, {"t": 1, "position": [2, 0, 0]}])"),
                "keyframes[2].t", "times must increase");
}

TEST(SceneLoaderError, orientationWrongLength) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 1, "position": [1, 0, 0], "orientation": [0, 0, 1]}])"),
                "keyframes[1].orientation", "expected 4 numbers [x, y, z, w]");
}

TEST(SceneLoaderError, zeroOrientation) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 1, "position": [1, 0, 0], "orientation": [0, 0, 0, 0]}])"),
                "keyframes[1].orientation", "a zero-length quaternion is not a rotation");
}

TEST(SceneLoaderError, positionNotNumeric) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, "1", 0]},
        {"t": 1, "position": [1, 0, 0]}])"),
                "keyframes[0].position", "expected 3 numbers [x, y, z]");
}

TEST(SceneLoaderError, timeOfTheWrongType) {
    expectError(withMesh(R"("keyframes": [{"t": "0", "position": [0, 0, 0]},
        {"t": 1, "position": [1, 0, 0]}])"),
                "keyframes[0].t", "expected a number, got the string '0'");
}

TEST(SceneLoaderError, numberOverflowsToInfinity) {
    // JSON has no inf or NaN; 1e999 is the closest a file gets, and it is caught where it is.
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 1, "position": [1e999, 0, 0]}])"),
                "keyframes[1].position[0]", "not a finite number: '1e999'");
}

TEST(SceneLoaderError, coordinateOutOfRange) {
    expectError(withMesh(R"("keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 1, "position": [0, -1e300, 0]}])"),
                "keyframes[1].position[1]", "out of range");
}

TEST(SceneLoaderError, badEaseName) {
    expectError(withMesh(std::string(R"("ease": "bounce", )") + kTwoKeys), "ease",
                "unknown ease 'bounce' (expected linear, in, out, inout, smoothstep or cubic)");
}

TEST(SceneLoaderError, easeListLengthMismatch) {
    expectError(withMesh(R"("ease": ["in"], "keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 1, "position": [1, 0, 0]}, {"t": 2, "position": [2, 0, 0]}])"),
                "ease", "expected 2 eases (one per segment), got 1");
}

TEST(SceneLoaderError, badEaseInAList) {
    expectError(withMesh(R"("ease": ["in", 3], "keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 1, "position": [1, 0, 0]}, {"t": 2, "position": [2, 0, 0]}])"),
                "ease[1]", "expected an ease name");
}

TEST(SceneLoaderError, easeListWithoutKeyframes) {
    expectError(withMesh(R"("ease": ["in"],
        "weights": [{"target": 0, "keyframes": [{"t": 0, "w": 0}, {"t": 1, "w": 1}]}])"),
                "ease", "needs keyframes");
}

TEST(SceneLoaderError, badPathName) {
    expectError(withMesh(std::string(R"("path": "spline", )") + kTwoKeys), "path",
                "unknown path 'spline' (expected linear, catmull-rom or bezier)");
}

TEST(SceneLoaderError, bezierControlsWithoutBezierPath) {
    expectError(
        withMesh(std::string(R"("bezier_controls": [[[0, 0, 0], [1, 0, 0]]], )") + kTwoKeys),
        "bezier_controls", "only used with \"path\": \"bezier\"");
}

TEST(SceneLoaderError, bezierControlsCount) {
    expectError(withMesh(std::string(R"("path": "bezier", "bezier_controls": [], )") + kTwoKeys),
                "bezier_controls", "expected 1 pair (one per segment), got 0");
}

TEST(SceneLoaderError, bezierControlNotAPoint) {
    expectError(withMesh(std::string(R"("path": "bezier", "bezier_controls": [[[0, 0], [1, 0, 0]]],
        )") + kTwoKeys),
                "bezier_controls[0][0]", "expected 3 numbers [x, y, z]");
}

TEST(SceneLoaderError, wrongTypeForABool) {
    expectError(withMesh(std::string(R"("loop": "yes", )") + kTwoKeys), "loop",
                "expected true or false, got the string 'yes'");
}

TEST(SceneLoaderError, constantSpeedIsABool) {
    expectError(withMesh(std::string(R"("constant_speed": 1, )") + kTwoKeys), "constant_speed",
                "expected true or false, got 1");
}

TEST(SceneLoaderError, targetOutOfRange) {
    expectError(withMesh(std::string(R"("weights": [{"target": 3, "keyframes": [{"t": 0, "w": 0}]}],
        )") + kTwoKeys),
                "weights[0].target", "3 is out of range (the mesh has 2 targets)");
}

TEST(SceneLoaderError, targetWhenTheMeshHasNone) {
    expectError(std::string(R"({"mesh": {"neutral": "n.obj"},
        "weights": [{"target": 0, "keyframes": [{"t": 0, "w": 0}]}], )") +
                    kTwoKeys + "}",
                "weights[0].target", "0 is out of range (the mesh has 0 targets)");
}

TEST(SceneLoaderError, negativeTarget) {
    expectError(withMesh(R"("weights": [{"target": -1, "keyframes": [{"t": 0, "w": 0}]}])"),
                "weights[0].target", "-1 is out of range");
}

TEST(SceneLoaderError, fractionalTarget) {
    expectError(withMesh(R"("weights": [{"target": 0.5, "keyframes": [{"t": 0, "w": 0}]}])"),
                "weights[0].target", "expected a target index (a whole number), got 0.5");
}

TEST(SceneLoaderError, duplicateTarget) {
    expectError(withMesh(R"("weights": [{"target": 1, "keyframes": [{"t": 0, "w": 0}]},
                                        {"target": 1, "keyframes": [{"t": 0, "w": 1}]}])"),
                "weights[1].target", "target 1 already has a weight track");
}

TEST(SceneLoaderError, weightNotANumber) {
    expectError(withMesh(R"("weights": [{"target": 0, "keyframes": [{"t": 0, "w": null}]}])"),
                "weights[0].keyframes[0].w", "expected a number, got null");
}

TEST(SceneLoaderError, weightOutOfRange) {
    expectError(withMesh(R"("weights": [{"target": 0, "keyframes": [{"t": 0, "w": 1e4}]}])"),
                "weights[0].keyframes[0].w", "10000 is out of range [-1000, 1000]");
}

TEST(SceneLoaderError, weightTimesNotIncreasing) {
    expectError(withMesh(R"("weights": [{"target": 0,
        "keyframes": [{"t": 1, "w": 0}, {"t": 0.5, "w": 1}]}])"),
                "weights[0].keyframes[1].t", "times must increase (0.5 after 1)");
}

TEST(SceneLoaderError, weightTrackWithoutKeys) {
    expectError(withMesh(R"("weights": [{"target": 0, "keyframes": []}])"), "weights[0].keyframes",
                "expected at least 1 key");
}

TEST(SceneLoaderError, weightEaseListLength) {
    expectError(withMesh(R"("weights": [{"target": 0,
        "keyframes": [{"t": 0, "w": 0}, {"t": 1, "w": 1}], "ease": ["in", "out"]}])"),
                "weights[0].ease", "expected 1 ease (one per segment), got 2");
}

TEST(SceneLoaderError, absoluteMeshPath) {
    expectError(std::string(R"({"mesh": {"neutral": "/etc/passwd"}, )") + kTwoKeys + "}",
                "mesh.neutral",
                "'/etc/passwd' must be a relative path inside the scene file's folder");
}

TEST(SceneLoaderError, dotDotMeshPath) {
    expectError(
        std::string(R"({"mesh": {"neutral": "n.obj", "targets": ["a.obj", "x/../../b.obj"]}, )") +
            kTwoKeys + "}",
        "mesh.targets[1]", "no '..'");
}

TEST(SceneLoaderError, emptyMeshPath) {
    expectError(std::string(R"({"mesh": {"gltf": ""}, )") + kTwoKeys + "}", "mesh.gltf",
                "expected a file name");
}

TEST(SceneLoaderError, negativeDuration) {
    expectError(withMesh(std::string(R"("duration": -1, )") + kTwoKeys), "duration",
                "-1 is out of range: it must be > 0");
}

TEST(SceneLoaderError, frameRateZero) {
    expectError(withMesh(std::string(R"("frame_rate": 0, )") + kTwoKeys), "frame_rate",
                "0 is out of range: it must be > 0 and <= 1000");
}

TEST(SceneLoaderError, frameRateTooHigh) {
    expectError(withMesh(std::string(R"("frame_rate": 1000.5, )") + kTwoKeys), "frame_rate",
                "1000.5 is out of range");
}

TEST(SceneLoaderError, badTimeUnits) {
    expectError(withMesh(std::string(R"("time_units": "frames", )") + kTwoKeys), "time_units",
                "expected \"seconds\" or \"fraction\", got 'frames'");
}

TEST(SceneLoaderError, fractionOutsideZeroToOne) {
    expectError(withMesh(R"("time_units": "fraction", "keyframes": [{"t": 0, "position": [0, 0, 0]},
        {"t": 2, "position": [1, 0, 0]}])"),
                "keyframes[1].t", "2 is out of range [0, 1] (time_units is \"fraction\")");
}

TEST(SceneLoaderError, loopWithLastKeyUnlikeTheFirst) {
    expectError(withMesh(std::string(R"("loop": true, )") + kTwoKeys), "keyframes[1].position",
                "a loop must end where it starts");
}

TEST(SceneLoaderError, loopWithDifferentLastOrientation) {
    expectError(withMesh(R"("loop": true, "keyframes": [
        {"t": 0, "position": [0, 0, 0]}, {"t": 1, "position": [1, 0, 0]},
        {"t": 2, "position": [0, 0, 0], "orientation": [0, 1, 0, 0]}])"),
                "keyframes[2].orientation", "a loop must end as it starts");
}

TEST(SceneLoaderError, loopDurationDiffersFromTheKeyframes) {
    expectError(withMesh(R"("loop": true, "duration": 3, "keyframes": [
        {"t": 0, "position": [0, 0, 0]}, {"t": 1, "position": [1, 0, 0]},
        {"t": 2, "position": [0, 0, 0]}])"),
                "duration", "3 s does not match the keyframes' span of 2 s");
}

TEST(SceneLoaderError, loopInFractionsMustSpanZeroToOne) {
    expectError(withMesh(R"("loop": true, "time_units": "fraction", "keyframes": [
        {"t": 0, "position": [0, 0, 0]}, {"t": 0.5, "position": [1, 0, 0]},
        {"t": 0.9, "position": [0, 0, 0]}])"),
                "keyframes", "must run from t = 0 to t = 1");
}

TEST(SceneLoaderError, loopWeightTrackMustCoverThePeriod) {
    expectError(withMesh(R"("loop": true, "keyframes": [
        {"t": 0, "position": [0, 0, 0]}, {"t": 1, "position": [1, 0, 0]},
        {"t": 2, "position": [0, 0, 0]}],
        "weights": [{"target": 0, "keyframes": [{"t": 0, "w": 0}, {"t": 1, "w": 0}]}])"),
                "weights[0].keyframes", "covers one period, from t = 0 to t = 2");
}

TEST(SceneLoaderError, loopWeightTrackMustEndWhereItStarts) {
    expectError(withMesh(R"("loop": true, "keyframes": [
        {"t": 0, "position": [0, 0, 0]}, {"t": 1, "position": [1, 0, 0]},
        {"t": 2, "position": [0, 0, 0]}],
        "weights": [{"target": 0, "keyframes": [{"t": 0, "w": 0}, {"t": 2, "w": 1}]}])"),
                "weights[0].keyframes[1].w", "must end where it starts");
}

TEST(SceneLoaderError, squashStretchOfTheWrongType) {
    expectError(withMesh(std::string(R"("squash_stretch": "yes", )") + kTwoKeys), "squash_stretch",
                "expected true, false or an object");
}

TEST(SceneLoaderError, maxStretchBelowOne) {
    expectError(withMesh(std::string(R"("squash_stretch": {"max_stretch": 0.5}, )") + kTwoKeys),
                "squash_stretch.max_stretch", "0.5 is out of range [1, 100]");
}

TEST(SceneLoaderError, tooDeeplyNested) {
    std::string json = withMesh(std::string(R"("duration": )") + std::string(40, '[') +
                                std::string(40, ']') + ", " + kTwoKeys);
    // The root and 31 arrays are open when the 32nd array starts.
    std::string location = "duration";
    for (int i = 0; i < 31; ++i) {
        location += "[0]";
    }
    expectError(json, location, "nested more than 32 levels deep");
    // 100,000 levels: the check is iterative and stops at the first level too many.
    json = withMesh(std::string(R"("duration": )") + std::string(100000, '[') +
                    std::string(100000, ']') + ", " + kTwoKeys);
    expectError(json, location, "nested more than 32 levels deep");
}

TEST(SceneLoaderError, tooManyKeyframes) {
    std::string keys;
    for (int i = 0; i <= 100000; ++i) {
        keys += (i == 0 ? "" : ",") + std::string(R"({"t":)") + std::to_string(i) +
                R"(,"position":[0,0,0]})";
    }
    expectError(withMesh(R"("keyframes": [)" + keys + "]"), "keyframes",
                "100001 keyframes, over the limit of 100000");
}

TEST(SceneLoaderError, oversizeFile) {
    testing::TempDir dir;
    const std::filesystem::path file = dir / "huge.json";
    { std::ofstream out(file); }
    // Sparse: 16 MiB + 1 of zeros costs no disk and is never read.
    std::filesystem::resize_file(file, (uintmax_t{16} << 20) + 1);
    std::string error;
    EXPECT_FALSE(loadScene(file, &error));
    EXPECT_EQ(error.rfind(file.string() + ": ", 0), 0u) << error;
    EXPECT_NE(error.find("the file is 16777217 bytes, over the limit of 16777216"),
              std::string::npos)
        << error;
}

TEST(SceneLoaderError, missingFile) {
    testing::TempDir dir;
    const std::filesystem::path file = dir / "nothing.json";
    std::string error;
    EXPECT_FALSE(loadScene(file, &error));
    EXPECT_EQ(error.rfind(file.string() + ": cannot open", 0), 0u) << error;
}

TEST(SceneLoaderError, nullErrorPointerIsAllowed) {
    EXPECT_FALSE(parseScene("{", kFile, nullptr));
    EXPECT_FALSE(parseScene(withMesh("\"loop\": 1"), kFile, nullptr));
}

}  // namespace
}  // namespace morph::io
