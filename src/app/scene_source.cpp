// Scene files (docs/SCENES.md): one body moved by a keyframe track and morphed by weight tracks.
// The body is itself an input, OBJ poses or a glTF asset at rest, so a scene composes: each of the
// body's instances is drawn with the scene's model matrix times its own rest transform, and with
// the scene's weights at time t.
#include <algorithm>
#include <cstdio>

#include "app/exit_status.h"
#include "app/morph_source.h"
#include "core/scene.h"
#include "io/scene_loader.h"

namespace morph::app {

namespace {

class SceneSource final : public MorphSource {
public:
    SceneSource(const std::string& path, io::SceneFile scene, std::unique_ptr<MorphSource> body)
        : MorphSource(InputKind::Scene, path), mScene(std::move(scene)), mBody(std::move(body)) {
        const std::span<const MorphMesh* const> bodyInstances = mBody->instances();
        mInstances.assign(bodyInstances.begin(), bodyInstances.end());
        mInstanceNames = mBody->instanceNames();
        mTargetNames = mBody->targetNames();
        for (const MorphMesh* mesh : mInstances) {
            mMaxTargetCount = std::max(mMaxTargetCount, mesh->targetCount());
        }
        mRest = mBody->frameAt(mBody->startTime());
        const SceneAnimation& animation = mScene.animation;
        mStartTime = sceneStartTime(animation);
        mDuration = animation.duration;
        mLoop = animation.loop;
        mFrameRate = animation.frameRate;
        finishInstances();
    }

    std::vector<std::string> describeLines() const override {
        const SceneAnimation& animation = mScene.animation;
        std::vector<std::string> lines;
        lines.push_back("kind: " + std::string(describe(kind())));
        lines.push_back(
            "mesh: " + (mScene.gltfPath.empty() ? mScene.neutralPath : mScene.gltfPath) + " (" +
            describe(mBody->kind()) + ")");
        char text[160];
        std::snprintf(text, sizeof(text), "timing: %.6g s from %.6g s at %.6g frames/s, %s",
                      animation.duration, mStartTime, animation.frameRate,
                      animation.loop ? "looping" : "open");
        lines.push_back(text);
        lines.push_back(
            std::string("transform track: ") +
            (animation.transform ? "keyframes" : "none (the body stays at the origin)"));
        size_t tracks = 0;
        for (const std::optional<WeightTrack>& track : animation.weights) {
            tracks += track.has_value() ? 1 : 0;
        }
        lines.push_back("weight tracks: " + std::to_string(tracks));
        for (const std::string& line : mBody->describeLines()) {
            if (line.rfind("kind: ", 0) != 0 && line.rfind("timing: ", 0) != 0) {
                lines.push_back(line);
            }
        }
        return lines;
    }

protected:
    FrameInput evaluate(double t) const override {
        // The first K weights do not depend on how many targets are asked for, so one
        // evaluation serves every instance; each takes as many as its mesh has.
        const FrameState state = evaluateScene(mScene.animation, mMaxTargetCount, t);
        const glm::mat4 model(state.model);
        FrameInput input;
        input.time = t;
        input.motion = state.transform;
        for (size_t i = 0; i < mInstances.size(); ++i) {
            const uint32_t targetCount = mInstances[i]->targetCount();
            input.weights.emplace_back(state.weights.begin(), state.weights.begin() + targetCount);
            input.models.push_back(model * mRest.models[i]);
        }
        return input;
    }

private:
    io::SceneFile mScene;
    std::unique_ptr<MorphSource> mBody;  // owns the meshes mInstances points to
    FrameInput mRest;                    // the body's own instances at rest
    uint32_t mMaxTargetCount = 0;
};

}  // namespace

std::unique_ptr<MorphSource> openSceneSource(const SourceArgs& args) {
    std::string error;
    std::optional<io::SceneFile> scene = io::loadScene(args.path, &error);
    if (!scene) {
        printError(withKindFound(args.path, error));
        return nullptr;
    }
    std::unique_ptr<MorphSource> body;
    if (!scene->gltfPath.empty()) {
        body = openGltfMeshSource(scene->gltfPath, args.limits);
    } else {
        SourceArgs objArgs;
        objArgs.path = scene->neutralPath;
        objArgs.targetPaths = scene->targetPaths;
        objArgs.limits = args.limits;
        body = openObjSource(objArgs);
    }
    if (!body) {
        return nullptr;
    }
    // A scene's weight track may name a target only where the mesh has one (the scene loader
    // cannot know a glTF file's target count, so this is checked here, against the file).
    uint32_t maxTargetCount = 0;
    for (const MorphMesh* mesh : body->instances()) {
        maxTargetCount = std::max(maxTargetCount, mesh->targetCount());
    }
    const std::vector<std::optional<WeightTrack>>& tracks = scene->animation.weights;
    for (size_t k = maxTargetCount; k < tracks.size(); ++k) {
        if (tracks[k]) {
            printError(args.path + ": weights: a track for target " + std::to_string(k) +
                       ", but the mesh " + scene->gltfPath + " has " +
                       std::to_string(maxTargetCount) + " target(s)");
            return nullptr;
        }
    }
    return std::make_unique<SceneSource>(args.path, std::move(*scene), std::move(body));
}

}  // namespace morph::app
