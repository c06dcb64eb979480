// vkmorph_make_gltf_assets OUTPUT_DIR: writes the small glTF 2.0 test assets committed in
// assets/gltf/, each aimed at one part of the loader and of evaluateAsset: sparse targets,
// weight animations, node weights and transforms, many targets, KHR_mesh_quantization, strips,
// fans and points with an external buffer, a GLB hierarchy, skins with morph targets, and a white
// morphing sphere.
//
// The output must be byte-identical on every run, so that regenerating never produces a spurious
// diff: no randomness, geometry built in double from exact operations and converted to float
// when written, buffers encoded little-endian byte by byte, and JSON written with a fixed key
// order (ordered_json) and fixed indentation. Values are dyadic where it costs nothing, so the
// floats in the buffers and the min/max in the JSON are exact and the tests can compare exactly.
//
// tests/io/gltf_assets_test.cpp recomputes the expected numbers from the same formulas; change
// both together.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/gltf_loader.h"
#include "tools/gltf_writer.h"

namespace {

using Json = nlohmann::ordered_json;
using Bytes = std::vector<uint8_t>;

constexpr const char* kGenerator = "vkmorph_make_gltf_assets (tools/make_gltf_assets.cpp)";

using morph::gltf_writer::kByte;
using morph::gltf_writer::kFloat;
using morph::gltf_writer::kShort;
using morph::gltf_writer::kUnsignedByte;
using morph::gltf_writer::kUnsignedShort;

// bufferView targets and primitive modes.
constexpr int kNoTarget = 0;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kModePoints = 0;
constexpr int kModeTriangleStrip = 5;
constexpr int kModeTriangleFan = 6;

int typeComponents(std::string_view type) {
    if (type == "SCALAR") {
        return 1;
    }
    if (type == "VEC2") {
        return 2;
    }
    if (type == "VEC3") {
        return 3;
    }
    return 4;  // VEC4
}

// The value a reader decodes from the buffer for `value`: floats are rounded to single precision
// here, integers are stored exactly (callers pass integral values for integer types).
double storedValue(int componentType, double value) {
    return componentType == kFloat ? static_cast<double>(static_cast<float>(value)) : value;
}

// `values` as elements of `components` components each, each element padded to `stride` bytes
// (0: tightly packed). Padding exists because vertex attributes must start on 4-byte
// boundaries, which a SHORT or BYTE VEC3 alone does not give.
Bytes encode(const std::vector<double>& values, int componentType, int components, int stride) {
    const int elementSize =
        static_cast<int>(morph::io::gltfComponentSize(componentType)) * components;
    const int step = stride == 0 ? elementSize : stride;
    Bytes out;
    for (size_t i = 0; i < values.size(); i += static_cast<size_t>(components)) {
        for (int c = 0; c < components; ++c) {
            morph::gltf_writer::appendComponent(out, componentType,
                                                values[i + static_cast<size_t>(c)]);
        }
        for (int pad = elementSize; pad < step; ++pad) {
            out.push_back(0);
        }
    }
    return out;
}

// Per-component min and max of the values as stored (the spec wants the decoded values, and the
// raw integers for integer component types, even normalized ones).
std::pair<Json, Json> bounds(const std::vector<double>& values, int componentType, int components) {
    std::vector<double> lo(static_cast<size_t>(components), std::numeric_limits<double>::max());
    std::vector<double> hi(static_cast<size_t>(components), -std::numeric_limits<double>::max());
    for (size_t i = 0; i < values.size(); ++i) {
        const size_t c = i % static_cast<size_t>(components);
        const double v = storedValue(componentType, values[i]);
        lo[c] = std::min(lo[c], v);
        hi[c] = std::max(hi[c], v);
    }
    Json min = Json::array();
    Json max = Json::array();
    for (size_t c = 0; c < lo.size(); ++c) {
        // Integers go into the JSON as integers, so "max": [643] rather than [643.0].
        if (componentType == kFloat) {
            min.push_back(lo[c]);
            max.push_back(hi[c]);
        } else {
            min.push_back(static_cast<int64_t>(lo[c]));
            max.push_back(static_cast<int64_t>(hi[c]));
        }
    }
    return {min, max};
}

// One buffer's worth of bufferViews and accessors, built up front to back.
class Builder {
public:
    // A bufferView over `data`, started on a 4-byte boundary so that every accessor offset
    // inside it that is a multiple of 4 is aligned in the buffer too.
    int addView(const Bytes& data, int target, int byteStride) {
        while (mBin.size() % 4 != 0) {
            mBin.push_back(0);
        }
        Json view;
        view["buffer"] = 0;
        view["byteOffset"] = mBin.size();
        view["byteLength"] = data.size();
        if (byteStride != 0) {
            view["byteStride"] = byteStride;
        }
        if (target != kNoTarget) {
            view["target"] = target;
        }
        mBin.insert(mBin.end(), data.begin(), data.end());
        mViews.push_back(std::move(view));
        return static_cast<int>(mViews.size()) - 1;
    }

    int addAccessor(Json accessor) {
        mAccessors.push_back(std::move(accessor));
        return static_cast<int>(mAccessors.size()) - 1;
    }

    // An accessor over a part of an existing bufferView; min/max when withBounds.
    int addViewAccessor(int view, size_t byteOffset, const std::vector<double>& values,
                        int componentType, const char* type, bool normalized, bool withBounds) {
        const int components = typeComponents(type);
        Json accessor;
        accessor["bufferView"] = view;
        if (byteOffset != 0) {
            accessor["byteOffset"] = byteOffset;
        }
        accessor["componentType"] = componentType;
        if (normalized) {
            accessor["normalized"] = true;
        }
        accessor["count"] = values.size() / static_cast<size_t>(components);
        accessor["type"] = type;
        if (withBounds) {
            auto [min, max] = bounds(values, componentType, components);
            accessor["min"] = std::move(min);
            accessor["max"] = std::move(max);
        }
        return addAccessor(std::move(accessor));
    }

    // A dense accessor in a bufferView of its own.
    int addDense(const std::vector<double>& values, int componentType, const char* type, int target,
                 bool normalized = false, bool withBounds = false, int stride = 0) {
        const int view =
            addView(encode(values, componentType, typeComponents(type), stride), target, stride);
        return addViewAccessor(view, 0, values, componentType, type, normalized, withBounds);
    }

    // A sparse FLOAT accessor without bufferView (zeros, then the substitutions), with its
    // indices and values read from existing bufferViews at the given offsets.
    int addSparseAt(size_t count, const char* type, const std::vector<uint32_t>& indices,
                    const std::vector<double>& values, int indexType, int indexView,
                    size_t indexOffset, int valueView, size_t valueOffset) {
        const int components = typeComponents(type);
        std::vector<double> dense(count * static_cast<size_t>(components), 0.0);
        for (size_t i = 0; i < indices.size(); ++i) {
            for (int c = 0; c < components; ++c) {
                const size_t slot = static_cast<size_t>(c);
                dense[indices[i] * static_cast<size_t>(components) + slot] =
                    values[i * static_cast<size_t>(components) + slot];
            }
        }
        Json indicesJson;
        indicesJson["bufferView"] = indexView;
        if (indexOffset != 0) {
            indicesJson["byteOffset"] = indexOffset;
        }
        indicesJson["componentType"] = indexType;
        Json valuesJson;
        valuesJson["bufferView"] = valueView;
        if (valueOffset != 0) {
            valuesJson["byteOffset"] = valueOffset;
        }
        Json sparse;
        sparse["count"] = indices.size();
        sparse["indices"] = std::move(indicesJson);
        sparse["values"] = std::move(valuesJson);

        Json accessor;
        accessor["componentType"] = kFloat;
        accessor["count"] = count;
        accessor["type"] = type;
        // Sparse POSITION targets need min/max too, taken after substitution.
        auto [min, max] = bounds(dense, kFloat, components);
        accessor["min"] = std::move(min);
        accessor["max"] = std::move(max);
        accessor["sparse"] = std::move(sparse);
        return addAccessor(std::move(accessor));
    }

