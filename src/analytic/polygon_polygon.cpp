#include "analytic/polygon_polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "analytic/point_polygon.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff {

namespace {

constexpr double kInvTwoPi = 0.5 * std::numbers::inv_pi;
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
double secondAntiderivativeLog(double z, double h) {
    if (h == 0.0) return z == 0.0 ? 0.0 : z * z * std::log(std::abs(z)) - 1.5 * z * z;
    const double r2 = z * z + h * h;
    return 0.5 * (z * z - h * h) * std::log(r2) - 1.5 * z * z + 2.0 * h * z * std::atan(z / h);
}

double parallelEdgePair(const Vec3& p, const Vec3& dirE, double lengthE, const Vec3& q, const Vec3& dirF,
                        double lengthF) {
    // Parametrise f along dirE: t' = (q + t dirF - p)·dirE, h = distance between the lines.
    const Vec3 r = q - p;
    const double t0 = dot(r, dirE);
    const double h = length(r - t0 * dirE);
    const double along = dot(dirF, dirE) > 0.0 ? lengthF : -lengthF;
    const double b1 = std::min(t0, t0 + along), b2 = std::max(t0, t0 + along);
    const double a1 = 0.0, a2 = lengthE;
    // ∫∫ ln sqrt((s - t')² + h²) = ½ [K(a2-b1) - K(a1-b1) - K(a2-b2) + K(a1-b2)].
    return 0.5 * (secondAntiderivativeLog(a2 - b1, h) - secondAntiderivativeLog(a1 - b1, h) -
                  secondAntiderivativeLog(a2 - b2, h) + secondAntiderivativeLog(a1 - b2, h));
}

// ---- coplanar edges ------------------------------------------------------------------------------

// Q(Λ) = ∫_0^Λ ln(λ² - 2cλ + 1) dλ, with sine = sqrt(1 - c²) > 0.
double logQuadraticIntegral(double lambda, double c, double sine) {
    const auto prim = [&](double y) {
        return y * std::log(y * y + sine * sine) - 2.0 * y + 2.0 * sine * std::atan(y / sine);
    };
    return prim(lambda - c) - prim(-c);
}

// V(S,T) = ∫_0^S ∫_0^T ln(σ² - 2cστ + τ²) dτ dσ for S, T > 0: split at the diagonal, where the
// integrand is 2 ln σ + ln q(τ/σ) (and symmetrically), each part elementary.
double cornerLogIntegral(double S, double T, double c, double sine) {
    if (S == 0.0 || T == 0.0) return 0.0;
    return S * T * (std::log(S * T) - 1.0) +
           0.5 * (S * S * logQuadraticIntegral(T / S, c, sine) + T * T * logQuadraticIntegral(S / T, c, sine));
}

// W(S,T) for signed S, T: the integral over the rectangle from the origin (the lines' intersection).
double signedCornerLogIntegral(double S, double T, double c, double sine) {
    const double sign = (S < 0.0) != (T < 0.0) ? -1.0 : 1.0;
    return sign * cornerLogIntegral(std::abs(S), std::abs(T), sign * c, sine);
}

// ---- skew edges ----------------------------------------------------------------------------------

// Φ(z) = ∫ ln sqrt(z² + h²) dz = ½ z ln(z² + h²) - z + h atan(z/h).
double logAntiderivative(double z, double h) {
    if (h == 0.0) return z == 0.0 ? 0.0 : z * std::log(std::abs(z)) - z;
    return 0.5 * z * std::log(z * z + h * h) - z + h * std::atan(z / h);
}

// ∫_0^L ln|x - q - t d| dt (d unit).
double pointEdgeLogIntegral(const Vec3& x, const Vec3& q, const Vec3& dir, double lengthF) {
    const Vec3 r = x - q;
    const double t0 = dot(r, dir);
    const double h = length(r - t0 * dir);
    return logAntiderivative(lengthF - t0, h) - logAntiderivative(-t0, h);
}

// Gauss–Kronrod 7/15 (QUADPACK qk15 abscissae and weights).
constexpr std::array<double, 8> kKronrodNodes = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kKronrodWeights = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kGaussWeights = {  // at Kronrod nodes 1, 3, 5, 7
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Interval {
    double a, b, value, error;
};

template <class F>
Interval kronrod15(const F& f, double a, double b) {
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    const double fc = f(mid);
    double k = fc * kKronrodWeights[7], g = fc * kGaussWeights[3];
    for (int i = 0; i < 7; ++i) {
        const double dx = half * kKronrodNodes[i];
        const double sum = f(mid - dx) + f(mid + dx);
        k += kKronrodWeights[i] * sum;
        if (i % 2 == 1) g += kGaussWeights[i / 2] * sum;
    }
    return {a, b, k * half, std::abs((k - g) * half)};
}

// Globally adaptive: bisect the interval with the largest error estimate until the total estimate is
// below `tolerance` or `maxIntervals` are in use. |K15 - G7| overestimates the K15 error by orders of
// magnitude on smooth pieces, so the value returned is far better than the estimate.
template <class F>
double adaptiveIntegral(const F& f, double a, double b, double tolerance, int maxIntervals = 400) {
    thread_local std::vector<Interval> heap;
    heap.clear();
    const auto less = [](const Interval& x, const Interval& y) { return x.error < y.error; };
    heap.push_back(kronrod15(f, a, b));
    double total = heap[0].value, error = heap[0].error;
    while (error > tolerance && int(heap.size()) < maxIntervals) {
        std::pop_heap(heap.begin(), heap.end(), less);
        const Interval worst = heap.back();
        heap.pop_back();
        const double mid = 0.5 * (worst.a + worst.b);
        if (!(mid > worst.a && mid < worst.b)) {  // cannot split further in double
            heap.push_back(worst);
            std::push_heap(heap.begin(), heap.end(), less);
            break;
        }
        const Interval left = kronrod15(f, worst.a, mid), right = kronrod15(f, mid, worst.b);
        total += left.value + right.value - worst.value;
        error += left.error + right.error - worst.error;
        heap.push_back(left);
        std::push_heap(heap.begin(), heap.end(), less);
        heap.push_back(right);
        std::push_heap(heap.begin(), heap.end(), less);
    }
    // Re-sum to shed the drift of the running updates.
    double sum = 0.0;
    for (const Interval& i : heap) sum += i.value;
    return sum;
}

double skewEdgePair(const Vec3& p, const Vec3& dirE, double lengthE, const Vec3& q, const Vec3& dirF,
                    double lengthF) {
    const auto inner = [&](double s) { return pointEdgeLogIntegral(p + s * dirE, q, dirF, lengthF); };
    return adaptiveIntegral(inner, 0.0, lengthE, 1e-15 * lengthE * std::max(lengthF, 1e-300));
}

// ---- polygons ------------------------------------------------------------------------------------

struct Sphere {
    Vec3 centre;
    double radius;
};

Sphere vertexSphere(std::span<const Vec3> polygon) {
    Vec3 c{0.0};
    for (const Vec3& v : polygon) c += v;
    c /= double(polygon.size());
    double r = 0.0;
    for (const Vec3& v : polygon) r = std::max(r, length(v - c));
    return {c, r};
}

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
    thread_local std::vector<AreaSample> samples;
    samples.clear();
    polygonQuadrature(outer, outerNormal, order, samples);
    double sum = 0.0;
    for (const AreaSample& s : samples) {
        sum += s.weight * pointToPolygonFormFactor(s.point, outerNormal, inner, innerNormal);
    }
    return sum;
}

double exactCanonical(std::span<const Vec3> polygonI, const Vec3& normalI, std::span<const Vec3> polygonJ,
                      const Vec3& normalJ) {
    const Sphere si = vertexSphere(polygonI), sj = vertexSphere(polygonJ);
    const double scale = std::max(si.radius, sj.radius);
    if (!(scale > 0.0)) return 0.0;
    // Coplanar or touching-plane vertices within this distance count as on the plane.
    const double planeTolerance = 1e-13 * scale;
    const std::vector<Vec3> clippedJ = clipToHalfSpace(polygonJ, polygonI[0], normalI, planeTolerance);
    if (clippedJ.size() < 3) return 0.0;
    const std::vector<Vec3> clippedI = clipToHalfSpace(polygonI, polygonJ[0], normalJ, planeTolerance);
    if (clippedI.size() < 3) return 0.0;

    // Pair-normalised coordinates: centred between the polygons, unit = the larger radius.
    const Vec3 centre = 0.5 * (si.centre + sj.centre);
    const double inv = 1.0 / scale;
    std::vector<Vec3> ni(clippedI.size()), nj(clippedJ.size());
    for (size_t k = 0; k < clippedI.size(); ++k) ni[k] = (clippedI[k] - centre) * inv;
    for (size_t k = 0; k < clippedJ.size(); ++k) nj[k] = (clippedJ[k] - centre) * inv;

    const Sphere ci = vertexSphere(ni), cj = vertexSphere(nj);
    const double gap = length(ci.centre - cj.centre) - ci.radius - cj.radius;
    double value;
    const bool iOuter = ci.radius <= cj.radius;
    const double outerRadius = iOuter ? ci.radius : cj.radius;
    if (outerRadius > 0.0 && gap >= kFarGap * outerRadius) {
        const int order = gaussOrderForSeparation(gap / outerRadius);
        value = iOuter ? areaRule(ni, normalI, nj, normalJ, order) : areaRule(nj, normalJ, ni, normalI, order);
    } else {
        value = doubleContourIntegral(ni, nj);
    }
    return std::max(0.0, value) * scale * scale;
}

}  // namespace

