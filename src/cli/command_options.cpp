// The options of render, export, plan, info, diff and view, and the checks of their values.
#include <filesystem>
#include <utility>

#include <CLI/CLI.hpp>

#include "app/file_names.h"
#include "cli/command_options.h"
#include "cli/number_list.h"
#include "io/image_io.h"

namespace morph::cli {

namespace {

// --fps: GIF delays are whole centiseconds and y4m rates integer ratios, so rates below one
// frame per 100 s or above 1000 frames per second are typos, not animations.
constexpr double kMinFps = 0.01;
constexpr double kMaxFps = 1000.0;

// "A:B" with 0 <= A < B <= frameCount.
bool parseFrameRange(const std::string& text, uint32_t frameCount,
                     std::pair<uint32_t, uint32_t>* range, std::string* error) {
    const size_t colon = text.find(':');
    const std::optional<uint32_t> first =
        colon == std::string::npos ? std::nullopt
                                   : parseNumber<uint32_t>(std::string_view(text).substr(0, colon));
    const std::optional<uint32_t> end =
        colon == std::string::npos
            ? std::nullopt
            : parseNumber<uint32_t>(std::string_view(text).substr(colon + 1));
    if (!first || !end) {
        *error = "--frame-range '" + text + "': expected A:B, frames A..B-1, e.g. 0:60";
        return false;
    }
    *range = {*first, *end};
    if (range->first >= range->second || range->second > frameCount) {
        *error = "--frame-range '" + text + "': needs A < B <= --frames (" +
                 std::to_string(frameCount) + ")";
        return false;
    }
    return true;
}

}  // namespace

void RenderOptions::add(CLI::App* cli) {
    mSource.add(cli, &command.source, SourceOptions::Timing::TimeOrFrames);
    mView.add(cli);
    cli->add_option("--push-log", command.pushLog, "Write the push constants of every frame as CSV")
        ->type_name("FILE.csv");
    addPathOption(cli, mPathText,
                  "Morph on the GPU in the vertex shader, in a compute shader, or on the CPU");
    cli->add_option("--size", mSizeText, "Image size")->type_name("WxH")->capture_default_str();
    cli->add_flag("--no-msaa", mNoMsaa, "One sample per pixel instead of 4x MSAA");
    addNoMaterialsOption(cli, mNoMaterials);
    cli->add_option("-o,--out", command.out, "FILE.png for a still, a directory for --frames")
        ->required()
        ->type_name("FILE.png|DIR");
    cli->add_option("--png-compression", command.pngCompression,
                    "zlib level of the PNG files: 0 stores, 1 is fastest, 9 smallest")
        ->check(CLI::Range(io::kMinPngCompression, io::kMaxPngCompression))
        ->type_name("0..9")
        ->capture_default_str();
    cli->add_option("--gif", command.gifPath, "--frames: also write a looping animated GIF")
        ->type_name("FILE.gif");
    cli->add_option("--y4m", command.y4mPath,
                    "--frames: also write raw YUV4MPEG2 video (4:2:0), '-' for standard output")
        ->type_name("FILE.y4m|-");
    mFpsOption = addNumberOption(cli, "--fps", mFps,
                                 "Playback rate of --gif and --y4m (default: the scene's "
                                 "frame_rate, else real time)")
                     ->check(CLI::Range(kMinFps, kMaxFps))
                     ->type_name("RATE");
    cli->add_flag("--no-frames", mNoFrames,
                  "--frames: write only --gif, --y4m and the contact sheet, no frame PNGs");
    cli->add_option("--frame-range", mFrameRangeText,
                    "--frames: render only frames A..B-1 of the sequence, numbered and "
                    "drawn as in the whole render (to split it across jobs)")
        ->type_name("A:B");
    cli->add_flag("--overwrite", command.overwrite,
                  "--frames: remove frame_*.png files of another render from --out first");
    cli->add_flag("-q,--quiet", command.quiet, "No progress line and no summary");
}

bool RenderOptions::finish(std::string* error) {
    app::RenderCommand& c = command;
    if (!mSource.finish(error) || !mView.finish(c.source, &c.view, error) ||
        !parseSize(mSizeText, render::kMaxImageSide, &c.width, &c.height, error)) {
        return false;
    }
    c.path = *render::parseMorphPath(mPathText);
    c.multisample = !mNoMsaa;
    c.materials = !mNoMaterials;
    c.writeFrames = !mNoFrames;
    // The options that shape an animation's outputs need one.
    const std::pair<bool, const char*> animationOnly[] = {
        {!c.gifPath.empty(), "--gif"}, {!c.y4mPath.empty(), "--y4m"},
        {mNoFrames, "--no-frames"},    {!mFrameRangeText.empty(), "--frame-range"},
        {c.overwrite, "--overwrite"},  {mFpsOption->count() > 0, "--fps"},
    };
    for (const auto& [given, name] : animationOnly) {
        if (given && !c.source.frameCount) {
            *error = std::string(name) + " applies to animations: give --frames N";
            return false;
        }
    }
    if (!c.gifPath.empty() && !app::hasExtension(c.gifPath, ".gif")) {
        *error = "--gif " + c.gifPath + ": expected FILE.gif";
        return false;
    }
    if (!c.y4mPath.empty() && c.y4mPath != "-" && !app::hasExtension(c.y4mPath, ".y4m")) {
        *error = "--y4m " + c.y4mPath + ": expected FILE.y4m, or - for standard output";
        return false;
    }
    if (mFpsOption->count() > 0) {
        if (c.gifPath.empty() && c.y4mPath.empty()) {
            *error = "--fps sets the playback rate of --gif and --y4m: give one of them";
            return false;
        }
        c.fps = mFps;
    }
    if (!mFrameRangeText.empty()) {
        std::pair<uint32_t, uint32_t> range;
        if (!parseFrameRange(mFrameRangeText, *c.source.frameCount, &range, error)) {
            return false;
        }
        c.frameRange = range;
        if (mNoFrames && c.gifPath.empty() && c.y4mPath.empty()) {
            // A slice writes no contact sheet, so it would write nothing at all.
            *error = "--no-frames with --frame-range writes nothing: give --gif or --y4m";
            return false;
        }
    }
    return true;
}

void ExportOptions::add(CLI::App* cli) {
    mSource.add(cli, &command.source, SourceOptions::Timing::TimeOnly);
    addPathOption(cli, mPathText, "Which morph path computes the result");
    cli->add_option("-o,--out", command.out, "Output mesh")->required()->type_name("MESH.obj");
}

bool ExportOptions::finish(std::string* error) {
    if (!mSource.finish(error)) {
        return false;
    }
    command.path = *render::parseMorphPath(mPathText);
    const std::string ext = std::filesystem::path(command.out).extension().string();
    if (ext != ".obj" && ext != ".OBJ") {
        *error = "--out " + command.out + ": export writes an OBJ mesh; name it .obj";
        return false;
    }
    return true;
}

void PlanOptions::add(CLI::App* cli) {
    mSource.add(cli, &command.source, SourceOptions::Timing::FramesOnly);
    cli->add_option("--format", mFormatText, "Output format")
        ->check(CLI::IsMember({"csv", "json"}))
        ->capture_default_str();
    cli->add_option("--plot", command.plotPath,
                    "Also draw position, speed, f, stretch and every target's weight against time")
        ->type_name("FILE.png");
}

bool PlanOptions::finish(std::string* error) {
    if (!mSource.finish(error)) {
        return false;
    }
    command.format = mFormatText == "json" ? app::PlanFormat::Json : app::PlanFormat::Csv;
    if (!command.plotPath.empty() &&
        std::filesystem::path(command.plotPath).extension() != ".png") {
        *error = "--plot " + command.plotPath + ": the plot is written as PNG; name it .png";
        return false;
    }
    return true;
}

void InfoOptions::add(CLI::App* cli) {
    mSource.add(cli, &command.source, SourceOptions::Timing::TimeOnly);
}

bool InfoOptions::finish(std::string* error) {
    return mSource.finish(error);
}

void DiffOptions::add(CLI::App* cli) {
    cli->add_option("expected", command.expectedPath, "The reference image")
        ->required()
        ->type_name("EXPECTED.png");
    cli->add_option("actual", command.actualPath, "The image to check")
        ->required()
        ->type_name("ACTUAL.png");
    cli->add_option("--tolerance", command.tolerance,
                    "A pixel differs when some channel (R, G, B or A) differs by more than N")
        ->check(CLI::Range(0u, 255u))
        ->type_name("N")
        ->capture_default_str();
    addNumberOption(cli, "--max-fraction", command.maxFraction,
                    "Pass while at most this fraction of the pixels differ (0.005 = 0.5 %)")
        ->check(CLI::Range(0.0, 1.0))
        ->type_name("F")
        ->capture_default_str();
    cli->add_option("-o,--out", command.out,
                    "Write a heat map of the differences: grey within tolerance, red to "
                    "yellow to white beyond it")
        ->type_name("DIFF.png");
}

bool DiffOptions::finish(std::string* error) {
    if (!command.out.empty() && !app::isPngPath(command.out)) {
        *error = "--out " + command.out + ": diff writes its heat map as PNG; name it .png";
        return false;
    }
    return true;
}

void ViewCommandOptions::add(CLI::App* cli) {
    mSource.add(cli, &command.source, SourceOptions::Timing::TimeOnly);
    mView.add(cli);
    addPathOption(cli, mPathText,
                  "The morph path to start with (vertex, compute, cpu); P or the panel switches "
                  "it while the window is open");
    cli->add_option("--size", mSizeText, "The window's initial size")
        ->type_name("WxH")
        ->capture_default_str();
    cli->add_flag("--no-msaa", mNoMsaa, "One sample per pixel instead of 4x MSAA");
    addNoMaterialsOption(cli, mNoMaterials);
    cli->add_flag("--no-vsync", mNoVsync,
                  "Present as fast as frames are drawn (mailbox or immediate) instead of at "
                  "the display's refresh");
    cli->add_flag("--no-ui", mNoUi, "Hide the panel: the window shows the frame alone");
    mFrames = cli->add_option("--frames", mFrameCount,
                              "Draw N frames, then exit (the clock then steps 1/60 s a frame)")
                  ->check(CLI::Range(1u, app::kMaxFrames))
                  ->type_name("N");
    cli->add_option("--screenshot", command.screenshotPath,
                    "Write the last frame, as read back from the swapchain, to FILE.png")
        ->type_name("FILE.png");
    cli->add_option("--script", command.scriptPath,
                    "Timed events: 'FRAME key space|p|s|r|y|esc', 'FRAME resize WxH', 'FRAME "
                    "minimize', 'FRAME restore', 'FRAME ui on|off', one a line")
        ->type_name("FILE");
}

bool ViewCommandOptions::finish(std::string* error) {
    app::ViewCommand& c = command;
    if (!mSource.finish(error) || !mView.finish(c.source, &c.view, error) ||
        !parseSize(mSizeText, render::kMaxImageSide, &c.width, &c.height, error)) {
        return false;
    }
    if (!c.screenshotPath.empty() && !app::isPngPath(c.screenshotPath)) {
        *error = "--screenshot " + c.screenshotPath + ": expected a .png file name";
        return false;
    }
    c.path = *render::parseMorphPath(mPathText);
    c.multisample = !mNoMsaa;
    c.materials = !mNoMaterials;
    c.vsync = !mNoVsync;
    c.showPanel = !mNoUi;
    if (mFrames->count() > 0) {
        c.frameCount = mFrameCount;
    }
    return true;
}

}  // namespace morph::cli
