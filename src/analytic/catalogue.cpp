// Closed-form configuration factors (Howell's catalogue; Siegel & Howell), evaluated in __float128.
//
// How the code differs from the textbook formulas (all rearrangements are exact identities):
// - C-11: ln[(1+X²)(1+Y²)/(1+X²+Y²)] is written log1p(X²Y²/(1+X²+Y²)), and each
//   X√(1+Y²)atan(X/√(1+Y²)) − X atan X is written as (s−1)atan(X/s) − atan(X(s−1)/(s+X²)) with
//   s − 1 = Y²/(s+1). The textbook bracket is O(X²Y²) made of O(X²) terms (2·log10(1/X) digits lost
//   for X, Y ≪ 1); every rewritten term is O(X²Y²) or smaller, so rounding stays at the result's size.
// - C-13 and the general perpendicular pair (reference.md 1.2, 1.4) are alternating 16-term sums
//   Σ(−1)^{i+j+k+l} T(u_ik, v_jl). Parts of T that are constant, depend on one offset only, or are one
//   offset times a function of the other sum to exactly zero and are dropped. Which parts to drop
//   depends on the regime (far along c, far along one axis, nearly coplanar), so each sum is formed in
//   several such exact forms and the one whose terms are smallest, hence cancel least, is returned.
//   In the far field the textbook terms are O(c²·ln c) for a result O(L⁴/c²).
// - Point to rectangle: the four signed corners are regrouped so that each pair of atans becomes one
//   atan2 of the angle between them, plus (parallel case) a nearly-coplanar form.
// - C-41 uses X² − 4q = ((R1−R2)² + 1)((R1+R2)² + 1)/R1⁴, so the square root never cancels, and the
//   root of the quadratic that is small is taken as 2q/(X + √(X² − 4q)).
// - C-16 is evaluated from the double contour integral instead of Howell's printed closed form.
#include "analytic/catalogue.h"

