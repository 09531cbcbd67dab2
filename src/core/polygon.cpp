#include "core/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

BoundingSphere vertexBoundingSphere(std::span<const Vec3> polygon) {
    Vec3 c{0.0};
    for (const Vec3& v : polygon) c += v;
    c /= double(polygon.size());
    return {c, boundingRadius(polygon, c)};
}

double boundingRadius(std::span<const Vec3> polygon, const Vec3& centre) {
    double r = 0.0;
    for (const Vec3& v : polygon) r = std::max(r, length(v - centre));
    return r;
}

std::vector<std::array<int, 3>> triangulatePolygon(std::span<const Vec3> polygon, const Vec3& normal) {
    const int n = int(polygon.size());
    std::vector<std::array<int, 3>> triangles;
    if (n < 3) return triangles;
    // 2-D coordinates in the polygon's plane, counter-clockwise.
    Vec3 axisU = cross(std::abs(normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}, normal);
    axisU /= length(axisU);
    const Vec3 axisV = cross(normal, axisU);
    std::vector<double> x(n), y(n);
    for (int k = 0; k < n; ++k) {
        const Vec3 d = polygon[k] - polygon[0];
        x[k] = dot(d, axisU);
        y[k] = dot(d, axisV);
    }
    const auto orient = [&](int a, int b, int c) {
        return (x[b] - x[a]) * (y[c] - y[a]) - (y[b] - y[a]) * (x[c] - x[a]);
    };
    bool convex = true;
    for (int k = 0; k < n && convex; ++k) convex = orient(k, (k + 1) % n, (k + 2) % n) >= 0.0;
    if (convex) {
        for (int k = 1; k + 1 < n; ++k) triangles.push_back({0, k, k + 1});
        return triangles;
    }
    std::vector<int> ring(n);
    for (int k = 0; k < n; ++k) ring[k] = k;
    const auto inside = [&](int p, int a, int b, int c) {
        return orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0;
    };
    int guard = 0;
    while (ring.size() > 3 && guard < 4 * n * n) {
        ++guard;
        const int m = int(ring.size());
        bool clipped = false;
        for (int k = 0; k < m; ++k) {
            const int a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
            if (orient(a, b, c) <= 0.0) continue;  // reflex or flat corner: not an ear
            bool empty = true;
            for (int q : ring) {
                if (q != a && q != b && q != c && inside(q, a, b, c)) {
                    empty = false;
                    break;
                }
            }
            if (!empty) continue;
            triangles.push_back({a, b, c});
            ring.erase(ring.begin() + k);
            clipped = true;
            break;
        }
        if (!clipped) break;  // only flat corners left: a fan finishes them
    }
    for (size_t k = 1; k + 1 < ring.size(); ++k) triangles.push_back({ring[0], ring[k], ring[k + 1]});
    return triangles;
}

