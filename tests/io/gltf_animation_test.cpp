// Tests of the glTF loader on small files built here (JSON with base64 data: URIs, external .bin
// files, hand-made GLBs), with expected values worked out by hand from the glTF 2.0 spec: animation
// samplers and channels (io/gltf/animation.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "io/gltf_builder.h"
#include "io/gltf_loader.h"

namespace morph::io {
namespace {

using namespace gltf_test;  // Blob, Doc, makeGlb, loadDoc, ...

// Two nodes (0 with a two-target mesh), and one animation whose samplers and channels are given.
struct AnimationFile {
    Blob blob;
    Doc doc;
    std::string views;      // extra buffer views, each with a leading comma
    std::string accessors;  // extra accessors (index 1 onwards), each with a leading comma
    std::string more;       // further top-level members, each with a leading comma
    int nextView = 1;

    AnimationFile() {
        blob = triangleBlob();
        doc = triangleDoc();
        doc.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                          "targets": [{"POSITION": 0}, {"POSITION": 0}]}]}])";
        doc.nodes = R"([{"mesh": 0}, {}])";
        doc.scenes = R"([{"nodes": [0, 1]}])";
    }

    // Adds an accessor of `type` over the given components; returns its index.
    int add(int componentType, const char* type, const std::vector<double>& values,
            bool normalized = false) {
        blob.pad4();
        const size_t offset = blob.size();
        for (double v : values) {
            blob.put(componentType, v);
        }
        const size_t length = blob.size() - offset;
        views += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                 R"(, "byteLength": )" + std::to_string(length) + "}";
        const size_t components = std::string(type) == "SCALAR" ? 1
                                  : std::string(type) == "VEC4" ? 4
                                                                : 3;
        accessors += R"(, {"bufferView": )" + std::to_string(nextView) + R"(, "componentType": )" +
                     std::to_string(componentType) + R"(, "count": )" +
                     std::to_string(values.size() / components) + R"(, "type": ")" + type + "\"" +
                     (normalized ? R"(, "normalized": true)" : "") + "}";
        return nextView++;  // accessor k uses view k
    }

    std::optional<Asset> load(const std::string& samplers, const std::string& channels,
                              std::string* error) {
        doc.bufferViews = std::string("[") + kTriangleView + views + "]";
        doc.accessors = std::string("[") + kTriangleAccessor + accessors + "]";
        doc.more = R"(, "animations": [{"name": "wave", "samplers": )" + samplers +
                   R"(, "channels": )" + channels + "}]" + more;
        return loadDoc("animation", doc, blob, error);
    }
};

