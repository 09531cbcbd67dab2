// Scalar types for the ill-conditioned cases: double, x87 long double (64-bit mantissa) and GCC's
// binary128 (__float128, software). The contour sums of the analytic kernels cancel for thin, tiny,
// distant or grazing geometry; they are first evaluated in double, and re-evaluated in a wider type
// when the measured cancellation (Σ|terms| / |Σ terms|) says double cannot give ~1e-14.
#pragma once
#include <quadmath.h>

#include <cmath>

namespace ff::xp {

using quad = __float128;

inline double sqrt(double x) { return std::sqrt(x); }
inline long double sqrt(long double x) { return sqrtl(x); }
inline quad sqrt(quad x) { return sqrtq(x); }
inline double log(double x) { return std::log(x); }
inline long double log(long double x) { return logl(x); }
inline quad log(quad x) { return logq(x); }
inline double atan(double x) { return std::atan(x); }
inline long double atan(long double x) { return atanl(x); }
inline quad atan(quad x) { return atanq(x); }
inline double atan2(double y, double x) { return std::atan2(y, x); }
inline long double atan2(long double y, long double x) { return atan2l(y, x); }
inline quad atan2(quad y, quad x) { return atan2q(y, x); }

// atan(k / 8), k = 0 .. 8, correctly rounded (atanq), and π/2 = kHalfPi + kHalfPiLow: angle's
// constants, which the contour sum's four lanes (point_polygon.cpp) share.
inline constexpr double kAtanEighths[9] = {
    0x0p+0,               0x1.fd5ba9aac2f6ep-4, 0x1.f5b75f92c80ddp-3, 0x1.6f61941e4def1p-2, 0x1.dac670561bb4fp-2,
    0x1.1e00babdefeb4p-1, 0x1.4978fa3269ee1p-1, 0x1.700a7c5784634p-1, 0x1.921fb54442d18p-1};
inline constexpr double kHalfPi = 0x1.921fb54442d18p+0, kHalfPiLow = 0x1.1a62633145c07p-54;

// atan2(y, x) for y >= 0, the angle in [0, π] between two vectors from |a × b| and a · b (Lambert's
// contour sums take one per edge). In double, within about 1 ulp of atan2 and under half its cost:
// the ratio r = min/max in [0, 1] is reduced about the nearest k/8 by atan r = atan(k/8) +
// atan(t), t = (r - k/8) / (1 + r k/8) = (min - k/8 max) / (max + k/8 min), |t| <= 1/16, where the
// Taylor series to t¹⁵ leaves t¹⁷/17 < 4e-21 t. k comes from comparisons of min against the
// midpoints (2j - 1)/16 of max, so the one division is t's (a division for r before it would sit on
// every edge's critical path); the series by Estrin's scheme. NaN and magnitudes past 1e±290 (where
// the products could leave double's range) go through the quotient r, or std::atan2.
inline double angle(double y, double x) {
    const double ax = std::abs(x);
    const bool steep = y > ax;  // past π/4 from the x axis: atan(ax / y) from π/2
    const double num = steep ? ax : y, den = steep ? y : ax;
    double t;
    int k;
    if (den >= 1e-290 && den <= 1e290 && num >= 0.0) {
        k = 0;
        for (int j = 1; j <= 8; ++j) k += num >= double(2 * j - 1) * 0.0625 * den;
        const double c = 0.125 * k;
        t = (num - c * den) / (den + c * num);
    } else {
        const double r = num / den;
        if (!(r <= 1.0)) return den == 0.0 ? (x < 0.0 ? 2.0 * kHalfPi : 0.0) : std::atan2(y, x);
        k = int(r * 8.0 + 0.5);
        const double c = 0.125 * k;
        t = (r - c) / (1.0 + r * c);
    }
    const double z = t * t, z2 = z * z, z4 = z2 * z2;
    const double series = ((-1.0 / 3 + z * (1.0 / 5)) + z2 * (-1.0 / 7 + z * (1.0 / 9))) +
                          z4 * ((-1.0 / 11 + z * (1.0 / 13)) + z2 * (-1.0 / 15));
    double phi = kAtanEighths[k] + (t + t * z * series);
    if (steep) phi = (kHalfPi - phi) + kHalfPiLow;
    if (x < 0.0) phi = (2.0 * kHalfPi - phi) + 2.0 * kHalfPiLow;
    return phi;
}
inline long double angle(long double y, long double x) { return atan2l(y, x); }
inline quad angle(quad y, quad x) { return atan2q(y, x); }
template <class T>
T abs(T x) {
    return x < T(0) ? -x : x;
}

// Unit roundoff of each type.
template <class T>
constexpr double epsilon();
template <>
constexpr double epsilon<double>() {
    return 1.1102230246251565e-16;
}
template <>
constexpr double epsilon<long double>() {
    return 5.421010862427522e-20;
}
template <>
constexpr double epsilon<quad>() {
    return 9.629649721936179e-35;
}

// A minimal 3-vector over any of the three types.
template <class T>
struct V3 {
    T x, y, z;
    V3() : x(0), y(0), z(0) {}
    V3(T a, T b, T c) : x(a), y(b), z(c) {}
    template <class U>
    static V3 from(const U& v) {
        return {T(v.x), T(v.y), T(v.z)};
    }
    V3 operator+(const V3& o) const { return {x + o.x, y + o.y, z + o.z}; }
    V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
    V3 operator*(T s) const { return {x * s, y * s, z * s}; }
    V3 operator/(T s) const { return {x / s, y / s, z / s}; }
};
template <class T>
T dot(const V3<T>& a, const V3<T>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
V3<T> cross(const V3<T>& a, const V3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
T length(const V3<T>& a) {
    return sqrt(dot(a, a));
}

// The value of a cancelling sum with its sum of absolute terms.
struct Conditioned {
    double value;
    double absSum;
    // Rounding error estimate: a few units of roundoff of the largest terms, i.e. relative error
    // ~ 4 ε Σ|terms| / |Σ| (the factor 4 covers the rounding inside each term).
    template <class T>
    bool accurateTo(double relative) const {
        return 4.0 * epsilon<T>() * absSum <= relative * std::abs(value);
    }
};

}  // namespace ff::xp
