// `vkmorph render`: every input kind through one flow. The source gives the instances, the time
// range and frameAt(t); the camera is framed once for the whole sequence; each frame's weights
// and transforms become push constants (render/morph_renderer.h).
#include "app/render_command.h"

#include "app/animation_output.h"
#include "app/command_support.h"
#include "app/exit_status.h"

namespace morph::app {

int runRender(const DeviceOptions& device, const RenderCommand& command) {
    const SourceArgs& args = command.source;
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
    if (!source->framesStayFinite(times) || !prepareOutput(command.out, animation) ||
        (animation && !clearStaleFrames(command, frameSpan(command, *args.frameCount)))) {
        return kExitUsage;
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
    session->renderer->setCamera(source->viewCamera(command.view.view, times, aspect));
    const int exitCode = animation ? renderAnimation(*session, command, *source, *args.frameCount)
                                   : renderStill(*session, command, source->frameAt(stillTime));
    return closeSession(session, exitCode);
}

}  // namespace morph::app
