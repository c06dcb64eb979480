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

bool writeObjGroups(const std::filesystem::path& path, std::span<const ObjGroup> groups,
                    std::string_view comment, std::string* error) {
    // Inconsistent faces would write a file that no reader accepts; refuse before writing.
    size_t reserve = comment.size() + 64;
    for (const ObjGroup& group : groups) {
        uint64_t cornerCount = 0;
        for (uint32_t size : group.faceSizes) {
            cornerCount += size;
        }
        if (cornerCount != group.faceIndices.size()) {
            return failWith(path,
                            "the face sizes add up to " + std::to_string(cornerCount) +
                                " corners but there are " +
                                std::to_string(group.faceIndices.size()) + " face indices",
                            error);
        }
        if (!group.colors.empty() && group.colors.size() != group.vertices.size()) {
            return failWith(path,
                            "there are " + std::to_string(group.colors.size()) +
                                " vertex colours for " + std::to_string(group.vertices.size()) +
                                " vertices",
                            error);
        }
        if (!group.faceTexcoordIndices.empty() &&
            group.faceTexcoordIndices.size() != group.faceIndices.size()) {
            return failWith(path,
                            "there are " + std::to_string(group.faceTexcoordIndices.size()) +
                                " texture coordinate indices for " +
                                std::to_string(group.faceIndices.size()) + " face corners",
                            error);
        }
        for (uint32_t index : group.faceTexcoordIndices) {
            if (index != kNoTexcoord && index >= group.texcoords.size()) {
                return failWith(path,
                                "texture coordinate index " + std::to_string(index) +
                                    " is out of range (there are " +
                                    std::to_string(group.texcoords.size()) +
                                    " texture coordinates)",
                                error);
            }
        }
        for (uint32_t index : group.faceIndices) {
            if (index >= group.vertices.size()) {
                return failWith(path,
                                "face index " + std::to_string(index) +
                                    " is out of range (there are " +
                                    std::to_string(group.vertices.size()) + " vertices)",
                                error);
            }
        }
        // About 2 * 3 * 16 bytes per vertex and 12 per corner; reserving avoids regrowth.
        reserve += group.name.size() + group.vertices.size() * 96 + group.texcoords.size() * 32 +
                   group.faceIndices.size() * 36;
    }

    std::string text;
    text.reserve(reserve);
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
    uint64_t base = 1;  // OBJ indices are 1-based and global across groups
    uint64_t texcoordBase = 1;
    for (const ObjGroup& group : groups) {
        if (!group.name.empty()) {
            text += "o ";
            text += group.name;
            text += '\n';
        }
        for (size_t i = 0; i < group.vertices.size(); ++i) {
            appendVector(&text, "v", group.vertices[i].position);
            if (group.colors.empty()) {
                continue;
            }
            text.pop_back();  // appendVector's newline: the colour continues the line
            for (int c = 0; c < 3; ++c) {
                text.push_back(' ');
                appendFloat(&text, group.colors[i][c]);
            }
            text.push_back('\n');
        }
        for (const Vertex& v : group.vertices) {
            appendVector(&text, "vn", v.normal);
        }
        for (const glm::vec2& t : group.texcoords) {
            text += "vt ";
            appendFloat(&text, t.x);
            text.push_back(' ');
            appendFloat(&text, t.y);
            text.push_back('\n');
        }
        size_t first = 0;
        for (uint32_t size : group.faceSizes) {
            text += 'f';
            for (uint32_t corner = 0; corner < size; ++corner) {
                const uint64_t index = base + group.faceIndices[first + corner];
                const uint32_t texcoord = group.faceTexcoordIndices.empty()
                                              ? kNoTexcoord
                                              : group.faceTexcoordIndices[first + corner];
                text += ' ';
                appendUnsigned(&text, index);
                text += '/';
                if (texcoord != kNoTexcoord) {
                    appendUnsigned(&text, texcoordBase + texcoord);
                }
                text += '/';
                appendUnsigned(&text, index);
            }
            text += '\n';
            first += size;
        }
        base += group.vertices.size();
        texcoordBase += group.texcoords.size();
    }
    return writeFileAtomically(path, text, error);
}

bool writeObj(const std::filesystem::path& path, std::span<const Vertex> vertices,
              std::span<const uint32_t> faceSizes, std::span<const uint32_t> faceIndices,
              std::string_view comment, std::string* error) {
    const ObjGroup group{"", vertices, faceSizes, faceIndices};
    return writeObjGroups(path, std::span<const ObjGroup>(&group, 1), comment, error);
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
    const ObjGroup group{"",
                         vertices,
                         mesh.faceSizes,
                         mesh.faceIndices,
                         mesh.texcoords,
                         mesh.faceTexcoordIndices,
                         mesh.colors};
    return writeObjGroups(path, std::span<const ObjGroup>(&group, 1), comment, error);
}

}  // namespace morph::io
