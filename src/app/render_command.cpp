// `vkmorph render`: every input kind through one flow. The source gives the instances, the time
// range and frameAt(t); the camera is framed once for the whole sequence; each frame's weights
// and transforms become push constants (render/morph_renderer.h).
#include <charconv>

#include <CLI/CLI.hpp>

#include "app/command_support.h"
#include "app/commands.h"

namespace morph::app {

namespace {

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

void RenderCommand::addOptions(CLI::App* command) {
    source.add(command, SourceOptions::Timing::TimeOrFrames);
    view.add(command);
    command->add_option("--push-log", pushLog, "Write the push constants of every frame as CSV")
        ->type_name("FILE.csv");
    addPathOption(command, mPathText,
                  "Morph on the GPU in the vertex shader, in a compute shader, or on the CPU");
    command->add_option("--size", mSizeText, "Image size")->type_name("WxH")->capture_default_str();
    command->add_flag("--no-msaa", mNoMsaa, "One sample per pixel instead of 4x MSAA");
    command->add_option("--out", out, "FILE.png for a still, a directory for --frames")
        ->required()
        ->type_name("FILE.png|DIR");
}

bool RenderCommand::finish(std::string* error) {
    if (!source.finish(error) || !view.finish(source.args, error) ||
        !parseSize(mSizeText, render::kMaxImageSide, &width, &height, error)) {
        return false;
    }
    path = *render::parseMorphPath(mPathText);
    multisample = !mNoMsaa;
    return true;
}

int runRender(const DeviceOptions& device, const RenderCommand& command) {
    const SourceArgs& args = command.source.args;
    const bool animation = args.frameCount.has_value();
    if (!animation && !args.time && !args.weights) {
        printError("render " + args.path +
                   " needs --time T or --weights w1,.. (a still), or --frames N (an animation)");
        return kExitUsage;
    }
    const std::unique_ptr<MorphSource> source = openSource(args);
    if (!source || !requireDrawable(*source)) {
        return kExitUsage;
    }
    const double stillTime = args.time.value_or(source->startTime());
    const std::vector<double> times =
        animation ? source->frameTimes(*args.frameCount) : std::vector<double>{stillTime};
    if (!source->framesStayFinite(times) || !prepareOutput(command.out, animation)) {
        return kExitUsage;
    }
    int openExitCode = kExitOk;
    std::optional<Session> session =
        openSession(device, source->instances(), rendererOptions(command), &openExitCode);
    if (!session) {
        return openExitCode;
    }
    const float aspect = static_cast<float>(command.width) / static_cast<float>(command.height);
    // Framed once on every frame that is drawn.
    session->renderer->setCamera(source->viewCamera(command.view.view, times, aspect));
    const int exitCode = animation ? renderAnimation(*session, command, *source, *args.frameCount)
                                   : renderStill(*session, command, source->frameAt(stillTime));
    return closeSession(session, exitCode);
}

}  // namespace morph::app
