#include "analytic/adaptive.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <unordered_map>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "analytic/polygon_polygon.h"
#include "core/closed_solids.h"
#include "core/error.h"
#include "core/occlusion_culler.h"
#include "core/parallel_rows.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff {

namespace {

// Stated error of the closed form, relative: the catalogue and enclosure tests measure ≤ 2e-14
// (tests/analytic); 1e-12 leaves room for the conditioning guard's 1e-13 target.
constexpr double kExactRelativeBound = 1e-12;
// Highest Gauss order tried before the closed form: an order-m rule costs m² point factors (~0.14 µs
// each here), the closed form of two quads ~3 µs (bench/results/kernels.csv), so beyond 4 it loses.
constexpr int kMaxRuleOrder = 4;
// Obstructed elements crossed by a shadow boundary accept the rules' difference only below this
// fraction of their target: measured on a room with a block (tests/analytic/adaptive_test.cpp), the
// error of the higher rule was up to 7x the difference there, and within 1x where nothing was hidden.
constexpr double kKinkSafety = 0.25;
// Levels of refinement before an element seen hidden at every point, by several blockers together,
// counts as hidden (one convex blocker or shell proves it at any level).
constexpr int kUnprovenHiddenDepth = 2;
// Obstructed pairs' share of T · min area: 1 (a quarter was tried: no better rows, 3x the time).
constexpr double kObstructedShare = 1.0;
// Weight of the corners' trapezoid rule against the higher Gauss rule (evaluateElement): on smooth
// integrands it errs about twice as much as the one-point rule, so half the difference matches.
constexpr double kCornerRuleWeight = 0.5;
// Tolerances below which obstructed pairs' viewpoint patches are cut along the shadows' critical
// planes (those of the order-2 rules): the 4×4 cube with a box at 5e-6 0.14 s against 2.7 s uncut (156
// pairs unconverged there), the Cornell box with blocks 0.84 s against 0.36 s; at 1e-4 (order 1) the
// cells cost more than they save (12×12 + box: 1.2 s against 0.75 s).
constexpr double kEventCutTolerance = 1e-5;
// Visible point factors an obstructed pair may take at order 1 without the event cuts before it starts
// again with them at order 2 (see obstructedPair).
constexpr uint64_t kOrderOneEvaluations = 4096;
// Fewer pairs than this are computed on one thread (see computeAdaptiveMatrix).
constexpr size_t kPairsForThreads = 64;
// Least distance between two polygons whose bounding spheres overlap, in units of the outer map's
// size, for the Gauss rules to be tried on them (else the closed form).
constexpr double kRuleClearance = 0.25;

struct PatchShape {
    double mapRadius;  // largest displacement per unit of the reference square (see gaussRuleBound)
    bool convexQuad;
    // Moments about the area centroid c, for the centroid rules' Taylor terms and bounds.
    glm::dmat3 moment{0.0};      // M = ∫ (x - c)(x - c)ᵀ dA
    double polarMoment = 0.0;    // J = tr M = ∫ |x - c|² dA
    double fourthMoment = 0.0;   // Q = ∫ |x - c|⁴ dA
    bool centrallySymmetric = false;  // odd moments about c vanish (parallelograms)
    double maxCoordinate = 0.0;  // max |coordinate| of a vertex (planeTolerance's float floor)
};

// M, J and Q exactly: Gauss order 3 is exact for degree 5 per direction on the triangles' collapsed
// squares, and |x - c|⁴ times the Duffy Jacobian has degree 5.
void momentsOf(const Patch& p, PatchShape& shape) {
    std::vector<AreaSample> samples;
    for (const auto& t : triangulatePolygon(p.vertices, p.normal)) {
        const Vec3 tri[3] = {p.vertices[size_t(t[0])], p.vertices[size_t(t[1])], p.vertices[size_t(t[2])]};
        polygonQuadrature(tri, p.normal, 3, samples);
    }
    for (const AreaSample& a : samples) {
        const Vec3 d = a.point - p.centroid;
        const double dd = dot(d, d);
        shape.moment += a.weight * glm::outerProduct(d, d);
        shape.polarMoment += a.weight * dd;
        shape.fourthMoment += a.weight * dd * dd;
    }
    const size_t n = p.vertices.size();
    shape.centrallySymmetric = n % 2 == 0;
    for (size_t k = 0; k < n / 2 && shape.centrallySymmetric; ++k) {
        const Vec3 mid = 0.5 * (p.vertices[k] + p.vertices[k + n / 2]);
        shape.centrallySymmetric = length(mid - p.centroid) <= 1e-12 * p.radius;
    }
}

PatchShape shapeOf(const Patch& p) {
    PatchShape shape{2.0 * p.radius, false};
    if (isConvexQuad(p.vertices, p.normal)) {
        const Vec3& a = p.vertices[0];
        const double e1 = 0.5 * std::max(length(p.vertices[1] - a), length(p.vertices[2] - p.vertices[3]));
        const double e2 = 0.5 * std::max(length(p.vertices[3] - a), length(p.vertices[2] - p.vertices[1]));
        shape.mapRadius = e1 + e2;
        shape.convexQuad = true;
    }
    // Otherwise Duffy fans from vertex 0: the collapsed square's derivatives are at most the fan's edge
    // lengths, half of them per unit of the reference coordinates; the bounding diameter bounds those.
    momentsOf(p, shape);
    return shape;
}

bool sharesVertex(const Patch& a, const Patch& b) {
    for (int x : a.vertexIds)
        for (int y : b.vertexIds)
            if (x == y) return true;
    return false;
}

// Convex polygons stored back to back: piece k is v[start[k], start[k+1]).
struct PolygonPool {
    std::vector<Vec3> v;
    std::vector<uint32_t> start{0};
    void clear() {
        v.clear();
        start.assign(1, 0);
    }
    size_t size() const { return start.size() - 1; }
    std::span<const Vec3> piece(size_t k) const { return {v.data() + start[k], start[k + 1] - start[k]}; }
    // Closes the vertices pushed since the last close as a piece (dropped when under 3).
    void close() {
        if (v.size() - start.back() >= 3)
            start.push_back(uint32_t(v.size()));
        else
            v.resize(start.back());
    }
};

// One plane of a shadow cone: inside is dot(normal, y - apex) > 0, normal unit.
struct ConePlane {
    Vec3 normal;
};

// Splits `poly` by the plane through `apex`: the part with d < 0 goes to `outside` (closed as a
// piece), the part with d > 0 to `inside`. Vertices within `tolerance` count as on the plane.
// Returns false when nothing is inside (then all of poly went outside).
bool splitByPlane(std::span<const Vec3> poly, const Vec3& apex, const Vec3& normal, double tolerance,
                  PolygonPool& outside, std::vector<Vec3>& inside) {
    const size_t n = poly.size();
    double d[64];
    std::vector<double> heap;
    double* dist = d;
    if (n > 64) {
        heap.resize(n);
        dist = heap.data();
    }
    bool anyIn = false, anyOut = false;
    for (size_t k = 0; k < n; ++k) {
        double s = dot(normal, poly[k] - apex);
        if (std::abs(s) <= tolerance) s = 0.0;
        dist[k] = s;
        anyIn |= s > 0.0;
        anyOut |= s < 0.0;
    }
    inside.clear();
    if (!anyIn) {
        outside.v.insert(outside.v.end(), poly.begin(), poly.end());
        outside.close();
        return false;
    }
    if (!anyOut) {
        inside.assign(poly.begin(), poly.end());
        return true;
    }
    for (size_t k = 0; k < n; ++k) {
        const size_t next = (k + 1) % n;
        const double da = dist[k], db = dist[next];
        if (da >= 0.0) inside.push_back(poly[k]);
        if (da <= 0.0) outside.v.push_back(poly[k]);
        if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
            const Vec3 x = poly[k] + (da / (da - db)) * (poly[next] - poly[k]);
            inside.push_back(x);
            outside.v.push_back(x);
        }
    }
    outside.close();
    if (inside.size() < 3) inside.clear();
    return !inside.empty();
}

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
    };
    std::vector<Prepared> prepared;
    BoundingSphere targetSphere{Vec3{0.0}, 0.0};  // of `target`
    double lengthTolerance;  // absolute, scene units
    // Back-face skipping (core/closed_solids.h): the scene's patches and solids, with the viewpoints'
    // patch; null without them.
    const ClosedSolids* solids = nullptr;
    const Patch* scenePatches = nullptr;
};

struct Scratch {
    PolygonPool pieces, next;
    std::vector<Vec3> current, spare, blocker, clipped;
    std::vector<ConePlane> cone;
    std::vector<AreaSample> samples;
    // Set by visiblePointFactor: the hider id of the one convex set that hid all of q from the point
    // (a blocker polygon or a convex solid: every cut was its), or kNoHider.
    int lastHider = -1;
};
constexpr int kNoHider = -1;