    // The same with the indices and values in bufferViews of their own.
    int addSparse(size_t count, const char* type, const std::vector<uint32_t>& indices,
                  const std::vector<double>& values, int indexType) {
        std::vector<double> indexValues(indices.begin(), indices.end());
        // Sparse indices and values are not vertex data: their bufferViews have no target.
        const int indexView = addView(encode(indexValues, indexType, 1, 0), kNoTarget, 0);
        const int valueView = addView(encode(values, kFloat, 1, 0), kNoTarget, 0);
        return addSparseAt(count, type, indices, values, indexType, indexView, 0, valueView, 0);
    }

    // Moves the views and accessors into `root` and returns the buffer's bytes, padded to a
    // multiple of 4 (which the GLB BIN chunk needs anyway). `uri` empty: the GLB BIN chunk.
    Bytes finish(Json& root, const std::string& uri) {
        while (mBin.size() % 4 != 0) {
            mBin.push_back(0);
        }
        root["accessors"] = std::move(mAccessors);
        root["bufferViews"] = std::move(mViews);
        Json buffer;
        buffer["byteLength"] = mBin.size();
        if (!uri.empty()) {
            buffer["uri"] = uri;
        }
        root["buffers"] = Json::array({std::move(buffer)});
        return mBin;
    }

    // Embeds the buffer as a data URI and returns the .gltf text.
    std::string finishEmbedded(Json& root) {
        const Bytes bin = finish(root, "");
        root["buffers"][0]["uri"] = morph::gltf_writer::dataUri(bin);
        return root.dump(2) + "\n";
    }

private:
    Bytes mBin;
    Json mViews = Json::array();
    Json mAccessors = Json::array();
};

Json makeRoot() {
    Json root;
    root["asset"] = {{"version", "2.0"}, {"generator", kGenerator}};
    return root;
}

// An n x n vertex grid in the z = 0 plane, spacing `spacing`, centred on the origin, normals +Z.
// Vertex j * n + i sits at column i (x) and row j (y); each cell is two counter-clockwise
// triangles (seen from +Z): (a, b, d) and (a, d, c) with a = j * n + i, b = a + 1, c = a + n,
// d = c + 1.
struct Grid {
    std::vector<double> positions;
    std::vector<double> normals;
    std::vector<double> indices;
};

Grid makeGrid(int n, double spacing) {
    Grid grid;
    const double half = 0.5 * static_cast<double>(n - 1);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            grid.positions.push_back((static_cast<double>(i) - half) * spacing);
            grid.positions.push_back((static_cast<double>(j) - half) * spacing);
            grid.positions.push_back(0.0);
            grid.normals.insert(grid.normals.end(), {0.0, 0.0, 1.0});
        }
    }
    for (int j = 0; j + 1 < n; ++j) {
        for (int i = 0; i + 1 < n; ++i) {
            const int a = j * n + i;
            const int b = a + 1;
            const int c = a + n;
            const int d = c + 1;
            for (int index : {a, b, d, a, d, c}) {
                grid.indices.push_back(static_cast<double>(index));
            }
        }
    }
    return grid;
}

// A TRIANGLES primitive for `grid` with POSITION (min/max), NORMAL and UNSIGNED_SHORT indices.
Json gridPrimitive(Builder& builder, const Grid& grid) {
    Json primitive;
    primitive["attributes"]["POSITION"] =
        builder.addDense(grid.positions, kFloat, "VEC3", kArrayBuffer, false, true);
    primitive["attributes"]["NORMAL"] =
        builder.addDense(grid.normals, kFloat, "VEC3", kArrayBuffer);
    primitive["indices"] =
        builder.addDense(grid.indices, kUnsignedShort, "SCALAR", kElementArrayBuffer);
    return primitive;
}

Json weightsChannel(int sampler, int node) {
    Json channel;
    channel["sampler"] = sampler;
    channel["target"] = {{"node", node}, {"path", "weights"}};
    return channel;
}

Json sampler(int input, const char* interpolation, int output) {
    Json s;
    s["input"] = input;
    s["interpolation"] = interpolation;
    s["output"] = output;
    return s;
}

Json oneScene(Json nodes) {
    Json scene;
    scene["nodes"] = std::move(nodes);
    return Json::array({std::move(scene)});
}

struct OutputFile {
    std::string name;
    std::string bytes;
};

// a. Two sparse POSITION targets without bufferView on a 4 x 4 grid: "lift" moves vertices
// 1, 6, 11 by (0, 0, 0.25 (m + 1)) with UNSIGNED_BYTE indices, "push" moves 4, 9, 14 by
// (0.125 (m + 1), -0.0625 (m + 1), 0) with UNSIGNED_SHORT indices (m: 0, 1, 2).
OutputFile makeSparseTargets() {
    Builder builder;
    Json root = makeRoot();
    const Grid grid = makeGrid(4, 0.5);
    Json primitive = gridPrimitive(builder, grid);

    std::vector<double> lift;
    std::vector<double> push;
    for (int m = 0; m < 3; ++m) {
        const double step = static_cast<double>(m + 1);
        lift.insert(lift.end(), {0.0, 0.0, 0.25 * step});
        push.insert(push.end(), {0.125 * step, -0.0625 * step, 0.0});
    }
    Json targets = Json::array();
    targets.push_back(
        {{"POSITION", builder.addSparse(16, "VEC3", {1, 6, 11}, lift, kUnsignedByte)}});
    targets.push_back(
        {{"POSITION", builder.addSparse(16, "VEC3", {4, 9, 14}, push, kUnsignedShort)}});
    primitive["targets"] = std::move(targets);

    Json mesh;
    mesh["name"] = "sparse_grid";
    mesh["primitives"] = Json::array({std::move(primitive)});
    mesh["weights"] = {0.5, 1.0};
    mesh["extras"]["targetNames"] = {"lift", "push"};

    root["scene"] = 0;
    root["scenes"] = oneScene({0});
    root["nodes"] = Json::array({{{"name", "sparse_grid"}, {"mesh", 0}}});
    root["meshes"] = Json::array({std::move(mesh)});
    return {"sparse_targets.gltf", builder.finishEmbedded(root)};
}

// b. Three dense targets on a 4 x 4 grid (vertex i + 4 j at (x, y, 0)): target 0 moves by
// (0, 0, 0.125 i), target 1 by (0, 0, 0.125 j), target 2 by (0.25 x, 0.25 y, 0). Animation
// "cubic" (CUBICSPLINE, keys at 0, 0.5, 1.5, 2) and "step" (STEP, keys at 0, 1, 2) drive node 0.
constexpr double kCubicTimes[4] = {0.0, 0.5, 1.5, 2.0};
constexpr double kCubicValues[4][3] = {{0, 0, 0}, {1, 0.5, 0.25}, {0.25, 1, 0.5}, {0, 0.75, 1}};
constexpr double kCubicInTangents[4][3] = {
    {0.5, -0.5, 1}, {-1, 0.25, 0.5}, {0.75, -0.25, -1}, {1, -1, 0.5}};
