// Evaluation of a decoded glTF asset: animation sampling (glTF 2.0 spec, "Animations" and
// Appendix C "Interpolation"), the scene-graph walk that turns nodes into draw items, and the
// CPU reference blend of the extra morph attributes ("Morph Targets").
//
// Decisions where the spec leaves room or the file is invalid:
// - A node that has a `matrix` and is also the target of a translation, rotation or scale
//   channel is invalid (spec, "Animations": "When a node is targeted for animation ... only TRS
//   properties MAY be present; matrix MUST NOT be present"). The animation wins: the node's
//   local transform becomes T·R·S from its TRS fields with the animated ones replaced, and the
//   matrix is ignored for that evaluation.
// - A looping animation wraps time into [start, end) of the whole animation (the smallest and
//   largest key time of any of its samplers), so every channel shares one period; without loop
//   each sampler clamps to its own first and last key, as the spec has it for times outside
//   a sampler's input range.
// - glTF nodes form strict trees (spec, "Nodes and Hierarchy": a disjoint union of strict trees,
//   no node the direct descendant of more than one node, no cycles). The loader validates that
//   once, with every child, mesh, scene-root and channel index (io/gltf/nodes.cpp,
//   io/gltf/animation.cpp, each with its validator code); the walk here asserts it.
#include "core/asset.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/animation.h"
#include "core/messages.h"
#include "core/morph.h"
#include "core/timing.h"

