#include "core/morph_framing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include <glm/geometric.hpp>

#include "core/convex_polygon.h"
#include "core/morph.h"

namespace morph {

namespace {

// The most vertices in a leaf of the tree of boxes tested each frame.
constexpr uint32_t kLeafVertices = 32;
// The frames whose hull vertices are the anchors: the first, then evenly spread. A fixed count, so
// that a longer animation costs only its frames' own work.
constexpr size_t kAnchorFrames = 2;
// Directions along which the anchors' hull keeps its extreme vertices: a circle's chords then
// stay within 0.12 % of its radius.
constexpr int kHullDirections = 64;
// float's unit roundoff.
constexpr double kUnitRoundoff = 0x1p-24;

// The relative error bound of a framing coordinate as computed, against the sum of the absolute
// values of its terms: the float blend (K products and sums), the float model matrix (4 more),
// with more than twice the room.
double roundingFactor(size_t targetCount) {
    return 2.0 * (static_cast<double>(targetCount) + 16.0) * kUnitRoundoff;
}

// The framing coordinates of a world point, computed as FramingPoints::add computes them: the
// (right, forward) and (up, forward) projections.
void project(const ViewBasis& basis, const glm::dvec3& p, glm::dvec2 out[2]) {
    const double c = glm::dot(p, basis.forward);
    out[0] = {glm::dot(p, basis.right), c};
    out[1] = {glm::dot(p, basis.up), c};
}

glm::vec3 transformed(const glm::mat4& model, const glm::vec3& position) {
    return glm::vec3(model * glm::vec4(position, 1.0f));
}

// The anchor points of the sequence. Of them it keeps only those that can decide the framing, the
// vertices of the hulls of their two projections and the extremes of their bounds (a point inside
// the hull of others is none of these, and stays inside as more are added); finish() hands those
// to FramingPoints. A point inside both hulls (U) and inside the bounds is then decided by them.
class AnchorHull {
public:
    // The points and the reduction's scratch have room for what accumulates between two
    // reductions, so that adding allocates nothing (unless the hulls keep more than that).
    explicit AnchorHull(const ViewBasis& basis) : mBasis(basis) {
        mPoints.reserve(2 * kReduceAbove);
        mKeep.reserve(2 * kReduceAbove);
        mProjected[0].reserve(2 * kReduceAbove);
        mProjected[1].reserve(2 * kReduceAbove);
        mOrder.reserve(2 * kReduceAbove);
        mHull.reserve(4 * kReduceAbove);
    }

    void add(const glm::vec3& world) {
        mLow = glm::min(mLow, world);
        mHigh = glm::max(mHigh, world);
        mPoints.push_back(world);
        if (mPoints.size() > mReduced + kReduceAbove) {
            reduce();
        }
    }

    // Called once every anchor is added: adds the kept ones to `points`, returns their count.
    size_t finish(FramingPoints& points) {
        reduce();
        for (const glm::vec3& p : mPoints) {
            points.add(p);
        }
        for (int p = 0; p < 2; ++p) {
            mGrids[p] = PolygonGrid(innerPolygon(mHulls[p], evenDirections(kHullDirections)));
        }
        return mPoints.size();
    }

    bool valid() const { return mGrids[0].valid() && mGrids[1].valid(); }
    const PolygonGrid& grid(int plane) const { return mGrids[plane]; }
    const glm::vec3& low() const { return mLow; }
    const glm::vec3& high() const { return mHigh; }

private:
    static constexpr size_t kReduceAbove = 4096;

    void reduce() {
        const size_t n = mPoints.size();
        if (n == 0) {
            return;
        }
        std::vector<char>& keep = mKeep;
        keep.assign(n, 0);
        std::array<std::vector<glm::dvec2>, 2>& projected = mProjected;
        projected[0].resize(n);
        projected[1].resize(n);
        std::array<size_t, 6> extreme{};
        for (size_t i = 0; i < n; ++i) {
            glm::dvec2 q[2];
            project(mBasis, glm::dvec3(mPoints[i]), q);
            projected[0][i] = q[0];
            projected[1][i] = q[1];
            for (int j = 0; j < 3; ++j) {
                extreme[2 * j] = mPoints[i][j] < mPoints[extreme[2 * j]][j] ? i : extreme[2 * j];
                extreme[2 * j + 1] =
                    mPoints[i][j] > mPoints[extreme[2 * j + 1]][j] ? i : extreme[2 * j + 1];
            }
        }
        for (size_t i : extreme) {
            keep[i] = 1;
        }
        std::vector<uint32_t>& order = mOrder;
        for (int p = 0; p < 2; ++p) {
            order.resize(n);
            for (uint32_t i = 0; i < n; ++i) {
                order[i] = i;
            }
            // Points without an interior in this plane lie on one segment, between two extremes
            // that the bounds' extremes need not include: keep everything then.
            hullIndices(projected[p], order, mHull);
            mHulls[p].clear();
            for (uint32_t i : mHull) {
                keep[i] = 1;
                mHulls[p].push_back(projected[p][i]);
            }
            if (mHull.empty()) {
                std::fill(keep.begin(), keep.end(), char{1});
            }
        }
        size_t kept = 0;
        for (size_t i = 0; i < n; ++i) {
            if (keep[i] != 0) {
                mPoints[kept++] = mPoints[i];
            }
        }
        mPoints.resize(kept);
        mReduced = kept;
    }

