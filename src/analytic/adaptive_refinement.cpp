// Refinement of an obstructed pair's viewpoint polygon o (docs/adaptive.md): A_o F_oq = ∫_o F_vis(x -> q)
// dA_x over elements of o (triangles and convex quads), each with two Gauss rules (orders m and m + 1;
// View3D, Walton 1986: fixed 7- and 13-point rules) and its corners, split four ways, the element with
// the largest indicator first, until the indicators add up to the pair's target. Corners are shared
// between an element and its children.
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
// entry is promised eps. Half the difference keeps every entry of the seven real files of
// bench/real_files.py within eps at 1e-4 (max 6.9e-5 against a 1e-7 reference) for a fifth less time
// than a quarter; the whole difference (View3D's) lets the building's reach 1.8e-4.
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
// Highest Gauss order a settled parallelogram takes before the closed form: 9 point factors cost ~1.2 µs,
// the closed form of a small element far from q ~7 µs.
constexpr int kSettledRuleOrder = 3;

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

// Rules and corners over one element; the indicator says how much of the target its error may take:
// the difference where nothing was hidden (the integrand is smooth there, as far as the points tell),
// 1/kKinkSafety of it where a shadow boundary crosses (kinks, on which two rules can agree by chance),
// the element's area times the range of the values seen where a corner sees what no rule point sees
// (a shadow or a window the rules cannot have integrated), and for elements hidden at every point 0
// or infinity (below).
// The element's blockers, filtered from `from` (copied first: r.active grows), into r.active.
void filterBlockers(Element& e, std::span<const uint32_t> from, const ShadowPair& pair, Scratch& s, Refinement& r) {
    s.parentActive.assign(from.begin(), from.end());
    e.activeBegin = uint32_t(r.active.size());
    activeBlockers(e.span(), pair, s.parentActive, s, r.active);
    e.activeCount = uint32_t(r.active.size() - e.activeBegin);
}

std::span<const uint32_t> activeOf(const Element& e, const Refinement& r) {
    return {r.active.data() + e.activeBegin, e.activeCount};
}

// A settled element's integral by a rule of exact point factors with an a-priori bound within `target`
// (the unobstructed pairs' rules 2 and 3; d a lower bound on the distance to the target, the element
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
bool settle(Element& e, const ShadowPair& pair, const Refinement& r) {
    const std::span<const uint32_t> active = activeOf(e, r);
    if (active.empty()) {
        if (!(r.settleTarget > 0.0 && settledRule(e, pair, r.settleTarget))) {
            double rounding = 0.0;
            e.high = exactAreaFormFactorWithin(e.span(), pair.outer->normal, pair.target, pair.inner->normal,
                                               pair.exactAllowance, rounding);
            e.indicator = kSettledRelativeBound * std::abs(e.high) + rounding;
        }
    } else if (hiddenByOne(e.span(), pair, active) || hiddenByCoplanar(e.span(), pair, active)) {
        e.high = 0.0;
        e.indicator = 0.0;
    } else {
        return false;
    }
    e.difference = 0.0;
    e.settled = true;
    return true;
}

// e's rules and indicator (its corners and blockers set), unless it settles. With acceptBelow > 0 (the
// element test) and order >= 2, the rules of orders order - 1 and order first: an element whose
// indicator from those is at most kLowerPairShare · acceptBelow keeps the order-`order` rule, without
// the order-(order + 1) rule's points (after the event cuts most pieces of o are small and smooth).
Element evaluateElement(Element e, int order, const ShadowPair& pair, Scratch& s, const Refinement& r,
                        ObstructedTally& tally, double acceptBelow = 0.0) {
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
    const bool met = elementTest ? r.worstAtDepth <= target && (heap.empty() || !(heap.front().indicator > target))
                                 : r.budget + r.bound <= target;
    if (!met || r.unconverged) tally.unconverged = true;
    return sum;
}

}  // namespace ff::adaptive_detail