// Keeps the part of `poly` with lo <= dot(n, x - p) <= hi, into out.
void clipToSlab(std::span<const Vec3> poly, const Vec3& p, const Vec3& n, double lo, double hi,
                std::vector<Vec3>& tmp, std::vector<Vec3>& out) {
    auto clip = [&](std::span<const Vec3> in, double sign, double offset, std::vector<Vec3>& res) {
        // keeps sign * (dot(n, x - p) - offset) >= 0
        res.clear();
        const size_t m = in.size();
        for (size_t k = 0; k < m; ++k) {
            const Vec3& a = in[k];
            const Vec3& b = in[(k + 1) % m];
            const double da = sign * (dot(n, a - p) - offset), db = sign * (dot(n, b - p) - offset);
            if (da >= 0.0) res.push_back(a);
            if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) res.push_back(a + (da / (da - db)) * (b - a));
        }
    };
    clip(poly, 1.0, lo, tmp);
    if (tmp.size() < 3) {
        out.clear();
        return;
    }
    clip(tmp, -1.0, hi, out);
    if (out.size() < 3) out.clear();
}

// Heights of b's vertices above a's plane: lowest and highest.
struct Heights {
    double lo, hi;
};
Heights heightsOver(const Patch& a, const Patch& b) {
    Heights h{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const Vec3& v : b.vertices) {
        const double t = dot(a.normal, v - a.centroid);
        h.lo = std::min(h.lo, t);
        h.hi = std::max(h.hi, t);
    }
    return h;
}

// F(dA_x -> visible part of q): q minus every blocker's shadow cone from x, by Lambert's contour sum
// on each convex piece left.
void prepareBlockers(ShadowPair& pair) {
    const Patch& q = *pair.inner;
    std::vector<Vec3> tmp, clipped;
    pair.prepared.clear();
    for (const Patch* b : pair.blockers) {
        const auto [lo, hi] = heightsOver(q, *b);
        if (!(hi > pair.lengthTolerance)) continue;  // on or behind q's plane: hides nothing of q
        const bool skip = pair.solids && pair.solids->backFacesSkippable(size_t(pair.outer - pair.scenePatches),
                                                                         size_t(b - pair.scenePatches));
        // Hider ids: convex solids by their group, other blockers one each (after the groups).
        int hider = static_cast<int>(pair.prepared.size()) + (1 << 20);
        if (pair.solids) {
            const int shell = pair.solids->convexShell(size_t(b - pair.scenePatches));
            hider = shell >= 0 ? shell : static_cast<int>(pair.solids->shellCount() + size_t(b - pair.scenePatches));
        }
        if (lo >= pair.lengthTolerance) {
            pair.prepared.push_back({b, b->vertices, hi, skip, hider});
        } else {
            clipToSlab(b->vertices, q.centroid, q.normal, pair.lengthTolerance,
                       std::numeric_limits<double>::infinity(), tmp, clipped);
            if (clipped.size() < 3) continue;
            pair.prepared.push_back({b, clipped, hi, skip, hider});
        }
        pair.prepared.back().sphere = vertexBoundingSphere(pair.prepared.back().vertices);
    }
    // The target's bounding sphere, for the per-viewpoint cone test.
    if (!pair.target.empty()) pair.targetSphere = vertexBoundingSphere(pair.target);
}

// Whether the cones from x around two spheres can share a direction: the angle between the centres
// against the sum of the half-angles, in cosines (no trigonometry), with 1e-9 of slack.
bool conesMayOverlap(const Vec3& x, const BoundingSphere& a, const BoundingSphere& b) {
    const Vec3 u = a.centre - x, w = b.centre - x;
    const double lu = length(u), lw = length(w);
    if (!(lu > a.radius) || !(lw > b.radius)) return true;
    const double s1 = a.radius / lu, s2 = b.radius / lw;
    const double k1 = std::sqrt(1.0 - s1 * s1), k2 = std::sqrt(1.0 - s2 * s2);
    const double cosSum = k1 * k2 - s1 * s2;  // cos(β1 + β2), both half-angles below π/2
    if (cosSum <= -1.0 + 1e-9) return true;
    return dot(u, w) / (lu * lw) >= cosSum - 1e-9;
}

// What a viewpoint saw: bits of kShadowed (some of q hidden), kVisible (some of q left).
constexpr unsigned kShadowed = 1, kVisible = 2;

double visiblePointFactor(const Vec3& x, const ShadowPair& pair, Scratch& s, unsigned& seen) {
    const Patch& q = *pair.inner;
    const Vec3 nq = q.normal;
    const double height = dot(nq, x - q.centroid);  // x above q's plane
    // On or behind q's plane (a corner on the crease of two walls): q is seen edge-on, which says nothing
    // about shadows either way.
    s.lastHider = kNoHider;
    if (!(height > 0.0)) return 0.0;
    bool shadowed = false;
    int cutter = kNoHider;  // the hider of every blocker that cut something, while there is one
    bool severalCutters = false;
    const double tol = pair.lengthTolerance;
    s.pieces.clear();
    s.pieces.v.assign(pair.target.begin(), pair.target.end());
    s.pieces.close();
    for (const ShadowPair::Prepared& prep : pair.prepared) {
        if (s.pieces.size() == 0) break;
        const Patch* b = prep.patch;
        // Seen edge-on from x the blocker hides nothing of positive measure.
        const double side = dot(b->normal, x - b->centroid);
        if (std::abs(side) <= tol) continue;
        // Seen from behind, a closed solid's face is never the first it meets (core/closed_solids.h).
        if (prep.skipBackFacing && side < 0.0) continue;
        if (!conesMayOverlap(x, prep.sphere, pair.targetSphere)) continue;
        // Only the part between q's plane and x can block a ray from x to q.
        if (prep.maxHeight < height - tol) {
            s.clipped.assign(prep.vertices.begin(), prep.vertices.end());
        } else {
            clipToSlab(prep.vertices, q.centroid, nq, -std::numeric_limits<double>::infinity(), height - tol, s.spare,
                       s.clipped);
            if (s.clipped.size() < 3) continue;
        }
        // The cone's planes through x and each edge, oriented so the blocker's interior is inside.
        s.cone.clear();
        Vec3 mid{0.0};
        for (const Vec3& w : s.clipped) mid += w;
        mid /= double(s.clipped.size());
        const size_t m = s.clipped.size();
        double orient = 0.0;
        for (size_t e = 0; e < m; ++e) {
            const Vec3 nrm = cross(s.clipped[e] - x, s.clipped[(e + 1) % m] - x);
            const double len = length(nrm);
            if (!(len > tol * tol)) continue;
            const Vec3 unit = nrm / len;
            const double t = dot(unit, mid - x);
            if (std::abs(t) > std::abs(orient)) orient = t;
            s.cone.push_back({unit});
        }
        if (s.cone.size() < 3 || orient == 0.0) continue;
        if (orient < 0.0)
            for (ConePlane& c : s.cone) c.normal = -c.normal;
        // Cut every piece: what lies outside some plane stays visible, what is inside all is shadow.
        s.next.clear();
        bool cut = false;
        for (size_t k = 0; k < s.pieces.size(); ++k) {
            const std::span<const Vec3> piece = s.pieces.piece(k);
            s.current.assign(piece.begin(), piece.end());
            for (const ConePlane& c : s.cone) {
                if (!splitByPlane(s.current, x, c.normal, tol, s.next, s.spare)) {
                    s.current.clear();
                    break;
                }
                std::swap(s.current, s.spare);
            }
            cut |= !s.current.empty();
        }
        if (cut) {
            severalCutters |= cutter != kNoHider && cutter != prep.hider;
            cutter = prep.hider;
        }
        shadowed |= cut;
        std::swap(s.pieces, s.next);
    }
    if (s.pieces.size() == 0 && !severalCutters) s.lastHider = cutter;
    seen |= (shadowed ? kShadowed : 0u) | (s.pieces.size() > 0 ? kVisible : 0u);
    double sum = 0.0;
    for (size_t k = 0; k < s.pieces.size(); ++k)
        sum += pointToPolygonFormFactor(x, pair.viewNormal, s.pieces.piece(k), nq);
    return sum;
}

struct ObstructedTally {
    double bound = 0.0;
    bool unconverged = false;
    uint64_t evaluations = 0;
};

// Range of the values seen over an element, and whether one convex set hid q from every point.
struct Range {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    int hider = -2;  // -2 none yet, kNoHider when the points disagree or one was not provably hidden
    void add(double v, int pointHider) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        hider = hider == -2 ? pointHider : (hider == pointHider ? hider : kNoHider);
    }
};