#include <quadmath.h>

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ff::catalogue {
namespace {

using quad = __float128;

quad toQuad(double x) { return static_cast<quad>(x); }
double toDouble(quad x) { return static_cast<double>(x); }

const quad kPi = 4 * atanq(toQuad(1.0));
const quad kHalf = toQuad(0.5);

// ---- argument checks ----------------------------------------------------------------------------

[[noreturn]] void reject(const char* function, const char* argument, double value, const char* rule) {
    std::ostringstream s;
    s.precision(17);
    s << "ff::catalogue::" << function << ": " << argument << " must be " << rule << " (got " << value << ")";
    throw std::invalid_argument(s.str());
}

void requireFinite(const char* function, const char* argument, double value) {
    if (!std::isfinite(value)) reject(function, argument, value, "finite");
}

void requirePositive(const char* function, const char* argument, double value) {
    requireFinite(function, argument, value);
    if (!(value > 0.0)) reject(function, argument, value, "> 0");
}

void requireNonNegative(const char* function, const char* argument, double value) {
    requireFinite(function, argument, value);
    if (!(value >= 0.0)) reject(function, argument, value, ">= 0");
}

void requireInterval(const char* function, const char* lowName, double low, const char* highName,
                     double high) {
    requireFinite(function, lowName, low);
    requireFinite(function, highName, high);
    if (!(low < high)) {
        std::ostringstream s;
        s.precision(17);
        s << "ff::catalogue::" << function << ": need " << lowName << " < " << highName << " (got " << low
          << ", " << high << ")";
        throw std::invalid_argument(s.str());
    }
}

// ---- stable elementary pieces ------------------------------------------------------------------

// 1 − atan(t)/t (= t²/3 − t⁴/5 + …) and log1p(t) − t (= −t²/2 + t³/3 − …), both without the
// cancellation of the direct forms for small t: series below 1/8 (each term at most 1/64 of the one
// before, so 20 terms reach quad precision), direct above, where they lose at most 8 bits.
quad oneMinusAtanRatio(quad t) {
    const quad t2 = t * t;
    if (t2 >= toQuad(1.0 / 64.0)) return 1 - atanq(t) / t;
    quad sum = 0, power = t2;
    for (int k = 1; k <= 20; ++k) {
        const quad term = power / (2 * k + 1);
        sum += (k % 2 == 1) ? term : -term;
        power *= t2;
    }
    return sum;
}

quad log1pMinusIdentity(quad t) {
    if (fabsq(t) >= toQuad(0.125)) return log1pq(t) - t;
    quad sum = 0, power = t * t;
    for (int k = 2; k <= 40; ++k) {
        const quad term = power / k;
        sum += (k % 2 == 1) ? term : -term;
        power *= t;
    }
    return sum;
}

// atan(x2/p) − atan(x1/p) as one angle, p > 0, x1 < x2: atan2((x2 − x1)·p, p² + x1·x2). Stays accurate
// when x1 and x2 are large and close, where the difference of two atans near ±π/2 would cancel.
quad atanDifference(quad x1, quad x2, quad p) { return atan2q((x2 - x1) * p, p * p + x1 * x2); }

// p·atan(u/p) − q·atan(u/q) for 0 ≤ q < p, without cancelling when p − q is small:
// (p − q)·atan(u/p) + q·[atan(u/p) − atan(u/q)], the atan difference folded into one atan (both
// angles lie on the same side of zero, so the difference stays in (−π/2, π/2)). Returned as its two
// parts, for the size estimate below.
struct TwoParts {
    quad first, second;
};
TwoParts pAtanDifference(quad u, quad p, quad q, quad pMinusQ) {
    if (q == 0) return {p * atanq(u / p), 0};
    return {pMinusQ * atanq(u / p), -q * atanq(u * pMinusQ / (p * q + u * u))};
}

// ---- superposition sums with a rounding estimate ------------------------------------------------
//
// The configurations in general position are alternating 16-term sums Σ(−1)^{i+j+k+l} T(u_ik, v_jl)
// of corner offsets. They can be written in several exact forms that cancel to different degrees:
// any part of T that is constant, depends on one offset only, or is u times a function of v (and vice
// versa) sums to exactly zero and may be dropped. Each form below accumulates, next to its value, the
// sum of the magnitudes of everything it added; its rounding error is ~1e-34 times that, so the form
// with the smallest magnitude is the one used.

struct Sum {
    quad value = 0;
    quad size = 0;
    void add(quad part) {
        value += part;
        size += fabsq(part);
    }
    void add(quad part, int sign) { add(sign > 0 ? part : -part); }
};

// The four corner offsets u_ik = a_i − b_k of two intervals a = [a1,a2], b = [b1,b2], with the sign
// (−1)^{i+k} each carries in the sums.
struct Offsets {
    std::array<quad, 4> value{};
    std::array<int, 4> sign{};
    bool separated = false;  // the intervals do not touch: all offsets have one strict sign
    quad overlap = 0;        // length of a ∩ b
};

Offsets offsets(const std::array<quad, 2>& a, const std::array<quad, 2>& b) {
    Offsets o;
    for (std::size_t i = 0; i < 2; ++i)
        for (std::size_t k = 0; k < 2; ++k) {
            const std::size_t n = 2 * i + k;
            o.value[n] = a[i] - b[k];
            o.sign[n] = ((i + k) % 2 == 0) ? 1 : -1;
        }
    o.separated = a[1] < b[0] || b[1] < a[0];
    o.overlap = fmaxq(0, fminq(a[1], b[1]) - fmaxq(a[0], b[0]));
    return o;
}

// C-13 (reference.md 1.2): A1F12 = Σ± G(u,v),
// 2π·G = u·p_v·atan(u/p_v) + v·p_u·atan(v/p_u) − c²/2·ln(u² + v² + c²), p_v = √(v² + c²), p_u = √(u² + c²).

// Mixed form, G(u,v) − G(u,0) − G(0,v) + G(0,0): for u, v ≪ c (far apart along c) each term is
// O(u²v²/c²) like the result, where the textbook terms are O(c²·ln c).
void addParallelMixed(Sum& sum, int sign, quad u, quad v, quad c) {
    const quad c2 = c * c, u2 = u * u, v2 = v * v;
    const quad pv = sqrtq(c2 + v2), pu = sqrtq(c2 + u2);
    const TwoParts a = pAtanDifference(u, pv, c, v2 / (pv + c));
    const TwoParts b = pAtanDifference(v, pu, c, u2 / (pu + c));
    // ln[c²(c² + u² + v²)/((c² + u²)(c² + v²))] = ln(1 − q), q = u²v²/((c² + u²)(c² + v²)) ∈ [0, 1):
    // log1p when q is small, the product form (no cancellation) otherwise.
    const quad den = (c2 + u2) * (c2 + v2), q = u2 * v2 / den;
    const quad logMixed = q < kHalf ? log1pq(-q) : logq(c2 * (c2 + u2 + v2) / den);
    for (const quad part : {u * a.first, u * a.second, v * b.first, v * b.second, -c2 / 2 * logMixed})
        sum.add(part, sign);
}

// Far along u, valid when all four u_ik have one sign s (the x intervals are separated). Then
// u·p_v·atan(u/p_v) = s·(π/2)·u·p_v − p_v²·atan(t)/t with t = p_v/u; the first part is u times a
// function of v (Σ(−1)^{i+k} u_ik = 0), and −p_v² = −v² − c² depends on v only; in
// v·p_u·atan(v/p_u) = v² − v²·(1 − atan(τ)/τ), τ = v/p_u, the v² goes; of −c²/2·ln(p_u² + v²) only
// −c²/2·log1p(v²/p_u²) stays. Each term is O(L⁴/u²).
void addParallelFarAlongU(Sum& sum, int sign, quad u, quad v, quad c) {
    const quad pv2 = v * v + c * c, pu2 = u * u + c * c;
    const quad pv = sqrtq(pv2), pu = sqrtq(pu2);
    for (const quad part : {pv2 * oneMinusAtanRatio(pv / u), -v * v * oneMinusAtanRatio(v / pu),
                            -c * c / 2 * log1pq(v * v / pu2)})
        sum.add(part, sign);
}

// Grazing form, G(u,v;c) − G(u,v;0) with G(u,v;0) = |u·v|/4: for c ≪ u, v (nearly coplanar) each
// term is O(c²) like the result, where the textbook terms are O(u·v). Σ± |u_ik·v_jl|/4 is the
// overlap area of the two projections, which the caller adds back. ln is taken relative to r0² (a
// constant times c², which sums to zero) to keep the log terms small.
void addParallelGrazing(Sum& sum, int sign, quad u, quad v, quad c, quad r02) {
    const quad c2 = c * c, u2 = u * u, v2 = v * v;
    const quad pv = sqrtq(c2 + v2), pu = sqrtq(c2 + u2), av = fabsq(v), au = fabsq(u);
    // p·atan(u/p) − q·atan(u/q) with p = √(v² + c²), q = |v|, p − q = c²/(p + q).
    const TwoParts a = pAtanDifference(u, pv, av, c2 / (pv + av));
    const TwoParts b = pAtanDifference(v, pu, au, c2 / (pu + au));
    for (const quad part :
         {u * a.first, u * a.second, v * b.first, v * b.second, -c2 / 2 * logq((u2 + v2 + c2) / r02)})
        sum.add(part, sign);
}

// reference.md 1.4: A1F12 = (1/π)·Σ± K(u, c), c = √(y_j² + η_l²),
// K(u,c) = (u² − c²)/8·ln(u² + c²) + (c·u/2)·atan(u/c).

// Mixed form, K(u,c) − K(u,0) − K(0,c) = u²/8·ln(1 + c²/u²) − c²/8·ln(1 + u²/c²) + (c·u/2)·atan(u/c).
// The reference's limits (K(u,0) = u²·ln(u²)/8, K(0,0) = 0) are exactly parts that sum to zero, so
// the mixed term is 0 whenever u = 0 or c = 0.
void addPerpendicularMixed(Sum& sum, int sign, quad u, quad c) {
    if (u == 0 || c == 0) return;
    const quad u2 = u * u, c2 = c * c;
    for (const quad part : {u2 / 8 * log1pq(c2 / u2), -c2 / 8 * log1pq(u2 / c2), c * u / 2 * atanq(u / c)})
        sum.add(part, sign);
}

// Far along the common line (all u_ik of one sign s): (c·u/2)·atan(u/c) = s·(π/4)·c·u − c²/2 +
// c²/2·(1 − atan(t)/t), t = c/u, and −c²/8·ln(1 + u²/c²) = −c²/8·ln u² + c²/8·ln c² − c²/8·log1p(t²).
// Dropped: c·u (u times a function of c), c² and c²·ln c² (functions of c), c²·ln u² =
// (y² + η²)·ln u² (additive in y² and η²), and the c²/8 of u²/8·log1p(t²) = u²/8·(log1p(t²) − t²) + c²/8.
// Each remaining term is O(c⁴/u²).
void addPerpendicularFarAlongU(Sum& sum, int sign, quad u, quad c) {
    if (c == 0) return;
    const quad c2 = c * c, t2 = c2 / (u * u);
    for (const quad part :
         {u * u / 8 * log1pMinusIdentity(t2), -c2 / 8 * log1pq(t2), c2 / 2 * oneMinusAtanRatio(c / u)})
        sum.add(part, sign);
}

// B-3 corner, lengths in quad: [a/√(a²+c²)·atan(b/√(a²+c²)) + b/√(b²+c²)·atan(a/√(b²+c²))] / 2π.
quad parallelCorner(quad a, quad b, quad c) {
    const quad pa = sqrtq(a * a + c * c), pb = sqrtq(b * b + c * c);
    return (a / pa * atanq(b / pa) + b / pb * atanq(a / pb)) / (2 * kPi);
}

// reference.md 1.7 corner in lengths (X = a/b, Y = c/b multiplied out, so b = 0 needs no case):
// [atan(b/c) − c/p·atan(b/p)] / 2π, p = √(a² + c²). Written as
// [atan(b/c) − atan(b/p)] + (1 − c/p)·atan(b/p), both parts ≥ 0, with 1 − c/p = a²/(p(p + c)):
// the textbook form cancels to O(a²/c²) for a ≪ c.
quad perpendicularCorner(quad a, quad b, quad c) {
    const quad p = sqrtq(a * a + c * c);
    const quad pMinusC = a * a / (p + c);
    return (atan2q(b * pMinusC, p * c + b * b) + pMinusC / p * atanq(b / p)) / (2 * kPi);
}

// ---- Gauss-Legendre in quad precision, for the one non-elementary integral of C-16 -----------------

constexpr int kGaussOrder = 20;

struct GaussRule {
    std::array<quad, kGaussOrder> node{};  // on [−1, 1]
    std::array<quad, kGaussOrder> weight{};
};

// Nodes by Newton's method on P_n from the Chebyshev-like first guess; converges quadratically, the
// loop bound is only a safeguard.
GaussRule makeGaussRule() {
    GaussRule rule;
    const int n = kGaussOrder;
    for (int i = 0; i < n; ++i) {
        quad x = cosq(kPi * (toQuad(i) + toQuad(0.75)) / (toQuad(n) + kHalf));
        quad derivative = 0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            quad p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const quad p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            derivative = n * (x * p1 - p0) / (x * x - 1);
            const quad step = p1 / derivative;
            x -= step;
            if (fabsq(step) < toQuad(1e-33)) break;
        }
        rule.node[static_cast<std::size_t>(i)] = x;
        rule.weight[static_cast<std::size_t>(i)] = 2 / ((1 - x * x) * derivative * derivative);
    }
    return rule;
}

// f returns a Sum (value and magnitude of its parts); the panel integrates both.
template <class F>
Sum gaussPanel(const F& f, quad a, quad b) {
    static const GaussRule rule = makeGaussRule();
    const quad mid = (a + b) / 2, half = (b - a) / 2;
    Sum panel;
    for (std::size_t k = 0; k < rule.node.size(); ++k) {
        const Sum point = f(mid + half * rule.node[k]);
        panel.value += rule.weight[k] * point.value * half;
        panel.size += rule.weight[k] * point.size * half;
    }
    return panel;
}

// Bisects until a panel and its two halves agree to the tolerance (halved with the panel) or to
// 1e3 times the rounding noise of the integrand (1e-34 of the magnitude of its parts), whichever is
// larger, so that it stops even where the tolerance is below the noise. The panel budget is a
// safeguard only: the integrands here are analytic on the closed interval.
template <class F>
quad integrateAdaptive(const F& f, quad a, quad b, const Sum& whole, quad tolerance, int& panelsLeft) {
    const quad mid = (a + b) / 2;
    const Sum left = gaussPanel(f, a, mid), right = gaussPanel(f, mid, b);
    panelsLeft -= 2;
    const quad noise = toQuad(1e-31) * (left.size + right.size);
    if (panelsLeft <= 0 || fabsq(left.value + right.value - whole.value) <= fmaxq(tolerance, noise))
        return left.value + right.value;
    return integrateAdaptive(f, a, mid, left, tolerance / 2, panelsLeft) +
           integrateAdaptive(f, mid, b, right, tolerance / 2, panelsLeft);
}

template <class F>
quad integrate(const F& f, quad a, quad b, quad tolerance) {
    int panelsLeft = 4000;
    return integrateAdaptive(f, a, b, gaussPanel(f, a, b), tolerance, panelsLeft);
}

// ∫0^l ∫0^l ln √((s − t)² + d²) dt ds for two parallel segments of length l side by side at
// distance d (reference.md 3.1, integrated out): ½(l² − d²)ln(l² + d²) + ½d²ln d² + 2ld·atan(l/d) − 3l²/2.
quad parallelSegmentsLogIntegral(quad l, quad d) {
    quad r = (l * l - d * d) / 2 * logq(l * l + d * d) - 3 * l * l / 2;
    if (d > 0) r += d * d / 2 * logq(d * d) + 2 * l * d * atanq(l / d);
    return r;
}

// ∫_{σ1}^{σ2} ln √(σ² + h²) dσ, h > 0, σ1 < σ2, added to sum. The antiderivative
// ½σ ln(σ² + h²) − σ + h·atan(σ/h) differenced directly cancels when the interval Δ = σ2 − σ1 is short
// against |σ1|; regrouped, every part is O(Δ):
// ½Δ·ln(σ2² + h²) + ½σ1·ln[(σ2² + h²)/(σ1² + h²)] − Δ + h·[atan(σ2/h) − atan(σ1/h)],
// the log ratio as log1p(Δ(σ1 + σ2)/(σ1² + h²)) unless that argument is near −1.
void addLineLogIntegral(Sum& sum, quad sigma1, quad sigma2, quad h, int sign) {
    const quad delta = sigma2 - sigma1, h2 = h * h;
    const quad r1 = sigma1 * sigma1 + h2, r2 = sigma2 * sigma2 + h2;
    const quad x = delta * (sigma1 + sigma2) / r1;
    const quad logRatio = x > -kHalf ? log1pq(x) : logq(r2 / r1);
    for (const quad part :
         {delta / 2 * logq(r2), sigma1 / 2 * logRatio, -delta, h * atanDifference(sigma1, sigma2, h)})
        sum.add(part, sign);
}

}  // namespace

