#include "core/validate.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/polygon.h"

namespace ff {
namespace {

struct Vec2 {
    double x, y;
};
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
double cross2(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double dot2(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }

double pointSegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
    const Vec2 ab = b - a, ap = p - a;
    const double len2 = dot2(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(dot2(ap, ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 d{ap.x - t * ab.x, ap.y - t * ab.y};
    return std::sqrt(dot2(d, d));
}

// Strictly opposite orientations on both sides: the segments cross at an interior point of each.
// Touching and collinear overlaps are left to the distance test, which has a tolerance.
bool properlyCross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
    const double o1 = cross2(b - a, c - a), o2 = cross2(b - a, d - a);
    const double o3 = cross2(d - c, a - c), o4 = cross2(d - c, b - c);
    return ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) &&
           ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0));
}

// A unit vector perpendicular to `n` (unit), built from the axis least aligned with it.
Vec3 perpendicular(const Vec3& n) {
    const Vec3 a = std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z) ? Vec3{1, 0, 0}
                   : std::abs(n.y) <= std::abs(n.z)                                 ? Vec3{0, 1, 0}
                                                                                    : Vec3{0, 0, 1};
    return glm::normalize(cross(n, a));
}

std::string edgeName(size_t i, size_t n) {
    return std::to_string(i + 1) + "-" + std::to_string((i + 1) % n + 1);
}

}  // namespace

void validatePolygon(std::span<const Vec3> vertices, const std::string& source, int line) {
    const size_t n = vertices.size();
    auto fail = [&](const std::string& message) { throw InputError(source, line, message); };

    if (n < 3) {
        fail("polygon has " + std::to_string(n) + (n == 1 ? " vertex" : " vertices") +
             "; at least 3 are needed");
    }
    for (size_t k = 0; k < n; ++k) {
        const Vec3& v = vertices[k];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
            std::ostringstream s;
            s << "vertex " << k + 1 << " has a non-finite coordinate (" << v.x << ", " << v.y << ", " << v.z
              << ")";
            fail(s.str());
        }
    }

    double diameter = 0.0;
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j) diameter = std::max(diameter, length(vertices[i] - vertices[j]));
    const double coincident = kCoincidentTolerance * diameter;

    for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n; ++j) {
            const double d = length(vertices[i] - vertices[j]);
            if (d > coincident) continue;
            std::ostringstream s;
            s << "repeated vertex: vertices " << i + 1 << " and " << j + 1;
            if (d == 0.0)
                s << " are the same point";
            else
                s << " are " << d << " apart (they count as one point within " << kCoincidentTolerance
                  << " of the polygon's size " << diameter << ")";
            fail(s.str());
        }
    }

    // Newell's normal. When the signed area vanishes but the vertices do span a plane (a symmetric
    // bow-tie, whose two lobes cancel), take the plane from the largest fan triangle instead and let
    // the self-intersection test below name the crossing edges: "zero area" would mislead there.
    const Vec3 areaVec = areaVector(vertices);
    const double area = length(areaVec);
    const double zeroArea = kZeroAreaTolerance * diameter * diameter;
    Vec3 normal{0.0};
    bool areaCancels = false;
    if (area > zeroArea) {
        normal = areaVec / area;
    } else {
        double best = 0.0;
        for (size_t k = 1; k + 1 < n; ++k) {
            const Vec3 c = cross(vertices[k] - vertices[0], vertices[k + 1] - vertices[0]);
            if (length(c) > best) {
                best = length(c);
                normal = c / best;
            }
        }
        areaCancels = 0.5 * best > zeroArea;
        if (!areaCancels) {
            std::ostringstream s;
            s << "zero area: the polygon's area " << area << " is at most " << kZeroAreaTolerance
              << " times its size squared (size " << diameter << "); its vertices are collinear";
            fail(s.str());
        }
    }

    Vec3 mean{0.0};
    for (const Vec3& v : vertices) mean += v;
    mean /= static_cast<double>(n);
    size_t worst = 0;
    double worstDistance = 0.0;
    for (size_t k = 0; k < n; ++k) {
        const double d = std::abs(dot(vertices[k] - mean, normal));
        if (d > worstDistance) {
            worstDistance = d;
            worst = k;
        }
    }
    if (worstDistance > kPlanarityTolerance * diameter) {
        std::ostringstream s;
        s << "non-planar polygon: vertex " << worst + 1 << " of " << n << " is " << worstDistance
          << " from the plane (tolerance " << kPlanarityTolerance << " of the polygon's size " << diameter
          << ")";
        fail(s.str());
    }

    // Self-intersection, in the polygon's plane with an orthonormal basis (so distances keep their
    // meaning and the coincidence tolerance applies as in 3-D).
    const Vec3 u = perpendicular(normal), w = cross(normal, u);
    thread_local std::vector<Vec2> p;  // reused from polygon to polygon
    p.resize(n);
    for (size_t k = 0; k < n; ++k) p[k] = {dot(vertices[k] - mean, u), dot(vertices[k] - mean, w)};

    // Adjacent edges share a vertex; they overlap only when the angle there is zero, i.e. one edge
    // runs back along the other. Vertices are at least `coincident` apart here, so the shared vertex
    // itself never triggers the test.
    if (n > 3) {
        for (size_t k = 0; k < n; ++k) {
            const size_t prev = (k + n - 1) % n, next = (k + 1) % n;
            if (pointSegmentDistance(p[next], p[k], p[prev]) <= coincident ||
                pointSegmentDistance(p[prev], p[k], p[next]) <= coincident) {
                fail("self-intersecting polygon: edges " + edgeName(prev, n) + " and " + edgeName(k, n) +
                     " fold back onto each other at vertex " + std::to_string(k + 1));
            }
        }
    }

    for (size_t i = 0; i < n; ++i) {
        const Vec2 a = p[i], b = p[(i + 1) % n];
        for (size_t j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
            const Vec2 c = p[j], d = p[(j + 1) % n];
            if (properlyCross(a, b, c, d)) {
                fail("self-intersecting polygon: edge " + edgeName(i, n) + " crosses edge " + edgeName(j, n));
            }
            // Not crossing: the segments' distance is attained at an endpoint.
            struct Candidate {
                double distance;
                size_t vertex, edge;
            };
            const Candidate candidates[] = {
                {pointSegmentDistance(c, a, b), j, i},
                {pointSegmentDistance(d, a, b), (j + 1) % n, i},
                {pointSegmentDistance(a, c, d), i, j},
                {pointSegmentDistance(b, c, d), (i + 1) % n, j},
            };
            const Candidate& nearest = *std::min_element(
                std::begin(candidates), std::end(candidates),
                [](const Candidate& x, const Candidate& y) { return x.distance < y.distance; });
            if (nearest.distance <= coincident) {
                std::ostringstream s;
                s << "self-intersecting polygon: vertex " << nearest.vertex + 1 << " touches edge "
                  << edgeName(nearest.edge, n) << " (distance " << nearest.distance << ", within "
                  << kCoincidentTolerance << " of the polygon's size " << diameter << ")";
                fail(s.str());
            }
        }
    }

    // Unreachable for a planar polygon (a simple one has non-zero area), kept as the honest answer.
    if (areaCancels) {
        std::ostringstream s;
        s << "zero area: the polygon's signed area " << area << " is at most " << kZeroAreaTolerance
          << " times its size squared (size " << diameter << ")";
        fail(s.str());
    }
}

