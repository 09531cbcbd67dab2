// The study's reference for scenes where patches hide one another: the exact unoccluded matrix
// (computePairMatrix, PairMethod::Exact) minus, for every pair the culler cannot clear
// (core/occlusion_culler.h), the hidden part computed by shadow clipping at Gauss points of each patch.
//
// Shadow clipping at a point is the classical construction of exact point visibility for polygons
// (the "shadow volume" clipping of Atherton, Weiler & Greenberg 1978, here from a point, not a light):
// every other patch is clipped to the pyramid from the point over the target and to the slab between the
// point's tangent plane and the target's plane, projected from the point onto the target's plane, and
// the target is cut into convex pieces inside and outside the union of those shadows. The hidden
// factor F(dA -> hidden part of j) is then the sum of exact point-to-polygon factors of the hidden
// pieces (Lambert's contour integral), exact up to rounding. Patches hide whatever side faces the point
// (solid objects; the item buffers and the ray caster count back faces as occluders too).
// How the reference differs from an exact method: the hidden part's factor is integrated over patch i
// (clipped to j's front, as exact does, and cut along every blocker edge standing on i, where the
// integrand jumps) by globally adaptive cubature: a 4×4 Gauss rule on each cell against the sum over
// its four children, the cell of the largest difference split until the differences sum to the
// tolerance (at most 4e5 evaluations per pair and side). The integrand is smooth but for kinks where
// shadow edges meet the target's edges, which the refinement follows. The same exchange is integrated over j too
// (reciprocity: an independent second evaluation); the side with the smaller error estimate is kept and its estimate
// stated, or, when the two disagree by more than their estimates allow, the disagreement.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "core/matrix.h"
#include "core/receivers.h"
#include "core/scene.h"

namespace ff {

// F(dA -> the part of patch j that none of `blockers` hides): point and unit normal relative to the
// scene's origin. Exact up to rounding (see above).
double visiblePointToPatchFormFactor(const Scene& scene, const Vec3& point, const Vec3& normal, size_t j,
                                     std::span<const size_t> blockers);

// F(dA -> the part of patch j that `blockers` hide): the same construction, the hidden pieces summed.
double hiddenPointToPatchFormFactor(const Scene& scene, const Vec3& point, const Vec3& normal, size_t j,
                                    std::span<const size_t> blockers);

// The patches that may lie between i and j (box overlapping the pair's joint box, a vertex in front of
// both planes): the blockers the functions above need for the pair.
std::vector<size_t> possibleBlockers(const Scene& scene, size_t i, size_t j);

// The receiver rule's own error where patches may hide one another: F_ij = Σ_r w_ir F(dA_r -> visible
// part of j) / A_i, with shadow clipping for the pairs the culler flags and the plain exact point
// factor elsewhere (core/receivers.h for the receivers and weights).
Matrix visibleReceiverMatrix(const Scene& scene, const std::vector<Receiver>& receivers);

struct OccludedReference {
    Matrix f;
    Matrix error;                // stated error of each entry (0 where the culler cleared the pair)
    double maxError = 0.0;       // max of `error`
    size_t pairs = 0;            // unordered pairs that exchange energy
    size_t visibilityPairs = 0;  // of those, the ones that needed shadow clipping
    double tolerance = 0.0;
};

// tolerance > 0: the error asked of each entry (the refinement's target is tolerance × the smaller
// patch's area for A_i F_ij); the stated errors say what was reached.
// threads: 0 for all cores; the result does not depend on it.
OccludedReference computeOccludedReference(const Scene& scene, double tolerance, int threads = 0);

}  // namespace ff
