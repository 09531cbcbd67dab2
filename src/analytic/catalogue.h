// Closed-form configuration factors from the heat-transfer literature, used as test oracles for the
// exact kernels. Sources: J. R. Howell, "A Catalog of Radiation Heat Transfer Configuration Factors"
// (thermalradiation.net; case numbers B-n, C-n below) and Siegel & Howell, "Thermal Radiation Heat
// Transfer"; formulas as collected and checked in research/reference.md section 1.
//
// Convention: heat-transfer form factor F from surface 1 to surface 2,
//   F12 = 1/A1 ∫A1 ∫A2 cosθ1 cosθ2 / (π r²) dA2 dA1   (point case: no 1/A1 and no outer integral),
// both surfaces facing each other, nothing in between. Lengths in any consistent unit.
//
// Precision: every formula is evaluated in __float128 (~34 digits) and rounded once to double, after
// rearranging the textbook forms to remove the avoidable cancellation (see catalogue.cpp). "Full
// precision" below means within about 1 ulp of the exact value of the double arguments; the ranges
// quoted were measured against 90-digit evaluations of the textbook formulas (mpmath) on grids and
// random cases. Where the alternating superposition sums still cancel, the comment gives the range
// in which the result stays within 1e-14 relative; outside it the functions still return a value,
// with a relative error that grows as stated, and do not throw.
//
// Invalid arguments (NaN or infinite values, negative or zero lengths where a positive one is needed,
// empty intervals) throw std::invalid_argument with the function, the argument and its value.
#pragma once