// ---- public functions ------------------------------------------------------------------------------

double parallelAlignedRectangles(double a, double b, double c) {
    requirePositive("parallelAlignedRectangles", "a", a);
    requirePositive("parallelAlignedRectangles", "b", b);
    requirePositive("parallelAlignedRectangles", "c", c);
    const quad x = toQuad(a) / toQuad(c), y = toQuad(b) / toQuad(c);
    const quad x2 = x * x, y2 = y * y;
    // X√(1+Y²)atan(X/√(1+Y²)) − X·atan X, rewritten as in pAtanDifference with p = √(1+Y²), q = 1.
    const quad sx = sqrtq(1 + x2), sy = sqrtq(1 + y2);
    const quad dx = x2 / (sx + 1), dy = y2 / (sy + 1);  // sx − 1, sy − 1
    const quad termX = x * (dy * atanq(x / sy) - atanq(x * dy / (sy + x2)));
    const quad termY = y * (dx * atanq(y / sx) - atanq(y * dx / (sx + y2)));
    const quad logTerm = log1pq(x2 * y2 / (1 + x2 + y2)) / 2;
    return toDouble(2 / (kPi * x * y) * (logTerm + termX + termY));
}

double parallelRectangles(double x1, double x2, double y1, double y2, double xi1, double xi2, double eta1,
                          double eta2, double c) {
    const char* name = "parallelRectangles";
    requireInterval(name, "x1", x1, "x2", x2);
    requireInterval(name, "y1", y1, "y2", y2);
    requireInterval(name, "xi1", xi1, "xi2", xi2);
    requireInterval(name, "eta1", eta1, "eta2", eta2);
    requirePositive(name, "c", c);
    const std::array<quad, 2> x{toQuad(x1), toQuad(x2)}, y{toQuad(y1), toQuad(y2)};
    const std::array<quad, 2> xi{toQuad(xi1), toQuad(xi2)}, eta{toQuad(eta1), toQuad(eta2)};
    const quad cq = toQuad(c);
    // Differences of doubles are exact in quad, so the offsets carry no rounding.
    const Offsets u = offsets(x, xi), v = offsets(y, eta);
    quad r02 = cq * cq;
    for (const quad ui : u.value)
        for (const quad vj : v.value)
            r02 = fmaxq(r02, ui * ui + vj * vj + cq * cq);

    Sum mixed, grazing, farU, farV;
    for (std::size_t ik = 0; ik < 4; ++ik)
        for (std::size_t jl = 0; jl < 4; ++jl) {
            const int sign = u.sign[ik] * v.sign[jl];
            const quad ui = u.value[ik], vj = v.value[jl];
            addParallelMixed(mixed, sign, ui, vj, cq);
            addParallelGrazing(grazing, sign, ui, vj, cq, r02);
            if (u.separated) addParallelFarAlongU(farU, sign, ui, vj, cq);
            if (v.separated) addParallelFarAlongU(farV, sign, vj, ui, cq);  // G is symmetric in u, v
        }
    grazing.add(2 * kPi * u.overlap * v.overlap);
    Sum best = mixed.size <= grazing.size ? mixed : grazing;
    if (u.separated && farU.size < best.size) best = farU;
    if (v.separated && farV.size < best.size) best = farV;
    const quad area1 = (x[1] - x[0]) * (y[1] - y[0]);
    return toDouble(best.value / (2 * kPi * area1));
}

