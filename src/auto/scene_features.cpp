// The scene's features for auto's error and cost model (error_model.h's sceneFeatures): which pairs
// exchange energy, which the culler could not clear, which are near, and each cleared pair's contour
// class (the shared-edge angle or the gap, looked up in the measured tables of error_model_fit.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "analytic/pair_matrix.h"
#include "analytic/polygon_polygon.h"
#include "core/occlusion_culler.h"
#include "core/polygon.h"
#include "auto/error_model.h"
#include "auto/error_model_fit.h"

namespace ff {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// --- pair geometry ------------------------------------------------------------------------------

double segmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
    // Closest points of two segments (Ericson, Real-Time Collision Detection 5.1.9), clamped.
    const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
    double s = 0.0, t = 0.0;
    if (a <= 0.0 && e <= 0.0) return length(r);
    if (a <= 0.0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = dot(d1, r);
        if (e <= 0.0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = dot(d1, d2), denom = a * e - b * b;
            s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return length(p0 + s * d1 - (q0 + t * d2));
}

// A convex patch's edges with their bounding spheres, for the distance queries below.
struct EdgeSet {
    const Patch* patch = nullptr;
    std::vector<Vec3> mid;
    std::vector<double> half;
};

EdgeSet edgeSet(const Patch& p) {
    EdgeSet e;
    e.patch = &p;
    const size_t m = p.vertices.size();
    for (size_t k = 0; k < m; ++k) {
        e.mid.push_back(0.5 * (p.vertices[k] + p.vertices[(k + 1) % m]));
        e.half.push_back(0.5 * length(p.vertices[(k + 1) % m] - p.vertices[k]));
    }
    return e;
}

// Distance from a point to a convex planar polygon (inside: the height over its plane). `best`: the
// smallest distance known so far; edges whose bounding sphere lies beyond it are skipped.
double pointPolygonDistance(const Vec3& x, const EdgeSet& edges, double best) {
    const Patch& p = *edges.patch;
    const double h = dot(x - p.centroid, p.normal);
    const Vec3 y = x - h * p.normal;
    bool inside = true;
    const size_t m = p.vertices.size();
    for (size_t k = 0; k < m && inside; ++k)
        inside = dot(cross(p.vertices[(k + 1) % m] - p.vertices[k], y - p.vertices[k]), p.normal) >= 0.0;
    if (inside) return std::abs(h);
    double d = best;
    for (size_t k = 0; k < m; ++k) {
        const double reach = d + edges.half[k];
        const Vec3 r = x - edges.mid[k];
        if (dot(r, r) >= reach * reach) continue;
        d = std::min(d, segmentDistance(x, x, p.vertices[k], p.vertices[(k + 1) % m]));
    }
    return d;
}

// Distance between two convex polygons (the closest points lie on a vertex of one or on two edges);
// edge pairs whose bounding spheres are farther apart than the best so far are skipped.
double polygonDistance(const EdgeSet& a, const EdgeSet& b) {
    double d = kInf;
    for (const Vec3& v : a.patch->vertices) d = std::min(d, pointPolygonDistance(v, b, d));
    for (const Vec3& v : b.patch->vertices) d = std::min(d, pointPolygonDistance(v, a, d));
    const auto& va = a.patch->vertices;
    const auto& vb = b.patch->vertices;
    const size_t m = va.size(), n = vb.size();
    for (size_t e = 0; e < m; ++e) {
        for (size_t f = 0; f < n; ++f) {
            const double reach = d + a.half[e] + b.half[f];
            const Vec3 r = a.mid[e] - b.mid[f];
            if (dot(r, r) >= reach * reach) continue;
            d = std::min(d, segmentDistance(va[e], va[(e + 1) % m], vb[f], vb[(f + 1) % n]));
        }
    }
    return d;
}

bool isConvexPatch(const Patch& p) {
    const size_t n = p.vertices.size();
    for (size_t k = 0; k < n; ++k) {
        const Vec3 e0 = p.vertices[(k + 1) % n] - p.vertices[k];
        const Vec3 e1 = p.vertices[(k + 2) % n] - p.vertices[(k + 1) % n];
        if (dot(cross(e0, e1), p.normal) < 0.0) return false;
    }
    return true;
}

// The tables were measured on squares, and a 2:1 rectangle (area 1.6 r², a square's is 2 r²) already
// exceeds them by 2.5 to 5 times (test ErrorModel.ContourPredictionsCoverTheActualErrors): only
// squares and rounder convex patches (area >= 1.95 r²: regular n-gons from n = 4) are modelled.
bool squarish(const Patch& p) {
    return isConvexPatch(p) && p.area >= 1.95 * p.radius * p.radius;
}

bool shareVertex(const Patch& a, const Patch& b) {
    for (int u : a.vertexIds)
        for (int v : b.vertexIds)
            if (u == v) return true;
    return false;
}

// A bound stored as float, rounded up so that it stays a bound.
float roundedUp(double e) {
    float f = float(e);
    if (double(f) < e) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

// Do a and b share a whole edge (two consecutive vertex ids of both)?
bool shareEdge(const Patch& a, const Patch& b) {
    const size_t m = a.vertexIds.size(), n = b.vertexIds.size();
    for (size_t e = 0; e < m; ++e) {
        const int u = a.vertexIds[e], v = a.vertexIds[(e + 1) % m];
        for (size_t f = 0; f < n; ++f) {
            const int x = b.vertexIds[f], y = b.vertexIds[(f + 1) % n];
            if ((u == x && v == y) || (u == y && v == x)) return true;
        }
    }
    return false;
}

// Contour error tables (fit::kTouching*, fit::kSeparated*): see error_model_fit.h.
double touchingError(double degrees, size_t q, bool rightAngle) {
    if (rightAngle) return fit::kTouchingRightAngle[q];
    const size_t rows = std::size(fit::kTouchingAngles);
    if (degrees < fit::kTouchingAngles[0]) return kInf;  // sharper wedges were not measured
    // The larger of the two measured angles around this one (the error is not monotone in the angle).
    for (size_t r = 0; r + 1 < rows; ++r) {
        if (degrees <= fit::kTouchingAngles[r + 1])
            return std::max(fit::kTouchingError[r][q], fit::kTouchingError[r + 1][q]);
    }
    return fit::kTouchingError[rows - 1][q];  // flatter than the last row: F and its error shrink
}

// The largest error measured at this separation or any larger one (the tables are not monotone in the
// separation at low order), so a pair between two nodes gets the nearer node's envelope; into `e`
// (max with what is there), every order at once.
template <size_t R>
void envelope(const double (&separations)[R], const double (&errors)[R][5], double gapOverRadius,
              std::array<double, kContourOrders.size()>& e) {
    if (gapOverRadius < separations[0]) {  // closer than measured
        e.fill(kInf);
        return;
    }
    size_t r = 0;
    while (r + 1 < R && separations[r + 1] <= gapOverRadius) ++r;
    for (size_t k = r; k < R; ++k)
        for (size_t q = 0; q < kContourOrders.size(); ++q) e[q] = std::max(e[q], errors[k][q]);
}

// The larger of the facing (parallel-squares) and right-angled (perpendicular-squares with a gap)
// tables, whatever the pair's orientation: right-angled pairs offset sideways exceed the aligned
// right-angled table (cube?n=8: 1.07e-4 at order 1, 5.8 radii apart, where it says 5.5e-5), and
// facing squares, which see each other most, bound them (3.8e-4 there).
void separatedErrors(double gapOverRadius, std::array<double, kContourOrders.size()>& e) {
    envelope(fit::kParallelSeparations, fit::kParallelSeparatedError, gapOverRadius, e);
    envelope(fit::kPerpendicularSeparations, fit::kPerpendicularSeparatedError, gapOverRadius, e);
}

// Beyond this gap over radius both separated tables are at their last row.
constexpr double kLastSeparation =
    std::max(fit::kParallelSeparations[std::size(fit::kParallelSeparations) - 1],
             fit::kPerpendicularSeparations[std::size(fit::kPerpendicularSeparations) - 1]);

// A nearly flat crease makes exact's contour sum cancel (F ∝ θ²), so it is evaluated again in long
// double and binary128, priced apart (error_model.cpp's kExactGrazingPairSeconds): pairs sharing an edge
// within this many degrees of flat are grazing (PairFeature::grazing).
constexpr double kGrazingDegrees = 0.3;

// Pairs that exchange nothing (one wholly behind the other's plane) cost nothing.
// `coordinateA`, `coordinateB`: the patches' largestCoordinate (planeTolerance's input, kept per patch).
bool exchanges(const Patch& a, double coordinateA, const Patch& b, double coordinateB) {
    const double tol = planeTolerance(a.radius, coordinateA, b.radius, coordinateB);
    const auto sees = [tol](const Patch& from, const Patch& to) {
        for (const Vec3& v : to.vertices)
            if (dot(from.normal, v - from.centroid) > tol) return true;
        return false;
    };
    return sees(a, b) && sees(b, a);
}

bool isNear(const Patch& a, const Patch& b) {
    const double small = std::min(a.radius, b.radius);
    return length(a.centroid - b.centroid) - a.radius - b.radius < kFarGap * small;
}

}  // namespace

size_t SceneFeatures::flaggedReceivers(int gaussOrder) const {
    return flaggedReceiverCells * size_t(gaussOrder) * size_t(gaussOrder);
}

SceneFeatures sceneFeatures(const Scene& scene, bool contourClasses) {
    SceneFeatures f;
    const auto& p = scene.patches;
    const size_t n = p.size();
    f.patches = n;
    for (const Patch& q : p) f.triangles += q.vertices.size() - 2;
    bool checked = false;
    f.mayOcclude = sceneMayOcclude(scene, &checked);
    // Once per patch, not per pair: the pair loops are O(n²).
    std::vector<double> largest(n);
    for (size_t i = 0; i < n; ++i) largest[i] = largestCoordinate(p[i].vertices);
    f.contourClasses = contourClasses || f.mayOcclude;
    if (!f.contourClasses) {
        // Only what adaptive's prediction and the report use: how many pairs exchange, how many near.
        for (size_t i = 0; i < n; ++i) {
            for (size_t j = i + 1; j < n; ++j) {
                if (!exchanges(p[i], largest[i], p[j], largest[j])) continue;
                ++f.exchangingPairs;
                f.nearPairs += isNear(p[i], p[j]);
            }
        }
        f.rowFlagged.assign(n, 0);
        return f;
    }
    const OcclusionCuller culler(scene);
    f.rowFlagged.assign(n, 0);
    std::vector<char> shapeOk(n);
    std::vector<EdgeSet> edges;
    for (size_t i = 0; i < n; ++i) {
        shapeOk[i] = squarish(p[i]);
        edges.push_back(edgeSet(p[i]));
    }
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n; ++j) {
            if (!exchanges(p[i], largest[i], p[j], largest[j])) continue;
            PairFeature pf;
            pf.i = uint32_t(i);
            pf.j = uint32_t(j);
            pf.flagged = f.mayOcclude && culler.mayBeOccluded(i, j);
            const double centres = length(p[i].centroid - p[j].centroid);
            pf.near = isNear(p[i], p[j]);
            // Contour classes (only squares and rounder patches are modelled; see squarish), for the
            // pairs the culler cleared: the plan gives the flagged ones a visibility method.
            pf.contourError.fill(std::numeric_limits<float>::infinity());
            if (shapeOk[i] && shapeOk[j]) {
                const bool touching = shareVertex(p[i], p[j]);
                const bool similar = p[i].radius <= 2.0 * p[j].radius && p[j].radius <= 2.0 * p[i].radius;
                const bool edge = touching && similar && shareEdge(p[i], p[j]);
                const double c = -dot(p[i].normal, p[j].normal);
                const double degrees = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
                pf.grazing = edge && degrees > 180.0 - kGrazingDegrees;
                const double scale = std::max(p[i].radius, p[j].radius);
                // The gap between the bounding spheres is a lower bound on the distance; where it is
                // beyond the tables' last separation for both patches, the tables' answer is the same
                // for either, and the distance query (half the features' time) is not needed.
                const double sphereGap = centres - p[i].radius - p[j].radius;
                const double d = pf.flagged || touching                 ? 0.0
                                 : sphereGap >= kLastSeparation * scale ? sphereGap
                                                                        : polygonDistance(edges[i], edges[j]);
                std::array<double, kContourOrders.size()> e;
                e.fill(kInf);
                if (pf.flagged) {
                    // not used
                } else if (d > 1e-9 * scale) {
                    e.fill(0.0);
                    separatedErrors(d / p[i].radius, e);
                    separatedErrors(d / p[j].radius, e);
                } else if (edge) {
                    for (size_t k = 0; k < kContourOrders.size(); ++k)
                        e[k] = touchingError(degrees, k, std::abs(c) < 1e-12);
                }
                for (size_t k = 0; k < kContourOrders.size(); ++k) pf.contourError[k] = roundedUp(e[k]);
            }
            if (pf.near) ++f.nearPairs;
            if (pf.flagged) {
                ++f.flaggedPairs;
                f.rowFlagged[i] = f.rowFlagged[j] = 1;
            }
            f.pairs.push_back(pf);
        }
    }
    f.exchangingPairs = f.pairs.size();
    for (size_t i = 0; i < n; ++i) {
        if (!f.rowFlagged[i]) continue;
        ++f.flaggedRows;
        // makeReceivers' gauss:K: K² per convex quad, K² per triangle of anything else.
        f.flaggedReceiverCells += p[i].vertices.size() == 4 && isConvexPatch(p[i]) ? 1 : p[i].vertices.size() - 2;
    }
    return f;
}

}  // namespace ff