constexpr double kCubicOutTangents[4][3] = {
    {1, 0.5, -0.5}, {0.5, -0.75, 0.25}, {-0.5, 1, 0.75}, {0.25, 0.5, -0.25}};
constexpr double kStepTimes[3] = {0.0, 1.0, 2.0};
constexpr double kStepValues[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0.5, 1}};

OutputFile makeWeightsAnimation() {
    Builder builder;
    Json root = makeRoot();
    const Grid grid = makeGrid(4, 0.5);
    Json primitive = gridPrimitive(builder, grid);

    std::vector<std::vector<double>> deltas(3);
    for (int v = 0; v < 16; ++v) {
        const double i = static_cast<double>(v % 4);
        const double j = static_cast<double>(v / 4);
        const double x = grid.positions[static_cast<size_t>(3 * v)];
        const double y = grid.positions[static_cast<size_t>(3 * v + 1)];
        deltas[0].insert(deltas[0].end(), {0.0, 0.0, 0.125 * i});
        deltas[1].insert(deltas[1].end(), {0.0, 0.0, 0.125 * j});
        deltas[2].insert(deltas[2].end(), {0.25 * x, 0.25 * y, 0.0});
    }
    Json targets = Json::array();
    for (const std::vector<double>& d : deltas) {
        targets.push_back(
            {{"POSITION", builder.addDense(d, kFloat, "VEC3", kArrayBuffer, false, true)}});
    }
    primitive["targets"] = std::move(targets);

    // CUBICSPLINE output: per key, in-tangent, value, out-tangent (3 weights each).
    std::vector<double> cubicOut;
    for (int k = 0; k < 4; ++k) {
        cubicOut.insert(cubicOut.end(), std::begin(kCubicInTangents[k]),
                        std::end(kCubicInTangents[k]));
        cubicOut.insert(cubicOut.end(), std::begin(kCubicValues[k]), std::end(kCubicValues[k]));
        cubicOut.insert(cubicOut.end(), std::begin(kCubicOutTangents[k]),
                        std::end(kCubicOutTangents[k]));
    }
    std::vector<double> stepOut;
    for (const auto& key : kStepValues) {
        stepOut.insert(stepOut.end(), std::begin(key), std::end(key));
    }
    // Sampler inputs need min/max (spec 3.11).
    const int cubicIn = builder.addDense({std::begin(kCubicTimes), std::end(kCubicTimes)}, kFloat,
                                         "SCALAR", kNoTarget, false, true);
    const int cubicOutAccessor = builder.addDense(cubicOut, kFloat, "SCALAR", kNoTarget);
    const int stepIn = builder.addDense({std::begin(kStepTimes), std::end(kStepTimes)}, kFloat,
                                        "SCALAR", kNoTarget, false, true);
    const int stepOutAccessor = builder.addDense(stepOut, kFloat, "SCALAR", kNoTarget);

    Json cubic;
    cubic["name"] = "cubic";
    cubic["channels"] = Json::array({weightsChannel(0, 0)});
    cubic["samplers"] = Json::array({sampler(cubicIn, "CUBICSPLINE", cubicOutAccessor)});
    Json step;
    step["name"] = "step";
    step["channels"] = Json::array({weightsChannel(0, 0)});
    step["samplers"] = Json::array({sampler(stepIn, "STEP", stepOutAccessor)});

    Json mesh;
    mesh["name"] = "animated_grid";
    mesh["primitives"] = Json::array({std::move(primitive)});

    // A perspective camera (no zfar: infinite) 3.5 in front of the grid, turned 8 degrees about
    // Y so that it looks back at the grid's centre from x = 0.5: `render --gltf-camera 0`.
    root["cameras"] = Json::array({{{"name", "front"},
                                    {"type", "perspective"},
                                    {"perspective", {{"yfov", 0.6}, {"znear", 0.05}}}}});
    root["scene"] = 0;
    root["scenes"] = oneScene({0, 1});
    root["nodes"] = Json::array({{{"name", "animated_grid"}, {"mesh", 0}},
                                 {{"name", "front_camera"},
                                  {"camera", 0},
                                  {"translation", {0.5, 0.3, 3.5}},
                                  {"rotation", {0.0, 0.0697565, 0.0, 0.9975641}}}});
    root["meshes"] = Json::array({std::move(mesh)});
    root["animations"] = Json::array({std::move(cubic), std::move(step)});
    return {"weights_animation.gltf", builder.finishEmbedded(root)};
}

// c. A 2 x 2 grid (spacing 1) with two dense targets, target 0 moving vertex v by
// (0, 0, 0.5 (v + 1)) and target 1 by (0.25 (v + 1), 0, 0); mesh.weights [0.25, 0.75].
// Node 0 (mesh weights) sits under node 3 (a `matrix`), node 1 (node.weights [1, 0]) under
// node 2 (TRS with a 90 degree turn about Z and non-uniform scale). Scene roots [2, 3], so the
// draw order (node 1, then node 0) differs from the node order.
OutputFile makeNodeWeights() {
    Builder builder;
    Json root = makeRoot();
    const Grid grid = makeGrid(2, 1.0);
    Json primitive = gridPrimitive(builder, grid);
    std::vector<double> lift;
    std::vector<double> slide;
    for (int v = 0; v < 4; ++v) {
        const double step = static_cast<double>(v + 1);
        lift.insert(lift.end(), {0.0, 0.0, 0.5 * step});
        slide.insert(slide.end(), {0.25 * step, 0.0, 0.0});
    }
    primitive["targets"] = Json::array(
        {{{"POSITION", builder.addDense(lift, kFloat, "VEC3", kArrayBuffer, false, true)}},
         {{"POSITION", builder.addDense(slide, kFloat, "VEC3", kArrayBuffer, false, true)}}});

    Json mesh;
    mesh["name"] = "shared_quad";
    mesh["primitives"] = Json::array({std::move(primitive)});
    mesh["weights"] = {0.25, 0.75};
    mesh["extras"]["targetNames"] = {"lift", "slide"};

    const double s = std::sqrt(0.5);  // correctly rounded, so deterministic
    Json nodes = Json::array();
    nodes.push_back(
        {{"name", "uses_mesh_weights"}, {"mesh", 0}, {"translation", {-2.0, 0.0, 0.0}}});
    nodes.push_back({{"name", "overrides_weights"},
                     {"mesh", 0},
                     {"translation", {2.0, 0.0, 0.0}},
                     {"weights", {1.0, 0.0}}});
    nodes.push_back({{"name", "trs_parent"},
                     {"children", {1}},
                     {"translation", {0.0, 1.0, 0.0}},
                     {"rotation", {0.0, 0.0, s, s}},
                     {"scale", {2.0, 1.0, 0.5}}});
    // Column-major: x -> 2x, y -> 2z, z -> -2y (90 degrees about X, uniform scale 2), then
    // translated by (0, 0, -3). Decomposable into TRS, as the spec requires.
    nodes.push_back(
        {{"name", "matrix_parent"},
         {"children", {0}},
         {"matrix",
          {2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, -3.0, 1.0}}});

    root["scene"] = 0;
    root["scenes"] = oneScene({2, 3});
    root["nodes"] = std::move(nodes);
    root["meshes"] = Json::array({std::move(mesh)});
    return {"node_weights.gltf", builder.finishEmbedded(root)};
}

