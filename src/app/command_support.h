// Pieces the subcommands share: loading OBJ morph sets, opening a device and renderer, writing
// animations (frames, contact sheet, push log) and stills. Internal to the app layer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "app/commands.h"
#include "core/image.h"
#include "core/mesh.h"
#include "render/morph_renderer.h"
#include "vk/context.h"

namespace morph::app {

// Box filter by an integer factor: each output pixel averages factor x factor input pixels.
Image downscale(const Image& image, uint32_t factor);

struct Session {
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<render::MorphRenderer> renderer;
};

// Creates the device and the renderer; prints the error and sets *exitCode on failure.
std::optional<Session> openSession(const DeviceOptions& device,
                                   std::span<const MorphMesh* const> instances,
                                   const render::RendererOptions& options, int* exitCode);
std::optional<Session> openSession(const DeviceOptions& device, const MorphMesh& mesh,
                                   const render::RendererOptions& options, int* exitCode);

// prepareOutput, then openSession with rendererOptions(command): the start of every `render`.
std::optional<Session> openRenderSession(const DeviceOptions& device,
                                         std::span<const MorphMesh* const> instances,
                                         const RenderCommand& command, int* exitCode);

// kExitFailure (with a message) if the validation layer reported anything, else kExitOk.
int validationVerdict(const Session& session);

// --weights must give exactly one weight per target; prints the error otherwise.
bool checkWeightCount(size_t weightCount, uint32_t targetCount);

bool isPngPath(const std::string& path);

// Appends the bounding sphere of `mesh` in every pose, carried by `model` (scaled by its largest
// axis, for squash and stretch and node scales): what a camera must hold for that draw.
void addWorldSphere(const MorphMesh& mesh, const glm::mat4& model, std::vector<glm::vec3>& centers,
                    std::vector<float>& radii);

// Prepares --out: a directory for animations (created), a .png file for stills. Prints the
// error and returns false when --out does not fit.
bool prepareOutput(const RenderCommand& command, bool animation);

render::RendererOptions rendererOptions(const RenderCommand& command);

// For `export`, which draws nothing a person sees: the smallest target keeps the set-up cheap.
render::RendererOptions exportRendererOptions(render::MorphPath path);

// What one frame draws: per instance, its weights and its object -> world transform.
struct FrameInput {
    double time = 0.0;
    std::vector<std::vector<float>> weights;
    std::vector<glm::mat4> models;
};

FrameInput singleInstanceFrame(double time, std::vector<float> weights, const glm::mat4& model);

// Renders frameCount frames into command.out (frames, contact sheet, push log).
int renderAnimation(const Session& session, const RenderCommand& command, uint32_t frameCount,
                    const std::function<FrameInput(uint32_t)>& frameInput);

// Renders one still into command.out (a .png file), plus the push log.
int renderStill(const Session& session, const RenderCommand& command, const FrameInput& input);

}  // namespace morph::app
