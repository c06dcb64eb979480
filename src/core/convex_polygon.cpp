#include "core/convex_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace morph {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The margin for the double arithmetic of a polygon's half-planes, relative to its coordinates.
constexpr double kPolygonMargin = 0x1p-30;
// Vertices closer than this (relative) are merged by innerPolygon.
constexpr double kShortEdge = 0x1p-12;

bool lexicographic(const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
}

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double largestCoordinate(const Polygon& polygon) {
    double scale = 0.0;
    for (const glm::dvec2& p : polygon) {
        scale = std::max({scale, std::abs(p.x), std::abs(p.y)});
    }
    return scale;
}

}  // namespace

void hullIndices(const std::vector<glm::dvec2>& points, std::vector<uint32_t>& order,
                 std::vector<uint32_t>& hull) {
    std::sort(order.begin(), order.end(),
              [&](uint32_t a, uint32_t b) { return lexicographic(points[a], points[b]); });
    order.erase(std::unique(order.begin(), order.end(),
                            [&](uint32_t a, uint32_t b) { return points[a] == points[b]; }),
                order.end());
    hull.clear();
    if (order.size() < 3) {
        return;
    }
    hull.resize(2 * order.size());
    size_t k = 0;
    for (size_t i = 0; i < order.size(); ++i) {  // lower chain
        while (k >= 2 && cross(points[hull[k - 2]], points[hull[k - 1]], points[order[i]]) <= 0.0) {
            --k;
        }
        hull[k++] = order[i];
    }
    for (size_t i = order.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
        while (k >= lower &&
               cross(points[hull[k - 2]], points[hull[k - 1]], points[order[i]]) <= 0.0) {
            --k;
        }
        hull[k++] = order[i];
    }
    hull.resize(k - 1);  // the last repeats the first
    if (hull.size() < 3) {
        hull.clear();
    }
}

Polygon convexHull(const Polygon& points) {
    std::vector<uint32_t> order(points.size());
    for (uint32_t i = 0; i < order.size(); ++i) {
        order[i] = i;
    }
    std::vector<uint32_t> indices;
    hullIndices(points, order, indices);
    Polygon hull;
    for (uint32_t i : indices) {
        hull.push_back(points[i]);
    }
    return hull;
}

std::vector<glm::dvec2> evenDirections(int count) {
    std::vector<glm::dvec2> out;
    for (int d = 0; d < count; ++d) {
        const double angle = 2.0 * kPi * d / count;
        out.emplace_back(std::cos(angle), std::sin(angle));
    }
    return out;
}

Polygon innerPolygon(const Polygon& polygon, const std::vector<glm::dvec2>& directions) {
    if (polygon.empty()) {
        return {};
    }
    std::vector<size_t> kept;
    for (const glm::dvec2& direction : directions) {
        size_t best = 0;
        for (size_t i = 1; i < polygon.size(); ++i) {
            if (glm::dot(polygon[i], direction) > glm::dot(polygon[best], direction)) {
                best = i;
            }
        }
        kept.push_back(best);
    }
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    const double shortest = kShortEdge * largestCoordinate(polygon);
    Polygon out;
    for (size_t i : kept) {
        if (out.empty() || glm::length(polygon[i] - out.back()) >= shortest) {
            out.push_back(polygon[i]);
        }
    }
    while (out.size() > 1 && glm::length(out.front() - out.back()) < shortest) {
        out.pop_back();
    }
    return out.size() >= 3 ? out : Polygon{};
}

PolygonGrid::PolygonGrid(const Polygon& polygon) {
    if (polygon.size() < 3) {
        return;
    }
    glm::dvec2 low(std::numeric_limits<double>::infinity());
    glm::dvec2 high(-std::numeric_limits<double>::infinity());
    for (const glm::dvec2& p : polygon) {
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    const double margin = kPolygonMargin * largestCoordinate(polygon);
    for (size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec2 edge = polygon[(i + 1) % polygon.size()] - polygon[i];
        const glm::dvec2 normal = glm::dvec2(edge.y, -edge.x) / glm::length(edge);
        mEdges.push_back({normal, glm::dot(normal, polygon[i]) - margin});
    }
    mOrigin = low;
    mCell = glm::max(high - low, glm::dvec2(1e-300)) / static_cast<double>(kGridCells);
    mCells.resize(size_t{kGridCells} * kGridCells);
    // Each cell is widened by 1 % on every side, so a point that rounding places in a
    // neighbouring cell is still covered by the cell it is looked up in.
    const glm::dvec2 pad = 0.01 * mCell;
    std::vector<std::pair<double, uint16_t>> distances(mEdges.size());
    const size_t near = std::min<size_t>(kNearEdges, mEdges.size());
    for (int y = 0; y < kGridCells; ++y) {
        for (int x = 0; x < kGridCells; ++x) {
            const glm::dvec2 c0 = mOrigin + mCell * glm::dvec2(x, y) - pad;
            const glm::dvec2 c1 = c0 + mCell + 2.0 * pad;
            for (size_t e = 0; e < mEdges.size(); ++e) {
                const Edge& edge = mEdges[e];
                const double reach = std::max(edge.normal.x * c0.x, edge.normal.x * c1.x) +
                                     std::max(edge.normal.y * c0.y, edge.normal.y * c1.y);
                distances[e] = {edge.offset - reach, static_cast<uint16_t>(e)};
            }
            std::partial_sort(distances.begin(), distances.begin() + static_cast<ptrdiff_t>(near),
                              distances.end());
            Cell& cell = mCells[size_t(y) * kGridCells + size_t(x)];
            cell.depth = distances[0].first;
            cell.nearCount = static_cast<uint16_t>(near);
            for (size_t i = 0; i < near; ++i) {
                cell.near[i] = distances[i].second;
            }
            cell.farther = std::numeric_limits<double>::infinity();
            for (size_t i = near; i < distances.size(); ++i) {
                cell.farther = std::min(cell.farther, distances[i].first);
            }
        }
    }
}

const PolygonGrid::Cell* PolygonGrid::cell(const glm::dvec2& q) const {
    const glm::dvec2 at = (q - mOrigin) / mCell;
    if (!(at.x >= 0.0 && at.y >= 0.0 && at.x < kGridCells && at.y < kGridCells)) {
        return nullptr;  // outside the bounding box, so outside the polygon
    }
    return &mCells[size_t(at.y) * kGridCells + size_t(at.x)];
}

bool PolygonGrid::holds(const glm::dvec2& q, const std::array<glm::dvec2, 3>& image,
                        const glm::dvec3& h, double radius, double margin) const {
    const Cell* c = valid() ? cell(q) : nullptr;
    if (c == nullptr) {
        return false;
    }
    if (c->depth >= radius + margin) {
        return true;
    }
    // The support of the box's image along the edge's normal.
    const auto edgeHolds = [&](const Edge& e) {
        const double reach = glm::dot(e.normal, q) + std::abs(glm::dot(e.normal, image[0])) * h.x +
                             std::abs(glm::dot(e.normal, image[1])) * h.y +
                             std::abs(glm::dot(e.normal, image[2])) * h.z;
        return reach + margin <= e.offset;
    };
    if (radius + margin <= c->farther) {
        for (uint16_t i = 0; i < c->nearCount; ++i) {
            if (!edgeHolds(mEdges[c->near[i]])) {
                return false;
            }
        }
        return true;
    }
    return std::all_of(mEdges.begin(), mEdges.end(), edgeHolds);
}

}  // namespace morph