double ruleOverElement(std::span<const Vec3> element, int order, const ShadowPair& pair, Scratch& s,
                       ObstructedTally& tally, unsigned& seen, Range& range) {
    std::vector<AreaSample>& samples = s.samples;
    samples.clear();
    polygonQuadrature(element, pair.outer->normal, order, samples);
    // visiblePointFactor reuses the scratch buffers but not `samples`: copy before the loop.
    thread_local std::vector<AreaSample> local;
    local.assign(samples.begin(), samples.end());
    double sum = 0.0;
    for (const AreaSample& a : local) {
        const double f = visiblePointFactor(a.point, pair, s, seen);
        range.add(f, s.lastHider);
        sum += a.weight * f;
    }
    tally.evaluations += local.size();
    return sum;
}

// The visible point factor at an element's corner, with what the point saw and its hider. Corners
// are pulled in by 1e-6 of the way to `towards` (a point inside the element): o is cut where blockers
// stand on it, and on such a cut the integrand jumps, so an exact corner would see either side. A
// corner is computed once and shared by the elements that meet there (a parent's corners and edge
// midpoints are its children's corners).
struct Corner {
    double f = 0.0;
    int hider = kNoHider;
    unsigned seen = 0;
};

Corner cornerAt(const Vec3& v, const Vec3& towards, const ShadowPair& pair, Scratch& s, ObstructedTally& tally) {
    Corner c;
    c.f = visiblePointFactor(v + 1e-6 * (towards - v), pair, s, c.seen);
    c.hider = s.lastHider;
    ++tally.evaluations;
    return c;
}

// One element of a pair's viewpoint polygon o (a triangle or a convex quad) with its two rules.
struct Element {
    std::array<Vec3, 4> v;
    std::array<Corner, 4> corner;
    uint8_t corners = 0;  // 3 or 4
    uint8_t depth = 0;
    double high = 0.0;       // the higher rule
    double difference = 0.0;  // |high - low|
    double indicator = 0.0;  // what the element is charged against the pair's target
    std::span<const Vec3> span() const { return {v.data(), corners}; }
};


// Rules and corners over one element; the indicator says how much of the target its error may take:
// the difference where nothing was hidden (the integrand is smooth there, as far as the points tell),
// 1/kKinkSafety of it where a shadow boundary crosses (kinks, on which two rules can agree by chance),
// the element's area times the range of the values seen where a corner sees what no rule point sees
// (a shadow or a window the rules cannot have integrated), and for elements hidden at every point 0
// or infinity (below).
Element evaluateElement(const std::array<Vec3, 4>& v, const std::array<Corner, 4>& corner, size_t corners, int depth,
                        int order, const ShadowPair& pair, Scratch& s, ObstructedTally& tally) {
    Element e;
    e.v = v;
    e.corner = corner;
    e.corners = uint8_t(corners);
    e.depth = uint8_t(depth);
    unsigned seen = 0;
    Range range;
    const double low = ruleOverElement(e.span(), order, pair, s, tally, seen, range);
    e.high = ruleOverElement(e.span(), order + 1, pair, s, tally, seen, range);
    e.difference = std::abs(e.high - low);
    unsigned cornerSeen = 0;
    double cornerMean = 0.0;
    for (size_t k = 0; k < corners; ++k) {
        range.add(corner[k].f, corner[k].hider);
        cornerSeen |= corner[k].seen;
        cornerMean += corner[k].f;
    }
    cornerMean /= double(corners);
    // With the one-point rule as the lower (order 1), the corners' rule too (area times their mean: the
    // trapezoid rule, degree 1 as the one-point rule, with about twice its error on smooth integrands)
    // against the higher rule: half their difference is about the rules' own where the integrand is
    // smooth, and much more where it falls steeply at an edge the rule points do not reach (a viewpoint
    // patch under a shelf standing on its wall: F_vis drops from 2.4e-3 to 0 within 0.06 m of the
    // shelf, 10% of the pair, the Gauss rules agreeing to 1e-6). From order 2 on the trapezoid rule is
    // the far less accurate one and would drive the refinement (the blocker scene at 1e-6: 0.5 ms to
    // 190 ms), so there the rules' difference stands alone.
    if (order == 1) {
        const double cornerRule = length(areaVector(e.span())) * cornerMean;
        e.difference = std::max(e.difference, kCornerRuleWeight * std::abs(e.high - cornerRule));
    }
    constexpr double kMust = std::numeric_limits<double>::infinity();
    if (cornerSeen & ~seen)
        e.indicator = std::max(e.difference / kKinkSafety, length(areaVector(e.span())) * (range.hi - range.lo));
    else if (!(seen & kShadowed))
        e.indicator = e.difference;
    else if (!(seen & kVisible)) {
        // Hidden at every point. By one convex set at all corners (and the rule points), the element is
        // hidden from every point (ClosedSolids::convexShell): exactly 0. Otherwise (several blockers
        // hide q together) a gap between them could open inside it; such elements are looked at
        // kUnprovenHiddenDepth levels down before they count as hidden. (Charging them their unoccluded
        // share instead refines every such region to maxDepth: 30 s for the 30-patch Cornell box.)
        e.indicator = range.hider >= 0 || depth >= kUnprovenHiddenDepth ? 0.0 : kMust;
    }
    else
        e.indicator = e.difference / kKinkSafety;
    return e;
}

// A pair's refinement of ∫_o F_vis(x -> q) dA_x: the elements still refinable (a max-heap by
// indicator) and what the elements at maxDepth added.
struct Refinement {
    std::vector<Element> heap;
    double budget = 0.0;            // Σ indicators over heap
    double sum = 0.0, bound = 0.0;  // over the elements at maxDepth
    bool unconverged = false;       // one of those had an infinite indicator
    void clear() {  // keeps the heap's capacity
        heap.clear();
        budget = sum = bound = 0.0;
        unconverged = false;
    }
};

bool lessIndicator(const Element& a, const Element& b) {
    return a.indicator < b.indicator;
}

void pushElement(Refinement& r, const Element& e, int maxDepth) {
    if (e.depth >= maxDepth) {
        r.sum += e.high;
        r.bound += std::isinf(e.indicator) ? e.difference : e.indicator;
        r.unconverged = r.unconverged || std::isinf(e.indicator);
        return;
    }
    r.budget += e.indicator;
    r.heap.push_back(e);
    std::push_heap(r.heap.begin(), r.heap.end(), lessIndicator);
}

void startRefinement(const std::vector<std::vector<Vec3>>& roots, int order, int maxDepth, const ShadowPair& pair,
                     Scratch& s, ObstructedTally& tally, Refinement& r) {
    r.clear();
    for (const auto& root : roots) {
        std::array<Vec3, 4> v{};
        std::copy(root.begin(), root.end(), v.begin());
        Vec3 centre{0.0};
        for (const Vec3& x : root) centre += x;
        centre /= double(root.size());
        std::array<Corner, 4> c{};
        for (size_t k = 0; k < root.size(); ++k) c[k] = cornerAt(v[k], centre, pair, s, tally);
        pushElement(r, evaluateElement(v, c, root.size(), 0, order, pair, s, tally), maxDepth);
    }
}

