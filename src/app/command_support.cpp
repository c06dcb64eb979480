#include "app/command_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "app/animation_output.h"
#include "app/empty_frame.h"
#include "app/file_names.h"
#include "app/interrupt.h"
#include "app/progress.h"
#include "core/morph.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace morph::app {

namespace fs = std::filesystem;

namespace {

// --push-log: the 128-byte push block of every frame, decoded, so what the shaders received can
// be compared with `vkmorph plan` (and between paths).
class PushLog {
public:
    explicit PushLog(std::string path) : mPath(std::move(path)) {
        mText = "frame,time,instance";
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 4; ++c) {
                mText += ",m" + std::to_string(r) + std::to_string(c);
            }
        }
        mText += ",w0,w1,w2,w3,target_count,weights_in_buffer\n";
    }

    // One row per drawn instance.
    void add(uint32_t frame, double time, const std::vector<render::MorphPushConstants>& pushes) {
        for (size_t i = 0; i < pushes.size(); ++i) {
            add(frame, time, i, pushes[i]);
        }
    }

    void add(uint32_t frame, double time, size_t instance, const render::MorphPushConstants& push) {
        if (mPath.empty()) {
            return;
        }
        char buffer[64];
        std::snprintf(buffer, sizeof(buffer), "%u,%.9g,%zu", frame, time, instance);
        mText += buffer;
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 4; ++c) {
                std::snprintf(buffer, sizeof(buffer), ",%.9g",
                              static_cast<double>(push.modelRows[r][c]));
                mText += buffer;
            }
        }
        for (int k = 0; k < 4; ++k) {
            std::snprintf(buffer, sizeof(buffer), ",%.9g",
                          static_cast<double>(push.pushedWeights[k]));
            mText += buffer;
        }
        mText += "," + std::to_string(push.targetCount) + "," +
                 std::to_string(push.usesActiveList() ? 1 : 0) + "\n";
    }

    bool finish(std::string* error) const {
        return mPath.empty() || io::writeFileAtomically(mPath, mText, error);
    }

private:
    std::string mPath;
    std::string mText;
};

}  // namespace

// Box filter by an integer factor: each output pixel averages factor x factor input pixels. The
// colour is weighted by alpha (sum c a / sum a), so a transparent pixel's colour, which shows
// nowhere, does not tint the thumbnail's edges; opaque images average plainly.
Image downscale(const Image& image, uint32_t factor) {
    if (factor <= 1) {
        return image;
    }
    Image out;
    out.width = std::max(1u, image.width / factor);
    out.height = std::max(1u, image.height / factor);
    out.rgba.resize(size_t{out.width} * out.height * 4);
    for (uint32_t y = 0; y < out.height; ++y) {
        for (uint32_t x = 0; x < out.width; ++x) {
            uint64_t sums[4] = {0, 0, 0, 0};
            uint64_t plain[3] = {0, 0, 0};
            uint32_t count = 0;
            for (uint32_t dy = 0; dy < factor && y * factor + dy < image.height; ++dy) {
                for (uint32_t dx = 0; dx < factor && x * factor + dx < image.width; ++dx) {
                    const uint8_t* p =
                        &image.rgba[(size_t{y * factor + dy} * image.width + x * factor + dx) * 4];
                    for (uint32_t c = 0; c < 3; ++c) {
                        sums[c] += uint64_t{p[c]} * p[3];
                        plain[c] += p[c];
                    }
                    sums[3] += p[3];
                    ++count;
                }
            }
            uint8_t* o = &out.rgba[(size_t{y} * out.width + x) * 4];
            for (uint32_t c = 0; c < 3; ++c) {
                o[c] = static_cast<uint8_t>(sums[3] > 0 ? (sums[c] + sums[3] / 2) / sums[3]
                                                        : (plain[c] + count / 2) / count);
            }
            o[3] = static_cast<uint8_t>((sums[3] + count / 2) / count);
        }
    }
    return out;
}

