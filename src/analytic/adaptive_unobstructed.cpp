// The adaptive integrator's unobstructed pairs (docs/adaptive.md), cheapest rule first: the kernel at
// the two area centroids with its second-order Taylor correction, the exact point factor at one
// centroid (both with a-priori bounds), Gauss rules of orders m and m + 1 of the exact point factor
// (their difference the stated error), and the closed form. View3D (Walton 1986, NISTIR 6925) picks
// between its rules by relative-separation thresholds; here each pair's error bound against the
// target decides. Also the patches' shapes (parameter maps, moments) and how pairs face each other.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <limits>
#include <numbers>
#include <vector>

#include "analytic/adaptive.h"
#include "analytic/adaptive_internal.h"
#include "analytic/point_polygon.h"
#include "analytic/polygon_polygon.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff {
namespace adaptive_detail {

namespace {

// Stated error of the closed form, relative: the catalogue and enclosure tests measure ≤ 2e-14
// (tests/analytic); 1e-12 leaves room for the conditioning guard's 1e-13 target.
constexpr double kExactRelativeBound = 1e-12;
// Highest lower order m of the Gauss rule pair (m, m + 1) before the closed form, so the order kept is
// at most kMaxAdaptiveOrder: an order-m rule costs m² point factors (~0.08-0.14 µs each here), the
// closed form of two quads ~3 µs (bench/results/kernels.csv), so beyond it the rules lose.
constexpr int kMaxRuleOrder = kMaxAdaptiveOrder - 1;
// Share of the target the a-priori bound of the single Gauss rule must meet. That rule's errors take
// one sign along a row (a Gauss rule errs the same way on these kernels): at the whole target the rows
// of the 864-patch cube at 1e-8 would sum to 4.1e-8 off (the rule pairs alone: 2.9e-9), at half they
// are 1.1e-8 off, with a fifth fewer point factors than the rule pairs take at 1e-4 and at 1e-8.
constexpr double kAprioriShare = 0.5;
// Pairs whose centres are closer than kNearCentres times the sum of their radii are near: there the
// closed form in double costs about seven to eleven point factors (bench_kernels: 0.92 µs a pair on
// the near pairs of the 8×8 cube, against 0.08-0.13 µs a point factor with and without AVX2), so no
// rule of more than kNearRulePoints points is tried on them (nor the rule pairs, 13 points and up).
// The 4×4 cube at 1e-4 computes in 3.2 ms so (4.0 with the rules), at 1e-8 in 6.8 ms with a max
// error of 1.0e-10 (10.6 ms and 9.6e-10).
constexpr double kNearCentres = 2.5;
constexpr int kNearRulePoints = 9;
// Kernel evaluations of the double Gauss rule that cost one exact point factor (a quad's contour): a
// kernel costs ~0.8 ns in AVX2's lanes (2 ns in two), a point factor 0.08 µs (0.13), the rule's two
// quadratures some 20 kernels' worth. The 4×4 to 12×12 cubes take the same time to noise from 20 to
// 150, and with kNearExactPoints 7 or 11, at 1e-4 and at 1e-8. And the closed form's cost on near
// pairs in point factors (above).
constexpr double kKernelsPerPointFactor = 60.0;
constexpr double kNearExactPoints = 7.0;

// M, J and Q exactly: Gauss order 3 is exact for degree 5 per direction on the triangles' collapsed
// squares, and |x - c|⁴ times the Duffy Jacobian has degree 5.
// The triangles are the fan from the first vertex: their signed areas add up to the polygon's, concave
// or not, so the moments are exact either way (a convex polygon's fan is triangulatePolygon's).
void momentsOf(const Patch& p, PatchShape& shape) {
    thread_local std::vector<AreaSample> samples;  // reused from patch to patch
    samples.clear();
    for (size_t k = 1; k + 1 < p.vertices.size(); ++k) {
        const Vec3 tri[3] = {p.vertices[0], p.vertices[k], p.vertices[k + 1]};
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

// The lower order m of the rule pair ruleFor starts from: g ≈ A_o A_q / (π d²) and error_m ≈ g ρ^(-2m),
// ρ = 4 d / mapRadius.
int predictedOrder(const Patch& o, const Patch& q, const PatchShape& shape, double distance, double target) {
    const double rho = 4.0 * distance / shape.mapRadius;
    int m = 1;
    const double g = o.area * q.area / (std::numbers::pi * distance * distance);
    for (double e = g / (rho * rho); m < kMaxRuleOrder && e > target; e /= rho * rho) ++m;
    return m;
}

double separation(const Patch& o, const Patch& q) {
    return adaptive_detail::separation(o.vertices, o.normal, o.centroid, q.vertices, q.normal, q.centroid);
}

// Unobstructed separated pair by Gauss rules of the point factor over o: orders m and m + 1 from the
// predicted one, keeping the higher while the two differ by more than the target; their difference is
// the stated error (the rules converge like ρ^(-2m), ρ ≈ 4 d / mapRadius, so the kept rule's error is
// about ρ^(-2) of it). Returns the order kept, 0 when the closed form would be cheaper.
int ruleFor(const Patch& o, const Patch& q, const PatchShape& shape, int predicted, double target, PairOutcome& out,
            AdaptiveStats& stats) {
    const size_t pieces = shape.convexQuad ? 1 : o.vertices.size() - 2;
    int m = predicted;
    const PointFactorTarget toQ(q.vertices, q.normal);
    auto rule = [&](int order) {
        stats.pointEvaluations += uint64_t(order * order) * pieces;
        return integrateOverPolygon(o.vertices, o.normal, order, [&](const Vec3& x) { return toQ(x, o.normal); });
    };
    double low = rule(m);
    for (; m <= kMaxRuleOrder; ++m) {
        const double high = rule(m + 1);
        // From one point to four the rules can agree by chance: there the kept rule's error reaches 2.04x
        // the difference (cube n=6, tests), so the stated bound is 4x; from order 2 on it stays within
        // 0.35x.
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

// gaussDerivativeBound of orders 1 .. maxOrder, each to bound(m, value), by one recurrence (distance and
// half-edges positive).
template <class Bound>
void gaussDerivativeBounds(int maxOrder, double outerArea, double innerArea, const double halfEdge[2], double distance,
                           Bound&& bound) {
    // K_m = 4^m (m!)^4 / ((2m)!)², by the recurrence K_(m+1) / K_m = 4 (m+1)² / (2m+1)²; (h1^2m + h2^2m) /
    // d^(2m+2) as ((h1/d)²)^m + ((h2/d)²)^m over d², by multiplication (pow costs more than the rest).
    const double a = (halfEdge[0] / distance) * (halfEdge[0] / distance);
    const double b = (halfEdge[1] / distance) * (halfEdge[1] / distance);
    double k = 1.0, pa = a, pb = b;
    for (int m = 1; m <= maxOrder; ++m) {
        if (m > 1) {
            k *= 4.0 * double(m * m) / double((2 * m - 1) * (2 * m - 1));
            pa *= a;
            pb *= b;
        }
        bound(m, k * outerArea * innerArea * (pa + pb) / (std::numbers::pi * distance * distance));
    }
}

// The cheapest orders (mo over o, mq over q) of the double tensor Gauss rule of the point-to-point
// kernel over two parallelograms whose bound, gaussDerivativeBound over o plus over q (the inner rule's
// error at each of o's points, |D^n_y k| <= (n+1)!/(π|r|^(n+2)), times A_o), meets `allowed`; its cost
// in kernel evaluations (mo² mq²), or 0 where none of orders up to kMaxDoubleOrder does.
constexpr int kMaxDoubleOrder = 5;
int doubleGaussOrders(const Patch& o, const PatchShape& so, const Patch& q, const PatchShape& sq, double distance,
                      double allowed, int& mo, int& mq, double& bound) {
    if (!(distance > 0.0) || !(so.halfEdge[0] > 0.0) || !(so.halfEdge[1] > 0.0) || !(sq.halfEdge[0] > 0.0) ||
        !(sq.halfEdge[1] > 0.0))
        return 0;
    std::array<double, kMaxDoubleOrder + 1> bo{}, bq{};
    gaussDerivativeBounds(kMaxDoubleOrder, o.area, q.area, so.halfEdge, distance,
                          [&](int m, double b) { bo[size_t(m)] = b; });
    gaussDerivativeBounds(kMaxDoubleOrder, q.area, o.area, sq.halfEdge, distance,
                          [&](int m, double b) { bq[size_t(m)] = b; });
    int best = 0;
    for (int a = 1; a <= kMaxDoubleOrder; ++a)
        for (int b = 1; b <= kMaxDoubleOrder; ++b) {
            const int cost = a * a * b * b;
            if (bo[a] + bq[b] <= allowed && (best == 0 || cost < best)) {
                best = cost;
                mo = a;
                mq = b;
                bound = bo[a] + bq[b];
            }
        }
    return best;
}

// The double Gauss rule of orders mo over parallelogram o and mq over q: the kernel's quadrature over
// their product rules. A thread keeps the last two parallelograms' samples, known by their corner and
// edges (a row's patch is in every pair of it; a patch index would name another patch in the next
// scene a thread computes).
double doubleGauss(const Patch& o, int mo, const Patch& q, int mq) {
    struct Cached {
        Vec3 origin{0.0}, e1{0.0}, e2{0.0};
        int order = 0;
        std::vector<AreaSample> samples;
    };
    thread_local std::array<Cached, 2> cache;
    thread_local size_t next = 0;
    auto samplesOf = [](const Patch& p, int order) -> const std::vector<AreaSample>& {
        const Vec3 origin = p.vertices[0], e1 = p.vertices[1] - origin, e2 = p.vertices[3] - origin;
        for (size_t k = 0; k < cache.size(); ++k) {
            const Cached& c = cache[k];
            if (c.order == order && c.origin == origin && c.e1 == e1 && c.e2 == e2) {
                next = 1 - k;  // the other slot goes first: this one is in use
                return c.samples;
            }
        }
        Cached& c = cache[next];
        next = 1 - next;
        c.origin = origin;
        c.e1 = e1;
        c.e2 = e2;
        c.order = order;
        c.samples.clear();
        parallelogramQuadrature(origin, e1, e2, order, c.samples);
        return c.samples;
    };
    const std::vector<AreaSample>& xs = samplesOf(o, mo);
    const std::vector<AreaSample>& ys = samplesOf(q, mq);
    return kernelQuadrature(xs, o.normal, ys, q.normal);
}

}  // namespace

double separation(std::span<const Vec3> a, const Vec3& normalA, const Vec3& centreA, std::span<const Vec3> b,
                  const Vec3& normalB, const Vec3& centreB) {
    double best = 0.0;
    auto along = [&](const Vec3& u) {
        double hiA = -std::numeric_limits<double>::infinity(), loB = std::numeric_limits<double>::infinity();
        for (const Vec3& v : a) hiA = std::max(hiA, dot(u, v));
        for (const Vec3& v : b) loB = std::min(loB, dot(u, v));
        best = std::max(best, loB - hiA);
    };
    const Vec3 between = centreB - centreA;
    if (dot(between, between) > 0.0) along(normalize(between));
    along(normalA);
    along(-normalB);
    const Vec3 both = normalA - normalB;
    if (dot(both, both) > 1e-6) along(normalize(both));
    return best;
}

PatchShape shapeOf(const Patch& p) {
    PatchShape shape{2.0 * p.radius, false};
    if (isConvexQuad(p.vertices, p.normal)) {
        const Vec3& a = p.vertices[0];
        const double e1 = 0.5 * std::max(length(p.vertices[1] - a), length(p.vertices[2] - p.vertices[3]));
        const double e2 = 0.5 * std::max(length(p.vertices[3] - a), length(p.vertices[2] - p.vertices[1]));
        shape.mapRadius = e1 + e2;
        shape.convexQuad = true;
        // A parallelogram within rounding (the bilinear map's uv term p0 - p1 + p2 - p3 vanishes): the map
        // is affine and the Jacobian constant, as gaussDerivativeBound needs.
        const Vec3 twist = p.vertices[0] - p.vertices[1] + p.vertices[2] - p.vertices[3];
        if (length(twist) <= 1e-12 * p.radius) {
            shape.halfEdge[0] = 0.5 * length(p.vertices[1] - a);
            shape.halfEdge[1] = 0.5 * length(p.vertices[3] - a);
        }
    }
    // Otherwise Duffy fans from vertex 0: the collapsed square's derivatives are at most the fan's edge
    // lengths, half of them per unit of the reference coordinates; the bounding diameter bounds those.
    momentsOf(p, shape);
    return shape;
}

// The cheapest rules come with an a-priori bound. Over the region where both cosines are positive,
// the kernel K(x, y) = k(y - x), k(r) = (n_o·r)(-n_q·r) / (π |r|⁴), has |v·D²k(r) v| <= 6 |v|² / (π |r|⁴)
// for every direction v (the maximum of a homogeneous function of degree -2 with unit-vector
// cosines, reached along r: (1 + t)^-2 has second derivative 6). The midpoint rule at the area
// centroids has no linear error term, so with d the gap between the bounding spheres (a lower bound on
// |y - x| over the segments the Taylor remainder runs along) and J = ∫|x - c|² dA:
//   centroid × centroid:           |A_o A_q k(c_q - c_o) - g| <= 3 (A_q J_o + A_o J_q) / (π d⁴);
//   centroid × the exact contour:  |A_o F(c_o -> q) - g|      <= 3 A_q J_o / (π d⁴)  (the point factor's
//                                   Hessian is bounded by A_q times the kernel's).
PairOutcome unobstructedPair(const PairContext& ctx, size_t i, size_t j, bool front, double target, AdaptiveStats& row,
                             bool* needsClosedForm) {
    const auto& p = ctx.scene.patches;
    const auto& shapes = ctx.shapes;
    const size_t o = outerOf(ctx, i, j), q = o == i ? j : i;
    const Patch& po = p[o];
    const Patch& pq = p[q];
    PairOutcome un;
    // The double Gauss rule where both are parallelograms in front of each other: its cheapest orders,
    // once the centroid's Taylor rule has not done.
    const bool parallelograms = front && shapes[o].halfEdge[0] > 0.0 && shapes[q].halfEdge[0] > 0.0;
    double distance = -1.0;  // separation(po, pq), once needed
    auto separated = [&] {
        if (distance < 0.0) distance = separation(po, pq);
        return distance;
    };
    int mo = 0, mq = 0, doubleCost = -1;
    double doubleBound = 0.0;
    auto doubleRule = [&] {
        if (doubleCost < 0)
            doubleCost = parallelograms && separated() > 0.0
                             ? doubleGaussOrders(po, shapes[o], pq, shapes[q], distance, kAprioriShare * target, mo, mq,
                                                 doubleBound)
                             : 0;
        return doubleCost;
    };
    auto useDouble = [&]() -> PairOutcome {
        ++row.doubleRulePairs;
        return {std::max(0.0, doubleGauss(po, mo, pq, mq)), doubleBound};
    };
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
        if (doubleRule() > 0 && doubleCost < kKernelsPerPointFactor) return useDouble();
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
    // One Gauss rule with its a-priori bound (gaussDerivativeBound), where o is a parallelogram and the
    // pair in front and apart, when its m² points cost no more than the rule pair predicted below.
    // Near pairs take at most kNearRulePoints points, then the closed form (which is exact).
    const bool near = centreDistance < kNearCentres * (po.radius + pq.radius);
    const int predicted = front ? predictedOrder(po, pq, shapes[o], centreDistance, target) : 0;
    // The double rule's cost in point factors.
    const double doublePoints = doubleRule() > 0 ? double(doubleCost) / kKernelsPerPointFactor : 1e300;
    if (front && shapes[o].halfEdge[0] > 0.0) {
        separated();
        const int pair = predicted * predicted + (predicted + 1) * (predicted + 1);
        const int cheapest = near ? std::min(kNearRulePoints, pair) : pair;
        for (int m = 1; m <= kMaxAdaptiveOrder && m * m <= cheapest; ++m) {
            if (double(m * m) >= doublePoints) return useDouble();
            const double bound = gaussDerivativeBound(m, po.area, pq.area, shapes[o].halfEdge, distance);
            if (bound > kAprioriShare * target) continue;
            row.pointEvaluations += uint64_t(m * m);
            const PointFactorTarget toQ(pq.vertices, pq.normal);
            const double g =
                integrateOverPolygon(po.vertices, po.normal, m, [&](const Vec3& x) { return toQ(x, po.normal); });
            ++row.rulePairs;
            ++row.orderCounts[m];
            return {std::max(0.0, g), bound};
        }
    }
    if (doublePoints <= (near ? kNearExactPoints : double(predicted * predicted + (predicted + 1) * (predicted + 1))))
        return useDouble();
    int order = 0;
    // The rule pairs on pairs apart, not near (their bounding spheres are then disjoint too): closer, two
    // low orders can agree by chance (parallel squares 1e-6 apart, strips of aspect 1e3: tests), and
    // where polygons touch without sharing a vertex (a shelf's side face on a wall, meeting a wall
    // patch along part of its edge) the point factor has a log singularity on the contact, where two
    // rules can agree to 4e-6 and be 3.2e-4 off.
    if (front && !near) order = ruleFor(po, pq, shapes[o], predicted, target, un, row);
    if (order > 0) {
        ++row.rulePairs;
        ++row.orderCounts[order];
    } else if (needsClosedForm) {
        *needsClosedForm = true;
    } else {
        return closedFormPair(ctx, i, j, target, row);
    }
    return un;
}

PairOutcome closedFormPair(const PairContext& ctx, size_t i, size_t j, double target, AdaptiveStats& row) {
    const auto& p = ctx.scene.patches;
    // Extended precision only where the entry's target asks for it: a grazing crease's contour sum
    // cancels to ~1e-10 in double, within any target here, and binary128 costs ~12 ms a pair.
    double rounding = 0.0;
    PairOutcome un;
    un.g = exactAreaFormFactorWithin(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal, 0.5 * target, rounding);
    un.bound = kExactRelativeBound * un.g + rounding;
    ++row.exactPairs;
    return un;
}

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

}  // namespace adaptive_detail

double gaussDerivativeBound(int order, double outerArea, double innerArea, const double halfEdge[2], double distance) {
    if (!(distance > 0.0) || !(halfEdge[0] > 0.0) || !(halfEdge[1] > 0.0))
        return std::numeric_limits<double>::infinity();
    // Below order 1 the recurrence's m = 0 term.
    double last = outerArea * innerArea * 2.0 / (std::numbers::pi * distance * distance);
    adaptive_detail::gaussDerivativeBounds(order, outerArea, innerArea, halfEdge, distance,
                                           [&](int, double b) { last = b; });
    return last;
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

}  // namespace ff
