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

// Keeps the part of `poly` with sign · (dot(n, x - p) - offset) >= 0, into out (emptied when under 3
// vertices are left).
void clipSide(std::span<const Vec3> poly, const Vec3& p, const Vec3& n, double sign, double offset,
              std::vector<Vec3>& out) {
    out.clear();
    const size_t m = poly.size();
    for (size_t k = 0; k < m; ++k) {
        const Vec3& a = poly[k];
        const Vec3& b = poly[k + 1 < m ? k + 1 : 0];
        const double da = sign * (dot(n, a - p) - offset), db = sign * (dot(n, b - p) - offset);
        if (da >= 0.0) out.push_back(a);
        if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
    }
    if (out.size() < 3) out.clear();
}

// Keeps the part of `poly` with dot(n, x - p) <= hi (the slab below a viewpoint), into out.
void clipBelow(std::span<const Vec3> poly, const Vec3& p, const Vec3& n, double hi, std::vector<Vec3>& out) {
    clipSide(poly, p, n, -1.0, hi, out);
}

}  // namespace

// The cone from x around the target's sphere: direction, its length and the half-angle's sine and
// cosine, once per viewpoint for every blocker's test (conesMayOverlap).
TargetCone TargetCone::from(const Vec3& x, const BoundingSphere& target) {
    TargetCone t;
    t.direction = target.centre - x;
    t.distance = length(t.direction);
    t.outside = t.distance > target.radius;
    if (t.outside) {
        t.sine = target.radius / t.distance;
        t.cosine = std::sqrt(1.0 - t.sine * t.sine);
    }
    return t;
}

