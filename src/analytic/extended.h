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
