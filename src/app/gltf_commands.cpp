// glTF input for `vkmorph info`, `render` and `export`: the asset is posed by core's
// evaluateAsset (animation, weight precedence, node hierarchy), then every primitive is drawn
// (or read back) as one renderer instance.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "app/command_support.h"
#include "app/commands.h"
#include "core/asset.h"
#include "core/camera.h"
#include "io/gltf_loader.h"
#include "io/obj_writer.h"

namespace morph::app {

namespace {

// Resolves --animation N|NAME; empty picks the first animation (what viewers play), or none.
bool resolveAnimation(const Asset& asset, const std::string& path, const std::string& spec,
                      int* index) {
    if (spec.empty()) {
        *index = asset.animations.empty() ? -1 : 0;
        return true;
    }
    int number = 0;
    const auto [ptr, ec] = std::from_chars(spec.data(), spec.data() + spec.size(), number);
    if (ec == std::errc() && ptr == spec.data() + spec.size()) {
        if (number < 0 || static_cast<size_t>(number) >= asset.animations.size()) {
            printError(path + ": --animation " + spec + " is out of range (the asset has " +
                       std::to_string(asset.animations.size()) + " animations)");
            return false;
        }
        *index = number;
        return true;
    }
    for (size_t i = 0; i < asset.animations.size(); ++i) {
        if (asset.animations[i].name == spec) {
            *index = static_cast<int>(i);
            return true;
        }
    }
    printError(path + ": no animation named '" + spec + "'");
    return false;
}

struct PosedAsset {
    Asset asset;
    AssetPose pose;
    std::vector<DrawItem> items;  // at the pose's time; the item list is the same at any time
    double startTime = 0.0;
    double endTime = 0.0;
};

// Loads, resolves scene and animation, and evaluates once (which checks --weights against
// every mesh). Prints the error and returns nullopt on failure (always a usage/input error).
std::optional<PosedAsset> loadPosed(const std::string& path, const io::GltfLimits& limits,
                                    const GltfSelection& selection,
                                    const std::optional<std::vector<float>>& weights, double time) {
    std::string error;
    std::optional<Asset> asset = io::loadGltf(path, &error, limits);
    if (!asset) {
        printError(error);
        return std::nullopt;
    }
    PosedAsset posed;
    posed.asset = std::move(*asset);
    for (const std::string& warning : posed.asset.warnings) {
        std::fprintf(stderr, "vkmorph: warning: %s: %s\n", path.c_str(), warning.c_str());
    }
    posed.pose.scene = selection.scene;
    posed.pose.loop = selection.loop;
    posed.pose.weightsOverride = weights;
    posed.pose.time = time;
    if (!resolveAnimation(posed.asset, path, selection.animation, &posed.pose.animation)) {
        return std::nullopt;
    }
    if (posed.pose.animation >= 0) {
        const AssetAnimation& animation = posed.asset.animations[posed.pose.animation];
        posed.startTime = animation.startTime();
        posed.endTime = animation.endTime();
    }
    std::optional<std::vector<DrawItem>> items = evaluateAsset(posed.asset, posed.pose, &error);
    if (!items) {
        printError(path + ": " + error);
        return std::nullopt;
    }
    if (items->empty()) {
        printError(path + ": the scene has no triangle meshes to draw");
        return std::nullopt;
    }
    posed.items = std::move(*items);
    return posed;
}

const MorphMesh& meshOf(const Asset& asset, const DrawItem& item) {
    return asset.meshes[item.mesh].primitives[item.primitive].mesh;
}

std::vector<const MorphMesh*> instancesOf(const PosedAsset& posed) {
    std::vector<const MorphMesh*> instances;
    for (const DrawItem& item : posed.items) {
        instances.push_back(&meshOf(posed.asset, item));
    }
    return instances;
}

// The frame at time t: every primitive's weights and world transform.
std::optional<FrameInput> frameAt(const PosedAsset& posed, double t) {
    AssetPose pose = posed.pose;
    pose.time = t;
    std::string error;
    const std::optional<std::vector<DrawItem>> items = evaluateAsset(posed.asset, pose, &error);
    if (!items || items->size() != posed.items.size()) {
        return std::nullopt;  // cannot happen: the first evaluation succeeded with this asset
    }
    FrameInput input;
    input.time = t;
    for (const DrawItem& item : *items) {
        input.weights.push_back(item.weights);
        input.models.push_back(glm::mat4(item.world));
    }
    return input;
}

// Frame times over the animation: a loop spreads N frames over one period without repeating
// the first; otherwise both ends are included.
double gltfFrameTime(const PosedAsset& posed, uint32_t frame, uint32_t frameCount) {
    const double duration = posed.endTime - posed.startTime;
    if (frameCount <= 1 || duration <= 0.0) {
        return posed.startTime;
    }
    const double divisor = posed.pose.loop ? frameCount : frameCount - 1;
    return posed.startTime + duration * frame / divisor;
}

Camera gltfCamera(const PosedAsset& posed, const std::vector<double>& times, float aspectRatio) {
    std::vector<glm::vec3> centers;
    std::vector<float> radii;
    for (double t : times) {
        const std::optional<FrameInput> input = frameAt(posed, t);
        for (size_t i = 0; input && i < posed.items.size(); ++i) {
            addWorldSphere(meshOf(posed.asset, posed.items[i]), input->models[i], centers, radii);
        }
    }
    return frameSpheres(centers, radii, aspectRatio);
}

std::string sanitizedName(const std::string& name, const std::string& fallback) {
    std::string out = name.empty() ? fallback : name;
    for (char& c : out) {
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
            c = '_';
        }
    }
    return out;
}

const char* interpolationName(Interpolation interpolation) {
    switch (interpolation) {
        case Interpolation::Step:
            return "STEP";
        case Interpolation::Linear:
            return "LINEAR";
        case Interpolation::CubicSpline:
            return "CUBICSPLINE";
    }
    return "?";
}

const char* pathName(AnimationPath path) {
    switch (path) {
        case AnimationPath::Translation:
            return "translation";
        case AnimationPath::Rotation:
            return "rotation";
        case AnimationPath::Scale:
            return "scale";
        case AnimationPath::Weights:
            return "weights";
    }
    return "?";
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
    std::string out;
    for (size_t i = 0; i < items.size(); ++i) {
        out += (i ? separator : "") + items[i];
    }
    return out;
}

}  // namespace

