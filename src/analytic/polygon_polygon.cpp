#include "analytic/polygon_polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <type_traits>
#include <vector>

#include "analytic/cpu_features.h"
#include "analytic/extended.h"
#include "analytic/point_polygon.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff {

namespace {

// Edges whose directions differ by less than this sine are treated as parallel: the error of doing so
// is of the order of the sine times the pair integral, far below 1e-12 relative.
constexpr double kParallelSine = 1e-13;
// Lines closer than this (in pair-normalised units) are treated as coplanar.
constexpr double kCoplanarDistance = 1e-13;
// The coplanar closed form evaluates W at the lines' intersection; beyond this many edge lengths from
// the segments its four terms cancel, and the pair goes to quadrature instead.
constexpr double kCoplanarReach = 8.0;

// ---- parallel edges ------------------------------------------------------------------------------

// K(z) with K''(z) = ln(z² + h²), K(0) = 0 when h = 0.
template <class T>
T secondAntiderivativeLog(T z, T h) {
    if (h == T(0)) return z == T(0) ? T(0) : z * z * xp::log(xp::abs(z)) - T(1.5) * z * z;
    const T r2 = z * z + h * h;
    return T(0.5) * (z * z - h * h) * xp::log(r2) - T(1.5) * z * z + T(2) * h * z * xp::atan(z / h);
}

// An edge-pair integral with the size of the terms it was computed from (for the conditioning test:
// the closed forms are differences of antiderivatives that can be much larger than their result).
template <class T>
struct PairValue {
    T value, magnitude;
};

template <class T>
PairValue<T> parallelEdgePair(const xp::V3<T>& p, const xp::V3<T>& dirE, T lengthE, const xp::V3<T>& q,
                              const xp::V3<T>& dirF, T lengthF) {
    // Parametrise f along dirE: t' = (q + t dirF - p)·dirE, h = distance between the lines.
    const xp::V3<T> r = q - p;
    const T t0 = xp::dot(r, dirE);
    const T h = xp::length(r - dirE * t0);
    const T along = xp::dot(dirF, dirE) > T(0) ? lengthF : -lengthF;
    const T b1 = std::min(t0, t0 + along), b2 = std::max(t0, t0 + along);
    const T a1 = 0, a2 = lengthE;
    // ∫∫ ln sqrt((s - t')² + h²) = ½ [K(a2-b1) - K(a1-b1) - K(a2-b2) + K(a1-b2)].
    const T k1 = secondAntiderivativeLog(a2 - b1, h), k2 = secondAntiderivativeLog(a1 - b1, h),
            k3 = secondAntiderivativeLog(a2 - b2, h), k4 = secondAntiderivativeLog(a1 - b2, h);
    return {T(0.5) * (k1 - k2 - k3 + k4), T(0.5) * (xp::abs(k1) + xp::abs(k2) + xp::abs(k3) + xp::abs(k4))};
}

// ---- coplanar edges ------------------------------------------------------------------------------

// Q(Λ) = ∫_0^Λ ln(λ² - 2cλ + 1) dλ, with sine = sqrt(1 - c²) > 0.
template <class T>
T logQuadraticIntegral(T lambda, T c, T sine) {
    const auto prim = [&](T y) {
        return y * xp::log(y * y + sine * sine) - T(2) * y + T(2) * sine * xp::atan(y / sine);
    };
    return prim(lambda - c) - prim(-c);
}

// V(S,T) = ∫_0^S ∫_0^T ln(σ² - 2cστ + τ²) dτ dσ for S, T > 0: split at the diagonal, where the
// integrand is 2 ln σ + ln q(τ/σ) (and symmetrically), each part elementary.
template <class T>
T cornerLogIntegral(T S, T U, T c, T sine) {
    if (S == T(0) || U == T(0)) return T(0);
    return S * U * (xp::log(S * U) - T(1)) +
           T(0.5) * (S * S * logQuadraticIntegral(U / S, c, sine) + U * U * logQuadraticIntegral(S / U, c, sine));
}

// W(S,T) for signed S, T: the integral over the rectangle from the origin (the lines' intersection).
template <class T>
T signedCornerLogIntegral(T S, T U, T c, T sine) {
    const T sign = (S < T(0)) != (U < T(0)) ? T(-1) : T(1);
    return sign * cornerLogIntegral(xp::abs(S), xp::abs(U), sign * c, sine);
}

template <class T>
PairValue<T> coplanarEdgePair(const xp::V3<T>& p, const xp::V3<T>& dirE, T lengthE, const xp::V3<T>& q,
                   const xp::V3<T>& dirF, T lengthF) {
    // Intersection of the lines p + s0 dirE = q + t0 dirF from cross products, which keep their relative
    // precision for nearly parallel lines (the normal equations' (r·e - c r·f)/sin² would cancel).
    const xp::V3<T> r = q - p;
    const T c = xp::dot(dirE, dirF);
    const xp::V3<T> n = xp::cross(dirE, dirF);
    const T nn = xp::dot(n, n);
    const T sine = xp::sqrt(nn);
    const T s0 = xp::dot(xp::cross(r, dirF), n) / nn, t0 = xp::dot(xp::cross(r, dirE), n) / nn;
    const T s1 = -s0, s2 = lengthE - s0, t1 = -t0, t2 = lengthF - t0;
    const T w1 = signedCornerLogIntegral(s2, t2, c, sine), w2 = signedCornerLogIntegral(s1, t2, c, sine),
            w3 = signedCornerLogIntegral(s2, t1, c, sine), w4 = signedCornerLogIntegral(s1, t1, c, sine);
    return {T(0.5) * (w1 - w2 - w3 + w4), T(0.5) * (xp::abs(w1) + xp::abs(w2) + xp::abs(w3) + xp::abs(w4))};
}

// ---- skew edges ----------------------------------------------------------------------------------

// Φ(z) = ∫ ln sqrt(z² + h²) dz = ½ z ln(z² + h²) - z + h atan(z/h).
template <class T>
T logAntiderivative(T z, T h) {
    if (h == T(0)) return z == T(0) ? T(0) : z * xp::log(xp::abs(z)) - z;
    return T(0.5) * z * xp::log(z * z + h * h) - z + h * xp::atan(z / h);
}

// ∫_0^L ln|x - q - t d| dt (d unit).
template <class T>
T pointEdgeLogIntegral(const xp::V3<T>& x, const xp::V3<T>& q, const xp::V3<T>& dir, T lengthF) {
    const xp::V3<T> r = x - q;
    const T t0 = xp::dot(r, dir);
    const T h = xp::length(r - dir * t0);
    return logAntiderivative(lengthF - t0, h) - logAntiderivative(-t0, h);
}

// Gauss–Kronrod 7/15 (QUADPACK qk15 abscissae and weights) to 33 digits, parsed once into binary128 so
// the long double and binary128 evaluations get nodes as accurate as their arithmetic.
struct KronrodTable {
    xp::quad nodes[8], weights[8], gaussWeights[4];  // Gauss weights at Kronrod nodes 1, 3, 5, 7
};

const KronrodTable& kronrodTable() {
    static const KronrodTable table = [] {
        const char* text[20] = {"0.991455371120812639206854697526329",
                                "0.949107912342758524526189684047851",
                                "0.864864423359769072789712788640926",
                                "0.741531185599394439863864773280788",
                                "0.586087235467691130294144845693013",
                                "0.405845151377397166906606412076961",
                                "0.207784955007898467600689403773245",
                                "0.0",
                                "0.022935322010529224963732008058970",
                                "0.063092092629978553290700663189204",
                                "0.104790010322250183839876322541518",
                                "0.140653259715525918745189590510238",
                                "0.169004726639267902826583426598550",
                                "0.190350578064785409913256402421014",
                                "0.204432940075298892414161999234649",
                                "0.209482141084727828012999174891714",
                                "0.129484966168869693270611432679082",
                                "0.279705391489276667901467771423780",
                                "0.381830050505118944950369775488975",
                                "0.417959183673469387755102040816327"};
        KronrodTable t;
        for (int i = 0; i < 8; ++i) t.nodes[i] = strtoflt128(text[i], nullptr);
        for (int i = 0; i < 8; ++i) t.weights[i] = strtoflt128(text[8 + i], nullptr);
        for (int i = 0; i < 4; ++i) t.gaussWeights[i] = strtoflt128(text[16 + i], nullptr);
        return t;
    }();
    return table;
}

template <class T>
struct Interval {
    T a, b, value, error;
};

template <class T, class F>
Interval<T> kronrod15(const F& f, T a, T b) {
    const T mid = T(0.5) * (a + b), half = T(0.5) * (b - a);
    const KronrodTable& kt = kronrodTable();
    const T fc = f(mid);
    T k = fc * T(kt.weights[7]), g = fc * T(kt.gaussWeights[3]);
    for (int i = 0; i < 7; ++i) {
        const T dx = half * T(kt.nodes[i]);
        const T sum = f(mid - dx) + f(mid + dx);
        k += T(kt.weights[i]) * sum;
        if (i % 2 == 1) g += T(kt.gaussWeights[i / 2]) * sum;
    }
    return {a, b, k * half, xp::abs((k - g) * half)};
}

// Globally adaptive: bisect the interval with the largest error estimate until the total estimate is
// below `tolerance` or `maxIntervals` are in use. |K15 - G7| overestimates the K15 error by orders of
// magnitude on smooth pieces, so the value returned is far better than the estimate.
template <class T, class F>
T adaptiveIntegral(const F& f, T a, T b, T tolerance, int maxIntervals = 400) {
    std::vector<Interval<T>> heap;
    heap.reserve(16);
    const auto less = [](const Interval<T>& x, const Interval<T>& y) { return x.error < y.error; };
    heap.push_back(kronrod15(f, a, b));
    T error = heap[0].error;
    while (error > tolerance && int(heap.size()) < maxIntervals) {
        std::pop_heap(heap.begin(), heap.end(), less);
        const Interval<T> worst = heap.back();
        heap.pop_back();
        const T mid = T(0.5) * (worst.a + worst.b);
        if (!(mid > worst.a && mid < worst.b)) {  // cannot split further
            heap.push_back(worst);
            std::push_heap(heap.begin(), heap.end(), less);
            break;
        }
        const Interval<T> left = kronrod15(f, worst.a, mid), right = kronrod15(f, mid, worst.b);
        error += left.error + right.error - worst.error;
        heap.push_back(left);
        std::push_heap(heap.begin(), heap.end(), less);
        heap.push_back(right);
        std::push_heap(heap.begin(), heap.end(), less);
    }
    T sum = 0;
    for (const Interval<T>& i : heap) sum += i.value;
    return sum;
}

template <class T>
PairValue<T> skewEdgePair(const xp::V3<T>& p, const xp::V3<T>& dirE, T lengthE, const xp::V3<T>& q,
                          const xp::V3<T>& dirF, T lengthF) {
    const auto inner = [&](T s) { return pointEdgeLogIntegral(p + dirE * s, q, dirF, lengthF); };
    // Size of the antiderivative values the inner integral subtracts, at the edge's midpoint.
    const xp::V3<T> r = p + dirE * (T(0.5) * lengthE) - q;
    const T t0 = xp::dot(r, dirF), h = xp::length(r - dirF * t0);
    const T magnitude = lengthE * (xp::abs(logAntiderivative(lengthF - t0, h)) + xp::abs(logAntiderivative(-t0, h)));
    // 1e-15 of L_e L_f in double; in the wider types as far as their roundoff allows.
    const T relative = T(std::max(16.0 * xp::epsilon<T>(), std::is_same_v<T, double> ? 1e-15 : 1e-30));
    return {adaptiveIntegral<T>(inner, T(0), lengthE, relative * lengthE * lengthF), magnitude};
}

enum class EdgePairKind { Perpendicular, Parallel, Coplanar, Skew };

// The classification is made once, in double, so every precision evaluates the same formula.
EdgePairKind classifyEdgePair(const Vec3& p, const Vec3& dirE, double lengthE, const Vec3& q, const Vec3& dirF,
                              double lengthF) {
    if (dot(dirE, dirF) == 0.0) return EdgePairKind::Perpendicular;
    const Vec3 n = cross(dirE, dirF);
    const double sine = length(n);
    if (sine <= kParallelSine) return EdgePairKind::Parallel;
    const Vec3 r = q - p;
    if (std::abs(dot(r, n)) / sine > kCoplanarDistance) return EdgePairKind::Skew;
    const double nn = dot(n, n);
    const double s0 = dot(cross(r, dirF), n) / nn, t0 = dot(cross(r, dirE), n) / nn;
    const double reach = kCoplanarReach * std::max(lengthE, lengthF);
    const double farthest = std::max({std::abs(s0), std::abs(s0 - lengthE), std::abs(t0), std::abs(t0 - lengthF)});
    return farthest <= reach ? EdgePairKind::Coplanar : EdgePairKind::Skew;
}

template <class T>
PairValue<T> edgePairIn(EdgePairKind kind, const xp::V3<T>& p, const xp::V3<T>& dirE, T lengthE, const xp::V3<T>& q,
                        const xp::V3<T>& dirF, T lengthF) {
    switch (kind) {
        case EdgePairKind::Perpendicular: return {T(0), T(0)};
        case EdgePairKind::Parallel: return parallelEdgePair<T>(p, dirE, lengthE, q, dirF, lengthF);
        case EdgePairKind::Coplanar: return coplanarEdgePair<T>(p, dirE, lengthE, q, dirF, lengthF);
        case EdgePairKind::Skew: return skewEdgePair<T>(p, dirE, lengthE, q, dirF, lengthF);
    }
    return {T(0), T(0)};
}

// Endpoints as given (exact inputs) and, for the classification, direction and length in double.
struct Edge {
    Vec3 start, end, dir;
    double length;
};

// The polygon's edges of positive length into `edges` (emptied first).
void edgesOf(std::span<const Vec3> polygon, std::vector<Edge>& edges) {
    edges.clear();
    for (size_t k = 0; k < polygon.size(); ++k) {
        const Vec3& a = polygon[k];
        const Vec3& b = polygon[(k + 1) % polygon.size()];
        const double len = length(b - a);
        if (len > 0.0) edges.push_back({a, b, (b - a) / len, len});
    }
}

// An edge's start, unit direction and length formed in precision T from its endpoints: nearly
// coplanar pairs (a crease of 1e-6 rad, F ∝ θ²) need the cosine of their directions to far better
// than the 1e-16 of a direction rounded to double.
template <class T>
struct EdgeIn {
    xp::V3<T> start, dir;
    T length;
    explicit EdgeIn(const Edge& e) : start(xp::V3<T>::from(e.start)) {
        const xp::V3<T> d = xp::V3<T>::from(e.end) - start;
        length = xp::length(d);
        dir = d / length;
    }
};

// Σ_e Σ_f (d_e·d_f) ∫∫ ln r / (2π), in precision T, with the absolute sum for the conditioning test.
template <class T>
xp::Conditioned contourSumIn(const std::vector<Edge>& ei, const std::vector<Edge>& ej,
                             const std::vector<EdgePairKind>& kinds) {
    T sum = 0, absSum = 0;
    size_t k = 0;
    thread_local std::vector<EdgeIn<T>> fj;  // reused: a pair's closed form allocates nothing
    fj.clear();
    for (const Edge& f : ej) fj.emplace_back(f);
    for (const Edge& edge : ei) {
        const EdgeIn<T> e(edge);
        for (const EdgeIn<T>& f : fj) {
            const EdgePairKind kind = kinds[k++];
            if (kind == EdgePairKind::Perpendicular) continue;
            // The cosine in T too: for nearly perpendicular pairs it is the small factor.
            const T cosine = xp::dot(e.dir, f.dir);
            const PairValue<T> pair = edgePairIn<T>(kind, e.start, e.dir, e.length, f.start, f.dir, f.length);
            sum += cosine * pair.value;
            absSum += xp::abs(cosine) * std::max(xp::abs(pair.value), pair.magnitude);
        }
    }
    const T scale = T(0.5) * T(std::numbers::inv_pi);
    return {double(sum * scale), double(absSum * scale)};
}

// ---- polygons ------------------------------------------------------------------------------------

// True when (a, na) should be the first argument of the canonical evaluation: it makes
// exactAreaFormFactor symmetric to the bit.
bool canonicalFirst(std::span<const Vec3> a, std::span<const Vec3> b) {
    if (a.size() != b.size()) return a.size() < b.size();
    for (size_t k = 0; k < a.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            if (a[k][c] != b[k][c]) return a[k][c] < b[k][c];
        }
    }
    return true;
}

