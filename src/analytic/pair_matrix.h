// Patch-to-patch matrices from the PairIntegrators (see DESIGN.md): exact, contour, quadrature.
// All three are unoccluded: they assume every patch sees every other one whole (after clipping to
// each other's front half-spaces). sceneMayOcclude() tells whether that is true of a scene.
#pragma once
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/matrix.h"
#include "core/scene.h"

namespace ff {

enum class PairMethod { Exact, Contour, Quadrature };

const char* pairMethodName(PairMethod m);

struct PairOptions {
    PairMethod method = PairMethod::Exact;
    int order = 8;    // Gauss points per direction (contour, quadrature)
    int threads = 0;  // 0: all hardware threads. Results do not depend on it.
    // Called from worker threads, serialised: (rows done, total rows).
    std::function<void(size_t, size_t)> progress;
    // Exact only: called from the worker threads for every unordered pair i < j that exchanges energy,
    // with g = A_i F_ij unoccluded; the value returned is stored instead (contour+visibility multiplies
    // it by the visible fraction). Distinct pairs may be called concurrently. Empty: g is stored.
    std::function<double(size_t i, size_t j, double g)> adjustExact;
};

// Exact computes each unordered pair once, so A_i F_ij == A_j F_ji to the last bit; contour and
// quadrature compute both directions (their reciprocity error is part of what they show).
Matrix computePairMatrix(const Scene& scene, const PairOptions& options);

// Rows [first, first + rows) of computePairMatrix's matrix, bit for bit (exact computes each pair's
// interchange with the lower index first, as the whole matrix does, so a pair whose rows fall in two
// blocks is computed in both: twice the work of the whole matrix). `out` holds rows × N entries,
// zeroed by the caller; progress(rows done, rows).
void computePairRows(const Scene& scene, const PairOptions& options, size_t first, size_t rows, std::span<double> out);

// Pairs that exchange energy and (nearly) touch, where the Gauss rules of contour and quadrature lose
// their spectral convergence. Sizes are the smaller patch's bounding diameter.
inline constexpr double kTouchingGap = 1e-9;  // gap / size at or below which a pair touches
struct ClosePairs {
    size_t touching = 0;     // a shared edge or vertex (or crossing): gap <= kTouchingGap · size
    size_t touchingOblique = 0;  // of those, the pairs not at a right angle (|n_i · n_j| > 1e-9)
    size_t near = 0;         // the others with gap < size / order
    double smallestNearGap = 0.0;  // gap / size of the closest near pair (0 when none)
};
ClosePairs closePairs(const Scene& scene, int order);

// What the run of options.method on this scene should warn about (none for exact): touching pairs for
// quadrature, touching pairs not at a right angle for contour (at right angles it converges spectrally:
// 2.5e-16 at order 16 on perpendicular squares), near pairs for quadrature, with the convergence
// measured on them. One line each, prefixed by the method's name.
std::vector<std::string> pairMethodWarnings(const Scene& scene, const PairOptions& options);

// Conservative: false only when there are fewer than three patches, or every patch has the whole scene
// on or in front of its plane (the patches lie on the boundary of a convex region), in which case no
// patch can block another.
// `checked` tells whether the test ran (it is skipped above maxPatches, returning true).
// True when no vertex of `other` is in front of `patch`'s plane (beyond planeTolerance): the pair
// exchanges nothing and the kernels need not run.
bool patchEntirelyBehind(const Patch& patch, const Patch& other);

bool sceneMayOcclude(const Scene& scene, bool* checked = nullptr, size_t maxPatches = 20000);

}  // namespace ff