double perpendicularSharedEdge(double w, double h, double l) {
    requirePositive("perpendicularSharedEdge", "w", w);
    requirePositive("perpendicularSharedEdge", "h", h);
    requirePositive("perpendicularSharedEdge", "l", l);
    const quad ww = toQuad(w) / toQuad(l), hh = toQuad(h) / toQuad(l);
    const quad w2 = ww * ww, h2 = hh * hh, r = sqrtq(w2 + h2);
    const quad angles = ww * atanq(1 / ww) + hh * atanq(1 / hh) - r * atanq(1 / r);
    // ln of the three factors separately (reference.md 1.3), each as log1p of its distance from 1:
    // (1+W²)(1+H²)/(1+W²+H²) = 1 + W²H²/(1+W²+H²);
    // W²(1+W²+H²)/((1+W²)(W²+H²)) = 1 − H²/((1+W²)(W²+H²)), and the same with W and H swapped.
    const quad logA = log1pq(w2 * h2 / (1 + w2 + h2));
    const quad logB = log1pq(-h2 / ((1 + w2) * (w2 + h2)));
    const quad logC = log1pq(-w2 / ((1 + h2) * (w2 + h2)));
    return toDouble((angles + (logA + w2 * logB + h2 * logC) / 4) / (kPi * ww));
}