double edgePairLogIntegral(const Vec3& p, const Vec3& dirE, double lengthE, const Vec3& q, const Vec3& dirF,
                           double lengthF) {
    if (lengthE == 0.0 || lengthF == 0.0) return 0.0;
    const Vec3 n = cross(dirE, dirF);
    const double sine = length(n);
    if (sine <= kParallelSine) return parallelEdgePair(p, dirE, lengthE, q, dirF, lengthF);
    const Vec3 r = q - p;
    const double lineDistance = std::abs(dot(r, n)) / sine;
    if (lineDistance <= kCoplanarDistance) {
        // Intersection of the lines: p + s0 dirE = q + t0 dirF (least squares).
        const double c = dot(dirE, dirF);
        const double re = dot(r, dirE), rf = dot(r, dirF);
        const double det = sine * sine;
        const double s0 = (re - c * rf) / det, t0 = (c * re - rf) / det;
        const double reach = kCoplanarReach * std::max(lengthE, lengthF);
        if (std::max({std::abs(s0), std::abs(s0 - lengthE), std::abs(t0), std::abs(t0 - lengthF)}) <= reach) {
            const double s1 = -s0, s2 = lengthE - s0, t1 = -t0, t2 = lengthF - t0;
            return 0.5 * (signedCornerLogIntegral(s2, t2, c, sine) - signedCornerLogIntegral(s1, t2, c, sine) -
                          signedCornerLogIntegral(s2, t1, c, sine) + signedCornerLogIntegral(s1, t1, c, sine));
        }
    }
    return skewEdgePair(p, dirE, lengthE, q, dirF, lengthF);
}