double areaRule(std::span<const Vec3> outer, const Vec3& outerNormal, std::span<const Vec3> inner,
                const Vec3& innerNormal, int order) {
    return integrateOverPolygon(outer, outerNormal, order, [&](const Vec3& x) {
        return pointToPolygonFormFactor(x, outerNormal, inner, innerNormal);
    });
}

double exactCanonical(std::span<const Vec3> polygonI, const Vec3& normalI, std::span<const Vec3> polygonJ,
                      const Vec3& normalJ, double absoluteTolerance, double& roundingBound) {
    const BoundingSphere si = vertexBoundingSphere(polygonI), sj = vertexBoundingSphere(polygonJ);
    const double scale = std::max(si.radius, sj.radius);
    if (!(scale > 0.0)) return 0.0;
    // Coplanar or touching-plane vertices within this distance count as on the plane.
    const double tolerance = planeTolerance(polygonI, si.radius, polygonJ, sj.radius);
    // Reused on the thread (the rules and contour sums below do not call back into this function).
    thread_local std::vector<Vec3> clippedI, clippedJ, ni, nj;
    clipToHalfSpace(polygonJ, polygonI[0], normalI, tolerance, clippedJ);
    if (clippedJ.size() < 3) return 0.0;
    clipToHalfSpace(polygonI, polygonJ[0], normalJ, tolerance, clippedI);
    if (clippedI.size() < 3) return 0.0;

    // Pair-normalised coordinates: centred between the polygons, unit = the larger radius.
    const Vec3 centre = 0.5 * (si.centre + sj.centre);
    const double inv = 1.0 / scale;
    ni.resize(clippedI.size());
    nj.resize(clippedJ.size());
    for (size_t k = 0; k < clippedI.size(); ++k) ni[k] = (clippedI[k] - centre) * inv;
    for (size_t k = 0; k < clippedJ.size(); ++k) nj[k] = (clippedJ[k] - centre) * inv;

    const BoundingSphere ci = vertexBoundingSphere(ni), cj = vertexBoundingSphere(nj);
    const double gap = length(ci.centre - cj.centre) - ci.radius - cj.radius;
    double value;
    const bool iOuter = ci.radius <= cj.radius;
    const double outerRadius = iOuter ? ci.radius : cj.radius;
    if (outerRadius > 0.0 && gap >= kFarGap * outerRadius) {
        const int order = gaussOrderForSeparation(gap / outerRadius);
        value = iOuter ? areaRule(ni, normalI, nj, normalJ, order) : areaRule(nj, normalJ, ni, normalI, order);
    } else {
        double rounding = 0.0;
        value = doubleContourIntegral(ni, nj, absoluteTolerance / (scale * scale), rounding);
        roundingBound = rounding * scale * scale;
    }
    return std::max(0.0, value) * scale * scale;
}

}  // namespace

