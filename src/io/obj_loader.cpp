#include "io/obj_loader.h"
#include "core/morph.h"
#include "io/file_read.h"
#include "io/messages.h"
#include "io/obj_materials.h"
#include "io/obj_text.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <system_error>
#include <vector>

#include <glm/geometric.hpp>

namespace morph::io {
namespace {

using obj_text::NumberStatus;
using obj_text::parseFloat;
using obj_text::Tokens;

// Marks a corner that names no `vn`.
constexpr uint32_t kNoNormal = std::numeric_limits<uint32_t>::max();

// Indices are stored as uint32_t, so no count may reach this whatever the limits say; the top
// two values are kept free as markers (kNoNormal and the "mixed" marker in buildNormals).
constexpr uint64_t kMaxIndexableCount = uint64_t{std::numeric_limits<uint32_t>::max()} - 2;

// How far from 1 the squared length of a file normal may be and still count as unit: a few
// float roundings of a normalized vector, as exporters print them with 6 to 9 digits.
constexpr float kUnitTolerance = 1e-5f;

// A kind of element with its plural, for "the file has 38 vertices".
struct Noun {
    const char* singular;
    const char* pluralForm;

    std::string count(uint64_t n) const { return plural(n, singular, pluralForm); }
};
constexpr Noun kVertices{"vertex", "vertices"};
constexpr Noun kNormals{"normal", "normals"};
constexpr Noun kTexCoords{"texture coordinate", "texture coordinates"};

bool parseInteger(std::string_view token, int64_t* value) {
    const char* last = token.data() + token.size();
    auto [ptr, ec] = std::from_chars(token.data(), last, *value);
    return !token.empty() && ec == std::errc() && ptr == last;
}

struct Parser {
    Parser(std::string_view name, std::string* errorOut, const ObjLimits& objLimits)
        : fileName(name), error(errorOut), limits(objLimits) {}

    std::string_view fileName;
    std::string* error = nullptr;
    const ObjLimits& limits;

    uint64_t lineNumber = 0;
    Mesh mesh;
    ObjMaterialUse materialUse;
    std::vector<glm::vec3> fileNormals;
    uint64_t texCoordCount = 0;
    std::vector<uint32_t> cornerNormals;    // per corner: index into fileNormals, or kNoNormal
    std::vector<uint32_t> cornerTexcoords;  // per corner: index into texcoords, or kNoTexcoord
    bool everyCornerHasNormal = true;

    // Positive indices may point forward (the count is only known at the end), so the largest
    // one of each kind is kept with its line and checked once the file is read.
    struct ForwardReference {
        int64_t index = 0;
        uint64_t line = 0;
    };
    ForwardReference maxVertexReference;
    ForwardReference maxNormalReference;
    ForwardReference maxTexCoordReference;

    bool fail(const std::string& problem) {
        if (error != nullptr) {
            *error = std::string(fileName) + ":" + std::to_string(lineNumber) + ": " + problem;
        }
        return false;
    }

    bool failFile(const std::string& problem) {
        if (error != nullptr) {
            *error = std::string(fileName) + ": " + problem;
        }
        return false;
    }

    // Reads the rest of a `keyword` line as minimum..maximum finite numbers into out[], and
    // their count into *read. Every token must be a whole number: "1.5x" is an error, not 1.5.
    bool parseNumbers(Tokens& tokens, std::string_view keyword, size_t minimum, size_t maximum,
                      float* out, size_t* read) {
        std::string_view token;
        size_t count = 0;
        while (tokens.next(&token)) {
            if (count == maximum) {
                return fail("a `" + std::string(keyword) + "` line has more than " +
                            std::to_string(maximum) + " numbers");
            }
            switch (parseFloat(token, &out[count])) {
                case NumberStatus::Ok:
                    break;
                case NumberStatus::Garbage:
                    return fail("expected a number in a `" + std::string(keyword) +
                                "` line, found " + quote(token));
                case NumberStatus::NonFinite:
                    return fail("non-finite coordinate " + quote(token) + " in a `" +
                                std::string(keyword) + "` line");
            }
            ++count;
        }
        if (count < minimum) {
            return fail("a `" + std::string(keyword) + "` line needs " + std::to_string(minimum) +
                        " numbers, found " + std::to_string(count));
        }
        *read = count;
        return true;
    }

