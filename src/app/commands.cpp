#include "app/commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>

#include "core/camera.h"
#include "core/morph.h"
#include "core/timing.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/obj_loader.h"
#include "io/obj_writer.h"
#include "io/plot.h"
#include "io/scene_loader.h"
#include "vk/context.h"

namespace morph::app {

namespace {

namespace fs = std::filesystem;

// The contact sheet shows at most this many frames (evenly sampled) and is at most this wide,
// so a 10,000-frame render still gets a sheet a person can open.
constexpr uint32_t kMaxSheetFrames = 48;
constexpr uint32_t kMaxSheetWidth = 2048;

std::optional<MorphMesh> loadMorphMesh(const MorphInputs& inputs, std::string* error) {
    std::vector<std::string> names{inputs.neutralPath};
    std::optional<Mesh> neutral = io::loadObj(inputs.neutralPath, error);
    if (!neutral) {
        return std::nullopt;
    }
    std::vector<Mesh> targets;
    targets.reserve(inputs.targetPaths.size());
    for (const std::string& path : inputs.targetPaths) {
        std::optional<Mesh> target = io::loadObj(path, error);
        if (!target) {
            return std::nullopt;
        }
        targets.push_back(std::move(*target));
        names.push_back(path);
    }
    return buildMorphMesh(*neutral, targets, names, error);
}

// Box filter by an integer factor: each output pixel averages factor x factor input pixels.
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
            for (uint32_t c = 0; c < 4; ++c) {
                uint32_t sum = 0;
                uint32_t count = 0;
                for (uint32_t dy = 0; dy < factor && y * factor + dy < image.height; ++dy) {
                    for (uint32_t dx = 0; dx < factor && x * factor + dx < image.width; ++dx) {
                        sum +=
                            image.rgba[(size_t{y * factor + dy} * image.width + x * factor + dx) *
                                           4 +
                                       c];
                        ++count;
                    }
                }
                out.rgba[(size_t{y} * out.width + x) * 4 + c] =
                    static_cast<uint8_t>((sum + count / 2) / count);
            }
        }
    }
    return out;
}

struct Session {
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<render::MorphRenderer> renderer;
};

// Creates the device and the renderer; prints the error and returns the exit code on failure.
std::optional<Session> openSession(const DeviceOptions& device, const MorphMesh& mesh,
                                   const render::RendererOptions& options, int* exitCode) {
    std::string error;
    Session session;
    vk::ContextOptions contextOptions;
    contextOptions.validation = device.validation;
    contextOptions.gpuIndex = device.gpuIndex;
    session.context = vk::Context::createHeadless(contextOptions, &error);
    if (!session.context) {
        printError(error);
        *exitCode = error.rfind("--gpu", 0) == 0 ? kExitUsage : kExitFailure;
        return std::nullopt;
    }
    session.renderer = render::MorphRenderer::create(*session.context, mesh, options, &error);
    if (!session.renderer) {
        printError(error);
        *exitCode = kExitFailure;
        return std::nullopt;
    }
    return session;
}

int validationVerdict(const Session& session) {
    if (session.context->validationMessageCount() > 0) {
        printError(std::to_string(session.context->validationMessageCount()) +
                   " validation message(s) reported (see above)");
        return kExitFailure;
    }
    return kExitOk;
}

// --weights must give exactly one weight per target: a miscount is almost always a mistake.
bool checkWeightCount(size_t weightCount, uint32_t targetCount) {
    if (weightCount == targetCount) {
        return true;
    }
    printError("--weights has " + std::to_string(weightCount) + " value(s) but there are " +
               std::to_string(targetCount) + " target(s)");
    return false;
}

bool isPngPath(const std::string& path) {
    const std::string ext = fs::path(path).extension().string();
    return ext == ".png" || ext == ".PNG";
}

}  // namespace