    ViewBasis mBasis;
    std::vector<glm::vec3> mPoints;
    size_t mReduced = 0;
    std::vector<char> mKeep;
    std::array<std::vector<glm::dvec2>, 2> mProjected;
    std::vector<uint32_t> mOrder;
    std::vector<uint32_t> mHull;
    std::array<Polygon, 2> mHulls;
    std::array<PolygonGrid, 2> mGrids;
    glm::vec3 mLow{std::numeric_limits<float>::infinity()};
    glm::vec3 mHigh{-std::numeric_limits<float>::infinity()};
};

// The vertices whose world points `world` are vertices of the hulls of the framing projections,
// or extreme along a world axis. A linear pass first leaves out the points strictly inside the
// polygon of the extremes along kFilterDirections directions (Akl and Toussaint's heuristic), so
// that only the few near the outline are sorted.
void appendHullVertices(const std::vector<glm::vec3>& world, const ViewBasis& basis,
                        std::vector<uint32_t>& out) {
    constexpr int kFilterDirections = 16;
    constexpr int kValues = 6 + 2 * kFilterDirections;
    const uint32_t n = static_cast<uint32_t>(world.size());
    if (n == 0) {
        return;
    }
    const std::vector<glm::dvec2> filter = evenDirections(kFilterDirections);
    std::array<uint32_t, kValues> best{};
    std::array<double, kValues> bestValue;
    bestValue.fill(-std::numeric_limits<double>::infinity());
    for (uint32_t v = 0; v < n; ++v) {
        glm::dvec2 q[2];
        project(basis, glm::dvec3(world[v]), q);
        double values[kValues];
        for (int j = 0; j < 3; ++j) {
            values[2 * j] = world[v][j];
            values[2 * j + 1] = -world[v][j];
        }
        for (int d = 0; d < kFilterDirections; ++d) {
            values[6 + d] = glm::dot(q[0], filter[d]);
            values[6 + kFilterDirections + d] = glm::dot(q[1], filter[d]);
        }
        for (int d = 0; d < kValues; ++d) {
            if (values[d] > bestValue[d]) {
                bestValue[d] = values[d];
                best[d] = v;
            }
        }
    }
    out.insert(out.end(), best.begin(), best.end());
    std::array<Polygon, 2> inner;
    for (int p = 0; p < 2; ++p) {
        for (int d = 0; d < kFilterDirections; ++d) {
            glm::dvec2 q[2];
            project(basis, glm::dvec3(world[best[6 + kFilterDirections * p + d]]), q);
            inner[p].push_back(q[p]);
        }
        inner[p] = convexHull(inner[p]);
    }
    std::array<std::vector<glm::dvec2>, 2> kept;
    std::array<std::vector<uint32_t>, 2> keptVertex;
    for (uint32_t v = 0; v < n; ++v) {
        glm::dvec2 q[2];
        project(basis, glm::dvec3(world[v]), q);
        for (int p = 0; p < 2; ++p) {
            bool strictlyInside = !inner[p].empty();
            for (size_t e = 0; e < inner[p].size() && strictlyInside; ++e) {
                const glm::dvec2 a = inner[p][e];
                const glm::dvec2 b = inner[p][(e + 1) % inner[p].size()];
                strictlyInside = (b.x - a.x) * (q[p].y - a.y) - (b.y - a.y) * (q[p].x - a.x) > 0.0;
            }
            if (!strictlyInside) {
                kept[p].push_back(q[p]);
                keptVertex[p].push_back(v);
            }
        }
    }
    std::vector<uint32_t> order;
    std::vector<uint32_t> hull;
    for (int p = 0; p < 2; ++p) {
        order.resize(kept[p].size());
        for (uint32_t i = 0; i < order.size(); ++i) {
            order[i] = i;
        }
        hullIndices(kept[p], order, hull);
        for (uint32_t i : hull) {
            out.push_back(keptVertex[p][i]);
        }
    }
}

// A binary k-d tree over an instance's vertices (anchors left out), in preorder. Each node holds
// a box of its vertices' neutral positions and, per target, of their position deltas: at
// weights w it holds each one's exact morphed position in
//     [nlo + sum_k min(w_k dlo_k, w_k dhi_k), nhi + sum_k max(w_k dlo_k, w_k dhi_k)].
// A node splits its vertices at the median of the longest side of their neutral box, down to
// leaves of at most kLeafVertices, whose vertices are sorted by index.
struct VertexTree {
    struct Node {
        uint32_t first;  // into `vertices`
        uint32_t count;
        uint32_t end;  // the preorder index after this node's subtree
        glm::vec3 neutralLow;
        glm::vec3 neutralHigh;
    };
    std::vector<uint32_t> vertices;
    std::vector<Node> nodes;
    std::vector<glm::vec3> deltaRanges;  // per node, per target: low, high
    uint32_t targets = 0;