double perpendicularRectangles(double x1, double x2, double y1, double y2, double xi1, double xi2,
                               double eta1, double eta2) {
    const char* name = "perpendicularRectangles";
    requireInterval(name, "x1", x1, "x2", x2);
    requireInterval(name, "y1", y1, "y2", y2);
    requireInterval(name, "xi1", xi1, "xi2", xi2);
    requireInterval(name, "eta1", eta1, "eta2", eta2);
    requireNonNegative(name, "y1", y1);
    requireNonNegative(name, "eta1", eta1);
    const std::array<quad, 2> x{toQuad(x1), toQuad(x2)}, y{toQuad(y1), toQuad(y2)};
    const std::array<quad, 2> xi{toQuad(xi1), toQuad(xi2)}, eta{toQuad(eta1), toQuad(eta2)};
    const Offsets u = offsets(x, xi);
    Sum mixed, farU;
    for (std::size_t j = 0; j < 2; ++j)
        for (std::size_t l = 0; l < 2; ++l) {
            const quad c = sqrtq(y[j] * y[j] + eta[l] * eta[l]);
            const int signJl = ((j + l) % 2 == 0) ? 1 : -1;
            for (std::size_t ik = 0; ik < 4; ++ik) {
                addPerpendicularMixed(mixed, u.sign[ik] * signJl, u.value[ik], c);
                if (u.separated) addPerpendicularFarAlongU(farU, u.sign[ik] * signJl, u.value[ik], c);
            }
        }
    const Sum& best = (u.separated && farU.size < mixed.size) ? farU : mixed;
    const quad area1 = (x[1] - x[0]) * (y[1] - y[0]);
    return toDouble(best.value / (kPi * area1));
}

