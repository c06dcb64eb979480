#include "core/bench_mesh.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace morph {

namespace {

// splitmix64: a tiny, well-mixed generator; std::mt19937's output is not guaranteed to be the
// same across standard libraries for the distributions, and the bench data should be.
struct SplitMix {
    uint64_t state;
    uint64_t next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    // Uniform in [0, 1).
    float unit() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
};

uint32_t gridColumns(uint32_t vertices) {
    return std::max(2u, static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(vertices)))));
}

}  // namespace

uint32_t benchBandVertices(uint32_t vertices, double density) {
    const double band = std::ceil(density * static_cast<double>(vertices));
    return static_cast<uint32_t>(std::clamp(band, 1.0, static_cast<double>(vertices)));
}

uint64_t benchMeshBytes(const BenchMeshSpec& spec) {
    const uint64_t n = spec.vertices;
    // Neutral, up to six indices per vertex, one delta per vertex and target.
    return n * sizeof(Vertex) + n * 6 * sizeof(uint32_t) +
           n * uint64_t{spec.targets} * sizeof(VertexDelta);
}

MorphMesh makeBenchMesh(const BenchMeshSpec& spec) {
    assert(spec.vertices >= kMinBenchVertices && spec.density > 0.0 && spec.density <= 1.0);
    const uint32_t n = spec.vertices;
    const uint32_t cols = gridColumns(n);
    const uint32_t rows = (n + cols - 1) / cols;
    const float step = 2.0f / static_cast<float>(std::max(cols, rows) - 1);

    MorphMesh mesh;
    mesh.neutral.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
        const float x = -1.0f + step * static_cast<float>(i % cols);
        const float y = -1.0f + step * static_cast<float>(i / cols);
        mesh.neutral[i] = {{x, y, 0.0f}, {0.0f, 0.0f, 1.0f}};
    }
    for (uint32_t r = 0; r + 1 < rows; ++r) {
        for (uint32_t c = 0; c + 1 < cols; ++c) {
            const uint32_t a = r * cols + c;
            const uint32_t b = a + 1;
            const uint32_t d = a + cols;
            const uint32_t e = d + 1;
            if (e >= n) {
                break;  // the partial last row has no quad here
            }
            mesh.triangleIndices.insert(mesh.triangleIndices.end(), {a, b, e, a, e, d});
        }
    }

    SplitMix random{spec.seed};
    const uint32_t band = benchBandVertices(n, spec.density);
    mesh.targets.resize(spec.targets);
    for (uint32_t k = 0; k < spec.targets; ++k) {
        MorphTarget& target = mesh.targets[k];
        target.name = "band" + std::to_string(k);
        target.deltas.assign(n, VertexDelta{glm::vec3(0.0f), glm::vec3(0.0f)});
        const uint32_t offset = static_cast<uint32_t>(random.next() % n);
        const float phase = 6.2831853f * random.unit();
        const float waves = 1.0f + 3.0f * random.unit();
        for (uint32_t j = 0; j < band; ++j) {
            const uint32_t i = static_cast<uint32_t>((uint64_t{offset} + j) % n);
            const float along = static_cast<float>(j) / static_cast<float>(band);
            const float wave = std::sin(phase + 6.2831853f * waves * along);
            // Lift in 0.02..0.1 (never zero, so the band's size is what it says), a little sway.
            const float lift = 0.06f + 0.03f * wave + 0.01f * (random.unit() - 0.5f);
            target.deltas[i].position = {0.01f * wave, 0.01f * (random.unit() - 0.5f), lift};
        }
    }
    return mesh;
}

void skinBenchMesh(MorphMesh& mesh, uint32_t joints) {
    const uint32_t count = std::max(joints, 1u);
    SkinInfluences& skin = mesh.skin;
    skin.influencesPerVertex = 4;
    skin.joints.resize(size_t{mesh.vertexCount()} * 4);
    skin.weights.resize(size_t{mesh.vertexCount()} * 4);
    skin.largestJoint = 0;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        const double x = mesh.neutral[v].position.x;
        const double s = (x + 1.0) * 0.5 * count - 0.5;
        const double base = std::floor(s);
        const double f = s - base;
        // The uniform cubic B-spline basis: (1-f)^3, 3f^3 - 6f^2 + 4, -3f^3 + 3f^2 + 3f + 1, f^3,
        // over 6.
        const double basis[4] = {
            (1.0 - f) * (1.0 - f) * (1.0 - f) / 6.0, (3.0 * f * f * f - 6.0 * f * f + 4.0) / 6.0,
            (-3.0 * f * f * f + 3.0 * f * f + 3.0 * f + 1.0) / 6.0, f * f * f / 6.0};
        for (uint32_t i = 0; i < 4; ++i) {
            const double joint = std::clamp(base - 1.0 + i, 0.0, static_cast<double>(count - 1));
            skin.joints[size_t{v} * 4 + i] = static_cast<uint16_t>(joint);
            skin.weights[size_t{v} * 4 + i] = static_cast<float>(basis[i]);
            if (basis[i] > 0.0) {
                skin.largestJoint =
                    std::max<uint32_t>(skin.largestJoint, static_cast<uint32_t>(joint));
            }
        }
    }
}

std::vector<glm::mat4> benchJointMatrices(uint32_t joints, uint32_t frame) {
    const uint32_t count = std::max(joints, 1u);
    std::vector<glm::mat4> matrices(count);
    for (uint32_t j = 0; j < count; ++j) {
        const float pivot =
            -1.0f + 2.0f * (static_cast<float>(j) + 0.5f) / static_cast<float>(count);
        const float angle =
            0.2f * std::sin(0.7f * static_cast<float>(frame) + 1.3f * static_cast<float>(j));
        const float c = std::cos(angle);
        const float s = std::sin(angle);
        // T(p) R T(-p): the turn about +Z around (pivot, 0, 0).
        glm::mat4& m = matrices[j];
        m = glm::mat4(1.0f);
        m[0] = glm::vec4(c, s, 0.0f, 0.0f);
        m[1] = glm::vec4(-s, c, 0.0f, 0.0f);
        m[3] = glm::vec4(pivot - c * pivot, -s * pivot, 0.0f, 1.0f);
    }
    return matrices;
}

}  // namespace morph
