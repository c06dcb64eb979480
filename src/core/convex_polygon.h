// Convex polygons in the plane, in double: hulls, inner polygons with few edges, and a grid that
// answers "is this point, or this box's image, inside" in a few operations. For the framing of
// morphed animations (core/morph_framing.h); Vulkan-free like the rest of core.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace morph {

using Polygon = std::vector<glm::dvec2>;  // convex, counter-clockwise

// Andrew's monotone chain over points[order[i]]: in `hull`, the indices of the hull's vertices,
// counter-clockwise, collinear and repeated points dropped; fewer than three vertices (no
// interior) give none. `order` is sorted in place; both keep their storage for the next call.
void hullIndices(const std::vector<glm::dvec2>& points, std::vector<uint32_t>& order,
                 std::vector<uint32_t>& hull);
Polygon convexHull(const Polygon& points);

// `count` unit vectors at equal angles, the first along +x.
std::vector<glm::dvec2> evenDirections(int count);

// The polygon's vertices extreme along `directions` (in polygon order), less any closer than
// 2^-12 of its largest coordinate to the one kept before it: a convex polygon inside `polygon`
// with at most that many vertices, whose every edge is long enough that its line, computed in
// double, is accurate to about 2^-40 of the coordinates across the polygon.
Polygon innerPolygon(const Polygon& polygon, const std::vector<glm::dvec2>& directions);

// The edges of a convex polygon as half-planes n . q <= offset (n of unit length, each offset
// lowered by 2^-30 of the polygon's largest coordinate, far above the rounding of this double
// arithmetic), and a grid of kGridCells^2 cells over its bounding box that says, per cell, a
// lower bound of the distance from the cell to the outside (min over edges of offset - n . x,
// which for a convex polygon is the signed distance to its boundary, at the cell's worst corner)
// and which kNearEdges edges come nearest: a test near the boundary checks those edges only,
// since every other edge is at least `farther` away from the cell.
class PolygonGrid {
public:
    static constexpr int kGridCells = 256;
    static constexpr int kNearEdges = 4;

    PolygonGrid() = default;
    // An empty polygon (no interior) gives a grid that holds nothing.
    explicit PolygonGrid(const Polygon& polygon);

    bool valid() const { return !mCells.empty(); }

    // Whether the region q + sum_c [-h_c, h_c] image_c (a box's image, within `radius` of q),
    // grown by `margin`, lies inside the polygon. A point: image and h zero.
    bool holds(const glm::dvec2& q, const std::array<glm::dvec2, 3>& image, const glm::dvec3& h,
               double radius, double margin) const;
    bool holds(const glm::dvec2& q) const { return holds(q, {}, glm::dvec3(0.0), 0.0, 0.0); }

private:
    struct Edge {
        glm::dvec2 normal;
        double offset;
    };
    struct Cell {
        double depth;
        double farther;  // the least distance of an edge not in `near`
        std::array<uint16_t, kNearEdges> near;
        uint16_t nearCount;
    };
    const Cell* cell(const glm::dvec2& q) const;

    std::vector<Edge> mEdges;
    glm::dvec2 mOrigin{0.0};
    glm::dvec2 mCell{1.0};
    std::vector<Cell> mCells;
};

}  // namespace morph
