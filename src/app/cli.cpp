#include "app/cli.h"

#include <cstdio>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "vk/check.h"

namespace morph::app {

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

    bool strict = false;
    app.add_flag("--strict", strict,
                 "glTF: treat every recoverable validation issue (docs/GLTF.md) as an error, "
                 "for CI that should reject such assets");

    // Every subcommand takes the same input options (commands.h, SourceOptions); each adds its
    // own beside them.
    RenderCommand render;
    CLI::App* renderApp = app.add_subcommand(
        "render",
        "Render a still (--time or --weights) or an animation with a contact sheet (--frames) "
        "of an OBJ pose set, a scene file or a glTF asset, framed on what is drawn (--up, "
        "--camera, --look-at, --fov, --background and --gltf-camera change the view). Example: "
        "vkmorph render assets/default.json --frames 144 --out out/default");
    render.addOptions(renderApp);

    ExportCommand exportCommand;
    CLI::App* exportApp = app.add_subcommand(
        "export",
        "Write the morphed pose of an OBJ pose set, a scene file or a glTF asset, as computed "
        "on the device and read back, as OBJ in world space. Example: vkmorph export "
        "assets/blob_neutral.obj --target assets/blob_star.obj --weights 0.7 --out star70.obj");
    exportCommand.addOptions(exportApp);

    InfoCommand info;
    CLI::App* infoApp = app.add_subcommand(
        "info",
        "Describe an OBJ pose set, a scene file or a glTF asset: meshes, targets, animations, "
        "timing, and with --time the weights at T. Example: vkmorph info "
        "assets/gltf/weights_animation.gltf --time 0.5");
    info.addOptions(infoApp);

    PlanCommand plan;
    CLI::App* planApp = app.add_subcommand(
        "plan",
        "Print the per-frame timing of an OBJ pose set, a scene file or a glTF asset: frame, "
        "time, x, y, z, qx, qy, qz, qw, f (then speed, stretch) of the first drawn instance. "
        "Example: vkmorph plan assets/bounce.json --frames 36");
    plan.addOptions(planApp);

    BenchCommand bench;
    CLI::App* benchApp = app.add_subcommand(
        "bench",
        "Measure per-frame times of every morph path (seed, cpu, vertex, compute, unmorphed) "
        "over generated grid meshes swept in N vertices, K targets, active targets, delta "
        "density and delta format; or, given an input FILE (any input render takes), over the "
        "file's frames (--frames N) or its pose (--time T, default the start; --weights "
        "applies). median_ms and p95_ms time the path's morph as the device or host measures "
        "it: compute = the dispatch, vertex = the draw (the morph runs inside it), unmorphed = "
        "the draw, on GPU timestamps (wall time where the device has none); cpu and seed = the "
        "host blend. wall_median_ms is the whole frame: morph, draw, submit, wait, read back. "
        "Example: vkmorph bench --vertices 1e4,1e5 --targets 1,8 --json bench.json");
    bench.addOptions(benchApp);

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
    InputLimits limits = io::inputLimits(maxFileMiB, maxVertices, maxTargets);
    limits.gltf.strict = strict;
    render.source.args.limits = limits;
    exportCommand.source.args.limits = limits;
    info.source.args.limits = limits;
    plan.source.args.limits = limits;
    bench.source.args.limits = limits;
    std::string error;
    // Each parsed command finishes its own options (numbers, sizes, names), then runs.
    const auto finishAndRun = [&](auto& command, auto run) {
        if (!command.finish(&error)) {
            printError(error);
            return kExitUsage;
        }
        return run(command);
    };
    if (renderApp->parsed()) {
        return finishAndRun(render, [&](const RenderCommand& c) { return runRender(device, c); });
    }
    if (exportApp->parsed()) {
        return finishAndRun(exportCommand,
                            [&](const ExportCommand& c) { return runExport(device, c); });
    }
    if (infoApp->parsed()) {
        return finishAndRun(info, [](const InfoCommand& c) { return runInfo(c); });
    }
    if (planApp->parsed()) {
        return finishAndRun(plan, [](const PlanCommand& c) { return runPlan(c); });
    }
    if (benchApp->parsed()) {
        return finishAndRun(bench, [&](const BenchCommand& c) { return runBench(device, c); });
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