void printError(const std::string& message) {
    std::fprintf(stderr, "vkmorph: error: %s\n", message.c_str());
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

namespace {

// Writes frame_NNNN.png files and, at the end, contact_sheet.png from evenly sampled frames.
class AnimationWriter {
public:
    AnimationWriter(fs::path dir, uint32_t frameCount, uint32_t frameWidth)
        : mDir(std::move(dir)),
          mFrameCount(frameCount),
          mSheetFrames(std::min(frameCount, kMaxSheetFrames)),
          mColumns(static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(mSheetFrames))))),
          mFactor(std::max<uint32_t>(
              1, (frameWidth * mColumns + kMaxSheetWidth - 1) / kMaxSheetWidth)) {}

    bool addFrame(uint32_t frame, const Image& image, std::string* error) {
        char name[32];
        std::snprintf(name, sizeof(name), "frame_%04u.png", frame);
        if (!io::writePng(mDir / name, image, error)) {
            return false;
        }
        if (mThumbnails.size() < mSheetFrames &&
            frame == uint64_t{mThumbnails.size()} * mFrameCount / mSheetFrames) {
            mThumbnails.push_back(downscale(image, mFactor));
        }
        return true;
    }

    bool finish(std::string* error) {
        return io::writePng(sheetPath(), io::makeContactSheet(mThumbnails, mColumns), error);
    }

    fs::path sheetPath() const { return mDir / "contact_sheet.png"; }

private:
    fs::path mDir;
    uint32_t mFrameCount;
    uint32_t mSheetFrames;
    uint32_t mColumns;
    uint32_t mFactor;
    std::vector<Image> mThumbnails;
};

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
                 std::to_string(push.weightsInBuffer) + "\n";
    }

    bool finish(std::string* error) const {
        return mPath.empty() || io::writeFileAtomically(mPath, mText, error);
    }

private:
    std::string mPath;
    std::string mText;
};

// Prepares --out: a directory for animations (created), a .png file for stills.
bool prepareOutput(const RenderCommand& command, bool animation) {
    const bool singleFile = isPngPath(command.out);
    if (animation && singleFile) {
        printError("--out " + command.out +
                   ": --frames writes one PNG per frame, so --out must be a directory");
        return false;
    }
    if (!animation && !singleFile) {
        printError("--out " + command.out + ": a still image needs a FILE.png");
        return false;
    }
    if (animation) {
        std::error_code ec;
        fs::create_directories(command.out, ec);
        if (ec || !fs::is_directory(command.out)) {
            printError("--out " + command.out + ": cannot create directory" +
                       (ec ? ": " + ec.message() : std::string()));
            return false;
        }
    }
    return true;
}

render::RendererOptions rendererOptions(const RenderCommand& command) {
    render::RendererOptions options;
    options.width = command.width;
    options.height = command.height;
    options.path = command.path;
    options.multisample = command.multisample;
    return options;
}

struct FrameInput {
    double time = 0.0;
    std::vector<float> weights;
    glm::mat4 model{1.0f};
};

// Renders frameCount frames into command.out (frames, contact sheet, push log).
int renderAnimation(const Session& session, const RenderCommand& command, uint32_t frameCount,
                    const std::function<FrameInput(uint32_t)>& frameInput) {
    std::string error;
    AnimationWriter writer(command.out, frameCount, command.width);
    PushLog pushLog(command.pushLog);
    for (uint32_t frame = 0; frame < frameCount; ++frame) {
        const FrameInput input = frameInput(frame);
        const Image image = session.renderer->renderFrame(input.weights, input.model);
        pushLog.add(frame, input.time, session.renderer->lastPushConstants());
        if (!writer.addFrame(frame, image, &error)) {
            printError(error);
            return kExitFailure;
        }
    }
    if (!writer.finish(&error) || !pushLog.finish(&error)) {
        printError(error);
        return kExitFailure;
    }
    std::printf("wrote %u frames and %s (%s path, %ux%u, %s, %ux MSAA)\n", frameCount,
                writer.sheetPath().string().c_str(), render::toString(command.path), command.width,
                command.height, session.context->gpu().name.c_str(),
                static_cast<unsigned>(session.renderer->samples()));
    return validationVerdict(session);
}

int renderStill(const Session& session, const RenderCommand& command, const FrameInput& input) {
    std::string error;
    const Image image = session.renderer->renderFrame(input.weights, input.model);
    PushLog pushLog(command.pushLog);
    pushLog.add(0, input.time, session.renderer->lastPushConstants());
    if (!io::writePng(command.out, image, &error) || !pushLog.finish(&error)) {
        printError(error);
        return kExitFailure;
    }
    std::printf("wrote %s\n", command.out.c_str());
    return validationVerdict(session);
}

