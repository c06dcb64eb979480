#include "io/gltf/animation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "core/morph.h"
#include "io/gltf/accessors.h"

namespace morph::io::gltf {
namespace {

// Rotation keys are unit quaternions (§3.11). The sampler renormalizes what it interpolates,
// so a key slightly off unit has one reading; a zero key has none (normalizing it is 0/0).
// CUBICSPLINE tangents (elements 0 and 2 of each key) are not rotations.
bool checkQuaternions(Context& ctx, const std::string& where, Interpolation interpolation,
                      const std::vector<float>& values) {
    const size_t step = interpolation == Interpolation::CubicSpline ? 3 : 1;
    const size_t first = interpolation == Interpolation::CubicSpline ? 1 : 0;
    bool reported = false;
    for (size_t e = first; 4 * e + 3 < values.size(); e += step) {
        const float* q = &values[4 * e];
        const double length = std::sqrt(double{q[0]} * q[0] + double{q[1]} * q[1] +
                                        double{q[2]} * q[2] + double{q[3]} * q[3]);
        if (!(length > 0.0)) {
            return ctx.fail(where + ": ROTATION_NON_UNIT: key " + str(e / step) +
                            " is a zero quaternion, which is no rotation");
        }
        if (!reported && std::abs(length - 1.0) > kUnitLengthTolerance) {
            reported = true;
            if (!ctx.recoverable(where,
                                 "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION",
                                 "key " + str(e / step) + " has length " + formatNumber(length) +
                                     "; normalized when sampled")) {
                return false;
            }
        }
    }
    return true;
}

bool convertSampler(Context& ctx, const tinygltf::AnimationSampler& sampler,
                    const std::string& where, uint32_t components, const AnimationPath* path,
                    AnimationSampler* out) {
    if (sampler.interpolation == "LINEAR") {
        out->interpolation = Interpolation::Linear;
    } else if (sampler.interpolation == "STEP") {
        out->interpolation = Interpolation::Step;
    } else if (sampler.interpolation == "CUBICSPLINE") {
        out->interpolation = Interpolation::CubicSpline;
    } else {
        return ctx.fail(where + ": VALUE_NOT_IN_LIST: interpolation '" + sampler.interpolation +
                        "' is not LINEAR, STEP or CUBICSPLINE");
    }
    const uint64_t maxCount = std::min(ctx.limits.maxVertexTargets, kMaxMorphVertexTargets);

    // Input: SCALAR FLOAT key times, strictly increasing (§3.11).
    if (!checkAccessorIndex(ctx, sampler.input, where + " input")) {
        return false;
    }
    const tinygltf::Accessor& input = ctx.model.accessors[static_cast<size_t>(sampler.input)];
    if (input.type != TINYGLTF_TYPE_SCALAR || input.componentType != kFloat) {
        return ctx.fail(where +
                        ": ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT: input accessor " +
                        std::to_string(sampler.input) + " is " + typeName(input.type) + " of " +
                        componentName(input.componentType) + "; expected SCALAR FLOAT");
    }
    FloatData times;
    if (!decodeFloats(ctx, sampler.input, maxCount, &times) ||
        !checkNoStride(ctx, sampler.input, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE")) {
        return false;
    }
    if (times.values[0] < 0.0f &&
        !ctx.recoverable(where, "ACCESSOR_ANIMATION_INPUT_NEGATIVE",
                         "the first key time is " + formatNumber(times.values[0]) +
                             "; the animation starts there")) {
        return false;
    }
    for (size_t i = 1; i < times.values.size(); ++i) {
        if (!(times.values[i] > times.values[i - 1])) {
            return ctx.fail(where +
                            ": ACCESSOR_ANIMATION_INPUT_NON_INCREASING: input times must strictly "
                            "increase, but key " +
                            str(i) + " (" + std::to_string(times.values[i]) + ") follows " +
                            std::to_string(times.values[i - 1]));
        }
    }
    out->input = std::move(times.values);

    // Output: float for translation and scale; float or a normalized integer type for
    // rotation and weights (§3.11, the accessor table).
    if (!checkAccessorIndex(ctx, sampler.output, where + " output")) {
        return false;
    }
    const tinygltf::Accessor& output = ctx.model.accessors[static_cast<size_t>(sampler.output)];
    if (path != nullptr) {
        int expectedType = TINYGLTF_TYPE_VEC3;
        bool integersAllowed = false;
        switch (*path) {
            case AnimationPath::Translation:
            case AnimationPath::Scale:
                break;
            case AnimationPath::Rotation:
                expectedType = TINYGLTF_TYPE_VEC4;
                integersAllowed = true;
                break;
            case AnimationPath::Weights:
                expectedType = TINYGLTF_TYPE_SCALAR;
                integersAllowed = true;
                break;
        }
        const bool integerOk = integersAllowed && output.normalized &&
                               output.componentType != kUnsignedInt &&
                               output.componentType != kFloat;
        if (output.type != expectedType || (output.componentType != kFloat && !integerOk)) {
            return ctx.fail(
                where + ": ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT: output accessor " +
                std::to_string(sampler.output) + " is " + typeName(output.type) + " of " +
                componentName(output.componentType) + (output.normalized ? " (normalized)" : "") +
                "; expected " + typeName(expectedType) + " of FLOAT" +
                (integersAllowed ? " or a normalized integer type" : ""));
        }
    }
    FloatData values;
    if (!decodeFloats(ctx, sampler.output, maxCount, &values) ||
        !checkNoStride(ctx, sampler.output, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE")) {
        return false;
    }
    if (path == nullptr) {
        // No channel uses this sampler: keep it decoded as stored, for `info`.
        out->components = values.components;
        out->output = std::move(values.values);
        return true;
    }
    // Weights are SCALAR accessors holding `components` values per key.
    const uint64_t perKey = out->interpolation == Interpolation::CubicSpline ? 3 : 1;
    const uint64_t elementsPerValue = *path == AnimationPath::Weights ? components : 1;
    const uint64_t expected = out->input.size() * perKey * elementsPerValue;
    if (values.count != expected) {
        return ctx.fail(
            where + ": ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT: output accessor " +
            std::to_string(sampler.output) + " has " + str(values.count) + " elements, but " +
            str(out->input.size()) + " keys need " + str(expected) +
            (perKey == 3 ? " (CUBICSPLINE stores in-tangent, value, out-tangent)" : ""));
    }
    if (*path == AnimationPath::Rotation &&
        !checkQuaternions(ctx, where, out->interpolation, values.values)) {
        return false;
    }
    out->components = components;
    out->output = std::move(values.values);
    return true;
}

bool convertAnimation(Context& ctx, size_t animationIndex, AssetAnimation* out) {
    const tinygltf::Animation& animation = ctx.model.animations[animationIndex];
    const std::string name = "animation " + str(animationIndex);
    out->name = animation.name;
    const size_t samplerCount = animation.samplers.size();

    // The components of a sampler's output follow from the channels that use it: 3 for
    // translation and scale, 4 for rotation, the mesh's target count for weights.
    constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
    std::vector<uint32_t> components(samplerCount, kUnused);
    std::vector<AnimationPath> paths(samplerCount, AnimationPath::Translation);
    const bool pointerUsed =
        std::find(ctx.model.extensionsUsed.begin(), ctx.model.extensionsUsed.end(),
                  "KHR_animation_pointer") != ctx.model.extensionsUsed.end();
    std::map<std::pair<int, AnimationPath>, size_t> targets;  // (node, path) -> channel
    for (size_t c = 0; c < animation.channels.size(); ++c) {
        const tinygltf::AnimationChannel& channel = animation.channels[c];
        const std::string where = name + " channel " + str(c);
        const std::string json =
            "animations[" + str(animationIndex) + "].channels[" + str(c) + "].target";
        AnimationPath path = AnimationPath::Translation;
        uint32_t needed = 3;
        if (channel.target_path == "translation") {
            path = AnimationPath::Translation;
        } else if (channel.target_path == "rotation") {
            path = AnimationPath::Rotation;
            needed = 4;
        } else if (channel.target_path == "scale") {
            path = AnimationPath::Scale;
        } else if (channel.target_path == "weights") {
            path = AnimationPath::Weights;
        } else if (channel.target_path == "pointer" && pointerUsed) {
            // KHR_animation_pointer, used but not required (checkExtensions refuses it
            // required): its channels animate properties vkmorph has no model of, and a
            // client without the extension ignores them.
            ctx.warn(where + ": path 'pointer' (KHR_animation_pointer) is not supported; skipped");
            continue;
        } else {
            // An unknown path: the file means something that no reading can honour.
            return ctx.fail(json +
                            ".path: VALUE_NOT_IN_LIST: " + quoteEscaped(channel.target_path) +
                            " is not translation, rotation, scale or weights");
        }
        if (channel.sampler < 0 || static_cast<size_t>(channel.sampler) >= samplerCount) {
            return ctx.fail(where + ": UNRESOLVED_REFERENCE: sampler " +
                            std::to_string(channel.sampler) +
                            " does not exist (the animation has " + str(samplerCount) + ")");
        }
        if (channel.target_node < 0 ||
            static_cast<size_t>(channel.target_node) >= ctx.asset.nodes.size()) {
            return ctx.fail(where + ": UNRESOLVED_REFERENCE: node " +
                            std::to_string(channel.target_node) + " does not exist (the file has " +
                            str(ctx.asset.nodes.size()) + " nodes)");
        }
        const AssetNode& node = ctx.asset.nodes[static_cast<size_t>(channel.target_node)];
        if (path == AnimationPath::Weights) {
            const int mesh = node.mesh;
            needed = mesh < 0 ? 0 : ctx.asset.meshes[static_cast<size_t>(mesh)].targetCount;
            if (needed == 0) {
                return ctx.fail(
                    json + ": ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS: " +
                    "animates the weights of node " + std::to_string(channel.target_node) +
                    (mesh < 0 ? ", which has no mesh"
                              : ", whose mesh " + std::to_string(mesh) + " has no morph targets"));
            }
        } else if (node.hasMatrix) {
            // §3.11: TRS channels MUST NOT target a node with a matrix; neither replacing
            // the matrix nor ignoring the channel is what the file says.
            return ctx.fail(json + ": ANIMATION_CHANNEL_TARGET_NODE_MATRIX: animates the " +
                            channel.target_path + " of node " +
                            std::to_string(channel.target_node) + ", which has a matrix");
        }
        const auto [previous, fresh] =
            targets.emplace(std::make_pair(channel.target_node, path), c);
        if (!fresh) {
            return ctx.fail(json + ": ANIMATION_DUPLICATE_TARGETS: channel " +
                            str(previous->second) + " already animates the " + channel.target_path +
                            " of node " + std::to_string(channel.target_node));
        }
        const auto s = static_cast<size_t>(channel.sampler);
        if (components[s] != kUnused && (components[s] != needed || paths[s] != path)) {
            return ctx.fail(where + ": sampler " + str(s) +
                            " is shared by channels that need different outputs");
        }
        components[s] = needed;
        paths[s] = path;
        out->channels.push_back(AnimationChannel{channel.sampler, channel.target_node, path});
    }

    out->samplers.resize(samplerCount);
    for (size_t s = 0; s < samplerCount; ++s) {
        if (!convertSampler(ctx, animation.samplers[s], name + " sampler " + str(s), components[s],
                            components[s] == kUnused ? nullptr : &paths[s], &out->samplers[s])) {
            return false;
        }
    }
    return true;
}

}  // namespace

// Animations (§3.11). Decoded and validated only; core/asset.cpp evaluates them.

bool convertAnimations(Context& ctx) {
    ctx.asset.animations.resize(ctx.model.animations.size());
    for (size_t a = 0; a < ctx.model.animations.size(); ++a) {
        if (!convertAnimation(ctx, a, &ctx.asset.animations[a])) {
            return false;
        }
    }
    return true;
}

}  // namespace morph::io::gltf
