// Gauss–Legendre rules and area quadrature over planar polygons.
#pragma once
#include <span>
#include <vector>

#include "core/vec.h"

namespace ff {

// n-point Gauss–Legendre rule on [-1, 1] (exact for polynomials of degree 2n-1). 1 <= n <= 256.
struct GaussRule {
    std::vector<double> nodes;
    std::vector<double> weights;
};
const GaussRule& gaussLegendre(int n);

struct AreaSample {
    Vec3 point;     // on the polygon
    double weight;  // area weight (scene units squared); the weights sum to the polygon's area
};

// Four vertices turning left at every corner about `normal` (polygonQuadrature's bilinear case).
bool isConvexQuad(std::span<const Vec3> polygon, const Vec3& normal);

// Product Gauss rule of `order` points per direction over a planar polygon (counter-clockwise about
// `normal`). A convex quadrilateral uses the bilinear map of the quad itself; anything else is a fan of
// triangles from vertex 0, each through the collapsed (Duffy) square, with signed weights so that concave
// polygons and the doubled-edge chains of clipToHalfSpace integrate exactly. Appends to `out`.
void polygonQuadrature(std::span<const Vec3> polygon, const Vec3& normal, int order,
                       std::vector<AreaSample>& out);

// Midpoint rule of `order` × `order` cells with every point inside the polygon and every weight positive
// (polygonQuadrature's fans put points outside concave polygons): a convex quadrilateral through its
// bilinear map, anything else through each triangle of triangulatePolygon (core/polygon.h) on the
// collapsed square, so order² points for triangles and convex quads, (m - 2)·order² for other m-gons.
// The weights sum to the area. Appends to `out`. Used where the integrand is discontinuous (visibility),
// which no Gauss rule integrates faster.
void polygonMidpointSamples(std::span<const Vec3> polygon, const Vec3& normal, int order,
                            std::vector<AreaSample>& out);

// Product Gauss rule of `order` points per direction over the parallelogram with corner `origin` and
// edges e1, e2 (its affine map: the same points and weights as polygonQuadrature's on it, without the
// convexity test or a Jacobian per point). Appends to `out`.
void parallelogramQuadrature(const Vec3& origin, const Vec3& e1, const Vec3& e2, int order,
                             std::vector<AreaSample>& out);

// ∫ f over the polygon with polygonQuadrature's rule: Σ weight · f(point).
template <class F>
double integrateOverPolygon(std::span<const Vec3> polygon, const Vec3& normal, int order, F&& f) {
    thread_local std::vector<AreaSample> samples;
    samples.clear();
    polygonQuadrature(polygon, normal, order, samples);
    double sum = 0.0;
    for (const AreaSample& s : samples) sum += s.weight * f(s.point);
    return sum;
}

}  // namespace ff
