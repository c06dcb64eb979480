// The vkmorph subcommands. Each is a struct of its parsed options, declared with the function
// that adds those options to the command line, and a run function written against the one input
// model (app/morph_source.h). Every command takes the same input options (SourceOptions), so an
// option means the same thing everywhere and is rejected, with the reason, only where the input
// kind has no use for it. Each run function returns the process exit status: 0 success,
// 1 runtime failure (Vulkan, I/O), 2 bad input or usage.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/morph_source.h"
#include "core/mesh.h"
#include "io/image_io.h"
#include "render/morph_renderer.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace morph::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// Beyond this a render is a soak test, not an animation; it keeps a typo from running for days.
inline constexpr uint32_t kMaxFrames = 100000;

struct DeviceOptions {
    bool validation = false;
    int gpuIndex = -1;
};

// The input and its timing, as every command takes them: INPUT, --target, --scene,
// --animation, --loop, --weights, --ping-pong, --period, and --time and/or --frames where the
// command has a use for them.
struct SourceOptions {
    SourceArgs args;

    enum class Timing { TimeOnly, FramesOnly, TimeOrFrames };
    // `bench` measures generated meshes when no INPUT is given, so its INPUT is optional.
    enum class Input { Required, Optional };
    void add(CLI::App* command, Timing timing, Input input = Input::Required);
    // Moves the parsed values into args (weights parsed and bounded). False with *error set
    // on a bad value.
    bool finish(std::string* error);

private:
    std::string mWeightsText;
    double mTime = 0.0;
    uint32_t mFrameCount = 0;
    double mPeriodSeconds = 0.0;
    CLI::Option* mWeights = nullptr;
    CLI::Option* mTimeOption = nullptr;
    CLI::Option* mFrames = nullptr;
    CLI::Option* mPeriod = nullptr;
};

// How `render` and `view` see their input (core/camera.h does the math): --up, --camera,
// --look-at, --fov, --background, --gltf-camera, and --shading (render::Shading). Every number is
// checked: finite, yaw any angle, pitch in
// [-90, 90], distance > 0, fov in (0, 180), colour components in [0, 1], EYE != TARGET.
struct ViewOptions {
    ViewArgs view;
    // The image's background, R, G, B, A in [0, 1] as written to the PNG (0.5 -> 128).
    std::array<float, 4> background = render::kDefaultBackground;
    render::Shading shading = render::Shading::Lit;

    void add(CLI::App* command);
    // Moves the parsed values into view, background and the source's up axis and camera.
    bool finish(SourceArgs& source, std::string* error);

private:
    std::string mUpText = "y";
    std::string mCameraText;
    std::string mLookAtText;
    std::string mBackgroundText;
    std::string mShadingText = "lit";
    float mFovDegrees = kDefaultFovDegrees;
    int mGltfCamera = -1;
    CLI::Option* mCamera = nullptr;
    CLI::Option* mLookAt = nullptr;
    CLI::Option* mBackground = nullptr;
    CLI::Option* mGltfCameraOption = nullptr;
};

// --path vertex|compute|cpu, for render and export: the names are render's own
// (render::toString), so the list cannot drift.
void addPathOption(CLI::App* command, std::string& pathText, const std::string& help);

// --no-materials, for the commands that draw (render, view): every mesh in the classic single
// colour with both sides lit, whatever materials its file gives.
void addNoMaterialsOption(CLI::App* command, bool& noMaterials);

// `vkmorph render`: a still (--time or --weights) as FILE.png, or an animation (--frames) as a
// folder of frames with a contact sheet, and optionally as an animated GIF and y4m video.
struct RenderCommand {
    SourceOptions source;
    ViewOptions view;
    render::MorphPath path = render::MorphPath::Vertex;
    uint32_t width = 512;
    uint32_t height = 512;
    bool multisample = true;
    bool materials = true;  // false with --no-materials
    std::string out;        // FILE.png for a still, a directory for --frames
    std::string pushLog;    // optional CSV of the push constants of every frame
    int pngCompression = io::kDefaultPngCompression;  // --png-compression, zlib's 0..9
    std::string gifPath;                              // --gif FILE.gif
    std::string y4mPath;                              // --y4m FILE.y4m, or "-" for standard output
    std::optional<double> fps;  // --fps for --gif and --y4m; default: the input's rate
    bool writeFrames = true;    // false with --no-frames
    bool overwrite = false;     // --overwrite: remove frames of another render first
    bool quiet = false;         // --quiet: no progress line, no summary
    // --frame-range A:B: frames A..B-1 of the --frames sequence.
    std::optional<std::pair<uint32_t, uint32_t>> frameRange;

    void addOptions(CLI::App* command);
    bool finish(std::string* error);

private:
    std::string mSizeText = "512x512";
    std::string mPathText = "vertex";
    std::string mFrameRangeText;
    double mFps = 0.0;
    bool mNoMsaa = false;
    bool mNoMaterials = false;
    bool mNoFrames = false;
    CLI::Option* mFpsOption = nullptr;
};
int runRender(const DeviceOptions& device, const RenderCommand& command);

