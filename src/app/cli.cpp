#include "app/cli.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "vk/check.h"

namespace morph::app {

namespace {

// Beyond this a render is a soak test, not an animation; it keeps a typo from running for days.
constexpr uint32_t kMaxFrames = 100000;
// Weights far outside [0, 1] extrapolate the shape into nonsense and overflow nothing useful.
constexpr float kMaxAbsWeight = 1000.0f;

bool parseUnsigned(std::string_view text, uint32_t* value) {
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
    return ec == std::errc() && ptr == end && !text.empty();
}

// `acceptsScene`: render also takes a scene file (which names its own mesh).
void addInputs(CLI::App* command, MorphInputs& inputs, bool acceptsScene) {
    command
        ->add_option(
            "input", inputs.neutralPath,
            acceptsScene ? "Neutral model (.obj), or a scene file (.json)" : "Neutral model (.obj)")
        ->required()
        ->type_name(acceptsScene ? "NEUTRAL.obj|SCENE.json|FILE.gltf|FILE.glb"
                                 : "NEUTRAL.obj|FILE.gltf|FILE.glb");
    CLI::Option* targets =
        command
            ->add_option("--target", inputs.targetPaths,
                         "Morph target (.obj) with the neutral's vertex order; repeat for more")
            ->type_name("POSE.obj")
            ->take_all();
    (void)targets;
}

// --scene, --animation and --loop for glTF input.
void addGltfSelection(CLI::App* command, GltfSelection& selection) {
    command->add_option("--scene", selection.scene, "glTF scene N (default: the asset's)")
        ->check(CLI::Range(0, 1 << 20))
        ->type_name("N");
    command
        ->add_option("--animation", selection.animation,
                     "glTF animation by index or name (default: the first)")
        ->type_name("N|NAME");
    command->add_flag("--loop", selection.loop,
                      "Wrap time by the animation's duration instead of clamping (glTF)");
}

// --path, for render and export: the names are render's own, so the list cannot drift.
void addPathOption(CLI::App* command, std::string& pathText, const std::string& help) {
    using render::MorphPath;
    command->add_option("--path", pathText, help)
        ->check(
            CLI::IsMember({render::toString(MorphPath::Vertex),
                           render::toString(MorphPath::Compute), render::toString(MorphPath::Cpu)}))
        ->capture_default_str();
}

}  // namespace

bool parseSize(std::string_view text, uint32_t maxSide, uint32_t* width, uint32_t* height,
               std::string* error) {
    const size_t x = text.find_first_of("xX");
    if (x == std::string_view::npos || !parseUnsigned(text.substr(0, x), width) ||
        !parseUnsigned(text.substr(x + 1), height)) {
        *error = "--size '" + std::string(text) + "': expected WIDTHxHEIGHT, e.g. 512x512";
        return false;
    }
    if (*width == 0 || *height == 0 || *width > maxSide || *height > maxSide) {
        *error =
            "--size '" + std::string(text) + "': each side must be 1.." + std::to_string(maxSide);
        return false;
    }
    return true;
}

std::optional<std::vector<float>> parseWeights(std::string_view text, std::string* error) {
    std::vector<float> weights;
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        const std::string_view item =
            text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
        float value = 0.0f;
        const char* end = item.data() + item.size();
        const auto [ptr, ec] = std::from_chars(item.data(), end, value);
        if (item.empty() || ec != std::errc() || ptr != end) {
            *error = "--weights '" + std::string(text) + "': '" + std::string(item) +
                     "' is not a number";
            return std::nullopt;
        }
        if (!std::isfinite(value) || std::abs(value) > kMaxAbsWeight) {
            *error = "--weights '" + std::string(text) + "': '" + std::string(item) +
                     "' is outside [-1000, 1000]";
            return std::nullopt;
        }
        weights.push_back(value);
        if (comma == std::string_view::npos) {
            break;
        }
        start = comma + 1;
    }
    return weights;
}

