// The adaptive full-matrix integrator (`--method adaptive --tolerance T`): View3D's idea (Walton 1986,
// NISTIR 6925: the cheapest rule per pair, obstruction shadows clipped exactly) driven by an error
// bound per entry instead of fixed separation thresholds, in double precision. Unobstructed pairs take
// the first rule whose bound meets the target: the centroid Taylor rule, the point factor at one
// centroid, Gauss rules of the exact point factor, the closed form. Obstructed pairs integrate the
// exact visible point factor (shadow cones from each viewpoint) over the viewpoint polygon, refined by
// error indicators; rows whose sums stray beyond 1 ± 0.75 T get their pairs recomputed to tighter
// targets. Every pair is computed once and stored in both directions; results do not depend on the
// thread count. The algorithm in full: docs/adaptive.md.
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

// When an obstructed pair's refinement of its viewpoint polygon stops (docs/adaptive.md).
enum class ObstructedTest {
    // The elements' error indicators add up to the pair's target: the stated bound meets T.
    Sum,
    // Every element's indicator is below the pair's target, View3D's own test (ViewRP / ViewTP accept
    // a subsurface once its 9- and 16-point rules differ by less than eps · min area): far fewer
    // elements at loose T; the stated bound, still the indicators' sum, may exceed T.
    Element,
};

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
    ObstructedTest obstructedTest = ObstructedTest::Sum;
    // Obstructed pairs congruent to an earlier one (their patches and blockers map onto its by a rigid
    // motion or a reflection) take its value instead of their own integration, and so do unobstructed
    // pairs that take the closed form (docs/adaptive.md).
    bool congruentPairs = true;
    // From worker threads, serialised: (done, total) of each pass in turn: the rows, then the
    // obstructed pairs, then each round of the row repair (its pairs); a pass starts again from 0.
    std::function<void(size_t, size_t)> progress;
};

struct AdaptiveStats {
    size_t pairs = 0;             // unordered pairs in front of each other (the rest exchange nothing)
    size_t centroidPairs = 0;       // unobstructed, by the kernel at the two centroids (a-priori bound)
    size_t centroidPointPairs = 0;  // unobstructed, by the exact point factor at one centroid (a-priori bound)
    size_t doubleRulePairs = 0;     // unobstructed, by a double Gauss rule of the kernel (a-priori bound)
    size_t rulePairs = 0;         // unobstructed, by a Gauss rule of the point factor
    size_t exactPairs = 0;        // unobstructed, by the closed form (computed: not those congruentClosedForms counts)
    size_t obstructedPairs = 0;   // with candidate blockers, by shadow clipping
    size_t hiddenPairs = 0;       // of those, found wholly hidden (0)
    size_t unconvergedPairs = 0;  // obstructed pairs that reached maxDepth above their share of the target
    size_t repairedPairs = 0;     // obstructed pair recomputations by the row repair (all rounds)
    size_t escalatedPairs = 0;    // obstructed pairs that gave up on order 1 and started again with the event cuts
    size_t congruentPairs = 0;    // obstructed pairs that took the value of a congruent one (not integrated)
    size_t congruentClosedForms = 0;   // unobstructed pairs that took a congruent pair's closed form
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

// The a-priori Bernstein-ellipse bound (Trefethen 2008; docs/adaptive.md) on |Gauss error| of A_o F_oq
// for an order-m rule: rigorous but far above the actual error, a test oracle (public for tests).
// mapRadius: the largest displacement per unit of the reference square's coordinates in the outer
// polygon's parameter map (|e1| + |e2| for a quad); convexQuad: the bilinear map (else Duffy fans, whose
// Jacobian grows on the ellipse); gap: distance between the bounding spheres (> 0); span: an upper
// bound on the distance between points of the two polygons; ellipse: c > 2 in b = gap / (c · mapRadius),
// the Bernstein ellipse used. Infinity where the ellipse would reach the singularity.
// A-priori bound on the order-m tensor Gauss rule (m² points) of the exact point factor F(x -> q) over
// a parallelogram o (half-edges h1, h2) at least `distance` from q, the pair in front of each other:
//   |G_m - A_o F_oq| <= K_m A_o A_q (h1^2m + h2^2m) / (π d^(2m+2)),  K_m = 4^m (m!)^4 / ((2m)!)².
// From Gauss-Legendre's remainder per direction, (2h)^(2m+1) (m!)^4 / ((2m+1) ((2m)!)³) f^(2m)(ξ),
// added over the two directions of the tensor rule, and the point factor's derivatives
// |Dⁿ F| <= A_q (n+1)! / (π dⁿ⁺²), from the kernel's |Dⁿ k(r)| <= (n+1)! / (π |r|ⁿ⁺²) (attained along r).
// Infinite when distance is not positive.
double gaussDerivativeBound(int order, double outerArea, double innerArea, const double halfEdge[2], double distance);

double gaussRuleBound(double mapRadius, bool convexQuad, double outerArea, double innerArea, double gap,
                      double span, int order, double ellipse);

}  // namespace ff