std::unique_ptr<vk::Context> openContext(const DeviceOptions& device, vk::ContextOptions options,
                                         int* exitCode) {
    options.validation = device.validation;
    options.gpuIndex = device.gpuIndex;
    std::string error;
    vk::ContextFailure failure;
    std::unique_ptr<vk::Context> context =
        options.createSurface ? vk::Context::createPresenting(options, &error, &failure)
                              : vk::Context::createHeadless(options, &error, &failure);
    if (context) {
        return context;
    }
    *exitCode = kExitFailure;
    switch (failure.kind) {
        case vk::ContextFailure::Kind::ValidationLayerMissing:
            error = std::string("--validation needs ") + vk::kValidationLayerName +
                    ", which is not installed (Debian: apt-get install vulkan-validationlayers)";
            break;
        case vk::ContextFailure::Kind::DeviceIndexOutOfRange:
            error = "--gpu " + std::to_string(device.gpuIndex) +
                    " is out of range: " + std::to_string(failure.deviceCount) +
                    " device(s) found (see --list-gpus)";
            *exitCode = kExitUsage;
            break;
        case vk::ContextFailure::Kind::Other:
            break;
    }
    printError(error);
    return nullptr;
}

std::optional<Session> openSession(const DeviceOptions& device,
                                   std::span<const MorphMesh* const> instances,
                                   const render::RendererOptions& options, int* exitCode,
                                   std::span<const uint32_t> jointCounts) {
    std::string error;
    Session session;
    session.context = openContext(device, vk::ContextOptions{}, exitCode);
    if (!session.context) {
        return std::nullopt;
    }
    session.renderer =
        render::MorphRenderer::create(*session.context, instances, options, &error, jointCounts);
    if (!session.renderer) {
        printError(error);
        *exitCode = kExitFailure;
        return std::nullopt;
    }
    return session;
}

int closeSession(std::optional<Session>& session, int exitCode) {
    if (!session) {
        return exitCode;
    }
    const std::shared_ptr<const vk::Context::DebugState> log = session->context->validationLog();
    session.reset();
    return validationVerdict(*log, exitCode);
}

int validationVerdict(const vk::Context::DebugState& log, int exitCode) {
    const uint32_t messages = log.messageCount.load();
    if (messages > 0 && exitCode == kExitOk) {
        printError(std::to_string(messages) +
                   " validation message(s) reported, teardown included (see above)");
        return kExitFailure;
    }
    return exitCode;
}

bool requireDrawable(const MorphSource& source) {
    if (source.instances().empty()) {
        printError(source.path() + ": the " + describe(source.kind()) +
                   " has no triangle meshes to draw");
        return false;
    }
    return true;
}

void prepareShading(const MorphSource& source, std::span<const double> times,
                    render::RendererOptions& options) {
    if (options.shading == render::Shading::Uv) {
        size_t without = 0;
        for (const MorphMesh* mesh : source.instances()) {
            without += mesh->findExtra("TEXCOORD_0") < 0 ? 1 : 0;
        }
        if (without > 0) {
            std::fprintf(stderr,
                         "vkmorph: warning: %s: --shading uv: %zu of %zu drawn meshes have no "
                         "TEXCOORD_0 and are drawn flat grey\n",
                         source.path().c_str(), without, source.instances().size());
        }
    }
    if (options.shading == render::Shading::Weights) {
        options.displacementScale = source.largestDisplacement(times);
    }
}

int listGpus() {
    std::string error;
    const std::optional<std::vector<vk::GpuInfo>> gpus = vk::Context::listGpus(&error);
    if (!gpus) {
        printError(error);
        return kExitFailure;
    }
    if (gpus->empty()) {
        printError("no Vulkan device found");
        return kExitFailure;
    }
    for (const vk::GpuInfo& gpu : *gpus) {
        std::printf("%u: %s (%s, Vulkan %s, driver 0x%x, vendor 0x%04x, device 0x%04x)\n",
                    gpu.index, gpu.name.c_str(), gpu.type.c_str(),
                    vk::formatVersion(gpu.apiVersion).c_str(), gpu.driverVersion, gpu.vendorId,
                    gpu.deviceId);
    }
    return kExitOk;
}