TEST(GltfAnimation, decodesSamplersAndChannels) {
    AnimationFile f;
    const int times = f.add(kFloat, "SCALAR", {0, 1, 2});
    const int translations = f.add(kFloat, "VEC3", {1, 2, 3, 4, 5, 6, 7, 8, 9});
    // Rotations as normalized shorts: c / 32767.
    const int rotations =
        f.add(kShort, "VEC4", {0, 0, 0, 32767, 0, 32767, 0, 0, -32768, 0, 0, 0}, true);
    const int twoTimes = f.add(kFloat, "SCALAR", {0, 0.5});
    // CUBICSPLINE weights for 2 targets: 2 keys x (in, value, out) x 2 = 12 normalized bytes.
    const int weights =
        f.add(kUnsignedByte, "SCALAR", {0, 0, 255, 51, 0, 0, 0, 0, 102, 255, 0, 0}, true);
    const std::string samplers =
        "[{\"input\": " + std::to_string(times) + ", \"output\": " + std::to_string(translations) +
        "}, {\"input\": " + std::to_string(times) + ", \"output\": " + std::to_string(rotations) +
        ", \"interpolation\": \"STEP\"}, {\"input\": " + std::to_string(twoTimes) +
        ", \"output\": " + std::to_string(weights) + ", \"interpolation\": \"CUBICSPLINE\"}]";
    const std::string channels = R"([
        {"sampler": 0, "target": {"node": 1, "path": "translation"}},
        {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
        {"sampler": 2, "target": {"node": 0, "path": "weights"}},
        {"sampler": 0, "target": {"node": 1, "path": "pointer"}}])";
    // KHR_animation_pointer used, not required: its channels are skipped.
    f.more = R"(, "extensionsUsed": ["KHR_animation_pointer"])";
    std::string error;
    const auto asset = f.load(samplers, channels, &error);
    ASSERT_TRUE(asset) << error;
    ASSERT_EQ(asset->animations.size(), 1u);
    const AssetAnimation& animation = asset->animations[0];
    EXPECT_EQ(animation.name, "wave");
    ASSERT_EQ(animation.samplers.size(), 3u);

    const AnimationSampler& t = animation.samplers[0];
    EXPECT_EQ(t.interpolation, Interpolation::Linear);
    EXPECT_EQ(t.components, 3u);
    EXPECT_EQ(t.input, (std::vector<float>{0, 1, 2}));
    EXPECT_EQ(t.output, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));

    const AnimationSampler& r = animation.samplers[1];
    EXPECT_EQ(r.interpolation, Interpolation::Step);
    EXPECT_EQ(r.components, 4u);
    EXPECT_EQ(r.output, (std::vector<float>{0, 0, 0, 1, 0, 1, 0, 0, -1, 0, 0, 0}));

    const AnimationSampler& w = animation.samplers[2];
    EXPECT_EQ(w.interpolation, Interpolation::CubicSpline);
    EXPECT_EQ(w.components, 2u);
    ASSERT_EQ(w.output.size(), 12u);
    EXPECT_FLOAT_EQ(w.output[2], 1.0f);
    EXPECT_FLOAT_EQ(w.output[3], 0.2f);
    EXPECT_FLOAT_EQ(w.output[8], 0.4f);

    ASSERT_EQ(animation.channels.size(), 3u);
    EXPECT_EQ(animation.channels[0].path, AnimationPath::Translation);
    EXPECT_EQ(animation.channels[0].node, 1);
    EXPECT_EQ(animation.channels[1].path, AnimationPath::Rotation);
    EXPECT_EQ(animation.channels[1].sampler, 1);
    EXPECT_EQ(animation.channels[2].path, AnimationPath::Weights);
    EXPECT_EQ(animation.channels[2].node, 0);
    EXPECT_TRUE(hasWarning(*asset,
                           "animation 0 channel 3: path 'pointer' (KHR_animation_pointer) is not "
                           "supported; skipped"))
        << allWarnings(*asset);
}

TEST(GltfAnimation, samplerValidation) {
    struct Case {
        const char* name;
        int inputType;
        std::vector<double> input;
        int outputType;
        const char* outputAccessorType;
        std::vector<double> output;
        bool normalized;
        const char* interpolation;
        const char* path;
        const char* expected;
    };
    const std::vector<Case> cases = {
        {"not increasing",
         kFloat,
         {0, 1, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1, 2, 2, 2},
         false,
         "LINEAR",
         "translation",
         "animation 0 sampler 0: ACCESSOR_ANIMATION_INPUT_NON_INCREASING: input times must "
         "strictly increase, but key 2"},
        {"decreasing",
         kFloat,
         {1, 0},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "LINEAR",
         "translation",
         "input times must strictly increase, but key 1"},
        {"count",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1, 2, 2, 2},
         false,
         "LINEAR",
         "translation",
         "animation 0 sampler 0: ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT: output accessor "
         "2 has 3 elements, but 2 keys need 2"},
        {"cubic count",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "CUBICSPLINE",
         "scale",
         "has 2 elements, but 2 keys need 6"},
        {"weights count",
         kFloat,
         {0, 1},
         kFloat,
         "SCALAR",
         {0, 1},
         false,
         "LINEAR",
         "weights",
         "output accessor 2 has 2 elements, but 2 keys need 4"},
        {"integer input",
         kUnsignedByte,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "LINEAR",
         "translation",
         "input accessor 1 is SCALAR of UNSIGNED_BYTE; expected SCALAR FLOAT"},
        {"integer translation",
         kFloat,
         {0, 1},
         kUnsignedByte,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         true,
         "LINEAR",
         "translation",
         "output accessor 2 is VEC3 of UNSIGNED_BYTE (normalized)"},
        {"unnormalized rotation",
         kFloat,
         {0, 1},
         kShort,
         "VEC4",
         {0, 0, 0, 1, 0, 0, 0, 1},
         false,
         "LINEAR",
         "rotation",
         "or a normalized integer type"},
        {"rotation type",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "LINEAR",
         "rotation",
         "is VEC3 of FLOAT; expected VEC4"},
        {"interpolation",
         kFloat,
         {0, 1},
         kFloat,
         "VEC3",
         {0, 0, 0, 1, 1, 1},
         false,
         "BEZIER",
         "translation",
         "interpolation 'BEZIER' is not LINEAR, STEP or CUBICSPLINE"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        AnimationFile f;
        const int input = f.add(c.inputType, "SCALAR", c.input);
        const int output = f.add(c.outputType, c.outputAccessorType, c.output, c.normalized);
        const std::string samplers = "[{\"input\": " + std::to_string(input) +
                                     ", \"output\": " + std::to_string(output) +
                                     ", \"interpolation\": \"" + c.interpolation + "\"}]";
        const std::string channels = std::string(R"([{"sampler": 0, "target": {"node": )") +
                                     (std::string(c.path) == "weights" ? "0" : "1") +
                                     R"(, "path": ")" + c.path + "\"}}]";
        std::string error;
        EXPECT_FALSE(f.load(samplers, channels, &error));
        EXPECT_NE(error.find(c.expected), std::string::npos) << error;
    }
}

