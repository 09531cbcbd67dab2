// The study's occluded reference: see occluded_reference.h.
#include "study/occluded_reference.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <queue>

#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "core/error.h"
#include "core/occlusion_culler.h"
#include "core/patch_bvh.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff {

namespace {

struct P2 {
    double x, y;
};
using Poly2 = std::vector<P2>;

double signedArea(const Poly2& p) {
    double s = 0.0;
    for (size_t k = 0; k < p.size(); ++k) {
        const P2& a = p[k];
        const P2& b = p[(k + 1) % p.size()];
        s += a.x * b.y - a.y * b.x;
    }
    return 0.5 * s;
}

// A shadow's edge as a line: points p with dot(p - a, inward) > 0 lie on the shadow's side.
struct Line2 {
    P2 a, inward;  // inward: unit normal pointing into the (counter-clockwise) shadow
    double distance(const P2& p) const { return (p.x - a.x) * inward.x + (p.y - a.y) * inward.y; }
};

// Sutherland–Hodgman against a line: keeps the inner side (distance >= 0) when `inner`, else the
// outer one. Returns an empty polygon when nothing of positive extent is left.
Poly2 clipSide(const Poly2& poly, const Line2& line, bool inner) {
    Poly2 out;
    const size_t n = poly.size();
    double d[64];
    FF_CHECK(n, <=, size_t(64));
    bool above = false;
    for (size_t k = 0; k < n; ++k) {
        d[k] = (inner ? 1.0 : -1.0) * line.distance(poly[k]);
        above |= d[k] > 0.0;
    }
    if (!above) return out;
    out.reserve(n + 1);
    for (size_t k = 0; k < n; ++k) {
        const size_t next = (k + 1) % n;
        if (d[k] >= 0.0) out.push_back(poly[k]);
        if ((d[k] > 0.0 && d[next] < 0.0) || (d[k] < 0.0 && d[next] > 0.0)) {
            const double t = d[k] / (d[k] - d[next]);
            out.push_back({poly[k].x + t * (poly[next].x - poly[k].x), poly[k].y + t * (poly[next].y - poly[k].y)});
        }
    }
    if (out.size() < 3) out.clear();
    return out;
}

bool isConvex(std::span<const Vec3> polygon, const Vec3& normal) {
    const size_t n = polygon.size();
    for (size_t k = 0; k < n; ++k) {
        const Vec3 e0 = polygon[(k + 1) % n] - polygon[k];
        const Vec3 e1 = polygon[(k + 2) % n] - polygon[(k + 1) % n];
        if (dot(cross(e0, e1), normal) < 0.0) return false;
    }
    return true;
}

// Calls f on the convex pieces of a patch: itself, or its triangles when it is concave (the pyramid
// over a concave target and the shadow of a concave blocker would not be convex).
template <class F>
void forEachConvexPiece(const Patch& p, F&& f) {
    if (isConvex(p.vertices, p.normal)) {
        f(std::span<const Vec3>(p.vertices));
        return;
    }
    for (const std::array<int, 3>& t : triangulatePolygon(p.vertices, p.normal)) {
        const std::array<Vec3, 3> tri{p.vertices[size_t(t[0])], p.vertices[size_t(t[1])], p.vertices[size_t(t[2])]};
        f(std::span<const Vec3>(tri));
    }
}

// False when every vertex is within `margin` of the plane's back side or behind it: nothing of the
// polygon is strictly in front.
bool anyInFront(std::span<const Vec3> polygon, const Vec3& point, const Vec3& normal, double margin) {
    for (const Vec3& v : polygon)
        if (dot(normal, v - point) > margin) return true;
    return false;
}

// The target's plane with a 2-D frame (u, w, normal right-handed, so counter-clockwise stays so).
struct PlaneFrame {
    Vec3 origin, u, w, normal;
    P2 to2(const Vec3& p) const { return {dot(p - origin, u), dot(p - origin, w)}; }
    Vec3 to3(const P2& p) const { return origin + p.x * u + p.y * w; }
};

PlaneFrame frameOf(const Patch& p) {
    PlaneFrame f;
    f.origin = p.centroid;
    f.normal = p.normal;
    f.u = normalize(p.vertices[1] - p.vertices[0]);
    f.w = cross(p.normal, f.u);
    return f;
}

// The pieces of target j in front of (point, normal), split into those no blocker hides (`visible`)
// and those some blocker hides (`hidden`), all convex, in j's plane frame.
void cutTarget(const Scene& scene, const Vec3& point, const Vec3& normal, size_t j, std::span<const size_t> blockers,
               const PlaneFrame& frame, std::vector<Poly2>& visible, std::vector<Poly2>& hidden) {
    visible.clear();
    hidden.clear();
    const Patch& pj = scene.patches[j];
    const double height = dot(point - pj.centroid, pj.normal);
    if (!(height > 0.0)) return;  // behind the target: it sees nothing of it
    // Coplanar and touching within this distance count as on the plane (a blocker lying in the
    // receiver's tangent plane or in the target's plane hides nothing).
    const double tolerance = 1e-12 * (length(point - pj.centroid) + pj.radius);
    forEachConvexPiece(pj, [&](std::span<const Vec3> piece) {
        const std::vector<Vec3> front = clipToHalfSpace(piece, point, normal, tolerance);
        if (front.size() < 3) return;
        // The pyramid from the point over this piece: one plane per edge, oriented inward.
        Vec3 inside{0.0};
        for (const Vec3& v : front) inside += v;
        inside /= double(front.size());
        std::vector<Vec3> cone;
        for (size_t e = 0; e < front.size(); ++e) {
            Vec3 m = cross(front[e] - point, front[(e + 1) % front.size()] - point);
            const double len = length(m);
            if (!(len > 0.0)) continue;
            m /= len;
            if (dot(m, inside - point) < 0.0) m = -m;
            cone.push_back(m);
        }
        Poly2 base;
        for (const Vec3& v : front) base.push_back(frame.to2(v));
        if (signedArea(base) < 0.0) std::reverse(base.begin(), base.end());
        const double minArea = 1e-15 * std::abs(signedArea(base));
        std::vector<Poly2> open{base};
        for (size_t k : blockers) {
            forEachConvexPiece(scene.patches[k], [&](std::span<const Vec3> blocker) {
                if (!anyInFront(blocker, point, normal, tolerance) ||
                    !anyInFront(blocker, pj.centroid, pj.normal, tolerance))
                    return;
                for (const Vec3& m : cone)
                    if (!anyInFront(blocker, point, m, 0.0)) return;
                std::vector<Vec3> b = clipToHalfSpace(blocker, point, normal, tolerance);
                if (b.size() >= 3) b = clipToHalfSpace(b, pj.centroid, pj.normal, tolerance);
                for (size_t c = 0; c < cone.size() && b.size() >= 3; ++c) b = clipToHalfSpace(b, point, cone[c]);
                if (b.size() < 3) return;
                // Central projection from the point onto j's plane: q = point + (p - point) / λ with
                // λ = (height - dist(p)) / height in (0, 1] for p between the point and the plane.
                Poly2 shadow;
                for (const Vec3& p : b) {
                    const double lambda = std::max(dot(point - p, pj.normal) / height, 1e-300);
                    shadow.push_back(frame.to2(point + (p - point) / lambda));
                }
                const double area = signedArea(shadow);
                if (area < 0.0) std::reverse(shadow.begin(), shadow.end());
                if (!(std::abs(area) > minArea)) return;
                // The shadow's edges; a repeated vertex (clipping puts one on each plane it touches)
                // is no edge.
                std::vector<Line2> edges;
                for (size_t e = 0; e < shadow.size(); ++e) {
                    const P2& a = shadow[e];
                    const P2& c = shadow[(e + 1) % shadow.size()];
                    const double len = std::hypot(c.x - a.x, c.y - a.y);
                    if (!(len > 1e-14 * pj.radius)) continue;
                    edges.push_back({a, {-(c.y - a.y) / len, (c.x - a.x) / len}});
                }
                // Each open piece minus the shadow: a piece wholly outside one edge stays open as it
                // is, one wholly inside every edge is hidden; otherwise the parts outside one edge and
                // inside the earlier ones stay open (disjoint, convex) and the rest is hidden.
                const double slack = 1e-14 * pj.radius;
                std::vector<Poly2> stillOpen;
                for (Poly2& piece2 : open) {
                    bool outside = false, within = true;
                    for (const Line2& line : edges) {
                        double lo = INFINITY, hi = -INFINITY;
                        for (const P2& q : piece2) {
                            const double dq = line.distance(q);
                            lo = std::min(lo, dq);
                            hi = std::max(hi, dq);
                        }
                        if (hi <= slack) {
                            outside = true;
                            break;
                        }
                        within &= lo >= -slack;
                    }
                    if (outside) {
                        stillOpen.push_back(std::move(piece2));
                        continue;
                    }
                    if (within) {
                        hidden.push_back(std::move(piece2));
                        continue;
                    }
                    Poly2 rest = std::move(piece2);
                    for (size_t e = 0; e < edges.size() && !rest.empty(); ++e) {
                        Poly2 out = clipSide(rest, edges[e], false);
                        if (!out.empty() && signedArea(out) > minArea) stillOpen.push_back(std::move(out));
                        rest = clipSide(rest, edges[e], true);
                    }
                    if (!rest.empty() && signedArea(rest) > minArea) hidden.push_back(std::move(rest));
                }
                open = std::move(stillOpen);
            });
        }
        for (Poly2& p : open) visible.push_back(std::move(p));
    });
}

double sumFactors(const Vec3& point, const Vec3& normal, const PlaneFrame& frame, const std::vector<Poly2>& pieces) {
    double sum = 0.0;
    std::vector<Vec3> p3;
    for (const Poly2& p : pieces) {
        p3.clear();
        for (const P2& q : p) p3.push_back(frame.to3(q));
        sum += pointToPolygonFormFactor(point, normal, p3, frame.normal);
    }
    return sum;
}

bool hasVertexInFront(const Patch& k, const Patch& plane, double margin) {
    for (const Vec3& v : k.vertices) {
        if (dot(plane.normal, v - plane.centroid) > margin) return true;
    }
    return false;
}

// The patches that may lie between i and j: box overlapping the pair's joint box, a vertex in front of
// both planes (the culler's first two tests).
std::vector<size_t> blockersOf(const Scene& scene, size_t i, size_t j, double margin) {
    const Patch& a = scene.patches[i];
    const Patch& b = scene.patches[j];
    Box joint = polygonBox(a);
    joint.extend(polygonBox(b));
    std::vector<size_t> out;
    for (size_t k = 0; k < scene.patches.size(); ++k) {
        if (k == i || k == j) continue;
        const Patch& c = scene.patches[k];
        if (!polygonBox(c).overlapsInterior(joint, margin)) continue;
        if (hasVertexInFront(c, a, margin) && hasVertexInFront(c, b, margin)) out.push_back(k);
    }
    return out;
}

// A triangle or a convex quadrilateral of the adaptive rule; children split every edge at its midpoint
// (the quad also at the bilinear centre), so the four children tile the parent exactly.
struct Cell {
    std::array<Vec3, 4> v;
    int count = 0;
    std::span<const Vec3> polygon() const { return {v.data(), size_t(count)}; }
};

std::array<Cell, 4> childrenOf(const Cell& c) {
    const auto mid = [&](int a, int b) { return 0.5 * (c.v[size_t(a)] + c.v[size_t(b)]); };
    std::array<Cell, 4> k;
    if (c.count == 3) {
        const Vec3 ab = mid(0, 1), bc = mid(1, 2), ca = mid(2, 0);
        k[0] = {{c.v[0], ab, ca, Vec3{0.0}}, 3};
        k[1] = {{ab, c.v[1], bc, Vec3{0.0}}, 3};
        k[2] = {{ca, bc, c.v[2], Vec3{0.0}}, 3};
        k[3] = {{ab, bc, ca, Vec3{0.0}}, 3};
    } else {
        const Vec3 m01 = mid(0, 1), m12 = mid(1, 2), m23 = mid(2, 3), m30 = mid(3, 0);
        const Vec3 centre = 0.25 * (c.v[0] + c.v[1] + c.v[2] + c.v[3]);
        k[0] = {{c.v[0], m01, centre, m30}, 4};
        k[1] = {{m01, c.v[1], m12, centre}, 4};
        k[2] = {{centre, m12, c.v[2], m23}, 4};
        k[3] = {{m30, centre, m23, c.v[3]}, 4};
    }
    return k;
}

struct Estimate {
    double value = 0.0, error = 0.0;
};

// Globally adaptive cubature: every cell carries a Gauss rule of kCellOrder per direction on itself and
// on its four children, the children's sum as its value and the difference as its error; the cell of
// the largest error is split until the errors sum to `target` or kMaxEvaluations is spent. Where the
// integrand is singular along a line (a blocker's edge standing on the patch) a local criterion would
// refine that line to the bottom; the global one stops once the whole is accurate enough.
constexpr int kCellOrder = 4;
constexpr size_t kMaxEvaluations = 400000;

struct Node {
    Cell cell;
    std::array<double, 4> parts{};
    double value = 0.0, error = 0.0;
    bool operator<(const Node& o) const { return error < o.error; }
};

template <class F>
Node makeNode(const Cell& cell, const Vec3& normal, double whole, F& f) {
    Node n;
    n.cell = cell;
    const std::array<Cell, 4> kids = childrenOf(cell);
    for (size_t k = 0; k < 4; ++k) {
        n.parts[k] = integrateOverPolygon(kids[k].polygon(), normal, kCellOrder, f);
        n.value += n.parts[k];
    }
    n.error = std::abs(n.value - whole);
    return n;
}

template <class F>
Estimate integrateAdaptively(const std::vector<Cell>& roots, const Vec3& normal, double target, F& f) {
    std::priority_queue<Node> queue;
    const size_t perNode = 4 * size_t(kCellOrder * kCellOrder);
    size_t evaluations = 0;
    double error = 0.0;
    for (const Cell& c : roots) {
        Node n = makeNode(c, normal, integrateOverPolygon(c.polygon(), normal, kCellOrder, f), f);
        evaluations += perNode + size_t(kCellOrder * kCellOrder);
        error += n.error;
        queue.push(std::move(n));
    }
    while (error > target && evaluations + 4 * perNode <= kMaxEvaluations) {
        const Node worst = queue.top();
        queue.pop();
        error -= worst.error;
        const std::array<Cell, 4> kids = childrenOf(worst.cell);
        for (size_t k = 0; k < 4; ++k) {
            Node n = makeNode(kids[k], normal, worst.parts[k], f);
            evaluations += perNode;
            error += n.error;
            queue.push(std::move(n));
        }
    }
    // The sum of the errors again (the running one drifts by rounding).
    Estimate e;
    while (!queue.empty()) {
        e.value += queue.top().value;
        e.error += queue.top().error;
        queue.pop();
    }
    return e;
}

// ∫ over i (clipped to j's front) of F(dA_x -> hidden part of j), adaptively to an error of `target`.
Estimate hiddenExchange(const Scene& scene, size_t i, size_t j, std::span<const size_t> blockers, double target) {
    const Patch& pi = scene.patches[i];
    const Patch& pj = scene.patches[j];
    const double tolerance = planeTolerance(pi.vertices, pi.radius, pj.vertices, pj.radius);
    const std::vector<Vec3> clipped = clipToHalfSpace(pi.vertices, pj.vertices[0], pj.normal, tolerance);
    if (clipped.size() < 3) return {};
    const PlaneFrame frame = frameOf(pj);
    std::vector<Poly2> visible, hidden;
    auto f = [&](const Vec3& x) {
        cutTarget(scene, x, pi.normal, j, blockers, frame, visible, hidden);
        return sumFactors(x, pi.normal, frame, hidden);
    };
    // A blocker standing on i (an edge in i's plane: a box on the floor) hides everything from points
    // just behind that edge and nothing special from points just in front: the integrand jumps along
    // the edge. Cutting i along the line of every such edge leaves a continuous integrand on each piece.
    std::vector<std::vector<Vec3>> pieces;
    pieces.push_back(clipped);
    for (size_t k : blockers) {
        const Patch& pk = scene.patches[k];
        const double onPlane = planeTolerance(pi.vertices, pi.radius, pk.vertices, pk.radius);
        for (size_t e = 0; e < pk.vertices.size(); ++e) {
            const Vec3& a = pk.vertices[e];
            const Vec3& b = pk.vertices[(e + 1) % pk.vertices.size()];
            if (std::abs(dot(pi.normal, a - pi.centroid)) > onPlane ||
                std::abs(dot(pi.normal, b - pi.centroid)) > onPlane)
                continue;
            Vec3 m = cross(b - a, pi.normal);
            const double len = length(m);
            if (!(len > 0.0)) continue;
            m /= len;
            std::vector<std::vector<Vec3>> next;
            for (const std::vector<Vec3>& piece : pieces) {
                for (const Vec3& side : {m, -m}) {
                    std::vector<Vec3> half = clipToHalfSpace(piece, a, side, onPlane);
                    if (half.size() >= 3) next.push_back(std::move(half));
                }
            }
            pieces = std::move(next);
        }
    }
    std::vector<Cell> cells;
    for (const std::vector<Vec3>& piece : pieces) {
        if (piece.size() == 4 && isConvex(piece, pi.normal)) {
            cells.push_back({{piece[0], piece[1], piece[2], piece[3]}, 4});
        } else {
            for (const std::array<int, 3>& t : triangulatePolygon(piece, pi.normal))
                cells.push_back({{piece[size_t(t[0])], piece[size_t(t[1])], piece[size_t(t[2])], Vec3{0.0}}, 3});
        }
    }
    return integrateAdaptively(cells, pi.normal, target, f);
}

double sceneSize(const Scene& scene) {
    double size = 0.0;
    for (const Patch& p : scene.patches) size = std::max(size, length(p.centroid) + p.radius);
    return size;
}

}  // namespace

