// The vkmorph subcommands, as plain functions of parsed options, so the CLI stays a thin parser.
// Each returns the process exit status: 0 success, 1 runtime failure (Vulkan, I/O), 2 bad input.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.h"
#include "io/gltf_loader.h"
#include "io/obj_loader.h"
#include "render/morph_renderer.h"

namespace morph::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct DeviceOptions {
    bool validation = false;
    int gpuIndex = -1;
};

// Limits on what an input file may ask for, checked before anything of that size is allocated:
// the loaders' defaults, or what the global flags --max-file-mib, --max-vertices and
// --max-targets set (see inputLimits).
struct InputLimits {
    io::ObjLimits obj;
    io::GltfLimits gltf;
};

// The flags' values (0: not given) applied to the defaults. Limits derived from them (an OBJ's
// face corners, a glTF primitive's vertices x targets) grow by the same factor when a flag
// raises a limit above its default, and keep their default otherwise, so raising one limit is
// never defeated by another.
InputLimits inputLimits(uint64_t maxFileMiB, uint64_t maxVertices, uint64_t maxTargets);

struct MorphInputs {
    std::string neutralPath;  // NEUTRAL.obj, or SCENE.json for render/plan
    std::vector<std::string> targetPaths;
    InputLimits limits;
};

// Which part of a glTF asset to pose (glTF input only).
struct GltfSelection {
    int scene = -1;         // --scene N; -1: the asset's default scene
    std::string animation;  // --animation N|NAME; empty: the first animation, if any
    bool loop = false;      // --loop: wrap time by the animation's duration instead of clamping
};

struct RenderCommand {
    MorphInputs inputs;
    std::optional<std::vector<float>> weights;  // one still frame (OBJ input)
    std::optional<double> time;                 // one still frame at time T (scene input)
    std::optional<uint32_t> frameCount;         // or an animation
    bool pingPong = false;
    std::optional<double> periodSeconds;  // OBJ animations; default 2
    render::MorphPath path = render::MorphPath::Vertex;
    uint32_t width = 512;
    uint32_t height = 512;
    bool multisample = true;
    std::string out;      // FILE.png for a still, a directory for --frames
    std::string pushLog;  // optional CSV of the push constants of every frame
    GltfSelection gltf;   // glTF input only
};

struct ExportCommand {
    MorphInputs inputs;
    std::optional<std::vector<float>> weights;  // required for OBJ input; overrides for glTF
    std::optional<double> time;                 // glTF input: the pose at time T
    render::MorphPath path = render::MorphPath::Vertex;
    std::string out;
    GltfSelection gltf;
};

struct InfoCommand {
    std::string path;
    int scene = -1;
    InputLimits limits;
};

enum class PlanFormat { Csv, Json };

struct PlanCommand {
    std::string scenePath;
    uint32_t frameCount = 0;
    PlanFormat format = PlanFormat::Csv;
    std::string plotPath;  // optional PNG
};

// One row of `vkmorph plan`: the state of frame `frame`, as render pushes it.
struct PlanRow {
    uint32_t frame = 0;
    FrameState state;
};
std::vector<PlanRow> planScene(const SceneAnimation& scene, uint32_t targetCount,
                               uint32_t frameCount);

int listGpus();
int runRender(const DeviceOptions& device, const RenderCommand& command);
int runExport(const DeviceOptions& device, const ExportCommand& command);
int runPlan(const PlanCommand& command);
int runInfo(const InfoCommand& command);

// glTF input (src/app/gltf_commands.cpp).
int runRenderGltf(const DeviceOptions& device, const RenderCommand& command);
int runExportGltf(const DeviceOptions& device, const ExportCommand& command);

// Prints "vkmorph: error: <message>" on stderr: the one line every failure ends with.
void printError(const std::string& message);

bool isScenePath(const std::string& path);
bool isGltfPath(const std::string& path);

}  // namespace morph::app