    bool parseVertex(Tokens& tokens) {
        // x y z, optionally w (ignored: rational curves only) or r g b (vertex colours, which
        // MeshLab and ZBrush write; a seventh number, an alpha, is read and not kept). Vertices
        // without a colour in a file where others have one are white.
        float values[7];
        size_t count = 0;
        if (!parseNumbers(tokens, "v", 3, 7, values, &count)) {
            return false;
        }
        if (count == 5) {
            return fail("a `v` line needs x y z, optionally w or r g b; found 5 numbers");
        }
        if (mesh.positions.size() >= limits.maxVertices ||
            mesh.positions.size() >= kMaxIndexableCount) {
            return fail("more than " + std::to_string(limits.maxVertices) +
                        " vertices (the limit)");
        }
        if (count >= 6) {
            mesh.colors.resize(mesh.positions.size(), glm::vec3(1.0f));
            mesh.colors.emplace_back(values[3], values[4], values[5]);
        }
        mesh.positions.emplace_back(values[0], values[1], values[2]);
        return true;
    }

    bool parseNormal(Tokens& tokens) {
        float values[3];
        size_t count = 0;
        if (!parseNumbers(tokens, "vn", 3, 3, values, &count)) {
            return false;
        }
        if (fileNormals.size() >= limits.maxVertices || fileNormals.size() >= kMaxIndexableCount) {
            return fail("more than " + std::to_string(limits.maxVertices) +
                        " normals (the vertex limit)");
        }
        fileNormals.emplace_back(values[0], values[1], values[2]);
        return true;
    }

    bool parseTexCoord(Tokens& tokens) {
        float values[3];
        size_t count = 0;
        if (!parseNumbers(tokens, "vt", 1, 3, values, &count)) {
            return false;
        }
        if (texCoordCount >= limits.maxVertices || texCoordCount >= kMaxIndexableCount) {
            return fail("more than " + std::to_string(limits.maxVertices) +
                        " texture coordinates (the vertex limit)");
        }
        ++texCoordCount;
        mesh.texcoords.emplace_back(values[0], count >= 2 ? values[1] : 0.0f);
        return true;
    }

