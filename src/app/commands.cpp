#include "app/commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/morph.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "io/obj_loader.h"
#include "io/obj_writer.h"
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

int runRender(const DeviceOptions& device, const RenderCommand& command) {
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
    const bool singleFile = isPngPath(command.out);
    if (command.frameCount && singleFile) {
        printError("--out " + command.out + ": --frames writes one PNG per frame, so --out " +
                   "must be a directory");
        return kExitUsage;
    }
    if (!singleFile) {
        std::error_code ec;
        fs::create_directories(command.out, ec);
        if (ec || !fs::is_directory(command.out)) {
            printError("--out " + command.out + ": cannot create directory" +
                       (ec ? ": " + ec.message() : std::string()));
            return kExitUsage;
        }
    }

    render::RendererOptions options;
    options.width = command.width;
    options.height = command.height;
    options.path = command.path;
    options.multisample = command.multisample;
    int exitCode = kExitOk;
    std::optional<Session> session = openSession(device, *mesh, options, &exitCode);
    if (!session) {
        return exitCode;
    }

    const glm::mat4 identity(1.0f);
    if (command.weights) {
        const Image image = session->renderer->renderFrame(*command.weights, identity);
        const fs::path path =
            singleFile ? fs::path(command.out) : fs::path(command.out) / "frame.png";
        if (!io::writePng(path, image, &error)) {
            printError(error);
            return kExitFailure;
        }
        std::printf("wrote %s\n", path.string().c_str());
        return validationVerdict(*session);
    }

    const uint32_t frameCount = *command.frameCount;
    const uint32_t sheetFrames = std::min(frameCount, kMaxSheetFrames);
    const uint32_t columns =
        static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(sheetFrames))));
    const uint32_t factor =
        std::max<uint32_t>(1, (command.width * columns + kMaxSheetWidth - 1) / kMaxSheetWidth);
    std::vector<Image> thumbnails;
    uint32_t nextSheetFrame = 0;  // index into the evenly sampled sheet frames
    for (uint32_t frame = 0; frame < frameCount; ++frame) {
        // The lecture's f = (t mod T) / T at t = frame * T / N, optionally mirrored.
        const double t = frameTime(frame, frameCount, command.periodSeconds);
        double u = loopFraction(t, command.periodSeconds);
        if (command.pingPong) {
            u = pingPong(u);
        }
        const std::vector<float> weights = sequenceWeights(u, targetCount);
        const Image image = session->renderer->renderFrame(weights, identity);
        char name[32];
        std::snprintf(name, sizeof(name), "frame_%04u.png", frame);
        const fs::path path = fs::path(command.out) / name;
        if (!io::writePng(path, image, &error)) {
            printError(error);
            return kExitFailure;
        }
        if (nextSheetFrame < sheetFrames &&
            frame == uint64_t{nextSheetFrame} * frameCount / sheetFrames) {
            thumbnails.push_back(downscale(image, factor));
            ++nextSheetFrame;
        }
    }
    const fs::path sheetPath = fs::path(command.out) / "contact_sheet.png";
    if (!io::writePng(sheetPath, io::makeContactSheet(thumbnails, columns), &error)) {
        printError(error);
        return kExitFailure;
    }
    std::printf("wrote %u frames and %s (%s path, %ux%u, %s, %ux MSAA)\n", frameCount,
                sheetPath.string().c_str(), render::toString(command.path), command.width,
                command.height, session->context->gpu().name.c_str(),
                static_cast<unsigned>(session->renderer->samples()));
    return validationVerdict(*session);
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

}  // namespace morph::app
