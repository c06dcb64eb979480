// `vkmorph render`: every input kind through one flow. The source gives the instances, the time
// range and frameAt(t); the camera is framed once for the whole sequence; each frame's weights
// and transforms become push constants (render/morph_renderer.h).
#include <cctype>
#include <charconv>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "app/animation_output.h"
#include "app/command_support.h"
#include "app/commands.h"
#include "io/image_io.h"

namespace morph::app {

namespace {

// --fps: GIF delays are whole centiseconds and y4m rates integer ratios, so rates below one
// frame per 100 s or above 1000 frames per second are typos, not animations.
constexpr double kMinFps = 0.01;
constexpr double kMaxFps = 1000.0;

bool parseUnsigned(std::string_view text, uint32_t* value) {
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
    return ec == std::errc() && ptr == end && !text.empty();
}

}  // namespace

// "WxH" with both sides in 1..maxSide.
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

void addPathOption(CLI::App* command, std::string& pathText, const std::string& help) {
    using render::MorphPath;
    command->add_option("--path", pathText, help)
        ->check(
            CLI::IsMember({render::toString(MorphPath::Vertex),
                           render::toString(MorphPath::Compute), render::toString(MorphPath::Cpu)}))
        ->capture_default_str();
}

void addNoMaterialsOption(CLI::App* command, bool& noMaterials) {
    command->add_flag("--no-materials", noMaterials,
                      "Ignore the files' materials: draw every mesh in the classic single colour, "
                      "both sides lit");
}

void RenderCommand::addOptions(CLI::App* command) {
    source.add(command, SourceOptions::Timing::TimeOrFrames);
    view.add(command);
    command->add_option("--push-log", pushLog, "Write the push constants of every frame as CSV")
        ->type_name("FILE.csv");
    addPathOption(command, mPathText,
                  "Morph on the GPU in the vertex shader, in a compute shader, or on the CPU");
    command->add_option("--size", mSizeText, "Image size")->type_name("WxH")->capture_default_str();
    command->add_flag("--no-msaa", mNoMsaa, "One sample per pixel instead of 4x MSAA");
    addNoMaterialsOption(command, mNoMaterials);
    command->add_option("--out", out, "FILE.png for a still, a directory for --frames")
        ->required()
        ->type_name("FILE.png|DIR");
    command
        ->add_option("--png-compression", pngCompression,
                     "zlib level of the PNG files: 0 stores, 1 is fastest, 9 smallest")
        ->check(CLI::Range(io::kMinPngCompression, io::kMaxPngCompression))
        ->type_name("0..9")
        ->capture_default_str();
    command->add_option("--gif", gifPath, "--frames: also write a looping animated GIF")
        ->type_name("FILE.gif");
    command
        ->add_option("--y4m", y4mPath,
                     "--frames: also write raw YUV4MPEG2 video (4:2:0), '-' for standard output")
        ->type_name("FILE.y4m|-");
    mFpsOption = command
                     ->add_option("--fps", mFps,
                                  "Playback rate of --gif and --y4m (default: the scene's "
                                  "frame_rate, else real time)")
                     ->check(CLI::Range(kMinFps, kMaxFps))
                     ->type_name("RATE");
    command->add_flag("--no-frames", mNoFrames,
                      "--frames: write only --gif, --y4m and the contact sheet, no frame PNGs");
    command
        ->add_option("--frame-range", mFrameRangeText,
                     "--frames: render only frames A..B-1 of the sequence, numbered and "
                     "drawn as in the whole render (to split it across jobs)")
        ->type_name("A:B");
    command->add_flag("--overwrite", overwrite,
                      "--frames: remove frame_*.png files of another render from --out first");
    command->add_flag("--quiet", quiet, "No progress line and no summary");
}

namespace {

// "A:B" with 0 <= A < B <= frameCount.
bool parseFrameRange(const std::string& text, uint32_t frameCount,
                     std::pair<uint32_t, uint32_t>* range, std::string* error) {
    const size_t colon = text.find(':');
    if (colon == std::string::npos ||
        !parseUnsigned(std::string_view(text).substr(0, colon), &range->first) ||
        !parseUnsigned(std::string_view(text).substr(colon + 1), &range->second)) {
        *error = "--frame-range '" + text + "': expected A:B, frames A..B-1, e.g. 0:60";
        return false;
    }
    if (range->first >= range->second || range->second > frameCount) {
        *error = "--frame-range '" + text + "': needs A < B <= --frames (" +
                 std::to_string(frameCount) + ")";
        return false;
    }
    return true;
}

bool hasExtension(const std::string& path, const char* extension) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) {
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return ext == extension;
}

}  // namespace

