#include "app/morph_source.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>

#include "app/exit_status.h"
#include "core/cpu_morph.h"
#include "core/messages.h"
#include "core/morph.h"
#include "core/morph_framing.h"
#include "core/timing.h"

namespace morph::app {

namespace fs = std::filesystem;

const char* describe(InputKind kind) {
    switch (kind) {
        case InputKind::Obj:
            return "OBJ pose set";
        case InputKind::Scene:
            return "scene file";
        case InputKind::Gltf:
            return "glTF asset";
    }
    return "input";
}

namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

enum class Content { Unknown, Glb, GltfJson, OtherJson, Text };

// Reads the file as a stream and stops as soon as the content is decided: the GLB magic, or,
// for JSON, a top-level key "asset" (glTF 2.0 §5.1 makes it required) or the end of the
// top-level object. The scan keeps only a depth counter and a short key buffer, so neither a
// huge file nor deep nesting costs more than one pass over the bytes it reads.
Content sniffContent(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return Content::Unknown;
    }
    char buffer[1 << 16];
    bool first = true;
    bool json = false;
    size_t depth = 0;
    bool inString = false;
    bool escaped = false;
    std::string key;           // the string being read at depth 1
    bool keyComplete = false;  // a depth-1 string just ended; a ':' makes it a key
    while (in) {
        in.read(buffer, sizeof(buffer));
        const std::streamsize count = in.gcount();
        if (count <= 0) {
            break;
        }
        std::streamsize i = 0;
        if (first) {
            first = false;
            if (count >= 4 && std::memcmp(buffer, "glTF", 4) == 0) {
                return Content::Glb;
            }
            // A UTF-8 byte order mark may precede JSON text.
            if (count >= 3 && std::memcmp(buffer, "\xEF\xBB\xBF", 3) == 0) {
                i = 3;
            }
            while (i < count && std::isspace(static_cast<unsigned char>(buffer[i]))) {
                ++i;
            }
            if (i == count || buffer[i] != '{') {
                return i == count ? Content::Unknown : Content::Text;
            }
            json = true;
        }
        for (; i < count; ++i) {
            const char c = buffer[i];
            if (inString) {
                if (escaped) {
                    escaped = false;
                } else if (c == '\\') {
                    escaped = true;
                } else if (c == '"') {
                    inString = false;
                    keyComplete = depth == 1;
                    continue;
                } else if (depth == 1 && key.size() < 16) {
                    key += c;
                }
                continue;
            }
            if (std::isspace(static_cast<unsigned char>(c))) {
                continue;
            }
            if (c == ':' && keyComplete && key == "asset") {
                return Content::GltfJson;
            }
            keyComplete = false;
            if (c == '"') {
                inString = true;
                key.clear();
            } else if (c == '{' || c == '[') {
                ++depth;
            } else if (c == '}' || c == ']') {
                if (depth <= 1) {
                    return Content::OtherJson;  // the top-level object closed without "asset"
                }
                --depth;
            }
        }
    }
    return json ? Content::OtherJson : Content::Unknown;
}

}  // namespace

InputKind detectInputKind(const std::string& path) {
    const std::string ext = lowerExtension(path);
    switch (sniffContent(path)) {
        case Content::Glb:
        case Content::GltfJson:
            return InputKind::Gltf;
        case Content::OtherJson:
            // JSON without "asset" named .gltf is a broken glTF file: its loader says what is
            // missing.
            return ext == ".gltf" ? InputKind::Gltf : InputKind::Scene;
        case Content::Text:
            return ext == ".gltf" || ext == ".glb" ? InputKind::Gltf
                   : ext == ".json"                ? InputKind::Scene
                                                   : InputKind::Obj;
        case Content::Unknown:
            break;
    }
    if (ext == ".gltf" || ext == ".glb") {
        return InputKind::Gltf;
    }
    return ext == ".json" ? InputKind::Scene : InputKind::Obj;
}

