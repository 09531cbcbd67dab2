// Refinement of an obstructed pair's viewpoint polygon o (docs/adaptive.md): A_o F_oq = ∫_o F_vis(x -> q)
// dA_x over elements of o (triangles and convex quads), each with two rules (from order 2 Gauss rules of
// orders m and m + 1, View3D, Walton 1986: fixed 7- and 13-point rules; at order 1 the nested
// corners-and-centre rule over the element and over its children) and its corners, split four ways
// (or a strip two), the element with the largest indicator first, until the indicators add up to the
// pair's target. Corners (and the nested rule's points) are shared between an element and its children.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "analytic/adaptive_internal.h"
#include "analytic/point_polygon.h"
#include "analytic/polygon_polygon.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff::adaptive_detail {

namespace {

// Obstructed elements crossed by a shadow boundary accept the rules' difference only below this
// fraction of their target: on a room with a block (tests/analytic/adaptive_test.cpp) the error of the
// higher rule reaches 7x the difference there, and stays within 1x where nothing is hidden.
constexpr double kKinkSafety = 0.25;
// The same with the element test (View3D's, which takes the rules' difference as it is): there the stated
// error is the sum of the elements' indicators, which errors that partly cancel stay far below, and no
// entry is promised eps. With half the difference the entries of the seven real files of
// bench/real_files.py stay within 1.2e-4 at 1e-4 against a 1e-7 reference (View3D's: 3.3e-5 to 4.6e-2);
// a quarter costs a fifth more time there, and the whole difference (View3D's) let the building's
// reach 1.8e-4 with the Gauss rules.
constexpr double kElementKinkSafety = 0.5;
// Levels of refinement before an element seen hidden at every point, by several blockers together,
// counts as hidden (one convex blocker or shell proves it at any level).
constexpr int kUnprovenHiddenDepth = 2;
// Weight of the corners' trapezoid rule against the higher Gauss rule (evaluateElement): on smooth
// integrands it errs about twice as much as the one-point rule, so half the difference matches.
constexpr double kCornerRuleWeight = 0.5;
// With the element test, the share of its target within which the rules of orders m - 1 and m must
// agree for an element to keep the order-m rule instead of taking the order-(m + 1) one: that rule errs
// less than their difference but more than the next would, and at the whole target the rows' errors,
// which share a sign, grew (gunter1.vs3 at 1e-6: the row repair recomputed 122 pairs instead of 70).
constexpr double kLowerPairShare = 0.25;
// Stated error of a settled element's closed form, relative (the unobstructed pairs' exact bound).
constexpr double kSettledRelativeBound = 1e-12;
// With the element test, a settled element (no blocker in its shaft) takes the exact point factor at
// its centroid where that rule's a-priori bound is within this share of the target: the closed form of
// a small element far from q costs ~7 µs (cancellation takes it to extended precision), the point
// factor 0.13 µs. The 8×8 cube with a box at 1e-4 takes 199 ms so, 227 ms with the closed form
// throughout; at a quarter of the target two_zones' max error would be 7.3e-5 (5.4e-5 with the closed
// form), at a twentieth no real file's is larger.
constexpr double kSettledRuleShare = 0.05;
// The nested rule (order 1, evaluateNested): a quad whose long edges are more than this times its
// short ones is split two ways across them instead of four, where its corners change less across the
// strip than along it (kBisectChange): a thin strip's points then spread along it, where its integrand
// varies (the cuts along a table's legs leave strips 0.05 m wide and 1.4 m long; split four ways, the
// floor-ceiling entry of two_zones.vs3 is 2.1e-4 off at 1e-4, two ways 1.2e-4). Across a strip
// along the foot of a blocker standing on o the integrand changes most: there four ways (a wall strip
// of the 372-surface building beside a partition, halved along its length, was 9% off and made its
// largest error 1.3e-4 instead of 5.6e-5).
constexpr double kBisectAspect = 2.0;
constexpr double kBisectChange = 0.5;
// The nested rule's difference: the largest of its two levels' difference, the finer level's against a
// rule of its grid points alone (corners, edge midpoints, centre: no children's centres) and a share of
// the finer level's trapezoid rule against its centres' rule, which share no point. The two levels share
// their coarse points and can agree by chance (two_zones.vs3: 2.3e-4 apart, 2.2e-3 off); the grid rule
// and the levels can too, across a shadow's edge (the 3×3 room with a block at 1e-3: an entry 8.4e-5
// off with a stated 6.5e-5, within it with the trapezoid term at a fifth). A strip split two ways has
// no grid: there a third of the trapezoid term, as tuned on two_zones.vs3 (its largest error at 1e-4
// 2.1e-4 without the bisections, 6.0e-4 with the levels' difference alone).
constexpr double kNestedGridCrossShare = 0.2;
constexpr double kNestedCrossShare = 0.33;
// Highest Gauss order a settled parallelogram takes before the closed form: 9 point factors cost ~1.2 µs,
// the closed form of a small element far from q ~7 µs.
constexpr int kSettledRuleOrder = 3;
// Elements a thread's refinement has room for from its first pair (28 KiB; gunter1.vs3's pairs at 1e-4
// grow it to 64).
constexpr size_t kFirstHeapCapacity = 64;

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

// The order-`order` rule of F_vis over `element`; each point's value and hider go into `range`.
double ruleOverElement(std::span<const Vec3> element, int order, const ShadowPair& pair,
                       std::span<const uint32_t> active, Scratch& s, ObstructedTally& tally, unsigned& seen,
                       Range& range) {
    std::vector<AreaSample>& samples = s.samples;
    samples.clear();
    polygonQuadrature(element, pair.outer->normal, order, samples);
    // visiblePointFactor reuses the scratch buffers but not `samples`: copy before the loop.
    thread_local std::vector<AreaSample> local;
    local.assign(samples.begin(), samples.end());
    double sum = 0.0;
    for (const AreaSample& a : local) {
        const double f = visiblePointFactor(a.point, pair, active, s, seen);
        range.add(f, s.lastHider);
        sum += a.weight * f;
    }
    tally.evaluations += local.size();
    return sum;
}

// The visible point factor at corner v, pulled in towards `towards` (see Corner).
Corner cornerAt(const Vec3& v, const Vec3& towards, const ShadowPair& pair, std::span<const uint32_t> active,
                Scratch& s, ObstructedTally& tally) {
    Corner c;
    c.f = visiblePointFactor(v + 1e-6 * (towards - v), pair, active, s, c.seen);
    c.hider = s.lastHider;
    ++tally.evaluations;
    return c;
}

// Evaluates e's corners not known yet (startRefinement's lazyCorners), pulled in towards its centre.
void fillCorners(Element& e, const ShadowPair& pair, std::span<const uint32_t> active, Scratch& s,
                 ObstructedTally& tally) {
    bool all = true;
    for (size_t k = 0; k < e.corners; ++k) all = all && e.corner[k].known;
    if (all) return;
    Vec3 centre{0.0};
    for (size_t k = 0; k < e.corners; ++k) centre += e.v[k];
    centre /= double(e.corners);
    for (size_t k = 0; k < e.corners; ++k)
        if (!e.corner[k].known) e.corner[k] = cornerAt(e.v[k], centre, pair, active, s, tally);
}

// The element's blockers, filtered from `from` (copied first: r.active grows), into r.active.
// At odd depths the element keeps its parent's list: the shaft's planes cost about as much as the
// blockers they drop save at that step (one core, at 1e-4: gunter1.vs3 9.09 -> 8.66 ms, the zone
// classroom 16.4 -> 15.6 ms, the 8x8 cube room with a box 59.6 -> 54.3 ms, with 1-5% more visible
// point factors; max errors against the 1e-7 references the same, the classroom's 6.70e-5 -> 6.60e-5).
// A blocker outside an element's shaft meets no segment from it to q, so a longer list changes no value.
void filterBlockers(Element& e, std::span<const uint32_t> from, const ShadowPair& pair, Scratch& s, Refinement& r) {
    s.parentActive.assign(from.begin(), from.end());
    e.activeBegin = uint32_t(r.active.size());
    if (e.depth % 2 == 1)
        r.active.insert(r.active.end(), s.parentActive.begin(), s.parentActive.end());
    else
        activeBlockers(e.span(), pair, s.parentActive, s, r.active);
    e.activeCount = uint32_t(r.active.size() - e.activeBegin);
}

std::span<const uint32_t> activeOf(const Element& e, const Refinement& r) {
    return {r.active.data() + e.activeBegin, e.activeCount};
}

// A settled element's integral by a rule of exact point factors with an a-priori bound within `target`
// (the unobstructed pairs' rules 3 and 4; d a lower bound on the distance to the target, the element
// and the target facing each other: q is clipped to o's front and o to q's). A parallelogram takes the
// lowest tensor Gauss order up to kSettledRuleOrder whose gaussDerivativeBound meets it; any other
// element the centroid's point factor, bound 3 A_q J_e / (π d⁴) (the midpoint rule's remainder from
// |D²k| <= 6/(π|r|⁴)). False where neither bound is met (then the closed form).
bool settledRule(Element& e, const ShadowPair& pair, double target) {
    const size_t n = e.corners;
    const Vec3 nq = pair.inner->normal, no = pair.outer->normal;
    if (n == 4) {
        const Vec3 &v0 = e.v[0], &v1 = e.v[1], &v2 = e.v[2], &v3 = e.v[3];
        const Vec3 e1 = v1 - v0, e2 = v3 - v0;
        // A parallelogram (a quad root's children are): its bilinear map is affine, as the bound needs.
        if (length(v2 - v1 - e2) <= 1e-9 * (length(e1) + length(e2))) {
            const Vec3 c = 0.25 * (v0 + v1 + v2 + v3);
            const double d = separation(e.span(), no, c, pair.target, nq, pair.targetSphere.centre);
            if (!(d > 0.0)) return false;
            const double area = length(cross(e1, e2));
            const double halfEdge[2] = {0.5 * length(e1), 0.5 * length(e2)};
            for (int m = 1; m <= kSettledRuleOrder; ++m) {
                const double bound = gaussDerivativeBound(m, area, pair.targetArea, halfEdge, d);
                if (!(bound <= target)) continue;
                const PointFactorTarget toQ(pair.target, nq);
                e.high = integrateOverPolygon(e.span(), no, m, [&](const Vec3& x) { return toQ(x, no); });
                e.indicator = bound;
                return true;
            }
            return false;
        }
    }
    // Area, centroid and polar moment J = ∫|x - c|² from the element's triangles (a triangle's is
    // A/12 Σ|v_i - c_t|²), moved to the common centroid.
    double area = 0.0;
    Vec3 c{0.0};
    std::array<double, 2> a{};
    std::array<Vec3, 2> ct{};
    for (size_t t = 0; t + 2 < n; ++t) {
        const Vec3 &p0 = e.v[0], &p1 = e.v[t + 1], &p2 = e.v[t + 2];
        a[t] = 0.5 * length(cross(p1 - p0, p2 - p0));
        ct[t] = (p0 + p1 + p2) / 3.0;
        area += a[t];
        c += a[t] * ct[t];
    }
    if (!(area > 0.0)) return false;
    c /= area;
    double polar = 0.0;
    for (size_t t = 0; t + 2 < n; ++t) {
        const Vec3 d0 = e.v[0] - ct[t], d1 = e.v[t + 1] - ct[t], d2 = e.v[t + 2] - ct[t];
        polar += a[t] / 12.0 * (dot(d0, d0) + dot(d1, d1) + dot(d2, d2)) + a[t] * dot(ct[t] - c, ct[t] - c);
    }
    const double d = separation(e.span(), no, c, pair.target, nq, pair.targetSphere.centre);
    if (!(d > 0.0)) return false;
    const double bound = 3.0 * pair.targetArea * polar / (std::numbers::pi * d * d * d * d);
    if (!(bound <= target)) return false;
    e.high = area * pointToPolygonFormFactor(c, no, pair.target, nq);
    e.indicator = bound;
    return true;
}

// Settles e where its blockers allow without rules: none in its shaft (the centroid rule where
// r.settleTarget allows it, else the closed form, exact to kSettledRelativeBound or the pair's
// exactAllowance) or one convex blocker hiding the target from all of it (exactly 0).
// Whether a corner already evaluated sees some of q: then e is not hidden, and the proofs need not run
// (a child's corners are its parent's points).
bool cornerSees(const Element& e) {
    for (size_t k = 0; k < e.corners; ++k)
        if (e.corner[k].known && (e.corner[k].seen & kVisible)) return true;
    return false;
}

bool settle(Element& e, const ShadowPair& pair, const Refinement& r) {
    const std::span<const uint32_t> active = activeOf(e, r);
    if (active.empty()) {
        if (!(r.settleTarget > 0.0 && settledRule(e, pair, r.settleTarget))) {
            double rounding = 0.0;
            e.high = exactAreaFormFactorWithin(e.span(), pair.outer->normal, pair.target, pair.inner->normal,
                                               pair.exactAllowance, rounding);
            e.indicator = kSettledRelativeBound * std::abs(e.high) + rounding;
        }
    } else if (!cornerSees(e) && (hiddenByOne(e.span(), pair, active) || hiddenByCoplanar(e.span(), pair, active))) {
        e.high = 0.0;
        e.indicator = 0.0;
    } else {
        return false;
    }
    e.difference = 0.0;
    e.settled = true;
    return true;
}

Element evaluateNested(Element e, const ShadowPair& pair, Scratch& s, const Refinement& r, ObstructedTally& tally,
                       double acceptBelow);

// Whether a corner of e lies on q's plane (within the margin): where o meets q the integrand's
// derivatives grow without bound towards the contact (a log singularity along a shared edge), which
// the nested rule's corners sit on and the Gauss rules stay clear of.
bool touchesTargetPlane(const Element& e, const ShadowPair& pair) {
    const Patch& q = *pair.inner;
    const double margin = 1e3 * pair.lengthTolerance;
    for (size_t k = 0; k < e.corners; ++k)
        if (dot(q.normal, e.v[k] - q.centroid) <= margin) return true;
    return false;
}

// The indicator of an element's rules and corners says how much of the target its error may take:
// the difference where nothing was hidden (the integrand is smooth there, as far as the points tell),
// 1/kKinkSafety of it where a shadow boundary crosses (kinks, on which two rules can agree by chance),
// the element's area times the range of the values seen where a corner sees what no rule point sees
// (a shadow or a window the rules cannot have integrated), and for elements hidden at every point 0
// or infinity (below).
// e's rules and indicator (its corners and blockers set), unless it settles. At order 1 the nested rule
// (evaluateNested), except where e touches q's plane; else the Gauss rules of orders order and
// order + 1. With acceptBelow > 0 (the element test) and order >= 2, the rules of orders order - 1
// and order first: an element whose indicator from those is at most kLowerPairShare · acceptBelow
// keeps the order-`order` rule, without the order-(order + 1) rule's points (after the event cuts
// most pieces of o are small and smooth).
Element evaluateElement(Element e, int order, const ShadowPair& pair, Scratch& s, const Refinement& r,
                        ObstructedTally& tally, double acceptBelow = 0.0) {
    if (order == 1 && !touchesTargetPlane(e, pair)) return evaluateNested(e, pair, s, r, tally, acceptBelow);
    if (settle(e, pair, r)) return e;
    const std::span<const uint32_t> active = activeOf(e, r);
    const size_t corners = e.corners;
    const std::array<Corner, 4>& corner = e.corner;
    const int depth = e.depth;
    const double area = length(areaVector(e.span()));
    unsigned seen = 0, cornerSeen = 0;
    Range range;
    double cornerMean = 0.0;
    bool cornersKnown = true;
    for (size_t k = 0; k < corners; ++k) {
        if (!corner[k].known) { cornersKnown = false; continue; }
        range.add(corner[k].f, corner[k].hider);
        cornerSeen |= corner[k].seen;
        cornerMean += corner[k].f;
    }
    cornerMean /= double(corners);
    const double kink = acceptBelow > 0.0 ? kElementKinkSafety : kKinkSafety;
    // A root of the event cuts gets its corners only where they are needed (see startRefinement).
    auto ensureCorners = [&] {
        if (cornersKnown) return;
        std::array<bool, 4> known{};
        for (size_t k = 0; k < corners; ++k) known[k] = e.corner[k].known;
        fillCorners(e, pair, active, s, tally);
        cornerMean *= double(corners);
        for (size_t k = 0; k < corners; ++k) {
            if (known[k]) continue;
            range.add(e.corner[k].f, e.corner[k].hider);
            cornerSeen |= e.corner[k].seen;
            cornerMean += e.corner[k].f;
        }
        cornerMean /= double(corners);
        cornersKnown = true;
    };
    // The indicator of rules `low` (of order lowOrder) and `high` (the next), with what the points saw.
    auto judge = [&](double low, double high, int lowOrder) {
        e.high = high;
        e.difference = std::abs(high - low);
        // With the one-point rule as the lower (order 1), the corners' rule too (area times their mean:
        // the trapezoid rule, degree 1 as the one-point rule, with about twice its error on smooth
        // integrands) against the higher rule: half their difference is about the rules' own where the
        // integrand is smooth, and much more where it falls steeply at an edge the rule points do not
        // reach (a viewpoint patch under a shelf standing on its wall: F_vis drops from 2.4e-3 to 0
        // within 0.06 m of the shelf, 10% of the pair, the Gauss rules agreeing to 1e-6). From order 2
        // on the trapezoid rule is the far less accurate one and would drive the refinement far past the
        // rules' need, so there the rules' difference stands alone.
        if (lowOrder == 1 && cornersKnown) e.difference = std::max(e.difference, kCornerRuleWeight * std::abs(high - area * cornerMean));
        constexpr double kMust = std::numeric_limits<double>::infinity();
        // Hidden at every rule point: only the corners can tell that one convex set hides it all.
        if ((seen & kShadowed) && !(seen & kVisible)) ensureCorners();
        if (cornerSeen & ~seen)
            e.indicator = std::max(e.difference / kink, area * (range.hi - range.lo));
        else if (!(seen & kShadowed))
            e.indicator = e.difference;
        else if (!(seen & kVisible)) {
            // Hidden at every point. By one convex set at all corners (and the rule points), the element
            // is hidden from every point (ClosedSolids::convexShell): exactly 0. Otherwise (several
            // blockers hide q together) a gap between them could open inside it; such elements are
            // looked at kUnprovenHiddenDepth levels down before they count as hidden. (Charging them
            // their unoccluded share instead would refine every such region to maxDepth.)
            e.indicator = range.hider >= 0 || depth >= kUnprovenHiddenDepth ? 0.0 : kMust;
        } else
            e.indicator = e.difference / kink;
    };
    double low;
    if (acceptBelow > 0.0 && order >= 2) {
        const double lower = ruleOverElement(e.span(), order - 1, pair, active, s, tally, seen, range);
        low = ruleOverElement(e.span(), order, pair, active, s, tally, seen, range);
        judge(lower, low, order - 1);
        if (e.indicator <= kLowerPairShare * acceptBelow) return e;
    } else {
        low = ruleOverElement(e.span(), order, pair, active, s, tally, seen, range);
    }
    judge(low, ruleOverElement(e.span(), order + 1, pair, active, s, tally, seen, range), order);
    return e;
}

// The corners-and-centre rule over a triangle or a convex quad (corners v, values f, centre value fc):
// for a quad (T + 2M)/3 of f·J over its bilinear map's unit square (exact to degree 3), for a
// triangle (T + 3M)/4 (exact to degree 2), T the corners' trapezoid rule and M the centre's, which go
// to t and m.
double nestedRule(std::span<const Vec3> v, const std::array<double, 4>& f, double fc, double& t, double& m) {
    if (v.size() == 4) {
        const Vec3 &a = v[0], &b = v[1], &c = v[2], &d = v[3];
        // The bilinear map's Jacobian at the corners and at the centre.
        const double j0 = length(cross(b - a, d - a)), j1 = length(cross(c - b, a - b)),
                     j2 = length(cross(d - c, b - c)), j3 = length(cross(a - d, c - d));
        const double jc = length(cross(0.5 * ((b - a) + (c - d)), 0.5 * ((d - a) + (c - b))));
        t = 0.25 * (j0 * f[0] + j1 * f[1] + j2 * f[2] + j3 * f[3]);
        m = jc * fc;
        return (t + 2.0 * m) / 3.0;
    }
    const double area = length(areaVector(v));
    t = area * (f[0] + f[1] + f[2]) / 3.0;
    m = area * fc;
    return 0.25 * t + 0.75 * m;
}

// The children of a split: their corners as indices into the parent's points (0-3 its corners, 4 + k
// the new point on edge k, 8 its centre).
struct SplitPlan {
    size_t count = 0;
    std::array<std::array<uint8_t, 4>, 4> at{};
};

SplitPlan planOf(Split split) {
    switch (split) {
        case Split::Quad4:
            return {4, {{{0, 4, 8, 7}, {4, 1, 5, 8}, {8, 5, 2, 6}, {7, 8, 6, 3}}}};
        case Split::QuadAcross01:
            return {2, {{{0, 4, 6, 3}, {4, 1, 2, 6}}}};
        case Split::QuadAcross12:
            return {2, {{{0, 1, 5, 7}, {7, 5, 2, 3}}}};
        case Split::Triangle4:
            return {4, {{{0, 4, 6}, {4, 1, 5}, {6, 5, 2}, {4, 5, 6}}}};
        case Split::None:
            break;
    }
    return {};
}

Split splitFor(const Element& e) {
    if (e.corners == 3) return Split::Triangle4;
    const double across01 = length(e.v[1] - e.v[0]) + length(e.v[3] - e.v[2]);
    const double across12 = length(e.v[2] - e.v[1]) + length(e.v[0] - e.v[3]);
    // The change along each pair of opposite edges (the corners' values): where the short direction
    // changes more than the long one (a strip along the foot of a blocker standing on o), four ways.
    const double along01 = std::abs(e.corner[0].f - e.corner[1].f) + std::abs(e.corner[3].f - e.corner[2].f);
    const double along12 = std::abs(e.corner[1].f - e.corner[2].f) + std::abs(e.corner[0].f - e.corner[3].f);
    if (across01 > kBisectAspect * across12 && along12 <= kBisectChange * along01) return Split::QuadAcross01;
    if (across12 > kBisectAspect * across01 && along01 <= kBisectChange * along12) return Split::QuadAcross12;
    return Split::Quad4;
}

Vec3 pointOf(const Element& e, uint8_t k) {
    if (k < 4) return e.v[k];
    if (k < 8) return 0.5 * (e.v[k - 4] + e.v[(k - 4 + 1) % e.corners]);
    Vec3 c{0.0};
    for (size_t j = 0; j < e.corners; ++j) c += e.v[j];
    return c / double(e.corners);
}

const Corner& valueOf(const Element& e, uint8_t k) {
    return k < 4 ? e.corner[k] : k < 8 ? e.mid[k - 4] : e.centre;
}

// The nested rule over e (order 1): the corners-and-centre rule over e and over the children of its
// split (the split's new edge points and the children's centres evaluated here, once: the children
// inherit them, so a split costs only their own children's points), the finer level kept. The
// difference is the largest of the levels', the finer level's against its grid rule and a share of its
// trapezoid against its centres' rule (kNestedGridCrossShare, kNestedCrossShare). The indicator is that
// difference where no point saw a shadow, 1/kink of it where a shadow boundary crosses, the element's
// area times the range of its values where a point on its edges sees q and no point inside it does (a
// sliver of q near the edge, which the rules weigh little), 0 where one convex set hides q at every
// corner (found before any other point), and for elements hidden at every point by several blockers
// infinity until kUnprovenHiddenDepth, as evaluateElement's.
Element evaluateNested(Element e, const ShadowPair& pair, Scratch& s, const Refinement& r, ObstructedTally& tally,
                       double acceptBelow) {
    if (settle(e, pair, r)) return e;
    const std::span<const uint32_t> active = activeOf(e, r);
    fillCorners(e, pair, active, s, tally);
    // Hidden at every corner by one convex set: hidden everywhere (the viewpoints a convex blocker
    // hides q from form a convex set), exactly 0 without the rules' points.
    bool hidden = true;
    for (size_t k = 0; k < e.corners; ++k)
        hidden = hidden && e.corner[k].hider >= 0 && e.corner[k].hider == e.corner[0].hider;
    if (hidden) {
        e.high = e.difference = e.indicator = 0.0;
        e.settled = true;
        return e;
    }
    const Vec3 centre = pointOf(e, 8);
    // F_vis at an interior point, exactly there (a corner pulled towards itself).
    auto at = [&](const Vec3& x) { return cornerAt(x, x, pair, active, s, tally); };
    if (!e.centre.known) e.centre = at(centre);
    e.split = splitFor(e);
    const SplitPlan plan = planOf(e.split);
    std::array<bool, 4> midUsed{};
    for (size_t c = 0; c < plan.count; ++c)
        for (size_t k = 0; k < e.corners; ++k)
            if (plan.at[c][k] >= 4 && plan.at[c][k] < 8) midUsed[plan.at[c][k] - 4] = true;
    for (uint8_t k = 0; k < e.corners; ++k)
        if (midUsed[k]) e.mid[k] = cornerAt(pointOf(e, uint8_t(4 + k)), centre, pair, active, s, tally);
    Range range;
    unsigned seen = 0;
    unsigned edgeSeen = 0, insideSeen = e.centre.seen;
    auto see = [&](const Corner& c) {
        range.add(c.f, c.hider);
        seen |= c.seen;
    };
    for (size_t k = 0; k < e.corners; ++k) {
        see(e.corner[k]);
        edgeSeen |= e.corner[k].seen;
        if (midUsed[k]) {
            see(e.mid[k]);
            edgeSeen |= e.mid[k].seen;
        }
    }
    see(e.centre);
    std::array<double, 4> f{};
    double t = 0.0, m = 0.0;
    for (size_t k = 0; k < e.corners; ++k) f[k] = e.corner[k].f;
    const double coarse = nestedRule(e.span(), f, e.centre.f, t, m);
    double fine = 0.0, fineT = 0.0, fineM = 0.0;
    for (size_t c = 0; c < plan.count; ++c) {
        std::array<Vec3, 4> child{};
        Vec3 mean{0.0};
        for (size_t k = 0; k < e.corners; ++k) {
            child[k] = pointOf(e, plan.at[c][k]);
            f[k] = valueOf(e, plan.at[c][k]).f;
            mean += child[k];
        }
        // A triangle's middle child has its parent's centroid.
        e.sub[c] = e.split == Split::Triangle4 && c == 3 ? e.centre : at(mean / double(e.corners));
        if (!(e.split == Split::Triangle4 && c == 3)) see(e.sub[c]);
        insideSeen |= e.sub[c].seen;
        fine += nestedRule(std::span<const Vec3>(child.data(), e.corners), f, e.sub[c].f, t, m);
        fineT += t;
        fineM += m;
    }
    const double kink = acceptBelow > 0.0 ? kElementKinkSafety : kKinkSafety;
    e.high = fine;
    // A rule of the finer level's grid alone (no children's centres): the tensor Simpson rule over the
    // quad's 3×3 grid of corners, edge midpoints and centre, of f·J; for a triangle the 7-point rule of
    // its vertices, edge midpoints and centroid (weights 3, 8 and 27 sixtieths, exact to degree 3). A
    // strip split two ways has no such grid: there the finer level's trapezoid against its centres.
    double grid = 0.0;
    const bool gridded = e.split == Split::Quad4 || e.split == Split::Triangle4;
    if (e.split == Split::Quad4) {
        const Vec3 &a = e.v[0], &b = e.v[1], &c = e.v[2], &d = e.v[3];
        auto jacobian = [&](double u, double v) {
            return length(cross((1.0 - v) * (b - a) + v * (c - d), (1.0 - u) * (d - a) + u * (c - b)));
        };
        grid = (jacobian(0, 0) * e.corner[0].f + jacobian(1, 0) * e.corner[1].f + jacobian(1, 1) * e.corner[2].f +
                jacobian(0, 1) * e.corner[3].f) /
                   36.0 +
               (jacobian(0.5, 0) * e.mid[0].f + jacobian(1, 0.5) * e.mid[1].f + jacobian(0.5, 1) * e.mid[2].f +
                jacobian(0, 0.5) * e.mid[3].f) *
                   (4.0 / 36.0) +
               jacobian(0.5, 0.5) * e.centre.f * (16.0 / 36.0);
    } else if (e.split == Split::Triangle4) {
        grid = length(areaVector(e.span())) *
               ((e.corner[0].f + e.corner[1].f + e.corner[2].f) * (3.0 / 60.0) +
                (e.mid[0].f + e.mid[1].f + e.mid[2].f) * (8.0 / 60.0) + e.centre.f * (27.0 / 60.0));
    }
    const double cross = std::abs(fineT - fineM);
    e.difference = gridded ? std::max({std::abs(fine - coarse), std::abs(fine - grid), kNestedGridCrossShare * cross})
                           : std::max(std::abs(fine - coarse), kNestedCrossShare * cross);
    if (edgeSeen & ~insideSeen & kVisible) {
        const double area = length(areaVector(e.span()));
        e.indicator = std::max(e.difference / kink, area * (range.hi - range.lo));
    } else if (!(seen & kShadowed)) {
        e.indicator = e.difference;
    } else if (!(seen & kVisible)) {
        // Hidden at every point by several blockers together (one convex set at every corner settled
        // above). Its points are its children's corners and centres, so it counts as hidden a level
        // sooner than evaluateElement's.
        e.indicator = e.depth + 1 >= kUnprovenHiddenDepth ? 0.0 : std::numeric_limits<double>::infinity();
    } else {
        e.indicator = e.difference / kink;
    }
    return e;
}

bool lessIndicator(const Element& a, const Element& b) {
    return a.indicator < b.indicator;
}

void pushElement(Refinement& r, const Element& e, int maxDepth) {
    if (e.settled || e.depth >= maxDepth) {
        r.sum += e.high;
        r.bound += std::isinf(e.indicator) ? e.difference : e.indicator;
        r.worstAtDepth = std::max(r.worstAtDepth, e.indicator);
        r.unconverged = r.unconverged || std::isinf(e.indicator);
        return;
    }
    r.budget += e.indicator;
    r.heap.push_back(e);
    std::push_heap(r.heap.begin(), r.heap.end(), lessIndicator);
}

}  // namespace