TEST(GltfAnimation, channelReferencesAreChecked) {
    AnimationFile f;
    const int input = f.add(kFloat, "SCALAR", {0, 1});
    const int output = f.add(kFloat, "VEC3", {0, 0, 0, 1, 1, 1});
    const std::string samplers =
        "[{\"input\": " + std::to_string(input) + ", \"output\": " + std::to_string(output) + "}]";
    std::string error;
    EXPECT_FALSE(
        f.load(samplers, R"([{"sampler": 0, "target": {"node": 9, "path": "scale"}}])", &error));
    EXPECT_NE(error.find("animation 0 channel 0: UNRESOLVED_REFERENCE: node 9 does not exist"),
              std::string::npos)
        << error;
    EXPECT_FALSE(
        f.load(samplers, R"([{"sampler": 4, "target": {"node": 1, "path": "scale"}}])", &error));
    EXPECT_NE(error.find("animation 0 channel 0: UNRESOLVED_REFERENCE: sampler 4 does not exist"),
              std::string::npos)
        << error;
}

// ---------------------------------------------------------------------------------------------
// Animations.

// The triangle, a two-target mesh on node 0, node 1 with a matrix, node 2 plain, and one
// animation over the accessors appended to the blob.
struct AnimationDoc {
    Blob blob = triangleBlob();
    std::string views;
    std::string accessors;
    int next = 1;

    int add(const char* type, std::initializer_list<float> values) {
        blob.pad4();
        const size_t offset = blob.size();
        blob.floats(values);
        const size_t components = std::string(type) == "SCALAR" ? 1
                                  : std::string(type) == "VEC4" ? 4
                                                                : 3;
        views += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                 R"(, "byteLength": )" + std::to_string(blob.size() - offset) + "}";
        accessors += R"(, {"bufferView": )" + std::to_string(next) +
                     R"(, "componentType": 5126, "count": )" +
                     std::to_string(values.size() / components) + R"(, "type": ")" + type + "\"}";
        return next++;
    }

    Doc doc(const std::string& samplers, const std::string& channels,
            const std::string& more = "") const {
        Doc d = triangleDoc();
        d.bufferViews = std::string("[") + kTriangleView + views + "]";
        d.accessors = std::string("[") + kTriangleAccessor + accessors + "]";
        d.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0},
                                         "targets": [{"POSITION": 0}, {"POSITION": 0}]}]},
                       {"primitives": [{"attributes": {"POSITION": 0}}]}])";
        d.nodes = R"([{"mesh": 0}, {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]},
                      {"mesh": 1}, {}])";
        d.scenes = R"([{"nodes": [0, 1, 2, 3]}])";
        d.more = R"(, "animations": [{"samplers": )" + samplers + R"(, "channels": )" + channels +
                 "}]" + more;
        return d;
    }
};

