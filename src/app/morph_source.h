// The one input model every command is written against. Whatever the user names (OBJ poses, a
// scene file, a glTF or GLB asset), it becomes a MorphSource: the meshes to upload, the
// instances drawn each frame, the time range and whether it loops, and frameAt(t), which gives
// every instance its weights and model matrix at time t. `render`, `export`, `plan` and `info`
// only ever see this type, so an option means the same thing for every input kind, and one that
// does not apply is rejected here, once, with the kind named.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "core/animation.h"
#include "core/asset.h"
#include "core/camera.h"
#include "core/mesh.h"
#include "core/morph.h"
#include "io/input_limits.h"

namespace morph::app {

using io::InputLimits;

enum class InputKind { Obj, Scene, Gltf };

// --animation all: every animation of a glTF asset at once (core/asset.h, kAllAnimations).
inline constexpr const char* kAllAnimationsName = "all";

// "OBJ pose set", "scene file", "glTF asset": how messages name a kind.
const char* describe(InputKind kind);

// The kind of the file at `path`, by content: the GLB magic, or JSON with a top-level "asset"
// object, is glTF; other JSON is a scene; anything else is OBJ text. Where the content decides
// nothing (an unreadable, empty or malformed file), the extension does (.gltf/.glb, .json), so
// the loader that reports the problem is the one the user meant.
InputKind detectInputKind(const std::string& path);

// Where the content decided a kind that the file's name does not say (JSON named .obj, a glTF
// named .bin, OBJ text named .json), the words for messages: "read by content as a scene file:
// the content is JSON", or, where the name decided against the content, "read as a scene file
// by its name, but the content is text, not JSON"; empty where name and content agree or the
// content decides nothing.
std::string kindFoundNote(const std::string& path);

// A loader's error about `path`, with kindFoundNote after the path where there is one:
// "x.obj (read by content as a scene file: the content is JSON): not valid JSON: ...".
std::string withKindFound(const std::string& path, const std::string& error);

// Beyond this a render is a soak test, not an animation; it keeps a typo from running for days.
inline constexpr uint32_t kMaxFrames = 100000;

// What the command line says about the input and its timing, for every command alike. Which of
// these apply depends on the kind (see openSource); the command decides between --time and
// --frames.
struct SourceArgs {
    std::string path;                           // the input file
    std::vector<std::string> targetPaths;       // --target POSE.obj (OBJ)
    int gltfScene = -1;                         // --scene N (glTF); -1: the asset's default
    std::string animation;                      // --animation N|NAME (glTF); empty: the first
    bool loop = false;                          // --loop (glTF): wrap time instead of clamping
    std::optional<std::vector<float>> weights;  // --weights: every instance, every frame
    bool pingPong = false;                      // --ping-pong (OBJ): 0 -> 1 -> 0 per period
    std::optional<double> periodSeconds;        // --period (OBJ); default 2
    std::optional<double> time;                 // --time T
    std::optional<uint32_t> frameCount;         // --frames N
    UpAxis up = UpAxis::PositiveY;              // --up (render): turns every frame to Y-up
    int gltfCamera = -1;                        // --gltf-camera N (glTF); -1: a framed camera
    InputLimits limits;
};

// How `render` places its camera (--camera, --look-at, --fov). Without --look-at the camera
// orbits the drawn bounds at yaw and pitch; without a distance it is fitted to what is drawn.
struct ViewArgs {
    double yawDegrees = kDefaultYawDegrees;
    double pitchDegrees = kDefaultPitchDegrees;
    std::optional<float> distance;
    std::optional<std::pair<glm::dvec3, glm::dvec3>> lookAt;  // eye, target
    float fovDegrees = kDefaultFovDegrees;
};

// What one frame draws: per instance, its weights and its object -> world transform, and for
// skinned instances (glTF skins, core/skin.h) the joint matrices that move them after the morph.
struct FrameInput {
    double time = 0.0;
    std::vector<std::vector<float>> weights;
    // A skinned instance's model holds only what comes after the skin (--up, a scene's
    // keyframes): its joints already place it in the glTF world, and the spec leaves its node's
    // own transform out.
    std::vector<glm::mat4> models;
    // Every skin's joint matrices at this time (core/asset.h, evaluateAsset), and per instance
    // the skin that moves it, or -1; both empty for inputs without skins.
    std::vector<std::vector<glm::mat4>> skinJoints;
    std::vector<int> instanceSkins;
    // Instance i's joint matrices; empty when no skin moves it.
    std::span<const glm::mat4> jointsOf(size_t instance) const {
        if (instance >= instanceSkins.size() || instanceSkins[instance] < 0) {
            return {};
        }
        return skinJoints[static_cast<size_t>(instanceSkins[instance])];
    }
    // The keyframe state behind instance 0's transform where the input has keyframes (scenes):
    // the eased fraction, the path's velocity and the squash and stretch, for `plan`.
    std::optional<TransformSample> motion;
    // With --gltf-camera: the camera node's world matrix at this time (--up applied), from the
    // same evaluation as the instances, so an animated camera node is followed frame by frame.
    std::optional<glm::dmat4> cameraWorld;
};

class MorphSource {
public:
    virtual ~MorphSource() = default;
    MorphSource(const MorphSource&) = delete;
    MorphSource& operator=(const MorphSource&) = delete;