int runInfo(const InfoCommand& command) {
    std::string error;
    const std::optional<Asset> asset = io::loadGltf(command.path, &error, command.limits.gltf);
    if (!asset) {
        printError(error);
        return kExitUsage;
    }
    std::printf("%s\n", command.path.c_str());
    std::printf("extensions used: %s\n", asset->extensionsUsed.empty()
                                             ? "none"
                                             : joined(asset->extensionsUsed, ", ").c_str());
    std::printf("extensions required: %s\n", asset->extensionsRequired.empty()
                                                 ? "none"
                                                 : joined(asset->extensionsRequired, ", ").c_str());
    for (size_t s = 0; s < asset->scenes.size(); ++s) {
        std::vector<std::string> roots;
        for (int root : asset->scenes[s]) {
            roots.push_back(std::to_string(root));
        }
        std::printf("scene %zu%s: root nodes %s\n", s,
                    static_cast<int>(s) == asset->defaultScene ? " (default)" : "",
                    joined(roots, ", ").c_str());
    }
    std::printf("nodes: %zu\n", asset->nodes.size());
    for (size_t m = 0; m < asset->meshes.size(); ++m) {
        const AssetMesh& mesh = asset->meshes[m];
        std::printf("mesh %zu '%s': %zu primitive(s), %u target(s)\n", m, mesh.name.c_str(),
                    mesh.primitives.size(), mesh.targetCount);
        for (uint32_t k = 0; k < mesh.targetCount; ++k) {
            const std::string name =
                k < mesh.targetNames.size() ? mesh.targetNames[k] : std::string("(unnamed)");
            const std::string weight =
                k < mesh.weights.size() ? std::to_string(mesh.weights[k]) : std::string("0");
            std::printf("  target %u '%s' (mesh weight %s)\n", k, name.c_str(), weight.c_str());
        }
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const AssetPrimitive& primitive = mesh.primitives[p];
            std::printf("  primitive %zu: %u vertices, %zu triangles%s\n", p,
                        primitive.mesh.vertexCount(), primitive.mesh.triangleIndices.size() / 3,
                        primitive.flatNormals ? ", generated normals" : "");
            for (size_t k = 0; k < primitive.movedAttributes.size(); ++k) {
                std::printf("    target %zu moves %s\n", k,
                            primitive.movedAttributes[k].empty()
                                ? "nothing"
                                : joined(primitive.movedAttributes[k], ", ").c_str());
            }
        }
    }
    for (size_t a = 0; a < asset->animations.size(); ++a) {
        const AssetAnimation& animation = asset->animations[a];
        std::printf("animation %zu '%s': %.6g s to %.6g s (%.6g s), %zu channel(s)\n", a,
                    animation.name.c_str(), animation.startTime(), animation.endTime(),
                    animation.endTime() - animation.startTime(), animation.channels.size());
        for (const AnimationChannel& channel : animation.channels) {
            const AnimationSampler& sampler = animation.samplers[channel.sampler];
            std::printf("  node %d %s, %s, %zu keys\n", channel.node, pathName(channel.path),
                        interpolationName(sampler.interpolation), sampler.input.size());
        }
    }
    for (const std::string& warning : asset->warnings) {
        std::printf("warning: %s\n", warning.c_str());
    }
    return kExitOk;
}