TEST(GltfAnimationRules, invalidChannelsAreFatal) {
    AnimationDoc a;
    const int times = a.add("SCALAR", {0, 1});
    const int vectors = a.add("VEC3", {0, 0, 0, 1, 1, 1});
    const int weights = a.add("SCALAR", {0, 0, 1, 1});
    const std::string samplers = "[{\"input\": " + std::to_string(times) +
                                 ", \"output\": " + std::to_string(vectors) +
                                 "}, {\"input\": " + std::to_string(times) +
                                 ", \"output\": " + std::to_string(weights) + "}]";
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 2, "path": "color"}}])"),
                a.blob,
                "animations[0].channels[0].target.path: VALUE_NOT_IN_LIST: 'color' is not "
                "translation, rotation, scale or weights");
    // 'pointer' without KHR_animation_pointer in extensionsUsed is an unknown path too.
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 2, "path": "pointer"}}])"),
                a.blob, "VALUE_NOT_IN_LIST: 'pointer'");
    // Weights of a node whose mesh has no targets, and of a node without a mesh.
    expectFatal(
        a.doc(samplers, R"([{"sampler": 1, "target": {"node": 2, "path": "weights"}}])"), a.blob,
        "animations[0].channels[0].target: ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS: "
        "animates the weights of node 2, whose mesh 1 has no morph targets");
    expectFatal(a.doc(samplers, R"([{"sampler": 1, "target": {"node": 3, "path": "weights"}}])"),
                a.blob,
                "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS: animates the weights of "
                "node 3, which has no mesh");
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 1, "path": "scale"}}])"),
                a.blob, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX: animates the scale of node 1");
    expectFatal(a.doc(samplers, R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}},
                                    {"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                a.blob, "animations[0].channels[1].target: ANIMATION_DUPLICATE_TARGETS: channel 0");
    // The valid channel loads.
    std::string error;
    EXPECT_TRUE(loadDoc("animation", a.doc(samplers, R"([{"sampler": 1, "target": {"node": 0,
                                                              "path": "weights"}}])"),
                        a.blob, &error))
        << error;
}

TEST(GltfAnimationRules, samplers) {
    AnimationDoc a;
    const int times = a.add("SCALAR", {-1, 1});
    const int vectors = a.add("VEC3", {0, 0, 0, 1, 1, 1});
    const int rotations = a.add("VEC4", {0, 0, 0, 1, 0, 0, 0, 1.5f});
    const int zero = a.add("VEC4", {0, 0, 0, 1, 0, 0, 0, 0});
    const auto sampler = [&](int input, int output) {
        return "[{\"input\": " + std::to_string(input) + ", \"output\": " + std::to_string(output) +
               "}]";
    };
    expectRecoverable(a.doc(sampler(times, vectors),
                            R"([{"sampler": 0, "target": {"node": 2, "path": "translation"}}])"),
                      a.blob, "animation 0 sampler 0: ACCESSOR_ANIMATION_INPUT_NEGATIVE");
    const int positive = a.add("SCALAR", {0, 1});
    expectRecoverable(
        a.doc(sampler(positive, rotations),
              R"([{"sampler": 0, "target": {"node": 2, "path": "rotation"}}])"),
        a.blob,
        "animation 0 sampler 0: ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION: key 1 "
        "has length 1.5");
    expectFatal(a.doc(sampler(positive, zero),
                      R"([{"sampler": 0, "target": {"node": 2, "path": "rotation"}}])"),
                a.blob, "animation 0 sampler 0: ROTATION_NON_UNIT: key 1 is a zero quaternion");
    expectFatal(a.doc(sampler(vectors, vectors),
                      R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                a.blob, "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT");
    expectFatal(a.doc(sampler(positive, positive),
                      R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                a.blob, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT");
}

TEST(GltfAnimationRules, samplerAccessorWithStride) {
    AnimationDoc a;
    const int times = a.add("SCALAR", {0, 1});
    const int vectors = a.add("VEC3", {0, 0, 0, 1, 1, 1});
    a.views = replaceAll(a.views, R"("byteLength": 8})", R"("byteLength": 8, "byteStride": 4})");
    expectRecoverable(a.doc("[{\"input\": " + std::to_string(times) +
                                ", \"output\": " + std::to_string(vectors) + "}]",
                            R"([{"sampler": 0, "target": {"node": 2, "path": "scale"}}])"),
                      a.blob, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE");
}

}  // namespace
}  // namespace morph::io
