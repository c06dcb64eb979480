// The vkmorph subcommands, as plain functions of parsed options, so the CLI stays a thin parser.
// Each returns the process exit status: 0 success, 1 runtime failure (Vulkan, I/O), 2 bad input.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/morph_renderer.h"

namespace morph::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct DeviceOptions {
    bool validation = false;
    int gpuIndex = -1;
};

struct MorphInputs {
    std::string neutralPath;
    std::vector<std::string> targetPaths;
};

struct RenderCommand {
    MorphInputs inputs;
    std::optional<std::vector<float>> weights;  // one still frame
    std::optional<uint32_t> frameCount;         // or an animation over one period
    bool pingPong = false;
    double periodSeconds = 2.0;
    render::MorphPath path = render::MorphPath::Vertex;
    uint32_t width = 512;
    uint32_t height = 512;
    bool multisample = true;
    std::string out;  // FILE.png for --weights, a directory for --frames
};

struct ExportCommand {
    MorphInputs inputs;
    std::vector<float> weights;
    render::MorphPath path = render::MorphPath::Vertex;
    std::string out;
};

int listGpus();
int runRender(const DeviceOptions& device, const RenderCommand& command);
int runExport(const DeviceOptions& device, const ExportCommand& command);

// Prints "vkmorph: error: <message>" on stderr: the one line every failure ends with.
void printError(const std::string& message);

}  // namespace morph::app
