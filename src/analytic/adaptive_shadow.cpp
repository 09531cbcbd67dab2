// Shadow clipping for the adaptive integrator's obstructed pairs (docs/adaptive.md): the visible point
// factor at a viewpoint x is the exact contour integral over the part of q outside every blocker's
// shadow cone from x. Each blocker, clipped to the slab between q's plane and x, spans a convex cone of
// planes through x and its edges; q is cut into convex pieces by those planes. View3D (Walton 1986,
// NISTIR 6925) projects the blockers onto q's plane and clips there; the planes through x never need a
// projection to infinity. Faces of closed solids seen from behind are skipped (core/closed_solids.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "analytic/adaptive.h"
#include "analytic/adaptive_internal.h"
#include "analytic/point_polygon.h"
#include "core/closed_solids.h"
#include "core/polygon.h"

namespace ff {
namespace adaptive_detail {

namespace {

// Keeps the part of `poly` with lo <= dot(n, x - p) <= hi, into out.
void clipToSlab(std::span<const Vec3> poly, const Vec3& p, const Vec3& n, double lo, double hi,
                std::vector<Vec3>& tmp, std::vector<Vec3>& out) {
    auto clip = [&](std::span<const Vec3> in, double sign, double offset, std::vector<Vec3>& res) {
        // keeps sign * (dot(n, x - p) - offset) >= 0
        res.clear();
        const size_t m = in.size();
        for (size_t k = 0; k < m; ++k) {
            const Vec3& a = in[k];
            const Vec3& b = in[(k + 1) % m];
            const double da = sign * (dot(n, a - p) - offset), db = sign * (dot(n, b - p) - offset);
            if (da >= 0.0) res.push_back(a);
            if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) res.push_back(a + (da / (da - db)) * (b - a));
        }
    };
    clip(poly, 1.0, lo, tmp);
    if (tmp.size() < 3) {
        out.clear();
        return;
    }
    clip(tmp, -1.0, hi, out);
    if (out.size() < 3) out.clear();
}


// Whether the cones from x around two spheres can share a direction: the angle between the centres
// against the sum of the half-angles, in cosines (no trigonometry), with 1e-9 of slack.
bool conesMayOverlap(const Vec3& x, const BoundingSphere& a, const BoundingSphere& b) {
    const Vec3 u = a.centre - x, w = b.centre - x;
    const double lu = length(u), lw = length(w);
    if (!(lu > a.radius) || !(lw > b.radius)) return true;
    const double s1 = a.radius / lu, s2 = b.radius / lw;
    const double k1 = std::sqrt(1.0 - s1 * s1), k2 = std::sqrt(1.0 - s2 * s2);
    const double cosSum = k1 * k2 - s1 * s2;  // cos(β1 + β2), both half-angles below π/2
    if (cosSum <= -1.0 + 1e-9) return true;
    return dot(u, w) / (lu * lw) >= cosSum - 1e-9;
}


}  // namespace

bool splitByPlane(std::span<const Vec3> poly, const Vec3& apex, const Vec3& normal, double tolerance,
                  PolygonPool& outside, std::vector<Vec3>& inside) {
    const size_t n = poly.size();
    double d[64];
    std::vector<double> heap;
    double* dist = d;
    if (n > 64) {
        heap.resize(n);
        dist = heap.data();
    }
    bool anyIn = false, anyOut = false;
    for (size_t k = 0; k < n; ++k) {
        double s = dot(normal, poly[k] - apex);
        if (std::abs(s) <= tolerance) s = 0.0;
        dist[k] = s;
        anyIn |= s > 0.0;
        anyOut |= s < 0.0;
    }
    inside.clear();
    if (!anyIn) {
        outside.v.insert(outside.v.end(), poly.begin(), poly.end());
        outside.close();
        return false;
    }
    if (!anyOut) {
        inside.assign(poly.begin(), poly.end());
        return true;
    }
    for (size_t k = 0; k < n; ++k) {
        const size_t next = (k + 1) % n;
        const double da = dist[k], db = dist[next];
        if (da >= 0.0) inside.push_back(poly[k]);
        if (da <= 0.0) outside.v.push_back(poly[k]);
        if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) {
            const Vec3 x = poly[k] + (da / (da - db)) * (poly[next] - poly[k]);
            inside.push_back(x);
            outside.v.push_back(x);
        }
    }
    outside.close();
    if (inside.size() < 3) inside.clear();
    return !inside.empty();
}

Heights heightsOver(const Patch& a, const Patch& b) {
    Heights h{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const Vec3& v : b.vertices) {
        const double t = dot(a.normal, v - a.centroid);
        h.lo = std::min(h.lo, t);
        h.hi = std::max(h.hi, t);
    }
    return h;
}