    InputKind kind() const { return mKind; }
    const std::string& path() const { return mPath; }

    // The mesh of each drawn instance, in draw order; instances may share a mesh (glTF nodes
    // that use one mesh), which the renderer uploads once. The source owns the meshes.
    std::span<const MorphMesh* const> instances() const { return mInstances; }
    // Per instance, a name for export groups ("node.mesh.primitive"); empty when the input is
    // one anonymous mesh (OBJ poses, scenes on OBJ), which is exported without groups.
    const std::vector<std::string>& instanceNames() const { return mInstanceNames; }
    // Per instance, how many joint matrices the skin that moves it has; 0 for an instance no
    // skin moves (every instance of an input without skins).
    const std::vector<uint32_t>& instanceJointCounts() const { return mInstanceJointCounts; }
    // Names of the targets where the input has them (OBJ file names, glTF targetNames).
    const std::vector<std::string>& targetNames() const { return mTargetNames; }
    // The animations the input offers to choose from (glTF: each by name, or "animation N"
    // where it has none), and the index of the one that plays (-1: none; kAllAnimations: every
    // one, --animation all); empty for the kinds that have one timeline.
    const std::vector<std::string>& animationNames() const { return mAnimationNames; }
    int animationIndex() const { return mAnimationIndex; }

    // The time range: an animation covers [start, start + duration]; a loop repeats it.
    bool animated() const { return mDuration > 0.0; }
    double startTime() const { return mStartTime; }
    double duration() const { return mDuration; }
    bool loops() const { return mLoop; }
    // The rate the input declares for playback (a scene's frame_rate); nullopt where it has none.
    std::optional<double> frameRate() const { return mFrameRate; }
    // Frame j of frameCount over the range (core/timing.h's sequenceFrameTime), and all of them.
    double frameTime(uint32_t frame, uint32_t frameCount) const;
    std::vector<double> frameTimes(uint32_t frameCount) const;

    // --up: every frame's models are turned by upAxisRotation (core/camera.h).
    void setUpAxis(UpAxis up) { mUpRotation = upAxisRotation(up); }
    // --weights: every morphed instance takes these weights at every frame, above whatever the
    // input says (openSource checked them against every morphed mesh).
    void setWeightsOverride(std::optional<std::vector<float>> weights) {
        mWeightsOverride = std::move(weights);
    }
    // Per instance, how messages name its mesh where the input names meshes (glTF: 'face', or
    // the mesh's index); empty for the kinds that have one anonymous mesh.
    const std::vector<std::string>& meshLabels() const { return mMeshLabels; }

    // Every instance's weights and model matrix at time t, with --weights and --up applied.
    FrameInput frameAt(double t) const;

    // The one camera of a render, for every input kind: the glTF camera of --gltf-camera (its
    // node at the first of `times`; frameCamera follows it per frame), else a camera placed by
    // `view` that sees every morphed vertex of every instance at each of `times` (the frames that
    // are drawn), computed once. Framed (no --look-at, no distance), it fits those points exactly
    // (core/camera.h, fitPerspective) for the image's aspect ratio, whatever the weights.
    Camera viewCamera(const ViewArgs& view, std::span<const double> times, float aspectRatio) const;
    // The --gltf-camera as placed at `input`'s time (its node may be animated), for an image of
    // `aspectRatio`; nullopt without --gltf-camera.
    std::optional<Camera> frameCamera(const FrameInput& input, float aspectRatio) const;

