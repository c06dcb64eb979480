// The command line: the program's own options, the commands (each one's options in
// cli/command_options.h), the parse, the one message of a parse error, and the dispatch to the
// run functions.
#include "cli/command_line.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <sys/ioctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "app/device_options.h"
#include "app/exit_status.h"
#include "app/interrupt.h"
#include "cli/command_options.h"
#include "core/messages.h"
#include "io/input_limits.h"
#include "vk/check.h"

namespace morph::cli {

namespace {

using app::kExitFailure;
using app::kExitUsage;

// Every name an option of `command` answers to: "--weights", "-h".
void addOptionNames(const CLI::App& command, std::vector<std::string>* names) {
    for (const CLI::Option* option : command.get_options()) {
        for (const std::string& name : option->get_lnames()) {
            names->push_back("--" + name);
        }
        for (const std::string& name : option->get_snames()) {
            names->push_back("-" + name);
        }
    }
}

bool isNumber(const std::string& word) {
    char* end = nullptr;
    std::strtod(word.c_str(), &end);
    return !word.empty() && end == word.c_str() + word.size();
}

// " (did you mean --weights?)" where a known name is a likely typo of `word`, else "".
std::string suggestion(const std::string& word, const std::vector<std::string>& names) {
    const std::string match = closestMatch(word, names);
    return match.empty() ? std::string() : "; did you mean " + match + "?";
}

// The first word of the command line that names no command or option, as one message in the
// user's own order, with the nearest known name where one is close; empty when every word is
// known (the parse failed for another reason). Options of the program (--gpu, --validation, ..)
// are known everywhere, since a command passes what it does not know up to them.
std::string unknownWordMessage(CLI::App& app, int argc, char** argv) {
    std::vector<std::string> globalNames;
    addOptionNames(app, &globalNames);
    std::vector<std::string> commandNames;
    for (const CLI::App* command : app.get_subcommands({})) {
        commandNames.push_back(command->get_name());
    }
    const CLI::App* command = nullptr;
    std::vector<std::string> names = globalNames;
    bool valueExpected = false;
    for (int i = 1; i < argc; ++i) {
        const std::string word = argv[i];
        if (word == "--") {
            break;
        }
        if (valueExpected) {
            valueExpected = false;
            continue;
        }
        if (word.size() > 1 && word[0] == '-' && !isNumber(word)) {
            const std::string name = word.substr(0, word.find('='));
            if (std::find(names.begin(), names.end(), name) == names.end()) {
                const std::string where = command ? " for " + command->get_name() : "";
                return "unknown option " + name + where + suggestion(name, names);
            }
            const CLI::Option* option = command ? command->get_option_no_throw(name) : nullptr;
            if (option == nullptr) {
                option = app.get_option_no_throw(name);
            }
            valueExpected = option != nullptr && option->get_items_expected_min() > 0 &&
                            name.size() == word.size();
            continue;
        }
        if (command == nullptr) {
            const auto found = std::find(commandNames.begin(), commandNames.end(), word);
            if (found == commandNames.end()) {
                return "unknown command '" + word + "'" + suggestion(word, commandNames);
            }
            command = app.get_subcommand(word);
            names = globalNames;
            addOptionNames(*command, &names);
        }
    }
    return {};
}

// The command named on the command line, for "see vkmorph COMMAND --help": the first word that
// is a command, passing over the program's options and their values; empty when there is none.
std::string commandWord(const CLI::App& app, int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string word = argv[i];
        if (word == "--") {
            break;
        }
        if (word.size() > 1 && word[0] == '-') {
            const CLI::Option* option = app.get_option_no_throw(word);
            if (option != nullptr && option->get_items_expected_min() > 0) {
                ++i;  // its value
            }
            continue;
        }
        const std::vector<const CLI::App*> commands = app.get_subcommands({});
        const bool known = std::any_of(commands.begin(), commands.end(),
                                       [&](const CLI::App* c) { return c->get_name() == word; });
        return known ? word : std::string();
    }
    return {};
}

// The end of every usage error: where the options it is about are explained.
std::string seeHelp(const std::string& command) {
    return " (see vkmorph " + (command.empty() ? std::string() : command + " ") + "--help)";
}

// --help's width: the terminal's, or 80 columns when standard output is not a terminal (a
// pipe, a file, the man page's generator).
size_t helpWidth() {
    winsize size{};
    if (isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) {
        return size.ws_col;
    }
    return 80;
}

// CLI11's help, each line wrapped to the width under its description column (wrapColumns).
class WrappingFormatter : public CLI::Formatter {
public:
    explicit WrappingFormatter(size_t width) : mWidth(width) {}
    std::string make_help(const CLI::App* app, std::string name,
                          CLI::AppFormatMode mode) const override {
        return wrapColumns(CLI::Formatter::make_help(app, std::move(name), mode), mWidth);
    }

private:
    size_t mWidth;
};

// The program's own options, which come before the command: the device, and the input limits.
struct ProgramOptions {
    app::DeviceOptions device;
    bool listGpus = false;
    // Input limits: 0 keeps the loader's default.
    uint64_t maxFileMiB = 0;
    uint64_t maxVertices = 0;
    uint64_t maxTargets = 0;
    bool strict = false;
};

void addProgramOptions(CLI::App& app, ProgramOptions& program) {
    app.add_flag("--list-gpus", program.listGpus, "List Vulkan devices and exit");
    app.add_option("--gpu", program.device.gpuIndex, "Use device N from --list-gpus")
        ->check(CLI::Range(0, 63))
        ->type_name("N");
    app.add_flag("--validation", program.device.validation,
                 "Enable VK_LAYER_KHRONOS_validation with synchronization validation; any "
                 "message makes the command fail");
    // Upper bounds keep the product with the element sizes far from overflow; the loaders' own
    // hard caps apply beyond them.
    app.add_option("--max-file-mib", program.maxFileMiB,
                   "Largest OBJ, glTF, GLB or glTF buffer file to read, in MiB (default " +
                       std::to_string(io::ObjLimits{}.maxFileBytes >> 20) + ")")
        ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 20))
        ->type_name("N");
    app.add_option("--max-vertices", program.maxVertices,
                   "Most vertices per OBJ file or glTF primitive (default " +
                       std::to_string(io::ObjLimits{}.maxVertices) + ")")
        ->check(CLI::Range(uint64_t{1}, uint64_t{4294967293}))
        ->type_name("N");
    app.add_option("--max-targets", program.maxTargets,
                   "Most morph targets per glTF mesh (default " +
                       std::to_string(io::GltfLimits{}.maxTargets) + ")")
        ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 20))
        ->type_name("N");

    app.add_flag("--strict", program.strict,
                 "glTF: treat every recoverable validation issue (docs/GLTF.md) as an error, "
                 "for CI that should reject such assets");
}

