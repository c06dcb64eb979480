// addMorphedFramingPoints against the definition: every morphed vertex of every frame added to
// FramingPoints. The cameras fitted on both must be the same numbers, whatever the mesh, the
// targets (dense, sparse), the weights and the model matrices (fixed, mirrored, animated), and
// on a mesh whose silhouette is a small share of it the framing must morph only that share.
#include "core/morph_framing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/ext/matrix_transform.hpp>

#include "core/morph.h"

namespace morph {
namespace {

// A side x side grid on z = 0.3 sin(pi x) cos(pi y / 2) over [-1, 1]^2 (flat: z = 0), with
// `targets` smooth dense targets of the given amplitude (flat: moving x and y only).
MorphMesh sheet(uint32_t side, uint32_t targets, float amplitude, bool flat = false) {
    MorphMesh mesh;
    for (uint32_t j = 0; j < side; ++j) {
        for (uint32_t i = 0; i < side; ++i) {
            const float x = -1.0f + 2.0f * static_cast<float>(i) / static_cast<float>(side - 1);
            const float y = -1.0f + 2.0f * static_cast<float>(j) / static_cast<float>(side - 1);
            const float z = flat ? 0.0f : 0.3f * std::sin(3.14159f * x) * std::cos(1.5708f * y);
            mesh.neutral.push_back({{x, y, z}, {0.0f, 0.0f, 1.0f}});
        }
    }
    for (uint32_t k = 0; k < targets; ++k) {
        MorphTarget target;
        const float kk = static_cast<float>(k);
        for (const Vertex& v : mesh.neutral) {
            const glm::vec3 p = v.position;
            target.deltas.push_back(
                {amplitude * glm::vec3(std::sin(1.5708f * (kk + 1.0f) * p.y + kk),
                                       std::cos(1.5708f * (kk + 2.0f) * p.x - kk),
                                       flat ? 0.0f : std::sin(3.14159f * (p.x + p.y) + 2.0f * kk)),
                 glm::vec3(0.0f)});
        }
        mesh.targets.push_back(std::move(target));
    }
    for (uint32_t j = 0; j + 1 < side; ++j) {
        for (uint32_t i = 0; i + 1 < side; ++i) {
            const uint32_t a = j * side + i;
            mesh.triangleIndices.insert(mesh.triangleIndices.end(),
                                        {a, a + 1, a + side, a + 1, a + side + 1, a + side});
        }
    }
    return mesh;
}

// Points on a unit sphere (every one on the 3D hull, few on a projection's), with random
// targets; every other target held sparse, moving a fifth of the vertices.
MorphMesh cloud(uint32_t vertexCount, uint32_t targets, uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    MorphMesh mesh;
    for (uint32_t v = 0; v < vertexCount; ++v) {
        const glm::vec3 p = glm::normalize(glm::vec3(normal(rng), normal(rng), normal(rng)));
        mesh.neutral.push_back({p + glm::vec3(3.0f, -2.0f, 1.0f), p});
    }
    for (uint32_t k = 0; k < targets; ++k) {
        MorphTarget target;
        for (uint32_t v = 0; v < vertexCount; ++v) {
            const bool moves = k % 2 == 0 || unit(rng) < 0.2f;
            target.deltas.push_back(
                {moves ? 0.1f * glm::vec3(normal(rng), normal(rng), normal(rng)) : glm::vec3(0.0f),
                 glm::vec3(0.0f)});
        }
        mesh.targets.push_back(k % 2 == 0 ? std::move(target) : sparseTarget(target));
    }
    return mesh;
}

struct Sequence {
    std::vector<const MorphMesh*> instances;
    std::vector<MorphFrame> frames;
};

// Weights 0.5 + 0.6 sin(...) (so some are negative, some above 1, some exactly zero).
std::vector<float> frameWeights(uint32_t targets, size_t frame, size_t instance) {
    std::vector<float> weights(targets);
    for (uint32_t k = 0; k < targets; ++k) {
        weights[k] = (k + frame) % 5 == 0
                         ? 0.0f
                         : 0.5f + 0.6f * std::sin(0.7f * static_cast<float>(frame) +
                                                  1.3f * static_cast<float>(k + 3 * instance));
    }
    return weights;
}

// Every vertex of every frame, morphed by the reference.
void addEveryPoint(FramingPoints& points, const Sequence& sequence) {
    for (const MorphFrame& frame : sequence.frames) {
        for (size_t i = 0; i < sequence.instances.size(); ++i) {
            const MorphMesh& mesh = *sequence.instances[i];
            std::vector<Vertex> morphed(mesh.vertexCount());
            blendMorphTargets(mesh, frame.weights[i].data(), frame.weights[i].size(),
                              morphed.data());
            for (const Vertex& v : morphed) {
                points.add(glm::vec3(frame.models[i] * glm::vec4(v.position, 1.0f)));
            }
        }
    }
}

MorphFramingStats expectSameFraming(const Sequence& sequence, const ViewBasis& basis) {
    FramingPoints every(basis);
    addEveryPoint(every, sequence);
    FramingPoints found(basis);
    const MorphFramingStats stats =
        addMorphedFramingPoints(found, sequence.instances, sequence.frames.size(),
                                [&](size_t f) { return sequence.frames[f]; });
    EXPECT_EQ(found.bounds().min, every.bounds().min);
    EXPECT_EQ(found.bounds().max, every.bounds().max);
    for (const float aspect : {1.0f, 2.5f}) {
        const Camera expected = fitPerspective(every, 40.0f, aspect);
        const Camera actual = fitPerspective(found, 40.0f, aspect);
        EXPECT_EQ(actual.view, expected.view) << "aspect " << aspect;
        EXPECT_EQ(actual.projection, expected.projection) << "aspect " << aspect;
        EXPECT_EQ(actual.focusDistance, expected.focusDistance);
    }
    const Camera expected = orbitAtDistance(every, 7.0f, 30.0f, 1.0f);
    const Camera actual = orbitAtDistance(found, 7.0f, 30.0f, 1.0f);
    EXPECT_EQ(actual.view, expected.view);
    EXPECT_EQ(actual.projection, expected.projection);
    EXPECT_LE(stats.added, stats.morphed);
    EXPECT_LE(stats.morphed, stats.vertexFrames);
    return stats;
}

Sequence oneInstance(const MorphMesh& mesh, size_t frames, const glm::mat4& model) {
    Sequence sequence;
    sequence.instances = {&mesh};
    for (size_t f = 0; f < frames; ++f) {
        sequence.frames.push_back({{frameWeights(mesh.targetCount(), f, 0)}, {model}});
    }
    return sequence;
}

TEST(MorphFramingTest, sheetFramesAsEveryPoint) {
    const MorphMesh mesh = sheet(120, 8, 0.02f);
    const MorphFramingStats stats =
        expectSameFraming(oneInstance(mesh, 12, glm::mat4(1.0f)), orbitBasis(30.0, 20.0));
    EXPECT_EQ(stats.vertexFrames, uint64_t{120 * 120 * 12});
}

// What framing morphs per frame grows with the outline, not the area: doubling the sheet's side
// (four times the vertices) must not even double the share of vertex-frames morphed, which on a
// dense mesh is a thin band around the silhouette.
TEST(MorphFramingTest, sheetMorphsOnlyABandAroundItsOutline) {
    double share[2] = {0.0, 0.0};
    for (int i = 0; i < 2; ++i) {
        const MorphMesh mesh = sheet(i == 0 ? 150 : 300, 8, 0.02f);
        const Sequence sequence = oneInstance(mesh, 8, glm::mat4(1.0f));
        FramingPoints points(orbitBasis(30.0, 20.0));
        const MorphFramingStats stats = addMorphedFramingPoints(
            points, sequence.instances, 8, [&](size_t f) { return sequence.frames[f]; });
        share[i] = static_cast<double>(stats.morphed) / static_cast<double>(stats.vertexFrames);
    }
    EXPECT_LT(share[1], 0.6 * share[0]) << share[0] << " at 150^2, " << share[1] << " at 300^2";
    EXPECT_LT(share[1], 0.08) << share[1];
}

TEST(MorphFramingTest, flatSheetKeepsItsExactBounds) {
    // z = 0 everywhere, on every frame: every vertex ties for the bounds' z, which the anchors
    // carry; the margins must not keep every vertex for it.
    const MorphMesh mesh = sheet(120, 4, 0.02f, true);
    const MorphFramingStats stats =
        expectSameFraming(oneInstance(mesh, 6, glm::mat4(1.0f)), orbitBasis(-40.0, 35.0));
    EXPECT_LT(static_cast<double>(stats.morphed) / static_cast<double>(stats.vertexFrames), 0.25)
        << stats.morphed << " of " << stats.vertexFrames;
}

TEST(MorphFramingTest, cloudWithSparseTargetsUnderMirroredModel) {
    const MorphMesh mesh = cloud(3000, 6, 7);
    glm::mat4 model = glm::rotate(glm::mat4(1.0f), 0.6f, glm::vec3(0.3f, 1.0f, -0.2f));
    model = glm::scale(model, glm::vec3(-1.5f, 0.7f, 2.0f));
    model[3] = glm::vec4(10.0f, -4.0f, 2.5f, 1.0f);
    expectSameFraming(oneInstance(mesh, 9, model), orbitBasis(75.0, -10.0));
}

TEST(MorphFramingTest, animatedModelsAndInstancesSharingAMesh) {
    const MorphMesh big = sheet(60, 3, 0.05f);
    const MorphMesh small = cloud(100, 2, 3);  // below the boxed size: morphed whole
    Sequence sequence;
    sequence.instances = {&big, &small, &big};
    for (size_t f = 0; f < 8; ++f) {
        MorphFrame frame;
        for (size_t i = 0; i < 3; ++i) {
            frame.weights.push_back(frameWeights(sequence.instances[i]->targetCount(), f, i));
        }
        // Instance 0 keeps two models (boxed per model); instance 2 moves every frame (more
        // models than are boxed); the small one is still.
        const float angle = f % 2 == 0 ? 0.0f : 0.4f;
        frame.models.push_back(glm::rotate(glm::mat4(1.0f), angle, glm::vec3(0.0f, 1.0f, 0.0f)));
        frame.models.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.5f, 0.0f)));
        frame.models.push_back(
            glm::translate(glm::mat4(1.0f), glm::vec3(0.3f * static_cast<float>(f), 0.0f, -2.0f)));
        sequence.frames.push_back(std::move(frame));
    }
    expectSameFraming(sequence, lookAtBasis({4.0, 3.0, 5.0}, {0.0, 0.5, 0.0}));
}

TEST(MorphFramingTest, oneFrameIsAStill) {
    const MorphMesh mesh = sheet(90, 2, 0.1f);
    const MorphFramingStats stats =
        expectSameFraming(oneInstance(mesh, 1, glm::mat4(1.0f)), orbitBasis(30.0, 20.0));
    EXPECT_EQ(stats.vertexFrames, uint64_t{90 * 90});
}

}  // namespace
}  // namespace morph
