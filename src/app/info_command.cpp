// `vkmorph info`: what an input holds (any kind): every drawn instance by name, the world bounds
// of the pose at --time T (default the start), and with --time the weights and origin of every
// instance at that time.
#include "app/info_command.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "app/exit_status.h"
#include "core/delta_format.h"
#include "core/messages.h"
#include "core/morph.h"
#include "io/messages.h"

namespace morph::app {

namespace {

struct Bounds {
    glm::dvec3 min{std::numeric_limits<double>::infinity()};
    glm::dvec3 max{-std::numeric_limits<double>::infinity()};
};

// The axis-aligned box around every drawn vertex at the frame: each instance's mesh blended on
// the CPU (the reference every path matches) with its weights, carried by its model matrix.
// Empty when nothing is drawn.
std::optional<Bounds> worldBounds(const MorphSource& source, const FrameInput& frame) {
    Bounds bounds;
    bool any = false;
    std::vector<Vertex> morphed;
    const std::span<const MorphMesh* const> instances = source.instances();
    for (size_t i = 0; i < instances.size() && i < frame.models.size(); ++i) {
        const MorphMesh& mesh = *instances[i];
        morphed.resize(mesh.vertexCount());
        const std::vector<float>& weights = frame.weights[i];
        blendMorphTargets(mesh, weights.data(), weights.size(), morphed.data());
        const glm::dmat4 model(frame.models[i]);
        for (const Vertex& v : morphed) {
            const glm::dvec3 p(model * glm::dvec4(glm::dvec3(v.position), 1.0));
            bounds.min = glm::min(bounds.min, p);
            bounds.max = glm::max(bounds.max, p);
            any = true;
        }
    }
    return any ? std::optional<Bounds>(bounds) : std::nullopt;
}

// ", deltas kept quantized: snorm16 (int16 codes), position scale S, normal scale S" for a mesh
// whose deltas the GPU stores in 16 bits as they came (a KHR_mesh_quantization file's); the
// distinct per-target scales, in target order, that decode code * scale. Empty for f32.
std::string quantizedDeltasNote(const MorphMesh& mesh) {
    if (mesh.deltaFormat == DeltaFormat::F32) {
        return "";
    }
    std::string note = std::string(", deltas kept quantized: ") + toString(mesh.deltaFormat);
    if (mesh.deltaFormat != DeltaFormat::Snorm16) {
        return note;
    }
    note += " (int16 codes)";
    for (const bool positions : {true, false}) {
        std::vector<float> scales;
        for (const MorphTarget& target : mesh.targets) {
            const float scale = positions ? target.positionScale : target.normalScale;
            if (scale != 0.0f && std::find(scales.begin(), scales.end(), scale) == scales.end()) {
                scales.push_back(scale);
            }
        }
        if (scales.empty()) {
            continue;
        }
        note += positions ? ", position scale" : ", normal scale";
        note += scales.size() > 1 ? "s" : "";
        for (size_t i = 0; i < scales.size(); ++i) {
            note += (i == 0 ? " " : ", ") + formatNumber(scales[i]);
        }
    }
    return note;
}

// One line per material the file gives the instance (none: the classic look), e.g.
//     material 0 'red': OPAQUE, single-sided, base colour (1, 0, 0, 1), texture 512 x 512
void printMaterials(const MorphMesh& mesh) {
    for (size_t m = 0; m < mesh.materials.size(); ++m) {
        const Material& material = mesh.materials[m];
        const glm::vec4& c = material.baseColorFactor;
        std::string texture = "no texture";
        if (material.baseColorTexture && material.baseColorTexture->image) {
            const Image& image = *material.baseColorTexture->image;
            texture =
                "texture " + std::to_string(image.width) + " x " + std::to_string(image.height);
        }
        std::printf("    material %zu %s: %s%s, %s, base colour (%.6g, %.6g, %.6g, %.6g), %s\n", m,
                    io::quote(material.name).c_str(), toString(material.alphaMode),
                    material.alphaMode == AlphaMode::Mask
                        ? (" cutoff " + formatNumber(material.alphaCutoff)).c_str()
                        : "",
                    material.doubleSided ? "double-sided" : "single-sided",
                    static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b),
                    static_cast<double>(c.a), texture.c_str());
    }
}

}  // namespace

int runInfo(const InfoCommand& command) {
    const SourceArgs& args = command.source;
    const std::unique_ptr<MorphSource> source = openSource(args);
    if (!source) {
        return kExitUsage;
    }
    const double t = args.time.value_or(source->startTime());
    if ((args.time || args.weights) && !source->framesStayFinite({&t, 1})) {
        return kExitUsage;
    }
    std::printf("%s\n", args.path.c_str());
    if (const std::string note = kindFoundNote(args.path); !note.empty()) {
        std::printf("%s\n", note.c_str());
    }
    for (const std::string& line : source->describeLines()) {
        std::printf("%s\n", line.c_str());
    }
    if (source->animated()) {
        std::printf("time range: %.6g s to %.6g s%s\n", source->startTime(),
                    source->startTime() + source->duration(), source->loops() ? ", looping" : "");
    }
    const std::vector<std::string>& names = source->instanceNames();
    const std::span<const MorphMesh* const> instances = source->instances();
    std::printf("instances: %zu\n", instances.size());
    for (size_t i = 0; i < instances.size(); ++i) {
        std::printf("  instance %zu%s: %s, %s%s\n", i,
                    i < names.size() ? (" " + names[i]).c_str() : "",
                    plural(instances[i]->fileVertexCount(), "vertex", "vertices").c_str(),
                    plural(instances[i]->targetCount(), "target", "targets").c_str(),
                    quantizedDeltasNote(*instances[i]).c_str());
        printMaterials(*instances[i]);
    }
    const FrameInput atT = source->frameAt(t);
    if (const std::optional<Bounds> bounds = worldBounds(*source, atT)) {
        std::printf("world bounds at t = %.9g s: min (%.6g, %.6g, %.6g), max (%.6g, %.6g, %.6g)\n",
                    t, bounds->min.x, bounds->min.y, bounds->min.z, bounds->max.x, bounds->max.y,
                    bounds->max.z);
    }
    if (args.time || args.weights) {
        const FrameInput& frame = atT;
        std::printf("at t = %.9g s:\n", t);
        for (size_t i = 0; i < frame.models.size(); ++i) {
            std::string weights;
            for (float w : frame.weights[i]) {
                char value[32];
                std::snprintf(value, sizeof(value), "%s%.6g", weights.empty() ? "" : ",",
                              static_cast<double>(w));
                weights += value;
            }
            const glm::vec3 origin(frame.models[i][3]);
            std::printf("  instance %zu%s: weights [%s], origin (%.6g, %.6g, %.6g)\n", i,
                        i < names.size() ? (" " + names[i]).c_str() : "", weights.c_str(),
                        static_cast<double>(origin.x), static_cast<double>(origin.y),
                        static_cast<double>(origin.z));
        }
    }
    return kExitOk;
}

}  // namespace morph::app