// One command: its options, the CLI11 subcommand they are declared on, and how it runs once
// its options are finished.
struct Command {
    CLI::App* subcommand = nullptr;
    app::SourceArgs* source = nullptr;  // null for diff, which reads no input
    std::function<bool(std::string*)> finish;
    std::function<int(const app::DeviceOptions&)> run;
};

// Every command's options; each holds the plain struct its run function takes.
struct Commands {
    RenderOptions render;
    ExportOptions exportOptions;
    InfoOptions info;
    PlanOptions plan;
    ViewCommandOptions view;
    DiffOptions diff;
    BenchOptions bench;
};

template <typename Options, typename Run>
Command declare(CLI::App* subcommand, Options& options, Run run) {
    options.add(subcommand);
    Command command;
    command.subcommand = subcommand;
    command.finish = [&options](std::string* error) { return options.finish(error); };
    command.run = [&options, run](const app::DeviceOptions& device) {
        return run(device, options.command);
    };
    return command;
}

// The commands in the order --help lists them; every one takes the same input options
// (SourceOptions), and adds its own beside them.
std::vector<Command> addCommands(CLI::App& app, Commands& c) {
    std::vector<Command> commands;
    commands.push_back(declare(
        app.add_subcommand(
            "render",
            "Render a still (--time or --weights) or an animation with a contact sheet (--frames) "
            "of an OBJ pose set, a scene file or a glTF asset, framed on what is drawn (--up, "
            "--camera, --look-at, --fov, --background and --gltf-camera change the view; --shading "
            "shows "
            "normals, wireframe, uv or morph weights). Example: "
            "vkmorph render assets/default.json --frames 144 --out out/default"),
        c.render, app::runRender));
    commands.back().source = &c.render.command.source;
    commands.push_back(declare(
        app.add_subcommand(
            "export",
            "Write the morphed pose of an OBJ pose set, a scene file or a glTF asset, as computed "
            "on the device and read back, as OBJ in world space. Example: vkmorph export "
            "assets/blob_neutral.obj --target assets/blob_star.obj --weights 0.7 --out star70.obj"),
        c.exportOptions, app::runExport));
    commands.back().source = &c.exportOptions.command.source;
    commands.push_back(declare(
        app.add_subcommand(
            "info",
            "Describe an OBJ pose set, a scene file or a glTF asset: meshes, targets, animations, "
            "timing, every drawn instance by name, the world bounds at --time T (default the "
            "start), and with --time the weights at T. Example: vkmorph info "
            "assets/gltf/weights_animation.gltf --time 0.5"),
        c.info, [](const app::DeviceOptions&, const app::InfoCommand& command) {
            return app::runInfo(command);
        }));
    commands.back().source = &c.info.command.source;
    commands.push_back(declare(
        app.add_subcommand(
            "plan",
            "Print the per-frame timing of an OBJ pose set, a scene file or a glTF asset: frame, "
            "time, x, y, z, qx, qy, qz, qw, f, then every target's weight w0..wK-1, speed (the "
            "magnitude of the eased path's analytic derivative, one-sided at keys) and stretch, of "
            "the first drawn instance. "
            "Example: vkmorph plan assets/bounce.json --frames 36"),
        c.plan, [](const app::DeviceOptions&, const app::PlanCommand& command) {
            return app::runPlan(command);
        }));
    commands.back().source = &c.plan.command.source;
    commands.push_back(declare(
        app.add_subcommand(
            "view",
            "Open an OBJ pose set, a scene file or a glTF asset in a window (GLFW, Dear ImGui "
            "panel): orbit, pan and zoom with the mouse, weight sliders, timeline, morph path "
            "switch, frame times; render's view options (--camera, --fov, --background, --shading, "
            "..) "
            "set "
            "where it starts. Needs a display; `render` is the headless equivalent. Example: "
            "vkmorph view assets/default.json"),
        c.view, app::runView));
    commands.back().source = &c.view.command.source;
    commands.push_back(declare(
        app.add_subcommand(
            "diff",
            "Compare two PNG images as the project's golden tests do: print the largest difference "
            "per channel, the fraction of pixels that differ by more than --tolerance, and the "
            "PSNR; --out writes a heat map. Exit 0 within tolerance, 1 outside it or when the "
            "sizes "
            "differ, 2 on a missing or unreadable file. Example: vkmorph diff expected.png "
            "actual.png --tolerance 8 --max-fraction 0.005 --out diff.png"),
        c.diff, [](const app::DeviceOptions&, const app::DiffCommand& command) {
            return app::runDiff(command);
        }));
    commands.push_back(declare(
        app.add_subcommand(
            "bench",
            "Measure per-frame times of every morph path (seed, cpu, vertex, compute, unmorphed) "
            "over generated grid meshes swept in N vertices, K targets, active targets, delta "
            "density and delta format; or, given an input FILE (any input render takes), over the "
            "file's frames (--frames N) or its pose (--time T, default the start; --weights "
            "applies). median_ms and p95_ms time the path's morph as the device or host measures "
            "it: compute = the dispatch, vertex = the draw (the morph runs inside it), unmorphed = "
            "the draw, on GPU timestamps (wall time where the device has none); cpu and seed = the "
            "host blend. wall_median_ms is the whole frame: morph, draw, submit, wait, read back. "
            "Example: vkmorph bench --vertices 1e4,1e5 --targets 1,8 --json bench.json"),
        c.bench, bench::runBench));
    commands.back().source = &c.bench.command.source;
    return commands;
}