namespace {

// Whether the cone from x around sphere a can share a direction with the target's cone: the angle
// between the centres against the sum of the half-angles, in cosines (no trigonometry), with 1e-9 of
// slack.
bool conesMayOverlap(const Vec3& x, const BoundingSphere& a, const TargetCone& t) {
    const Vec3 u = a.centre - x;
    const double lu = length(u);
    if (!(lu > a.radius) || !t.outside) return true;
    const double s1 = a.radius / lu;
    const double k1 = std::sqrt(1.0 - s1 * s1);
    const double cosSum = k1 * t.cosine - s1 * t.sine;  // cos(β1 + β2), both half-angles below π/2
    if (cosSum <= -1.0 + 1e-9) return true;
    return dot(u, t.direction) / (lu * t.distance) >= cosSum - 1e-9;
}

// Whether every vertex of `poly` lies outside (or within the plane's tolerance of) one of the cone's
// planes through `apex`: then the convex piece and the cone share no interior point.
bool outsideSomePlane(std::span<const Vec3> poly, const Vec3& apex, std::span<const ConePlane> cone) {
    for (const ConePlane& c : cone) {
        bool anyIn = false;
        for (const Vec3& v : poly) anyIn = anyIn || dot(c.normal, v - apex) > c.tolerance;
        if (!anyIn) return true;
    }
    return false;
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
        const size_t next = k + 1 < n ? k + 1 : 0;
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

std::vector<int32_t> coplanarGroups(std::span<const Patch* const> patches, const std::vector<uint8_t>& convex,
                                    double margin) {
    std::vector<int32_t> id(patches.size(), -1);
    std::vector<size_t> firsts;  // each plane's first patch
    for (size_t k = 0; k < patches.size(); ++k) {
        if (!convex[k]) continue;
        for (size_t g = 0; g < firsts.size() && id[k] < 0; ++g) {
            const Patch& first = *patches[firsts[g]];
            if (std::abs(dot(first.normal, patches[k]->normal)) < 1.0 - 1e-12) continue;
            bool on = true;
            for (const Vec3& v : patches[k]->vertices) on = on && std::abs(dot(first.normal, v - first.centroid)) <= margin;
            if (on) id[k] = int32_t(g);
        }
        if (id[k] < 0) {
            id[k] = int32_t(firsts.size());
            firsts.push_back(k);
        }
    }
    return id;
}

void prepareBlockers(ShadowPair& pair) {
    const Patch& q = *pair.inner;
    std::vector<Vec3> clipped;
    pair.prepared.clear();
    pair.groups.clear();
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
            clipSide(b->vertices, q.centroid, q.normal, 1.0, pair.lengthTolerance, clipped);
            if (clipped.size() < 3) continue;
            pair.prepared.push_back({b, clipped, hi, skip, hider});
        }
        pair.prepared.back().sphere = vertexBoundingSphere(pair.prepared.back().vertices);
        pair.prepared.back().convex = isConvexPolygon(b->vertices, b->normal, 1e-12 * b->radius * b->radius);
    }
    // Nearest to o first: from o's points they hide the most, so the pieces of q left for the others
    // are fewer (the visible factor stops once none is left). On a sawtooth roof a strip's pairs hold
    // some 80 blockers, most of them hidden behind the nearest few.
    if (pair.outer) {
        const Vec3 c = pair.outer->centroid;
        auto gap = [&](const ShadowPair::Prepared& b) { return length(b.sphere.centre - c) - b.sphere.radius; };
        std::stable_sort(pair.prepared.begin(), pair.prepared.end(),
                         [&](const ShadowPair::Prepared& a, const ShadowPair::Prepared& b) { return gap(a) < gap(b); });
    }
    // Convex groups (core/closed_solids.h) with at least two faces here through whose holes no
    // segment from o to q can pass both ways: a segment that meets the hull without meeting a face goes
    // in through one hole and out through another, so at most one hole may be open to the pair, one
    // that o or q reaches behind or touches within the hole's box (a floor under a table leg's tube).
    if (pair.solids && pair.outer) {
        std::vector<std::vector<size_t>> byGroup(pair.solids->groupCount());
        for (size_t k = 0; k < pair.prepared.size(); ++k) {
            const int g = pair.solids->convexGroup(size_t(pair.prepared[k].patch - pair.scenePatches));
            if (g >= 0) byGroup[size_t(g)].push_back(k);
        }
        const double margin = 1e3 * pair.lengthTolerance;
        for (size_t g = 0; g < byGroup.size(); ++g) {
            if (byGroup[g].size() < 2) continue;
            size_t open = 0;
            const int outer = int(pair.outer - pair.scenePatches), inner = int(pair.inner - pair.scenePatches);
            for (const ClosedSolids::Hole& hole : pair.solids->groupHoles(int(g))) {
                // Covered by a patch other than o and q (a table top over its leg): closed to the pair.
                if (hole.cover >= 0 && hole.cover != outer && hole.cover != inner) continue;
                bool sealed = true;
                for (std::span<const Vec3> poly : {std::span<const Vec3>(pair.outer->vertices),
                                                   std::span<const Vec3>(pair.target)}) {
                    // The part of the polygon on the hole's plane (within the margin), by its box.
                    Vec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
                    for (const Vec3& v : poly) {
                        const double t = dot(hole.normal, v - hole.point);
                        sealed = sealed && t >= -margin;
                        if (t <= margin) {
                            lo = glm::min(lo, v);
                            hi = glm::max(hi, v);
                        }
                    }
                    bool touches = true;
                    for (int a = 0; a < 3; ++a)
                        touches = touches && lo[a] <= hole.hi[a] + margin && hi[a] >= hole.lo[a] - margin;
                    sealed = sealed && !touches;
                }
                open += sealed ? 0 : 1;
            }
            // A closed solid whose faces are skipped from behind already casts only its front faces'
            // cones (one to three for a box): the silhouette costs more than it saves there.
            bool skipping = true;
            for (size_t k : byGroup[g]) skipping = skipping && pair.prepared[k].skipBackFacing;
            if (open > 1 || skipping) continue;
            std::vector<Vec3> all;
            // What the group hides, it hides as one convex set: a convex shell keeps its id (the faces
            // report it one by one too), a tube gets one of its own.
            const int shell = pair.solids->convexShell(size_t(pair.prepared[byGroup[g].front()].patch - pair.scenePatches));
            const int hider = shell >= 0 ? shell : kTubeHiders + int(g);
            for (size_t k : byGroup[g]) {
                pair.prepared[k].group = int(pair.groups.size());
                all.insert(all.end(), pair.prepared[k].vertices.begin(), pair.prepared[k].vertices.end());
            }
            ShadowPair::Group group;
            group.sphere = vertexBoundingSphere(all);
            group.hider = hider;
            // Shared corners and edges once (matched within the margin): the silhouette's hull needs
            // each corner once, and the slab's cut through the group crosses each edge once.
            auto cornerOf = [&](const Vec3& v) {
                for (size_t c = 0; c < group.corners.size(); ++c)
                    if (length(v - group.corners[c]) <= margin) return uint32_t(c);
                group.corners.push_back(v);
                return uint32_t(group.corners.size() - 1);
            };
            for (size_t k : byGroup[g]) {
                const std::vector<Vec3>& face = pair.prepared[k].vertices;
                for (size_t e = 0; e < face.size(); ++e) {
                    const uint32_t a = cornerOf(face[e]), b = cornerOf(face[(e + 1) % face.size()]);
                    if (a == b) continue;
                    const std::array<uint32_t, 2> edge{std::min(a, b), std::max(a, b)};
                    if (std::find(group.edges.begin(), group.edges.end(), edge) == group.edges.end())
                        group.edges.push_back(edge);
                }
            }
            group.faces = uint32_t(byGroup[g].size());
            for (size_t k : byGroup[g]) group.maxHeight = std::max(group.maxHeight, pair.prepared[k].maxHeight);
            pair.groups.push_back(std::move(group));
        }
    }
    pair.all.resize(pair.prepared.size());
    for (size_t k = 0; k < pair.all.size(); ++k) pair.all[k] = uint32_t(k);
    // Coplanar convex blockers (every vertex within the margin of the first one's plane): by the
    // scene's plane ids where the pair has them, else among the blockers.
    pair.planes.clear();
    {
        std::vector<std::vector<uint32_t>> planes;
        if (pair.planeOf) {
            std::vector<std::pair<int32_t, uint32_t>> byPlane;
            for (uint32_t k = 0; k < pair.prepared.size(); ++k) {
                const int32_t id = pair.planeOf[pair.prepared[k].patch - pair.scenePatches];
                if (id >= 0) byPlane.emplace_back(id, k);
            }
            std::sort(byPlane.begin(), byPlane.end());
            for (size_t a = 0; a < byPlane.size(); ++a) {
                if (a == 0 || byPlane[a].first != byPlane[a - 1].first) planes.emplace_back();
                planes.back().push_back(byPlane[a].second);
            }
        } else {
            std::vector<uint8_t> convex;
            std::vector<const Patch*> patches;
            for (const ShadowPair::Prepared& prep : pair.prepared) {
                patches.push_back(prep.patch);
                convex.push_back(prep.convex ? 1 : 0);
            }
            const std::vector<int32_t> ids = coplanarGroups(patches, convex, 1e3 * pair.lengthTolerance);
            for (uint32_t k = 0; k < ids.size(); ++k) {
                if (ids[k] < 0) continue;
                if (size_t(ids[k]) >= planes.size()) planes.resize(size_t(ids[k]) + 1);
                planes[size_t(ids[k])].push_back(k);
            }
        }
        for (auto& plane : planes)
            if (plane.size() >= 2) pair.planes.push_back(std::move(plane));
    }
    // The target's bounding sphere, for the per-viewpoint cone test, and its convexity (the pyramid test).
    if (!pair.target.empty()) {
        pair.targetSphere = vertexBoundingSphere(pair.target);
        pair.targetArea = length(areaVector(pair.target));
        pair.pieceMargin = 2.0 * onPolygonTolerance(pair.target);
        pair.targetConvex = isConvexPolygon(pair.target, q.normal, 1e-12 * q.radius * q.radius);
    }
}