    // The largest object-space displacement |p_morphed - p_neutral| of any vertex of any
    // instance at any of `times`: the top of the weights view's colour map
    // (render::Shading::Weights), fixed for a whole animation. For a skinned instance both are
    // skinned first (|S p_morphed - S p_neutral|), as the shaders draw it.
    float largestDisplacement(std::span<const double> times) const;

    // Whether every instance of the frame at each time stays finite in float32 on every path
    // (core/morph.h, morphStaysFinite): finite inputs can still overflow, e.g. weights of 1000 on
    // deltas of 1e36, or a node translation of 3e38 under a parent scaled by 10. The bound uses
    // each mesh's largest magnitudes (computed once), so the check costs O(K) per instance; only
    // a frame near the limit walks its vertices. On failure prints one error line naming the time
    // and the instance, and returns false (an input error, exit 2).
    bool framesStayFinite(std::span<const double> times) const;

    // A human-readable description of the input for `info`, one line per fact.
    virtual std::vector<std::string> describeLines() const = 0;

protected:
    MorphSource(InputKind kind, std::string path) : mKind(kind), mPath(std::move(path)) {}
    // Weights and transforms at t, before --weights is applied.
    virtual FrameInput evaluate(double t) const = 0;
    // Called once after the instances are set: caches each mesh's largest magnitudes.
    void finishInstances();
    // The --gltf-camera (glTF sources only; the source checked the index when it opened);
    // evaluate() sets FrameInput::cameraWorld where it is set.
    std::optional<AssetCamera> mFileCamera;

    std::vector<const MorphMesh*> mInstances;
    std::vector<uint32_t> mInstanceJointCounts;  // filled by finishInstances where left empty
    std::vector<std::string> mInstanceNames;
    std::vector<std::string> mMeshLabels;
    std::vector<std::string> mTargetNames;
    std::vector<std::string> mAnimationNames;
    int mAnimationIndex = -1;
    double mStartTime = 0.0;
    double mDuration = 0.0;
    bool mLoop = false;
    std::optional<double> mFrameRate;
    glm::mat4 mUpRotation{1.0f};

private:
    // visit(instance, model, morphed and skinned vertices, its joint matrices) for every instance
    // (only the skinned ones with `skinnedOnly`) at each of `times`, in order.
    using MorphedInstanceVisitor = std::function<void(
        size_t, const glm::mat4&, std::span<const Vertex>, std::span<const glm::mat4>)>;
    void forEachMorphedInstance(std::span<const double> times, const MorphedInstanceVisitor& visit,
                                bool skinnedOnly = false) const;
    // Whether a skin moves instance i after its morph: its node has a skin and its mesh JOINTS_0.
    bool isSkinnedInstance(size_t i) const {
        return i < mInstanceJointCounts.size() && mInstanceJointCounts[i] > 0 &&
               !mInstances[i]->skin.empty();
    }

    InputKind mKind;
    std::string mPath;
    std::vector<std::shared_ptr<const MorphMagnitudes>> mMagnitudes;  // per instance
    std::optional<std::vector<float>> mWeightsOverride;
};

// Loads the input named by args.path, detected by content, and checks every option against the
// kind: one that does not apply is a usage error naming the kind, and --weights must give one
// weight per target. On failure prints one error line and returns nullptr (always exit 2).
std::unique_ptr<MorphSource> openSource(const SourceArgs& args);

// The builders openSource picks from, one per kind (src/app/*_source.cpp).
std::unique_ptr<MorphSource> openObjSource(const SourceArgs& args);
std::unique_ptr<MorphSource> openSceneSource(const SourceArgs& args);
std::unique_ptr<MorphSource> openGltfSource(const SourceArgs& args);
// A glTF file as a scene's mesh: its default scene at rest (no animation of its own), which the
// scene then moves and morphs.
std::unique_ptr<MorphSource> openGltfMeshSource(const std::string& path, const InputLimits& limits);

}  // namespace morph::app
