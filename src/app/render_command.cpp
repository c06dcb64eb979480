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
    std::optional<Session> session = openSession(device, source->instances(), options,
                                                 &openExitCode, source->instanceJointCounts());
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
