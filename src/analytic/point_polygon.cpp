#include "analytic/point_polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "analytic/extended.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff {

namespace {

constexpr double kInvPi = std::numbers::inv_pi;

// Clipped copy of a polygon without heap traffic for the common small case.
struct SmallPolygon {
    std::array<Vec3, 16> fixed;
    std::vector<Vec3> heap;
    size_t n = 0;
    std::span<const Vec3> view() const {
        return heap.empty() ? std::span<const Vec3>(fixed.data(), n) : std::span<const Vec3>(heap);
    }
};

// Keeps the part of `polygon` with dot(normal, x - point) >= 0 (see clipToHalfSpace); returns false
// when nothing is left.
bool clipAbove(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal, SmallPolygon& out,
               bool& clipped) {
    const size_t n = polygon.size();
    bool anyAbove = false, anyBelow = false;
    for (const Vec3& v : polygon) {
        const double d = dot(normal, v - point);
        anyAbove |= d > 0.0;
        anyBelow |= d < 0.0;
    }
    clipped = anyBelow;
    if (!anyAbove) return false;
    if (!anyBelow) return true;
    if (n + 2 <= out.fixed.size()) {
        // Same arithmetic as clipToHalfSpace, into the fixed buffer.
        size_t m = 0;
        for (size_t k = 0; k < n; ++k) {
            const Vec3& a = polygon[k];
            const Vec3& b = polygon[(k + 1) % n];
            const double da = dot(normal, a - point), db = dot(normal, b - point);
            if (da >= 0.0) out.fixed[m++] = a;
            if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
                const double t = da / (da - db);
                out.fixed[m++] = a + t * (b - a);
            }
        }
        out.n = m;
    } else {
        out.heap = clipToHalfSpace(polygon, point, normal);
        out.n = out.heap.size();
    }
    return out.n >= 3;
}

double kernelQuadrature(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                        const Vec3& polygonNormal, int order) {
    return kInvPi * integrateOverPolygon(polygon, polygonNormal, order, [&](const Vec3& q) {
               const Vec3 a = q - point;
               const double r2 = dot(a, a);
               const double cosP = dot(normal, a), cosQ = -dot(polygonNormal, a);
               return r2 == 0.0 || cosP <= 0.0 || cosQ <= 0.0 ? 0.0 : cosP * cosQ / (r2 * r2);
           });
}

}  // namespace

int gaussOrderForSeparation(double gapOverRadius) {
    const double d = std::max(gapOverRadius, 1e-3);
    const double rho = d + std::sqrt(d * d + 1.0);
    const double n = 17.0 * std::numbers::ln10 / (2.0 * std::log(rho));
    return std::clamp(int(std::ceil(n)) + 1, 2, 64);
}

namespace {

// The contour sum in precision T, with the sum of the absolute terms for the conditioning test.
template <class T>
xp::Conditioned lambertContourIn(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon) {
    using V = xp::V3<T>;
    const size_t n = polygon.size();
    const V nn = V::from(normal);
    T sum = 0, absSum = 0;
    // Differences of the double inputs are formed in T, so nothing is lost before the sum.
    const V p = V::from(point);
    V a = V::from(polygon[0]) - p;
    for (size_t k = 0; k < n; ++k) {
        const V vNext = V::from(polygon[(k + 1) % n]);
        const V aNext = vNext - p;
        const V c = xp::cross(a, vNext - V::from(polygon[k]));
        const T cLen = xp::length(c);
        if (cLen > T(0)) {  // an edge through the point spans no solid angle
            const T term = xp::atan2(cLen, xp::dot(a, aNext)) * xp::dot(nn, c) / cLen;
            sum += term;
            absSum += xp::abs(term);
        }
        a = aNext;
    }
    const T scale = T(-0.5) * T(std::numbers::inv_pi);
    return {double(sum * scale), double(absSum * -scale)};
}

}  // namespace

double lambertContour(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon) {
    // Relative accuracy asked of each precision before the next is tried.
    constexpr double kTarget = 1e-13;
    const xp::Conditioned d = lambertContourIn<double>(point, normal, polygon);
    if (d.accurateTo<double>(kTarget)) return d.value;
    const xp::Conditioned l = lambertContourIn<long double>(point, normal, polygon);
    if (l.accurateTo<long double>(kTarget)) return l.value;
    return lambertContourIn<xp::quad>(point, normal, polygon).value;
}

double pointToPolygonFormFactor(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                                const Vec3& polygonNormal) {
    if (polygon.size() < 3) return 0.0;
    // The point must be strictly in front of the polygon's plane; on the plane every cosθ_q is 0.
    if (dot(polygonNormal, point - polygon[0]) <= 0.0) return 0.0;
    SmallPolygon buffer;
    bool clipped = false;
    if (!clipAbove(polygon, point, normal, buffer, clipped)) return 0.0;
    const std::span<const Vec3> visible = clipped ? buffer.view() : polygon;
    const BoundingSphere sphere = vertexBoundingSphere(visible);
    const double distance = length(sphere.centre - point);
    if (distance > kFarRatio * sphere.radius) {
        const int order = gaussOrderForSeparation((distance - sphere.radius) / sphere.radius);
        return kernelQuadrature(point, normal, visible, polygonNormal, order);
    }
    return std::max(0.0, lambertContour(point, normal, visible));
}

double pointToPolygonQuadrature(const Vec3& point, const Vec3& normal, std::span<const Vec3> polygon,
                                const Vec3& polygonNormal, int order) {
    if (polygon.size() < 3) return 0.0;
    if (dot(polygonNormal, point - polygon[0]) <= 0.0) return 0.0;
    SmallPolygon buffer;
    bool clipped = false;
    if (!clipAbove(polygon, point, normal, buffer, clipped)) return 0.0;
    return kernelQuadrature(point, normal, clipped ? buffer.view() : polygon, polygonNormal, order);
}

}  // namespace ff