double pointToParallelRectangleCorner(double a, double b, double c) {
    requireNonNegative("pointToParallelRectangleCorner", "a", a);
    requireNonNegative("pointToParallelRectangleCorner", "b", b);
    requirePositive("pointToParallelRectangleCorner", "c", c);
    return toDouble(parallelCorner(toQuad(a), toQuad(b), toQuad(c)));
}

double pointToParallelRectangle(double x1, double x2, double y1, double y2, double c) {
    const char* name = "pointToParallelRectangle";
    requireInterval(name, "x1", x1, "x2", x2);
    requireInterval(name, "y1", y1, "y2", y2);
    requirePositive(name, "c", c);
    // Signed corners S(x,y) = sgn(x)·sgn(y)·corner(|x|,|y|) = [x/p_x·atan(y/p_x) + y/p_y·atan(x/p_y)]/2π,
    // p_x = √(x² + c²). In 2π·[S(x2,y2) − S(x1,y2) − S(x2,y1) + S(x1,y1)] each atan pair is folded into
    // one angle, A_y(p) = atan(y2/p) − atan(y1/p), so that a small rectangle far off the axis does not
    // cancel O(1) corners:  2πF = Σ_{x = x2, −x1} x/p_x·A_y(p_x) + Σ_{y = y2, −y1} y/p_y·A_x(p_y).
    const quad cq = toQuad(c), c2 = cq * cq;
    const std::array<quad, 2> xs{toQuad(x1), toQuad(x2)}, ys{toQuad(y1), toQuad(y2)};
    Sum direct, grazing;
    // Grazing form for a rectangle nearly in the element's plane (c ≪ distances): subtract each term's
    // c = 0 value sgn(x)·A_y(|x|), using x/p − sgn(x) = −sgn(x)·c²/(p(p + |x|)) and
    // atan(y/p) − atan(y/|x|) = −atan(y·c²/((p + |x|)(p|x| + y²))); every part is then O(c²). The c = 0
    // values add up to 2π times the part of the element's neighbourhood the rectangle covers
    // (1 inside, 1/2 on an edge, 1/4 at a corner, else 0), which is added back.
    const auto addTerms = [&](quad x, int sign, const std::array<quad, 2>& other) {
        const quad p = sqrtq(x * x + c2);
        direct.add(x / p * atanDifference(other[0], other[1], p), sign);
        if (x == 0) return;  // the term is 0 for every c
        const quad ax = fabsq(x), sx = x > 0 ? 1 : -1, pPlusX = p + ax;
        grazing.add(-sx * c2 / (p * pPlusX) * atanDifference(other[0], other[1], p), sign);
        for (std::size_t k = 0; k < 2; ++k) {
            const quad y = other[k];
            grazing.add(-sx * atanq(y * c2 / (pPlusX * (p * ax + y * y))), k == 1 ? sign : -sign);
        }
    };
    addTerms(xs[1], 1, ys);
    addTerms(xs[0], -1, ys);
    addTerms(ys[1], 1, xs);
    addTerms(ys[0], -1, xs);
    const auto cover = [](const std::array<quad, 2>& a) -> quad {
        if (a[0] < 0 && a[1] > 0) return 1;
        return (a[0] == 0 || a[1] == 0) ? kHalf : 0;
    };
    grazing.add(2 * kPi * cover(xs) * cover(ys));
    const Sum& best = grazing.size < direct.size ? grazing : direct;
    return toDouble(best.value / (2 * kPi));
}

