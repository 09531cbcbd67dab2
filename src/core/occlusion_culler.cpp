// The culling test of core/occlusion_culler.h (moved here unchanged from mc/visibility.cpp).
#include "core/occlusion_culler.h"

#include <algorithm>
#include <vector>

namespace ff {

namespace {

double sceneSize(const Scene& scene) {
    double size = 0.0;
    for (const Patch& p : scene.patches) size = std::max(size, length(p.centroid) + p.radius);
    return size;
}

bool hasVertexInFront(const Patch& k, const Patch& plane, double margin) {
    for (const Vec3& v : k.vertices) {
        if (dot(plane.normal, v - plane.centroid) > margin) return true;
    }
    return false;
}

}  // namespace

OcclusionCuller::OcclusionCuller(const Scene& scene) : scene_(scene), tree_(scene), margin_(1e-9 * sceneSize(scene)) {}

namespace {

struct Plane {
    Vec3 normal;  // outward: the hull is on the side dot(normal, x) <= offset
    double offset;
};

// Supporting planes of the convex hull of two polygons through an edge of one and a vertex of the
// other (the side faces of the hull, in general position): planes with every vertex of both on one
// side. Each contains the hull, so a patch wholly outside one of them meets no segment between the two.
void addSupportingPlanes(const Patch& edges, const Patch& other, double margin, std::vector<Plane>& out) {
    const size_t m = edges.vertices.size();
    for (size_t e = 0; e < m; ++e) {
        const Vec3& a = edges.vertices[e];
        const Vec3 d = edges.vertices[(e + 1) % m] - a;
        for (const Vec3& v : other.vertices) {
            Vec3 n = cross(d, v - a);
            const double len = length(n);
            if (!(len > 0.0)) continue;
            n /= len;
            double lo = 0.0, hi = 0.0;
            for (const Patch* p : {&edges, &other}) {
                for (const Vec3& x : p->vertices) {
                    const double t = dot(n, x - a);
                    lo = std::min(lo, t);
                    hi = std::max(hi, t);
                }
            }
            if (hi <= margin)
                out.push_back({n, dot(n, a)});
            else if (lo >= -margin)
                out.push_back({-n, -dot(n, a)});
        }
    }
}

bool whollyOutside(const Patch& k, const Plane& plane, double margin) {
    for (const Vec3& v : k.vertices) {
        if (dot(plane.normal, v) - plane.offset < margin) return false;
    }
    return true;
}

}  // namespace

bool OcclusionCuller::mayBeOccluded(size_t i, size_t j) const {
    Box joint = tree_.patchBox(i);
    joint.extend(tree_.patchBox(j));
    const Patch& a = scene_.patches[i];
    const Patch& b = scene_.patches[j];
    std::vector<Plane> hull;
    bool hullBuilt = false;
    return tree_.anyOverlapping(joint, margin_, [&](size_t k) {
        if (k == i || k == j) return false;
        const Patch& c = scene_.patches[k];
        if (!hasVertexInFront(c, a, margin_) || !hasVertexInFront(c, b, margin_)) return false;
        if (!hullBuilt) {
            addSupportingPlanes(a, b, margin_, hull);
            addSupportingPlanes(b, a, margin_, hull);
            hullBuilt = true;
        }
        for (const Plane& plane : hull) {
            if (whollyOutside(c, plane, margin_)) return false;
        }
        return true;
    });
}

}  // namespace ff
