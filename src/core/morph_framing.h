// The framing points of a morphed animation, found without morphing every vertex of every frame.
//
// A framed camera (core/camera.h) fits every morphed, transformed vertex of every drawn frame,
// and FramingPoints keeps only the points that can decide a fit: the vertices of the convex hulls
// of their (right, forward) and (up, forward) projections, and the extremes of their world
// bounds. A point inside the hull of other points that are kept, and inside their bounds, is none
// of these, so it can be left out without changing the camera. This finds such points in bulk:
//   - anchors: the vertices that are hull vertices (or world extremes) of two frames morphed
//     whole, the first and the middle one; they are morphed at every frame and all kept, and the
//     hulls of all their points, U, lie inside the hull of the sequence;
//   - a k-d tree over each mesh's other vertices, built once, each node a box of its vertices'
//     neutral positions and of their deltas per target: at a frame's weights w, every vertex of
//     the node lies, exactly, in n + sum_k w_k [dlo_k, dhi_k];
//   - per frame, a node whose box maps inside U in both projections and inside the anchors'
//     bounds, at a margin that covers the float rounding of the blend and of the model matrix,
//     is skipped whole; the vertices of the leaves that are not are morphed exactly (bit for bit
//     as blendMorphTargets, then the model matrix in float, as before) and kept unless inside U.
// So the work is O(N K) once (the two frames, the tree) plus, per frame, what lies near the
// silhouette, and the camera is the one fitted on every point of every frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>

#include "core/camera.h"
#include "core/mesh.h"

namespace morph {

// One frame of a sequence as framing sees it: per instance, its weights (index k = target k;
// fewer than K means zero for the rest) and its object -> world matrix.
struct MorphFrame {
    std::vector<std::vector<float>> weights;
    std::vector<glm::mat4> models;
};

// Frame f of the sequence, f in [0, frameCount); called up to three times per frame.
using MorphFrameSource = std::function<MorphFrame(size_t frame)>;

// What the framing cost, for tests and measurements.
struct MorphFramingStats {
    uint64_t vertexFrames = 0;  // vertices times frames of the sequence
    uint64_t morphed = 0;       // vertex-frames morphed exactly, besides the two whole frames
    uint64_t added = 0;         // points handed to FramingPoints
};

// Adds to `points` every morphed, transformed vertex of every frame that can decide a framed
// camera: the camera fitted on `points` afterwards is the one fitted on all of them.
MorphFramingStats addMorphedFramingPoints(FramingPoints& points,
                                          std::span<const MorphMesh* const> instances,
                                          size_t frameCount, const MorphFrameSource& frameAt);

}  // namespace morph