namespace morph {

namespace {

std::string outOfRange(const std::string& what, long long index, size_t count) {
    return what + " " + std::to_string(index) + " is out of range (the asset has " +
           std::to_string(count) + ")";
}

// Unit quaternion in place (x, y, z, w). A zero or non-finite result has no direction to keep;
// it is left as computed, which only an invalid file (zero quaternions as keys) can produce.
void normalizeQuaternion(double* q) {
    const double length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (length > 0.0 && std::isfinite(length)) {
        for (int i = 0; i < 4; ++i) {
            q[i] /= length;
        }
    }
}

void writeFloats(const double* values, uint32_t count, float* out) {
    for (uint32_t i = 0; i < count; ++i) {
        out[i] = static_cast<float>(values[i]);
    }
}

// The value of key k: for CUBICSPLINE the middle element v_k of [a_k, v_k, b_k].
const float* keyValue(const AnimationSampler& sampler, size_t k) {
    const size_t element = sampler.interpolation == Interpolation::CubicSpline ? 3 * k + 1 : k;
    return sampler.output.data() + element * sampler.components;
}

void writeKey(const AnimationSampler& sampler, size_t k, bool rotation, float* out) {
    const float* value = keyValue(sampler, k);
    if (!rotation) {
        std::copy(value, value + sampler.components, out);
        return;
    }
    double q[4] = {value[0], value[1], value[2], value[3]};
    normalizeQuaternion(q);
    writeFloats(q, 4, out);
}

// The per-node state that animation changes; a copy so that the asset stays untouched.
struct NodePose {
    bool hasMatrix = false;
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
    bool hasAnimatedWeights = false;
    std::vector<float> animatedWeights;
};

glm::dmat4 localMatrix(const AssetNode& node, const NodePose& pose) {
    if (pose.hasMatrix) {
        return node.matrix;
    }
    // Spec, "Transformations": TRS compose as T * R * S, i.e. scale first, then rotate, then
    // translate the point.
    const glm::dmat4 identity(1.0);
    return glm::translate(identity, pose.translation) * glm::mat4_cast(pose.rotation) *
           glm::scale(identity, pose.scale);
}

// Every channel of one animation at time t (already wrapped for a loop).
void applyAnimation(const Asset& asset, int animationIndex, double t,
                    std::vector<NodePose>& nodes) {
    const AssetAnimation& animation = asset.animations[static_cast<size_t>(animationIndex)];
    std::vector<float> values;
    for (size_t c = 0; c < animation.channels.size(); ++c) {
        const AnimationChannel& channel = animation.channels[c];
        assert(channel.sampler >= 0 &&
               static_cast<size_t>(channel.sampler) < animation.samplers.size());
        assert(channel.node >= 0 && static_cast<size_t>(channel.node) < asset.nodes.size());
        const AnimationSampler& sampler = animation.samplers[static_cast<size_t>(channel.sampler)];
        const AssetNode& node = asset.nodes[static_cast<size_t>(channel.node)];
        NodePose& target = nodes[static_cast<size_t>(channel.node)];
        // The loader matched each sampler's output to its channels: 3 components for translation
        // and scale, 4 for rotation, the mesh's target count for weights; at least one key.
        uint32_t expected = channel.path == AnimationPath::Rotation ? 4 : 3;
        if (channel.path == AnimationPath::Weights) {
            assert(node.mesh >= 0 && static_cast<size_t>(node.mesh) < asset.meshes.size());
            expected = asset.meshes[static_cast<size_t>(node.mesh)].targetCount;
        }
        assert(sampler.components == expected && !sampler.input.empty());
        values.assign(expected, 0.0f);
        sampleAnimation(sampler, t, channel.path == AnimationPath::Rotation, values.data());
        switch (channel.path) {
            case AnimationPath::Translation:
                target.hasMatrix = false;
                target.translation = glm::dvec3(values[0], values[1], values[2]);
                break;
            case AnimationPath::Scale:
                target.hasMatrix = false;
                target.scale = glm::dvec3(values[0], values[1], values[2]);
                break;
            case AnimationPath::Rotation:
                target.hasMatrix = false;
                // glTF stores x, y, z, w; glm's constructor takes w first.
                target.rotation = glm::dquat(values[3], values[0], values[1], values[2]);
                break;
            case AnimationPath::Weights:
                target.hasAnimatedWeights = true;
                target.animatedWeights = values;
                break;
        }
    }
}

// Spec, "Morph Targets": node.weights override mesh.weights; with neither, every weight is 0. An
// animation sits above both.
void nodeWeights(const Asset& asset, int nodeIndex, const NodePose& pose,
                 std::vector<float>& weights) {
    const AssetNode& node = asset.nodes[static_cast<size_t>(nodeIndex)];
    const AssetMesh& mesh = asset.meshes[static_cast<size_t>(node.mesh)];
    const size_t targetCount = mesh.targetCount;
    if (targetCount == 0) {
        weights.clear();
        return;
    }
    if (pose.hasAnimatedWeights) {
        // Sized by applyAnimation: the loader matched the sampler to this mesh.
        weights = pose.animatedWeights;
        return;
    }
    // The loader checked both weight arrays against the target count (NODE_WEIGHTS_INVALID,
    // MESH_INVALID_WEIGHTS_COUNT).
    if (!node.weights.empty()) {
        assert(node.weights.size() == targetCount);
        weights = node.weights;
        return;
    }
    if (!mesh.weights.empty()) {
        assert(mesh.weights.size() == targetCount);
        weights = mesh.weights;
        return;
    }
    weights.assign(targetCount, 0.0f);
}

// The world matrix of every node (every scene's, so that a joint outside the drawn scene still
// has one), each parent's before its children's: a node's chain up to the first node already
// known is collected, then multiplied down, so each node is visited once and a deep hierarchy
// costs no recursion.
std::vector<glm::dmat4> worldMatrices(const Asset& asset, const std::vector<NodePose>& poses) {
    const size_t count = asset.nodes.size();
    std::vector<int> parents(count, -1);
    for (size_t n = 0; n < count; ++n) {
        for (const int child : asset.nodes[n].children) {
            assert(child >= 0 && static_cast<size_t>(child) < count);
            parents[static_cast<size_t>(child)] = static_cast<int>(n);
        }
    }
    std::vector<glm::dmat4> worlds(count);
    std::vector<char> known(count, 0);
    std::vector<int> chain;
    for (size_t n = 0; n < count; ++n) {
        chain.clear();
        for (int at = static_cast<int>(n); at != -1 && !known[static_cast<size_t>(at)];
             at = parents[static_cast<size_t>(at)]) {
            chain.push_back(at);
            assert(chain.size() <= count);  // the loader refuses cycles (NODE_LOOP)
        }
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const size_t node = static_cast<size_t>(*it);
            const int parent = parents[node];
            const glm::dmat4 local = localMatrix(asset.nodes[node], poses[node]);
            worlds[node] = parent == -1 ? local : worlds[static_cast<size_t>(parent)] * local;
            known[node] = 1;
        }
    }
    return worlds;
}

// J_j = globalTransform(joint_j) · inverseBindMatrix_j for every skin (§3.7.3.1).
void skinJointMatrices(const Asset& asset, const std::vector<NodePose>& poses,
                       std::vector<std::vector<glm::mat4>>& out) {
    out.assign(asset.skins.size(), {});
    if (asset.skins.empty()) {
        return;
    }
    const std::vector<glm::dmat4> worlds = worldMatrices(asset, poses);
    for (size_t s = 0; s < asset.skins.size(); ++s) {
        const AssetSkin& skin = asset.skins[s];
        assert(skin.inverseBindMatrices.size() == skin.joints.size());
        out[s].resize(skin.joints.size());
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            const int joint = skin.joints[j];
            assert(joint >= 0 && static_cast<size_t>(joint) < worlds.size());
            out[s][j] = glm::mat4(worlds[static_cast<size_t>(joint)] * skin.inverseBindMatrices[j]);
        }
    }
}

}  // namespace