int runRenderObj(const DeviceOptions& device, const RenderCommand& command) {
    if (command.time) {
        printError("--time applies to scene files; give --weights for OBJ input");
        return kExitUsage;
    }
    if (command.inputs.targetPaths.empty()) {
        printError("render " + command.inputs.neutralPath +
                   " needs at least one --target POSE.obj");
        return kExitUsage;
    }
    if (!command.weights && !command.frameCount) {
        printError("render needs --weights w1,.. (a still) or --frames N (an animation)");
        return kExitUsage;
    }
    std::string error;
    std::optional<MorphMesh> mesh = loadMorphMesh(command.inputs, &error);
    if (!mesh) {
        printError(error);
        return kExitUsage;
    }
    const uint32_t targetCount = mesh->targetCount();
    if (command.weights && !checkWeightCount(command.weights->size(), targetCount)) {
        return kExitUsage;
    }
    if (!prepareOutput(command, command.frameCount.has_value())) {
        return kExitUsage;
    }
    int exitCode = kExitOk;
    std::optional<Session> session =
        openSession(device, *mesh, rendererOptions(command), &exitCode);
    if (!session) {
        return exitCode;
    }
    if (command.weights) {
        return renderStill(*session, command, {0.0, *command.weights, glm::mat4(1.0f)});
    }
    const double period = command.periodSeconds.value_or(2.0);
    return renderAnimation(*session, command, *command.frameCount, [&](uint32_t frame) {
        // The lecture's f = (t mod T) / T at t = frame * T / N, optionally mirrored.
        const double t = frameTime(frame, *command.frameCount, period);
        double u = loopFraction(t, period);
        if (command.pingPong) {
            u = pingPong(u);
        }
        return FrameInput{t, sequenceWeights(u, targetCount), glm::mat4(1.0f)};
    });
}

// A camera that holds every frame of the scene: the smallest sphere around the frames' centres
// that contains the mesh's bounding sphere carried along by each frame's transform (scaled by its
// largest axis, for squash and stretch).
Camera sceneCamera(const MorphMesh& mesh, const SceneAnimation& scene, float aspectRatio) {
    const glm::vec3 meshCenter = morphBounds(mesh).center();
    const float meshRadius = morphRadius(mesh, meshCenter);
    constexpr uint32_t kSamples = 256;
    std::vector<glm::vec3> centers;
    std::vector<float> radii;
    Bounds bounds;
    for (uint32_t i = 0; i < kSamples; ++i) {
        const FrameState state =
            evaluateScene(scene, mesh.targetCount(), sceneFrameTime(scene, i, kSamples));
        const glm::mat4 model(state.model);
        float scale = 0.0f;
        for (int c = 0; c < 3; ++c) {
            scale = std::max(scale, glm::length(glm::vec3(model[c])));
        }
        centers.push_back(glm::vec3(model * glm::vec4(meshCenter, 1.0f)));
        radii.push_back(meshRadius * scale);
        bounds.add(centers.back());
    }
    const glm::vec3 center = bounds.center();
    float radius = 0.0f;
    for (size_t i = 0; i < centers.size(); ++i) {
        radius = std::max(radius, glm::length(centers[i] - center) + radii[i]);
    }
    return frameSphere(center, radius, aspectRatio);
}