std::string kindFoundNote(const std::string& path) {
    const std::string ext = lowerExtension(path);
    const char* content = nullptr;
    InputKind kind = InputKind::Obj;
    switch (sniffContent(path)) {
        case Content::Glb:
            content = "the content is binary glTF (GLB)";
            kind = InputKind::Gltf;
            break;
        case Content::GltfJson:
            content = "the content is glTF JSON (it has an \"asset\" object)";
            kind = InputKind::Gltf;
            break;
        case Content::OtherJson:
            content = "the content is JSON without an \"asset\" object";
            kind = ext == ".gltf" ? InputKind::Gltf : InputKind::Scene;
            break;
        case Content::Text:
            kind = detectInputKind(path);
            if (kind != InputKind::Obj) {
                // The name decided: say that the content does not fit it.
                return "read as " + std::string("a ") + describe(kind) +
                       " by its name, but the content is text, not JSON";
            }
            content = "the content is text, not JSON";
            break;
        case Content::Unknown:
            return {};
    }
    const bool nameAgrees = (kind == InputKind::Obj && ext == ".obj") ||
                            (kind == InputKind::Scene && ext == ".json") ||
                            (kind == InputKind::Gltf && (ext == ".gltf" || ext == ".glb"));
    if (nameAgrees) {
        return {};
    }
    return "read by content as " + std::string(kind == InputKind::Obj ? "an " : "a ") +
           describe(kind) + ": " + content;
}

std::string withKindFound(const std::string& path, const std::string& error) {
    const std::string note = kindFoundNote(path);
    if (note.empty()) {
        return error;
    }
    if (error.rfind(path, 0) == 0) {
        return path + " (" + note + ")" + error.substr(path.size());
    }
    return path + " (" + note + "): " + error;
}

double MorphSource::frameTime(uint32_t frame, uint32_t frameCount) const {
    return sequenceFrameTime(frame, frameCount, mStartTime, mDuration, mLoop);
}

std::vector<double> MorphSource::frameTimes(uint32_t frameCount) const {
    std::vector<double> times(frameCount);
    for (uint32_t frame = 0; frame < frameCount; ++frame) {
        times[frame] = frameTime(frame, frameCount);
    }
    return times;
}

FrameInput MorphSource::frameAt(double t) const {
    FrameInput input = evaluate(t);
    if (mWeightsOverride) {
        // Every morphed instance takes the override whole (openSource checked its length against
        // every morphed mesh); a mesh without targets takes none.
        for (size_t i = 0; i < input.weights.size() && i < mInstances.size(); ++i) {
            const size_t count =
                std::min<size_t>(mWeightsOverride->size(), mInstances[i]->targetCount());
            input.weights[i].assign(mWeightsOverride->begin(),
                                    mWeightsOverride->begin() + static_cast<ptrdiff_t>(count));
        }
    }
    if (mUpRotation != glm::mat4(1.0f)) {
        for (glm::mat4& model : input.models) {
            model = mUpRotation * model;
        }
        if (input.cameraWorld) {
            *input.cameraWorld = glm::dmat4(mUpRotation) * *input.cameraWorld;
        }
    }
    return input;
}

void MorphSource::finishInstances() {
    mMagnitudes.clear();
    // Per distinct mesh: its largest magnitudes, shared by its instances.
    std::vector<std::pair<const MorphMesh*, std::shared_ptr<const MorphMagnitudes>>> known;
    for (const MorphMesh* mesh : mInstances) {
        auto found = std::find_if(known.begin(), known.end(),
                                  [&](const auto& entry) { return entry.first == mesh; });
        if (found == known.end()) {
            known.emplace_back(mesh,
                               std::make_shared<const MorphMagnitudes>(morphMagnitudes(*mesh)));
            found = known.end() - 1;
        }
        mMagnitudes.push_back(found->second);
    }
}

bool MorphSource::framesStayFinite(std::span<const double> times) const {
    for (double t : times) {
        const FrameInput input = frameAt(t);
        for (size_t i = 0; i < input.models.size() && i < mInstances.size(); ++i) {
            const glm::dmat4 world(input.models[i]);
            std::string problem;
            if (morphBoundStaysFinite(*mMagnitudes[i], input.weights[i], world) ||
                morphStaysFinite(*mInstances[i], input.weights[i], world, &problem)) {
                continue;
            }
            char time[48];
            std::snprintf(time, sizeof(time), "at t = %.9g s", t);
            const std::string instance =
                i < mInstanceNames.size() ? " (" + mInstanceNames[i] + ")" : std::string();
            printError(mPath + ": " + time + ": instance " + std::to_string(i) + instance + ": " +
                       problem);
            return false;
        }
    }
    return true;
}

std::optional<Camera> MorphSource::frameCamera(const FrameInput& input, float aspectRatio) const {
    if (!mFileCamera || !input.cameraWorld) {
        return std::nullopt;
    }
    const AssetCamera& camera = *mFileCamera;
    const glm::dmat4& world = *input.cameraWorld;
    // The image's aspect ratio, not the camera's aspectRatio: the picture is never stretched
    // (glTF 2.0 §3.10.1 lets the viewport decide). An orthographic camera keeps its ymag and
    // widens or narrows xmag to match.
    return camera.orthographic
               ? orthographicAt(world, std::abs(camera.ymag) * aspectRatio, std::abs(camera.ymag),
                                camera.znear, *camera.zfar)
               : perspectiveAt(world, camera.yfov, aspectRatio, camera.znear, camera.zfar);
}