// d. An 8 x 8 grid (spacing 0.25) with 1024 sparse targets: target k moves vertex k % 64 by
// (0, 0, (k + 1) / 4096). The accessors share one bufferView of indices 0..63 and one of all
// 1024 values, each pointing into them by byteOffset, which keeps the file small.
// mesh.weights: 1 at 0, 0.5 at 513, 0.25 at 1023, else 0. Animation "pulse" (LINEAR, keys at 0
// and 2): all weights 0, then target k at ((7 k) % 16) / 16.
constexpr int kManyTargets = 1024;

OutputFile makeTargets1024() {
    Builder builder;
    Json root = makeRoot();
    const Grid grid = makeGrid(8, 0.25);
    Json primitive = gridPrimitive(builder, grid);

    std::vector<double> indexValues;
    for (int v = 0; v < 64; ++v) {
        indexValues.push_back(static_cast<double>(v));
    }
    const int indexView = builder.addView(encode(indexValues, kUnsignedByte, 1, 0), kNoTarget, 0);
    std::vector<double> allValues;
    for (int k = 0; k < kManyTargets; ++k) {
        allValues.insert(allValues.end(), {0.0, 0.0, static_cast<double>(k + 1) / 4096.0});
    }
    const int valueView = builder.addView(encode(allValues, kFloat, 1, 0), kNoTarget, 0);

    Json targets = Json::array();
    std::vector<double> meshWeights(kManyTargets, 0.0);
    std::vector<double> pulse(2 * kManyTargets, 0.0);
    for (int k = 0; k < kManyTargets; ++k) {
        const auto vertex = static_cast<uint32_t>(k % 64);
        const std::vector<double> value = {0.0, 0.0, static_cast<double>(k + 1) / 4096.0};
        targets.push_back(
            {{"POSITION", builder.addSparseAt(64, "VEC3", {vertex}, value, kUnsignedByte, indexView,
                                              vertex, valueView, 12 * static_cast<size_t>(k))}});
        pulse[static_cast<size_t>(kManyTargets + k)] = static_cast<double>((7 * k) % 16) / 16.0;
    }
    meshWeights[0] = 1.0;
    meshWeights[513] = 0.5;
    meshWeights[1023] = 0.25;
    primitive["targets"] = std::move(targets);

    const int input = builder.addDense({0.0, 2.0}, kFloat, "SCALAR", kNoTarget, false, true);
    const int output = builder.addDense(pulse, kFloat, "SCALAR", kNoTarget);
    Json animation;
    animation["name"] = "pulse";
    animation["channels"] = Json::array({weightsChannel(0, 0)});
    animation["samplers"] = Json::array({sampler(input, "LINEAR", output)});

    Json mesh;
    mesh["name"] = "many_targets";
    mesh["primitives"] = Json::array({std::move(primitive)});
    mesh["weights"] = meshWeights;

    root["scene"] = 0;
    root["scenes"] = oneScene({0});
    root["nodes"] = Json::array({{{"name", "many_targets"}, {"mesh", 0}}});
    root["meshes"] = Json::array({std::move(mesh)});
    root["animations"] = Json::array({std::move(animation)});
    return {"targets_1024.gltf", builder.finishEmbedded(root)};
}

// e. KHR_mesh_quantization on a 3 x 3 grid. Intended positions: offset (5, -2, 1) plus
// (0.3217 i, 0.2511 j, 0.0173 i j); stored as SHORT round(1000 (p - offset)), and the node
// (scale 1/1000, translation = offset) maps them back, to within half a millimetre. Normals
// normalize(0.25 (i - 1), 0.25 (j - 1), 1) as BYTE normalized (round(127 n)). One target: a
// POSITION delta of (0, 0, 0.05 + 0.01 (i + j)) as SHORT round(1000 d), and a NORMAL delta of
// (0.125 i, -0.125 j, 0) as BYTE normalized. SHORT and BYTE VEC3 are padded to 8 and 4 bytes.
OutputFile makeQuantized() {
    Builder builder;
    Json root = makeRoot();
    root["extensionsUsed"] = {"KHR_mesh_quantization"};
    root["extensionsRequired"] = {"KHR_mesh_quantization"};

    std::vector<double> positions;
    std::vector<double> normals;
    std::vector<double> positionDeltas;
    std::vector<double> normalDeltas;
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
            const double di = static_cast<double>(i);
            const double dj = static_cast<double>(j);
            for (double local : {0.3217 * di, 0.2511 * dj, 0.0173 * di * dj}) {
                positions.push_back(std::nearbyint(1000.0 * local));
            }
            const double nx = 0.25 * (di - 1.0);
            const double ny = 0.25 * (dj - 1.0);
            const double length = std::sqrt(nx * nx + ny * ny + 1.0);
            for (double n : {nx / length, ny / length, 1.0 / length}) {
                normals.push_back(std::nearbyint(127.0 * n));
            }
            for (double d : {0.0, 0.0, 0.05 + 0.01 * (di + dj)}) {
                positionDeltas.push_back(std::nearbyint(1000.0 * d));
            }
            for (double d : {0.125 * di, -0.125 * dj, 0.0}) {
                normalDeltas.push_back(std::nearbyint(127.0 * d));
            }
        }
    }
    const Grid grid = makeGrid(3, 1.0);  // only for its triangles
    Json primitive;
    primitive["attributes"]["POSITION"] =
        builder.addDense(positions, kShort, "VEC3", kArrayBuffer, false, true, 8);
    primitive["attributes"]["NORMAL"] =
        builder.addDense(normals, kByte, "VEC3", kArrayBuffer, true, false, 4);
    primitive["indices"] =
        builder.addDense(grid.indices, kUnsignedShort, "SCALAR", kElementArrayBuffer);
    Json target;
    target["POSITION"] =
        builder.addDense(positionDeltas, kShort, "VEC3", kArrayBuffer, false, true, 8);
    target["NORMAL"] = builder.addDense(normalDeltas, kByte, "VEC3", kArrayBuffer, true, false, 4);
    primitive["targets"] = Json::array({std::move(target)});

    Json mesh;
    mesh["name"] = "quantized_grid";
    mesh["primitives"] = Json::array({std::move(primitive)});
    mesh["weights"] = {0.0};

    Json node;
    node["name"] = "dequantize";
    node["mesh"] = 0;
    node["translation"] = {5.0, -2.0, 1.0};
    node["scale"] = {0.001, 0.001, 0.001};

    root["scene"] = 0;
    root["scenes"] = oneScene({0});
    root["nodes"] = Json::array({std::move(node)});
    root["meshes"] = Json::array({std::move(mesh)});
    return {"quantized.gltf", builder.finishEmbedded(root)};
}

