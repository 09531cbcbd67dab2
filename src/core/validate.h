// Validation of one planar patch before anything integrates over it. Every check is relative to the
// polygon's own size (its diameter: the largest distance between two vertices), so a scene means the
// same thing in millimetres or kilometres.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "core/vec.h"

namespace ff {

// Relative tolerances, as multiples of the polygon's diameter d.
inline constexpr double kCoincidentTolerance = 1e-9;  // vertices, or non-adjacent edges, closer than this·d
inline constexpr double kZeroAreaTolerance = 1e-12;   // area <= this·d² is zero
inline constexpr double kPlanarityTolerance = 1e-6;   // a vertex farther than this·d from the plane

// Throws InputError(source, line, message) for the first problem found, checked in this order:
//   fewer than 3 vertices; a NaN or infinite coordinate; a repeated vertex (two vertices within
//   kCoincidentTolerance·d); zero area; non-planar (a vertex more than kPlanarityTolerance·d from the
//   plane through the vertices' mean with Newell's normal); self-intersecting (two non-adjacent
//   edges that cross or come within kCoincidentTolerance·d, or two adjacent edges that fold back onto
//   each other), tested in 2-D in the polygon's plane. Concave simple polygons are valid, and so are
//   collinear consecutive edges (a vertex in the middle of a straight side).
// Vertex numbers in messages are 1-based positions in the polygon (the order of an OBJ `f` line).
// O(n²) in the vertex count.
void validatePolygon(std::span<const Vec3> vertices, const std::string& source, int line);

// How far a polygon is from planar: the largest distance of a vertex (0-based `vertex`) from the plane
// through the vertices' mean with Newell's normal, and the polygon's diameter. distance is 0 for a
// polygon whose Newell area vanishes (validatePolygon names that problem).
struct Planarity {
    double distance = 0.0;
    size_t vertex = 0;
    double diameter = 0.0;
    bool planar() const { return distance <= kPlanarityTolerance * diameter; }
};
Planarity measurePlanarity(std::span<const Vec3> vertices);

// The vertices projected onto that plane (a least-squares plane for a slightly warped polygon: its
// projected area is the Newell area, and each vertex moves by its distance from the plane).
std::vector<Vec3> projectOntoBestFitPlane(std::span<const Vec3> vertices);

// For a polygon that passed validatePolygon: the 0-based index of the first vertex whose interior
// angle exceeds 180 degrees (sine of the turn below -kCoincidentTolerance: a straight angle, a vertex
// in the middle of a side, counts as convex), or -1 when the polygon is convex. View3D (io/vs3_reader.h)
// accepts only convex quadrilaterals.
int findReflexVertex(std::span<const Vec3> vertices);

}  // namespace ff