std::string meshLabel(const AssetMesh& mesh, int index) {
    return mesh.name.empty() ? std::to_string(index) : "'" + mesh.name + "'";
}

double AssetAnimation::startTime() const {
    bool any = false;
    double start = 0.0;
    for (const AnimationSampler& sampler : samplers) {
        if (!sampler.input.empty()) {
            // Inputs are strictly increasing (checked at load), so the first key is the smallest.
            start = any ? std::min(start, double{sampler.input.front()}) : sampler.input.front();
            any = true;
        }
    }
    return start;
}

double AssetAnimation::endTime() const {
    bool any = false;
    double end = 0.0;
    for (const AnimationSampler& sampler : samplers) {
        if (!sampler.input.empty()) {
            end = any ? std::max(end, double{sampler.input.back()}) : sampler.input.back();
            any = true;
        }
    }
    return end;
}

AnimationRange animationRange(const Asset& asset, int animation) {
    if (animation >= 0) {
        const AssetAnimation& one = asset.animations[static_cast<size_t>(animation)];
        return {one.startTime(), one.endTime()};
    }
    AnimationRange range;
    if (animation == kAllAnimations) {
        for (size_t a = 0; a < asset.animations.size(); ++a) {
            const double start = asset.animations[a].startTime();
            const double end = asset.animations[a].endTime();
            range.start = a == 0 ? start : std::min(range.start, start);
            range.end = a == 0 ? end : std::max(range.end, end);
        }
    }
    return range;
}