namespace {

// The whole command line; runCli adds the one catch for fatal Vulkan errors.
int runCommandLine(int argc, char** argv) {
    CLI::App app{"vkmorph: blend-shape morphing on the GPU with Vulkan (headless)", "vkmorph"};
    app.set_version_flag("--version", "vkmorph 0.1.0");
    app.require_subcommand(0, 1);
    app.fallthrough();

    DeviceOptions device;
    bool listGpusFlag = false;
    app.add_flag("--list-gpus", listGpusFlag, "List Vulkan devices and exit");
    app.add_option("--gpu", device.gpuIndex, "Use device N from --list-gpus")
        ->check(CLI::Range(0, 63))
        ->type_name("N");
    app.add_flag("--validation", device.validation,
                 "Enable VK_LAYER_KHRONOS_validation with synchronization validation; any "
                 "message makes the command fail");
    // Input limits: 0 keeps the loader's default. Upper bounds keep the product with the
    // element sizes far from overflow; the loaders' own hard caps apply beyond them.
    uint64_t maxFileMiB = 0;
    uint64_t maxVertices = 0;
    uint64_t maxTargets = 0;
    app.add_option("--max-file-mib", maxFileMiB,
                   "Largest OBJ, glTF, GLB or glTF buffer file to read, in MiB (default " +
                       std::to_string(io::ObjLimits{}.maxFileBytes >> 20) + ")")
        ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 20))
        ->type_name("N");
    app.add_option("--max-vertices", maxVertices,
                   "Most vertices per OBJ file or glTF primitive (default " +
                       std::to_string(io::ObjLimits{}.maxVertices) + ")")
        ->check(CLI::Range(uint64_t{1}, uint64_t{4294967293}))
        ->type_name("N");
    app.add_option("--max-targets", maxTargets,
                   "Most morph targets per glTF mesh (default " +
                       std::to_string(io::GltfLimits{}.maxTargets) + ")")
        ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 20))
        ->type_name("N");

    std::string sizeText = "512x512";
    std::string pathText = "vertex";
    std::string weightsText;

    RenderCommand render;
    CLI::App* renderApp = app.add_subcommand("render",
                                             "Render a still (--weights) or an "
                                             "animation with a contact sheet (--frames)");
    addInputs(renderApp, render.inputs, true);
    CLI::Option* renderWeights =
        renderApp->add_option("--weights", weightsText, "One weight per target, e.g. 0.5,0.25")
            ->type_name("w1,w2,..");
    CLI::Option* frames =
        renderApp
            ->add_option("--frames", render.frameCount,
                         "Animate in N frames: one period (OBJ input), or the scene's duration")
            ->check(CLI::Range(1u, kMaxFrames))
            ->type_name("N");
    double stillTime = 0.0;
    CLI::Option* timeOption =
        renderApp->add_option("--time", stillTime, "Render the scene at time T seconds (a still)")
            ->check(CLI::Range(-1e9, 1e9))
            ->type_name("T");
    timeOption->excludes(frames);
    renderApp
        ->add_option("--push-log", render.pushLog, "Write the push constants of every frame as CSV")
        ->type_name("FILE.csv");
    renderApp->add_flag("--ping-pong", render.pingPong,
                        "Animate 0 -> 1 -> 0 instead of 0 -> 1 (a seamless loop)");
    double period = 2.0;
    CLI::Option* periodOption =
        renderApp->add_option("--period", period, "Animation period in seconds (OBJ input)")
            ->check(CLI::Range(1e-3, 1e6))
            ->capture_default_str();
    addPathOption(renderApp, pathText,
                  "Morph on the GPU in the vertex shader, in a compute shader, or on the CPU");
    renderApp->add_option("--size", sizeText, "Image size")
        ->type_name("WxH")
        ->capture_default_str();
    bool noMsaa = false;
    renderApp->add_flag("--no-msaa", noMsaa, "One sample per pixel instead of 4x MSAA");
    renderApp->add_option("--out", render.out, "FILE.png for --weights, a directory for --frames")
        ->required()
        ->type_name("FILE.png|DIR");

    ExportCommand exportCommand;
    CLI::App* exportApp =
        app.add_subcommand("export",
                           "Write the morphed mesh, as computed on the device and read "
                           "back, as OBJ");
    addInputs(exportApp, exportCommand.inputs, false);
    CLI::Option* exportWeights =
        exportApp
            ->add_option("--weights", weightsText,
                         "One weight per target, e.g. 0.5,0.25 (glTF: overrides every morphed "
                         "node)")
            ->type_name("w1,w2,..");
    double exportTime = 0.0;
    CLI::Option* exportTimeOption =
        exportApp->add_option("--time", exportTime, "glTF: export the pose at time T seconds")
            ->check(CLI::Range(-1e9, 1e9))
            ->type_name("T");
    addGltfSelection(exportApp, exportCommand.gltf);
    addPathOption(exportApp, pathText, "Which morph path computes the result");
    exportApp->add_option("--out", exportCommand.out, "Output mesh")
        ->required()
        ->type_name("MESH.obj");

    InfoCommand info;
    CLI::App* infoApp = app.add_subcommand(
        "info", "Describe a glTF asset: meshes, primitives, targets, animations, extensions");
    infoApp->add_option("file", info.path, "glTF asset")
        ->required()
        ->type_name("FILE.gltf|FILE.glb");

    PlanCommand plan;
    std::string formatText = "csv";
    CLI::App* planApp = app.add_subcommand(
        "plan",
        "Print the per-frame timing of a scene: frame, time, x, y, z, qx, qy, qz, qw, f "
        "(then speed, stretch)");
    planApp->add_option("scene", plan.scenePath, "Scene file")->required()->type_name("SCENE.json");
    planApp->add_option("--frames", plan.frameCount, "Number of frames")
        ->required()
        ->check(CLI::Range(1u, kMaxFrames))
        ->type_name("N");
    planApp->add_option("--format", formatText, "Output format")
        ->check(CLI::IsMember({"csv", "json"}))
        ->capture_default_str();
    planApp
        ->add_option("--plot", plan.plotPath,
                     "Also draw position, speed, f and stretch against time")
        ->type_name("FILE.png");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        printError(std::string(e.what()) + " (see vkmorph --help)");
        return kExitUsage;
    }

    if (listGpusFlag) {
        return listGpus();
    }
    const InputLimits limits = inputLimits(maxFileMiB, maxVertices, maxTargets);
    render.inputs.limits = limits;
    exportCommand.inputs.limits = limits;
    info.limits = limits;
    std::string error;
    const std::optional<render::MorphPath> path = render::parseMorphPath(pathText);
    if (renderApp->parsed()) {
        if (timeOption->count()) {
            render.time = stillTime;
        }
        if (periodOption->count()) {
            render.periodSeconds = period;
        }
        if (renderWeights->count()) {
            render.weights = parseWeights(weightsText, &error);
            if (!render.weights) {
                printError(error);
                return kExitUsage;
            }
        }
        if (!parseSize(sizeText, render::kMaxImageSide, &render.width, &render.height, &error)) {
            printError(error);
            return kExitUsage;
        }
        render.path = *path;
        render.multisample = !noMsaa;
        return runRender(device, render);
    }
    if (exportApp->parsed()) {
        if (exportWeights->count()) {
            exportCommand.weights = parseWeights(weightsText, &error);
            if (!exportCommand.weights) {
                printError(error);
                return kExitUsage;
            }
        }
        if (exportTimeOption->count()) {
            exportCommand.time = exportTime;
        }
        exportCommand.path = *path;
        return runExport(device, exportCommand);
    }
    if (infoApp->parsed()) {
        return runInfo(info);
    }
    if (planApp->parsed()) {
        plan.format = formatText == "json" ? PlanFormat::Json : PlanFormat::Csv;
        if (!plan.plotPath.empty() && std::filesystem::path(plan.plotPath).extension() != ".png") {
            printError("--plot " + plan.plotPath + ": the plot is written as PNG; name it .png");
            return kExitUsage;
        }
        return runPlan(plan);
    }
    std::fputs(app.help().c_str(), stdout);
    return kExitUsage;
}

}  // namespace

int runCli(int argc, char** argv) {
    try {
        return runCommandLine(argc, argv);
    } catch (const vk::FatalError& e) {
        // By now the unwinding has destroyed every Vulkan object (see vk/check.h).
        std::fflush(stdout);
        printError(e.what());
        return kExitFailure;
    }
}

}  // namespace morph::app
