#include "core/polygon.h"

#include <algorithm>
#include <cmath>

namespace ff {

Vec3 areaVector(std::span<const Vec3> polygon) {
    // Sum of (v_k - v_0) x (v_{k+1} - v_0) / 2: the fan form of Newell's formula, relative to v_0 so that
    // far-from-origin polygons keep their digits.
    Vec3 sum{0.0};
    const size_t n = polygon.size();
    if (n < 3) return sum;
    const Vec3 o = polygon[0];
    for (size_t k = 1; k + 1 < n; ++k) sum += cross(polygon[k] - o, polygon[k + 1] - o);
    return 0.5 * sum;
}

Vec3 polygonCentroid(std::span<const Vec3> polygon) {
    const size_t n = polygon.size();
    if (n == 0) return Vec3{0.0};
    const Vec3 o = polygon[0];
    const Vec3 normal = areaVector(polygon);
    const double nn = dot(normal, normal);
    Vec3 weighted{0.0};
    double total = 0.0;
    for (size_t k = 1; k + 1 < n; ++k) {
        const Vec3 a = polygon[k] - o, b = polygon[k + 1] - o;
        // Signed triangle area along the polygon's normal: concave fans subtract where they overlap.
        const double w = nn > 0.0 ? dot(cross(a, b), normal) : 0.0;
        weighted += w * (a + b) / 3.0;
        total += w;
    }
    if (total == 0.0) {
        Vec3 mean{0.0};
        for (const Vec3& v : polygon) mean += v - o;
        return o + mean / double(n);
    }
    return o + weighted / total;
}

double boundingRadius(std::span<const Vec3> polygon, const Vec3& centre) {
    double r = 0.0;
    for (const Vec3& v : polygon) r = std::max(r, length(v - centre));
    return r;
}

double planeTolerance(std::span<const Vec3> a, double radiusA, std::span<const Vec3> b, double radiusB) {
    double coordinate = 0.0;
    for (const Vec3& v : a) coordinate = std::max({coordinate, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    for (const Vec3& v : b) coordinate = std::max({coordinate, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    constexpr double kUnitRoundoff = 1.1102230246251565e-16;
    return std::max(1e-13 * std::max(radiusA, radiusB), 64.0 * kUnitRoundoff * coordinate);
}

std::vector<Vec3> clipToHalfSpace(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal,
                                  double tolerance) {
    const size_t n = polygon.size();
    std::vector<double> dist(n);
    bool anyAbove = false, anyBelow = false;
    for (size_t k = 0; k < n; ++k) {
        double d = dot(normal, polygon[k] - point);
        if (std::abs(d) <= tolerance) d = 0.0;
        dist[k] = d;
        anyAbove |= d > 0.0;
        anyBelow |= d < 0.0;
    }
    if (!anyAbove) return {};
    if (!anyBelow) return {polygon.begin(), polygon.end()};
    std::vector<Vec3> out;
    out.reserve(n + 2);
    for (size_t k = 0; k < n; ++k) {
        const size_t next = (k + 1) % n;
        const double da = dist[k], db = dist[next];
        if (da >= 0.0) out.push_back(polygon[k]);
        if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
            // Interpolate from the vertex that is above, so the new point is a convex combination
            // computed the same way whichever edge direction we walk.
            const double t = da / (da - db);
            out.push_back(polygon[k] + t * (polygon[next] - polygon[k]));
        }
    }
    return out;
}

}  // namespace ff