double visiblePointFactor(const Vec3& x, const ShadowPair& pair, std::span<const uint32_t> active, Scratch& s,
                          unsigned& seen) {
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
    s.hidden.clear();
    // Cuts every piece by the cone in s.cone: what lies outside some plane stays visible, what is
    // inside all is shadow.
    auto cutByCone = [&](int hider) {
        s.next.clear();
        bool cut = false;
        for (size_t k = 0; k < s.pieces.size(); ++k) {
            const std::span<const Vec3> piece = s.pieces.piece(k);
            // A piece wholly outside one of the planes is missed by the cone: kept whole, not split
            // along the planes before that one into fragments that are all visible anyway.
            if (outsideSomePlane(piece, x, s.cone)) {
                s.next.v.insert(s.next.v.end(), piece.begin(), piece.end());
                s.next.close();
                continue;
            }
            s.current.assign(piece.begin(), piece.end());
            for (const ConePlane& c : s.cone) {
                if (!splitByPlane(s.current, x, c.normal, c.tolerance, s.next, s.spare)) {
                    s.current.clear();
                    break;
                }
                std::swap(s.current, s.spare);
            }
            if (!s.current.empty()) {
                s.hidden.v.insert(s.hidden.v.end(), s.current.begin(), s.current.end());
                s.hidden.close();
                cut = true;
            }
        }
        if (cut) {
            severalCutters |= cutter != kNoHider && cutter != hider;
            cutter = hider;
        }
        shadowed |= cut;
        std::swap(s.pieces, s.next);
    };
    // Only the part between q's plane and x can block a ray from x to q: prep clipped to that slab,
    // as `view` (prep's own vertices where all of it is there, else s.clipped); false when nothing
    // of it is left.
    std::span<const Vec3> view;
    auto clipToView = [&](const ShadowPair::Prepared& prep) {
        if (prep.maxHeight < height - tol) {
            view = prep.vertices;
            return true;
        }
        clipBelow(prep.vertices, q.centroid, nq, height - tol, s.clipped);
        view = s.clipped;
        return s.clipped.size() >= 3;
    };
    // q's view pyramid from x (a plane through x and each edge of convex q, facing in), made when the
    // first blocker needs it: a blocker with every vertex outside or on one of its planes (within the
    // tolerance, as splitByPlane counts them) casts no shadow of positive measure on q, and its cone
    // need not be built: a wall beside q, sharing its edge, is in every shaft of the pair.
    bool pyramidMade = false;
    auto missesPyramid = [&](std::span<const Vec3> poly) {
        if (!pair.targetConvex) return false;
        if (!pyramidMade) {
            pyramidMade = true;
            s.pyramid.clear();
            const std::vector<Vec3>& t = pair.target;
            Vec3 mid{0.0};
            for (const Vec3& v : t) mid += v;
            mid /= double(t.size());
            for (size_t k = 0; k < t.size(); ++k) {
                const Vec3 nrm = cross(t[k] - x, t[k + 1 < t.size() ? k + 1 : 0] - x);
                const double len = length(nrm);
                if (!(len > tol * tol)) continue;  // an edge seen end-on: no plane (the test only weakens)
                s.pyramid.push_back({dot(nrm, mid - x) >= 0.0 ? nrm : -nrm, tol * len});
            }
        }
        for (const ConePlane& c : s.pyramid) {
            bool anyIn = false;
            for (const Vec3& v : poly) anyIn = anyIn || dot(c.normal, v - x) > c.tolerance;
            if (!anyIn) return true;
        }
        return false;
    };
    s.groupState.assign(pair.groups.size(), kGroupUnseen);
    s.targetCone = TargetCone::from(x, pair.targetSphere);
    for (uint32_t index : active) {
        const ShadowPair::Prepared& prep = pair.prepared[index];
        if (s.pieces.size() == 0) break;
        if (prep.group >= 0) {
            uint8_t& state = s.groupState[size_t(prep.group)];
            if (state == kGroupUnseen && missesPyramid(pair.groups[size_t(prep.group)].corners)) state = kGroupDone;
            if (state == kGroupUnseen)
                state = mergedShellCone(x, pair, size_t(prep.group), active, height, s) ? kGroupMerged : kGroupByFaces;
            if (state == kGroupMerged) {
                if (s.cone.size() >= 3) cutByCone(pair.groups[size_t(prep.group)].hider);
                state = kGroupDone;
            }
            if (state == kGroupDone) continue;
        }
        const Patch* b = prep.patch;
        // Seen edge-on from x the blocker hides nothing of positive measure.
        const double side = dot(b->normal, x - b->centroid);
        if (std::abs(side) <= tol) continue;
        // Seen from behind, a closed solid's face is never the first it meets (core/closed_solids.h).
        if (prep.skipBackFacing && side < 0.0) continue;
        // The bounding spheres' cones only where q has no view pyramid: with one, they reject few
        // blockers that the pyramid's test keeps (at 1e-4 at most 0.35% of those tested, the
        // furnished room; fewer on gunter2.vs3, the 8×8 cube with a box and the building), and
        // those cut nothing (the outputs are the same bits).
        if (!pair.targetConvex && !conesMayOverlap(x, prep.sphere, s.targetCone)) continue;
        if (missesPyramid(prep.vertices)) continue;
        if (!clipToView(prep)) continue;
        // The cone's planes through x and each edge, oriented so the blocker's interior is inside: by
        // the plane the centroid is farthest from (|t| / len compared without the division; t taken
        // m times over, towards the vertices' sum less m x, which scales every t alike).
        s.cone.clear();
        const size_t m = view.size();
        Vec3 toMid = -double(m) * x;
        for (const Vec3& w : view) toMid += w;
        double orient = 0.0, orientLength = 1.0;
        for (size_t e = 0; e < m; ++e) {
            const Vec3 nrm = cross(view[e] - x, view[e + 1 < m ? e + 1 : 0] - x);  // no modulo (a division)
            const double len = length(nrm);
            if (!(len > tol * tol)) continue;
            const double t = dot(nrm, toMid);
            if (std::abs(t) * orientLength > std::abs(orient) * len) {
                orient = t;
                orientLength = len;
            }
            // Filled in place: a ConePlane built on the stack and copied stalled on its reload.
            ConePlane& c = s.cone.emplace_back();
            c.normal = nrm;
            c.tolerance = tol * len;
        }
        if (s.cone.size() < 3 || orient == 0.0) continue;
        if (orient < 0.0)
            for (ConePlane& c : s.cone) c.normal = -c.normal;
        cutByCone(prep.hider);
    }
    if (s.pieces.size() == 0 && !severalCutters) s.lastHider = cutter;
    seen |= (shadowed ? kShadowed : 0u) | (s.pieces.size() > 0 ? kVisible : 0u);
    double sum = 0.0;
    // q less what was hidden where that has fewer edges than what is left (a small shadow splits q
    // into up to one piece per cone plane, and their shared edges cost as much as the others).
    if (s.pieces.size() > 0 && s.hidden.size() > 0 && pair.target.size() + s.hidden.v.size() < s.pieces.v.size() &&
        lambertContourDifference(x, pair.viewNormal, pair.target, s.hidden.v, s.hidden.start, nq, pair.pieceMargin,
                                 sum))
        return sum;
    if (lambertContourSum(x, pair.viewNormal, s.pieces.v, s.pieces.start, nq, pair.pieceMargin, sum)) return sum;
    sum = 0.0;
    for (size_t k = 0; k < s.pieces.size(); ++k)
        sum += pointToPolygonFormFactor(x, pair.viewNormal, s.pieces.piece(k), nq);
    return sum;
}

