// What the files of the adaptive integrator (analytic/adaptive.h, docs/adaptive.md) share: the pair
// context, the unobstructed rules, shadow clipping, the refinement of obstructed pairs and the row
// repair. Internal: nothing here is API, and only src/analytic/adaptive*.cpp include it.
//   adaptive.cpp               the driver, computeAdaptiveMatrix
//   adaptive_unobstructed.cpp  patch shapes, facing, the centroid Taylor and Gauss rules, gaussRuleBound
//   adaptive_shadow.cpp        shadow cones and the visible point factor
//   adaptive_refinement.cpp    elements of o, their indicators and refinement
//   adaptive_obstructed.cpp    obstructed pairs: cuts of o, the cheap-first escalation, the cap
//   adaptive_congruence.cpp    pairs congruent to an earlier one (obstructed, or taking the closed form)
//   adaptive_row_repair.cpp    recomputation of the pairs of rows off 1
//   adaptive_pair_store.cpp    the pairs' values and bounds, dense or by sparse rows
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include <glm/mat3x3.hpp>

#include "analytic/adaptive.h"
#include "core/closed_solids.h"
#include "core/occlusion_culler.h"
#include "core/polygon.h"
#include "core/quadrature.h"
#include "core/scene.h"

namespace ff::adaptive_detail {

class PairStore;  // analytic/adaptive_pair_store.h

// Obstructed pairs' share of T · min area: the whole target. Rows are kept near 1 by the row repair,
// which tightens only the pairs of the rows that need it; a smaller share for all costs more.
constexpr double kObstructedShare = 1.0;

// ---- Patches and pairs (adaptive_unobstructed.cpp)

struct PatchShape {
    double mapRadius;  // largest displacement per unit of the reference square (see gaussRuleBound)
    bool convexQuad;
    // Moments about the area centroid c, for the centroid rules' Taylor terms and bounds.
    glm::dmat3 moment{0.0};      // M = ∫ (x - c)(x - c)ᵀ dA
    double polarMoment = 0.0;    // J = tr M = ∫ |x - c|² dA
    double fourthMoment = 0.0;   // Q = ∫ |x - c|⁴ dA
    bool centrallySymmetric = false;  // odd moments about c vanish (parallelograms)
    // A parallelogram's affine map from [-1, 1]²: its half-edges' lengths (0 for other shapes), for the
    // a-priori bound on the Gauss rules (gaussDerivativeBound).
    double halfEdge[2] = {0.0, 0.0};
    double maxCoordinate = 0.0;  // max |coordinate| of a vertex (planeTolerance's float floor)
};

// The parameter map's radius and the moments about the centroid (maxCoordinate is left 0).
PatchShape shapeOf(const Patch& p);

// A lower bound on the distance between polygons a and b: their projections' gap along the best of a
// few unit directions (between the centres, both normals, their difference); projection shortens no
// distance. Exact for facing parallel polygons and for perpendicular ones across a corner; 0 when no
// direction separates them. About 40 flops a direction, against ~200 point-segment distances of the
// exact polygonDistance.
double separation(std::span<const Vec3> a, const Vec3& normalA, const Vec3& centreA, std::span<const Vec3> b,
                  const Vec3& normalB, const Vec3& centreB);

// Everything the pairs share: the scene, the patches' parameter maps, the culler, tolerances.
struct PairContext {
    const Scene& scene;
    std::vector<PatchShape> shapes;
    std::unique_ptr<OcclusionCuller> culler;
    std::unique_ptr<ClosedSolids> solids;
    int obstructedOrder = 1;
    // Order 2 chosen by the tolerance (not asked for): a pair whose event cuts leave few pieces of o
    // takes order 3 (see obstructedIntegral).
    bool fewRootsOrderThree = false;
    int maxDepth = 8;
    double lengthTolerance = 0.0;
    bool eventCuts = false;  // cut o along the shadows' critical planes (see obstructedPair)
    // With eventCuts, also along those between two blockers' shadows (see obstructedIntegral).
    bool crossEvents = false;
    bool elementTest = false;  // ObstructedTest::Element: each element to the pair's target, not their sum
    std::vector<uint8_t> convex{};  // per patch, with the culler: a convex polygon (plateHides may use it)
    // Per patch, with the culler: the convex patches of one plane share an id (coplanarGroups), others -1.
    std::vector<int32_t> plane{};
};

// The pair's points: the smaller parameter map carries them.
inline size_t outerOf(const PairContext& ctx, size_t i, size_t j) {
    return ctx.shapes[i].mapRadius <= ctx.shapes[j].mapRadius ? i : j;
}

struct PairOutcome {
    double g = 0.0;      // A_i F_ij
    double bound = 0.0;  // on |g - exact|
};

// The unoccluded value an obstructed pair has under the element test: none, so no cap (see
// unobstructedPass).
constexpr double kUncapped = std::numeric_limits<double>::infinity();

// How patches i and j face each other: not at all (one wholly behind the other's plane: they exchange
// nothing), in part, or in front (neither polygon reaches behind the other's plane). patchEntirelyBehind
// both ways and the clipping test from one pass over the vertices, with planeTolerance's value (from the
// precomputed coordinates).
enum class Facing { None, Partly, Front };

Facing facingOf(const PairContext& ctx, size_t i, size_t j);

// Unoccluded A_i F_ij (i < j) to `target` (absolute, on A_i F_ij), tallying into `row`. front: no
// vertex of either polygon behind the other's plane (then the kernel has no clipping kink). Cheapest
// first: the centroid rules, the Gauss rules of the point factor, the closed form.
// needsClosedForm: where the pair would take the closed form, it is not computed but this set (the
// caller computes it with closedFormPair, once per congruent class).
PairOutcome unobstructedPair(const PairContext& ctx, size_t i, size_t j, bool front, double target, AdaptiveStats& row,
                             bool* needsClosedForm = nullptr);

// The closed form of A_i F_ij to `target` (unobstructedPair's last rule), tallied into `row`.
PairOutcome closedFormPair(const PairContext& ctx, size_t i, size_t j, double target, AdaptiveStats& row);

// ---- Shadow clipping (adaptive_shadow.cpp)

// Convex polygons stored back to back: piece k is v[start[k], start[k+1]) (points P: Vec3, or 2-D
// points of a plane's coordinates).
template <class P>
struct PiecePool {
    std::vector<P> v;
    std::vector<uint32_t> start{0};
    void clear() {
        v.clear();
        start.assign(1, 0);
    }
    size_t size() const { return start.size() - 1; }
    std::span<const P> piece(size_t k) const { return {v.data() + start[k], start[k + 1] - start[k]}; }
    // Closes the vertices pushed since the last close as a piece (dropped when under 3).
    void close() {
        if (v.size() - start.back() >= 3)
            start.push_back(uint32_t(v.size()));
        else
            v.resize(start.back());
    }
    // Appends p as a piece (of any size).
    void add(std::span<const P> p) {
        v.insert(v.end(), p.begin(), p.end());
        start.push_back(uint32_t(v.size()));
    }
};
using PolygonPool = PiecePool<Vec3>;

// Splits `poly` by the plane through `apex`: the part with d < 0 goes to `outside` (closed as a
// piece), the part with d > 0 to `inside`. Vertices within `tolerance` count as on the plane.
// Returns false when nothing is inside (then all of poly went outside).
bool splitByPlane(std::span<const Vec3> poly, const Vec3& apex, const Vec3& normal, double tolerance,
                  PolygonPool& outside, std::vector<Vec3>& inside);

// One plane of a shadow cone: inside is dot(normal, y - apex) > 0.
struct ConePlane {
    Vec3 normal;       // not normalised: the cross product of two edge directions from the apex
    double tolerance;  // the length tolerance times |normal|: a distance within it counts as on the plane
};

// What a pair's obstructed integration needs: the target polygon q (clipped to the front of o), its
// plane, the blockers, tolerances. outer only supplies the viewpoints' normal.
struct ShadowPair {
    const Patch* outer = nullptr;
    Vec3 viewNormal{0.0};
    const Patch* inner = nullptr;
    std::vector<Vec3> target;  // q clipped to o's front half-space
    std::vector<const Patch*> blockers;
    // The blockers clipped to the front of q's plane once per pair (it does not depend on the
    // viewpoint), with their largest height above it.
    struct Prepared {
        const Patch* patch;
        std::vector<Vec3> vertices;
        double maxHeight;
        bool skipBackFacing = false;  // a face of a closed solid whose R+ holds the viewpoints
        int hider = -1;               // its convex solid (ClosedSolids::convexShell), else unique to it
        BoundingSphere sphere{Vec3{0.0}, 0.0};  // of `vertices`
        bool convex = false;          // the whole patch is a convex polygon (hiddenByOne may use it)
        int group = -1;               // its convex shell's group in `groups`, where its faces cast one cone
    };
    std::vector<Prepared> prepared;
    // The faces of one convex shell (ClosedSolids::convexShell) among the blockers, where no segment
    // between o and q can enter the shell through its hole (closed, or o and q on the shell's side of
    // the hole's plane): from a viewpoint outside the shell they hide what its convex hull hides, one
    // convex cone over the silhouette instead of a cone per face (mergedShellCone).
    struct Group {
        BoundingSphere sphere{Vec3{0.0}, 0.0};  // of its faces' prepared vertices
        int hider = -1;                          // the hider id its cone reports
        std::vector<Vec3> corners;               // its faces' prepared vertices, each position once
        std::vector<std::array<uint32_t, 2>> edges;  // its faces' edges, each once, by index into corners
        uint32_t faces = 0;                      // its faces among the prepared blockers
        double maxHeight = 0.0;                  // the highest of them over q's plane
    };
    std::vector<Group> groups;
    std::vector<uint32_t> all;  // 0 .. prepared.size() - 1: every prepared blocker
    // Convex blockers that share a plane, two or more per plane (a row of rooms' walls on one
    // partition plane), by index into `prepared`; the first one's plane stands for all (hiddenByCoplanar).
    std::vector<std::vector<uint32_t>> planes;
    BoundingSphere targetSphere{Vec3{0.0}, 0.0};  // of `target`
    double targetArea = 0.0;                      // of `target`
    double pieceMargin = 0.0;  // twice `target`'s onPolygonTolerance: at least each piece's (lambertContourSum)
    bool targetConvex = false;                    // `target` is convex (its view pyramid bounds it)
    double lengthTolerance;  // absolute, scene units
    // What a settled element's closed form may err by rounding (A_o F_oq units; see settle).
    double exactAllowance = 0.0;
    // PairContext::plane, where set: prepareBlockers groups pair.planes by it.
    const int32_t* planeOf = nullptr;
    // Back-face skipping (core/closed_solids.h): the scene's patches and solids, with the viewpoints'
    // patch; null without them.
    const ClosedSolids* solids = nullptr;
    const Patch* scenePatches = nullptr;
};

// The cone from a viewpoint around the target's bounding sphere (visiblePointFactor's per-blocker
// test against it needs it once per viewpoint).
struct TargetCone {
    Vec3 direction{0.0};  // sphere centre - viewpoint
    double distance = 0.0, sine = 0.0, cosine = 1.0;
    bool outside = false;  // the viewpoint is outside the sphere (else every cone may overlap)
    static TargetCone from(const Vec3& x, const BoundingSphere& target);
};

struct Scratch {
    TargetCone targetCone;  // from the viewpoint of the current visiblePointFactor
    PolygonPool pieces, next;
    PolygonPool hidden;  // what the cones took from q at one viewpoint (visiblePointFactor)
    std::vector<Vec3> current, spare, blocker, clipped;
    std::vector<ConePlane> cone;
    std::vector<ConePlane> pyramid;  // q's view pyramid from one viewpoint (visiblePointFactor)
    std::vector<AreaSample> samples;
    std::vector<SupportPlane> hull;   // activeBlockers' planes of one element's shaft
    std::vector<uint32_t> parentActive;  // a copy of the parent's blockers while its children are filtered
    std::vector<uint8_t> groupState;     // per ShadowPair::Group at one viewpoint (visiblePointFactor)
    std::vector<Vec3> shellPoints, shellSlab;
    std::vector<double> shellHeights;
    std::vector<std::array<double, 3>> shellPlane;  // projected points (u, v, index) for the hull
    std::vector<std::array<double, 3>> shellHull;  // their hull (convexHull2D)
    // Set by visiblePointFactor: the hider id of the one convex set that hid all of q from the point
    // (a blocker polygon or a convex solid: every cut was its), or kNoHider.
    int lastHider = -1;
};
constexpr int kNoHider = -1;
// Hider ids of tubes (convex groups with several holes) start here, above every other id.
constexpr int kTubeHiders = 1 << 28;

// Heights of b's vertices above a's plane: lowest and highest.
struct Heights {
    double lo, hi;
};
Heights heightsOver(const Patch& a, const Patch& b);

// Ids of the planes of convex patches (convex[i] set): patches whose every vertex lies within
// `margin` of the first one's plane share one; -1 for the others.
std::vector<int32_t> coplanarGroups(std::span<const Patch* const> patches, const std::vector<uint8_t>& convex,
                                    double margin);

// Fills pair.prepared from pair.blockers (each clipped to the front of q's plane, its hider id) and
// pair.targetSphere.
void prepareBlockers(ShadowPair& pair);

// What a viewpoint saw: bits of kShadowed (some of q hidden), kVisible (some of q left).
constexpr unsigned kShadowed = 1, kVisible = 2;

// A group's state at one viewpoint: not met yet, its cone to cut, cut (or hiding nothing), or by faces.
constexpr uint8_t kGroupUnseen = 0, kGroupMerged = 1, kGroupDone = 2, kGroupByFaces = 3;

// The silhouette cone from x of group g's faces among `active` (each clipped to the slab below
// `height` over q's plane) into s.cone (fewer than 3 planes: it hides nothing). False where the merge
// does not apply at x (x not strictly in front of one of those faces, so maybe inside the shell, or
// the directions to the points not within one half-space): then the faces go one by one.
bool mergedShellCone(const Vec3& x, const ShadowPair& pair, size_t g, std::span<const uint32_t> active, double height,
                     Scratch& s);

// F(dA_x -> visible part of q): q minus the shadow cones from x of the blockers `active` (indices into
// pair.prepared: every one that may hide part of q from x), by Lambert's contour sum on each convex
// piece left. Adds to `seen` what x saw; sets s.lastHider.
double visiblePointFactor(const Vec3& x, const ShadowPair& pair, std::span<const uint32_t> active, Scratch& s,
                          unsigned& seen);

// Appends to `out` the blockers of `from` that may meet a segment between a point of `element` (a convex
// polygon in o's plane) and a point of the target: those not wholly outside a supporting plane of the
// convex hull of the two (a shaft, as OcclusionCuller's per pair; margin 1e3 length tolerances). Every
// other blocker hides nothing of q from any point of the element.
void activeBlockers(std::span<const Vec3> element, const ShadowPair& pair, std::span<const uint32_t> from, Scratch& s,
                    std::vector<uint32_t>& out);

// Whether one convex blocker of `active` hides all of the target from every point of `element`: the
// element and the target strictly on opposite sides of its plane, and every segment between their
// vertices crossing that plane inside the polygon. The segments between two convex polygons on
// opposite sides of a plane cross it in the convex hull of those crossings (the plane's section of
// the hull of both), so then every segment meets the blocker: F_vis is 0 on the whole element.
bool hiddenByOne(std::span<const Vec3> element, const ShadowPair& pair, std::span<const uint32_t> active);

// hiddenByOne's test for one convex plate b (margin: heights within it count as on b's plane).
bool plateHides(const Patch& b, std::span<const Vec3> element, std::span<const Vec3> target, double margin);

// hiddenByCoplanar's test for the convex plates of one plane (two or more; the first one's plane
// stands for all).
bool platesHide(std::span<const Vec3> element, std::span<const Vec3> target, std::span<const Patch* const> plates,
                double margin);

// Whether the convex blockers of one of pair.planes among `active` together hide all of the target from every point
// of `element`: as hiddenByOne, with the section of the segments (the convex hull of the vertex-to-
// vertex crossings) covered by the union of the plane's blockers, to the margin. A floor and the
// diagonal neighbour room's wall: the segments cross the partition between the rows along two rooms'
// walls, neither of which covers them alone.
bool hiddenByCoplanar(std::span<const Vec3> element, const ShadowPair& pair, std::span<const uint32_t> active);

// ---- Refinement of an obstructed pair's viewpoint polygon o (adaptive_refinement.cpp)

struct ObstructedTally {
    double bound = 0.0;
    bool unconverged = false;
    uint64_t evaluations = 0;
};

// The visible point factor at an element's corner, with what the point saw and its hider. Corners
// are pulled in by 1e-6 of the way to `towards` (a point inside the element): o is cut where blockers
// stand on it, and on such a cut the integrand jumps, so an exact corner would see either side. A
// corner is computed once and shared by the elements that meet there (a parent's corners and edge
// midpoints are its children's corners).
struct Corner {
    double f = 0.0;
    int hider = kNoHider;
    unsigned seen = 0;
    bool known = true;  // false: not evaluated yet (startRefinement's lazyCorners)
};

// How an element of the nested rule (order 1) splits: four ways (a triangle, or a quad at its edge
// midpoints and centre), or a quad two ways across its long edges' midpoints.
enum class Split : uint8_t { None, Quad4, QuadAcross01, QuadAcross12, Triangle4 };

// One element of a pair's viewpoint polygon o (a triangle or a convex quad) with its two rules (two
// Gauss rules, or the nested rule's two levels).
struct Element {
    std::array<Vec3, 4> v;
    std::array<Corner, 4> corner;
    // The nested rule's further points (order 1): F_vis at the centre, at the split's new corners on
    // the edges (mid[k] on edge k to k + 1, pulled in as corners are) and at its children's centres.
    Corner centre{0.0, kNoHider, 0, false};
    std::array<Corner, 4> mid{}, sub{};
    Split split = Split::None;  // set once the nested rule has its children's points
    uint8_t corners = 0;  // 3 or 4
    uint8_t depth = 0;
    bool settled = false;  // exact (no blocker in its shaft: the closed form) or proven hidden: never refined
    uint32_t activeBegin = 0, activeCount = 0;  // its blockers: Refinement::active[activeBegin, +activeCount)
    double high = 0.0;       // the higher rule
    double difference = 0.0;  // |high - low|
    double indicator = 0.0;  // what the element is charged against the pair's target
    std::span<const Vec3> span() const { return {v.data(), corners}; }
};

// A pair's refinement of ∫_o F_vis(x -> q) dA_x: the elements still refinable (a max-heap by
// indicator) and what the elements at maxDepth added.
struct Refinement {
    std::vector<Element> heap;
    std::vector<uint32_t> active;   // the elements' blocker lists, back to back (activeBlockers)
    // Elements with no blocker in their shaft (settle) take the centroid's point factor where its
    // a-priori bound meets this (0: the closed form always).
    double settleTarget = 0.0;
    double budget = 0.0;            // Σ indicators over heap
    double sum = 0.0, bound = 0.0;  // over the elements at maxDepth
    double worstAtDepth = 0.0;      // the largest indicator of those
    bool unconverged = false;       // one of those had an infinite indicator
    void clear() {  // keeps the heap's capacity
        heap.clear();
        active.clear();
        budget = sum = bound = worstAtDepth = 0.0;
        unconverged = false;
    }
};

// Starts `r` afresh with the elements `roots` (triangles and convex quads covering o): their corners,
// rules and indicators. acceptBelow > 0 (the element test's target): from order 2, an element whose
// rules of orders order - 1 and order agree to a quarter of it keeps those (see evaluateElement).
// lazyCorners (the cells of the event cuts, inside which the shadows' combinatorics do not change but
// for what the cuts leave to the refinement):
// a root's corners are evaluated only where its rule points see q hidden everywhere (the corners then
// decide whether one convex set hides all of it) or it is split (its children share them).
void startRefinement(const std::vector<std::vector<Vec3>>& roots, int order, int maxDepth, const ShadowPair& pair,
                     Scratch& s, ObstructedTally& tally, Refinement& r, double acceptBelow = 0.0,
                     bool lazyCorners = false);

// Refines the element with the largest indicator four ways until the indicators add up to at most
// `target` (a global budget: the error goes where it is cheapest to leave, shadow boundaries mostly),
// or, with `elementTest`, until every element's indicator is at most `target` (View3D's test), or
// every element left over it is at maxDepth. Returns the integral; the stated error (the indicators:
// a rule difference, 1/kKinkSafety of it across shadow boundaries, what an unproven hidden element
// could lose) goes to tally.bound.
double refine(Refinement& r, double target, int order, int maxDepth, const ShadowPair& pair, Scratch& s,
              ObstructedTally& tally, uint64_t evaluationLimit = 0, bool elementTest = false);

// ---- Obstructed pairs (adaptive_obstructed.cpp)

// A_i F_ij (i < j) with the candidate blockers by shadow clipping, to `target` (absolute, on A_i F_ij),
// capped by the unoccluded value `un`.
// `refinement`: working storage (a thread's, reused).
PairOutcome obstructedPair(const PairContext& ctx, size_t i, size_t j, const PairOutcome& un, double target,
                           const std::vector<uint32_t>& candidates, Scratch& scratch, AdaptiveStats& row,
                           Refinement& refinement, bool eventCuts, int obstructedOrder);

// A pair the culler says may be obstructed: row i, column j (i < j), its slot in the store.
struct ObstructedPair {
    uint32_t i, j, slot;
};

// The obstructed pairs, each computed (and recomputed by the row repair) to its share of T · min area.
struct ObstructedPairs {
    // The pairs at the full share, their unoccluded values and bounds taken from `store`.
    ObstructedPairs(std::vector<ObstructedPair> list, const PairStore& store);
    std::vector<ObstructedPair> pairs;      // in row order
    std::vector<PairOutcome> unobstructed;  // each pair's unoccluded value and bound: the cap
    std::vector<double> share;              // kObstructedShare, cut by the row repair
    std::vector<uint8_t> flags;             // 1 hidden, 2 unconverged, 4 escalated
};

// Pair k of `obstructed` to its share, into `store` and its flags; its shadow evaluations go to `total`
// under `tallyMutex`. Called from worker threads, one k at a time each.
void solveObstructed(const PairContext& ctx, double tolerance, ObstructedPairs& obstructed, size_t k,
                     PairStore& store, AdaptiveStats& total, std::mutex& tallyMutex);

// ---- Congruent pairs (adaptive_congruence.cpp)

// The pairs that are the same problem as an earlier one: their two patches (withBlockers: and the
// culler's candidate blockers) map onto that pair's by one rotation or reflection and a translation
// (within 16 length tolerances), so whatever integrates one gives the other's value.
struct CongruentPairs {
    std::vector<uint32_t> representative;  // per pair: itself, or the earlier pair whose value it takes
    std::vector<uint32_t> computed;        // the pairs that are their own representative, in order
};
// With `enabled` false (or withBlockers and no culler) every pair is its own representative.
CongruentPairs congruentPairs(const PairContext& ctx, std::span<const ObstructedPair> pairs, bool withBlockers,
                              int threads, bool enabled);
// Each pair of `pairs` that is not its own representative takes its representative's value and bound in
// `store`; returns how many did.
size_t copyFromRepresentatives(const CongruentPairs& classes, std::span<const ObstructedPair> pairs, PairStore& store);

// ---- Row repair (adaptive_row_repair.cpp)

// Recomputes, to a fraction of their targets, the pairs of the rows whose sums stray from 1 (see
// adaptive_row_repair.cpp), up to a few rounds; counts them in total.repairedPairs.
void repairRows(const PairContext& ctx, const AdaptiveOptions& options, ObstructedPairs& obstructed,
                PairStore& store, AdaptiveStats& total, std::mutex& tallyMutex);

}  // namespace ff::adaptive_detail