// Refines the element with the largest indicator four ways until the indicators add up to at most
// `target` (a global budget: the error goes where it is cheapest to leave, shadow boundaries mostly),
// or every element left over it is at maxDepth. Returns the integral; the stated error (the
// indicators: a rule difference, 1/kKinkSafety of it across shadow boundaries, what an unproven
// hidden element could lose) goes to tally.bound.
double refine(Refinement& r, double target, int order, int maxDepth, const ShadowPair& pair, Scratch& s,
              ObstructedTally& tally, uint64_t evaluationLimit = 0) {
    auto& heap = r.heap;
    // Refine while the indicators exceed the target, unless the elements already at maxDepth alone do
    // (then nothing can meet it: the pair is reported unconverged), or the evaluations pass
    // evaluationLimit (when not 0: the caller gives up on this rule; the pair is then unconverged).
    while (!heap.empty() && r.budget + r.bound > target && r.bound < target) {
        if (!(heap.front().indicator > 0.0)) break;  // nothing left worth refining
        if (evaluationLimit != 0 && tally.evaluations > evaluationLimit) {
            tally.unconverged = true;
            return 0.0;
        }
        std::pop_heap(heap.begin(), heap.end(), lessIndicator);
        const Element e = heap.back();
        heap.pop_back();
        r.budget -= e.indicator;
        // Four children; their corners are the parent's and the edge midpoints (and, for a quad, its
        // centre), each evaluated once.
        std::array<std::array<Vec3, 4>, 4> child{};
        std::array<std::array<Corner, 4>, 4> childCorner{};
        const std::array<Corner, 4>& pc = e.corner;
        if (e.corners == 4) {
            const Vec3 &a = e.v[0], &b = e.v[1], &c = e.v[2], &d = e.v[3];
            const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), cd = 0.5 * (c + d), da = 0.5 * (d + a);
            const Vec3 m = 0.25 * (a + b + c + d);
            const Corner cab = cornerAt(ab, m, pair, s, tally), cbc = cornerAt(bc, m, pair, s, tally),
                         ccd = cornerAt(cd, m, pair, s, tally), cda = cornerAt(da, m, pair, s, tally),
                         cm = cornerAt(m, m, pair, s, tally);
            child = {{{a, ab, m, da}, {ab, b, bc, m}, {m, bc, c, cd}, {da, m, cd, d}}};
            childCorner = {{{pc[0], cab, cm, cda}, {cab, pc[1], cbc, cm}, {cm, cbc, pc[2], ccd}, {cda, cm, ccd, pc[3]}}};
        } else {
            const Vec3 &a = e.v[0], &b = e.v[1], &c = e.v[2];
            const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
            const Vec3 m = (a + b + c) / 3.0;
            const Corner cab = cornerAt(ab, m, pair, s, tally), cbc = cornerAt(bc, m, pair, s, tally),
                         cca = cornerAt(ca, m, pair, s, tally);
            child = {{{a, ab, ca, Vec3{0.0}}, {ab, b, bc, Vec3{0.0}}, {ca, bc, c, Vec3{0.0}}, {ab, bc, ca, Vec3{0.0}}}};
            childCorner = {{{pc[0], cab, cca, Corner{}}, {cab, pc[1], cbc, Corner{}}, {cca, cbc, pc[2], Corner{}},
                            {cab, cbc, cca, Corner{}}}};
        }
        for (size_t k = 0; k < 4; ++k)
            pushElement(r, evaluateElement(child[k], childCorner[k], e.corners, e.depth + 1, order, pair, s, tally),
                        maxDepth);
        // An infinite indicator subtracted from an infinite budget leaves NaN: recount then.
        if (!std::isfinite(r.budget)) {
            r.budget = 0.0;
            for (const Element& x : heap) r.budget += x.indicator;
        }
    }
    double sum = r.sum, bound = r.bound;
    for (const Element& e : heap) {
        sum += e.high;
        bound += std::isinf(e.indicator) ? e.difference : e.indicator;
    }
    tally.bound += bound;
    if (r.budget + r.bound > target || r.unconverged) tally.unconverged = true;
    return sum;
}

struct PairOutcome {
    double g = 0.0;      // A_i F_ij
    double bound = 0.0;  // on |g - exact|
};

// Unobstructed separated pair by Gauss rules of the point factor over o: orders m and m + 1 from the
// predicted one, keeping the higher while the two differ by more than the target; their difference is
// the stated error (the rules converge like ρ^(-2m), ρ ≈ 4 d / mapRadius, so the kept rule's error is
// about ρ^(-2) of it). Returns the order kept, 0 when the closed form would be cheaper.
int ruleFor(const Patch& o, const Patch& q, const PatchShape& shape, double distance, double target, PairOutcome& out,
            AdaptiveStats& stats) {
    const size_t pieces = shape.convexQuad ? 1 : o.vertices.size() - 2;
    // Predicted start: g ≈ A_o A_q / (π d²) and error_m ≈ g ρ^(-2m).
    const double rho = 4.0 * distance / shape.mapRadius;
    int m = 1;
    const double g = o.area * q.area / (std::numbers::pi * distance * distance);
    for (double e = g / (rho * rho); m < kMaxRuleOrder && e > target; e /= rho * rho) ++m;
    auto rule = [&](int order) {
        stats.pointEvaluations += uint64_t(order * order) * pieces;
        return integrateOverPolygon(o.vertices, o.normal, order, [&](const Vec3& x) {
            return pointToPolygonFormFactor(x, o.normal, q.vertices, q.normal);
        });
    };
    double low = rule(m);
    for (; m <= kMaxRuleOrder; ++m) {
        const double high = rule(m + 1);
        // From one point to four the rules can agree by chance: there the kept rule's error was measured
        // up to 2.04x the difference (cube n=6, tests), so the stated bound is 4x; from order 2 on it was
        // at most 0.35x.
        const double difference = (m == 1 ? 4.0 : 1.0) * std::abs(high - low);
        if (difference <= target) {
            out.g = std::max(0.0, high);
            out.bound = difference;
            return m + 1;
        }
        low = high;
    }
    return 0;
}

}  // namespace

double visiblePointFactor(const Vec3& point, const Vec3& normal, const Patch& target,
                          std::span<const Patch* const> blockers, double lengthTolerance) {
    ShadowPair pair;
    pair.viewNormal = normal;
    pair.inner = &target;
    pair.target = target.vertices;
    pair.blockers.assign(blockers.begin(), blockers.end());
    pair.lengthTolerance = lengthTolerance;
    prepareBlockers(pair);
    Scratch scratch;
    unsigned seen = 0;
    return visiblePointFactor(point, pair, scratch, seen);
}

double gaussRuleBound(double mapRadius, bool convexQuad, double outerArea, double innerArea, double gap, double span,
                      int order, double ellipse) {
    if (!(gap > 0.0) || !(mapRadius > 0.0) || !(ellipse > 2.0)) return std::numeric_limits<double>::infinity();
    // Bernstein polyellipse E_ρ × E_ρ of the reference square, ρ = b + sqrt(b² + 1): its points move off
    // the polygon by at most δ = (sqrt(1 + b²) - 1) r along the plane and ε = b r off it. With ε = gap/c
    // the complexified r = R + iI between the two keeps |r·r| >= |R|² - |I|² >= (gap - δ)² - ε² > 0.
    const double b = gap / (ellipse * mapRadius);
    const double root = std::sqrt(b * b + 1.0);
    const double rho = b + root;
    const double delta = (root - 1.0) * mapRadius, eps = b * mapRadius;
    const double near = (gap - delta) * (gap - delta) - eps * eps;
    if (!(near > 0.0)) return std::numeric_limits<double>::infinity();
    // Point factor f(x) = ∫_q (n_o·r)(n_q·r) / (π (r·r)²) dA: |n·r| <= |R| + |I| <= span + δ + ε.
    const double reach = span + delta + eps;
    const double m = innerArea * reach * reach / (std::numbers::pi * near * near);
    // Duffy fans: the Jacobian u·2A grows to (1 + b) of its real maximum on the ellipse.
    const double jacobian = convexQuad ? 1.0 : 1.0 + b;
    // Trefethen (SIAM Review 2008, Thm 4.5) per direction for n points: (64/15) M ρ^(2-2n) / (ρ² - 1); the
    // tensor rule adds both directions, each over a reference length 2 (factor 4 on the square of
    // area 4, whose map carries A_o / 4).
    return outerArea * jacobian * (64.0 / 15.0) * m * std::pow(rho, 2.0 - 2.0 * order) / (rho * rho - 1.0);
}