// f. One mesh, three primitives, buffer in strips_fans.bin:
//   0: TRIANGLE_STRIP, vertex n at (n / 2, 1 - n % 2, 0) (integer division), normals +Z,
//      POSITION and NORMAL interleaved (stride 24), not indexed; target: (0, 0, 0.125 (n + 1)).
//   1: TRIANGLE_FAN, centre (4, 0, 0) then rim (5, 0), (5, 1), (4, 1), (3, 1), (3, 0) at z = 0,
//      UNSIGNED_BYTE indices 0..5, no NORMAL (flat normals); target: (0, 0, 0.25 n).
//   2: POINTS, vertex n at (n, -2, 0), with a target (0, 0, 1) since every primitive of a mesh
//      must have the same number of targets; the loader skips it with a warning.
std::vector<OutputFile> makeStripsFans() {
    Builder builder;
    Json root = makeRoot();

    std::vector<double> stripPositions;
    std::vector<double> stripNormals;
    std::vector<double> stripDelta;
    Bytes interleaved;
    for (int n = 0; n < 6; ++n) {
        const std::vector<double> position = {static_cast<double>(n / 2),
                                              static_cast<double>(1 - n % 2), 0.0};
        const std::vector<double> normal = {0.0, 0.0, 1.0};
        for (const std::vector<double>* part : {&position, &normal}) {
            const Bytes bytes = encode(*part, kFloat, 3, 0);
            interleaved.insert(interleaved.end(), bytes.begin(), bytes.end());
        }
        stripPositions.insert(stripPositions.end(), position.begin(), position.end());
        stripNormals.insert(stripNormals.end(), normal.begin(), normal.end());
        stripDelta.insert(stripDelta.end(), {0.0, 0.0, 0.125 * static_cast<double>(n + 1)});
    }
    const int stripView = builder.addView(interleaved, kArrayBuffer, 24);
    Json strip;
    strip["attributes"]["POSITION"] =
        builder.addViewAccessor(stripView, 0, stripPositions, kFloat, "VEC3", false, true);
    strip["attributes"]["NORMAL"] =
        builder.addViewAccessor(stripView, 12, stripNormals, kFloat, "VEC3", false, false);
    strip["mode"] = kModeTriangleStrip;
    strip["targets"] = Json::array(
        {{{"POSITION", builder.addDense(stripDelta, kFloat, "VEC3", kArrayBuffer, false, true)}}});

    const std::vector<double> fanPositions = {4, 0, 0, 5, 0, 0, 5, 1, 0, 4, 1, 0, 3, 1, 0, 3, 0, 0};
    std::vector<double> fanDelta;
    for (int n = 0; n < 6; ++n) {
        fanDelta.insert(fanDelta.end(), {0.0, 0.0, 0.25 * static_cast<double>(n)});
    }
    Json fan;
    fan["attributes"]["POSITION"] =
        builder.addDense(fanPositions, kFloat, "VEC3", kArrayBuffer, false, true);
    fan["indices"] =
        builder.addDense({0, 1, 2, 3, 4, 5}, kUnsignedByte, "SCALAR", kElementArrayBuffer);
    fan["mode"] = kModeTriangleFan;
    fan["targets"] = Json::array(
        {{{"POSITION", builder.addDense(fanDelta, kFloat, "VEC3", kArrayBuffer, false, true)}}});

    std::vector<double> pointPositions;
    std::vector<double> pointDelta;
    for (int n = 0; n < 4; ++n) {
        pointPositions.insert(pointPositions.end(), {static_cast<double>(n), -2.0, 0.0});
        pointDelta.insert(pointDelta.end(), {0.0, 0.0, 1.0});
    }
    Json points;
    points["attributes"]["POSITION"] =
        builder.addDense(pointPositions, kFloat, "VEC3", kArrayBuffer, false, true);
    points["mode"] = kModePoints;
    points["targets"] = Json::array(
        {{{"POSITION", builder.addDense(pointDelta, kFloat, "VEC3", kArrayBuffer, false, true)}}});

    Json mesh;
    mesh["name"] = "strips_fans_points";
    mesh["primitives"] = Json::array({std::move(strip), std::move(fan), std::move(points)});

    root["scene"] = 0;
    root["scenes"] = oneScene({0});
    root["nodes"] = Json::array({{{"name", "strips_fans_points"}, {"mesh", 0}}});
    root["meshes"] = Json::array({std::move(mesh)});
    const Bytes bin = builder.finish(root, "strips_fans.bin");
    return {{"strips_fans.gltf", root.dump(2) + "\n"},
            {"strips_fans.bin", std::string(bin.begin(), bin.end())}};
}

// g. A GLB with scene roots [2, 1, 5]: node 2 (mesh 0, at (1, 0, 0)) has children [3, 4]; node 3
// (mesh 1, at (0, 2, 0)) has child 0 (mesh 2, at (0, 0, 3)); node 4 (mesh 2) scales by 2; node 1
// (mesh 1) sits at (-5, 0, 0). Draw order: nodes 2, 3, 0, 4, 1. Meshes: 0 a triangle (3
// vertices), 1 a 2 x 2 grid (4), 2 a 3 x 3 grid (9); each one dense target moving every vertex
// by (0, 0, 0.5 (mesh + 1)). Node 5 carries an orthographic camera.
OutputFile makeHierarchy() {
    Builder builder;
    Json root = makeRoot();

    Grid triangle;
    triangle.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    triangle.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    triangle.indices = {0, 1, 2};
    const Grid shapes[3] = {triangle, makeGrid(2, 1.0), makeGrid(3, 0.5)};
    const char* names[3] = {"triangle", "quad", "grid3"};
    Json meshes = Json::array();
    for (int m = 0; m < 3; ++m) {
        const Grid& shape = shapes[m];
        Json primitive = gridPrimitive(builder, shape);
        std::vector<double> delta;
        for (size_t v = 0; v < shape.positions.size() / 3; ++v) {
            delta.insert(delta.end(), {0.0, 0.0, 0.5 * static_cast<double>(m + 1)});
        }
        primitive["targets"] = Json::array(
            {{{"POSITION", builder.addDense(delta, kFloat, "VEC3", kArrayBuffer, false, true)}}});
        Json mesh;
        mesh["name"] = names[m];
        mesh["primitives"] = Json::array({std::move(primitive)});
        mesh["weights"] = {1.0};
        meshes.push_back(std::move(mesh));
    }

    Json nodes = Json::array();
    nodes.push_back({{"name", "leaf"}, {"mesh", 2}, {"translation", {0.0, 0.0, 3.0}}});
    nodes.push_back({{"name", "root_b"}, {"mesh", 1}, {"translation", {-5.0, 0.0, 0.0}}});
    nodes.push_back(
        {{"name", "root_a"}, {"mesh", 0}, {"children", {3, 4}}, {"translation", {1.0, 0.0, 0.0}}});
    nodes.push_back(
        {{"name", "child_a1"}, {"mesh", 1}, {"children", {0}}, {"translation", {0.0, 2.0, 0.0}}});
    nodes.push_back({{"name", "child_a2"}, {"mesh", 2}, {"scale", {2.0, 2.0, 2.0}}});
    // An orthographic camera in front of the whole hierarchy, looking down -Z.
    nodes.push_back({{"name", "ortho_camera"}, {"camera", 0}, {"translation", {-1.5, 1.5, 20.0}}});
    root["cameras"] = Json::array(
        {{{"name", "ortho"},
          {"type", "orthographic"},
          {"orthographic", {{"xmag", 5.0}, {"ymag", 5.0}, {"znear", 0.1}, {"zfar", 50.0}}}}});

    root["scene"] = 0;
    root["scenes"] = oneScene({2, 1, 5});
    root["nodes"] = std::move(nodes);
    root["meshes"] = std::move(meshes);
    const Bytes bin = builder.finish(root, "");
    return {"hierarchy.glb", morph::gltf_writer::glb(root.dump(2), bin)};
}