bool RenderCommand::finish(std::string* error) {
    if (!source.finish(error) || !view.finish(source.args, error) ||
        !parseSize(mSizeText, render::kMaxImageSide, &width, &height, error)) {
        return false;
    }
    path = *render::parseMorphPath(mPathText);
    multisample = !mNoMsaa;
    materials = !mNoMaterials;
    writeFrames = !mNoFrames;
    // The options that shape an animation's outputs need one.
    const std::pair<bool, const char*> animationOnly[] = {
        {!gifPath.empty(), "--gif"}, {!y4mPath.empty(), "--y4m"},
        {mNoFrames, "--no-frames"},  {!mFrameRangeText.empty(), "--frame-range"},
        {overwrite, "--overwrite"},  {mFpsOption->count() > 0, "--fps"},
    };
    for (const auto& [given, name] : animationOnly) {
        if (given && !source.args.frameCount) {
            *error = std::string(name) + " applies to animations: give --frames N";
            return false;
        }
    }
    if (!gifPath.empty() && !hasExtension(gifPath, ".gif")) {
        *error = "--gif " + gifPath + ": expected FILE.gif";
        return false;
    }
    if (!y4mPath.empty() && y4mPath != "-" && !hasExtension(y4mPath, ".y4m")) {
        *error = "--y4m " + y4mPath + ": expected FILE.y4m, or - for standard output";
        return false;
    }
    if (mFpsOption->count() > 0) {
        if (gifPath.empty() && y4mPath.empty()) {
            *error = "--fps sets the playback rate of --gif and --y4m: give one of them";
            return false;
        }
        fps = mFps;
    }
    if (!mFrameRangeText.empty()) {
        std::pair<uint32_t, uint32_t> range;
        if (!parseFrameRange(mFrameRangeText, *source.args.frameCount, &range, error)) {
            return false;
        }
        frameRange = range;
        if (mNoFrames && gifPath.empty() && y4mPath.empty()) {
            // A slice writes no contact sheet, so it would write nothing at all.
            *error = "--no-frames with --frame-range writes nothing: give --gif or --y4m";
            return false;
        }
    }
    return true;
}

int runRender(const DeviceOptions& device, const RenderCommand& command) {
    const SourceArgs& args = command.source.args;
    const bool animation = args.frameCount.has_value();
    const std::unique_ptr<MorphSource> source = openSource(args);
    if (!source || !requireDrawable(*source)) {
        return kExitUsage;
    }
    // A still without --time is the pose at the start of the input's time range: the file's own
    // weights for a glTF without animation, the neutral for an OBJ without targets.
    const double stillTime = args.time.value_or(source->startTime());
    const std::vector<double> times =
        animation ? source->frameTimes(*args.frameCount) : std::vector<double>{stillTime};
    if (!source->framesStayFinite(times)) {
        return kExitUsage;
    }
    if (const int status = prepareOutput(command.out, animation); status != kExitOk) {
        return status;
    }
    if (animation) {
        if (const int status = clearStaleFrames(command, frameSpan(command, *args.frameCount));
            status != kExitOk) {
            return status;
        }
    }
    render::RendererOptions options = rendererOptions(command);
    prepareShading(*source, times, options);
    int openExitCode = kExitOk;
    std::optional<Session> session =
        openSession(device, source->instances(), options, &openExitCode);
    if (!session) {
        return openExitCode;
    }
    const float aspect = static_cast<float>(command.width) / static_cast<float>(command.height);
    // Framed once on every frame that is drawn.
    const Camera camera = source->viewCamera(command.view.view, times, aspect);
    session->renderer->setCamera(camera);
    const int exitCode =
        animation ? renderAnimation(*session, command, *source, *args.frameCount, camera)
                  : renderStill(*session, command, *source, source->frameAt(stillTime), camera);
    return closeSession(session, exitCode);
}

}  // namespace morph::app
