// Form factor between two polygons, unoccluded.
//
// The exact method evaluates the double contour integral (Stokes twice; Sparrow 1963; the edge-pair
// sum of Schröder & Hanrahan, SIGGRAPH 1993):
//   A_i F_ij = 1/(2π) Σ_{e∈∂i} Σ_{f∈∂j} (d_e·d_f) ∫_0^{L_e}∫_0^{L_f} ln|x_e(s) - x_f(t)| dt ds
// after clipping i to the front of j's plane and j to the front of i's plane. Each edge pair is
// integrated in closed form where the pair is elementary:
//   - perpendicular edges contribute nothing;
//   - parallel edges (shared, collinear, overlapping or offset) through the second antiderivative
//     K(z) of ln(z² + h²) — this is what makes shared edges exact, with no epsilon shift;
//   - coplanar non-parallel edges (shared vertices, T-junctions, edges of hinged patches) by splitting
//     the parameter rectangle at the lines' intersection into triangles on which the integrand
//     separates (2 ln σ + ln q(λ)), again closed form;
//   - skew edges (never touching) by adaptive Gauss–Kronrod (7/15) over s of the closed-form inner
//     integral Φ (Mitalas & Stephenson), to 1e-15 of L_e L_f. This replaces Schröder & Hanrahan's
//     dilogarithm part: the integrand is analytic there because skew segments keep a positive distance.
// Far apart (gap >= kFarGap radii of the smaller polygon) the contour sum cancels like ε (D/L)², so the
// pair is integrated instead as a Gauss rule over the smaller polygon of the exact point-to-polygon
// factor, with the order chosen from the separation for a 1e-16 relative quadrature error.
// Both branches run in coordinates centred on the pair and scaled by its size, so translation and
// uniform scale change nothing but rounding.
#pragma once
#include <span>

#include "core/quadrature.h"
#include "core/vec.h"

namespace ff {

// A_i F_ij (= A_j F_ji) for polygons counter-clockwise about their unit normals. Symmetric to the last
// bit: exactAreaFormFactor(i, j) == exactAreaFormFactor(j, i).
double exactAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI,
                           std::span<const Vec3> polygonJ, const Vec3& normalJ);

// As exactAreaFormFactor, but content with a rounding error up to `absoluteTolerance` (A_i F_ij units)
// where 1e-13 relative would need extended precision (grazing creases: binary128 costs milliseconds a
// pair); `roundingBound` gets the estimate of the rounding error of the value returned when that
// allowance was used, else 0. Symmetric to the bit as exactAreaFormFactor.
double exactAreaFormFactorWithin(std::span<const Vec3> polygonI, const Vec3& normalI,
                                 std::span<const Vec3> polygonJ, const Vec3& normalJ, double absoluteTolerance,
                                 double& roundingBound);

// A_i F_ij by a Gauss rule of `order` points per direction over i of the exact point-to-polygon factor
// to j (the "contour" method: one area integral, the inner one analytic).
double contourAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI,
                             std::span<const Vec3> polygonJ, const Vec3& normalJ, int order);

// A_i F_ij by Gauss rules of `order` points per direction over both polygons of the point-to-point
// kernel (the numeric-integration baseline).
double quadratureAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI,
                                std::span<const Vec3> polygonJ, const Vec3& normalJ, int order);
// Σ_a Σ_b w_a w_b (n_i·r)(-n_j·r) / (π |r|⁴), r = b - a, over the samples of i and j: the
// point-to-point kernel's double quadrature (pairs of coincident nodes, or with a node behind the
// other's plane, add nothing).
double kernelQuadrature(std::span<const AreaSample> samplesI, const Vec3& normalI, std::span<const AreaSample> samplesJ,
                        const Vec3& normalJ);
// The same with `orderI` points per direction over i and `orderJ` over j.
double quadratureAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI, int orderI,
                                std::span<const Vec3> polygonJ, const Vec3& normalJ, int orderJ);

// (1/2π) Σ_e Σ_f (d_e·d_f) ∫∫ ln r over the boundaries: equals A_i F_ij when every point of i sees all
// of j (the caller clips).
double doubleContourIntegral(std::span<const Vec3> polygonI, std::span<const Vec3> polygonJ);
// The same, accepting the first precision whose rounding estimate is within 1e-13 relative or within
// `absoluteTolerance`; `roundingBound` gets that estimate when the absolute one decided, else 0.
double doubleContourIntegral(std::span<const Vec3> polygonI, std::span<const Vec3> polygonJ,
                             double absoluteTolerance, double& roundingBound);

// Separation (in radii of the smaller polygon) from which exactAreaFormFactor uses the area rule.
inline constexpr double kFarGap = 4.0;

namespace detail {
// kernelQuadrature's two paths, whichever this CPU takes: two lanes (SSE2, everywhere) and four (AVX2;
// false where the CPU lacks it). For the tests, which hold them to the same bits.
double kernelQuadratureTwoLanes(std::span<const AreaSample> samplesI, const Vec3& normalI,
                                std::span<const AreaSample> samplesJ, const Vec3& normalJ);
bool kernelQuadratureFourLanes(std::span<const AreaSample> samplesI, const Vec3& normalI,
                               std::span<const AreaSample> samplesJ, const Vec3& normalJ, double& value);
}  // namespace detail

}  // namespace ff