void sampleAnimation(const AnimationSampler& sampler, double t, bool rotation, float* out) {
    const uint32_t c = sampler.components;
    rotation = rotation && c == 4;
    const size_t keyCount = sampler.input.size();
    const bool cubic = sampler.interpolation == Interpolation::CubicSpline;
    const size_t needed = keyCount * c * (cubic ? 3 : 1);
    assert(keyCount > 0 && sampler.output.size() >= needed);
    if (c == 0) {
        return;
    }
    if (keyCount == 0 || sampler.output.size() < needed) {
        // Nothing to sample (a loader bug caught by the assert in debug builds): the neutral
        // value, identity for a rotation, rather than a read past the end.
        std::fill(out, out + c, 0.0f);
        if (rotation) {
            out[3] = 1.0f;
        }
        return;
    }
    // Spec Appendix C: before the first key the first value holds, after the last the last one
    // (no extrapolation); a NaN time has no place on the timeline, so it gets the first key.
    if (keyCount == 1 || !(t > sampler.input.front())) {
        writeKey(sampler, 0, rotation, out);
        return;
    }
    if (t >= sampler.input.back()) {
        writeKey(sampler, keyCount - 1, rotation, out);
        return;
    }
    // The key at or before t: t_k <= t < t_{k+1}, which exists because t lies strictly inside.
    const auto after = std::upper_bound(sampler.input.begin(), sampler.input.end(), t,
                                        [](double time, float key) { return time < key; });
    const size_t k = static_cast<size_t>(after - sampler.input.begin()) - 1;
    const double t0 = sampler.input[k];
    const double t1 = sampler.input[k + 1];
    // STEP holds the key at or before t; a t exactly on a key is that key's value for every
    // kind, returned as stored rather than through the blend's rounding.
    if (sampler.interpolation == Interpolation::Step || t == t0) {
        writeKey(sampler, k, rotation, out);
        return;
    }
    const double td = t1 - t0;
    const double s = (t - t0) / td;
    const float* v0 = keyValue(sampler, k);
    const float* v1 = keyValue(sampler, k + 1);
    if (sampler.interpolation == Interpolation::Linear) {
        if (rotation) {
            // Spec Appendix C, "Spherical Linear Interpolation": slerp, negating the second
            // quaternion when the dot product is negative so the rotation takes the short path.
            const glm::dquat a(v0[3], v0[0], v0[1], v0[2]);
            const glm::dquat b(v1[3], v1[0], v1[1], v1[2]);
            const glm::dquat q = slerpShortest(a, b, s);
            const double xyzw[4] = {q.x, q.y, q.z, q.w};
            writeFloats(xyzw, 4, out);
            return;
        }
        for (uint32_t i = 0; i < c; ++i) {
            out[i] = static_cast<float>((1.0 - s) * v0[i] + s * v1[i]);
        }
        return;
    }
    // CUBICSPLINE, spec Appendix C, "Cubic Spline Interpolation": the Hermite basis with the
    // tangents scaled by the key spacing td, using the out-tangent b_k of the key before and the
    // in-tangent a_{k+1} of the key after. Rotations are interpolated per component and
    // renormalized (no shortest-path sign flip: the spec evaluates the spline as written).
    const float* b0 = v0 + c;  // out-tangent of key k, right after v_k
    const float* a1 = v1 - c;  // in-tangent of key k + 1, right before v_{k+1}
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    const double h10 = td * (s3 - 2.0 * s2 + s);
    const double h01 = -2.0 * s3 + 3.0 * s2;
    const double h11 = td * (s3 - s2);
    double q[4] = {0.0, 0.0, 0.0, 0.0};
    for (uint32_t i = 0; i < c; ++i) {
        const double value = h00 * v0[i] + h10 * b0[i] + h01 * v1[i] + h11 * a1[i];
        if (rotation) {
            q[i] = value;
        } else {
            out[i] = static_cast<float>(value);
        }
    }
    if (rotation) {
        normalizeQuaternion(q);
        writeFloats(q, 4, out);
    }
}