// `vkmorph export`: the morphed pose at --time (and/or --weights) as computed on the device and
// read back, in world space, as OBJ.
struct ExportCommand {
    SourceOptions source;
    render::MorphPath path = render::MorphPath::Vertex;
    std::string out;

    void addOptions(CLI::App* command);
    bool finish(std::string* error);

private:
    std::string mPathText = "vertex";
};
int runExport(const DeviceOptions& device, const ExportCommand& command);

enum class PlanFormat { Csv, Json };

// `vkmorph plan`: the per-frame timing of --frames frames, as CSV or JSON, optionally plotted.
struct PlanCommand {
    SourceOptions source;
    PlanFormat format = PlanFormat::Csv;
    std::string plotPath;  // optional PNG

    void addOptions(CLI::App* command);
    bool finish(std::string* error);

private:
    std::string mFormatText = "csv";
};
int runPlan(const PlanCommand& command);

// `vkmorph info`: what the input holds, and with --time the weights and transforms at T.
struct InfoCommand {
    SourceOptions source;

    void addOptions(CLI::App* command);
    bool finish(std::string* error);
};
int runInfo(const InfoCommand& command);

// `vkmorph diff EXPECTED.png ACTUAL.png`: compares two images as the golden tests do
// (io::judgeImages) and prints the per-channel largest difference, the share of pixels beyond
// --tolerance and the PSNR; --out writes a heat map. Exit 0 within tolerance, 1 outside it (a
// size mismatch included: both images were read, they differ), 2 on bad input.
struct DiffCommand {
    std::string expectedPath;
    std::string actualPath;
    uint32_t tolerance = 0;    // per channel, 0..255
    double maxFraction = 0.0;  // of pixels beyond tolerance, 0..1
    std::string out;           // optional heat-map PNG

    void addOptions(CLI::App* command);
    bool finish(std::string* error);
};
int runDiff(const DiffCommand& command);

// `vkmorph bench`: per-frame times of every morph path over a sweep of generated meshes (N
// vertices, K targets, active targets, delta density, delta format), or over an input FILE's
// frames; see bench_command.cpp for the definitions of every reported number.
struct BenchCommand {
    SourceOptions source;  // args.path empty: the generated sweep
    std::vector<uint32_t> vertexCounts;
    std::vector<uint32_t> targetCounts;
    std::vector<uint32_t> activeCounts;  // empty: all K
    std::vector<double> densities;
    std::vector<uint32_t> jointCounts;  // --joints; empty: no skin
    std::vector<DeltaFormat> deltaFormats;
    bool deltaFormatsGiven = false;  // --delta-format was given (else FILE: the file's format)
    std::vector<render::MorphPath> paths;
    uint32_t repeat = 20;
    uint32_t width = 64;
    uint32_t height = 64;
    std::string jsonPath;
    std::string csvPath;
    std::string plotPath;
    bool quiet = false;  // --quiet: no progress line

    void addOptions(CLI::App* command);
    bool finish(std::string* error);

private:
    std::string mVerticesText = "1e4,1e5,1e6,4e6";
    std::string mTargetsText = "1,8,64";
    std::string mActiveText;
    std::string mDensityText = "1";
    std::string mJointsText;
    std::string mDeltaFormatText = "f32";
    std::string mPathsText = "seed,cpu,vertex,compute,unmorphed";
    std::string mSizeText = "64x64";
    CLI::Option* mVertices = nullptr;
    CLI::Option* mTargets = nullptr;
    CLI::Option* mActive = nullptr;
    CLI::Option* mDensity = nullptr;
    CLI::Option* mJoints = nullptr;
    CLI::Option* mDeltaFormat = nullptr;
};
int runBench(const DeviceOptions& device, const BenchCommand& command);

// `vkmorph view`: the input in a window (GLFW, Dear ImGui panel), drawn by the same renderer as
// `render`; the automation options make it scriptable for tests (app/view/).
struct ViewCommand {
    SourceOptions source;  // --time T: where playback starts
    ViewOptions view;      // the initial camera, the background and the shading, as `render`
    render::MorphPath path = render::MorphPath::Vertex;
    uint32_t width = 960;  // the window's initial size
    uint32_t height = 640;
    bool multisample = true;
    bool materials = true;  // false with --no-materials
    bool vsync = true;
    bool showPanel = true;
    std::optional<uint32_t> frameCount;  // --frames N: run N frames, then exit
    std::string screenshotPath;          // --screenshot FILE.png: the last frame
    std::string scriptPath;              // --script FILE: timed events (app/view/view_script.h)

    void addOptions(CLI::App* command);
    bool finish(std::string* error);

private:
    std::string mSizeText = "960x640";
    std::string mPathText = "vertex";
    bool mNoMsaa = false;
    bool mNoMaterials = false;
    bool mNoVsync = false;
    bool mNoUi = false;
    uint32_t mFrameCount = 0;
    CLI::Option* mFrames = nullptr;
};
int runView(const DeviceOptions& device, const ViewCommand& command);

int listGpus();

// Prints "vkmorph: error: <message>" on stderr: the one line every failure ends with.
void printError(const std::string& message);

}  // namespace morph::app