double visiblePointToPatchFormFactor(const Scene& scene, const Vec3& point, const Vec3& normal, size_t j,
                                     std::span<const size_t> blockers) {
    const PlaneFrame frame = frameOf(scene.patches[j]);
    std::vector<Poly2> visible, hidden;
    cutTarget(scene, point, normal, j, blockers, frame, visible, hidden);
    return sumFactors(point, normal, frame, visible);
}

double hiddenPointToPatchFormFactor(const Scene& scene, const Vec3& point, const Vec3& normal, size_t j,
                                    std::span<const size_t> blockers) {
    const PlaneFrame frame = frameOf(scene.patches[j]);
    std::vector<Poly2> visible, hidden;
    cutTarget(scene, point, normal, j, blockers, frame, visible, hidden);
    return sumFactors(point, normal, frame, hidden);
}

std::vector<size_t> possibleBlockers(const Scene& scene, size_t i, size_t j) {
    return blockersOf(scene, i, j, 1e-9 * sceneSize(scene));
}

Matrix visibleReceiverMatrix(const Scene& scene, const std::vector<Receiver>& receivers) {
    const size_t n = scene.patches.size();
    Matrix f(n);
    const OcclusionCuller culler(scene);
    std::vector<std::vector<size_t>> blockers(n * n);
    std::vector<char> flagged(n * n, 0);
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) {
            if (i == j || !culler.mayBeOccluded(i, j)) continue;
            flagged[i * n + j] = 1;
            blockers[i * n + j] = possibleBlockers(scene, i, j);
        }
    }
    for (const Receiver& r : receivers) {
        for (const auto& [patch, weight] : r.uses) {
            const size_t i = size_t(patch);
            for (size_t j = 0; j < n; ++j) {
                if (j == i) continue;
                const Patch& pj = scene.patches[j];
                const double v = flagged[i * n + j]
                                     ? visiblePointToPatchFormFactor(scene, r.point, r.normal, j, blockers[i * n + j])
                                     : pointToPolygonFormFactor(r.point, r.normal, pj.vertices, pj.normal);
                f(i, j) += weight * v / scene.patches[i].area;
            }
        }
    }
    return f;
}