double largestCoordinate(std::span<const Vec3> polygon) {
    double coordinate = 0.0;
    for (const Vec3& v : polygon) coordinate = std::max({coordinate, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    return coordinate;
}

double planeTolerance(double radiusA, double coordinateA, double radiusB, double coordinateB) {
    constexpr double kUnitRoundoff = 1.1102230246251565e-16;
    return std::max(1e-13 * std::max(radiusA, radiusB), 64.0 * kUnitRoundoff * std::max(coordinateA, coordinateB));
}

double planeTolerance(std::span<const Vec3> a, double radiusA, std::span<const Vec3> b, double radiusB) {
    return planeTolerance(radiusA, largestCoordinate(a), radiusB, largestCoordinate(b));
}

namespace {

// The plane through a and a + d and v, as a supporting plane of both polygons when it is one (every
// vertex on one side, to `margin`), into out.
bool addIfSupporting(const Vec3& a, const Vec3& d, const Vec3& v, std::span<const Vec3> edges,
                     std::span<const Vec3> other, double margin, std::vector<SupportPlane>& out) {
    const Vec3 n = cross(d, v - a);
    const double len = length(n);
    if (!(len > 0.0)) return false;
    // Heights along the unnormalised n against the margin scaled alike; most planes have points
    // beyond it on both sides (no supporting plane), found with the first polygon often.
    const double scaled = margin * len;
    bool above = false, below = false;
    for (std::span<const Vec3> poly : {edges, other}) {
        for (const Vec3& x : poly) {
            const double t = dot(n, x - a);
            above = above || t > scaled;
            below = below || t < -scaled;
        }
        if (above && below) return false;
    }
    const Vec3 unit = n * (1.0 / len);
    if (!above)
        out.push_back({unit, dot(unit, a)});
    else
        out.push_back({-unit, -dot(unit, a)});
    return true;
}

}  // namespace

void addSupportingPlanes(std::span<const Vec3> edges, std::span<const Vec3> other, double margin,
                         std::vector<SupportPlane>& out) {
    const size_t m = edges.size();
    if (m == 0 || other.empty()) return;
    Vec3 inside{0.0};  // a point of `edges` off its edges (its vertex centroid)
    for (const Vec3& x : edges) inside += x;
    inside /= double(m);
    for (size_t e = 0; e < m; ++e) {
        const Vec3& a = edges[e];
        const Vec3 d = edges[(e + 1) % m] - a;
        // Wrap around the edge: the vertex of `other` whose plane through it has the rest of `other`
        // on the side of `edges` (the hull's face there, if the edge is on the hull), one pass; its plane
        // alone is tried. Where that fails (the other polygon reaches round the edge, or lies on its
        // line), every vertex is tried as a candidate.
        size_t best = other.size();
        Vec3 n{0.0};
        double side = 0.0;
        for (size_t k = 0; k < other.size(); ++k) {
            const Vec3 w = other[k] - a;
            const Vec3 c = cross(d, w);
            if (best == other.size()) {
                const double s0 = dot(c, inside - a);
                if (s0 == 0.0) continue;
                best = k, n = c, side = s0;
            } else if (dot(n, w) * side < 0.0) {
                const double s0 = dot(c, inside - a);
                if (s0 == 0.0) {
                    best = other.size();
                    break;
                }
                best = k, n = c, side = s0;
            }
        }
        if (best < other.size() && addIfSupporting(a, d, other[best], edges, other, margin, out)) continue;
        for (size_t k = 0; k < other.size(); ++k)
            if (k != best) addIfSupporting(a, d, other[k], edges, other, margin, out);
    }
}

double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 e = b - a;
    const double ee = dot(e, e);
    const double t = ee > 0.0 ? std::clamp(dot(p - a, e) / ee, 0.0, 1.0) : 0.0;
    return length(p - (a + t * e));
}

namespace {

// Whether p's foot on the polygon's plane lies inside its outline (crossing number in the plane).
bool insideOutline(const Vec3& p, std::span<const Vec3> polygon, const Vec3& normal) {
    Vec3 u = cross(std::abs(normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}, normal);
    u /= length(u);
    const Vec3 v = cross(normal, u);
    bool inside = false;
    const size_t n = polygon.size();
    for (size_t k = 0, j = n - 1; k < n; j = k++) {
        const Vec3 a = polygon[j] - p, b = polygon[k] - p;
        const double ay = dot(a, v), by = dot(b, v);
        if ((ay > 0.0) != (by > 0.0)) {
            const double ax = dot(a, u), bx = dot(b, u);
            if (ax + (0.0 - ay) * (bx - ax) / (by - ay) > 0.0) inside = !inside;
        }
    }
    return inside;
}

}  // namespace

double pointPolygonDistance(const Vec3& p, std::span<const Vec3> polygon, const Vec3& normal) {
    const size_t n = polygon.size();
    if (n == 0) return std::numeric_limits<double>::infinity();
    // Inside the outline: the distance to the plane. Else the nearest edge, in 3-D.
    if (insideOutline(p, polygon, normal)) return std::abs(dot(normal, p - polygon[0]));
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < n; ++k) best = std::min(best, pointSegmentDistance(p, polygon[k], polygon[(k + 1) % n]));
    return best;
}

