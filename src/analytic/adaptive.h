// The adaptive full-matrix integrator (`--method adaptive --tolerance T`): View3D's idea (Walton 1986,
// NISTIR 6925: pick the cheapest rule per pair, clip obstruction shadows exactly) driven by an error
// bound per entry instead of fixed separation thresholds, in double precision throughout.
//
// Unobstructed pairs (no patch passes the shaft test of core/occlusion_culler.h), cheapest first:
//   - far pairs (disjoint bounding spheres, neither polygon behind the other's plane) whose a-priori
//     bound allows it get the kernel at the two area centroids with its second-order Taylor correction
//     (the patches' second moments against the kernel's Hessian, ~60 flops); the bound is the Taylor
//     remainder, fourth order for centrally symmetric polygons and third otherwise, from the maxima of
//     the kernel's derivatives (|D^m k| <= (m+1)!/(π|r|^(m+2))) over the gap between the spheres. It is
//     rigorous; on a 24×24 cube at T = 1e-4 it takes 99% of the pairs. Failing that, the exact point
//     factor at one centroid (second-order bound);
//   - then Gauss rules of orders m and m + 1 over the smaller polygon of the exact point-to-polygon
//     factor (Lambert's contour integral inside), m predicted from ρ ≈ 4 d / size; the higher rule is
//     kept once the two differ by less than the target, and the difference (4x from one point to four)
//     is the stated error. The point factor is analytic there, so the rules converge like ρ^(-2m):
//     measured, the kept rule's error is at most 0.51 of the stated one (tests). gaussRuleBound is the
//     rigorous Bernstein-ellipse bound (Trefethen 2008); it is 1e3..1e5 times the actual error on
//     rooms, so it is a test oracle, not the driver. View3D chooses between its rules from relSep
//     thresholds instead.
//   - touching, straddling or near pairs (polygons closer than a quarter of the outer map's size,
//     or touching without a shared vertex: a log singularity on the contact), and those no order <= 5
//     meets, get exactAreaFormFactor (the double contour integral, stated 1e-12 relative).
// Obstructed pairs: the visible point factor at a viewpoint x of the smaller polygon o is the exact
// contour integral over the part of q outside every blocker's shadow cone from x. Each blocker, clipped
// to the slab between q's plane and x, spans a convex cone of planes through x and its edges; q is cut
// into convex pieces by those planes (View3D projects the blockers onto q's plane and clips there; the
// planes through x never need a projection to infinity). Faces of closed solids seen from behind are
// skipped (core/closed_solids.h). o is first cut along the planes of blockers standing on it (under a
// box nothing is seen: the jump then lies on element edges) and, below T = 1e-5, along the shadows'
// critical planes (a blocker edge and a target vertex, a blocker vertex and a target edge, the
// blockers' planes: where F_vis has kinks; between them it is smooth, and the Gauss rules converge),
// then refined four ways, the element with the largest indicator first, until the indicators add up to
// the pair's target: two Gauss rules' (orders m and m+1; View3D: 7 and 13 points) difference (with
// the one-point rule, at least half the corners' trapezoid rule's difference from the higher rule: a
// steep fall at an edge), 4x that where a shadow boundary crosses (kinks), the element's area times the
// range of its values where a corner sees what no rule point does. Corners are shared between an
// element and its children. An element
// hidden at every point is an exact 0 when one convex shell hides q at all its points (the hidden
// viewpoints of a convex blocker form a convex set), else after two more levels. The value is clamped to
// [0, unobstructed], so no entry exceeds its unoccluded factor or 1. Stated error: the sum of the
// indicators (an estimate, not a proof: on the study's occluded scenes the error beyond the
// reference's own was at most 0.25 of it).
// Targets per entry (View3D's eps · min area). Unobstructed rows then stay within 2e-5 at T = 1e-4; on
// obstructed rooms the entries' errors share a sign, so rows above 1 + 0.75 T (and, in enclosures,
// below 1 - 0.75 T) get the obstructed pairs holding most of their stated bounds recomputed to 1/8 of
// the target, with the event cuts and rules from order 2 (all of a row's pairs, the unobstructed ones
// too, where that did not cut its excess by a tenth), up to 3 rounds; the CLI
// warns about rows still above 1 + T. (Row-safe shares of T from the start were measured 60-100x
// slower.) With `sparse` the pairs are kept per row and the result is compressed rows of the nonzeros.
// Every unordered pair is computed once and stored in both directions (A_i F_ij == A_j F_ji to the
// division), by rows over threads with no shared accumulation: results are identical for any count.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "core/matrix.h"
#include "core/scene.h"