OccludedReference computeOccludedReference(const Scene& scene, double tolerance, int threads) {
    FF_CHECK(tolerance, >, 0.0);
    const size_t n = scene.patches.size();
    OccludedReference r;
    r.tolerance = tolerance;
    r.error = Matrix(n);
    const OcclusionCuller culler(scene);
    const double margin = 1e-9 * sceneSize(scene);
    std::atomic<size_t> pairs{0}, visibilityPairs{0};
    PairOptions po;
    po.method = PairMethod::Exact;
    po.threads = threads;
    po.adjustExact = [&](size_t i, size_t j, double g) {
        pairs.fetch_add(1, std::memory_order_relaxed);
        if (!culler.mayBeOccluded(i, j)) return g;
        visibilityPairs.fetch_add(1, std::memory_order_relaxed);
        const std::vector<size_t> blockers = blockersOf(scene, i, j, margin);
        // Integrated over each patch in turn: two independent evaluations of the same hidden exchange.
        // The one with the smaller error estimate is kept and its estimate stated, unless the two
        // disagree by more than their estimates allow: then the disagreement is stated.
        // Entries F_ij and F_ji both within `tolerance`: A_i F_ij to tolerance × the smaller area.
        const double target = tolerance * std::min(scene.patches[i].area, scene.patches[j].area);
        const Estimate hi = hiddenExchange(scene, i, j, blockers, target);
        const Estimate hj = hiddenExchange(scene, j, i, blockers, target);
        const Estimate& kept = hi.error <= hj.error ? hi : hj;
        const double gap = std::abs(hi.value - hj.value);
        const double stated = gap > hi.error + hj.error ? gap : kept.error;
        r.error(i, j) = stated / scene.patches[i].area;
        r.error(j, i) = stated / scene.patches[j].area;
        return std::max(0.0, g - kept.value);
    };
    r.f = computePairMatrix(scene, po);
    r.pairs = pairs.load();
    r.visibilityPairs = visibilityPairs.load();
    for (double e : r.error.values) r.maxError = std::max(r.maxError, e);
    return r;
}

}  // namespace ff