int prepareOutput(const std::string& out, bool animation) {
    const bool singleFile = isPngPath(out);
    if (animation && singleFile) {
        printError("--out " + out +
                   ": --frames writes one PNG per frame, so --out must be a directory");
        return kExitUsage;
    }
    if (!animation && !singleFile) {
        printError("--out " + out + ": a still image needs a FILE.png");
        return kExitUsage;
    }
    if (animation) {
        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec || !fs::is_directory(out)) {
            printError("--out " + out + ": cannot create directory" +
                       (ec ? ": " + ec.message() : std::string()));
            return kExitFailure;
        }
        return kExitOk;
    }
    return checkOutputFolder(out);
}

int checkOutputFolder(const std::string& path) {
    std::error_code ec;
    const fs::path folder = fs::path(path).parent_path();
    if (!folder.empty() && !fs::is_directory(folder, ec)) {
        printError(path + ": cannot write: " +
                   (fs::exists(folder, ec) ? folder.string() + " is not a directory"
                                           : "the folder " + folder.string() + " does not exist"));
        return kExitFailure;
    }
    return kExitOk;
}

render::RendererOptions rendererOptions(const RenderCommand& command) {
    render::RendererOptions options;
    options.width = command.width;
    options.height = command.height;
    options.path = command.path;
    options.multisample = command.multisample;
    options.materials = command.materials;
    options.background = command.view.background;
    options.shading = command.view.shading;
    options.toneMap = command.view.toneMap;
    options.exposureEv = command.view.exposureEv;
    return options;
}

render::RendererOptions exportRendererOptions(render::MorphPath path) {
    render::RendererOptions options;
    options.width = 16;
    options.height = 16;
    options.path = path;
    options.multisample = false;
    return options;
}

// Renders `input` into `image` (its storage reused when it has the size); `frames` is the
// caller's, reused from frame to frame.
void renderInput(const Session& session, const FrameInput& input,
                 std::vector<render::InstanceFrame>& frames, Image& image) {
    frames.resize(input.models.size());
    for (size_t i = 0; i < frames.size(); ++i) {
        frames[i] = {input.weights[i], input.models[i], input.jointsOf(i)};
    }
    session.renderer->renderFrame(frames, image);
}

namespace {

// Frames that drew no pixel of the model, reported once (app/empty_frame.h).
class EmptyFrames {
public:
    EmptyFrames(const RenderCommand& command, const MorphSource& source)
        : mCommand(command), mSource(source) {}

    // False (the error printed) when --strict makes an empty frame an error.
    bool check(const Image& image, uint32_t frame, const FrameInput& input, const Camera& camera) {
        if (!drawsNothing(image, mCommand.view.background)) {
            return true;
        }
        if (mCount++ == 0) {
            mFirst = frame;
            mFirstTime = input.time;
            mCause = emptyFrameCause(mSource, input, camera, mCommand.materials);
        }
        mLast = frame;
        if (mCommand.source.limits.gltf.strict) {
            printError(mSource.path() + ": " + what(1) + " (--strict)");
            return false;
        }
        return true;
    }

    // The one warning, when some frame drew nothing.
    void warn(uint32_t drawn) const {
        if (mCount > 0) {
            std::fprintf(stderr, "vkmorph: warning: %s: %s\n", mSource.path().c_str(),
                         what(drawn).c_str());
        }
    }

private:
    std::string what(uint32_t drawn) const {
        char time[48];
        std::snprintf(time, sizeof(time), "t = %.6g s", mFirstTime);
        std::string frames;
        if (!mCommand.source.frameCount) {
            frames = "the still (" + std::string(time) + ")";
        } else if (mCount == 1) {
            frames = "frame " + std::to_string(mFirst) + " (" + time + ")";
        } else {
            frames = std::to_string(mCount) + " of " + std::to_string(drawn) + " frames (" +
                     std::to_string(mFirst) + ".." + std::to_string(mLast) + ", the first at " +
                     time + ")";
        }
        return frames + " drew no pixel of the model: " + mCause;
    }

