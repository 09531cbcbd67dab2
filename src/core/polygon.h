// Planar polygons: vertices counter-clockwise seen from the front (the side the normal points to).
// Lengths in scene units (metres by convention); every routine is double precision.
#pragma once
#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "core/vec.h"

namespace ff {

// Newell's area vector: direction = front normal, length = area. Exact for planar polygons,
// convex or concave, and the least-squares normal for slightly non-planar ones.
Vec3 areaVector(std::span<const Vec3> polygon);

// Area centroid (not the vertex average). Computed relative to the first vertex to keep digits.
Vec3 polygonCentroid(std::span<const Vec3> polygon);

// Vertex average and the largest distance from it to a vertex: a cheap bounding sphere.
struct BoundingSphere {
    Vec3 centre;
    double radius;
};
BoundingSphere vertexBoundingSphere(std::span<const Vec3> polygon);

// Largest distance from `centre` to a vertex: a bounding sphere for the polygon.
double boundingRadius(std::span<const Vec3> polygon, const Vec3& centre);

// Sutherland–Hodgman against one plane: keeps the part with dot(normal, x - point) >= 0.
// Vertices within `tolerance` (absolute, scene units) of the plane count as on it. For a concave
// polygon that crosses the plane several times the result is one chain with doubled edges along
// the plane; contour and area integrals over it are still exact (the doubled edges cancel).
// Returns an empty vector when nothing (of positive area) is left.
std::vector<Vec3> clipToHalfSpace(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal,
                                  double tolerance = 0.0);
// The same into `out` (emptied first; its capacity reused), for callers that clip per pair.
void clipToHalfSpace(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal, double tolerance,
                     std::vector<Vec3>& out);

// Triangles (indices into the polygon) covering a simple planar polygon, convex or concave, counter-
// clockwise about `normal`: ear clipping in the polygon's plane (a fan when the polygon is convex).
std::vector<std::array<int, 3>> triangulatePolygon(std::span<const Vec3> polygon, const Vec3& normal);

// Absolute distance below which a vertex of one polygon counts as lying on the other's plane: 1e-13 of
// the larger polygon's radius, or 64 units of roundoff of the largest coordinate, whichever is larger
// (coordinates far from the origin carry absolute rounding noise that no relative test can see).
double planeTolerance(std::span<const Vec3> a, double radiusA, std::span<const Vec3> b, double radiusB);
// The same from each polygon's largest |coordinate| (largestCoordinate), for callers that keep it.
double planeTolerance(double radiusA, double coordinateA, double radiusB, double coordinateB);
double largestCoordinate(std::span<const Vec3> polygon);

// Distance from p to the closest point of the (filled) planar polygon with unit front normal `normal`.
double pointPolygonDistance(const Vec3& p, std::span<const Vec3> polygon, const Vec3& normal);

// Distance from p to the segment a-b.
double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b);

// A plane with the convex hull of two polygons on the side dot(normal, x) <= offset (normal unit).
struct SupportPlane {
    Vec3 normal;
    double offset;
};
// The supporting planes of conv(edges ∪ other) through an edge of `edges` and a vertex of `other` (the
// hull's side faces, in general position): those with every vertex of both polygons on one side, to
// `margin` (absolute). Appended to out. Each contains the hull, so what lies wholly beyond one of them
// (by more than a margin) meets no segment between the two polygons.
void addSupportingPlanes(std::span<const Vec3> edges, std::span<const Vec3> other, double margin,
                         std::vector<SupportPlane>& out);

// Distance between the segments a0-a1 and b0-b1.
double segmentSegmentDistance(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1);

// Distance between two (filled) planar polygons with unit front normals: 0 when they touch or cross.
// Attained on an edge of one of them, so: the smallest distance from an edge of either to the other
// polygon (0 where the edge passes through it). O(m·n).
double polygonDistance(std::span<const Vec3> a, const Vec3& normalA, std::span<const Vec3> b, const Vec3& normalB);

// A receiving point closer than this to a polygon lies on it: kOnPolygonTolerance of the polygon's
// extent (its largest distance from its first vertex, between half the diameter and the diameter), or
// 64 units of roundoff of its largest coordinate, whichever is larger (a point typed or computed on an
// edge carries that much noise). Small enough that a point 1e-3 in front of a rectangle 3e6 wide is
// not on it. See pointToPolygonFormFactor for what a point on a polygon's edge receives.
inline constexpr double kOnPolygonTolerance = 1e-12;
double onPolygonTolerance(std::span<const Vec3> polygon);

// Whether polygon v turns the same way about `normal` at every vertex (no reflex corner), up to
// `tolerance` (length² units).
bool isConvexPolygon(std::span<const Vec3> v, const Vec3& normal, double tolerance);

// The convex hull of `pts` by their first two coordinates (the others ride along: an index, say),
// counter-clockwise, points on its edges left out (Andrew's monotone chain), into `hull`. Sorts `pts`.
template <size_t N>
void convexHull2D(std::vector<std::array<double, N>>& pts, std::vector<std::array<double, N>>& hull) {
    static_assert(N >= 2);
    hull.clear();
    if (pts.empty()) return;
    std::sort(pts.begin(), pts.end());
    auto turn = [](const std::array<double, N>& o, const std::array<double, N>& a, const std::array<double, N>& b) {
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    for (int pass = 0; pass < 2; ++pass) {
        const size_t start = hull.size();
        for (size_t k = 0; k < pts.size(); ++k) {
            const std::array<double, N>& p = pass == 0 ? pts[k] : pts[pts.size() - 1 - k];
            while (hull.size() >= start + 2 && turn(hull[hull.size() - 2], hull.back(), p) <= 0.0) hull.pop_back();
            hull.push_back(p);
        }
        hull.pop_back();  // the last point of each chain starts the other
    }
}

}  // namespace ff