double doubleContourIntegral(std::span<const Vec3> polygonI, std::span<const Vec3> polygonJ) {
    const size_t m = polygonI.size(), n = polygonJ.size();
    thread_local std::vector<Vec3> dirJ;
    thread_local std::vector<double> lenJ;
    dirJ.resize(n);
    lenJ.resize(n);
    for (size_t f = 0; f < n; ++f) {
        const Vec3 d = polygonJ[(f + 1) % n] - polygonJ[f];
        lenJ[f] = length(d);
        dirJ[f] = lenJ[f] > 0.0 ? d / lenJ[f] : Vec3{0.0};
    }
    double sum = 0.0;
    for (size_t e = 0; e < m; ++e) {
        const Vec3 d = polygonI[(e + 1) % m] - polygonI[e];
        const double lenE = length(d);
        if (lenE == 0.0) continue;
        const Vec3 dirE = d / lenE;
        for (size_t f = 0; f < n; ++f) {
            if (lenJ[f] == 0.0) continue;
            const double cosine = dot(dirE, dirJ[f]);
            if (cosine == 0.0) continue;  // perpendicular edges contribute nothing
            sum += cosine * edgePairLogIntegral(polygonI[e], dirE, lenE, polygonJ[f], dirJ[f], lenJ[f]);
        }
    }
    return kInvTwoPi * sum;
}

double exactAreaFormFactor(std::span<const Vec3> polygonI, const Vec3& normalI, std::span<const Vec3> polygonJ,
                           const Vec3& normalJ) {
    if (polygonI.size() < 3 || polygonJ.size() < 3) return 0.0;
    return canonicalFirst(polygonI, polygonJ) ? exactCanonical(polygonI, normalI, polygonJ, normalJ)
                                              : exactCanonical(polygonJ, normalJ, polygonI, normalI);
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
    if (polygonI.size() < 3 || polygonJ.size() < 3) return 0.0;
    std::vector<AreaSample> si, sj;
    polygonQuadrature(polygonI, normalI, order, si);
    polygonQuadrature(polygonJ, normalJ, order, sj);
    double sum = 0.0;
    for (const AreaSample& a : si) {
        for (const AreaSample& b : sj) {
            const Vec3 r = b.point - a.point;
            const double r2 = dot(r, r);
            if (r2 == 0.0) continue;  // coincident nodes of touching patches: the kernel is singular
            const double ci = dot(normalI, r), cj = -dot(normalJ, r);
            if (ci <= 0.0 || cj <= 0.0) continue;
            sum += a.weight * b.weight * ci * cj / (r2 * r2);
        }
    }
    return sum * std::numbers::inv_pi;
}

}  // namespace ff
