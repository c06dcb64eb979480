// A generated glTF for timing big meshes: `vertexCount` vertices as small separate triangles on a
// curved sheet, `targetCount` dense POSITION targets (smooth displacement fields) and a looping
// weights animation that moves every target on every frame. Written by tools/make_morph_sheet.cpp
// (the file that `bench FILE` and `render --frames` are timed on in docs/PERFORMANCE.md) and by
// the tests that run the render loop at two sizes (tests/gpu/frame_allocation_test.cpp).
//
// Deterministic: the same spec gives the same bytes. Geometry, for triangle t of T = ceil(N / 3)
// on a c x c grid of cells (c = ceil(sqrt(T))), cell (i, j) = (t mod c, t div c):
//     centre (x, y) = (-1 + (i + 1/2) 2/c, -1 + (j + 1/2) 2/c),  z = 0.3 sin(pi x) cos(pi y / 2)
//     corners at angles 90, 210 and 330 degrees around the centre, radius 0.8/c, in the XY plane
// (corner m of triangle t is vertex 3t + m; the last triangle wraps onto vertices 0 and 1 where
// N is not a multiple of 3). Target k moves vertex (x, y, z) by
//     amplitude * (sin(pi (k + 1) y / 2 + k), cos(pi (k + 2) x / 2 - k), sin(pi (x + y) + 2k))
// and its weight at time s of the animation (duration D) is 0.5 + 0.5 sin(2 pi (s / D + k / K)),
// sampled at `keyframes` times (LINEAR), so a loop of it is smooth and every target is active.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "tools/gltf_writer.h"

