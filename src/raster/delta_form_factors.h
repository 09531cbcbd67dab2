// Delta form factors: the weight of each item-buffer pixel, i.e. the form factor from the receiving
// differential area to the part of the scene that the pixel sees.
//
// Cohen & Greenberg (SIGGRAPH 1985) weight a hemicube pixel by the point-to-point kernel at its centre
// times its area; Sillion & Puech (SIGGRAPH 1989) do the same on a single plane. That table sums to
// 1 + 0.54/N² (reference.md 4.1), and an object covering a set of whole pixels gets a factor off by
// the same order. DeltaRule::Exact instead gives each pixel the exact form factor of its rectangle,
// as a superposition of corner functions along the pixel boundaries (Howell B-3 for the faces parallel
// to the receiver, the perpendicular-rectangle factor of reference.md 1.7 for the side faces), so the
// face sums telescope: the hemicube sums to 1 to rounding and a union of whole pixels gets its exact
// factor. The corner values are evaluated in long double (x87, 64-bit mantissa) because each weight is
// a difference of O(0.1) corner values and the weights are as small as 1e-10 near the horizon.
#pragma once
#include <vector>

#include "raster/item_buffer.h"

namespace ff {

enum class DeltaRule {
    Exact,        // exact factor of each pixel's rectangle; hemicube total 1 to rounding
    CentrePoint,  // kernel at the pixel centre × pixel area (Cohen & Greenberg); not normalised
};

struct DeltaFormFactorTable {
    ItemBufferLayout layout;
    DeltaRule rule = DeltaRule::Exact;
    std::vector<double> weights;  // layout.width × layout.height, row-major, row 0 = bottom; 0 off faces
    double total = 0.0;           // sum of weights, accumulated in long double
    // Per atlas row y, (width + 1) running sums of that row's weights (long double, then rounded):
    // a run of pixels [a, b) in row y weighs rowPrefix[y (width+1) + b] - rowPrefix[y (width+1) + a].
    std::vector<double> rowPrefix;

    // Faces must be the kinds ItemBufferLayout makes: parallel to the receiver (forward = +z) or
    // perpendicular to it with up = +z and t >= 0, all at distance 1.
    static DeltaFormFactorTable build(const ItemBufferLayout& layout, DeltaRule rule);
};

// One table per (method, N, half-width, rule), built on first use and kept for the process. Thread-safe;
// the reference stays valid. The layout must come from ItemBufferLayout::hemicube or ::plane.
const DeltaFormFactorTable& cachedTable(const ItemBufferLayout& layout, DeltaRule rule);

// Exact factors from a differential area at the origin with normal +z (unit distances):
// to the rectangle [s0, s1] × [t0, t1] in the plane z = 1 (facing the origin); any signs.
double parallelRectangleFactor(double s0, double s1, double t0, double t1);
// to the rectangle s ∈ [s0, s1] (across), z ∈ [t0, t1] (along the normal, 0 <= t0 <= t1) in a plane
// perpendicular to the receiver at distance 1 (facing the origin).
double perpendicularRectangleFactor(double s0, double s1, double t0, double t1);
// Corner functions: the parallel rectangle [0, x] × [0, y] (odd in x and y; Howell B-3 with c = 1), and
// the perpendicular rectangle s ∈ [0, x], z ∈ [0, h] (odd in x; reference.md 1.7 with a = h, b = x, c = 1).
double parallelCornerFactor(double x, double y);
double perpendicularCornerFactor(double x, double h);

// Centre-point delta form factors of Cohen & Greenberg for a pixel of area `area` centred at face
// coordinates (s, t): top face / single plane, and side face (t = height along the normal).
double deltaFormFactorTop(double s, double t, double area);
double deltaFormFactorSide(double s, double t, double area);

}  // namespace ff