namespace ff::catalogue {

// Howell C-11: two identical, parallel, directly opposed a × b rectangles at distance c.
// a, b, c > 0. Full precision for any ratios (no term of the rearranged bracket cancels; measured
// for a/c, b/c in [1e-8, 1e6]).
double parallelAlignedRectangles(double a, double b, double c);

// Howell C-13 (Ehlert & Smith; Gross, Spindler & Hahne): parallel rectangles with parallel edges.
// Surface 1 = [x1,x2] × [y1,y2] in the plane z = 0, normal +z; surface 2 = [xi1,xi2] × [eta1,eta2] in
// the plane z = c, normal −z. x1 < x2, y1 < y2, xi1 < xi2, eta1 < eta2, c > 0. Returns F12.
// The 16-term superposition is evaluated in whichever of four exact forms cancels least. Full
// precision (measured ≤ 1.1e-16) while every corner offset |x_i − ξ_k|, |y_j − η_l| is at most 1e4
// times the smallest side, for any c from 1e-6 to 1e3 times the sides; past that, nearly coplanar
// pairs (c ≪ sides) far apart along one axis lose digits: ~1e-13 at 1e5, ~3e-10 at 1e6.
double parallelRectangles(double x1, double x2, double y1, double y2, double xi1, double xi2, double eta1,
                          double eta2, double c);

// Howell C-14: perpendicular rectangles with a common edge of length l at 90°. Surface 1 is w × l,
// surface 2 is h × l (w, h measured away from the common edge). w, h, l > 0. Returns F12.
// Full precision (measured for w/l, h/l in [1e-9, 1e6]).
double perpendicularSharedEdge(double w, double h, double l);

// Perpendicular rectangles in general position (research/reference.md 1.4, derived from the
// Lambert integrand; same form as the "perp" routine of Schwarz 2012). The common line of the two
// planes is the x axis. Surface 1 lies in z = 0 with x ∈ [x1,x2], y ∈ [y1,y2], 0 ≤ y1 < y2, normal +z;
// surface 2 lies in y = 0 with x ∈ [xi1,xi2], z ∈ [eta1,eta2], 0 ≤ eta1 < eta2, normal +y.
// x1 < x2, xi1 < xi2. Shared or partly shared edges (y1 = eta1 = 0) are allowed. Returns F12.
// Full precision (measured ≤ 1.6e-16) while the offsets along the line and the distances from it are at
// most 1e5 times the smallest side; past that, thin strips far from the line and from each other
// lose digits (2e-11 at 1e6, 1e-3 at 1e7).
double perpendicularRectangles(double x1, double x2, double y1, double y2, double xi1, double xi2,
                               double eta1, double eta2);

// Howell B-3: differential area to a parallel a × b rectangle at distance c, with one corner of the
// rectangle on the element's normal. a, b ≥ 0 (0 gives 0), c > 0. Full precision.
double pointToParallelRectangleCorner(double a, double b, double c);

// Differential area at the origin, normal +z, to the rectangle [x1,x2] × [y1,y2] in the plane z = c
// (facing the element): superposition of four signed B-3 corners, rearranged so that small or
// nearly coplanar rectangles far off the axis do not cancel. x1 < x2, y1 < y2, c > 0. Full precision
// (measured for offsets up to 1e4 of the sides, 1e-4 side ratios, c from 1e-6 to 1e3).
double pointToParallelRectangle(double x1, double x2, double y1, double y2, double c);

// Differential area to a perpendicular rectangle with a corner at the foot of the perpendicular
// (research/reference.md 1.7; Siegel & Howell). Element at the origin, normal +z; the rectangle lies
// in the plane y = c, facing the element (normal −y), and spans z ∈ [0,a] and x ∈ [0,b]:
// a is the extent ALONG the element's normal, b the edge lying in the element's plane (swapping
// them is the classic mistake: 2 × 1 at c = 1 gives 0.0687, not 0.0951). a, b ≥ 0, c > 0.
// Full precision (the textbook form's O((a/c)²) cancellation is rearranged away).
double pointToPerpendicularRectangleCorner(double a, double b, double c);

// Differential area at the origin, normal +z, to the rectangle in the plane y = c (facing the
// element, normal −y) spanning x ∈ [x1,x2], z ∈ [z1,z2]: superposition of 1.7 corners.
// x1 < x2, 0 ≤ z1 < z2, c > 0. Full precision (measured for offsets up to 1e4 of the sides,
// 1e-4 side ratios, c from 1e-6 to 1e3).
double pointToPerpendicularRectangle(double x1, double x2, double z1, double z2, double c);

// Howell C-41: coaxial parallel disks, disk 1 radius r1 → disk 2 radius r2, distance h.
// r1, r2, h > 0. Written without cancellation (catalogue.cpp): full precision for any ratios.
// (Evaluated in double, the textbook ½[X − √(X² − 4q)] loses ~4 digits at r1 = 0.2, r2 = 10, h = 1.)
double coaxialDisks(double r1, double r2, double h);

// Howell B-13: differential area on the axis of a parallel disk of radius r at distance h, facing it:
// r² / (r² + h²). r ≥ 0, h > 0.
double pointToCoaxialDisk(double r, double h);

// Differential area on the axis of a regular n-gon (circumradius r) at distance h, facing it.
// Lambert's edge sum with all n edges equal: F = n/(2π) · γ · m / √(m² + h²), m = r cos(π/n),
// γ = the angle one edge subtends at the element. n ≥ 3, r ≥ 0, h > 0. Full precision.
// Tends to pointToCoaxialDisk(r, h) as n → ∞, with error O(1/n²).
double pointToRegularPolygonOnAxis(int n, double r, double h);

// Howell C-16: two rectangles with a common edge of length l and included angle phiDegrees between
// them. Surface 1 is a × l, surface 2 is b × l (a, b measured away from the common edge), each facing
// the other. 0 < phiDegrees < 180 (90 is C-14), a, b, l > 0. Returns F12.
// Evaluated from the double contour integral (research/reference.md 3.1), not from Howell's printed
// closed form (which was not at hand to check against): the edge pairs along the common edge are in
// closed form; for the pairs across it the inner integral is closed form and the outer one is done by
// adaptive Gauss-Legendre in quad precision. Checked against the C-16 table value (Φ = 120°), C-14
// (Φ = 90°) and the 2-D limit. Full precision (measured for phiDegrees in [0.01, 179.99] and
// a/l, b/l in [1e-4, 1e4]); a few milliseconds per call.
double hingedRectangles(double phiDegrees, double a, double b, double l);

}  // namespace ff::catalogue
