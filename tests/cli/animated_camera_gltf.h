// A generated glTF whose camera node is animated: a unit quad at the origin (z = 0, facing +Z)
// and a perspective camera (yfov kAnimatedCameraYfov) whose node translates linearly from
// (0, 0, 5) at t = 0 to (1, 0, 5) at t = 1, so the quad's image slides left as time goes on.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tools/gltf_writer.h"

namespace morph::test {

inline constexpr double kAnimatedCameraYfov = 0.8;
inline constexpr double kAnimatedCameraDistance = 5.0;

// The camera's x at time t in [0, 1].
inline double animatedCameraX(double t) {
    return t;
}

inline void writeAnimatedCameraGltf(const std::filesystem::path& path) {
    using namespace gltf_writer;
    std::vector<uint8_t> bin;
    const float positions[] = {-0.5f, -0.5f, 0, 0.5f, -0.5f, 0, 0.5f, 0.5f, 0, -0.5f, 0.5f, 0};
    const float normals[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const uint16_t indices[] = {0, 1, 2, 0, 2, 3, 0, 0};  // the last two pad to 16 bytes
    const float times[] = {0.0f, 1.0f};
    const float translations[] = {0, 0, 5, 1, 0, 5};
    for (float v : positions)
        appendComponent(bin, kFloat, v);
    for (float v : normals)
        appendComponent(bin, kFloat, v);
    for (uint16_t v : indices)
        appendComponent(bin, kUnsignedShort, v);
    for (float v : times)
        appendComponent(bin, kFloat, v);
    for (float v : translations)
        appendComponent(bin, kFloat, v);
    const std::string json = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1]}],
  "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 5]}],
  "cameras": [{"type": "perspective",
               "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
  "animations": [{"samplers": [{"input": 3, "output": 4, "interpolation": "LINEAR"}],
                  "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]}],
  "buffers": [{"byteLength": )" +
                             std::to_string(bin.size()) + R"(, "uri": ")" + dataUri(bin) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 12},
                  {"buffer": 0, "byteOffset": 112, "byteLength": 8},
                  {"buffer": 0, "byteOffset": 120, "byteLength": 24}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
     "min": [-0.5, -0.5, 0], "max": [0.5, 0.5, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
    {"bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR",
     "min": [0], "max": [1]},
    {"bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC3"}]
})";
    std::ofstream(path) << json;
}

}  // namespace morph::test