// ---------------------------------------------------------------------------------- skins

// A square tube along +Y: rings r = 0..4 at y = 0.5 r, corners (cx +- 0.25, z +- 0.25) in the
// order (+,+), (-,+), (-,-), (+,-) (counter-clockwise seen from +Y), vertex 4 r + c; normals
// point out through the corners. Each side of each segment is two counter-clockwise triangles
// seen from outside.
constexpr int kTubeRings = 5;
constexpr double kTubeCorners[4][2] = {{0.25, 0.25}, {-0.25, 0.25}, {-0.25, -0.25}, {0.25, -0.25}};

Grid makeTube(double cx) {
    Grid tube;
    const double n = 1.0 / std::sqrt(2.0);
    for (int r = 0; r < kTubeRings; ++r) {
        for (const auto& corner : kTubeCorners) {
            tube.positions.insert(tube.positions.end(), {cx + corner[0], 0.5 * r, corner[1]});
            tube.normals.insert(tube.normals.end(),
                                {corner[0] > 0 ? n : -n, 0.0, corner[1] > 0 ? n : -n});
        }
    }
    for (int r = 0; r + 1 < kTubeRings; ++r) {
        for (int c = 0; c < 4; ++c) {
            const int a = 4 * r + c;
            const int b = 4 * r + (c + 1) % 4;
            const int d = 4 * (r + 1) + (c + 1) % 4;
            const int e = 4 * (r + 1) + c;
            for (int index : {a, e, d, a, d, b}) {
                tube.indices.push_back(static_cast<double>(index));
            }
        }
    }
    return tube;
}

// The lower joint's weight of ring r: rings 0 and 1 follow the lower joint, ring 2 both halves,
// rings 3 and 4 the upper joint.
constexpr double kLowerWeight[kTubeRings] = {1.0, 1.0, 0.5, 0.0, 0.0};

Json translation(double x, double y, double z) {
    return Json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1});
}

// Inverse bind matrices: translations, column-major, 16 floats each.
int addTranslations(Builder& builder, const std::vector<glm::dvec3>& offsets) {
    std::vector<double> values;
    for (const glm::dvec3& t : offsets) {
        for (const auto& v : translation(t.x, t.y, t.z)) {
            values.push_back(v.get<double>());
        }
    }
    const int view = builder.addView(encode(values, kFloat, 1, 0), kNoTarget, 0);
    Json accessor;
    accessor["bufferView"] = view;
    accessor["componentType"] = kFloat;
    accessor["count"] = offsets.size();
    accessor["type"] = "MAT4";
    return builder.addAccessor(std::move(accessor));
}

// A rotation channel of `node` about `axis` (x, y or z as 0, 1, 2): keys at 0, 1 and 2 s of
// 0, `degrees` and 0.
void addSwing(Builder& builder, Json& animation, int node, int axis, double degrees) {
    const double half = degrees * std::acos(-1.0) / 360.0;
    std::vector<double> keys;
    for (double angle : {0.0, half, 0.0}) {
        double q[4] = {0.0, 0.0, 0.0, std::cos(angle)};
        q[axis] = std::sin(angle);
        keys.insert(keys.end(), std::begin(q), std::end(q));
    }
    const int input = builder.addDense({0.0, 1.0, 2.0}, kFloat, "SCALAR", kNoTarget, false, true);
    const int output = builder.addDense(keys, kFloat, "VEC4", kNoTarget);
    const int samplerIndex = static_cast<int>(animation["samplers"].size());
    animation["samplers"].push_back(sampler(input, "LINEAR", output));
    Json channel;
    channel["sampler"] = samplerIndex;
    channel["target"] = {{"node", node}, {"path", "rotation"}};
    animation["channels"].push_back(std::move(channel));
}

// d. Morph targets and a skin together: the tube (cx = 0) bends at the elbow while its middle
// ring bulges. Joints "shoulder" (node 0, at the origin) and its child "elbow" (node 1, at
// (0, 1, 0)); inverse bind matrices identity and T(0, -1, 0), so at rest every joint matrix is
// the identity. The skinned node "arm" (node 2) has a transform of its own (translation
// (5, 0, 0), a turn about Y, scale 2) under a parent "carrier" (node 3, translation (0, 3, 0)):
// neither may move the skinned mesh (§3.7.3). FLOAT weights, 4 influences (kLowerWeight). The
// target "bulge" moves ring 2 outward by (+-0.25, 0, +-0.25). Animation "bend": the elbow turns
// about Z by 0, 90, 0 degrees at 0, 1, 2 s, and the bulge's weight goes 0, 1, 0. Animation
// "reach" turns it about X instead, to 45 degrees at 1 s. A perspective camera (node 4) looks at
// the arm from +Z. One double-sided material ("clay"), since the tube is open at its ends.
OutputFile makeSkinnedMorph() {
    Builder builder;
    Json root = makeRoot();
    const Grid tube = makeTube(0.0);
    Json primitive = gridPrimitive(builder, tube);
    std::vector<double> joints;
    std::vector<double> weights;
    std::vector<double> bulge;
    for (int r = 0; r < kTubeRings; ++r) {
        for (const auto& corner : kTubeCorners) {
            joints.insert(joints.end(), {0, 1, 0, 0});
            weights.insert(weights.end(), {kLowerWeight[r], 1.0 - kLowerWeight[r], 0.0, 0.0});
            const double out = r == 2 ? 1.0 : 0.0;
            bulge.insert(bulge.end(), {out * corner[0], 0.0, out * corner[1]});
        }
    }
    primitive["attributes"]["JOINTS_0"] =
        builder.addDense(joints, kUnsignedByte, "VEC4", kArrayBuffer);
    primitive["attributes"]["WEIGHTS_0"] = builder.addDense(weights, kFloat, "VEC4", kArrayBuffer);
    primitive["targets"] = Json::array(
        {{{"POSITION", builder.addDense(bulge, kFloat, "VEC3", kArrayBuffer, false, true)}}});
    primitive["material"] = 0;
    Json mesh;
    mesh["name"] = "arm";
    mesh["primitives"] = Json::array({std::move(primitive)});
    mesh["weights"] = {0.0};
    mesh["extras"]["targetNames"] = {"bulge"};

    Json skin;
    skin["name"] = "arm_skin";
    skin["joints"] = {0, 1};
    skin["skeleton"] = 0;
    skin["inverseBindMatrices"] = addTranslations(builder, {{0, 0, 0}, {0, -1, 0}});

    Json animation;
    animation["name"] = "bend";
    animation["samplers"] = Json::array();
    animation["channels"] = Json::array();
    addSwing(builder, animation, 1, 2, 90.0);
    const int times = builder.addDense({0.0, 1.0, 2.0}, kFloat, "SCALAR", kNoTarget, false, true);
    const int bulgeWeights = builder.addDense({0.0, 1.0, 0.0}, kFloat, "SCALAR", kNoTarget);
    animation["samplers"].push_back(sampler(times, "LINEAR", bulgeWeights));
    animation["channels"].push_back(weightsChannel(1, 2));
    // "reach": the elbow turns about X, 0 then 45 degrees at 0 and 1 s, and stays there.
    Json reach;
    reach["name"] = "reach";
    const int reachTimes = builder.addDense({0.0, 1.0}, kFloat, "SCALAR", kNoTarget, false, true);
    const double half = std::acos(-1.0) / 8.0;
    const int reachKeys = builder.addDense(
        {0.0, 0.0, 0.0, 1.0, std::sin(half), 0.0, 0.0, std::cos(half)}, kFloat, "VEC4", kNoTarget);
    reach["samplers"] = Json::array({sampler(reachTimes, "LINEAR", reachKeys)});
    reach["channels"] =
        Json::array({{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}}});

    Json nodes = Json::array();
    nodes.push_back({{"name", "shoulder"}, {"children", {1}}});
    nodes.push_back({{"name", "elbow"}, {"translation", {0.0, 1.0, 0.0}}});
    nodes.push_back({{"name", "arm"},
                     {"mesh", 0},
                     {"skin", 0},
                     {"translation", {5.0, 0.0, 0.0}},
                     {"rotation", {0.0, 0.7071068, 0.0, 0.7071068}},
                     {"scale", {2.0, 2.0, 2.0}}});
    nodes.push_back({{"name", "carrier"}, {"children", {2}}, {"translation", {0.0, 3.0, 0.0}}});
    // A camera 5 in front of the arm's middle: `render --gltf-camera 0`.
    nodes.push_back({{"name", "front_camera"}, {"camera", 0}, {"translation", {0.0, 1.0, 5.0}}});
    root["cameras"] = Json::array({{{"name", "front"},
                                    {"type", "perspective"},
                                    {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}});
    root["materials"] = Json::array({{{"name", "clay"},
                                      {"pbrMetallicRoughness",
                                       {{"baseColorFactor", {0.85, 0.45, 0.25, 1.0}},
                                        {"metallicFactor", 0.0},
                                        {"roughnessFactor", 0.6}}},
                                      {"doubleSided", true}}});
    root["scene"] = 0;
    root["scenes"] = oneScene({0, 3, 4});
    root["nodes"] = std::move(nodes);
    root["meshes"] = Json::array({std::move(mesh)});
    root["skins"] = Json::array({std::move(skin)});
    root["animations"] = Json::array({std::move(animation), std::move(reach)});
    return {"skinned_morph.gltf", builder.finishEmbedded(root)};
}

