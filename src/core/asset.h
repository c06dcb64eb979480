// A glTF 2.0 asset after loading (io/gltf_loader.h): node hierarchy, morphable meshes and
// animations in plain Vulkan-free types, with every accessor already decoded to floats
// (normalized and quantized integers converted, sparse substitutions applied). The evaluation
// below turns it into draw items: which primitive, with which world transform and weights.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/mesh.h"

namespace morph {

struct AssetPrimitive {
    // Positions, normals (flat normals when the file has none), triangles (strips and fans
    // converted), and POSITION/NORMAL deltas per target (zero where a target lacks one).
    // Its extras hold TANGENT, TEXCOORD_n and COLOR_n where targets move them, and TEXCOORD_0
    // and COLOR_0 whenever the primitive has them (export writes them, the shaders read them).
    MorphMesh mesh;
    // Per target: which attributes it moves ("POSITION", "NORMAL", "TANGENT", ...), for `info`.
    std::vector<std::vector<std::string>> movedAttributes;
    bool flatNormals = false;  // normals were generated (NORMAL missing)
};

struct AssetMesh {
    std::string name;
    std::vector<AssetPrimitive> primitives;
    std::vector<float> weights;            // mesh.weights (empty = none given)
    std::vector<std::string> targetNames;  // mesh.extras.targetNames (empty = none given)
    uint32_t targetCount = 0;              // the same for every primitive (checked at load)
};

struct AssetNode {
    std::string name;
    // Local transform: `matrix` when hasMatrix, else translation · rotation · scale.
    bool hasMatrix = false;
    glm::dmat4 matrix{1.0};
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
    int mesh = -1;
    int camera = -1;  // an index into Asset::cameras, or -1
    std::vector<int> children;
    std::vector<float> weights;  // node.weights (empty = none given)
    int skin = -1;               // an index into Asset::skins, or -1
};

// A skin (§3.7.3): the nodes that are its joints, in the order JOINTS_n indexes them, and one
// inverse bind matrix per joint (identity where the file gives none).
struct AssetSkin {
    std::string name;
    std::vector<int> joints;
    std::vector<glm::dmat4> inverseBindMatrices;
    int skeleton = -1;  // the file's `skeleton` (informative: joint matrices do not depend on it)
};

enum class Interpolation { Step, Linear, CubicSpline };
enum class AnimationPath { Translation, Rotation, Scale, Weights };

struct AnimationSampler {
    Interpolation interpolation = Interpolation::Linear;
    std::vector<float> input;  // key times, strictly increasing (checked at load)
    // Decoded outputs, `components` floats per element. CUBICSPLINE stores three elements per
    // key in the glTF order: in-tangent a_k, value v_k, out-tangent b_k.
    std::vector<float> output;
    uint32_t components = 0;  // 3 (T, S), 4 (R), or the target count (weights)
};

struct AnimationChannel {
    int sampler = 0;
    int node = 0;
    AnimationPath path = AnimationPath::Translation;
};

struct AssetAnimation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    double startTime() const;  // the smallest input time of any sampler
    double endTime() const;    // the largest
};

// A glTF camera (§3.10 "Cameras"), as the loader validated it: yfov in (0, pi), znear > 0 and
// zfar > znear (or none) for a perspective camera; xmag, ymag non-zero and zfar > znear >= 0 for
// an orthographic one.
struct AssetCamera {
    std::string name;
    bool orthographic = false;
    double yfov = 0.0;              // radians (perspective)
    double xmag = 0.0, ymag = 0.0;  // half extents of the view volume (orthographic)
    double znear = 0.0;
    std::optional<double> zfar;  // empty: infinite (perspective only)
};

struct Asset {
    std::vector<AssetNode> nodes;
    std::vector<AssetCamera> cameras;
    std::vector<AssetMesh> meshes;
    std::vector<std::vector<int>> scenes;  // root nodes of each scene
    int defaultScene = 0;                  // glTF `scene`, or 0
    std::vector<AssetAnimation> animations;
    std::vector<AssetSkin> skins;
    std::vector<std::string> extensionsUsed;
    std::vector<std::string> extensionsRequired;
    std::vector<std::string> warnings;  // unsupported features skipped, e.g. points and lines
};

// Samples one animation sampler at time t. Times outside the input range clamp to the first or
// last key (callers wrap t first for --loop). STEP holds the previous key; LINEAR lerps (and
// slerps when `rotation`, shortest path); CUBICSPLINE evaluates the Hermite spline with the
// tangents scaled by the key spacing (glTF 2.0 spec, Appendix C); rotations are renormalized.
// Writes `components` floats to out.
void sampleAnimation(const AnimationSampler& sampler, double t, bool rotation, float* out);

// What to draw: one entry per primitive, in the order the spec of `vkmorph export` gives:
// the scene's root nodes in order, each node before its children (depth first, children in
// order), primitives in mesh order.
struct DrawItem {
    int node = 0;
    int mesh = 0;
    int primitive = 0;
    glm::dmat4 world{1.0};
    std::vector<float> weights;  // one per target of the mesh
    // The skin that moves this primitive (its node's, where the primitive has JOINTS_0), or -1.
    // A skinned primitive is drawn by its joints alone: `world` is not applied to it.
    int skin = -1;
};

// A camera node of the evaluated scene: which camera, on which node, with the node's world matrix.
struct CameraItem {
    int node = 0;
    int camera = 0;
    glm::dmat4 world{1.0};
};

// AssetPose::animation for every animation of the asset at once, each on its own channels'
// nodes, on one clock: the range from the earliest key of any of them to the latest (so the
// longest sets the duration), which --loop wraps. Where two animate the same property of one
// node, the later in the file wins.
inline constexpr int kAllAnimations = -2;

// The time range [start, end] of `animation` (an index, or kAllAnimations); [0, 0] for -1, none.
struct AnimationRange {
    double start = 0.0;
    double end = 0.0;
};
AnimationRange animationRange(const Asset& asset, int animation);

struct AssetPose {
    int scene = -1;      // -1: the asset's default scene
    int animation = -1;  // -1: none; an index; or kAllAnimations
    double time = 0.0;   // seconds
    bool loop = false;   // wrap time by the animation's duration instead of clamping
};

// How messages name a mesh: its name in quotes ('face'), or its index where it has none.
std::string meshLabel(const AssetMesh& mesh, int index);

// Applies the animation (or all of them, kAllAnimations) at pose.time to the node TRS /
// weights, then walks the scene.
// Weight precedence: animation > node.weights > mesh.weights > 0 (a caller's override of every
// weight applies to the items it gets back).
// Fails (nullopt + *error) for what the caller chooses: an out-of-range scene or animation. The
// asset must be as the loader validates it (strict trees, every index in range, samplers matched
// to their channels, weight arrays matched to their meshes); that is asserted, not re-checked.
// With `cameras`, also lists the scene's camera nodes in the same order. With `jointMatrices`,
// also gives every skin of the asset its joint matrices at the pose, one per joint in the skin's
// order: J_j = globalTransform(joint_j) · inverseBindMatrix_j (§3.7.3.1, core/skin.h), each
// joint's global transform taken through its own parents (computed in double, stored as float).
std::optional<std::vector<DrawItem>> evaluateAsset(
    const Asset& asset, const AssetPose& pose, std::string* error,
    std::vector<CameraItem>* cameras = nullptr,
    std::vector<std::vector<glm::mat4>>* jointMatrices = nullptr);

}  // namespace morph
