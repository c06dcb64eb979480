// Writes the glTF 2.0 binary file (GLB) that docs/PERFORMANCE.md benches with `vkmorph bench
// FILE`: N vertices as N / 3 small separate triangles (no vertex shared, so every path shades
// each vertex once), normals +Z, and K POSITION morph targets of core::makeBenchMesh's smooth
// random deltas (every vertex moves), plus an animation of the K weights over one second, all
// of them nonzero at every time, so `--frames` draws every target active.
//
//   vkmorph_make_bench_gltf OUT.glb [VERTICES [TARGETS]]   (default 1000000 and 8)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bench_mesh.h"
#include "tools/gltf_writer.h"

namespace {

using morph::gltf_writer::kFloat;
using morph::gltf_writer::kUnsignedInt;
using Json = nlohmann::ordered_json;

struct Writer {
    std::vector<uint8_t> bin;
    Json bufferViews = Json::array();
    Json accessors = Json::array();

    // One tightly packed accessor of `count` elements of `type`; returns its index.
    size_t add(const std::vector<float>& values, uint32_t count, const char* type,
               int componentType, int target, bool bounds) {
        while (bin.size() % 4 != 0) {
            bin.push_back(0);
        }
        const size_t offset = bin.size();
        for (float value : values) {
            morph::gltf_writer::appendComponent(bin, componentType, value);
        }
        Json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}};
        if (target != 0) {
            view["target"] = target;
        }
        bufferViews.push_back(view);
        Json accessor = {{"bufferView", bufferViews.size() - 1},
                         {"componentType", componentType},
                         {"count", count},
                         {"type", type}};
        if (bounds) {
            // POSITION accessors carry their bounds (glTF 2.0 section 3.7.2.1).
            std::vector<float> lo(3, INFINITY);
            std::vector<float> hi(3, -INFINITY);
            for (size_t i = 0; i < values.size(); ++i) {
                lo[i % 3] = std::min(lo[i % 3], values[i]);
                hi[i % 3] = std::max(hi[i % 3], values[i]);
            }
            accessor["min"] = lo;
            accessor["max"] = hi;
        }
        accessors.push_back(accessor);
        return accessors.size() - 1;
    }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 4) {
        std::fprintf(stderr, "usage: vkmorph_make_bench_gltf OUT.glb [VERTICES [TARGETS]]\n");
        return 2;
    }
    const uint32_t vertices =
        argc > 2 ? static_cast<uint32_t>(std::strtoul(argv[2], nullptr, 10)) : 1000000;
    const uint32_t targets =
        argc > 3 ? static_cast<uint32_t>(std::strtoul(argv[3], nullptr, 10)) : 8;
    if (vertices < 3 || targets < 1) {
        std::fprintf(stderr, "vkmorph_make_bench_gltf: need at least 3 vertices and 1 target\n");
        return 2;
    }
    const uint32_t triangles = vertices / 3;
    const auto columns =
        static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(triangles))));
    const float cell = 2.0f / static_cast<float>(columns);
    std::vector<float> positions;
    std::vector<float> normals;
    positions.reserve(size_t{vertices} * 3);
    for (uint32_t v = 0; v < vertices; ++v) {
        // Triangle t's corners in its grid cell; a last vertex or two without a triangle sit
        // at the origin.
        const uint32_t t = v / 3;
        const float x = t < triangles ? -1.0f + cell * static_cast<float>(t % columns) : 0.0f;
        const float y = t < triangles ? -1.0f + cell * static_cast<float>(t / columns) : 0.0f;
        const uint32_t corner = v % 3;
        positions.insert(positions.end(), {x + (corner == 1 ? 0.8f * cell : 0.0f),
                                           y + (corner == 2 ? 0.8f * cell : 0.0f), 0.0f});
        normals.insert(normals.end(), {0.0f, 0.0f, 1.0f});
    }
    std::vector<float> indices(size_t{triangles} * 3);
    for (size_t i = 0; i < indices.size(); ++i) {
        indices[i] = static_cast<float>(i);
    }
    const morph::MorphMesh deltas =
        morph::makeBenchMesh({vertices, targets, 1.0, 0x5EEDull + vertices * 31ull + targets});

    Writer writer;
    constexpr int kArrayBuffer = 34962;
    constexpr int kElementArrayBuffer = 34963;
    const size_t position = writer.add(positions, vertices, "VEC3", kFloat, kArrayBuffer, true);
    const size_t normal = writer.add(normals, vertices, "VEC3", kFloat, kArrayBuffer, false);
    const size_t index = writer.add(indices, static_cast<uint32_t>(indices.size()), "SCALAR",
                                    kUnsignedInt, kElementArrayBuffer, false);
    Json morphTargets = Json::array();
    for (const morph::MorphTarget& target : deltas.targets) {
        std::vector<float> values;
        values.reserve(size_t{vertices} * 3);
        for (const morph::VertexDelta& d : target.deltas) {
            values.insert(values.end(), {d.position.x, d.position.y, d.position.z});
        }
        morphTargets.push_back(
            {{"POSITION", writer.add(values, vertices, "VEC3", kFloat, kArrayBuffer, true)}});
    }
    // Weights at t = 0, 0.5 and 1 s: each in [0.2, 0.8], never zero on the way.
    std::vector<float> times = {0.0f, 0.5f, 1.0f};
    std::vector<float> weights;
    for (int key = 0; key < 3; ++key) {
        for (uint32_t k = 0; k < targets; ++k) {
            weights.push_back(0.5f + 0.3f * std::sin(1.3f * static_cast<float>(k) +
                                                     2.1f * static_cast<float>(key)));
        }
    }
    const size_t input = writer.add(times, 3, "SCALAR", kFloat, 0, false);
    writer.accessors[input]["min"] = {0.0f};
    writer.accessors[input]["max"] = {1.0f};
    const size_t output =
        writer.add(weights, static_cast<uint32_t>(weights.size()), "SCALAR", kFloat, 0, false);

    Json root;
    root["asset"] = {{"version", "2.0"}, {"generator", "vkmorph_make_bench_gltf"}};
    root["scene"] = 0;
    root["scenes"] = Json::array({{{"nodes", {0}}}});
    root["nodes"] = Json::array({{{"mesh", 0}}});
    Json primitive = {{"attributes", {{"POSITION", position}, {"NORMAL", normal}}},
                      {"indices", index},
                      {"targets", morphTargets}};
    root["meshes"] = Json::array({{{"primitives", Json::array({primitive})},
                                   {"weights", std::vector<float>(targets, 0.5f)}}});
    root["animations"] = Json::array(
        {{{"samplers", Json::array({{{"input", input}, {"output", output}}})},
          {"channels",
           Json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
    root["buffers"] = Json::array({{{"byteLength", writer.bin.size()}}});
    root["bufferViews"] = writer.bufferViews;
    root["accessors"] = writer.accessors;

    const std::string glb = morph::gltf_writer::glb(root.dump(), writer.bin);
    std::ofstream out(argv[1], std::ios::binary);
    out.write(glb.data(), static_cast<std::streamsize>(glb.size()));
    if (!out) {
        std::fprintf(stderr, "vkmorph_make_bench_gltf: cannot write %s\n", argv[1]);
        return 1;
    }
    std::printf("%s: %u vertices, %u triangles, %u POSITION targets, %zu bytes\n", argv[1],
                vertices, triangles, targets, glb.size());
    return 0;
}
