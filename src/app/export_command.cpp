// `vkmorph export`: the pose at one time, morphed by the chosen path on the device and read back,
// then carried to world space and written as OBJ (one `o` group per instance where the input
// names its instances, as glTF does).
#include "app/export_command.h"

#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "app/command_support.h"
#include "app/exit_status.h"
#include "core/morph.h"
#include "io/obj_writer.h"

namespace morph::app {
namespace {

// What export writes besides positions and normals, from the morphed extra attributes.
struct ExportedAttributes {
    std::vector<glm::vec2> texcoords;  // morphed TEXCOORD_0 as `vt` (one per vertex)
    std::vector<glm::vec3> colors;     // morphed COLOR_0's RGB (one per vertex)
};

ExportedAttributes exportedAttributes(const MorphMesh& mesh, std::span<const float> extras) {
    ExportedAttributes out;
    const std::vector<size_t> offsets = extraAttributeOffsets(mesh);
    // The file's vertices only: seam copies (MorphMesh::seamCopyOf) exist for drawing.
    const uint32_t vertexCount = mesh.fileVertexCount();
    if (const int a = mesh.findExtra("TEXCOORD_0"); a >= 0 && mesh.objTexcoords.empty()) {
        const uint32_t components = mesh.extras[static_cast<size_t>(a)].components;
        const float* values = extras.data() + offsets[static_cast<size_t>(a)];
        out.texcoords.resize(vertexCount);
        for (uint32_t v = 0; v < vertexCount; ++v) {
            // glTF puts the UV origin at the image's top left, OBJ at its bottom left:
            // vt = (u, 1 - v).
            const float u = values[size_t{v} * components];
            const float t = components > 1 ? values[size_t{v} * components + 1] : 0.0f;
            out.texcoords[v] = glm::vec2(u, 1.0f - t);
        }
    }
    if (const int a = mesh.findExtra("COLOR_0"); a >= 0) {
        const uint32_t components = mesh.extras[static_cast<size_t>(a)].components;
        const float* values = extras.data() + offsets[static_cast<size_t>(a)];
        out.colors.resize(vertexCount, glm::vec3(1.0f));
        for (uint32_t v = 0; v < vertexCount; ++v) {
            for (uint32_t c = 0; c < std::min(components, 3u); ++c) {
                out.colors[v][static_cast<glm::length_t>(c)] = values[size_t{v} * components + c];
            }
        }
    }
    return out;
}

// An OBJ input's faces keep their own `vt` indices (its texture coordinates are not per
// vertex); a glTF's TEXCOORD_0 is per vertex, so corner i's `vt` is its vertex's.
io::ObjGroup objGroup(const std::string& name, const MorphMesh& mesh,
                      std::span<const Vertex> vertices, const ExportedAttributes& attributes) {
    io::ObjGroup group{name, vertices, mesh.faceSizes, mesh.faceIndices};
    if (!mesh.objTexcoords.empty()) {
        group.texcoords = mesh.objTexcoords;
        group.faceTexcoordIndices = mesh.faceTexcoordIndices;
    } else if (!attributes.texcoords.empty()) {
        group.texcoords = attributes.texcoords;
        group.faceTexcoordIndices = mesh.faceIndices;
    }
    group.colors = attributes.colors;
    return group;
}

}  // namespace

int runExport(const DeviceOptions& device, const ExportCommand& command) {
    const SourceArgs& args = command.source;
    const std::unique_ptr<MorphSource> source = openSource(args);
    // Without --time: the pose at the start of the input's time range, as `render` draws it.
    const double time = source ? args.time.value_or(source->startTime()) : 0.0;
    if (!source || !requireDrawable(*source) || !source->framesStayFinite({&time, 1})) {
        return kExitUsage;
    }
    if (const int status = checkOutputFolder(command.out); status != kExitOk) {
        return status;
    }
    int exitCode = kExitOk;
    std::optional<Session> session =
        openSession(device, source->instances(), exportRendererOptions(command.path), &exitCode,
                    source->instanceJointCounts());
    if (!session) {
        return exitCode;
    }
    const FrameInput frame = source->frameAt(time);

    // Morphed on the device (object space: displacements come before the model transform, as
    // glTF requires) and skinned there where a skin moves the instance (the joints put it in
    // world space already), then carried to world space: positions by the model matrix, normals
    // by its inverse transpose, renormalized. An identity model (OBJ input, a skinned glTF
    // instance) leaves them as they are.
    std::vector<std::vector<Vertex>> worldVertices;
    std::vector<ExportedAttributes> attributes;
    std::string error;
    for (size_t i = 0; i < source->instances().size(); ++i) {
        std::optional<render::MorphedMesh> morphed =
            session->renderer->readBackMorphed(frame.weights[i], &error, i, frame.jointsOf(i));
        if (!morphed) {
            // The vertex path reads back what its shader stored, which the device may not allow;
            // the compute path reads its output buffer on any device.
            printError(error +
                       (command.path == render::MorphPath::Vertex ? "; use --path compute" : ""));
            return kExitFailure;
        }
        attributes.push_back(exportedAttributes(*source->instances()[i], morphed->extras));
        std::vector<Vertex>* vertices = &morphed->vertices;
        const glm::dmat4 world(frame.models[i]);
        if (world != glm::dmat4(1.0)) {
            const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(world)));
            for (Vertex& v : *vertices) {
                v.position = glm::vec3(world * glm::dvec4(glm::dvec3(v.position), 1.0));
                const glm::dvec3 n = normalMatrix * glm::dvec3(v.normal);
                const double length = glm::length(n);
                v.normal = length > 0.0 ? glm::vec3(n / length) : v.normal;
            }
        }
        // An OBJ split at UV seams writes the file's vertices, which come first.
        vertices->resize(source->instances()[i]->fileVertexCount());
        worldVertices.push_back(std::move(*vertices));
    }

    char header[160];
    std::snprintf(header, sizeof(header), "vkmorph export: %s path on %s, t = %.9g s",
                  render::toString(command.path), session->context->gpu().name.c_str(), time);
    std::string comment = std::string(header) + "\nsource " + args.path;
    if (args.weights) {
        comment += "\nweights";
        for (size_t k = 0; k < args.weights->size(); ++k) {
            char value[32];
            std::snprintf(value, sizeof(value), " %.9g", static_cast<double>((*args.weights)[k]));
            comment += value;
            if (k < source->targetNames().size()) {
                comment += " (" + source->targetNames()[k] + ")";
            }
        }
    }
    const std::vector<std::string>& names = source->instanceNames();
    bool written = false;
    if (names.empty()) {
        const io::ObjGroup group =
            objGroup("", *source->instances().front(), worldVertices.front(), attributes.front());
        written = io::writeObjGroups(command.out, {&group, 1}, comment, &error);
    } else {
        std::vector<io::ObjGroup> groups;
        for (size_t i = 0; i < names.size(); ++i) {
            groups.push_back(
                objGroup(names[i], *source->instances()[i], worldVertices[i], attributes[i]));
        }
        written = io::writeObjGroups(command.out, groups, comment, &error);
    }
    if (!written) {
        printError(error);
        return kExitFailure;
    }
    size_t vertexCount = 0;
    for (const std::vector<Vertex>& vertices : worldVertices) {
        vertexCount += vertices.size();
    }
    std::printf("wrote %s (%zu vertices in %zu mesh(es), %s path)\n", command.out.c_str(),
                vertexCount, worldVertices.size(), render::toString(command.path));
    return closeSession(session, kExitOk);
}

}  // namespace morph::app