namespace {

// Everything the pairs share: the scene, the patches' parameter maps, the culler, tolerances.
struct PairContext {
    const Scene& scene;
    std::vector<PatchShape> shapes;
    std::unique_ptr<OcclusionCuller> culler;
    std::unique_ptr<ClosedSolids> solids;
    int obstructedOrder = 1;
    int maxDepth = 8;
    double lengthTolerance = 0.0;
    bool eventCuts = false;  // cut o along the shadows' critical planes (see obstructedPair)
};

// Where the rays from `apex` through a and b meet o's plane (point c, normal n): the segment of o's
// plane on which a critical plane through apex, a and b is a real event. False where a ray runs
// parallel to the plane or away from it: then the event reaches infinitely far, and the caller cuts.
bool eventSegment(const Vec3& apex, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n, Vec3& pa, Vec3& pb) {
    const double h = dot(n, c - apex);
    const double da = dot(n, a - apex), db = dot(n, b - apex);
    if (!(h * da > 0.0) || !(h * db > 0.0)) return false;
    pa = apex + (h / da) * (a - apex);
    pb = apex + (h / db) * (b - apex);
    return true;
}

// A_i F_ij for i < j and its bound, to `target` (absolute, on A_i F_ij), tallying into `row`.
// The pair's points: the smaller parameter map carries them.
size_t outerOf(const PairContext& ctx, size_t i, size_t j) {
    return ctx.shapes[i].mapRadius <= ctx.shapes[j].mapRadius ? i : j;
}


// Unoccluded A_i F_ij (i < j) to `target` (absolute, on A_i F_ij), tallying into `row`. front: no
// vertex of either polygon behind the other's plane (then the kernel has no clipping kink).
//
// The cheapest rules come with an a-priori bound. Over the region where both cosines are positive,
// the kernel K(x, y) = k(y - x), k(r) = (n_o·r)(-n_q·r) / (π |r|⁴), has |v·D²k(r) v| <= 6 |v|² / (π |r|⁴)
// for every direction v (the maximum of a homogeneous function of degree -2 with unit-vector
// cosines, reached along r: (1 + t)^-2 has second derivative 6). The midpoint rule at the area
// centroids has no linear error term, so with d the gap between the bounding spheres (a lower bound on
// |y - x| over the segments the Taylor remainder runs along) and J = ∫|x - c|² dA:
//   centroid × centroid:           |A_o A_q k(c_q - c_o) - g| <= 3 (A_q J_o + A_o J_q) / (π d⁴);
//   centroid × the exact contour:  |A_o F(c_o -> q) - g|      <= 3 A_q J_o / (π d⁴)  (the point factor's
//                                   Hessian is bounded by A_q times the kernel's).
PairOutcome unobstructedPair(const PairContext& ctx, size_t i, size_t j, bool front, double target,
                             AdaptiveStats& row) {
    const auto& p = ctx.scene.patches;
    const auto& shapes = ctx.shapes;
    const size_t o = outerOf(ctx, i, j), q = o == i ? j : i;
    const Patch& po = p[o];
    const Patch& pq = p[q];
    PairOutcome un;
    const Vec3 r = pq.centroid - po.centroid;
    const double rr = dot(r, r);
    const double centreDistance = std::sqrt(rr);
    const double gap = centreDistance - po.radius - pq.radius;
    if (front && gap > 0.0) {
        const double d4 = gap * gap * gap * gap;
        // Second-order Taylor at the centroids: g ≈ A_o A_q k(r) + ½ tr(D²k(r) (A_q M_o + A_o M_q)) with
        // a = n_o, b = -n_q, u = a·r, w = b·r, D²k = [G(abᵀ + baᵀ) + u(b∇Gᵀ + ∇G bᵀ) + w(a∇Gᵀ + ∇G aᵀ)
        // + uw D²G] / π, G = |r|⁻⁴. The remainder: fourth order when both polygons are centrally
        // symmetric (the third-order term then integrates to 0), |D⁴k| <= 120/(π|r|⁶); else third,
        // |D³k| <= 24/(π|r|⁵) (the maxima of (1+t)^-2's derivatives, as for the 6 above), with
        // W4 = ∫∫|w|⁴ = A_q Q_o + A_o Q_q + 2 J_o J_q + 4 tr(M_o M_q) and ∫∫|w|³ <= sqrt(W2 W4).
        const PatchShape& so = shapes[o];
        const PatchShape& sq = shapes[q];
        const Vec3 a = po.normal, b = -pq.normal;
        const double u = dot(a, r), w = dot(b, r);
        const double inv = 1.0 / rr, G = inv * inv;
        const glm::dmat3 m = pq.area * so.moment + po.area * sq.moment;
        const Vec3 mr = m * r;
        const double trace = m[0][0] + m[1][1] + m[2][2];
        const double trHM = 2.0 * G * dot(a, m * b) - 8.0 * G * inv * (u * dot(b, mr) + w * dot(a, mr)) +
                            u * w * G * inv * (-4.0 * trace + 24.0 * inv * dot(r, mr));
        const double value = po.area * pq.area * u * w * G / std::numbers::pi;
        const double correction = 0.5 * trHM / std::numbers::pi;
        const double w2 = pq.area * so.polarMoment + po.area * sq.polarMoment;
        double traceMM = 0.0;
        for (int x = 0; x < 3; ++x)
            for (int y = 0; y < 3; ++y) traceMM += so.moment[x][y] * sq.moment[y][x];
        const double w4 = pq.area * so.fourthMoment + po.area * sq.fourthMoment +
                          2.0 * so.polarMoment * sq.polarMoment + 4.0 * traceMM;
        const double remainder = so.centrallySymmetric && sq.centrallySymmetric
                                     ? 5.0 * w4 / (std::numbers::pi * d4 * gap * gap)
                                     : 4.0 * std::sqrt(w2 * w4) / (std::numbers::pi * d4 * gap);
        const double byCentroids = std::min(remainder, 3.0 * w2 / (std::numbers::pi * d4) + std::abs(correction));
        if (byCentroids <= target) {
            ++row.centroidPairs;
            return {std::max(0.0, value + correction), byCentroids};
        }
        // The exact contour from the centroid of the polygon whose J weighs less.
        const bool outerO = pq.area * shapes[o].polarMoment <= po.area * shapes[q].polarMoment;
        const Patch& from = outerO ? po : pq;
        const Patch& to = outerO ? pq : po;
        const double byPoint = 3.0 * to.area * shapes[outerO ? o : q].polarMoment / (std::numbers::pi * d4);
        if (byPoint <= target) {
            const double g = from.area * pointToPolygonFormFactor(from.centroid, from.normal, to.vertices, to.normal);
            ++row.centroidPointPairs;
            ++row.pointEvaluations;
            return {std::max(0.0, g), byPoint};
        }
    }
    int order = 0;
    // Rules are also tried on pairs whose bounding spheres overlap if their centres are apart by more
    // than 3/4 of the outer map's size (ρ >= 3) and the polygons are apart by a quarter of it: closer,
    // two low orders can agree by chance (parallel squares 1e-6 apart, strips of aspect 1e3: tests),
    // and where they touch without sharing a vertex (a shelf's side face on a wall, meeting a wall
    // patch along part of its edge) the point factor has a log singularity on the contact: the rules
    // agreed to 4e-6 there, 3.2e-4 off.
    if (front && (gap > 0.0 || (!sharesVertex(po, pq) && 4.0 * centreDistance >= 3.0 * shapes[o].mapRadius &&
                                polygonDistance(po.vertices, po.normal, pq.vertices, pq.normal) >=
                                    kRuleClearance * shapes[o].mapRadius)))
        order = ruleFor(po, pq, shapes[o], centreDistance, target, un, row);
    if (order > 0) {
        ++row.rulePairs;
        ++row.orderCounts[order];
    } else {
        // Extended precision only where the entry's target asks for it: a grazing crease's contour
        // sum cancels to ~1e-10 in double, within any target here, and binary128 took 12 ms a pair.
        double rounding = 0.0;
        un.g = exactAreaFormFactorWithin(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal, 0.5 * target,
                                         rounding);
        un.bound = kExactRelativeBound * un.g + rounding;
        ++row.exactPairs;
    }
    return un;
}

// How patches i and j face each other: not at all (one wholly behind the other's plane: they exchange
// nothing), in part, or in front (neither polygon reaches behind the other's plane). patchEntirelyBehind
// both ways and the clipping test from one pass over the vertices, with planeTolerance's value (from the
// precomputed coordinates).
enum class Facing { None, Partly, Front };

Facing facingOf(const PairContext& ctx, size_t i, size_t j) {
    const Patch& a = ctx.scene.patches[i];
    const Patch& b = ctx.scene.patches[j];
    const double tol = planeTolerance(a.radius, ctx.shapes[i].maxCoordinate, b.radius, ctx.shapes[j].maxCoordinate);
    const Heights hab = heightsOver(a, b);
    if (hab.hi <= tol) return Facing::None;
    const Heights hba = heightsOver(b, a);
    if (hba.hi <= tol) return Facing::None;
    return hab.lo >= -tol && hba.lo >= -tol ? Facing::Front : Facing::Partly;
}

// The visible part of A_o F_oq over o's part `viewpoints` in front of q: o cut along the blockers
// standing on it (and, with eventCuts, along the shadows' critical planes), then refined to `target`
// with rules of `order` (see refine for evaluationLimit).
// `tol`: the pair's planeTolerance.
double obstructedIntegral(const Patch& po, const std::vector<Vec3>& viewpoints, const ShadowPair& pair, double tol,
                          double target, bool eventCuts, int order, uint64_t evaluationLimit, const PairContext& ctx,
                          Scratch& scratch, Refinement& refinement, ObstructedTally& tally) {
    const double lengthTolerance = ctx.lengthTolerance;
    // Blockers that touch or cross o's plane (a box standing on the floor o) make the integrand
    // jump where they meet o: under the box nothing is seen. No rule point need fall in a small
    // footprint, so o is first cut along the planes of those blockers, and every jump lies on the
    // elements' edges.
    PolygonPool cut, next;
    cut.v = viewpoints;
    cut.close();
    std::vector<Vec3> inside;
    auto cutAlong = [&](const Vec3& point, const Vec3& normal) {
        next.clear();
        for (size_t k = 0; k < cut.size(); ++k) {
            if (splitByPlane(cut.piece(k), point, normal, lengthTolerance, next, inside)) {
                next.v.insert(next.v.end(), inside.begin(), inside.end());
                next.close();
            }
        }
        std::swap(cut, next);
    };
    for (const Patch* b : pair.blockers) {
        const auto [lo, hi] = heightsOver(po, *b);
        if (lo > tol || hi < -tol || std::abs(dot(b->normal, po.normal)) > 1.0 - 1e-12) continue;
        cutAlong(b->centroid, b->normal);
    }
    if (eventCuts) {
        // At tight tolerances, also along the planes where a shadow's combinatorics change as the
        // viewpoint moves: through a blocker edge and a target vertex (a shadow edge passes the
        // vertex), through a blocker vertex and a target edge (a shadow vertex crosses the edge),
        // and a blocker's own plane (it turns edge-on): there F_vis has kinks, which refinement
        // meets only at O(h³) per element; between them it is smooth. Only planes whose event
        // segment on o's plane comes near o. (Events between two blockers' shadows are left to
        // the refinement.)
        const Vec3 c = po.centroid, nrm = po.normal;
        const std::vector<Vec3>& t = pair.target;
        auto consider = [&](const Vec3& apex, const Vec3& a, const Vec3& b) {
            Vec3 normal = cross(a - apex, b - apex);
            const double len = length(normal);
            if (!(len > 0.0)) return;
            Vec3 pa, pb;
            // A segment that stays outside o's bounding ball cannot meet o.
            if (eventSegment(apex, a, b, c, nrm, pa, pb) && pointSegmentDistance(c, pa, pb) > po.radius) return;
            cutAlong(apex, normal / len);
        };
        for (const ShadowPair::Prepared& prep : pair.prepared) {
            const std::vector<Vec3>& bv = prep.vertices;
            const size_t m = bv.size();
            cutAlong(prep.patch->centroid, prep.patch->normal);  // splits only the pieces it crosses
            for (size_t e = 0; e < m; ++e)
                for (const Vec3& v : t) consider(v, bv[e], bv[(e + 1) % m]);
            for (const Vec3& w : bv)
                for (size_t e = 0; e < t.size(); ++e) consider(w, t[e], t[(e + 1) % t.size()]);
        }
    }
    std::vector<std::vector<Vec3>> roots;
    for (size_t k = 0; k < cut.size(); ++k) {
        const std::span<const Vec3> piece = cut.piece(k);
        if (piece.size() <= 4 && (piece.size() == 3 || isConvexQuad(piece, po.normal)))
            roots.emplace_back(piece.begin(), piece.end());
        else
            for (const auto& t : triangulatePolygon(piece, po.normal))
                roots.push_back({piece[size_t(t[0])], piece[size_t(t[1])], piece[size_t(t[2])]});
    }
    startRefinement(roots, order, ctx.maxDepth, pair, scratch, tally, refinement);
    return refine(refinement, target, order, ctx.maxDepth, pair, scratch, tally, evaluationLimit);
}

// A_i F_ij (i < j) with the candidate blockers by shadow clipping, to `target` (absolute, on A_i F_ij),
// capped by the unoccluded value `un`.
// `refinement`: working storage (a thread's, reused).
PairOutcome obstructedPair(const PairContext& ctx, size_t i, size_t j, const PairOutcome& un, double target,
                           const std::vector<uint32_t>& candidates, Scratch& scratch, AdaptiveStats& row,
                           Refinement& refinement, bool eventCuts, int obstructedOrder) {
    const auto& p = ctx.scene.patches;
    const size_t o = outerOf(ctx, i, j), q = o == i ? j : i;
    const Patch& po = p[o];
    const Patch& pq = p[q];
    const double lengthTolerance = ctx.lengthTolerance;
    PairOutcome out = un;
    ShadowPair pair;
    pair.outer = &po;
    pair.viewNormal = po.normal;
    pair.inner = &pq;
    pair.lengthTolerance = lengthTolerance;
    pair.solids = ctx.solids.get();
    pair.scenePatches = p.data();
    const double tol = planeTolerance(po.vertices, po.radius, pq.vertices, pq.radius);
    pair.target = clipToHalfSpace(pq.vertices, po.centroid, po.normal, tol);
    const std::vector<Vec3> viewpoints = clipToHalfSpace(po.vertices, pq.centroid, pq.normal, tol);
    for (uint32_t k : candidates) pair.blockers.push_back(&p[k]);
    prepareBlockers(pair);
    ObstructedTally tally;
    double g = 0.0;
    uint64_t evaluations = 0;
    if (pair.target.size() >= 3 && viewpoints.size() >= 3) {
        // Order 1 without the event cuts is the cheap way for most pairs (a shadow edge or two across
        // o), but where several shadows' edges cross o the kinks between them keep it refining to
        // maxDepth (the Cornell box's blocks at 1e-4: 2 pairs unconverged, 6 s, against 1.9 s with the
        // cuts and order 2). Past kOrderOneEvaluations it gives up and the pair starts again so.
        const bool cheapFirst = !eventCuts && obstructedOrder == 1;
        g = obstructedIntegral(po, viewpoints, pair, tol, target, eventCuts, obstructedOrder,
                               cheapFirst ? kOrderOneEvaluations : 0, ctx, scratch, refinement, tally);
        evaluations = tally.evaluations;
        if (cheapFirst && tally.unconverged) {
            tally = ObstructedTally{};
            g = obstructedIntegral(po, viewpoints, pair, tol, target, true, 2, 0, ctx, scratch, refinement, tally);
            evaluations += tally.evaluations;
            ++row.escalatedPairs;
        }
    }
    // Shadows only remove: the unobstructed value (and its bound) caps the result.
    out.g = std::clamp(g, 0.0, un.g);
    // Clamped, the result is within the larger of the two bounds; otherwise the cap played no part.
    out.bound = g > un.g ? std::max(tally.bound, un.bound) : tally.bound;
    ++row.obstructedPairs;
    if (out.g == 0.0) ++row.hiddenPairs;
    if (tally.unconverged) ++row.unconvergedPairs;
    row.shadowEvaluations += evaluations;
    return out;
}

// g = A_i F_ij (i < j) and its bound for every pair while they are computed. Dense: the output
// matrix's upper triangle and packed float bounds (an estimate needs no more; rounded up). Sparse:
// each row's pairs in column order, only those that exchange. A pair is named by (i, j, slot), the
// slot its place in row i (sparse only). Rows write only their own row.
class PairStore {
public:
    PairStore(size_t n, bool sparse) : n_(n), sparse_(sparse) {
        if (sparse)
            rows_.resize(n);
        else {
            dense_ = Matrix(n);
            bounds_.assign(n > 1 ? n * (n - 1) / 2 : 0, 0.0f);
        }
    }
    bool sparse() const { return sparse_; }
    // Row i's pair with j, j above every j row i had before; returns its slot.
    uint32_t add(size_t i, size_t j, double g, double bound) {
        if (!sparse_) {
            set(i, j, 0, g, bound);
            return 0;
        }
        rows_[i].push_back({uint32_t(j), roundedUp(bound), g});
        return uint32_t(rows_[i].size() - 1);
    }
    void set(size_t i, size_t j, uint32_t slot, double g, double bound) {
        if (sparse_) {
            rows_[i][slot].g = g;
            rows_[i][slot].bound = roundedUp(bound);
        } else {
            dense_(i, j) = g;
            bounds_[packed(i, j)] = roundedUp(bound);
        }
    }
    double g(size_t i, size_t j, uint32_t slot) const { return sparse_ ? rows_[i][slot].g : dense_(i, j); }
    // The slot of pair (i, j), i < j; false where the pair was never stored (sparse: it exchanges nothing).
    bool find(size_t i, size_t j, uint32_t& slot) const {
        slot = 0;
        if (!sparse_) return true;
        const auto& row = rows_[i];
        const auto it = std::lower_bound(row.begin(), row.end(), uint32_t(j),
                                         [](const Entry& e, uint32_t column) { return e.j < column; });
        if (it == row.end() || it->j != j) return false;
        slot = uint32_t(it - row.begin());
        return true;
    }
    double bound(size_t i, size_t j, uint32_t slot) const {
        return sparse_ ? double(rows_[i][slot].bound) : double(bounds_[packed(i, j)]);
    }
    // visit(i, j, g, bound) over the pairs stored (dense: every i < j).
    template <class Visit>
    void forEach(Visit&& visit) const {
        for (size_t i = 0; i < n_; ++i) {
            if (sparse_) {
                for (const Entry& e : rows_[i]) visit(i, size_t(e.j), e.g, double(e.bound));
            } else {
                for (size_t j = i + 1; j < n_; ++j) visit(i, j, dense_(i, j), double(bounds_[packed(i, j)]));
            }
        }
    }
    // Both directions into F (g / A): the dense matrix by tiles (the lower triangle is written
    // column-wise), or compressed rows (each row: its lower entries from the rows above, then its own).
    // visitBound(i, j, bound) for every pair with a bound.
    template <class VisitBound>
    void finish(std::span<const Patch> p, AdaptiveResult& out, VisitBound&& visitBound) {
        if (!sparse_) {
            constexpr size_t kTile = 64;
            for (size_t i0 = 0; i0 < n_; i0 += kTile)
                for (size_t j0 = i0; j0 < n_; j0 += kTile)
                    for (size_t i = i0; i < std::min(n_, i0 + kTile); ++i)
                        for (size_t j = std::max(j0, i + 1); j < std::min(n_, j0 + kTile); ++j) {
                            const double v = dense_(i, j);
                            dense_(i, j) = v / p[i].area;
                            dense_(j, i) = v / p[j].area;
                            const double b = bounds_[packed(i, j)];
                            if (b != 0.0) visitBound(i, j, b);
                        }
            bounds_ = {};
            out.f = std::move(dense_);
            return;
        }
        SparseMatrix& s = out.sparse;
        s.n = n_;
        std::vector<size_t> lower(n_, 0), upper(n_, 0);
        for (size_t i = 0; i < n_; ++i)
            for (const Entry& e : rows_[i]) {
                if (e.bound != 0.0f) visitBound(i, size_t(e.j), double(e.bound));
                if (e.g == 0.0) continue;
                ++upper[i];
                ++lower[e.j];
            }
        s.rowStart.assign(n_ + 1, 0);
        for (size_t i = 0; i < n_; ++i) s.rowStart[i + 1] = s.rowStart[i] + lower[i] + upper[i];
        s.column.resize(s.rowStart[n_]);
        s.value.resize(s.rowStart[n_]);
        std::vector<size_t> next(s.rowStart.begin(), s.rowStart.end() - 1);  // row j's next lower slot
        for (size_t i = 0; i < n_; ++i) {
            size_t own = s.rowStart[i] + lower[i];
            for (const Entry& e : rows_[i]) {
                if (e.g == 0.0) continue;
                s.column[own] = e.j;
                s.value[own++] = e.g / p[i].area;
                s.column[next[e.j]] = uint32_t(i);
                s.value[next[e.j]++] = e.g / p[e.j].area;
            }
            rows_[i] = {};
        }
    }

private:
    struct Entry {
        uint32_t j;
        float bound;
        double g;
    };
    static float roundedUp(double b) {
        float f = static_cast<float>(b);
        if (double(f) < b) f = std::nextafter(f, std::numeric_limits<float>::infinity());
        return f;
    }
    size_t packed(size_t i, size_t j) const { return i * (2 * n_ - i - 1) / 2 + (j - i - 1); }
    size_t n_;
    bool sparse_;
    Matrix dense_;
    std::vector<float> bounds_;
    std::vector<std::vector<Entry>> rows_;
};

}  // namespace