    // Resolves one index of a corner: 1-based, or negative for "counting back from the last one
    // read so far". `what` names the kind in errors ("face", "normal", "texture coordinate").
    bool resolveIndex(std::string_view text, std::string_view corner, uint64_t countSoFar,
                      std::string_view what, const Noun& noun, ForwardReference* forward,
                      uint32_t* out) {
        int64_t index = 0;
        if (!parseInteger(text, &index)) {
            return fail("malformed face corner " + quote(corner));
        }
        if (index == 0) {
            return fail(std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
        }
        if (index < 0) {
            // -1 is the last one read so far; anything before the first is out of range.
            if (static_cast<uint64_t>(-(index + 1)) >= countSoFar) {
                return fail(std::string(what) + " index " + std::to_string(index) +
                            " is out of range (the file has " + noun.count(countSoFar) +
                            " before this line)");
            }
            *out = static_cast<uint32_t>(countSoFar - static_cast<uint64_t>(-index));
            return true;
        }
        if (static_cast<uint64_t>(index) > kMaxIndexableCount) {
            return fail(std::string(what) + " index " + std::to_string(index) + " is out of range");
        }
        if (index > forward->index) {
            forward->index = index;
            forward->line = lineNumber;
        }
        *out = static_cast<uint32_t>(index - 1);
        return true;
    }

    bool parseFace(Tokens& tokens) {
        std::string_view corner;
        uint32_t cornerCount = 0;
        while (tokens.next(&corner)) {
            if (cornerCount >= limits.maxCornersPerFace) {
                return fail("a face has more than " + std::to_string(limits.maxCornersPerFace) +
                            " corners (the limit)");
            }
            if (mesh.faceIndices.size() >= limits.maxFaceCorners ||
                mesh.faceIndices.size() >= kMaxIndexableCount) {
                return fail("more than " + std::to_string(limits.maxFaceCorners) +
                            " face corners in the file (the limit)");
            }
            // v, v/vt, v//vn or v/vt/vn.
            const size_t firstSlash = corner.find('/');
            const std::string_view vertexText = corner.substr(0, firstSlash);
            std::string_view texCoordText;
            std::string_view normalText;
            bool hasNormal = false;
            if (firstSlash != std::string_view::npos) {
                const std::string_view rest = corner.substr(firstSlash + 1);
                const size_t secondSlash = rest.find('/');
                texCoordText = rest.substr(0, secondSlash);
                if (secondSlash != std::string_view::npos) {
                    normalText = rest.substr(secondSlash + 1);
                    hasNormal = true;
                    if (normalText.find('/') != std::string_view::npos || normalText.empty()) {
                        return fail("malformed face corner " + quote(corner));
                    }
                } else if (texCoordText.empty()) {
                    return fail("malformed face corner " + quote(corner));  // "1/"
                }
            }
            uint32_t vertexIndex = 0;
            if (!resolveIndex(vertexText, corner, mesh.positions.size(), "face", kVertices,
                              &maxVertexReference, &vertexIndex)) {
                return false;
            }
            uint32_t texCoordIndex = kNoTexcoord;
            if (!texCoordText.empty()) {
                if (!resolveIndex(texCoordText, corner, texCoordCount, "texture coordinate",
                                  kTexCoords, &maxTexCoordReference, &texCoordIndex)) {
                    return false;
                }
            }
            cornerTexcoords.push_back(texCoordIndex);
            uint32_t normalIndex = kNoNormal;
            if (hasNormal) {
                if (!resolveIndex(normalText, corner, fileNormals.size(), "normal", kNormals,
                                  &maxNormalReference, &normalIndex)) {
                    return false;
                }
            } else {
                everyCornerHasNormal = false;
            }
            mesh.faceIndices.push_back(vertexIndex);
            cornerNormals.push_back(normalIndex);
            ++cornerCount;
        }
        if (cornerCount < 3) {
            return fail("a face has " + std::to_string(cornerCount) +
                        (cornerCount == 1 ? " corner" : " corners") + " (at least 3 needed)");
        }
        mesh.faceSizes.push_back(cornerCount);
        return true;
    }

    bool parseLine(std::string_view line) {
        // `#` starts a comment anywhere: no statement we read uses it in its data.
        const size_t hash = line.find('#');
        if (hash != std::string_view::npos) {
            line = line.substr(0, hash);
        }
        Tokens tokens(line);
        std::string_view keyword;
        if (!tokens.next(&keyword)) {
            return true;
        }
        if (keyword == "v") {
            return parseVertex(tokens);
        }
        if (keyword == "vn") {
            return parseNormal(tokens);
        }
        if (keyword == "vt") {
            return parseTexCoord(tokens);
        }
        if (keyword == "f") {
            return parseFace(tokens);
        }
        if (keyword == "mtllib" || keyword == "usemtl") {
            const std::string_view name = tokens.rest();
            if (name.empty()) {
                return fail("`" + std::string(keyword) + "` needs a name");
            }
            if (keyword == "mtllib") {
                materialUse.libraries.push_back({std::string(name), lineNumber});
            } else {
                materialUse.runs.push_back(
                    {static_cast<uint32_t>(mesh.faceSizes.size()), std::string(name), lineNumber});
            }
            return true;
        }
        // o, g, s, l, p and statements of the wider format (vp, curv, ...) carry nothing a
        // morph pose needs; skipping them lets any exporter's output load.
        return true;
    }

    bool checkForwardReference(const ForwardReference& reference, uint64_t count,
                               std::string_view what, const Noun& noun) {
        if (static_cast<uint64_t>(reference.index) <= count) {
            return true;
        }
        lineNumber = reference.line;
        return fail(std::string(what) + " index " + std::to_string(reference.index) +
                    " is out of range (the file has " + noun.count(count) + ")");
    }

    bool parse(std::string_view text) {
        if (text.size() > limits.maxFileBytes) {
            return failFile("the text is " + std::to_string(text.size()) +
                            " bytes, over the limit of " + std::to_string(limits.maxFileBytes));
        }
        if (text.empty()) {
            return failFile("the file is empty");
        }
        std::string joined;  // only used for lines continued with a trailing backslash
        uint64_t joinedStartLine = 0;
        size_t position = 0;
        uint64_t physicalLine = 0;
        while (position < text.size()) {
            const size_t newline = text.find('\n', position);
            const size_t end = newline == std::string_view::npos ? text.size() : newline;
            std::string_view line = text.substr(position, end - position);
            position = end + 1;
            ++physicalLine;
            if (joined.empty()) {
                lineNumber = physicalLine;
            }
            if (line.size() > limits.maxLineBytes ||
                joined.size() + line.size() > limits.maxLineBytes) {
                lineNumber = physicalLine;
                return fail("the line is longer than " + std::to_string(limits.maxLineBytes) +
                            " bytes (the limit)");
            }
            if (!line.empty() && line.back() == '\r') {
                line.remove_suffix(1);
            }
            if (!line.empty() && line.back() == '\\') {
                if (joined.empty()) {
                    joinedStartLine = physicalLine;
                }
                line.remove_suffix(1);
                joined.append(line);
                joined.push_back(' ');
                if (position < text.size()) {
                    continue;
                }
                line = {};  // a backslash on the last line continues into nothing
            }
            bool ok = false;
            if (!joined.empty()) {
                joined.append(line);
                lineNumber = joinedStartLine;
                ok = parseLine(joined);
                joined.clear();
            } else {
                ok = parseLine(line);
            }
            if (!ok) {
                return false;
            }
        }
        if (mesh.positions.empty()) {
            return failFile("no vertices (no `v` lines)");
        }
        if (mesh.faceSizes.empty()) {
            return failFile("no faces (no `f` lines)");
        }
        if (!checkForwardReference(maxVertexReference, mesh.positions.size(), "face", kVertices) ||
            !checkForwardReference(maxNormalReference, fileNormals.size(), "normal", kNormals) ||
            !checkForwardReference(maxTexCoordReference, texCoordCount, "texture coordinate",
                                   kTexCoords)) {
            return false;
        }
        if (!triangulateFaces(mesh)) {
            return failFile("internal error: faces do not add up");  // every face has >= 3
        }
        buildNormals();
        if (!mesh.colors.empty()) {
            mesh.colors.resize(mesh.positions.size(), glm::vec3(1.0f));
        }
        if (!mesh.texcoords.empty()) {
            mesh.faceTexcoordIndices = std::move(cornerTexcoords);
        }
        return true;
    }

    void buildNormals() {
        if (fileNormals.empty() || !everyCornerHasNormal) {
            computeVertexNormals(mesh);
            return;
        }
        // Each corner's `vn` counts once, normalized first so that an exporter's unnormalized
        // normals do not outweigh the others; a vertex on a hard edge gets the mean direction.
        std::vector<glm::vec3> sums(mesh.positions.size(), glm::vec3(0.0f));
        // Per vertex: the one `vn` index all its corners name, kNoNormal for none yet, or
        // kMixedNormals once two differ.
        constexpr uint32_t kMixedNormals = kNoNormal - 1;
        std::vector<uint32_t> soleNormal(mesh.positions.size(), kNoNormal);
        for (size_t corner = 0; corner < mesh.faceIndices.size(); ++corner) {
            const uint32_t vertex = mesh.faceIndices[corner];
            const uint32_t normalIndex = cornerNormals[corner];
            const glm::vec3 n = fileNormals[normalIndex];
            const float lengthSquared = glm::dot(n, n);
            if (lengthSquared > 0.0f && std::isfinite(lengthSquared)) {
                sums[vertex] += n / std::sqrt(lengthSquared);
            }
            if (soleNormal[vertex] == kNoNormal) {
                soleNormal[vertex] = normalIndex;
            } else if (soleNormal[vertex] != kMixedNormals && soleNormal[vertex] != normalIndex &&
                       fileNormals[soleNormal[vertex]] != n) {
                soleNormal[vertex] = kMixedNormals;
            }
        }
        // Vertices whose normals cancel (or that no face uses) take the computed normal, so
        // every normal stays unit length.
        Mesh computed;
        bool haveComputed = false;
        mesh.normals.resize(mesh.positions.size());
        for (size_t i = 0; i < sums.size(); ++i) {
            // A vertex with one unit `vn` keeps it bit for bit, so that a pose written by
            // writeObj reads back exactly (renormalizing could move the last bit).
            if (soleNormal[i] < kMixedNormals) {
                const glm::vec3 n = fileNormals[soleNormal[i]];
                if (std::fabs(glm::dot(n, n) - 1.0f) < kUnitTolerance) {
                    mesh.normals[i] = n;
                    continue;
                }
            }
            const float lengthSquared = glm::dot(sums[i], sums[i]);
            // The sum of unit vectors is either near zero (they cancel) or clearly not.
            if (lengthSquared > 1e-12f && std::isfinite(lengthSquared)) {
                mesh.normals[i] = sums[i] / std::sqrt(lengthSquared);
                continue;
            }
            if (!haveComputed) {
                computed.positions = mesh.positions;
                computed.triangleIndices = mesh.triangleIndices;
                computeVertexNormals(computed);
                haveComputed = true;
            }
            mesh.normals[i] = computed.normals[i];
        }
    }
};

}  // namespace

std::optional<Mesh> parseObj(std::string_view text, std::string_view fileName, std::string* error,
                             const ObjLimits& limits, ObjMaterialUse* materialUse) {
    Parser parser(fileName, error, limits);
    if (!parser.parse(text)) {
        return std::nullopt;
    }
    if (materialUse != nullptr) {
        *materialUse = std::move(parser.materialUse);
    }
    return std::move(parser.mesh);
}

std::optional<Mesh> loadObj(const std::filesystem::path& path, std::string* error,
                            const ObjLimits& limits, ObjMaterialUse* materialUse) {
    const std::optional<std::string> text = readFileBounded(path, limits.maxFileBytes, error);
    if (!text) {
        return std::nullopt;
    }
    return parseObj(*text, path.string(), error, limits, materialUse);
}

std::optional<MorphMesh> loadObjMorphSet(const std::filesystem::path& neutralPath,
                                         std::span<const std::string> targetPaths,
                                         std::string* error, const ObjLimits& limits) {
    std::vector<std::string> names{neutralPath.string()};
    ObjMaterialUse materialUse;
    std::optional<Mesh> neutral = loadObj(neutralPath, error, limits, &materialUse);
    if (!neutral) {
        return std::nullopt;
    }
    std::vector<Mesh> targets;
    targets.reserve(targetPaths.size());
    for (const std::string& path : targetPaths) {
        std::optional<Mesh> target = loadObj(path, error, limits);
        if (!target) {
            return std::nullopt;
        }
        targets.push_back(std::move(*target));
        names.push_back(path);
    }
    std::optional<MorphMesh> mesh = buildMorphMesh(*neutral, targets, names, error);
    // Only the neutral's materials: the targets are poses of the same surface.
    if (!mesh || !attachObjMaterials(neutralPath, materialUse, limits, &*mesh, error)) {
        return std::nullopt;
    }
    return mesh;
}

}  // namespace morph::io
