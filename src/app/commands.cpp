#include "app/commands.h"

#include "app/command_support.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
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

namespace fs = std::filesystem;

void printError(const std::string& message) {
    std::fprintf(stderr, "vkmorph: error: %s\n", message.c_str());
}

namespace {

// value * factor, saturating instead of wrapping: a limit can only end up too generous for the
// loaders' own hard caps, which still apply.
uint64_t saturatingProduct(uint64_t value, uint64_t factor) {
    return factor != 0 && value > std::numeric_limits<uint64_t>::max() / factor
               ? std::numeric_limits<uint64_t>::max()
               : value * factor;
}

// How many times `requested` exceeds `fallback`, rounded up; 1 when it does not exceed it.
uint64_t growthFactor(uint64_t requested, uint64_t fallback) {
    return requested > fallback ? (requested + fallback - 1) / fallback : 1;
}

}  // namespace

InputLimits inputLimits(uint64_t maxFileMiB, uint64_t maxVertices, uint64_t maxTargets) {
    const io::ObjLimits objDefaults;
    const io::GltfLimits gltfDefaults;
    InputLimits limits;
    if (maxFileMiB != 0) {
        limits.obj.maxFileBytes = saturatingProduct(maxFileMiB, uint64_t{1} << 20);
        limits.gltf.maxFileBytes = limits.obj.maxFileBytes;
    }
    if (maxVertices != 0) {
        limits.obj.maxVertices = maxVertices;
        limits.gltf.maxVertices = maxVertices;
        limits.obj.maxFaceCorners = saturatingProduct(
            objDefaults.maxFaceCorners, growthFactor(maxVertices, objDefaults.maxVertices));
    }
    if (maxTargets != 0) {
        limits.gltf.maxTargets = maxTargets;
    }
    limits.gltf.maxVertexTargets = saturatingProduct(
        saturatingProduct(gltfDefaults.maxVertexTargets,
                          growthFactor(limits.gltf.maxVertices, gltfDefaults.maxVertices)),
        growthFactor(limits.gltf.maxTargets, gltfDefaults.maxTargets));
    return limits;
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
    if (command.weights.has_value() == command.frameCount.has_value()) {
        printError("render " + command.inputs.neutralPath +
                   " needs --weights w1,.. (a still) or --frames N (an animation), not both");
        return kExitUsage;
    }
    std::string error;
    std::optional<MorphMesh> mesh = io::loadObjMorphSet(
        command.inputs.neutralPath, command.inputs.targetPaths, &error, command.inputs.limits.obj);
    if (!mesh) {
        printError(error);
        return kExitUsage;
    }
    const uint32_t targetCount = mesh->targetCount();
    if (command.weights && !checkWeightCount(command.weights->size(), targetCount)) {
        return kExitUsage;
    }
    const MorphMesh* const instances[] = {&*mesh};
    int exitCode = kExitOk;
    std::optional<Session> session = openRenderSession(device, instances, command, &exitCode);
    if (!session) {
        return exitCode;
    }
    if (command.weights) {
        return renderStill(*session, command,
                           singleInstanceFrame(0.0, *command.weights, glm::mat4(1.0f)));
    }
    const double period = command.periodSeconds.value_or(2.0);
    return renderAnimation(*session, command, *command.frameCount, [&](uint32_t frame) {
        // The lecture's f = (t mod T) / T at t = frame * T / N, optionally mirrored.
        const double t = frameTime(frame, *command.frameCount, period);
        double u = loopFraction(t, period);
        if (command.pingPong) {
            u = pingPong(u);
        }
        return singleInstanceFrame(t, sequenceWeights(u, targetCount), glm::mat4(1.0f));
    });
}

// A camera that holds every frame of the scene: the smallest sphere around the frames' centres
// that contains the mesh's bounding sphere carried along by each frame's transform (scaled by its
// largest axis, for squash and stretch).
Camera sceneCamera(const MorphMesh& mesh, const SceneAnimation& scene, float aspectRatio) {
    constexpr uint32_t kSamples = 256;
    std::vector<glm::vec3> centers;
    std::vector<float> radii;
    for (uint32_t i = 0; i < kSamples; ++i) {
        const FrameState state =
            evaluateScene(scene, mesh.targetCount(), sceneFrameTime(scene, i, kSamples));
        addWorldSphere(mesh, glm::mat4(state.model), centers, radii);
    }
    return frameSpheres(centers, radii, aspectRatio);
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
    std::optional<MorphMesh> mesh = io::loadObjMorphSet(scene->neutralPath, scene->targetPaths,
                                                        &error, command.inputs.limits.obj);
    if (!mesh) {
        printError(error);
        return kExitUsage;
    }
    const MorphMesh* const instances[] = {&*mesh};
    int exitCode = kExitOk;
    std::optional<Session> session = openRenderSession(device, instances, command, &exitCode);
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
        return singleInstanceFrame(t, state.weights, glm::mat4(state.model));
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

bool isGltfPath(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".gltf" || ext == ".glb";
}

int runRender(const DeviceOptions& device, const RenderCommand& command) {
    if (isGltfPath(command.inputs.neutralPath)) {
        return runRenderGltf(device, command);
    }
    return isScenePath(command.inputs.neutralPath) ? runRenderScene(device, command)
                                                   : runRenderObj(device, command);
}

int runExport(const DeviceOptions& device, const ExportCommand& command) {
    if (isGltfPath(command.inputs.neutralPath)) {
        return runExportGltf(device, command);
    }
    if (command.inputs.targetPaths.empty()) {
        printError("export " + command.inputs.neutralPath +
                   " needs at least one --target POSE.obj");
        return kExitUsage;
    }
    if (!command.weights) {
        printError("export " + command.inputs.neutralPath + " needs --weights w1,..");
        return kExitUsage;
    }
    if (command.time) {
        printError("--time applies to glTF input; give --weights for OBJ input");
        return kExitUsage;
    }
    const std::vector<float>& weights = *command.weights;
    std::string error;
    std::optional<MorphMesh> mesh = io::loadObjMorphSet(
        command.inputs.neutralPath, command.inputs.targetPaths, &error, command.inputs.limits.obj);
    if (!mesh) {
        printError(error);
        return kExitUsage;
    }
    if (!checkWeightCount(weights.size(), mesh->targetCount())) {
        return kExitUsage;
    }
    const render::RendererOptions options = exportRendererOptions(command.path);
    int exitCode = kExitOk;
    std::optional<Session> session = openSession(device, *mesh, options, &exitCode);
    if (!session) {
        return exitCode;
    }
    std::optional<std::vector<Vertex>> vertices = session->renderer->readBackMorph(weights, &error);
    if (!vertices) {
        printError(error);
        return kExitFailure;
    }
    std::string comment = "vkmorph export: " + std::string(render::toString(command.path)) +
                          " path on " + session->context->gpu().name + "\nneutral " +
                          command.inputs.neutralPath + "\nweights";
    for (size_t k = 0; k < weights.size(); ++k) {
        char value[32];
        std::snprintf(value, sizeof(value), " %.9g", static_cast<double>(weights[k]));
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