void prepareBlockers(ShadowPair& pair) {
    const Patch& q = *pair.inner;
    std::vector<Vec3> tmp, clipped;
    pair.prepared.clear();
    for (const Patch* b : pair.blockers) {
        const auto [lo, hi] = heightsOver(q, *b);
        if (!(hi > pair.lengthTolerance)) continue;  // on or behind q's plane: hides nothing of q
        const bool skip = pair.solids && pair.solids->backFacesSkippable(size_t(pair.outer - pair.scenePatches),
                                                                         size_t(b - pair.scenePatches));
        // Hider ids: convex solids by their group, other blockers one each (after the groups).
        int hider = static_cast<int>(pair.prepared.size()) + (1 << 20);
        if (pair.solids) {
            const int shell = pair.solids->convexShell(size_t(b - pair.scenePatches));
            hider = shell >= 0 ? shell : static_cast<int>(pair.solids->shellCount() + size_t(b - pair.scenePatches));
        }
        if (lo >= pair.lengthTolerance) {
            pair.prepared.push_back({b, b->vertices, hi, skip, hider});
        } else {
            clipToSlab(b->vertices, q.centroid, q.normal, pair.lengthTolerance,
                       std::numeric_limits<double>::infinity(), tmp, clipped);
            if (clipped.size() < 3) continue;
            pair.prepared.push_back({b, clipped, hi, skip, hider});
        }
        pair.prepared.back().sphere = vertexBoundingSphere(pair.prepared.back().vertices);
    }
    // The target's bounding sphere, for the per-viewpoint cone test.
    if (!pair.target.empty()) pair.targetSphere = vertexBoundingSphere(pair.target);
}

double visiblePointFactor(const Vec3& x, const ShadowPair& pair, Scratch& s, unsigned& seen) {
    const Patch& q = *pair.inner;
    const Vec3 nq = q.normal;
    const double height = dot(nq, x - q.centroid);  // x above q's plane
    // On or behind q's plane (a corner on the crease of two walls): q is seen edge-on, which says nothing
    // about shadows either way.
    s.lastHider = kNoHider;
    if (!(height > 0.0)) return 0.0;
    bool shadowed = false;
    int cutter = kNoHider;  // the hider of every blocker that cut something, while there is one
    bool severalCutters = false;
    const double tol = pair.lengthTolerance;
    s.pieces.clear();
    s.pieces.v.assign(pair.target.begin(), pair.target.end());
    s.pieces.close();
    for (const ShadowPair::Prepared& prep : pair.prepared) {
        if (s.pieces.size() == 0) break;
        const Patch* b = prep.patch;
        // Seen edge-on from x the blocker hides nothing of positive measure.
        const double side = dot(b->normal, x - b->centroid);
        if (std::abs(side) <= tol) continue;
        // Seen from behind, a closed solid's face is never the first it meets (core/closed_solids.h).
        if (prep.skipBackFacing && side < 0.0) continue;
        if (!conesMayOverlap(x, prep.sphere, pair.targetSphere)) continue;
        // Only the part between q's plane and x can block a ray from x to q.
        if (prep.maxHeight < height - tol) {
            s.clipped.assign(prep.vertices.begin(), prep.vertices.end());
        } else {
            clipToSlab(prep.vertices, q.centroid, nq, -std::numeric_limits<double>::infinity(), height - tol, s.spare,
                       s.clipped);
            if (s.clipped.size() < 3) continue;
        }
        // The cone's planes through x and each edge, oriented so the blocker's interior is inside.
        s.cone.clear();
        Vec3 mid{0.0};
        for (const Vec3& w : s.clipped) mid += w;
        mid /= double(s.clipped.size());
        const size_t m = s.clipped.size();
        double orient = 0.0;
        for (size_t e = 0; e < m; ++e) {
            const Vec3 nrm = cross(s.clipped[e] - x, s.clipped[(e + 1) % m] - x);
            const double len = length(nrm);
            if (!(len > tol * tol)) continue;
            const Vec3 unit = nrm / len;
            const double t = dot(unit, mid - x);
            if (std::abs(t) > std::abs(orient)) orient = t;
            s.cone.push_back({unit});
        }
        if (s.cone.size() < 3 || orient == 0.0) continue;
        if (orient < 0.0)
            for (ConePlane& c : s.cone) c.normal = -c.normal;
        // Cut every piece: what lies outside some plane stays visible, what is inside all is shadow.
        s.next.clear();
        bool cut = false;
        for (size_t k = 0; k < s.pieces.size(); ++k) {
            const std::span<const Vec3> piece = s.pieces.piece(k);
            s.current.assign(piece.begin(), piece.end());
            for (const ConePlane& c : s.cone) {
                if (!splitByPlane(s.current, x, c.normal, tol, s.next, s.spare)) {
                    s.current.clear();
                    break;
                }
                std::swap(s.current, s.spare);
            }
            cut |= !s.current.empty();
        }
        if (cut) {
            severalCutters |= cutter != kNoHider && cutter != prep.hider;
            cutter = prep.hider;
        }
        shadowed |= cut;
        std::swap(s.pieces, s.next);
    }
    if (s.pieces.size() == 0 && !severalCutters) s.lastHider = cutter;
    seen |= (shadowed ? kShadowed : 0u) | (s.pieces.size() > 0 ? kVisible : 0u);
    double sum = 0.0;
    for (size_t k = 0; k < s.pieces.size(); ++k)
        sum += pointToPolygonFormFactor(x, pair.viewNormal, s.pieces.piece(k), nq);
    return sum;
}

}  // namespace adaptive_detail

double visiblePointFactor(const Vec3& point, const Vec3& normal, const Patch& target,
                          std::span<const Patch* const> blockers, double lengthTolerance) {
    adaptive_detail::ShadowPair pair;
    pair.viewNormal = normal;
    pair.inner = &target;
    pair.target = target.vertices;
    pair.blockers.assign(blockers.begin(), blockers.end());
    pair.lengthTolerance = lengthTolerance;
    adaptive_detail::prepareBlockers(pair);
    adaptive_detail::Scratch scratch;
    unsigned seen = 0;
    return adaptive_detail::visiblePointFactor(point, pair, scratch, seen);
}

}  // namespace ff