namespace morph::morph_sheet {

struct Spec {
    uint32_t vertexCount = 1000000;
    uint32_t targetCount = 8;
    double amplitude = 0.05;  // of each target's displacement; the sheet spans [-1, 1]^2
    double durationSeconds = 2.0;
    uint32_t keyframes = 17;
};

inline constexpr double kPi = 3.14159265358979323846;

// The neutral position of vertex v (see the header comment).
inline void sheetPosition(const Spec& spec, uint32_t v, double out[3]) {
    const uint32_t triangles = (spec.vertexCount + 2) / 3;
    const uint32_t cells = static_cast<uint32_t>(std::ceil(std::sqrt(double(triangles))));
    const uint32_t t = v / 3;
    const double cell = 2.0 / cells;
    const double x = -1.0 + (t % cells + 0.5) * cell;
    const double y = -1.0 + (t / cells + 0.5) * cell;
    const double angle = kPi / 2.0 + (v % 3) * 2.0 * kPi / 3.0;
    out[0] = x + 0.4 * cell * std::cos(angle);
    out[1] = y + 0.4 * cell * std::sin(angle);
    out[2] = 0.3 * std::sin(kPi * x) * std::cos(kPi * y / 2.0);
}

inline void sheetDelta(const Spec& spec, uint32_t k, const double p[3], double out[3]) {
    const double kk = k;
    out[0] = spec.amplitude * std::sin(kPi * (kk + 1.0) * p[1] / 2.0 + kk);
    out[1] = spec.amplitude * std::cos(kPi * (kk + 2.0) * p[0] / 2.0 - kk);
    out[2] = spec.amplitude * std::sin(kPi * (p[0] + p[1]) + 2.0 * kk);
}

// The file as GLB bytes (glTF 2.0 §4.4): one buffer, float positions, normals (+Z: every
// triangle lies in a plane z = const), uint32 indices, the targets and the animation.
inline std::string makeGlb(const Spec& spec) {
    using namespace gltf_writer;
    const uint32_t n = spec.vertexCount;
    const uint32_t kCount = spec.targetCount;
    std::vector<uint8_t> bin;
    bin.reserve(size_t{n} * 12 * (2 + kCount) + size_t{n} * 4 + 64);
    std::string views;
    std::string accessors;
    long viewCount = 0;
    long accessorCount = 0;
    auto addView = [&](size_t begin, int target) {
        views += std::string(views.empty() ? "" : ", ") + R"({"buffer": 0, "byteOffset": )" +
                 std::to_string(begin) + R"(, "byteLength": )" +
                 std::to_string(bin.size() - begin) +
                 (target != 0 ? R"(, "target": )" + std::to_string(target) : std::string()) + "}";
        return viewCount++;
    };
    auto addAccessor = [&](long view, int componentType, uint32_t count, const char* type,
                           const std::string& extra) {
        accessors += std::string(accessors.empty() ? "" : ", ") + R"({"bufferView": )" +
                     std::to_string(view) + R"(, "componentType": )" +
                     std::to_string(componentType) + R"(, "count": )" + std::to_string(count) +
                     R"(, "type": ")" + type + "\"" + extra + "}";
        return accessorCount++;
    };
    auto minMax = [](const double lo[3], const double hi[3]) {
        char text[256];
        std::snprintf(text, sizeof(text),
                      R"(, "min": [%.9g, %.9g, %.9g], "max": [%.9g, %.9g, %.9g])",
                      double(float(lo[0])), double(float(lo[1])), double(float(lo[2])),
                      double(float(hi[0])), double(float(hi[1])), double(float(hi[2])));
        return std::string(text);
    };
    // POSITION, with the accessor's min and max (§3.7.2.1 requires them) of the stored floats.
    double lo[3] = {1e300, 1e300, 1e300};
    double hi[3] = {-1e300, -1e300, -1e300};
    size_t begin = bin.size();
    for (uint32_t v = 0; v < n; ++v) {
        double p[3];
        sheetPosition(spec, v, p);
        for (int c = 0; c < 3; ++c) {
            appendComponent(bin, kFloat, p[c]);
            lo[c] = std::min(lo[c], double(float(p[c])));
            hi[c] = std::max(hi[c], double(float(p[c])));
        }
    }
    const long position = addAccessor(addView(begin, 34962), kFloat, n, "VEC3", minMax(lo, hi));
    begin = bin.size();
    for (uint32_t v = 0; v < n; ++v) {
        for (const double c : {0.0, 0.0, 1.0}) {
            appendComponent(bin, kFloat, c);
        }
    }
    const long normal = addAccessor(addView(begin, 34962), kFloat, n, "VEC3", "");
    begin = bin.size();
    const uint32_t triangles = (n + 2) / 3;
    for (uint32_t i = 0; i < 3 * triangles; ++i) {
        appendComponent(bin, kUnsignedInt, i % n);
    }
    const long indices =
        addAccessor(addView(begin, 34963), kUnsignedInt, 3 * triangles, "SCALAR", "");
    std::string targets;
    for (uint32_t k = 0; k < kCount; ++k) {
        begin = bin.size();
        double dlo[3] = {1e300, 1e300, 1e300};
        double dhi[3] = {-1e300, -1e300, -1e300};
        for (uint32_t v = 0; v < n; ++v) {
            double p[3];
            double d[3];
            sheetPosition(spec, v, p);
            sheetDelta(spec, k, p, d);
            for (int c = 0; c < 3; ++c) {
                appendComponent(bin, kFloat, d[c]);
                dlo[c] = std::min(dlo[c], double(float(d[c])));
                dhi[c] = std::max(dhi[c], double(float(d[c])));
            }
        }
        const long delta = addAccessor(addView(begin, 34962), kFloat, n, "VEC3", minMax(dlo, dhi));
        targets +=
            std::string(k == 0 ? "" : ", ") + R"({"POSITION": )" + std::to_string(delta) + "}";
    }
    // The weights animation: keyframe times, then K weights per keyframe (§3.11, "weights").
    const uint32_t keys = std::max<uint32_t>(2, spec.keyframes);
    begin = bin.size();
    for (uint32_t j = 0; j < keys; ++j) {
        appendComponent(bin, kFloat, spec.durationSeconds * j / (keys - 1));
    }
    char timeRange[96];
    std::snprintf(timeRange, sizeof(timeRange), R"(, "min": [0], "max": [%.9g])",
                  double(float(spec.durationSeconds)));
    const long input = addAccessor(addView(begin, 0), kFloat, keys, "SCALAR", timeRange);
    begin = bin.size();
    for (uint32_t j = 0; j < keys; ++j) {
        for (uint32_t k = 0; k < kCount; ++k) {
            const double s = double(j) / (keys - 1);
            appendComponent(bin, kFloat,
                            0.5 + 0.5 * std::sin(2.0 * kPi * (s + double(k) / kCount)));
        }
    }
    const long output = addAccessor(addView(begin, 0), kFloat, keys * kCount, "SCALAR", "");
    std::string initialWeights;
    for (uint32_t k = 0; k < kCount; ++k) {
        initialWeights += std::string(k == 0 ? "" : ", ") + "0";
    }
    const std::string json =
        R"({"asset": {"version": "2.0", "generator": "vkmorph tools/morph_sheet_gltf.h"},)"
        R"( "buffers": [{"byteLength": )" +
        std::to_string(bin.size()) + R"(}], "bufferViews": [)" + views + R"(], "accessors": [)" +
        accessors + R"(], "meshes": [{"primitives": [{"attributes": {"POSITION": )" +
        std::to_string(position) + R"(, "NORMAL": )" + std::to_string(normal) +
        R"(}, "indices": )" + std::to_string(indices) + R"(, "targets": [)" + targets +
        R"(]}], "weights": [)" + initialWeights +
        R"(]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0,)"
        R"( "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}],)"
        R"( "samplers": [{"input": )" +
        std::to_string(input) + R"(, "output": )" + std::to_string(output) +
        R"(, "interpolation": "LINEAR"}]}]})";
    return glb(json, bin);
}

}  // namespace morph::morph_sheet
