// glTF and GLB input: the asset is posed by core's evaluateAsset (the chosen animation, weight
// precedence, node hierarchy), and every triangle primitive of the chosen scene is one instance,
// drawn with its node's world matrix and its mesh's weights.
#include <algorithm>
#include <cassert>
#include <charconv>
#include <cstdio>

#include "app/exit_status.h"
#include "app/morph_source.h"
#include "core/asset.h"
#include "io/gltf_loader.h"

namespace morph::app {

namespace {

// "'walk', 'run', animation 2": the names --animation takes, as info lists them.
std::string animationList(const Asset& asset) {
    std::string list;
    for (size_t a = 0; a < asset.animations.size(); ++a) {
        const std::string& name = asset.animations[a].name;
        list += (a == 0 ? "" : ", ") +
                (name.empty() ? "animation " + std::to_string(a) : "'" + name + "'");
    }
    return list;
}

// Resolves --animation N|NAME|all; empty picks the first animation (what viewers play), or none.
// A file's own animation named "all" is chosen by that name, as before the keyword existed.
bool resolveAnimation(const Asset& asset, const std::string& path, const std::string& spec,
                      int* index) {
    if (spec.empty()) {
        *index = asset.animations.empty() ? -1 : 0;
        return true;
    }
    int number = 0;
    const auto [ptr, ec] = std::from_chars(spec.data(), spec.data() + spec.size(), number);
    if (ec == std::errc() && ptr == spec.data() + spec.size()) {
        if (number < 0 || static_cast<size_t>(number) >= asset.animations.size()) {
            printError(path + ": --animation " + spec + " is out of range (the asset has " +
                       std::to_string(asset.animations.size()) + " animations)");
            return false;
        }
        *index = number;
        return true;
    }
    for (size_t i = 0; i < asset.animations.size(); ++i) {
        if (asset.animations[i].name == spec) {
            *index = static_cast<int>(i);
            return true;
        }
    }
    if (spec == kAllAnimationsName) {
        if (asset.animations.empty()) {
            printError(path + ": --animation all: the glTF asset has no animations");
            return false;
        }
        *index = kAllAnimations;
        return true;
    }
    if (asset.animations.empty()) {
        printError(path + ": no animation named '" + spec + "': the glTF asset has no animations");
        return false;
    }
    printError(path + ": no animation named '" + spec + "'; the asset has " +
               std::to_string(asset.animations.size()) + ": " + animationList(asset) +
               " (give a name, an index 0.." + std::to_string(asset.animations.size() - 1) +
               ", or all)");
    return false;
}

std::string sanitizedName(const std::string& name, const std::string& fallback) {
    std::string out = name.empty() ? fallback : name;
    for (char& c : out) {
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
            c = '_';
        }
    }
    return out;
}

const char* interpolationName(Interpolation interpolation) {
    switch (interpolation) {
        case Interpolation::Step:
            return "STEP";
        case Interpolation::Linear:
            return "LINEAR";
        case Interpolation::CubicSpline:
            return "CUBICSPLINE";
    }
    return "?";
}

const char* pathName(AnimationPath path) {
    switch (path) {
        case AnimationPath::Translation:
            return "translation";
        case AnimationPath::Rotation:
            return "rotation";
        case AnimationPath::Scale:
            return "scale";
        case AnimationPath::Weights:
            return "weights";
    }
    return "?";
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
    std::string out;
    for (size_t i = 0; i < items.size(); ++i) {
        out += (i ? separator : "") + items[i];
    }
    return out;
}

// ", skinned: 8 influences per vertex (JOINTS_0, JOINTS_1), joints up to 18 weighted".
std::string skinnedNote(const SkinInfluences& influences) {
    if (influences.empty()) {
        return "";
    }
    std::vector<std::string> sets;
    for (uint32_t s = 0; s < influences.influencesPerVertex / 4; ++s) {
        sets.push_back("JOINTS_" + std::to_string(s));
    }
    return ", skinned: " + std::to_string(influences.influencesPerVertex) +
           " influences per vertex (" + joined(sets, ", ") + "), joints up to " +
           std::to_string(influences.largestJoint) + " weighted";
}

std::string formatted(const char* format, double a, double b, double c) {
    char text[160];
    std::snprintf(text, sizeof(text), format, a, b, c);
    return text;
}

class GltfSource final : public MorphSource {
public:
    GltfSource(const std::string& path, Asset asset, AssetPose pose, std::vector<DrawItem> items,
               int cameraIndex)
        : MorphSource(InputKind::Gltf, path),
          mAsset(std::move(asset)),
          mPose(std::move(pose)),
          mItems(std::move(items)),
          mCameraIndex(cameraIndex) {
        if (cameraIndex >= 0) {
            mFileCamera = mAsset.cameras[static_cast<size_t>(cameraIndex)];
        }
        for (const DrawItem& item : mItems) {
            mSkinned = mSkinned || item.skin >= 0;
            mInstances.push_back(&meshOf(item));
            mInstanceJointCounts.push_back(
                item.skin >= 0 ? static_cast<uint32_t>(
                                     mAsset.skins[static_cast<size_t>(item.skin)].joints.size())
                               : 0);
            const AssetNode& node = mAsset.nodes[item.node];
            const AssetMesh& mesh = mAsset.meshes[item.mesh];
            mMeshLabels.push_back(meshLabel(mesh, item.mesh));
            mInstanceNames.push_back(sanitizedName(node.name, "node" + std::to_string(item.node)) +
                                     "." +
                                     sanitizedName(mesh.name, "mesh" + std::to_string(item.mesh)) +
                                     "." + std::to_string(item.primitive));
        }
        if (!mItems.empty()) {
            mTargetNames = mAsset.meshes[mItems.front().mesh].targetNames;
        }
        for (size_t a = 0; a < mAsset.animations.size(); ++a) {
            const std::string& name = mAsset.animations[a].name;
            mAnimationNames.push_back(name.empty() ? "animation " + std::to_string(a) : name);
        }
        mAnimationIndex = mPose.animation;
        if (mPose.animation != -1) {
            const AnimationRange range = animationRange(mAsset, mPose.animation);
            mStartTime = range.start;
            mDuration = range.end - range.start;
        }
        mLoop = mPose.loop;
        finishInstances();
    }