// e. Several skins in one file, one skin moving two meshes, one mesh moved by two skins, and an
// unskinned mesh beside them. Chain a: "a_root" (node 0, at (-1, 0, 0)) and "a_tip" (node 1,
// its child at (0, 1, 0)); chain b: "b_root" (node 2, at (2, 0, 0)) and "b_tip" (node 3, at
// (0, 1, 0) below it). Skin 0 (a_root, a_tip) binds at rest: inverse bind matrices T(1, 0, 0)
// and T(1, -1, 0). Skin 1 (b_root, b_tip) was bound one unit left of its rest pose: T(-1, 0, 0)
// and T(-1, -1, 0), so at rest its joint matrices are T(1, 0, 0).
// Mesh 0, the tube at cx = -1, has 8 influences: JOINTS_0 = a_root four times with normalized
// UNSIGNED_BYTE weights, JOINTS_1 = a_tip four times with normalized UNSIGNED_SHORT weights,
// splitting each ring's weight (kLowerWeight, with 0.2 / 0.8 for ring 2, which bytes hold
// exactly: 51 / 255) over the four entries. Mesh 1, the tube at cx = 0, has 4 influences with
// normalized UNSIGNED_BYTE weights (255, 0), (51, 204), (0, 255). Node "tube_a" draws mesh 0 with
// skin 0, "tube_b" mesh 1 with skin 0, "tube_c" mesh 1 with skin 1 (at rest one unit right:
// x = 1), "plain" a 2 x 2 grid without a skin at (0, 3, 0). Animation "swing": a_tip turns about
// Z and b_tip about X, 0, 60, 0 degrees at 0, 1, 2 s.
constexpr double kLowerByteCodes[kTubeRings] = {255, 255, 51, 0, 0};

OutputFile makeSkinnedShared() {
    Builder builder;
    Json root = makeRoot();
    Json meshes = Json::array();
    for (int m = 0; m < 2; ++m) {
        const Grid tube = makeTube(m == 0 ? -1.0 : 0.0);
        Json primitive = gridPrimitive(builder, tube);
        std::vector<double> joints0;
        std::vector<double> joints1;
        std::vector<double> weights0;
        std::vector<double> weights1;
        for (int r = 0; r < kTubeRings; ++r) {
            const double lower = kLowerByteCodes[r];
            for (int c = 0; c < 4; ++c) {
                if (m == 0) {
                    // The ring's byte codes over four entries (63 or 64, 12 or 13 each), and the
                    // upper joint's share of 65535 likewise, so each vertex sums to 1.
                    const double upper = 257.0 * (255.0 - lower);  // 65535 = 257 * 255
                    joints0.insert(joints0.end(), {0, 0, 0, 0});
                    joints1.insert(joints1.end(), {1, 1, 1, 1});
                    for (int i = 0; i < 4; ++i) {
                        weights0.push_back(std::floor((lower + i) / 4.0));
                        weights1.push_back(std::floor((upper + i) / 4.0));
                    }
                } else {
                    joints0.insert(joints0.end(), {0, 1, 0, 0});
                    weights0.insert(weights0.end(), {lower, 255.0 - lower, 0.0, 0.0});
                }
            }
        }
        primitive["attributes"]["JOINTS_0"] =
            builder.addDense(joints0, kUnsignedByte, "VEC4", kArrayBuffer);
        primitive["attributes"]["WEIGHTS_0"] =
            builder.addDense(weights0, kUnsignedByte, "VEC4", kArrayBuffer, true);
        if (m == 0) {
            primitive["attributes"]["JOINTS_1"] =
                builder.addDense(joints1, kUnsignedShort, "VEC4", kArrayBuffer);
            primitive["attributes"]["WEIGHTS_1"] =
                builder.addDense(weights1, kUnsignedShort, "VEC4", kArrayBuffer, true);
        }
        Json mesh;
        mesh["name"] = m == 0 ? "tube_eight" : "tube_four";
        mesh["primitives"] = Json::array({std::move(primitive)});
        meshes.push_back(std::move(mesh));
    }
    Json plain;
    plain["name"] = "plain";
    plain["primitives"] = Json::array({gridPrimitive(builder, makeGrid(2, 0.5))});
    meshes.push_back(std::move(plain));

    Json skins = Json::array();
    skins.push_back({{"name", "a"},
                     {"joints", {0, 1}},
                     {"inverseBindMatrices", addTranslations(builder, {{1, 0, 0}, {1, -1, 0}})}});
    skins.push_back({{"name", "b"},
                     {"joints", {2, 3}},
                     {"inverseBindMatrices", addTranslations(builder, {{-1, 0, 0}, {-1, -1, 0}})}});

    Json animation;
    animation["name"] = "swing";
    animation["samplers"] = Json::array();
    animation["channels"] = Json::array();
    addSwing(builder, animation, 1, 2, 60.0);
    addSwing(builder, animation, 3, 0, 60.0);

    Json nodes = Json::array();
    nodes.push_back({{"name", "a_root"}, {"children", {1}}, {"translation", {-1.0, 0.0, 0.0}}});
    nodes.push_back({{"name", "a_tip"}, {"translation", {0.0, 1.0, 0.0}}});
    nodes.push_back({{"name", "b_root"}, {"children", {3}}, {"translation", {2.0, 0.0, 0.0}}});
    nodes.push_back({{"name", "b_tip"}, {"translation", {0.0, 1.0, 0.0}}});
    nodes.push_back({{"name", "tube_a"}, {"mesh", 0}, {"skin", 0}});
    nodes.push_back({{"name", "tube_b"}, {"mesh", 1}, {"skin", 0}});
    nodes.push_back({{"name", "tube_c"}, {"mesh", 1}, {"skin", 1}});
    nodes.push_back({{"name", "plain"}, {"mesh", 2}, {"translation", {0.0, 3.0, 0.0}}});
    root["scene"] = 0;
    root["scenes"] = oneScene({0, 2, 4, 5, 6, 7});
    root["nodes"] = std::move(nodes);
    root["meshes"] = std::move(meshes);
    root["skins"] = std::move(skins);
    root["animations"] = Json::array({std::move(animation)});
    return {"skinned_shared.gltf", builder.finishEmbedded(root)};
}

