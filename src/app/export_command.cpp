// `vkmorph export`: the pose at one time, morphed by the chosen path on the device and read back,
// then carried to world space and written as OBJ (one `o` group per instance where the input
// names its instances, as glTF does).
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "app/command_support.h"
#include "app/commands.h"
#include "io/obj_writer.h"

namespace morph::app {

void ExportCommand::addOptions(CLI::App* command) {
    source.add(command, SourceOptions::Timing::TimeOnly);
    addPathOption(command, mPathText, "Which morph path computes the result");
    command->add_option("--out", out, "Output mesh")->required()->type_name("MESH.obj");
}

bool ExportCommand::finish(std::string* error) {
    if (!source.finish(error)) {
        return false;
    }
    path = *render::parseMorphPath(mPathText);
    const std::string ext = std::filesystem::path(out).extension().string();
    if (ext != ".obj" && ext != ".OBJ") {
        *error = "--out " + out + ": export writes an OBJ mesh; name it .obj";
        return false;
    }
    return true;
}

int runExport(const DeviceOptions& device, const ExportCommand& command) {
    const SourceArgs& args = command.source.args;
    if (!args.time && !args.weights) {
        printError("export " + args.path + " needs --time T or --weights w1,.. (the pose)");
        return kExitUsage;
    }
    const std::unique_ptr<MorphSource> source = openSource(args);
    const double time = source ? args.time.value_or(source->startTime()) : 0.0;
    if (!source || !requireDrawable(*source) || !source->framesStayFinite({&time, 1})) {
        return kExitUsage;
    }
    int exitCode = kExitOk;
    std::optional<Session> session =
        openSession(device, source->instances(), exportRendererOptions(command.path), &exitCode);
    if (!session) {
        return exitCode;
    }
    const FrameInput frame = source->frameAt(time);

    // Morphed on the device (object space: displacements come before the model transform, as
    // glTF requires), then carried to world space: positions by the model matrix, normals by its
    // inverse transpose, renormalized. An identity model (OBJ input) leaves them as they are.
    std::vector<std::vector<Vertex>> worldVertices;
    std::string error;
    for (size_t i = 0; i < source->instances().size(); ++i) {
        std::optional<std::vector<Vertex>> vertices =
            session->renderer->readBackMorph(frame.weights[i], &error, i);
        if (!vertices) {
            printError(error);
            return kExitFailure;
        }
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
        const MorphMesh& mesh = *source->instances().front();
        written = io::writeObj(command.out, worldVertices.front(), mesh.faceSizes, mesh.faceIndices,
                               comment, &error);
    } else {
        std::vector<io::ObjGroup> groups;
        for (size_t i = 0; i < names.size(); ++i) {
            const MorphMesh& mesh = *source->instances()[i];
            groups.push_back({names[i], worldVertices[i], mesh.faceSizes, mesh.faceIndices});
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