    std::vector<std::string> describeLines() const override;

protected:
    FrameInput evaluate(double t) const override {
        AssetPose pose = mPose;
        pose.time = t;
        std::string error;
        std::vector<CameraItem> cameras;
        FrameInput input;
        const std::optional<std::vector<DrawItem>> items =
            evaluateAsset(mAsset, pose, &error, mCameraIndex >= 0 ? &cameras : nullptr,
                          mSkinned ? &input.skinJoints : nullptr);
        // openGltfSource evaluated this pose once already; only the time differs, and no check
        // of evaluateAsset depends on the time.
        assert(items && items->size() == mItems.size());
        input.time = t;
        // The first node that carries the camera, in draw order; openGltf checked there is one.
        for (const CameraItem& item : cameras) {
            if (item.camera == mCameraIndex) {
                input.cameraWorld = item.world;
                break;
            }
        }
        for (const DrawItem& item : *items) {
            input.weights.push_back(item.weights);
            // §3.7.3: only the joint transforms move a skinned mesh, not its node's.
            input.models.push_back(item.skin >= 0 ? glm::mat4(1.0f) : glm::mat4(item.world));
            if (mSkinned) {
                input.instanceSkins.push_back(item.skin);
            }
        }
        return input;
    }

private:
    const MorphMesh& meshOf(const DrawItem& item) const {
        return mAsset.meshes[item.mesh].primitives[item.primitive].mesh;
    }