void startRefinement(const std::vector<std::vector<Vec3>>& roots, int order, int maxDepth, const ShadowPair& pair,
                     Scratch& s, ObstructedTally& tally, Refinement& r, double acceptBelow, bool lazyCorners) {
    r.clear();
    // Room for the first pairs' elements at once (the refinement is reused per thread): growing by
    // doubling from one element would touch 3.5, 7 and 14 KiB blocks that later stay unused.
    if (r.heap.capacity() == 0) r.heap.reserve(kFirstHeapCapacity);
    r.settleTarget = kSettledRuleShare * acceptBelow;
    for (const auto& root : roots) {
        Element e;
        std::copy(root.begin(), root.end(), e.v.begin());
        e.corners = uint8_t(root.size());
        // A lone root's blockers are the pair's (the culler's shaft of the two polygons is about the
        // root's); the pieces of o that cuts made keep those in their own shafts, as children do.
        if (roots.size() == 1) {
            e.activeBegin = uint32_t(r.active.size());
            r.active.insert(r.active.end(), pair.all.begin(), pair.all.end());
            e.activeCount = uint32_t(pair.all.size());
        } else {
            filterBlockers(e, pair.all, pair, s, r);
        }
        if (!settle(e, pair, r)) {
            Vec3 centre{0.0};
            for (const Vec3& x : root) centre += x;
            centre /= double(root.size());
            for (size_t k = 0; k < root.size(); ++k) {
                e.corner[k].known = !lazyCorners;
                if (!lazyCorners) e.corner[k] = cornerAt(e.v[k], centre, pair, activeOf(e, r), s, tally);
            }
            e = evaluateElement(e, order, pair, s, r, tally, acceptBelow);
        }
        pushElement(r, e, maxDepth);
    }
}