double pointToPerpendicularRectangleCorner(double a, double b, double c) {
    requireNonNegative("pointToPerpendicularRectangleCorner", "a", a);
    requireNonNegative("pointToPerpendicularRectangleCorner", "b", b);
    requirePositive("pointToPerpendicularRectangleCorner", "c", c);
    return toDouble(perpendicularCorner(toQuad(a), toQuad(b), toQuad(c)));
}

double pointToPerpendicularRectangle(double x1, double x2, double z1, double z2, double c) {
    const char* name = "pointToPerpendicularRectangle";
    requireInterval(name, "x1", x1, "x2", x2);
    requireInterval(name, "z1", z1, "z2", z2);
    requireNonNegative(name, "z1", z1);
    requirePositive(name, "c", c);
    // Signed corners S(x,z) = sgn(x)·corner(z,|x|) = [atan(x/c) − c/p_z·atan(x/p_z)]/2π (mirror
    // symmetry in x), p_z = √(z² + c²). In S(x2,z2) − S(x1,z2) − S(x2,z1) + S(x1,z1) the atan(x/c)
    // parts cancel exactly and each remaining atan pair is folded into one angle.
    const quad cq = toQuad(c), xa = toQuad(x1), xb = toQuad(x2);
    const auto atHeight = [&](double z) {  // c/p_z·[atan(x2/p_z) − atan(x1/p_z)]
        const quad zq = toQuad(z), p = sqrtq(zq * zq + cq * cq);
        return cq / p * atanDifference(xa, xb, p);
    };
    return toDouble((atHeight(z1) - atHeight(z2)) / (2 * kPi));
}

double coaxialDisks(double r1, double r2, double h) {
    requirePositive("coaxialDisks", "r1", r1);
    requirePositive("coaxialDisks", "r2", r2);
    requirePositive("coaxialDisks", "h", h);
    // F = 2q/(X + √(X² − 4q)), X = 1 + (1 + R2²)/R1², q = R2²/R1², multiplied through by r1²:
    // F = 2r2² / (r1² + r2² + h² + √(((r1 − r2)² + h²)((r1 + r2)² + h²))).
    const quad a = toQuad(r1), b = toQuad(r2), hq = toQuad(h);
    const quad h2 = hq * hq, d = a - b, s = a + b;
    const quad root = sqrtq((d * d + h2) * (s * s + h2));
    return toDouble(2 * b * b / (a * a + b * b + h2 + root));
}

double pointToCoaxialDisk(double r, double h) {
    requireNonNegative("pointToCoaxialDisk", "r", r);
    requirePositive("pointToCoaxialDisk", "h", h);
    const quad rq = toQuad(r), hq = toQuad(h);
    return toDouble(rq * rq / (rq * rq + hq * hq));
}

double pointToRegularPolygonOnAxis(int n, double r, double h) {
    if (n < 3) {
        throw std::invalid_argument("ff::catalogue::pointToRegularPolygonOnAxis: n must be >= 3 (got " +
                                    std::to_string(n) + ")");
    }
    requireNonNegative("pointToRegularPolygonOnAxis", "r", r);
    requirePositive("pointToRegularPolygonOnAxis", "h", h);
    const quad rq = toQuad(r), hq = toQuad(h);
    const quad halfAngle = kPi / n;
    const quad m = rq * cosq(halfAngle);              // axis to the edge's line
    const quad edgeToPoint = sqrtq(m * m + hq * hq);  // point to the edge's line
    // Adjacent vertices a, b seen from the point: |a × b| = 2r·sin(π/n)·√(m² + h²),
    // a·b = r²cos(2π/n) + h²; atan2 keeps γ accurate when it is small (acos would not).
    const quad gamma =
        atan2q(2 * rq * sinq(halfAngle) * edgeToPoint, rq * rq * cosq(2 * halfAngle) + hq * hq);
    return toDouble(n / (2 * kPi) * gamma * m / edgeToPoint);
}

