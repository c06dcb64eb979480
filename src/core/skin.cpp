#include "core/skin.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/morph.h"

namespace morph {

namespace {

// a × b, each component as one product minus another, in the order skin.glsl writes it.
glm::vec3 crossInOrder(const glm::vec3& a, const glm::vec3& b) {
    return glm::vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

// v / |v| as v * (1 / sqrt(v·v)), the sum of squares left to right; `fallback` when |v|² is at
// most the normals' threshold.
glm::vec3 normalizedOr(const glm::vec3& v, const glm::vec3& fallback) {
    const float lengthSquared = v.x * v.x + v.y * v.y + v.z * v.z;
    if (!(lengthSquared > kMinNormalLengthSquared)) {
        return fallback;
    }
    const float inverseLength = 1.0f / std::sqrt(lengthSquared);
    return v * inverseLength;
}

}  // namespace

glm::mat4 skinMatrix(const SkinInfluences& skin, uint32_t vertex,
                     std::span<const glm::mat4> jointMatrices) {
    glm::mat4 sum(0.0f);
    const size_t first = size_t{vertex} * skin.influencesPerVertex;
    for (uint32_t i = 0; i < skin.influencesPerVertex; ++i) {
        const float w = skin.weights[first + i];
        if (w == 0.0f) {
            continue;
        }
        const uint16_t joint = skin.joints[first + i];
        assert(joint < jointMatrices.size());
        const glm::mat4& m = jointMatrices[joint];
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                sum[c][r] = sum[c][r] + w * m[c][r];
            }
        }
    }
    return sum;
}

glm::vec3 skinPosition(const glm::mat4& s, const glm::vec3& p) {
    glm::vec3 out;
    for (int r = 0; r < 3; ++r) {
        out[r] = s[0][r] * p.x + s[1][r] * p.y + s[2][r] * p.z + s[3][r];
    }
    return out;
}

glm::vec3 skinNormal(const glm::mat4& s, const glm::vec3& n) {
    const glm::vec3 a(s[0]);
    const glm::vec3 b(s[1]);
    const glm::vec3 c(s[2]);
    // The columns of cof(S) = det(S) · S^-T.
    const glm::vec3 bc = crossInOrder(b, c);
    const glm::vec3 ca = crossInOrder(c, a);
    const glm::vec3 ab = crossInOrder(a, b);
    const float det = a.x * bc.x + a.y * bc.y + a.z * bc.z;
    glm::vec3 out = bc * n.x + ca * n.y + ab * n.z;
    if (det < 0.0f) {
        out = -out;  // a mirroring skin: S^-T = cof(S) / det turns the cofactor's direction
    }
    return normalizedOr(out, n);
}

glm::vec3 skinTangent(const glm::mat4& s, const glm::vec3& t) {
    const glm::vec3 out = glm::vec3(s[0]) * t.x + glm::vec3(s[1]) * t.y + glm::vec3(s[2]) * t.z;
    return normalizedOr(out, t);
}

void skinVertices(const SkinInfluences& skin, std::span<const glm::mat4> jointMatrices,
                  std::span<Vertex> vertices) {
    skinVertices(skin, jointMatrices, vertices, vertices);
}

void skinVertices(const SkinInfluences& skin, std::span<const glm::mat4> jointMatrices,
                  std::span<const Vertex> morphed, std::span<Vertex> out) {
    assert(morphed.size() == out.size());
    size_t count = 0;
    if (!skin.empty()) {
        count = std::min(out.size(), skin.weights.size() / skin.influencesPerVertex);
    }
    for (size_t v = 0; v < count; ++v) {
        const glm::mat4 s = skinMatrix(skin, static_cast<uint32_t>(v), jointMatrices);
        const Vertex vertex = morphed[v];  // read before the write: the two may be one array
        out[v].position = skinPosition(s, vertex.position);
        out[v].normal = skinNormal(s, vertex.normal);
    }
    if (morphed.data() != out.data()) {
        std::copy(morphed.begin() + static_cast<std::ptrdiff_t>(count), morphed.end(),
                  out.begin() + static_cast<std::ptrdiff_t>(count));
    }
}

void skinExtraAttributes(const MorphMesh& mesh, std::span<const glm::mat4> jointMatrices,
                         std::span<float> extras) {
    const int tangent = mesh.findExtra("TANGENT");
    const SkinInfluences& skin = mesh.skin;
    if (tangent < 0 || skin.empty()) {
        return;
    }
    const ExtraAttribute& attribute = mesh.extras[static_cast<size_t>(tangent)];
    if (attribute.components < 3) {
        return;
    }
    const size_t first = extraAttributeOffsets(mesh)[static_cast<size_t>(tangent)];
    const uint32_t vertexCount = mesh.vertexCount();
    assert(extras.size() >= first + size_t{vertexCount} * attribute.components);
    for (uint32_t v = 0; v < vertexCount; ++v) {
        float* value = extras.data() + first + size_t{v} * attribute.components;
        const glm::mat4 s = skinMatrix(skin, v, jointMatrices);
        const glm::vec3 t = skinTangent(s, glm::vec3(value[0], value[1], value[2]));
        value[0] = t.x;
        value[1] = t.y;
        value[2] = t.z;
    }
}

glm::dmat4 skinBoundMatrix(std::span<const glm::mat4> jointMatrices) {
    glm::dmat4 bound(0.0);
    for (const glm::mat4& m : jointMatrices) {
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 3; ++r) {
                // A NaN entry bounds nothing: it counts as infinite, which the check refuses.
                const double entry = static_cast<double>(m[c][r]);
                const double magnitude =
                    std::isnan(entry) ? std::numeric_limits<double>::infinity() : std::abs(entry);
                bound[c][r] = std::max(bound[c][r], magnitude);
            }
        }
    }
    bound[3][3] = 1.0;
    return bound;
}

}  // namespace morph