double doubleContourIntegral(std::span<const Vec3> polygonI, std::span<const Vec3> polygonJ) {
    double unused = 0.0;
    return doubleContourIntegral(polygonI, polygonJ, 0.0, unused);
}

double doubleContourIntegral(std::span<const Vec3> polygonI, std::span<const Vec3> polygonJ, double absoluteTolerance,
                             double& roundingBound) {
    // Relative accuracy asked of each precision before the next is tried.
    constexpr double kTarget = 1e-13;
    roundingBound = 0.0;
    // Reused on the thread (nothing here calls back into this function).
    thread_local std::vector<Edge> ei, ej;
    thread_local std::vector<EdgePairKind> kinds;
    edgesOf(polygonI, ei);
    edgesOf(polygonJ, ej);
    kinds.clear();
    for (const Edge& e : ei)
        for (const Edge& f : ej) kinds.push_back(classifyEdgePair(e.start, e.dir, e.length, f.start, f.dir, f.length));
    // The rounding estimate of xp::Conditioned, 4 ε Σ|terms| (absSum is scaled as the value is).
    const auto within = [&](const xp::Conditioned& c, double eps) {
        const double estimate = 4.0 * eps * c.absSum;
        if (absoluteTolerance > 0.0 && estimate <= absoluteTolerance) {
            roundingBound = estimate;
            return true;
        }
        return false;
    };
    const xp::Conditioned d = contourSumIn<double>(ei, ej, kinds);
    if (d.accurateTo<double>(kTarget)) return d.value;
    if (within(d, xp::epsilon<double>())) return d.value;
    const xp::Conditioned l = contourSumIn<long double>(ei, ej, kinds);
    if (l.accurateTo<long double>(kTarget)) return l.value;
    if (within(l, xp::epsilon<long double>())) return l.value;
    return contourSumIn<xp::quad>(ei, ej, kinds).value;
}

double exactAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI, std::span<const Vec3> polygonJ,
                           const Vec3& normalJ) {
    double unused = 0.0;
    return exactAreaFormFactorWithin(polygonI, normalI, polygonJ, normalJ, 0.0, unused);
}

double exactAreaFormFactorWithin(std::span<const Vec3> polygonI, const Vec3& normalI, std::span<const Vec3> polygonJ,
                                 const Vec3& normalJ, double absoluteTolerance, double& roundingBound) {
    roundingBound = 0.0;
    if (polygonI.size() < 3 || polygonJ.size() < 3) return 0.0;
    return canonicalFirst(polygonI, polygonJ)
               ? exactCanonical(polygonI, normalI, polygonJ, normalJ, absoluteTolerance, roundingBound)
               : exactCanonical(polygonJ, normalJ, polygonI, normalI, absoluteTolerance, roundingBound);
}

double contourAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI, std::span<const Vec3> polygonJ,
                             const Vec3& normalJ, int order) {
    if (polygonI.size() < 3 || polygonJ.size() < 3) return 0.0;
    // Points of i behind j's plane see j's back: clip them away first (exact, not sampled).
    const std::vector<Vec3> clippedI = clipToHalfSpace(polygonI, polygonJ[0], normalJ);
    if (clippedI.size() < 3) return 0.0;
    return areaRule(clippedI, normalI, polygonJ, normalJ, order);
}

double quadratureAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI,
                                std::span<const Vec3> polygonJ, const Vec3& normalJ, int order) {
    return quadratureAreaFormFactor(polygonI, normalI, order, polygonJ, normalJ, order);
}

double quadratureAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI, int orderI,
                                std::span<const Vec3> polygonJ, const Vec3& normalJ, int orderJ) {
    if (polygonI.size() < 3 || polygonJ.size() < 3) return 0.0;
    // Reused from call to call on a thread (the adaptive integrator calls this per pair).
    thread_local std::vector<AreaSample> si, sj;
    si.clear();
    sj.clear();
    polygonQuadrature(polygonI, normalI, orderI, si);
    polygonQuadrature(polygonJ, normalJ, orderJ, sj);
    return kernelQuadrature(si, normalI, sj, normalJ);
}

namespace {

// kernelQuadrature in lanes of L doubles (GCC/Clang vector extensions), four lanes of sums in all
// whatever L is: j's samples in groups of four, lane k of a group summing the kernel at its k-th
// sample, the four lanes added in one fixed order per sample of i. So the two instruction sets below
// give the same bits, and either gives the same as any thread count. The mask takes the terms of
// coincident nodes and nodes behind a plane out after the fact (their quotients may be inf or NaN).
template <class Lanes, class Mask, int L>
[[gnu::always_inline]] inline double kernelQuadratureIn(std::span<const AreaSample> si, const Vec3& normalI,
                                                        std::span<const AreaSample> sj, const Vec3& normalJ) {
    constexpr size_t kGroup = 4 / L;  // vectors per group of four samples
    const size_t groups = (sj.size() + 3) / 4, vectors = groups * kGroup;
    // j's samples by coordinate (zero weight past the end), reused on the thread; loaded L at a time
    // by memcpy (a std::vector of lane types would need operator new to align them to 32 bytes).
    thread_local std::vector<double> x, y, z, w;
    x.resize(groups * 4);
    y.resize(groups * 4);
    z.resize(groups * 4);
    w.resize(groups * 4);
    for (size_t k = 0; k < groups * 4; ++k) {
        const bool in = k < sj.size();
        x[k] = in ? sj[k].point.x : 0.0;
        y[k] = in ? sj[k].point.y : 0.0;
        z[k] = in ? sj[k].point.z : 0.0;
        w[k] = in ? sj[k].weight : 0.0;
    }
    double sum = 0.0;
    for (const AreaSample& a : si) {
        Lanes inner[kGroup] = {};
        for (size_t v = 0; v < vectors; ++v) {
            Lanes rx, ry, rz, weight;
            std::memcpy(&rx, x.data() + v * L, sizeof rx);
            std::memcpy(&ry, y.data() + v * L, sizeof ry);
            std::memcpy(&rz, z.data() + v * L, sizeof rz);
            std::memcpy(&weight, w.data() + v * L, sizeof weight);
            rx -= a.point.x;
            ry -= a.point.y;
            rz -= a.point.z;
            const Lanes r2 = rx * rx + ry * ry + rz * rz;
            const Lanes ci = normalI.x * rx + normalI.y * ry + normalI.z * rz;
            const Lanes cj = -(normalJ.x * rx + normalJ.y * ry + normalJ.z * rz);
            const Lanes term = weight * ci * cj / (r2 * r2);
            const Mask keep = (r2 > 0.0) & (ci > 0.0) & (cj > 0.0);
            inner[v % kGroup] += reinterpret_cast<Lanes>(reinterpret_cast<Mask>(term) & keep);
        }
        double lane[4];
        for (size_t g = 0; g < kGroup; ++g)
            for (int l = 0; l < L; ++l) lane[g * L + size_t(l)] = inner[g][l];
        sum += a.weight * ((lane[0] + lane[1]) + (lane[2] + lane[3]));
    }
    return sum * std::numbers::inv_pi;
}

double kernelQuadrature2(std::span<const AreaSample> si, const Vec3& normalI, std::span<const AreaSample> sj,
                         const Vec3& normalJ) {
    return kernelQuadratureIn<Lanes2, Mask2, 2>(si, normalI, sj, normalJ);
}

#if defined(__x86_64__)
// AVX2's four lanes: some 3x the two lanes' speed at the double rule's orders 3 to 5 (0.8 against 2.0
// ns a kernel here). No FMA: it would round differently from the two lanes.
[[gnu::target("avx2")]] double kernelQuadrature4(std::span<const AreaSample> si, const Vec3& normalI,
                                                 std::span<const AreaSample> sj, const Vec3& normalJ) {
    return kernelQuadratureIn<Lanes4, Mask4, 4>(si, normalI, sj, normalJ);
}
#endif

}  // namespace

double detail::kernelQuadratureTwoLanes(std::span<const AreaSample> si, const Vec3& normalI,
                                        std::span<const AreaSample> sj, const Vec3& normalJ) {
    return kernelQuadrature2(si, normalI, sj, normalJ);
}

bool detail::kernelQuadratureFourLanes(std::span<const AreaSample> si, const Vec3& normalI,
                                       std::span<const AreaSample> sj, const Vec3& normalJ, double& value) {
#if defined(__x86_64__)
    if (!hasAvx2()) return false;
    value = kernelQuadrature4(si, normalI, sj, normalJ);
    return true;
#else
    (void)si, (void)normalI, (void)sj, (void)normalJ, (void)value;
    return false;
#endif
}

double kernelQuadrature(std::span<const AreaSample> si, const Vec3& normalI, std::span<const AreaSample> sj,
                        const Vec3& normalJ) {
#if defined(__x86_64__)
    if (hasAvx2()) return kernelQuadrature4(si, normalI, sj, normalJ);
#endif
    return kernelQuadrature2(si, normalI, sj, normalJ);
}

}  // namespace ff