std::optional<std::vector<DrawItem>> evaluateAsset(
    const Asset& asset, const AssetPose& pose, std::string* error, std::vector<CameraItem>* cameras,
    std::vector<std::vector<glm::mat4>>* jointMatrices) {
    const int sceneIndex = pose.scene == -1 ? asset.defaultScene : pose.scene;
    if (sceneIndex < 0 || static_cast<size_t>(sceneIndex) >= asset.scenes.size()) {
        fail(error, outOfRange("scene", sceneIndex, asset.scenes.size()));
        return std::nullopt;
    }
    if (pose.animation != -1 && pose.animation != kAllAnimations &&
        (pose.animation < 0 || static_cast<size_t>(pose.animation) >= asset.animations.size())) {
        fail(error, outOfRange("animation", pose.animation, asset.animations.size()));
        return std::nullopt;
    }

    std::vector<NodePose> nodes(asset.nodes.size());
    for (size_t i = 0; i < asset.nodes.size(); ++i) {
        const AssetNode& node = asset.nodes[i];
        nodes[i].hasMatrix = node.hasMatrix;
        nodes[i].translation = node.translation;
        nodes[i].rotation = node.rotation;
        nodes[i].scale = node.scale;
    }
    if (pose.animation != -1) {
        double t = pose.time;
        const AnimationRange range = animationRange(asset, pose.animation);
        const double duration = range.end - range.start;
        if (pose.loop && duration > 0.0) {
            // t and t + duration are the same instant, so the last key's value and the first
            // key's meet without a jump when the file repeats them (core/timing.h).
            t = wrapLoopTime(t, range.start, duration);
        }
        if (pose.animation == kAllAnimations) {
            for (size_t a = 0; a < asset.animations.size(); ++a) {
                applyAnimation(asset, static_cast<int>(a), t, nodes);
            }
        } else {
            applyAnimation(asset, pose.animation, t, nodes);
        }
    }
    if (jointMatrices != nullptr) {
        skinJointMatrices(asset, nodes, *jointMatrices);
    }

    // Depth-first pre-order with an explicit stack, so a deep (or hostile) hierarchy cannot
    // overflow the call stack. A frame is a node already emitted, with the next child to visit.
    struct Frame {
        int node;
        glm::dmat4 world;
        size_t nextChild;
    };
    std::vector<Frame> stack;
    std::vector<char> visited(asset.nodes.size(), 0);
    std::vector<DrawItem> items;
    std::vector<float> weights;
    // Emits the node's primitives and pushes its frame. The loader guarantees strict trees with
    // valid indices: a node reached twice is a bug.
    const auto enter = [&](int index, const glm::dmat4& parentWorld) {
        assert(index >= 0 && static_cast<size_t>(index) < asset.nodes.size());
        const size_t slot = static_cast<size_t>(index);
        assert(!visited[slot]);
        visited[slot] = 1;
        const AssetNode& node = asset.nodes[slot];
        const glm::dmat4 world = parentWorld * localMatrix(node, nodes[slot]);
        if (node.mesh != -1) {
            assert(node.mesh >= 0 && static_cast<size_t>(node.mesh) < asset.meshes.size());
            nodeWeights(asset, index, nodes[slot], weights);
            const AssetMesh& mesh = asset.meshes[static_cast<size_t>(node.mesh)];
            for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                // A primitive without JOINTS_0 on a skinned node keeps the node's transform.
                const bool skinned = node.skin >= 0 && !mesh.primitives[p].mesh.skin.empty();
                items.push_back({index, node.mesh, static_cast<int>(p), world, weights,
                                 skinned ? node.skin : -1});
            }
        }
        if (node.camera != -1 && cameras != nullptr) {
            cameras->push_back({index, node.camera, world});
        }
        stack.push_back({index, world, 0});
    };

    const std::vector<int>& roots = asset.scenes[static_cast<size_t>(sceneIndex)];
    for (const int root : roots) {
        enter(root, glm::dmat4(1.0));
        while (!stack.empty()) {
            Frame& top = stack.back();
            const std::vector<int>& children = asset.nodes[static_cast<size_t>(top.node)].children;
            if (top.nextChild == children.size()) {
                stack.pop_back();
                continue;
            }
            const int child = children[top.nextChild++];
            // Copy the world matrix: enter() may grow the stack and move `top`.
            const glm::dmat4 parentWorld = top.world;
            enter(child, parentWorld);
        }
    }
    return items;
}

}  // namespace morph