int runRenderScene(const DeviceOptions& device, const RenderCommand& command) {
    if (!command.inputs.targetPaths.empty()) {
        printError(command.inputs.neutralPath +
                   ": a scene names its own mesh; --target applies to OBJ input");
        return kExitUsage;
    }
    if (command.weights || command.pingPong || command.periodSeconds) {
        printError(command.inputs.neutralPath + ": --weights, --ping-pong and --period apply to " +
                   "OBJ input; a scene sets weights, timing and looping itself");
        return kExitUsage;
    }
    if (command.time.has_value() == command.frameCount.has_value()) {
        printError("render " + command.inputs.neutralPath +
                   " needs --time T (a still) or --frames N (an animation)");
        return kExitUsage;
    }
    std::string error;
    const std::optional<io::SceneFile> scene = io::loadScene(command.inputs.neutralPath, &error);
    if (!scene) {
        printError(error);
        return kExitUsage;
    }
    if (!scene->gltfPath.empty()) {
        printError(command.inputs.neutralPath + ": mesh.gltf (" + scene->gltfPath +
                   "): glTF meshes are not supported yet; use mesh.neutral/targets OBJ files");
        return kExitUsage;
    }
    std::optional<MorphMesh> mesh = loadMorphMesh({scene->neutralPath, scene->targetPaths}, &error);
    if (!mesh) {
        printError(error);
        return kExitUsage;
    }
    if (!prepareOutput(command, command.frameCount.has_value())) {
        return kExitUsage;
    }
    int exitCode = kExitOk;
    std::optional<Session> session =
        openSession(device, *mesh, rendererOptions(command), &exitCode);
    if (!session) {
        return exitCode;
    }
    session->renderer->setCamera(
        sceneCamera(*mesh, scene->animation,
                    static_cast<float>(command.width) / static_cast<float>(command.height)));
    const SceneAnimation& animation = scene->animation;
    const uint32_t targetCount = mesh->targetCount();
    auto input = [&](double t) {
        const FrameState state = evaluateScene(animation, targetCount, t);
        return FrameInput{t, state.weights, glm::mat4(state.model)};
    };
    if (command.time) {
        return renderStill(*session, command, input(*command.time));
    }
    const uint32_t frameCount = *command.frameCount;
    return renderAnimation(*session, command, frameCount, [&](uint32_t frame) {
        return input(sceneFrameTime(animation, frame, frameCount));
    });
}

}  // namespace

bool isScenePath(const std::string& path) {
    const std::string ext = fs::path(path).extension().string();
    return ext == ".json" || ext == ".JSON";
}

int runRender(const DeviceOptions& device, const RenderCommand& command) {
    return isScenePath(command.inputs.neutralPath) ? runRenderScene(device, command)
                                                   : runRenderObj(device, command);
}

int runExport(const DeviceOptions& device, const ExportCommand& command) {
    std::string error;
    std::optional<MorphMesh> mesh = loadMorphMesh(command.inputs, &error);
    if (!mesh) {
        printError(error);
        return kExitUsage;
    }
    if (!checkWeightCount(command.weights.size(), mesh->targetCount())) {
        return kExitUsage;
    }
    render::RendererOptions options;
    // Export draws nothing a person sees; the smallest target keeps the set-up cheap.
    options.width = 16;
    options.height = 16;
    options.path = command.path;
    options.multisample = false;
    int exitCode = kExitOk;
    std::optional<Session> session = openSession(device, *mesh, options, &exitCode);
    if (!session) {
        return exitCode;
    }
    std::optional<std::vector<Vertex>> vertices =
        session->renderer->readBackMorph(command.weights, &error);
    if (!vertices) {
        printError(error);
        return kExitFailure;
    }
    std::string comment = "vkmorph export: " + std::string(render::toString(command.path)) +
                          " path on " + session->context->gpu().name + "\nneutral " +
                          command.inputs.neutralPath + "\nweights";
    for (size_t k = 0; k < command.weights.size(); ++k) {
        char value[32];
        std::snprintf(value, sizeof(value), " %.9g", static_cast<double>(command.weights[k]));
        comment += value;
        comment += " (" + command.inputs.targetPaths[k] + ")";
    }
    if (!io::writeObj(command.out, *vertices, mesh->faceSizes, mesh->faceIndices, comment,
                      &error)) {
        printError(error);
        return kExitFailure;
    }
    std::printf("wrote %s (%u vertices, %s path)\n", command.out.c_str(), mesh->vertexCount(),
                render::toString(command.path));
    return validationVerdict(*session);
}

std::vector<PlanRow> planScene(const SceneAnimation& scene, uint32_t targetCount,
                               uint32_t frameCount) {
    std::vector<PlanRow> rows(frameCount);
    for (uint32_t frame = 0; frame < frameCount; ++frame) {
        rows[frame].frame = frame;
        rows[frame].state =
            evaluateScene(scene, targetCount, sceneFrameTime(scene, frame, frameCount));
    }
    return rows;
}