bool mergedShellCone(const Vec3& x, const ShadowPair& pair, size_t g, std::span<const uint32_t> active, double height,
                     Scratch& s) {
    const double tol = pair.lengthTolerance;
    const Patch& q = *pair.inner;
    s.cone.clear();
    bool outside = false;
    uint32_t faces = 0;
    for (uint32_t k : active) {
        const ShadowPair::Prepared& prep = pair.prepared[k];
        if (prep.group != int(g)) continue;
        ++faces;
        outside = outside || dot(prep.patch->normal, x - prep.patch->centroid) > tol;
    }
    if (!outside) return false;
    if (!conesMayOverlap(x, pair.groups[g].sphere, s.targetCone)) return true;
    // The faces' parts between q's plane and x: their convex hull is the hull's part there. With all
    // of them active: their corners below x and where their edges cross the slab's top (each once:
    // the same points as the faces clipped one by one, without the copies a shared edge makes).
    s.shellPoints.clear();
    const ShadowPair::Group& group = pair.groups[g];
    if (faces == group.faces && group.maxHeight < height - tol) {
        s.shellPoints.assign(group.corners.begin(), group.corners.end());
    } else if (faces == group.faces) {
        const double top = height - tol;
        std::vector<double>& below = s.shellHeights;  // -(height over q's plane - top): >= 0 kept
        below.resize(group.corners.size());
        for (size_t c = 0; c < group.corners.size(); ++c) {
            below[c] = -(dot(q.normal, group.corners[c] - q.centroid) - top);
            if (below[c] >= 0.0) s.shellPoints.push_back(group.corners[c]);
        }
        for (const auto& [i, j] : group.edges) {
            const double da = below[i], db = below[j];
            if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0))
                s.shellPoints.push_back(group.corners[i] + (da / (da - db)) * (group.corners[j] - group.corners[i]));
        }
    } else for (uint32_t k : active) {
        const ShadowPair::Prepared& prep = pair.prepared[k];
        if (prep.group != int(g)) continue;
        if (prep.maxHeight < height - tol) {
            s.shellPoints.insert(s.shellPoints.end(), prep.vertices.begin(), prep.vertices.end());
        } else {
            clipBelow(prep.vertices, q.centroid, q.normal, height - tol, s.shellSlab);
            s.shellPoints.insert(s.shellPoints.end(), s.shellSlab.begin(), s.shellSlab.end());
        }
    }
    if (s.shellPoints.size() < 3) return true;
    // Central projection from x onto the plane across a direction d inside the cone that every point
    // lies ahead of (else the cone is not within a half-space here: face by face instead): towards the
    // points' mean (inside their hull, so inside the cone), with one square root for all; where a point
    // is not clearly ahead of it (x close to the group), the mean of the directions to the points.
    Vec3 d{0.0};
    for (const Vec3& v : s.shellPoints) d += v;
    d = d * (1.0 / double(s.shellPoints.size())) - x;
    bool ahead = dot(d, d) > tol * tol;
    if (ahead) {
        d *= 1.0 / length(d);
        for (const Vec3& v : s.shellPoints) {
            const Vec3 w = v - x;
            const double t = dot(w, d);
            ahead = ahead && t > 0.0 && t * t > 1e-6 * dot(w, w);
        }
    }
    if (!ahead) {
        d = Vec3{0.0};
        for (const Vec3& v : s.shellPoints) {
            const Vec3 w = v - x;
            const double len = length(w);
            if (!(len > tol)) return false;
            d += w * (1.0 / len);
        }
        const double dl = length(d);
        if (!(dl > 1e-6)) return false;
        d *= 1.0 / dl;
    }
    const Vec3 e1 = normalize(std::abs(d.x) < 0.9 ? cross(d, Vec3{1, 0, 0}) : cross(d, Vec3{0, 1, 0}));
    const Vec3 e2 = cross(d, e1);
    s.shellPlane.clear();
    for (size_t k = 0; k < s.shellPoints.size(); ++k) {
        const Vec3 w = s.shellPoints[k] - x;
        const double t = dot(w, d);
        if (!(t > 0.0 && t * t > 1e-18 * dot(w, w))) return false;
        const double inv = 1.0 / t;
        s.shellPlane.push_back({dot(w, e1) * inv, dot(w, e2) * inv, double(k)});
    }
    // The hull counter-clockwise in (e1, e2), i.e. about d.
    std::vector<std::array<double, 3>>& hull = s.shellHull;
    convexHull2D(s.shellPlane, hull);
    if (hull.size() < 3) return true;
    for (size_t k = 0; k < hull.size(); ++k) {
        const Vec3 a = s.shellPoints[size_t(hull[k][2])] - x;
        const Vec3 b = s.shellPoints[size_t(hull[(k + 1) % hull.size()][2])] - x;
        const Vec3 nrm = cross(a, b);
        const double len2 = dot(nrm, nrm);
        // Hull vertices a hair apart in direction (the faces' shared corners, clipped once each to the
        // slab, differ by rounding) span no plane worth the name: its normal would be rounding noise.
        // Leaving it out widens the cone by that hair (1e-10 radians). Squared: one root, not three.
        if (!(len2 > 1e-20 * dot(a, a) * dot(b, b))) continue;
        s.cone.push_back({dot(nrm, d) >= 0.0 ? nrm : -nrm, tol * std::sqrt(len2)});
    }
    if (s.cone.size() < 3) s.cone.clear();
    return true;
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
    return adaptive_detail::visiblePointFactor(point, pair, pair.all, scratch, seen);
}

}  // namespace ff
