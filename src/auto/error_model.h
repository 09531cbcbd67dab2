// The study's error and cost model, and the choice `formfactor compute --method auto --tolerance T`
// makes from it. GL-free and Embree-free: it only predicts; auto/auto_method.h runs the choice.
//
// Error (max |F_ij - F_ij,true| over the entries a method computes), from tables measured by the study
// (auto/error_model_fit.h says which runs each came from and how to refit them):
//   - exact: 1e-13 (≤ 2e-14 relative on the catalogue);
//   - contour (Gauss rule of order q over patch i of the exact point factor), per pair from its
//     geometry: patches sharing a whole edge at an included angle α (tabulated by α), or apart by a
//     gap d (tabulated by d / radius of the integrating patch); anything else is not modelled and gets
//     exact;
//   - on the pairs some patch may block (core/occlusion_culler.h): hemicube, single plane and Monte
//     Carlo as the receiver rule's error there (tabulated by gauss:K) plus the method's own excess over
//     that floor (tabulated by N or rays); contour+visibility tabulated by K; adaptive (the whole
//     matrix, exact shadow clipping) at a run tolerance t as the larger of t, the per-entry target its
//     stated bounds meet, and the error the study measured at t (max over the suite's occluded scenes,
//     or over the others for a scene with no flagged pair, the reference's error added): its stated bound is an
//     estimate that the occluded Cornell box exceeds (an entry 1.3e-3 off at bounds of 2.6e-5, at every tolerance from
//     1e-3 to 1e-4), so the measurement, not the bound, sets the margin. auto runs adaptive once, at the
//     loosest measured run tolerance (1e-1 … 1e-6, at most 10 T) whose measured error, doubled, is within T.
// Cost (seconds on the 2-core build machine, all threads): per pair for exact (near and far pairs
// apart) and per point evaluation for contour, per receiver for the point methods (a + b·N², a + b·rays),
// per ray for contour+visibility, per pair and per flagged pair for adaptive (by tolerance), plus the
// set-up of a GL context or an Embree scene.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff {

// The contour orders the model knows (its tables' columns).
inline constexpr std::array<int, 5> kContourOrders{1, 2, 4, 8, 16};

// One unordered pair of patches that exchanges energy (neither wholly behind the other's plane).
struct PairFeature {
    uint32_t i = 0, j = 0;
    bool flagged = false;  // some third patch may block it (the culler could not clear it)
    bool near = false;     // closer than kFarGap radii: exact's closed-form branch, else its area rule
    bool grazing = false;  // sharing an edge within 0.3° of flat: exact re-evaluates in binary128
    // Predicted max error of the contour rule of kContourOrders[k] on this pair (both directions);
    // infinity where the pair's geometry is not modelled, and on flagged pairs (not used there).
    std::array<float, kContourOrders.size()> contourError{};
};

struct SceneFeatures {
    size_t patches = 0;
    size_t triangles = 0;  // after fan triangulation (what GL and Embree get)
    std::vector<PairFeature> pairs;  // empty without contourClasses (only counted)
    size_t exchangingPairs = 0;      // unordered pairs that exchange energy: pairs.size() when listed
    size_t nearPairs = 0, flaggedPairs = 0;
    std::vector<char> rowFlagged;  // per patch: has a flagged pair
    size_t flaggedRows = 0;
    bool mayOcclude = false;          // sceneMayOcclude: false means no pair is flagged
    // Whether the pairs were listed with their contour classes: sceneFeatures(scene, false) only
    // counts them where nothing can occlude, for planAuto's whole-matrix adaptive plan.
    bool contourClasses = true;
    size_t flaggedReceiverCells = 0;  // convex quads and triangles of the flagged rows (gauss:K: K² each)
    // Receivers of the flagged rows for gauss:K (K² per triangle or convex quad, as makeReceivers).
    size_t flaggedReceivers(int gaussOrder) const;
};

// The culler over every pair, the near/far split and the contour classes. O(n²) pairs. With
// contourClasses false, a scene where nothing can occlude gets only the pairs and the near/far split
// (the classes' distance queries cost ~1 µs a pair, more than adaptive's own rules at 1e-2..1e-3).
SceneFeatures sceneFeatures(const Scene& scene, bool contourClasses = true);

// Which layers auto may use: the build's, less what failed at run time (a GL context), with why.
struct AutoLayers {
    bool gl = false;
    bool rays = false;
    std::string glNote, raysNote;  // why not, e.g. "built without GL"
    std::string note;              // both, for the report
};

struct AutoCandidate {
    std::string method;         // exact, contour, adaptive, hemicube, plane, montecarlo, contour+visibility
    std::string parameters;     // e.g. "N=256, receivers gauss:4"
    int resolution = 0;         // hemicube, plane
    int receiverOrder = 0;      // gauss:K of the point methods
    int rays = 0;               // montecarlo
    int visibilitySamples = 0;  // contour+visibility
    // adaptive: the run tolerance, the loosest measured one (up to 10 T) whose measured error, twice
    // over, is within T (error_model.cpp).
    double adaptiveTolerance = 0.0;
    double predictedError = 0.0;
    double predictedSeconds = 0.0;
    bool available = true;  // its layer is built and usable
    bool meetsTolerance = false;
    std::string basis;  // where the prediction comes from, one line
};

// What auto does with a scene at a tolerance.
struct AutoPlan {
    double tolerance = 0.0;
    // Per entry of SceneFeatures::pairs: 0 = exact, q = contour of order q. Used for the pairs the
    // culler cleared (and for all pairs unless wholeMatrix(): contour+visibility and adaptive compute
    // every pair themselves).
    std::vector<int> pairOrder;
    // The analytic part, summed over the cleared pairs; method "adaptive" where no pair is flagged and
    // the whole matrix by adaptive is predicted cheaper than exact and contour per pair.
    AutoCandidate unoccluded;
    AutoCandidate occluded;  // the flagged pairs' method; method "" when no pair is flagged
    // Every candidate for the flagged pairs, each at its cheapest parameters predicted to meet the
    // tolerance (or its most accurate ones when none is), cheapest first.
    std::vector<AutoCandidate> candidates;
    double predictedError = 0.0, predictedSeconds = 0.0;
    bool meetsTolerance = false;
    std::string reason;  // one sentence: what was chosen and why
    // Set by planAuto on features without contour classes where adaptive is not predicted to meet the
    // tolerance: plan again on sceneFeatures(scene) (with them); nothing else of the plan is set.
    bool needsContourClasses = false;
    // The method that computes the whole matrix, or "" (analytic per pair, and a point method on the
    // flagged pairs' rows): contour+visibility, or adaptive at `adaptiveTolerance()`.
    std::string wholeMatrix() const;
    const AutoCandidate* adaptive() const;  // the adaptive candidate chosen, or nullptr
};

// adaptive at its cheapest run tolerance predicted to meet `tolerance` (or its most accurate one),
// for the whole matrix of a scene with these features.
AutoCandidate adaptiveCandidate(const SceneFeatures& features, double tolerance);

// The candidates for the flagged pairs at `tolerance` (see AutoPlan::candidates). receiverRule: "" to
// let the model choose gauss:K, else the user's rule (only gauss:K is modelled; others are refused in
// the basis line and left unavailable).
std::vector<AutoCandidate> occludedCandidates(const SceneFeatures& features, double tolerance, const AutoLayers& layers,
                                              const std::string& receiverRule = "");

AutoPlan planAuto(const SceneFeatures& features, double tolerance, const AutoLayers& layers,
                  const std::string& receiverRule = "");

}  // namespace ff