namespace {

// The plan's columns, in order: a contract for scripts (extend at the end, never rename).
constexpr const char* kPlanColumns[] = {"frame", "time", "x",  "y", "z",     "qx",
                                        "qy",    "qz",   "qw", "f", "speed", "stretch"};

std::vector<double> planValues(const PlanRow& row) {
    const TransformSample& t = row.state.transform;
    return {static_cast<double>(row.frame),
            row.state.time,
            t.position.x,
            t.position.y,
            t.position.z,
            t.orientation.x,
            t.orientation.y,
            t.orientation.z,
            t.orientation.w,
            row.state.f,
            glm::length(t.velocity),
            t.squashStretch.stretch};
}

std::string formatPlan(const std::vector<PlanRow>& rows, PlanFormat format) {
    std::string text;
    char buffer[64];
    const size_t columnCount = std::size(kPlanColumns);
    if (format == PlanFormat::Csv) {
        for (size_t c = 0; c < columnCount; ++c) {
            text += std::string(c ? "," : "") + kPlanColumns[c];
        }
        text += "\n";
        for (const PlanRow& row : rows) {
            const std::vector<double> values = planValues(row);
            for (size_t c = 0; c < columnCount; ++c) {
                std::snprintf(buffer, sizeof(buffer), c == 0 ? "%.0f" : ",%.9g", values[c]);
                text += buffer;
            }
            text += "\n";
        }
        return text;
    }
    text = "{\"frames\": [\n";
    for (size_t r = 0; r < rows.size(); ++r) {
        const std::vector<double> values = planValues(rows[r]);
        text += "  {";
        for (size_t c = 0; c < columnCount; ++c) {
            std::snprintf(buffer, sizeof(buffer), c == 0 ? "\"%s\": %.0f" : ", \"%s\": %.9g",
                          kPlanColumns[c], values[c]);
            text += buffer;
        }
        text += r + 1 < rows.size() ? "},\n" : "}\n";
    }
    text += "]}\n";
    return text;
}

// Position, speed and blend value against time: easing shows as curved position, constant
// speed as a flat speed line, squash and stretch as the stretch line leaving 1.
Image plotPlan(const std::vector<PlanRow>& rows) {
    std::vector<double> times;
    io::PlotPanel position{
        "position", {{"x", {}, 214, 39, 40}, {"y", {}, 44, 160, 44}, {"z", {}, 31, 119, 180}}};
    io::PlotPanel speed{"speed (units/s)", {{"speed", {}, 148, 103, 189}}, true};
    io::PlotPanel blend{"blend value f and stretch",
                        {{"f", {}, 255, 127, 14}, {"stretch", {}, 23, 190, 207}}};
    for (const PlanRow& row : rows) {
        const TransformSample& t = row.state.transform;
        times.push_back(row.state.time);
        position.series[0].values.push_back(t.position.x);
        position.series[1].values.push_back(t.position.y);
        position.series[2].values.push_back(t.position.z);
        speed.series[0].values.push_back(glm::length(t.velocity));
        blend.series[0].values.push_back(row.state.f);
        blend.series[1].values.push_back(t.squashStretch.stretch);
    }
    const io::PlotPanel panels[] = {position, speed, blend};
    return io::plotPanels(times, "time (s)", panels, 900, 260);
}

}  // namespace

int runPlan(const PlanCommand& command) {
    std::string error;
    const std::optional<io::SceneFile> scene = io::loadScene(command.scenePath, &error);
    if (!scene) {
        printError(error);
        return kExitUsage;
    }
    const std::vector<PlanRow> rows = planScene(
        scene->animation, static_cast<uint32_t>(scene->targetPaths.size()), command.frameCount);
    if (!command.plotPath.empty() && !io::writePng(command.plotPath, plotPlan(rows), &error)) {
        printError(error);
        return kExitFailure;
    }
    std::fputs(formatPlan(rows, command.format).c_str(), stdout);
    return kExitOk;
}

}  // namespace morph::app