    Asset mAsset;
    AssetPose mPose;
    std::vector<DrawItem> mItems;  // at the first evaluation; the list is the same at any time
    int mCameraIndex = -1;         // --gltf-camera
    bool mSkinned = false;         // some instance is moved by a skin
};

std::vector<std::string> GltfSource::describeLines() const {
    const Asset& asset = mAsset;
    std::vector<std::string> lines;
    lines.push_back("kind: " + std::string(describe(kind())));
    lines.push_back("extensions used: " +
                    (asset.extensionsUsed.empty() ? "none" : joined(asset.extensionsUsed, ", ")));
    lines.push_back("extensions required: " + (asset.extensionsRequired.empty()
                                                   ? "none"
                                                   : joined(asset.extensionsRequired, ", ")));
    for (size_t s = 0; s < asset.scenes.size(); ++s) {
        std::vector<std::string> roots;
        for (int root : asset.scenes[s]) {
            roots.push_back(std::to_string(root));
        }
        lines.push_back("scene " + std::to_string(s) +
                        (static_cast<int>(s) == asset.defaultScene ? " (default)" : "") +
                        ": root nodes " + joined(roots, ", "));
    }
    lines.push_back("nodes: " + std::to_string(asset.nodes.size()));
    for (size_t n = 0; n < asset.nodes.size(); ++n) {
        const AssetNode& node = asset.nodes[n];
        if (!node.name.empty() || node.mesh >= 0) {
            lines.push_back("  node " + std::to_string(n) + " '" + node.name + "'" +
                            (node.mesh >= 0 ? ": mesh " + std::to_string(node.mesh) : "") +
                            (node.skin >= 0 ? ", skin " + std::to_string(node.skin) : ""));
        }
    }
    for (size_t s = 0; s < asset.skins.size(); ++s) {
        const AssetSkin& skin = asset.skins[s];
        std::vector<std::string> joints;
        for (const int joint : skin.joints) {
            joints.push_back(std::to_string(joint));
        }
        lines.push_back("skin " + std::to_string(s) + " '" + skin.name +
                        "': " + std::to_string(skin.joints.size()) + " joint(s), nodes " +
                        joined(joints, ", ") +
                        (skin.skeleton >= 0 ? "; skeleton node " + std::to_string(skin.skeleton)
                                            : std::string()));
    }
    for (size_t m = 0; m < asset.meshes.size(); ++m) {
        const AssetMesh& mesh = asset.meshes[m];
        lines.push_back("mesh " + std::to_string(m) + " '" + mesh.name +
                        "': " + std::to_string(mesh.primitives.size()) + " primitive(s), " +
                        std::to_string(mesh.targetCount) + " target(s)");
        for (uint32_t k = 0; k < mesh.targetCount; ++k) {
            const std::string name =
                k < mesh.targetNames.size() ? mesh.targetNames[k] : std::string("(unnamed)");
            const std::string weight =
                k < mesh.weights.size() ? std::to_string(mesh.weights[k]) : std::string("0");
            lines.push_back("  target " + std::to_string(k) + " '" + name + "' (mesh weight " +
                            weight + ")");
        }
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const AssetPrimitive& primitive = mesh.primitives[p];
            const SkinInfluences& influences = primitive.mesh.skin;
            lines.push_back("  primitive " + std::to_string(p) + ": " +
                            std::to_string(primitive.mesh.vertexCount()) + " vertices, " +
                            std::to_string(primitive.mesh.triangleIndices.size() / 3) +
                            " triangles" + (primitive.flatNormals ? ", generated normals" : "") +
                            skinnedNote(influences));
            for (size_t k = 0; k < primitive.movedAttributes.size(); ++k) {
                lines.push_back("    target " + std::to_string(k) + " moves " +
                                (primitive.movedAttributes[k].empty()
                                     ? std::string("nothing")
                                     : joined(primitive.movedAttributes[k], ", ")));
            }
        }
    }
    for (size_t c = 0; c < asset.cameras.size(); ++c) {
        const AssetCamera& camera = asset.cameras[c];
        lines.push_back("camera " + std::to_string(c) + " '" + camera.name + "': " +
                        (camera.orthographic
                             ? formatted("orthographic, xmag %.6g, ymag %.6g, znear %.6g",
                                         camera.xmag, camera.ymag, camera.znear) +
                                   formatted(", zfar %.6g", *camera.zfar, 0.0, 0.0)
                             : formatted("perspective, yfov %.6g rad, znear %.6g", camera.yfov,
                                         camera.znear, 0.0) +
                                   (camera.zfar ? formatted(", zfar %.6g", *camera.zfar, 0.0, 0.0)
                                                : std::string(", no zfar (infinite)"))) +
                        " (render --gltf-camera " + std::to_string(c) + ")");
    }
    for (size_t a = 0; a < asset.animations.size(); ++a) {
        const AssetAnimation& animation = asset.animations[a];
        lines.push_back("animation " + std::to_string(a) + " '" + animation.name + "': " +
                        formatted("%.6g s to %.6g s (%.6g s), ", animation.startTime(),
                                  animation.endTime(),
                                  animation.endTime() - animation.startTime()) +
                        std::to_string(animation.channels.size()) + " channel(s)" +
                        (static_cast<int>(a) == mPose.animation || mPose.animation == kAllAnimations
                             ? " (selected)"
                             : ""));
        for (const AnimationChannel& channel : animation.channels) {
            const AnimationSampler& sampler = animation.samplers[channel.sampler];
            lines.push_back("  node " + std::to_string(channel.node) + " " +
                            pathName(channel.path) + ", " +
                            interpolationName(sampler.interpolation) + ", " +
                            std::to_string(sampler.input.size()) + " keys");
        }
    }
    for (const std::string& warning : asset.warnings) {
        lines.push_back("warning: " + warning);
    }
    return lines;
}

