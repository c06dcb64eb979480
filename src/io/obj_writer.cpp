#include "io/obj_writer.h"

#include <cassert>
#include <charconv>
#include <vector>

#include "io/atomic_file.h"

namespace morph::io {
namespace {

// Nine significant digits identify every float uniquely (FLT_DECIMAL_DIG), so a written pose
// reads back bit for bit, -0 and denormals included.
constexpr int kFloatDigits = 9;

void appendFloat(std::string* out, float value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value,
                                      std::chars_format::general, kFloatDigits);
    assert(result.ec == std::errc());
    out->append(buffer, result.ptr);
}

void appendUnsigned(std::string* out, uint64_t value) {
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    out->append(buffer, result.ptr);
}

void appendVector(std::string* out, const char* keyword, const glm::vec3& v) {
    out->append(keyword);
    for (int axis = 0; axis < 3; ++axis) {
        out->push_back(' ');
        appendFloat(out, v[axis]);
    }
    out->push_back('\n');
}

bool failWith(const std::filesystem::path& path, const std::string& problem, std::string* error) {
    if (error != nullptr) {
        *error = path.string() + ": cannot write: " + problem;
    }
    return false;
}

}  // namespace

bool writeObj(const std::filesystem::path& path, std::span<const Vertex> vertices,
              std::span<const uint32_t> faceSizes, std::span<const uint32_t> faceIndices,
              std::string_view comment, std::string* error) {
    // Inconsistent faces would write a file that no reader accepts; refuse before writing.
    uint64_t cornerCount = 0;
    for (uint32_t size : faceSizes) {
        cornerCount += size;
    }
    if (cornerCount != faceIndices.size()) {
        return failWith(path,
                        "the face sizes add up to " + std::to_string(cornerCount) +
                            " corners but there are " + std::to_string(faceIndices.size()) +
                            " face indices",
                        error);
    }
    for (uint32_t index : faceIndices) {
        if (index >= vertices.size()) {
            return failWith(path,
                            "face index " + std::to_string(index) + " is out of range (there are " +
                                std::to_string(vertices.size()) + " vertices)",
                            error);
        }
    }

    std::string text;
    // About 2 * 3 * 16 bytes per vertex and 12 per corner; reserving avoids regrowth.
    text.reserve(comment.size() + vertices.size() * 96 + faceIndices.size() * 24 + 64);
    while (!comment.empty()) {
        const size_t newline = comment.find('\n');
        std::string_view line = comment.substr(0, newline);
        comment =
            newline == std::string_view::npos ? std::string_view{} : comment.substr(newline + 1);
        if (!line.empty() && line.back() == '\r') {
            line.remove_suffix(1);
        }
        text += line.empty() ? "#" : "# ";
        text += line;
        text += '\n';
    }
    for (const Vertex& v : vertices) {
        appendVector(&text, "v", v.position);
    }
    for (const Vertex& v : vertices) {
        appendVector(&text, "vn", v.normal);
    }
    size_t first = 0;
    for (uint32_t size : faceSizes) {
        text += 'f';
        for (uint32_t corner = 0; corner < size; ++corner) {
            const uint64_t oneBased = uint64_t{faceIndices[first + corner]} + 1;
            text += ' ';
            appendUnsigned(&text, oneBased);
            text += "//";
            appendUnsigned(&text, oneBased);
        }
        text += '\n';
        first += size;
    }
    return writeFileAtomically(path, text, error);
}

bool writeObj(const std::filesystem::path& path, const Mesh& mesh, std::string_view comment,
              std::string* error) {
    if (mesh.normals.size() != mesh.positions.size()) {
        return failWith(path,
                        "the mesh has " + std::to_string(mesh.positions.size()) +
                            " positions but " + std::to_string(mesh.normals.size()) + " normals",
                        error);
    }
    std::vector<Vertex> vertices(mesh.positions.size());
    for (size_t i = 0; i < vertices.size(); ++i) {
        vertices[i] = Vertex{mesh.positions[i], mesh.normals[i]};
    }
    return writeObj(path, vertices, mesh.faceSizes, mesh.faceIndices, comment, error);
}

}  // namespace morph::io
