// Form factor from a differential area to a polygon, unoccluded.
//
// Lambert (1760) in the contour form of Baum, Rushmeier & Winget (SIGGRAPH 1989):
//   F(dA -> P) = -1/(2π) Σ_k γ_k n·ĉ_k,  c_k = a_k × (v_{k+1} - v_k),  γ_k = atan2(|c_k|, a_k·a_{k+1}),
// a_k = v_k - p, vertices counter-clockwise seen from the polygon's front.
// Differences from the textbook form, each for precision: the edge vector (not a_{k+1}) in the cross
// product, atan2 instead of acos, the polygon first clipped to the receiver's tangent plane, and for a
// polygon more than kFarRatio of its radii away (where the contour sum cancels to ε·D/R) the
// point-to-point kernel integrated by a Gauss rule whose order is chosen from the separation so that
// its error is below 1e-16 relative.
#pragma once
#include <array>
#include <span>

#include "core/polygon.h"
#include "core/vec.h"

namespace ff {

// point, normal (unit): the receiving differential area. polygon: counter-clockwise seen from its
// front, whose unit normal is polygonNormal. Returns 0 when the point is not in front of the polygon.
// A point on the polygon (within onPolygonTolerance of its plane and outline: on an edge, at a vertex)
// gets the limit from the polygon's front side along the receiver's tangent plane: 1/2 at the foot of
// a perpendicular wall, 1/4 at its corner, (1 + cos φ)/2 on the common edge of a hinge of angle φ.
double pointToPolygonFormFactor(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                                const Vec3& polygonNormal);

// pointToPolygonFormFactor from many points to one polygon, with what depends on the polygon alone
// (its on-polygon tolerance, its bounding sphere) found once: the same value, bit for bit, from the
// same arithmetic. The Gauss rules of the adaptive integrator call it m² times a pair.
class PointFactorTarget {
public:
    PointFactorTarget(std::span<const Vec3> polygon, const Vec3& polygonNormal);
    double operator()(const Vec3& point, const Vec3& normal) const;

private:
    std::span<const Vec3> polygon_;
    Vec3 normal_;
    double tolerance_ = 0.0;
    BoundingSphere sphere_{Vec3{0.0}, 0.0};
};

// The contour sum alone: no clipping, no back-face test. The polygon must lie in the receiver's
// upper half-space and face the receiver.
double lambertContour(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon);

// F from the point to the union of polygons `vertices[start[k] .. start[k + 1])` (pieces of one
// polygon: what its shadows leave) as one contour sum in double, where no vertex lies below the
// receiver's tangent plane (a wall's foot on the floor may lie on it) and the point strictly in front of the pieces' plane (normal `polygonNormal`, by
// more than onPolygonTolerance of the pieces' extent) and the sum's rounding is within lambertContour's
// 1e-13 relative; false otherwise (then take pointToPolygonFormFactor piece by piece). Edges shared by
// two pieces cancel, so the pieces' own conditioning does not matter, only the union's.
bool lambertContourSum(const Vec3& point, const Vec3& normal, std::span<const Vec3> vertices,
                       std::span<const uint32_t> start, const Vec3& polygonNormal, double& value);
// The same with the margin in front of the plane given: at least the pieces' onPolygonTolerance (for
// pieces of a polygon P, twice P's bounds every piece's: their extent is within P's diameter, their
// coordinates within P's).
bool lambertContourSum(const Vec3& point, const Vec3& normal, std::span<const Vec3> vertices,
                       std::span<const uint32_t> start, const Vec3& polygonNormal, double margin, double& value);

// F from the point to `whole` less its pieces `vertices[start[k] .. start[k + 1])` (disjoint convex parts
// of it: what shadows hide), as lambertContourSum: false where a vertex is out of place or the
// difference is not within 1e-13 relative (most of `whole` taken away; then sum what is left).
bool lambertContourDifference(const Vec3& point, const Vec3& normal, std::span<const Vec3> whole,
                              std::span<const Vec3> vertices, std::span<const uint32_t> start,
                              const Vec3& polygonNormal, double& value);
// The same with one margin for `whole` and its pieces, as lambertContourSum's.
bool lambertContourDifference(const Vec3& point, const Vec3& normal, std::span<const Vec3> whole,
                              std::span<const Vec3> vertices, std::span<const uint32_t> start,
                              const Vec3& polygonNormal, double margin, double& value);

// The point-to-point kernel cosθ_p cosθ_q / (π r²) integrated over the polygon (clipped to the
// receiver's tangent plane) with a Gauss rule of `order` points per direction.
double pointToPolygonQuadrature(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                                const Vec3& polygonNormal, int order);

// Gauss order per direction that integrates a kernel analytic in a Bernstein ellipse of
// parameter ρ = δ + sqrt(δ² + 1) to ρ^{-2n} <= 1e-17, where δ = gap / radius.
int gaussOrderForSeparation(double gapOverRadius);

// Beyond this distance (in bounding radii of the polygon) the point-to-polygon kernel switches from
// the contour sum to quadrature.
inline constexpr double kFarRatio = 1000.0;

namespace detail {
// The double contour sum's two paths, whichever this CPU takes, as (sum, sum of |terms|): edge by edge
// (everywhere) and four edges at a time (AVX2; false where the CPU lacks it). For the tests, which hold
// them to the same bits.
std::array<double, 2> lambertContourScalar(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon);
bool lambertContourFourLanes(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                             std::array<double, 2>& out);
}  // namespace detail

}  // namespace ff