double hingedRectangles(double phiDegrees, double a, double b, double l) {
    const char* name = "hingedRectangles";
    requireFinite(name, "phiDegrees", phiDegrees);
    if (!(phiDegrees > 0.0 && phiDegrees < 180.0)) reject(name, "phiDegrees", phiDegrees, "in (0, 180)");
    requirePositive(name, "a", a);
    requirePositive(name, "b", b);
    requirePositive(name, "l", l);
    // Lengths in units of l, so the logarithms below are dimensionless.
    const quad phi = toQuad(phiDegrees) * kPi / 180;
    const quad cosPhi = cosq(phi), sinPhi = sinq(phi);
    const quad aq = toQuad(a) / toQuad(l), bq = toQuad(b) / toQuad(l);
    // Common edge = x axis, x ∈ [0,1]; surface 1 = {(x, s·e1)}, s ∈ [0,a]; surface 2 = {(x, t·e2)},
    // t ∈ [0,b], e1·e2 = cos Φ. F12 = 1/(2πA1) Σ_{edge pairs} (d_e·d_f) ∫∫ ln r (reference.md 3.1),
    // both boundaries counter-clockwise about their normals. Edges along x: the two common edges
    // (distance 0, d·d = −1), common edge of one with far edge of the other (distances a and b, +1),
    // far edges (distance |a·e1 − b·e2|, −1). Edges across (directions ±e1, ±e2, d·d = ±cos Φ): pairs
    // at the same end (x offset 0, −cos Φ, two of them) and at opposite ends (x offset 1, +cos Φ, two).
    // |a·e1 − b·e2|² = (a − b)² + 4ab·sin²(Φ/2): no cancellation for a ≈ b at small Φ.
    const quad halfSin = sinq(phi / 2);
    const quad farDistance = sqrtq((aq - bq) * (aq - bq) + 4 * aq * bq * halfSin * halfSin);
    const quad alongEdges = parallelSegmentsLogIntegral(1, aq) + parallelSegmentsLogIntegral(1, bq) -
                            parallelSegmentsLogIntegral(1, farDistance) - parallelSegmentsLogIntegral(1, 0);
    // J(D) = ∫0^a ∫0^b ln √(D² + s² + t² − 2st cos Φ) dt ds; we need J(1) − J(0).
    // Inner integral over t in closed form: the point (D, s·e1) sees the line of the edge t·e2 at
    // distance h, h² = D² + s²sin²Φ, with its foot at t0 = s cos Φ, so it is ∫ ln √(σ² + h²) over
    // σ ∈ [−t0, b − t0]. For D = 0 that is singular like s·cos Φ·ln s at s = 0: below s* = min(a, 2b) it is
    // written R(s) + s cos Φ ln s, R(s) = ½(b − s cos Φ) ln ρ² − b + s sin Φ·ψ(s), ρ² = b² − 2bs cos Φ + s²,
    // ψ = angle the edge [0, b·e2] subtends at s·e1 (R is analytic), and the s ln s part is integrated
    // exactly: ∫0^s* s ln s ds = s*²/2·ln s* − s*²/4. Above s*, R would be O(s ln s) for an integrand of
    // O(b ln s), so the closed form is used directly there.
    const quad split = fminq(aq, 2 * bq);
    const auto farEdges = [&](Sum& sum, quad s) {
        const quad t0 = s * cosPhi;
        addLineLogIntegral(sum, -t0, bq - t0, sqrtq(1 + s * s * sinPhi * sinPhi), 1);
    };
    const auto nearIntegrand = [&](quad s) {
        Sum sum;
        farEdges(sum, s);
        const quad t0 = s * cosPhi;
        const quad rho2 = bq * bq - 2 * bq * s * cosPhi + s * s;
        const quad psi = atan2q(bq * sinPhi, s - bq * cosPhi);
        for (const quad part : {(bq - t0) / 2 * logq(rho2), -bq, s * sinPhi * psi})
            sum.add(-part);
        return sum;
    };
    const auto outerIntegrand = [&](quad s) {
        Sum sum;
        farEdges(sum, s);
        addLineLogIntegral(sum, -s * cosPhi, bq - s * cosPhi, s * sinPhi, -1);
        return sum;
    };
    const quad scale = aq * bq * (1 + fabsq(logq(aq)) + fabsq(logq(bq)));
    const quad tolerance = toQuad(1e-30) * scale;
    quad jDifference = integrate(nearIntegrand, 0, split, tolerance) -
                       cosPhi * (split * split / 2 * logq(split) - split * split / 4);
    if (split < aq) jDifference += integrate(outerIntegrand, split, aq, tolerance);
    return toDouble((alongEdges + 2 * cosPhi * jDifference) / (2 * kPi * aq));
}

}  // namespace ff::catalogue
