// The adaptive integrator's per-element shortcuts for obstructed pairs (docs/adaptive.md): the
// blockers in an element's own shaft, and the proofs that an element sees nothing of the target (one
// convex plate, or the convex plates of one plane together).
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "analytic/adaptive_internal.h"
#include "core/polygon.h"

namespace ff::adaptive_detail {

void activeBlockers(std::span<const Vec3> element, const ShadowPair& pair, std::span<const uint32_t> from, Scratch& s,
                    std::vector<uint32_t>& out) {
    if (from.empty()) return;
    const std::span<const Vec3> target(pair.target);
    const double margin = 1e3 * pair.lengthTolerance;
    s.hull.clear();
    addSupportingPlanes(element, target, margin, s.hull);
    addSupportingPlanes(target, element, margin, s.hull);
    for (uint32_t k : from) {
        const std::vector<Vec3>& v = pair.prepared[k].vertices;
        bool outside = false;
        for (const SupportPlane& plane : s.hull) {
            outside = true;
            for (const Vec3& w : v) {
                if (dot(plane.normal, w) - plane.offset <= margin) {
                    outside = false;
                    break;
                }
            }
            if (outside) break;
        }
        if (!outside) out.push_back(k);
    }
}

namespace {

// A plane (unit normal n through c) on which heights within `margin` count as 0.
struct SnappedPlane {
    Vec3 n, c;
    double margin;
    double height(const Vec3& x) const {
        const double d = dot(n, x - c);
        return std::abs(d) <= margin ? 0.0 : d;
    }
};

// The side (+1 or -1) of `plane` the element lies on with the target on the other, neither wholly on
// the plane (touching it is allowed): then every segment between them meets the plane. 0 otherwise.
double sideApart(const SnappedPlane& plane, std::span<const Vec3> element, std::span<const Vec3> target) {
    double sign = 0.0;
    for (const Vec3& x : element)
        if (const double d = plane.height(x); d != 0.0) {
            sign = d > 0.0 ? 1.0 : -1.0;
            break;
        }
    if (sign == 0.0) return 0.0;
    bool apart = true, targetOff = false;
    for (const Vec3& x : element) apart = apart && sign * plane.height(x) >= 0.0;
    for (const Vec3& y : target) {
        const double d = sign * plane.height(y);
        apart = apart && d <= 0.0;
        targetOff = targetOff || d < 0.0;
    }
    return apart && targetOff ? sign : 0.0;
}

}  // namespace

bool plateHides(const Patch& b, std::span<const Vec3> element, std::span<const Vec3> target, double margin) {
    const Vec3 nb = b.normal, cb = b.centroid;
    // Heights over b's plane within the margin count as 0 (on it): a floor and the neighbour's
    // ceiling touch the wall between them at its foot and its top edge, which must not stop the
    // proof, or such pairs refine to kUnprovenHiddenDepth.
    const SnappedPlane plane{nb, cb, margin};
    if (sideApart(plane, element, target) == 0.0) return false;
    // Every crossing within b, to the margin (b counter-clockwise about its normal). The segments
    // meet the plane in the convex hull of the vertex-to-vertex crossings (a vertex on the plane is
    // its own crossing; a segment between two such lies in it, within b if both ends are).
    const std::vector<Vec3>& w = b.vertices;
    const size_t m = w.size();
    auto within = [&](const Vec3& c) {
        for (size_t q = 0; q < m; ++q) {
            const Vec3 edge = w[(q + 1) % m] - w[q];
            if (dot(cross(edge, c - w[q]), nb) < -margin * length(edge)) return false;
        }
        return true;
    };
    for (const Vec3& x : element) {
        const double dx = plane.height(x);
        for (const Vec3& y : target) {
            const double dy = plane.height(y);
            const bool inside = dx == 0.0 || dy == 0.0 ? (dx != 0.0 || within(x)) && (dy != 0.0 || within(y))
                                                       : within(x + (dx / (dx - dy)) * (y - x));
            if (!inside) return false;
        }
    }
    return true;
}

bool hiddenByOne(std::span<const Vec3> element, const ShadowPair& pair, std::span<const uint32_t> active) {
    const double margin = 1e3 * pair.lengthTolerance;
    for (uint32_t k : active) {
        const ShadowPair::Prepared& prep = pair.prepared[k];
        if (prep.convex && plateHides(*prep.patch, element, pair.target, margin)) return true;
    }
    return false;
}

namespace {

using Point2 = std::array<double, 2>;

double area2(std::span<const Point2> p) {
    double a = 0.0;
    for (size_t k = 0; k < p.size(); ++k) a += p[k][0] * p[(k + 1) % p.size()][1] - p[(k + 1) % p.size()][0] * p[k][1];
    return 0.5 * a;
}

// Appends to `out` the part of convex `poly` with a·p + c >= 0 (a the half-plane's inward normal).
void clipHalfPlane(std::span<const Point2> poly, const Point2& a, double c, std::vector<Point2>& out) {
    for (size_t k = 0; k < poly.size(); ++k) {
        const Point2& p = poly[k];
        const Point2& q = poly[(k + 1) % poly.size()];
        const double dp = a[0] * p[0] + a[1] * p[1] + c, dq = a[0] * q[0] + a[1] * q[1] + c;
        if (dp >= 0.0) out.push_back(p);
        if ((dp < 0.0) != (dq < 0.0)) {
            const double t = dp / (dp - dq);
            out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
        }
    }
}

using Pieces2 = PiecePool<Point2>;  // the section's pieces left

}  // namespace

bool platesHide(std::span<const Vec3> element, std::span<const Vec3> target, std::span<const Patch* const> plates,
                double margin) {
    if (plates.size() < 2) return false;  // one plate: plateHides's case
    double plateArea = 0.0;
    for (const Patch* b : plates) plateArea += b->area;
    const Patch& first = *plates.front();
    const Vec3 nb = first.normal, cb = first.centroid;
    // Heights within the margin count as on the plane, as in hiddenByOne.
    const SnappedPlane snapped{nb, cb, margin};
    if (sideApart(snapped, element, target) == 0.0) return false;
    // The crossings in the plane's coordinates (e1, e2; e1 × e2 = nb).
    const Vec3 e1 = normalize(std::abs(nb.x) < 0.9 ? cross(nb, Vec3{1, 0, 0}) : cross(nb, Vec3{0, 1, 0}));
    const Vec3 e2 = cross(nb, e1);
    auto at = [&](const Vec3& p) { return Point2{dot(p - cb, e1), dot(p - cb, e2)}; };
    // Scratch reused from call to call (an element of a sawtooth roof tries a dozen planes).
    thread_local std::vector<Point2> crossings, hull, b, current, out;
    thread_local Pieces2 left, next;
    crossings.clear();
    for (const Vec3& x : element) {
        const double dx = snapped.height(x);
        for (const Vec3& y : target) {
            const double dy = snapped.height(y);
            if (dx == 0.0) crossings.push_back(at(x));
            if (dy == 0.0) crossings.push_back(at(y));
            if (dx != 0.0 && dy != 0.0) crossings.push_back(at(x + (dx / (dx - dy)) * (y - x)));
        }
    }
    convexHull2D(crossings, hull);
    // A section without area (o and q in one plane across this one) is left to the other proofs,
    // and so is one larger than the plates together.
    if (hull.size() < 3 || std::abs(area2(hull)) > plateArea + margin * margin) return false;
    left.clear();
    left.add(hull);
    // Take each blocker away from what is left: the parts outside each of its edges stay, edge by
    // edge (convex pieces), the part inside all of them goes. Slivers under the margin go too.
    for (const Patch* plate : plates) {
        b.clear();
        for (const Vec3& v : plate->vertices) b.push_back(at(v));
        if (area2(b) < 0.0) std::reverse(b.begin(), b.end());
        Point2 lo = b[0], hi = b[0];
        for (const Point2& w : b) lo = {std::min(lo[0], w[0]), std::min(lo[1], w[1])}, hi = {std::max(hi[0], w[0]), std::max(hi[1], w[1])};
        next.clear();
        for (size_t k = 0; k < left.size(); ++k) {
            const std::span<const Point2> piece = left.piece(k);
            // A piece beside the plate's box stays as it is.
            bool beside = false;
            for (size_t a = 0; a < 2 && !beside; ++a) {
                double pl = piece[0][a], ph = pl;
                for (const Point2& w : piece) pl = std::min(pl, w[a]), ph = std::max(ph, w[a]);
                beside = ph < lo[a] - margin || pl > hi[a] + margin;
            }
            if (beside) {
                next.add(piece);
                continue;
            }
            current.assign(piece.begin(), piece.end());
            for (size_t e = 0; e < b.size() && current.size() >= 3; ++e) {
                const Point2& p = b[e];
                const Point2& q = b[(e + 1) % b.size()];
                const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
                if (!(len > 0.0)) continue;
                // Inward normal of edge p -> q (counter-clockwise: to its left), widened by the margin.
                const Point2 a{-(q[1] - p[1]) / len, (q[0] - p[0]) / len};
                const double c = -(a[0] * p[0] + a[1] * p[1]);
                out.clear();
                clipHalfPlane(current, {-a[0], -a[1]}, -c - margin, out);
                if (out.size() >= 3 && std::abs(area2(out)) > margin * margin) next.add(out);
                out.clear();
                clipHalfPlane(current, a, c + margin, out);
                std::swap(current, out);
            }
        }
        std::swap(left, next);
        if (left.size() == 0) break;
    }
    // What is left is thinner than the margin everywhere it is not empty.
    for (size_t k = 0; k < left.size(); ++k) {
        const std::span<const Point2> piece = left.piece(k);
        double perimeter = 0.0;
        for (size_t j = 0; j < piece.size(); ++j) {
            const Point2& n = piece[(j + 1) % piece.size()];
            perimeter += std::hypot(n[0] - piece[j][0], n[1] - piece[j][1]);
        }
        if (std::abs(area2(piece)) > margin * perimeter) return false;
    }
    return true;
}

bool hiddenByCoplanar(std::span<const Vec3> element, const ShadowPair& pair, std::span<const uint32_t> active) {
    // A plate outside the element's shaft meets none of its segments: only the active ones can cover
    // (active is ascending, as pair.all and every list filtered from it).
    thread_local std::vector<const Patch*> plates;
    for (const std::vector<uint32_t>& plane : pair.planes) {
        plates.clear();
        for (uint32_t k : plane)
            if (std::binary_search(active.begin(), active.end(), k)) plates.push_back(pair.prepared[k].patch);
        if (platesHide(element, pair.target, plates, 1e3 * pair.lengthTolerance)) return true;
    }
    return false;
}

}  // namespace ff::adaptive_detail