    const glm::vec3* deltasOf(size_t node) const {
        return deltaRanges.data() + node * 2 * size_t{targets};
    }
};

// Builds the subtree of items[first, first + count), each a vertex and its neutral position.
struct TreeItem {
    glm::vec3 position;
    uint32_t vertex;
};

void buildNode(const MorphMesh& mesh, VertexTree& tree, std::vector<TreeItem>& items,
               uint32_t first, uint32_t count) {
    const size_t index = tree.nodes.size();
    tree.nodes.push_back({first, count, 0, glm::vec3(0.0f), glm::vec3(0.0f)});
    const size_t ranges = 2 * size_t{tree.targets};
    tree.deltaRanges.resize(tree.deltaRanges.size() + ranges);
    TreeItem* begin = items.data() + first;
    TreeItem* end = begin + count;
    glm::vec3 low(std::numeric_limits<float>::infinity());
    glm::vec3 high = -low;
    for (const TreeItem* item = begin; item != end; ++item) {
        low = glm::min(low, item->position);
        high = glm::max(high, item->position);
    }
    if (count <= kLeafVertices) {
        std::sort(begin, end,
                  [](const TreeItem& a, const TreeItem& b) { return a.vertex < b.vertex; });
        glm::vec3* deltas = tree.deltaRanges.data() + index * ranges;
        for (uint32_t k = 0; k < tree.targets; ++k) {
            const MorphTarget& target = mesh.targets[k];
            glm::vec3 dlo(std::numeric_limits<float>::infinity());
            glm::vec3 dhi = -dlo;
            for (const TreeItem* item = begin; item != end; ++item) {
                const glm::vec3 d = target.sparse ? target.deltaAt(item->vertex).position
                                                  : target.deltas[item->vertex].position;
                dlo = glm::min(dlo, d);
                dhi = glm::max(dhi, d);
            }
            deltas[2 * k] = dlo;
            deltas[2 * k + 1] = dhi;
        }
        for (uint32_t i = 0; i < count; ++i) {
            tree.vertices[first + i] = begin[i].vertex;
        }
    } else {
        const glm::vec3 extent = high - low;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                         : extent.y >= extent.z                       ? 1
                                                                      : 2;
        const uint32_t half = count / 2;
        std::nth_element(begin, begin + half, end, [axis](const TreeItem& a, const TreeItem& b) {
            return a.position[axis] < b.position[axis];
        });
        const size_t left = tree.nodes.size();
        buildNode(mesh, tree, items, first, half);
        const size_t right = tree.nodes.size();
        buildNode(mesh, tree, items, first + half, count - half);
        for (size_t k = 0; k < ranges; ++k) {
            const glm::vec3 a = tree.deltaRanges[left * ranges + k];
            const glm::vec3 b = tree.deltaRanges[right * ranges + k];
            tree.deltaRanges[index * ranges + k] = k % 2 == 0 ? glm::min(a, b) : glm::max(a, b);
        }
    }
    tree.nodes[index].neutralLow = low;
    tree.nodes[index].neutralHigh = high;
    tree.nodes[index].end = static_cast<uint32_t>(tree.nodes.size());
}

VertexTree buildTree(const MorphMesh& mesh, const std::vector<uint32_t>& anchors) {
    VertexTree tree;
    tree.targets = mesh.targetCount();
    std::vector<TreeItem> items;
    items.reserve(mesh.vertexCount());
    size_t anchor = 0;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        if (anchor < anchors.size() && anchors[anchor] == v) {
            ++anchor;
        } else {
            items.push_back({mesh.neutral[v].position, v});
        }
    }
    tree.vertices.resize(items.size());
    if (!items.empty()) {
        const size_t nodes = 4 * items.size() / kLeafVertices + 1;
        tree.nodes.reserve(nodes);
        tree.deltaRanges.reserve(nodes * 2 * size_t{tree.targets});
        buildNode(mesh, tree, items, 0, static_cast<uint32_t>(items.size()));
    }
    return tree;
}

// What one frame of one instance needs to test its boxes: the active targets, the model's linear
// part A and translation t, and per plane the lengths of the images of the object axes.
struct FrameTest {
    std::vector<std::pair<uint32_t, float>> active;  // (target, weight), weight != 0
    glm::dmat3 linear{1.0};
    glm::dvec3 translation{0.0};
    std::array<std::array<glm::dvec2, 3>, 2> axisImage{};  // per plane, the image of each e_c
    std::array<glm::dvec3, 2> axisLength{};                // per plane, the length of each image
    double rho = 0.0;
};

FrameTest frameTest(const MorphMesh& mesh, const std::vector<float>& weights,
                    const glm::mat4& model, const ViewBasis& basis) {
    FrameTest test;
    const size_t count = std::min<size_t>(weights.size(), mesh.targetCount());
    for (size_t k = 0; k < count; ++k) {
        if (weights[k] != 0.0f) {
            test.active.emplace_back(static_cast<uint32_t>(k), weights[k]);
        }
    }
    test.linear = glm::dmat3(glm::mat3(model));
    test.translation = glm::dvec3(model[3]);
    for (int c = 0; c < 3; ++c) {
        glm::dvec2 image[2];
        project(basis, test.linear[c], image);
        for (int p = 0; p < 2; ++p) {
            test.axisImage[p][c] = image[p];
            test.axisLength[p][c] = glm::length(image[p]);
        }
    }
    test.rho = roundingFactor(mesh.targetCount());
    return test;
}

// Whether every vertex of the box, morphed and transformed as computed, lies inside the anchors'
// hulls and bounds at this frame (so none of them can decide the framing).
bool boxInside(const VertexTree& tree, size_t node, const FrameTest& test, const AnchorHull& hull,
               const ViewBasis& basis) {
    glm::dvec3 low(tree.nodes[node].neutralLow);
    glm::dvec3 high(tree.nodes[node].neutralHigh);
    const glm::vec3* deltas = tree.deltasOf(node);
    // Per coordinate, the sum of the absolute values of the blend's terms, which its rounding is
    // relative to.
    glm::dvec3 magnitude = glm::max(glm::abs(low), glm::abs(high));
    for (const auto& [k, w] : test.active) {
        const glm::dvec3 dlo(deltas[2 * k]);
        const glm::dvec3 dhi(deltas[2 * k + 1]);
        const glm::dvec3 a = double(w) * dlo;
        const glm::dvec3 b = double(w) * dhi;
        low += glm::min(a, b);
        high += glm::max(a, b);
        magnitude += glm::max(glm::abs(a), glm::abs(b));
    }
    const glm::dvec3 centre = 0.5 * (low + high);
    const glm::dvec3 half = 0.5 * (high - low);
    const glm::dvec3 world = test.linear * centre + test.translation;
    double error = 0.0;  // bounds the rounding along any unit direction
    for (int j = 0; j < 3; ++j) {
        double reach = 0.0;
        double terms = std::abs(test.translation[j]);
        for (int c = 0; c < 3; ++c) {
            reach += std::abs(test.linear[c][j]) * half[c];
            terms += std::abs(test.linear[c][j]) * magnitude[c];
        }
        const double margin = test.rho * terms;
        error += margin;
        if (!(world[j] + reach + margin <= double(hull.high()[j]) &&
              world[j] - reach - margin >= double(hull.low()[j]))) {
            return false;
        }
    }
    glm::dvec2 q[2];
    project(basis, world, q);
    for (int p = 0; p < 2; ++p) {
        if (!hull.grid(p).holds(q[p], test.axisImage[p], half, glm::dot(test.axisLength[p], half),
                                error)) {
            return false;
        }
    }
    return true;
}

}  // namespace