// ---------------------------------------------------------------------------- white sphere

// h. A white sphere that morphs: a UV sphere of radius 1 (kSphereRings x kSphereSegments quads,
// the poles' quads one triangle each, counter-clockwise seen from outside) with normals equal to
// its positions, one target "stretch" that scales y by 1.5 (POSITION (0, 0.5 y, 0), NORMAL the
// ellipsoid's normal (x, y / 2.25, z) normalized, less the sphere's), and an animation
// "stretch" (LINEAR, weights 0, 1, 0 at 0, 1, 2 s). Its one material is white, dielectric and
// half rough, the case that a plain clamp to [0, 1] blows out under the key light: the README's
// tone-map picture and the tone-map tests draw it.
constexpr int kSphereRings = 16;
constexpr int kSphereSegments = 32;

OutputFile makeWhiteSphere() {
    Builder builder;
    Json root = makeRoot();
    constexpr double kPi = 3.14159265358979323846;
    std::vector<double> positions;
    std::vector<double> normals;
    std::vector<double> positionDeltas;
    std::vector<double> normalDeltas;
    for (int j = 0; j <= kSphereRings; ++j) {
        const double theta = kPi * j / kSphereRings;  // from +Y down to -Y
        for (int i = 0; i <= kSphereSegments; ++i) {
            const double phi = 2.0 * kPi * i / kSphereSegments;
            const double x = std::sin(theta) * std::cos(phi);
            const double y = std::cos(theta);
            const double z = -std::sin(theta) * std::sin(phi);
            positions.insert(positions.end(), {x, y, z});
            normals.insert(normals.end(), {x, y, z});
            positionDeltas.insert(positionDeltas.end(), {0.0, 0.5 * y, 0.0});
            const double ny = y / 2.25;
            const double length = std::sqrt(x * x + ny * ny + z * z);
            normalDeltas.insert(normalDeltas.end(),
                                {x / length - x, ny / length - y, z / length - z});
        }
    }
    // Vertex (j, i) is j * (segments + 1) + i; with phi growing towards -Z, (a, c, b) and
    // (b, c, d) wind counter-clockwise seen from outside.
    std::vector<double> indices;
    const int row = kSphereSegments + 1;
    for (int j = 0; j < kSphereRings; ++j) {
        for (int i = 0; i < kSphereSegments; ++i) {
            const int a = j * row + i;
            const int b = a + 1;
            const int c = a + row;
            const int d = c + 1;
            if (j != 0) {
                indices.insert(indices.end(), {double(a), double(c), double(b)});
            }
            if (j + 1 != kSphereRings) {
                indices.insert(indices.end(), {double(b), double(c), double(d)});
            }
        }
    }
    Json primitive;
    primitive["attributes"]["POSITION"] =
        builder.addDense(positions, kFloat, "VEC3", kArrayBuffer, false, true);
    primitive["attributes"]["NORMAL"] = builder.addDense(normals, kFloat, "VEC3", kArrayBuffer);
    primitive["indices"] = builder.addDense(indices, kUnsignedShort, "SCALAR", kElementArrayBuffer);
    primitive["material"] = 0;
    primitive["targets"] = Json::array(
        {{{"POSITION", builder.addDense(positionDeltas, kFloat, "VEC3", kArrayBuffer, false, true)},
          {"NORMAL", builder.addDense(normalDeltas, kFloat, "VEC3", kArrayBuffer)}}});

    const int input = builder.addDense({0.0, 1.0, 2.0}, kFloat, "SCALAR", kNoTarget, false, true);
    const int output = builder.addDense({0.0, 1.0, 0.0}, kFloat, "SCALAR", kNoTarget);
    Json animation;
    animation["name"] = "stretch";
    animation["channels"] = Json::array({weightsChannel(0, 0)});
    animation["samplers"] = Json::array({sampler(input, "LINEAR", output)});

    Json mesh;
    mesh["name"] = "white_sphere";
    mesh["primitives"] = Json::array({std::move(primitive)});
    mesh["extras"]["targetNames"] = {"stretch"};
    root["materials"] = Json::array({{{"name", "white"},
                                      {"pbrMetallicRoughness",
                                       {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}},
                                        {"metallicFactor", 0.0},
                                        {"roughnessFactor", 0.5}}}}});
    root["scene"] = 0;
    root["scenes"] = oneScene({0});
    root["nodes"] = Json::array({{{"name", "white_sphere"}, {"mesh", 0}}});
    root["meshes"] = Json::array({std::move(mesh)});
    root["animations"] = Json::array({std::move(animation)});
    return {"white_sphere.gltf", builder.finishEmbedded(root)};
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr,
                     "usage: vkmorph_make_gltf_assets OUTPUT_DIR\n"
                     "writes the glTF test assets (sparse_targets.gltf, weights_animation.gltf,\n"
                     "node_weights.gltf, targets_1024.gltf, quantized.gltf, strips_fans.gltf\n"
                     "with strips_fans.bin, hierarchy.glb, skinned_morph.gltf,\n"
                     "skinned_shared.gltf, white_sphere.gltf)\n");
        return 2;
    }
    const std::filesystem::path outputDir = argv[1];
    std::error_code ec;
    std::filesystem::create_directories(outputDir, ec);
    if (ec) {
        std::fprintf(stderr, "vkmorph_make_gltf_assets: cannot create %s: %s\n", argv[1],
                     ec.message().c_str());
        return 1;
    }

    std::vector<OutputFile> files;
    files.push_back(makeSparseTargets());
    files.push_back(makeWeightsAnimation());
    files.push_back(makeNodeWeights());
    files.push_back(makeTargets1024());
    files.push_back(makeQuantized());
    for (OutputFile& file : makeStripsFans()) {
        files.push_back(std::move(file));
    }
    files.push_back(makeHierarchy());
    files.push_back(makeSkinnedMorph());
    files.push_back(makeSkinnedShared());
    files.push_back(makeWhiteSphere());

    for (const OutputFile& file : files) {
        const std::filesystem::path path = outputDir / file.name;
        std::string error;
        if (!morph::io::writeFileAtomically(path, file.bytes, &error)) {
            std::fprintf(stderr, "vkmorph_make_gltf_assets: %s\n", error.c_str());
            return 1;
        }
        std::printf("wrote %s (%zu bytes)\n", path.string().c_str(), file.bytes.size());
    }
    return 0;
}