void MorphSource::forEachMorphedInstance(std::span<const double> times,
                                         const MorphedInstanceVisitor& visit) const {
    // A mesh of more than one tile gets a CpuMorph (tiled, on every core, bit-exact with
    // blendMorphTargets): its layout costs about one reference blend and each frame after that
    // a fraction of one, so framing an animation of a big mesh no longer blends it serially per
    // frame. Smaller meshes, where its threads would cost more than they save (a glTF file may
    // hold hundreds), and a still (one time: the layout would cost more than the one blend it
    // serves, and hold a second copy of the deltas), take the reference itself; the result is
    // the same bits either way.
    std::vector<std::pair<const MorphMesh*, std::unique_ptr<CpuMorph>>> morphs;
    std::vector<Vertex> morphed;
    for (double t : times) {
        const FrameInput input = frameAt(t);
        for (size_t i = 0; i < input.models.size() && i < mInstances.size(); ++i) {
            const MorphMesh& mesh = *mInstances[i];
            morphed.resize(mesh.vertexCount());
            const std::vector<float>& weights = input.weights[i];
            if (mesh.vertexCount() <= CpuMorph::kTileVertices || times.size() == 1) {
                blendMorphTargets(mesh, weights.data(), weights.size(), morphed.data());
            } else {
                auto found = std::find_if(morphs.begin(), morphs.end(),
                                          [&](const auto& entry) { return entry.first == &mesh; });
                if (found == morphs.end()) {
                    morphs.emplace_back(&mesh, std::make_unique<CpuMorph>(mesh));
                    found = morphs.end() - 1;
                }
                found->second->blend(weights, morphed.data());
            }
            visit(i, input.models[i], morphed);
        }
    }
}

float MorphSource::largestDisplacement(std::span<const double> times) const {
    float largestSquared = 0.0f;
    forEachMorphedInstance(times,
                           [&](size_t instance, const glm::mat4&, std::span<const Vertex> morphed) {
                               const std::vector<Vertex>& neutral = mInstances[instance]->neutral;
                               for (size_t v = 0; v < morphed.size(); ++v) {
                                   const glm::vec3 d = morphed[v].position - neutral[v].position;
                                   largestSquared = std::max(largestSquared, glm::dot(d, d));
                               }
                           });
    return std::sqrt(largestSquared);
}

Camera MorphSource::viewCamera(const ViewArgs& view, std::span<const double> times,
                               float aspectRatio) const {
    const double firstTime = times.empty() ? mStartTime : times.front();
    if (mFileCamera) {
        if (const std::optional<Camera> camera = frameCamera(frameAt(firstTime), aspectRatio)) {
            return *camera;
        }
    }
    const ViewBasis basis = view.lookAt ? lookAtBasis(view.lookAt->first, view.lookAt->second)
                                        : orbitBasis(view.yawDegrees, view.pitchDegrees);
    // Every vertex that is drawn, morphed at each frame's weights (bit-exact with the CPU
    // reference) and carried by its instance's world matrix; those that cannot decide the fit
    // are found once for the sequence and never morphed (core/morph_framing.h).
    FramingPoints points(basis);
    addMorphedFramingPoints(points, mInstances, times.size(), [&](size_t frame) {
        FrameInput input = frameAt(times[frame]);
        return MorphFrame{std::move(input.weights), std::move(input.models)};
    });
    if (view.lookAt) {
        return lookAtCamera(view.lookAt->first, points, view.fovDegrees, aspectRatio);
    }
    if (view.distance) {
        return orbitAtDistance(points, *view.distance, view.fovDegrees, aspectRatio);
    }
    return fitPerspective(points, view.fovDegrees, aspectRatio);
}