// The whole command line; runCli adds the one catch for fatal Vulkan errors.
int runCommandLine(int argc, char** argv) {
    CLI::App app{"vkmorph: blend-shape morphing on the GPU with Vulkan (headless)", "vkmorph"};
    // Set before the commands are added, which take their parent's formatter.
    app.formatter(std::make_shared<WrappingFormatter>(helpWidth()));
    app.set_version_flag("--version", "vkmorph 0.1.0");
    app.require_subcommand(0, 1);
    app.fallthrough();
    ProgramOptions program;
    addProgramOptions(app, program);
    Commands options;
    const std::vector<Command> commands = addCommands(app, options);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        const std::string unknown = unknownWordMessage(app, argc, argv);
        app::printError((unknown.empty() ? std::string(e.what()) : unknown) +
                        seeHelp(commandWord(app, argc, argv)));
        return kExitUsage;
    }

    if (program.listGpus) {
        return app::listGpus();
    }
    io::InputLimits limits =
        io::inputLimits(program.maxFileMiB, program.maxVertices, program.maxTargets);
    limits.gltf.strict = program.strict;
    for (const Command& command : commands) {
        if (command.source != nullptr) {
            command.source->limits = limits;
        }
    }
    // Each parsed command finishes its own options (numbers, sizes, names), then runs.
    for (const Command& command : commands) {
        if (command.subcommand->parsed()) {
            std::string error;
            if (!command.finish(&error)) {
                app::printError(error + seeHelp(command.subcommand->get_name()));
                return kExitUsage;
            }
            return command.run(program.device);
        }
    }
    std::fputs(app.help().c_str(), stdout);
    return kExitUsage;
}

}  // namespace

int runCli(int argc, char** argv) {
    app::installInterruptHandlers();
    int exitCode = kExitFailure;
    try {
        exitCode = runCommandLine(argc, argv);
    } catch (const vk::FatalError& e) {
        // By now the unwinding has destroyed every Vulkan object (see vk/check.h).
        std::fflush(stdout);
        app::printError(e.what());
    }
    if (app::interrupted() && !app::interruptReported()) {
        // A command that does not stop part way (export, info, plan, diff) ran to its end.
        return app::reportInterrupt(exitCode == app::kExitOk
                                        ? "the command had finished; what it wrote is complete"
                                        : "the command had stopped");
    }
    return exitCode;
}

}  // namespace morph::cli