    const RenderCommand& mCommand;
    const MorphSource& mSource;
    uint32_t mCount = 0;
    uint32_t mFirst = 0;
    uint32_t mLast = 0;
    double mFirstTime = 0.0;
    std::string mCause;
};

}  // namespace

// Renders the frames of command.out's span (all frameCount without --frame-range): frames,
// contact sheet, animated outputs, push log.
int renderAnimation(const Session& session, const RenderCommand& command, const MorphSource& source,
                    uint32_t frameCount, const Camera& framedCamera) {
    std::string error;
    const FrameSpan span = frameSpan(command, frameCount);
    AnimationOutputs outputs(command, span, playbackRate(command, source, frameCount));
    if (!outputs.open(&error)) {
        printError(error);
        return kExitFailure;
    }
    PushLog pushLog(command.pushLog);
    const float aspect = static_cast<float>(command.width) / static_cast<float>(command.height);
    ProgressLine progress("render", span.end - span.first, command.quiet);
    EmptyFrames empty(command, source);
    Camera camera = framedCamera;
    std::vector<render::InstanceFrame> frames;
    uint32_t frame = span.first;
    for (; frame < span.end && !interrupted(); ++frame) {
        const FrameInput input = source.frameAt(source.frameTime(frame, frameCount));
        // An animated --gltf-camera node moves the camera with the frame.
        if (const std::optional<Camera> nodeCamera = source.frameCamera(input, aspect)) {
            camera = *nodeCamera;
            session.renderer->setCamera(camera);
        }
        Image image = outputs.reusableImage();
        renderInput(session, input, frames, image);
        if (!empty.check(image, frame, input, camera)) {
            progress.finish();
            return kExitUsage;
        }
        pushLog.add(frame, input.time, session.renderer->lastPushConstants());
        if (!outputs.addFrame(frame, input.time, std::move(image), &error)) {
            printError(error);
            return kExitFailure;
        }
        progress.advance(1);
    }
    progress.finish();
    if (frame < span.end) {
        // Interrupted: the frames handed to the encoders are written in full; the GIF and y4m
        // files, incomplete, are removed with their temporary names when `outputs` goes.
        if (!outputs.finishFrames(&error)) {
            printError(error);
            return kExitFailure;
        }
        return reportInterrupt(outputs.keptSummary(frame));
    }
    if (!outputs.finish(&error) || !pushLog.finish(&error)) {
        printError(error);
        return kExitFailure;
    }
    empty.warn(span.end - span.first);
    if (!command.quiet) {
        // With the video on standard output, the summary goes beside the progress line.
        std::fprintf(command.y4mPath == "-" ? stderr : stdout,
                     "wrote %s (%s path, %ux%u, %s, %ux MSAA)\n", outputs.summary().c_str(),
                     render::toString(command.path), command.width, command.height,
                     session.context->gpu().name.c_str(),
                     static_cast<unsigned>(session.renderer->samples()));
    }
    return kExitOk;
}

int renderStill(const Session& session, const RenderCommand& command, const MorphSource& source,
                const FrameInput& input, const Camera& camera) {
    std::string error;
    std::vector<render::InstanceFrame> frames;
    Image image;
    renderInput(session, input, frames, image);
    if (interrupted()) {
        return reportInterrupt("the still was dropped; " + command.out + " not written");
    }
    EmptyFrames empty(command, source);
    if (!empty.check(image, 0, input, camera)) {
        return kExitUsage;
    }
    empty.warn(1);
    PushLog pushLog(command.pushLog);
    pushLog.add(0, input.time, session.renderer->lastPushConstants());
    if (!io::writePng(command.out, image, &error, command.pngCompression) ||
        !pushLog.finish(&error)) {
        printError(error);
        return kExitFailure;
    }
    if (!command.quiet) {
        std::printf("wrote %s\n", command.out.c_str());
    }
    return kExitOk;
}

}  // namespace morph::app
