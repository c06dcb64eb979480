// Pieces the subcommands share: opening a device and renderer, writing animations (frames,
// contact sheet, push log) and stills. Internal to the app layer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>

#include "app/device_options.h"
#include "app/exit_status.h"
#include "app/morph_source.h"
#include "app/render_command.h"
#include "core/image.h"
#include "core/mesh.h"
#include "render/morph_renderer.h"
#include "vk/context.h"

namespace morph::app {

// Box filter by an integer factor: each output pixel averages factor x factor input pixels.
Image downscale(const Image& image, uint32_t factor);

// Declaration order is destruction order: the renderer goes before the device it uses.
struct Session {
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<render::MorphRenderer> renderer;
};

// Creates the Vulkan context with the device options (headless, or for a window where `options`
// sets createSurface); on failure prints the error, worded with the option that caused it, and
// sets *exitCode: kExitUsage for a --gpu index out of range, kExitFailure otherwise.
std::unique_ptr<vk::Context> openContext(const DeviceOptions& device, vk::ContextOptions options,
                                         int* exitCode);

// Creates the device and the renderer; prints the error and sets *exitCode on failure.
// `jointCounts`: MorphSource::instanceJointCounts, for the skinned instances.
std::optional<Session> openSession(const DeviceOptions& device,
                                   std::span<const MorphMesh* const> instances,
                                   const render::RendererOptions& options, int* exitCode,
                                   std::span<const uint32_t> jointCounts = {});

// Ends the session and gives the run's verdict: destroys the renderer, then the device and the
// instance, and only then reads the validation count, which covers everything from instance
// creation through teardown (objects left alive are reported at vkDestroyDevice). Returns
// exitCode, or kExitFailure with a message when exitCode was kExitOk and the layer reported
// anything.
int closeSession(std::optional<Session>& session, int exitCode);
// The verdict of closeSession for a run that owned its device some other way (`view`): call it
// once the Context is destroyed.
int validationVerdict(const vk::Context::DebugState& log, int exitCode);

// Prepares --out: a directory for animations (created), a .png file for stills (whose folder
// must exist). Prints the error and returns the exit status: kExitUsage when --out does not fit
// (a .png for --frames, a directory for a still), kExitFailure when it cannot be written (the
// folder cannot be created, or does not exist), as for any output that cannot be written.
int prepareOutput(const std::string& out, bool animation);

// An output file's folder must exist (checked before the work that fills the file): else one
// error line, "PATH: cannot write: ...", and kExitFailure, as when the write itself fails.
int checkOutputFolder(const std::string& path);

// `render` and `export` draw something: an input with no triangle mesh is a usage error.
bool requireDrawable(const MorphSource& source);

render::RendererOptions rendererOptions(const RenderCommand& command);

// What a --shading view needs from the input: uv warns on stderr, naming the file, when a drawn
// mesh has no TEXCOORD_0 (shown flat grey rather than refused, so the other meshes of a scene
// still show theirs); weights sets options.displacementScale to the largest displacement over
// `times`, the frames that are drawn, so one colour means one displacement across them.
void prepareShading(const MorphSource& source, std::span<const double> times,
                    render::RendererOptions& options);

// For `export`, which draws nothing a person sees: the smallest target keeps the set-up cheap.
render::RendererOptions exportRendererOptions(render::MorphPath path);

// Renders frameCount frames of the source into command.out (frames, contact sheet, push log),
// through `camera` (or the source's frameCamera where it has one). Frames that draw no pixel
// of the model get one warning naming the likely cause (app/empty_frame.h); with --strict the
// first is an error. Both return the exit status before the verdict of closeSession.
int renderAnimation(const Session& session, const RenderCommand& command, const MorphSource& source,
                    uint32_t frameCount, const Camera& camera);

// Renders one still into command.out (a .png file), plus the push log; an empty still is
// reported as renderAnimation reports an empty frame.
int renderStill(const Session& session, const RenderCommand& command, const MorphSource& source,
                const FrameInput& input, const Camera& camera);

}  // namespace morph::app