namespace ff {

// Highest Gauss order an unobstructed pair's rule keeps: its rule pair (orders m, m + 1) stops at m = 4.
constexpr int kMaxAdaptiveOrder = 5;

struct AdaptiveOptions {
    // Target for every entry: |F_ij - exact| <= tolerance and |F_ji - exact| <= tolerance (absolute, as
    // View3D's eps: its test |ΔAF| < eps · min area is the same per-entry bound). 1e-13 .. 0.1.
    double tolerance = 1e-4;
    int threads = 0;          // 0: all hardware threads; the result does not depend on it
    bool visibility = true;   // false: every pair as if nothing could occlude it
    int maxDepth = 8;         // refinement levels of an obstructed pair's viewpoint polygon (View3D's maxO)
    bool keepBounds = false;  // fill AdaptiveResult::bound (dense output only)
    // Fill AdaptiveResult::sparse instead of f: memory grows with the exchanging pairs, not N².
    bool sparse = false;
    int obstructedOrder = 0;  // lower Gauss order of the obstructed pairs' rule pair; 0: by T (1, 2 below 1e-5, 3 below 1e-6)
    int eventCuts = -1;       // cut along the shadows' critical planes: 1 yes, 0 no, -1 below T = 1e-5
    // From worker threads, serialised: (done, total) of each pass in turn: the rows, then the
    // obstructed pairs, then each round of the row repair (its pairs); a pass starts again from 0.
    std::function<void(size_t, size_t)> progress;
};

struct AdaptiveStats {
    size_t pairs = 0;             // unordered pairs in front of each other (the rest exchange nothing)
    size_t centroidPairs = 0;       // unobstructed, by the kernel at the two centroids (a-priori bound)
    size_t centroidPointPairs = 0;  // unobstructed, by the exact point factor at one centroid (a-priori bound)
    size_t rulePairs = 0;         // unobstructed, by a Gauss rule of the point factor
    size_t exactPairs = 0;        // unobstructed, by the closed form
    size_t obstructedPairs = 0;   // with candidate blockers, by shadow clipping
    size_t hiddenPairs = 0;       // of those, found wholly hidden (0)
    size_t unconvergedPairs = 0;  // obstructed pairs that reached maxDepth above their share of the target
    size_t repairedPairs = 0;     // obstructed pair recomputations by the row repair (all rounds)
    size_t escalatedPairs = 0;    // obstructed pairs that gave up on order 1 and started again with the event cuts
    uint64_t pointEvaluations = 0;     // point-to-polygon factors (unobstructed rules)
    uint64_t shadowEvaluations = 0;    // visible point factors (obstructed viewpoints)
    size_t orderCounts[kMaxAdaptiveOrder + 1] = {};  // rule pairs by the order kept (index; 2..kMaxAdaptiveOrder)
    double maxBound = 0.0;             // max over entries of the stated error bound (F units)
    double maxRowBound = 0.0;          // max over rows of the sum of the row's stated bounds
    double seconds = 0.0;
};

struct AdaptiveResult {
    Matrix f;             // 0×0 with sparse
    SparseMatrix sparse;  // only with sparse: the nonzeros
    Matrix bound;  // per entry, F units; only with keepBounds (else 0×0)
    AdaptiveStats stats;
};

// Patches flagged obstruction (View3D's O surfaces) block views but get no row or column (left 0).
AdaptiveResult computeAdaptiveMatrix(const Scene& scene, const AdaptiveOptions& options);

// F(dA -> the part of `target` not hidden by `blockers` seen from `point`), exactly: the shadow-cone
// clipping and contour sum the obstructed pairs use (public as the point oracle for tests and `point`).
// lengthTolerance: absolute, below which a distance counts as 0 (1e-12 of the scene size).
double visiblePointFactor(const Vec3& point, const Vec3& normal, const Patch& target,
                          std::span<const Patch* const> blockers, double lengthTolerance);

// The a-priori bound above on |Gauss error| of A_o F_oq for an order-m rule (public for tests).
// mapRadius: the largest displacement per unit of the reference square's coordinates in the outer
// polygon's parameter map (|e1| + |e2| for a quad); convexQuad: the bilinear map (else Duffy fans, whose
// Jacobian grows on the ellipse); gap: distance between the bounding spheres (> 0); span: an upper
// bound on the distance between points of the two polygons; ellipse: c > 2 in b = gap / (c · mapRadius),
// the Bernstein ellipse used. Infinity where the ellipse would reach the singularity.
double gaussRuleBound(double mapRadius, bool convexQuad, double outerArea, double innerArea, double gap,
                      double span, int order, double ellipse);

}  // namespace ff