double segmentSegmentDistance(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
    // Closest points of the two lines, clamped to the segments (Ericson, Real-Time Collision Detection,
    // 5.1.9); the endpoint distances cover the parallel and clamped cases.
    const Vec3 d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
    const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r), c = dot(d1, r), b = dot(d1, d2);
    double best = std::min({pointSegmentDistance(a0, b0, b1), pointSegmentDistance(a1, b0, b1),
                            pointSegmentDistance(b0, a0, a1), pointSegmentDistance(b1, a0, a1)});
    const double denom = a * e - b * b;
    if (a > 0.0 && e > 0.0 && denom > 1e-14 * a * e) {
        const double s = (b * f - c * e) / denom, t = (a * f - b * c) / denom;
        if (s > 0.0 && s < 1.0 && t > 0.0 && t < 1.0) best = std::min(best, length((a0 + s * d1) - (b0 + t * d2)));
    }
    return best;
}

namespace {

// Distance from the segment p-q to the filled polygon.
double segmentPolygonDistance(const Vec3& p, const Vec3& q, std::span<const Vec3> polygon, const Vec3& normal) {
    const double hp = dot(normal, p - polygon[0]), hq = dot(normal, q - polygon[0]);
    if ((hp <= 0.0 && hq >= 0.0) || (hp >= 0.0 && hq <= 0.0)) {
        const Vec3 x = hp == hq ? p : p + (hp / (hp - hq)) * (q - p);  // where it meets the plane
        if (insideOutline(x, polygon, normal)) return 0.0;
    }
    double best = std::min(pointPolygonDistance(p, polygon, normal), pointPolygonDistance(q, polygon, normal));
    for (size_t k = 0; k < polygon.size(); ++k)
        best = std::min(best, segmentSegmentDistance(p, q, polygon[k], polygon[(k + 1) % polygon.size()]));
    return best;
}

}  // namespace

double polygonDistance(std::span<const Vec3> a, const Vec3& normalA, std::span<const Vec3> b, const Vec3& normalB) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < a.size() && best > 0.0; ++k)
        best = std::min(best, segmentPolygonDistance(a[k], a[(k + 1) % a.size()], b, normalB));
    for (size_t k = 0; k < b.size() && best > 0.0; ++k)
        best = std::min(best, segmentPolygonDistance(b[k], b[(k + 1) % b.size()], a, normalA));
    return best;
}

double onPolygonTolerance(std::span<const Vec3> polygon) {
    double extent2 = 0.0, coordinate = 0.0;
    for (const Vec3& v : polygon) {
        extent2 = std::max(extent2, dot(v - polygon[0], v - polygon[0]));
        coordinate = std::max({coordinate, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    }
    constexpr double kUnitRoundoff = 1.1102230246251565e-16;
    return std::max(kOnPolygonTolerance * std::sqrt(extent2), 64.0 * kUnitRoundoff * coordinate);
}

std::vector<Vec3> clipToHalfSpace(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal,
                                  double tolerance) {
    std::vector<Vec3> out;
    clipToHalfSpace(polygon, point, normal, tolerance, out);
    return out;
}

void clipToHalfSpace(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal, double tolerance,
                     std::vector<Vec3>& out) {
    const size_t n = polygon.size();
    out.clear();
    double fixed[64];  // the heights, on the stack for the common small polygon
    std::vector<double> heap;
    double* dist = fixed;
    if (n > 64) {
        heap.resize(n);
        dist = heap.data();
    }
    bool anyAbove = false, anyBelow = false;
    for (size_t k = 0; k < n; ++k) {
        double d = dot(normal, polygon[k] - point);
        if (std::abs(d) <= tolerance) d = 0.0;
        dist[k] = d;
        anyAbove |= d > 0.0;
        anyBelow |= d < 0.0;
    }
    if (!anyAbove) return;
    if (!anyBelow) {
        out.assign(polygon.begin(), polygon.end());
        return;
    }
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
}

// Whether polygon v turns the same way about `normal` at every vertex (no reflex corner), up to
// `tolerance` (length² units).
bool isConvexPolygon(std::span<const Vec3> v, const Vec3& normal, double tolerance) {
    const size_t m = v.size();
    if (m < 3) return false;
    for (size_t k = 0; k < m; ++k) {
        const Vec3& a = v[k];
        const Vec3& b = v[(k + 1) % m];
        const Vec3& c = v[(k + 2) % m];
        if (dot(cross(b - a, c - b), normal) < -tolerance) return false;
    }
    return true;
}

}  // namespace ff