AdaptiveResult computeAdaptiveMatrix(const Scene& scene, const AdaptiveOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    const double tolerance = options.tolerance;
    if (!(tolerance >= 1e-13 && tolerance <= 0.1))
        throw InputError::ofParameter("tolerance", "must lie in [1e-13, 0.1] (an absolute bound on each F_ij)");
    const size_t n = scene.patches.size();
    const auto& p = scene.patches;
    AdaptiveResult result;
    PairStore store(n, options.sparse);

    PairContext ctx{scene, std::vector<PatchShape>(n), nullptr, nullptr};
    double sceneSize = 0.0;
    for (size_t i = 0; i < n; ++i) {
        ctx.shapes[i] = shapeOf(p[i]);
        ctx.shapes[i].maxCoordinate = largestCoordinate(p[i].vertices);
        sceneSize = std::max(sceneSize, length(p[i].centroid) + p[i].radius);
    }
    if (options.visibility && sceneMayOcclude(scene)) {
        ctx.culler = std::make_unique<OcclusionCuller>(scene);
        ctx.solids = std::make_unique<ClosedSolids>(scene);
    }
    // Obstructed pairs: rules m, m+1 (View3D's 7 and 13 points are degree 5 and 7 triangles).
    // Between the event cuts the integrand is smooth, and tighter targets want higher rules: at 1e-8
    // orders 3 and 4 took the 4×4 cube + box 0.25 s against 1.6 s with 2 and 3 (8×8 + box: 0.88 s
    // against 1.8 s); at 1e-7 0.23 s against 0.46 s (the Cornell box 1.7 s against 3.9 s); at 1e-6 the
    // same time either way.
    ctx.obstructedOrder = options.obstructedOrder > 0 ? options.obstructedOrder
                          : tolerance >= 1e-5         ? 1
                          : tolerance >= 1e-6         ? 2
                                                      : 3;
    ctx.maxDepth = options.maxDepth;
    ctx.eventCuts = options.eventCuts > 0 || (options.eventCuts < 0 && tolerance < kEventCutTolerance);
    ctx.lengthTolerance = 1e-12 * std::max(sceneSize, 1e-300);

    std::mutex tallyMutex;
    AdaptiveStats& total = result.stats;
    auto merge = [&](const AdaptiveStats& row) {
        std::lock_guard<std::mutex> lock(tallyMutex);
        total.pairs += row.pairs;
        total.centroidPairs += row.centroidPairs;
        total.centroidPointPairs += row.centroidPointPairs;
        total.rulePairs += row.rulePairs;
        total.exactPairs += row.exactPairs;
        total.obstructedPairs += row.obstructedPairs;
        total.hiddenPairs += row.hiddenPairs;
        total.unconvergedPairs += row.unconvergedPairs;
        total.pointEvaluations += row.pointEvaluations;
        total.shadowEvaluations += row.shadowEvaluations;
        for (int m = 0; m < 9; ++m) total.orderCounts[m] += row.orderCounts[m];
    };

    // Targets per entry, as View3D's eps · min area (|ΔF| <= T in both directions). Row-safe shares
    // (T/2 relative for unobstructed pairs, T/2 of the unoccluded share for obstructed ones, so that a
    // row's bounds add up to T) were measured 3x slower on a 12×12 cube and 60-100x on a 3×3 room with a
    // block; unobstructed rows stay within 1e-5 at T = 1e-4 without them (tests).
    struct ObstructedPair {
        uint32_t i, j, slot;
    };
    std::vector<std::vector<ObstructedPair>> rowObstructed(n);
    // A second thread costs its start and join (~50 µs here), more than a few pairs' rules: one pair
    // took 0.08 ms on two threads and 0.03 ms on one; 276 pairs (cube?n=2) 0.49 ms on two, 0.75 on one.
    const int rowThreads = n * (n - 1) / 2 < kPairsForThreads ? 1 : options.threads;
    forEachRowParallel(n, rowThreads, options.progress, [&](size_t i) {
        if (p[i].obstruction) return;
        AdaptiveStats row;
        const Patch& pi = p[i];
        for (size_t j = i + 1; j < n; ++j) {
            const Patch& pj = p[j];
            if (pj.obstruction) continue;
            const Facing facing = facingOf(ctx, i, j);
            if (facing == Facing::None) continue;
            ++row.pairs;
            const bool front = facing == Facing::Front;
            const PairOutcome un = unobstructedPair(ctx, i, j, front, tolerance * std::min(pi.area, pj.area), row);
            const uint32_t slot = store.add(i, j, un.g, un.bound);
            if (ctx.culler && un.g > 0.0 && ctx.culler->mayBeOccluded(i, j))
                rowObstructed[i].push_back({uint32_t(i), uint32_t(j), slot});
        }
        merge(row);
    });
    std::vector<ObstructedPair> obstructed;
    for (const auto& r : rowObstructed) obstructed.insert(obstructed.end(), r.begin(), r.end());
    rowObstructed = {};
    // Obstructed pairs, then the row repair: an entry within its target can still leave a row above
    // 1 + T, since the obstructed entries' errors share a sign (a shadow missed adds, none is
    // invented); the rows that exceed 1 + kRowSlack·T (the true sum of any row is at most 1) get the
    // obstructed pairs that hold most of their stated bounds recomputed to an eighth of their target
    // (below), up to kRepairRounds times. The rows are judged from the matrix alone, so the result does
    // not depend on the thread count. (Slack T/2 and aim T/4: 12×12 cube + box rows within 4e-5 and
    // 0.45 s of repair; 0.75 and 0.4: within 7.2e-5 and 0.29 s.)
    constexpr double kRowSlack = 0.75;
    constexpr int kRepairRounds = 3;
    constexpr double kRepairFactor = 0.125;
    std::vector<PairOutcome> unobstructedOf(obstructed.size());
    for (size_t k = 0; k < obstructed.size(); ++k) {
        const auto [i, j, slot] = obstructed[k];
        unobstructedOf[k] = {store.g(i, j, slot), store.bound(i, j, slot)};
    }
    std::vector<double> share(obstructed.size(), kObstructedShare);
    std::vector<uint8_t> flags(obstructed.size(), 0);  // 1 hidden, 2 unconverged
    auto solve = [&](size_t k) {
        const auto [i, j, slot] = obstructed[k];
        AdaptiveStats row;
        // Reused from pair to pair on a thread: their buffers keep their capacity.
        thread_local Scratch scratch;
        thread_local std::vector<uint32_t> candidates;
        ctx.culler->candidateBlockers(i, j, candidates);
        const double target = share[k] * tolerance * std::min(p[i].area, p[j].area);
        thread_local Refinement refinement;
        // A repaired pair (its share cut) is the hard kind: it gets the event cuts and rules from order
        // 2, whose convergence between the cuts pays for the cells (on the furnished room it leaves no
        // pair unconverged).
        const bool repair = share[k] < kObstructedShare;
        const PairOutcome out =
            obstructedPair(ctx, i, j, unobstructedOf[k], target, candidates, scratch, row, refinement,
                           ctx.eventCuts || repair, repair ? std::max(2, ctx.obstructedOrder) : ctx.obstructedOrder);
        store.set(i, j, slot, out.g, out.bound);
        flags[k] = uint8_t((row.hiddenPairs ? 1 : 0) | (row.unconvergedPairs ? 2 : 0) | (row.escalatedPairs ? 4 : 0));
        std::lock_guard<std::mutex> lock(tallyMutex);
        total.shadowEvaluations += row.shadowEvaluations;
    };
    forEachRowParallel(obstructed.size(), options.threads, options.progress, solve);
    // In an enclosure (core/closed_solids.h) a row below 1 - kRowSlack·T is as wrong as one above 1 + kRowSlack·T.
    const bool enclosed = ctx.solids && ctx.solids->enclosed();
    // A row whose excess a round of its chosen pairs did not cut by a tenth gets a round of all its
    // pairs (the bounds did not tell where the error is: a furnished room's wall patch by a shelf had
    // its largest error, 5.9e-5, on a pair with a bound below half of the others'); after a round of
    // all it is left as it is: its error is not the refinement's (a feature the rules cannot see), and
    // further rounds would only cost.
    constexpr double kRepairProgress = 0.9;
    std::vector<double> lastExcess(n, std::numeric_limits<double>::infinity());
    std::vector<uint8_t> wholeRow(n, 0);
    constexpr double kRowAim = 0.4;
    std::vector<std::vector<uint32_t>> rowPairs(n), rowPartners(n);  // obstructed pairs, their other patch
    for (size_t k = 0; k < obstructed.size(); ++k) {
        rowPairs[obstructed[k].i].push_back(uint32_t(k));
        rowPairs[obstructed[k].j].push_back(uint32_t(k));
        rowPartners[obstructed[k].i].push_back(obstructed[k].j);
        rowPartners[obstructed[k].j].push_back(obstructed[k].i);
    }
    for (auto& partners : rowPartners) std::sort(partners.begin(), partners.end());
    constexpr uint64_t kOpen = uint64_t(1) << 63;
    std::unordered_map<uint64_t, double> openShare;  // unobstructed pairs' share of T, once repaired
    for (int round = 0; round < kRepairRounds && !obstructed.empty(); ++round) {
        std::vector<double> sum(n, 0.0);
        store.forEach([&](size_t i, size_t j, double v, double) {
            sum[i] += v / p[i].area;
            sum[j] += v / p[j].area;
        });
        std::vector<uint8_t> off(n, 0);
        for (size_t r = 0; r < n; ++r) {
            const double excess = std::max(sum[r] - 1.0, enclosed ? 1.0 - sum[r] : 0.0);
            const bool over = excess > kRowSlack * tolerance;
            const bool progressed = excess <= kRepairProgress * lastExcess[r];
            if (over && !progressed && lastExcess[r] > 0.0 && !wholeRow[r]) wholeRow[r] = 1;
            else if (!progressed) lastExcess[r] = -1.0;  // never again
            off[r] = over && lastExcess[r] > 0.0;
            if (off[r]) lastExcess[r] = excess;
        }
        // Per row off: its pairs by stated bound, largest first, until they hold enough of the excess
        // to bring it to kRowAim·T once cut by kRepairFactor (the excess is taken to be spread over the
        // bounds as it is on the whole row); all of them where the excess is more than their bounds
        // (errors beyond the bounds: no bound tells which pairs hold them). In a round of all of a row's
        // pairs its unobstructed pairs are taken too: their errors can share a sign as well (an 18×18
        // cube with a box at T = 1e-8: corner patches' rows 8.8e-8 high, all of it in unobstructed
        // entries within their bounds, ~7e-10 each; after: 1e-10). Before that only the obstructed ones
        // (counting the unobstructed from the start cost the 12×12 cube + box 23% more at 1e-4).
        std::vector<uint8_t> chosen(obstructed.size(), 0);
        std::vector<uint64_t> chosenOpen;  // unobstructed pairs, as i·n + j
        std::vector<std::pair<double, uint64_t>> byBound;  // key: k, or kOpen | (i·n + j)
        for (size_t r = 0; r < n; ++r) {
            if (!off[r]) continue;
            byBound.clear();
            double stated = 0.0;
            for (uint32_t k : rowPairs[r]) {
                const auto [i, j, slot] = obstructed[k];
                const double b = store.bound(i, j, slot) / p[r].area;
                byBound.emplace_back(b, k);
                stated += b;
            }
            const std::vector<uint32_t>& blocked = rowPartners[r];
            for (size_t other = 0; other < n && wholeRow[r]; ++other) {
                if (other == r || std::binary_search(blocked.begin(), blocked.end(), uint32_t(other))) continue;
                const size_t i = std::min(r, other), j = std::max(r, other);
                uint32_t slot = 0;
                if (!store.find(i, j, slot)) continue;
                const double b = store.bound(i, j, slot) / p[r].area;
                if (!(b > 0.0)) continue;
                byBound.emplace_back(b, kOpen | (uint64_t(i) * n + j));
                stated += b;
            }
            const double excess = lastExcess[r];
            const double ratio = stated > 0.0 ? excess / stated : std::numeric_limits<double>::infinity();
            const double need = (excess - kRowAim * tolerance) / (std::min(ratio, 1.0) * (1.0 - kRepairFactor));
            std::sort(byBound.begin(), byBound.end(), [](const auto& a, const auto& b) {
                return a.first > b.first || (a.first == b.first && a.second < b.second);
            });
            double held = 0.0;
            for (const auto& [b, key] : byBound) {
                if (!wholeRow[r] && ratio < 1.0 && held >= need) break;
                if (key & kOpen)
                    chosenOpen.push_back(key & ~kOpen);
                else
                    chosen[key] = 1;
                held += b;
            }
        }
        std::vector<size_t> redo;
        for (size_t k = 0; k < obstructed.size(); ++k) {
            if (chosen[k]) {
                share[k] *= kRepairFactor;
                redo.push_back(k);
            }
        }
        std::sort(chosenOpen.begin(), chosenOpen.end());
        chosenOpen.erase(std::unique(chosenOpen.begin(), chosenOpen.end()), chosenOpen.end());
        if (redo.empty() && chosenOpen.empty()) break;
        total.repairedPairs += redo.size() + chosenOpen.size();
        forEachRowParallel(redo.size(), options.threads, options.progress, [&](size_t r) { solve(redo[r]); });
        for (uint64_t key : chosenOpen)  // before the threads: no insertion there
            openShare.try_emplace(key, kObstructedShare).first->second *= kRepairFactor;
        forEachRowParallel(chosenOpen.size(), options.threads, nullptr, [&](size_t q) {
            const uint64_t key = chosenOpen[q];
            const size_t i = size_t(key / n), j = size_t(key % n);
            const bool front = facingOf(ctx, i, j) == Facing::Front;
            AdaptiveStats row;
            const PairOutcome un =
                unobstructedPair(ctx, i, j, front, openShare.at(key) * tolerance * std::min(p[i].area, p[j].area), row);
            uint32_t slot = 0;
            store.find(i, j, slot);
            store.set(i, j, slot, un.g, un.bound);
        });
    }
    total.obstructedPairs = obstructed.size();
    for (uint8_t f : flags) {
        total.hiddenPairs += f & 1;
        total.unconvergedPairs += (f >> 1) & 1;
        total.escalatedPairs += (f >> 2) & 1;
    }

    // Both directions, and the rows' bounds.
    std::vector<double> rowBound(n, 0.0);
    const bool keepBounds = options.keepBounds && !options.sparse;
    if (keepBounds) result.bound = Matrix(n);
    store.finish(p, result, [&](size_t i, size_t j, double b) {
        const double bi = b / p[i].area, bj = b / p[j].area;
        rowBound[i] += bi;
        rowBound[j] += bj;
        total.maxBound = std::max({total.maxBound, bi, bj});
        if (keepBounds) {
            result.bound(i, j) = bi;
            result.bound(j, i) = bj;
        }
    });
    for (double b : rowBound) total.maxRowBound = std::max(total.maxRowBound, b);
    total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

}  // namespace ff