int runRenderGltf(const DeviceOptions& device, const RenderCommand& command) {
    const std::string& path = command.inputs.neutralPath;
    if (!command.inputs.targetPaths.empty()) {
        printError(path + ": a glTF file holds its own morph targets; --target applies to OBJ");
        return kExitUsage;
    }
    if (command.pingPong || command.periodSeconds) {
        printError(path + ": --ping-pong and --period apply to OBJ input; glTF animations are " +
                   "timed by the file (use --loop to wrap)");
        return kExitUsage;
    }
    if (command.time.has_value() == command.frameCount.has_value()) {
        printError("render " + path + " needs --time T (a still) or --frames N (an animation)");
        return kExitUsage;
    }
    std::optional<PosedAsset> posed = loadPosed(path, command.inputs.limits.gltf, command.gltf,
                                                command.weights, command.time.value_or(0.0));
    if (!posed) {
        return kExitUsage;
    }
    if (command.frameCount && posed->pose.animation < 0) {
        printError(path + ": --frames needs an animation, and the asset has none (use --time 0)");
        return kExitUsage;
    }
    const std::vector<const MorphMesh*> instances = instancesOf(*posed);
    int exitCode = kExitOk;
    std::optional<Session> session = openRenderSession(device, instances, command, &exitCode);
    if (!session) {
        return exitCode;
    }
    const float aspect = static_cast<float>(command.width) / static_cast<float>(command.height);
    if (command.time) {
        session->renderer->setCamera(gltfCamera(*posed, {*command.time}, aspect));
        return renderStill(*session, command, *frameAt(*posed, *command.time));
    }
    const uint32_t frameCount = *command.frameCount;
    std::vector<double> times;
    constexpr uint32_t kCameraSamples = 64;
    for (uint32_t i = 0; i < kCameraSamples; ++i) {
        times.push_back(gltfFrameTime(*posed, i, kCameraSamples));
    }
    session->renderer->setCamera(gltfCamera(*posed, times, aspect));
    return renderAnimation(*session, command, frameCount, [&](uint32_t frame) {
        return *frameAt(*posed, gltfFrameTime(*posed, frame, frameCount));
    });
}

int runExportGltf(const DeviceOptions& device, const ExportCommand& command) {
    const std::string& path = command.inputs.neutralPath;
    if (!command.inputs.targetPaths.empty()) {
        printError(path + ": a glTF file holds its own morph targets; --target applies to OBJ");
        return kExitUsage;
    }
    if (!command.time) {
        printError("export " + path + " needs --time T (the pose to export)");
        return kExitUsage;
    }
    std::optional<PosedAsset> posed =
        loadPosed(path, command.inputs.limits.gltf, command.gltf, command.weights, *command.time);
    if (!posed) {
        return kExitUsage;
    }
    const render::RendererOptions options = exportRendererOptions(command.path);
    const std::vector<const MorphMesh*> instances = instancesOf(*posed);
    int exitCode = kExitOk;
    std::optional<Session> session = openSession(device, instances, options, &exitCode);
    if (!session) {
        return exitCode;
    }

    // Morphed on the device (object space, displacements before node transforms, as glTF
    // requires), then carried to world space: positions by the node's world matrix, normals by
    // its inverse transpose, renormalized.
    std::vector<std::vector<Vertex>> worldVertices;
    std::vector<std::string> names;
    std::string error;
    for (size_t i = 0; i < posed->items.size(); ++i) {
        const DrawItem& item = posed->items[i];
        std::optional<std::vector<Vertex>> vertices =
            session->renderer->readBackMorph(item.weights, &error, i);
        if (!vertices) {
            printError(error);
            return kExitFailure;
        }
        const glm::dmat4& world = item.world;
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(world)));
        for (Vertex& v : *vertices) {
            v.position = glm::vec3(world * glm::dvec4(glm::dvec3(v.position), 1.0));
            const glm::dvec3 n = normalMatrix * glm::dvec3(v.normal);
            const double length = glm::length(n);
            v.normal = length > 0.0 ? glm::vec3(n / length) : v.normal;
        }
        worldVertices.push_back(std::move(*vertices));
        const AssetNode& node = posed->asset.nodes[item.node];
        const AssetMesh& mesh = posed->asset.meshes[item.mesh];
        names.push_back(sanitizedName(node.name, "node" + std::to_string(item.node)) + "." +
                        sanitizedName(mesh.name, "mesh" + std::to_string(item.mesh)) + "." +
                        std::to_string(item.primitive));
    }
    std::vector<io::ObjGroup> groups;
    for (size_t i = 0; i < posed->items.size(); ++i) {
        const MorphMesh& mesh = meshOf(posed->asset, posed->items[i]);
        groups.push_back({names[i], worldVertices[i], mesh.faceSizes, mesh.faceIndices});
    }
    char header[128];
    std::snprintf(header, sizeof(header), "vkmorph export: %s path on %s, t = %.9g s",
                  render::toString(command.path), session->context->gpu().name.c_str(),
                  *command.time);
    const std::string comment = std::string(header) + "\nsource " + path;
    if (!io::writeObjGroups(command.out, groups, comment, &error)) {
        printError(error);
        return kExitFailure;
    }
    std::printf("wrote %s (%zu primitive(s), %s path)\n", command.out.c_str(), groups.size(),
                render::toString(command.path));
    return validationVerdict(*session);
}

}  // namespace morph::app