namespace {

// --weights must give exactly one weight per target of every morphed mesh: a miscount is almost
// always a mistake. A mesh without targets takes none. Where the input names its meshes (glTF),
// the message names the first that does not match, in draw order.
bool checkWeightCounts(const MorphSource& source, size_t weightCount) {
    const std::span<const MorphMesh* const> instances = source.instances();
    const std::vector<std::string>& labels = source.meshLabels();
    for (size_t i = 0; i < instances.size(); ++i) {
        const uint32_t targetCount = instances[i]->targetCount();
        if (targetCount == 0 || weightCount == targetCount) {
            continue;
        }
        if (i < labels.size()) {
            printError(source.path() + ": --weights has " + std::to_string(weightCount) +
                       " values but mesh " + labels[i] + " has " +
                       plural(targetCount, "target", "targets"));
        } else {
            printError("--weights has " + std::to_string(weightCount) + " value(s) but there are " +
                       std::to_string(targetCount) + " target(s)");
        }
        return false;
    }
    return true;
}

// An option given that the kind has no use for: a usage error that names the kind and says
// what the option is for.
bool rejectOption(const SourceArgs& args, InputKind kind, bool given, const char* option,
                  const char* appliesTo) {
    if (given) {
        const std::string note = kindFoundNote(args.path);
        printError(args.path + " is a " + describe(kind) + (note.empty() ? "" : " (" + note + ")") +
                   ": " + option + " applies to " + appliesTo);
    }
    return given;
}

bool rejectOptionsForKind(const SourceArgs& args, InputKind kind) {
    const bool gltf = kind == InputKind::Gltf;
    const bool obj = kind == InputKind::Obj;
    const char* sceneMesh = kind == InputKind::Scene ? "OBJ input (a scene names its own mesh)"
                                                     : "OBJ input (a glTF file holds its targets)";
    return (!obj && rejectOption(args, kind, !args.targetPaths.empty(), "--target", sceneMesh)) ||
           (!gltf && rejectOption(args, kind, args.gltfScene >= 0, "--scene", "glTF input")) ||
           (!gltf && rejectOption(args, kind, args.gltfCamera >= 0, "--gltf-camera",
                                  "glTF input (the file's own cameras)")) ||
           (!gltf &&
            rejectOption(args, kind, !args.animation.empty(), "--animation", "glTF input")) ||
           (!gltf && rejectOption(args, kind, args.loop, "--loop",
                                  obj ? "glTF input (an OBJ pose sequence always loops)"
                                      : "glTF input (a scene file says whether it loops)")) ||
           (!obj && rejectOption(args, kind, args.pingPong, "--ping-pong",
                                 gltf ? "OBJ input; glTF animations are timed by the file "
                                        "(use --loop to wrap)"
                                      : "OBJ input; a scene times its own weights")) ||
           (!obj && rejectOption(args, kind, args.periodSeconds.has_value(), "--period",
                                 "OBJ input; this input is timed by the file")) ||
           // An OBJ pose set moves only by its weights: fixed weights leave nothing to animate.
           (obj && rejectOption(args, kind, args.weights && args.frameCount, "--weights",
                                "a still; --frames animates the weights, so give one of "
                                "--weights and --frames, not both"));
}

}  // namespace

std::unique_ptr<MorphSource> openSource(const SourceArgs& args) {
    const InputKind kind = detectInputKind(args.path);
    if (rejectOptionsForKind(args, kind)) {
        return nullptr;
    }
    std::unique_ptr<MorphSource> source;
    switch (kind) {
        case InputKind::Obj:
            source = openObjSource(args);
            break;
        case InputKind::Scene:
            source = openSceneSource(args);
            break;
        case InputKind::Gltf:
            source = openGltfSource(args);
            break;
    }
    if (!source) {
        return nullptr;
    }
    source->setUpAxis(args.up);
    // Options that apply to the kind but find nothing to act on in this file.
    const std::span<const MorphMesh* const> instances = source->instances();
    const bool morphed = std::any_of(instances.begin(), instances.end(),
                                     [](const MorphMesh* mesh) { return mesh->targetCount() > 0; });
    if (args.weights && !morphed) {
        printError(args.path + ": --weights needs morph targets, and the " + describe(kind) +
                   " has none" + (kind == InputKind::Obj ? " (give each pose with --target)" : ""));
        return nullptr;
    }
    // --weights gives one weight per target of every morphed mesh; frameAt hands them out.
    if (args.weights) {
        if (!checkWeightCounts(*source, args.weights->size())) {
            return nullptr;
        }
        source->setWeightsOverride(args.weights);
    }
    if (args.frameCount && !source->animated()) {
        printError(args.path + ": --frames needs an animation, and the " + describe(kind) +
                   " has none (render a still with --time or --weights)");
        return nullptr;
    }
    if (args.loop && !source->animated()) {
        printError(args.path + ": --loop needs an animation, and the " + describe(kind) +
                   " has none");
        return nullptr;
    }
    return source;
}

}  // namespace morph::app