// --gltf-camera N names one of the file's cameras that a node of the chosen scene carries.
bool checkCamera(const Asset& asset, const SourceArgs& args, std::span<const CameraItem> placed) {
    const std::string option = "--gltf-camera " + std::to_string(args.gltfCamera);
    if (asset.cameras.empty()) {
        printError(args.path + ": " + option + ": the glTF asset has no cameras");
        return false;
    }
    if (static_cast<size_t>(args.gltfCamera) >= asset.cameras.size()) {
        printError(args.path + ": " + option + " is out of range (the asset has " +
                   std::to_string(asset.cameras.size()) + " camera(s), 0.." +
                   std::to_string(asset.cameras.size() - 1) + ")");
        return false;
    }
    if (std::none_of(placed.begin(), placed.end(),
                     [&](const CameraItem& item) { return item.camera == args.gltfCamera; })) {
        printError(args.path + ": " + option + ": no node of the scene carries that camera");
        return false;
    }
    return true;
}

// Loads the asset and evaluates the pose once, which checks the scene and the animation.
std::unique_ptr<MorphSource> openGltf(const SourceArgs& args, bool withAnimation) {
    std::string error;
    std::optional<Asset> asset = io::loadGltf(args.path, &error, args.limits.gltf);
    if (!asset) {
        printError(withKindFound(args.path, error));
        return nullptr;
    }
    for (const std::string& warning : asset->warnings) {
        std::fprintf(stderr, "vkmorph: warning: %s: %s\n", args.path.c_str(), warning.c_str());
    }
    AssetPose pose;
    pose.scene = args.gltfScene;
    pose.loop = args.loop;
    if (withAnimation && !resolveAnimation(*asset, args.path, args.animation, &pose.animation)) {
        return nullptr;
    }
    pose.time = animationRange(*asset, pose.animation).start;
    std::vector<CameraItem> cameras;
    std::optional<std::vector<DrawItem>> items = evaluateAsset(*asset, pose, &error, &cameras);
    if (!items) {
        printError(args.path + ": " + error);
        return nullptr;
    }
    if (args.gltfCamera >= 0 && !checkCamera(*asset, args, cameras)) {
        return nullptr;
    }
    return std::make_unique<GltfSource>(args.path, std::move(*asset), std::move(pose),
                                        std::move(*items), args.gltfCamera);
}

}  // namespace

std::unique_ptr<MorphSource> openGltfSource(const SourceArgs& args) {
    return openGltf(args, true);
}

std::unique_ptr<MorphSource> openGltfMeshSource(const std::string& path,
                                                const InputLimits& limits) {
    SourceArgs args;
    args.path = path;
    args.limits = limits;
    return openGltf(args, false);
}

}  // namespace morph::app