double refine(Refinement& r, double target, int order, int maxDepth, const ShadowPair& pair, Scratch& s,
              ObstructedTally& tally, uint64_t evaluationLimit, bool elementTest) {
    auto& heap = r.heap;
    // Refine while the indicators exceed the target, unless the elements already at maxDepth alone do
    // (then nothing can meet it: the pair is reported unconverged), or the evaluations pass
    // evaluationLimit (when not 0: the caller gives up on this rule; the pair is then unconverged).
    // With elementTest, while the largest indicator exceeds it.
    auto more = [&] {
        if (heap.empty()) return false;
        return elementTest ? heap.front().indicator > target : r.budget + r.bound > target && r.bound < target;
    };
    // An infinite indicator subtracted from an infinite budget leaves NaN: recount then.
    auto recount = [&] {
        if (std::isfinite(r.budget)) return;
        r.budget = 0.0;
        for (const Element& x : heap) r.budget += x.indicator;
    };
    while (more()) {
        if (!(heap.front().indicator > 0.0)) break;  // nothing left worth refining
        if (evaluationLimit != 0 && tally.evaluations > evaluationLimit) {
            tally.unconverged = true;
            return 0.0;
        }
        std::pop_heap(heap.begin(), heap.end(), lessIndicator);
        Element e = heap.back();
        heap.pop_back();
        // Its children share its corners: a root that has none yet gets them now.
        fillCorners(e, pair, activeOf(e, r), s, tally);
        r.budget -= e.indicator;
        // The nested rule's children: their corners and centres are known.
        if (e.split != Split::None) {
            const SplitPlan plan = planOf(e.split);
            for (size_t k = 0; k < plan.count; ++k) {
                Element c;
                for (size_t j = 0; j < e.corners; ++j) {
                    c.v[j] = pointOf(e, plan.at[k][j]);
                    c.corner[j] = valueOf(e, plan.at[k][j]);
                }
                c.centre = e.sub[k];
                c.corners = e.corners;
                c.depth = uint8_t(e.depth + 1);
                filterBlockers(c, activeOf(e, r), pair, s, r);
                pushElement(r, evaluateElement(c, order, pair, s, r, tally, elementTest ? target : 0.0), maxDepth);
            }
            recount();
            continue;
        }
        // Four children; their corners are the parent's and the edge midpoints (and, for a quad, its
        // centre), each evaluated once.
        std::array<std::array<Vec3, 4>, 4> child{};
        std::array<std::array<Corner, 4>, 4> childCorner{};
        const std::array<Corner, 4>& pc = e.corner;
        // The children's corners see through the parent's blockers (they are points of the parent).
        const std::span<const uint32_t> parent = activeOf(e, r);
        auto cornerIn = [&](const Vec3& v, const Vec3& towards) { return cornerAt(v, towards, pair, parent, s, tally); };
        if (e.corners == 4) {
            const Vec3 &a = e.v[0], &b = e.v[1], &c = e.v[2], &d = e.v[3];
            const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), cd = 0.5 * (c + d), da = 0.5 * (d + a);
            const Vec3 m = 0.25 * (a + b + c + d);
            const Corner cab = cornerIn(ab, m), cbc = cornerIn(bc, m),
                         ccd = cornerIn(cd, m), cda = cornerIn(da, m),
                         cm = cornerIn(m, m);
            child = {{{a, ab, m, da}, {ab, b, bc, m}, {m, bc, c, cd}, {da, m, cd, d}}};
            childCorner = {{{pc[0], cab, cm, cda}, {cab, pc[1], cbc, cm}, {cm, cbc, pc[2], ccd}, {cda, cm, ccd, pc[3]}}};
        } else {
            const Vec3 &a = e.v[0], &b = e.v[1], &c = e.v[2];
            const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
            const Vec3 m = (a + b + c) / 3.0;
            const Corner cab = cornerIn(ab, m), cbc = cornerIn(bc, m),
                         cca = cornerIn(ca, m);
            child = {{{a, ab, ca, Vec3{0.0}}, {ab, b, bc, Vec3{0.0}}, {ca, bc, c, Vec3{0.0}}, {ab, bc, ca, Vec3{0.0}}}};
            childCorner = {{{pc[0], cab, cca, Corner{}}, {cab, pc[1], cbc, Corner{}}, {cca, cbc, pc[2], Corner{}},
                            {cab, cbc, cca, Corner{}}}};
        }
        for (size_t k = 0; k < 4; ++k) {
            Element c;
            c.v = child[k];
            c.corner = childCorner[k];
            c.corners = e.corners;
            c.depth = uint8_t(e.depth + 1);
            filterBlockers(c, activeOf(e, r), pair, s, r);
            pushElement(r, evaluateElement(c, order, pair, s, r, tally, elementTest ? target : 0.0), maxDepth);
        }
        recount();
    }
    double sum = r.sum, bound = r.bound;
    for (const Element& e : heap) {
        sum += e.high;
        bound += std::isinf(e.indicator) ? e.difference : e.indicator;
    }
    tally.bound += bound;
    const bool met = elementTest ? r.worstAtDepth <= target && (heap.empty() || !(heap.front().indicator > target))
                                 : r.budget + r.bound <= target;
    if (!met || r.unconverged) tally.unconverged = true;
    return sum;
}

}  // namespace ff::adaptive_detail