MorphFramingStats addMorphedFramingPoints(FramingPoints& points,
                                          std::span<const MorphMesh* const> instances,
                                          size_t frameCount, const MorphFrameSource& frameAt) {
    const ViewBasis basis = points.basis();
    MorphFramingStats stats;
    const size_t count = instances.size();
    auto present = [&](const MorphFrame& input, size_t i) {
        return i < input.models.size() && i < input.weights.size();
    };
    std::vector<glm::vec3> morphed;
    auto morphWorld = [&](size_t i, const MorphFrame& input, const std::vector<uint32_t>& list) {
        const std::vector<float>& weights = input.weights[i];
        morphed.resize(list.size());
        blendPositions(*instances[i], weights.data(),
                       std::min<size_t>(weights.size(), instances[i]->targetCount()), list,
                       morphed.data());
        for (glm::vec3& p : morphed) {
            p = transformed(input.models[i], p);
        }
        stats.morphed += list.size();
    };
    // The anchors: the hull vertices of up to kAnchorFrames frames, spread over the sequence,
    // morphed whole. Every point of those frames is then an anchor or inside the anchors' hull.
    const size_t samples = std::min(frameCount, kAnchorFrames);
    auto sampledFrame = [&](size_t s) { return s * frameCount / samples; };
    std::vector<bool> sampled(frameCount, false);
    for (size_t s = 0; s < samples; ++s) {
        sampled[sampledFrame(s)] = true;
    }
    std::vector<std::vector<uint32_t>> anchors(count);
    {
        std::vector<std::vector<uint32_t>> all(count);
        for (size_t i = 0; i < count; ++i) {
            all[i].resize(instances[i]->vertexCount());
            for (uint32_t v = 0; v < all[i].size(); ++v) {
                all[i][v] = v;
            }
        }
        for (size_t s = 0; s < samples; ++s) {
            const size_t f = sampledFrame(s);
            const MorphFrame input = frameAt(f);
            for (size_t i = 0; i < count; ++i) {
                if (present(input, i)) {
                    morphWorld(i, input, all[i]);
                    appendHullVertices(morphed, basis, anchors[i]);
                }
            }
        }
        stats.morphed = 0;
    }
    std::vector<VertexTree> trees(count);
    for (size_t i = 0; i < count; ++i) {
        std::sort(anchors[i].begin(), anchors[i].end());
        anchors[i].erase(std::unique(anchors[i].begin(), anchors[i].end()), anchors[i].end());
        // Built for every animation, sampled frames or not, so that what a frame costs does not
        // depend on how many frames there are.
        if (frameCount > 1) {
            trees[i] = buildTree(*instances[i], anchors[i]);
        }
    }
    // Pass 1: the anchors of every frame.
    AnchorHull hull(basis);
    for (size_t f = 0; f < frameCount; ++f) {
        const MorphFrame input = frameAt(f);
        for (size_t i = 0; i < count; ++i) {
            if (!present(input, i)) {
                continue;
            }
            stats.vertexFrames += instances[i]->vertexCount();
            morphWorld(i, input, anchors[i]);
            for (const glm::vec3& p : morphed) {
                hull.add(p);
            }
        }
    }
    stats.added += hull.finish(points);
    // Pass 2: per frame, the vertices of the boxes that reach outside the anchors, unless each
    // turns out inside them. The buffers are sized once for the largest mesh, so that no frame
    // allocates for them.
    std::vector<uint32_t> outside;
    size_t largest = 0;
    for (const MorphMesh* mesh : instances) {
        largest = std::max<size_t>(largest, mesh->vertexCount());
    }
    outside.reserve(largest);
    morphed.reserve(largest);
    for (size_t f = 0; f < frameCount; ++f) {
        if (sampled[f]) {
            continue;
        }
        const MorphFrame input = frameAt(f);
        for (size_t i = 0; i < count; ++i) {
            if (!present(input, i)) {
                continue;
            }
            const VertexTree& tree = trees[i];
            const FrameTest test =
                frameTest(*instances[i], input.weights[i], input.models[i], basis);
            outside.clear();
            for (size_t node = 0; node < tree.nodes.size();) {
                const VertexTree::Node& n = tree.nodes[node];
                const bool inside = hull.valid() && boxInside(tree, node, test, hull, basis);
                if (!inside && n.count <= kLeafVertices) {
                    outside.insert(outside.end(), tree.vertices.begin() + n.first,
                                   tree.vertices.begin() + n.first + n.count);
                }
                node = inside || n.count <= kLeafVertices ? n.end : node + 1;
            }
            morphWorld(i, input, outside);
            for (const glm::vec3& p : morphed) {
                glm::dvec2 q[2];
                project(basis, glm::dvec3(p), q);
                const bool inside = hull.valid() && glm::all(glm::lessThanEqual(hull.low(), p)) &&
                                    glm::all(glm::lessThanEqual(p, hull.high())) &&
                                    hull.grid(0).holds(q[0]) && hull.grid(1).holds(q[1]);
                if (!inside) {
                    points.add(p);
                    ++stats.added;
                }
            }
        }
    }
    return stats;
}

}  // namespace morph