namespace {
// The plane validatePolygon tests against: Newell's normal (unit, or 0 for zero area) and the mean.
void bestFitPlane(std::span<const Vec3> vertices, Vec3& normal, Vec3& mean) {
    const Vec3 a = areaVector(vertices);
    const double len = length(a);
    normal = len > 0.0 ? a / len : Vec3{0.0};
    mean = Vec3{0.0};
    for (const Vec3& v : vertices) mean += v;
    mean /= static_cast<double>(std::max<size_t>(vertices.size(), 1));
}
}  // namespace

Planarity measurePlanarity(std::span<const Vec3> vertices) {
    Planarity p;
    for (size_t i = 0; i < vertices.size(); ++i)
        for (size_t j = i + 1; j < vertices.size(); ++j)
            p.diameter = std::max(p.diameter, length(vertices[i] - vertices[j]));
    Vec3 normal, mean;
    bestFitPlane(vertices, normal, mean);
    for (size_t k = 0; k < vertices.size(); ++k) {
        const double d = std::abs(dot(vertices[k] - mean, normal));
        if (d > p.distance) {
            p.distance = d;
            p.vertex = k;
        }
    }
    return p;
}

std::vector<Vec3> projectOntoBestFitPlane(std::span<const Vec3> vertices) {
    Vec3 normal, mean;
    bestFitPlane(vertices, normal, mean);
    std::vector<Vec3> out(vertices.begin(), vertices.end());
    for (Vec3& v : out) v -= dot(v - mean, normal) * normal;
    return out;
}

int findReflexVertex(std::span<const Vec3> vertices) {
    const size_t n = vertices.size();
    const Vec3 normal = glm::normalize(areaVector(vertices));
    for (size_t k = 0; k < n; ++k) {
        const Vec3 in = vertices[k] - vertices[(k + n - 1) % n];
        const Vec3 out = vertices[(k + 1) % n] - vertices[k];
        // The sine of the turn at vertex k, positive for a left (convex) turn about the normal.
        const double turn = dot(cross(in, out), normal) / (length(in) * length(out));
        if (turn < -kCoincidentTolerance) return static_cast<int>(k);
    }
    return -1;
}

}  // namespace ff
