#include "core/occlusion_culler.h"

#include <algorithm>

#include "core/polygon.h"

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

bool whollyOutside(const Patch& k, const SupportPlane& plane, double margin) {
    for (const Vec3& v : k.vertices) {
        if (dot(plane.normal, v) - plane.offset < margin) return false;
    }
    return true;
}

// Patches that can block anything: those with a scene vertex strictly behind their plane. A patch with
// the whole scene on or in front of its plane (a wall of a room) meets a segment between two scene
// points only if the segment lies in its plane, which hides nothing of positive measure.
std::vector<uint32_t> possibleBlockers(const Scene& scene, double margin) {
    std::vector<uint32_t> out;
    for (size_t k = 0; k < scene.patches.size(); ++k) {
        const Patch& p = scene.patches[k];
        for (const Vec3& v : scene.vertices) {
            if (dot(p.normal, v - p.centroid) < -margin) {
                out.push_back(uint32_t(k));
                break;
            }
        }
    }
    return out;
}

}  // namespace

OcclusionCuller::OcclusionCuller(const Scene& scene)
    : scene_(scene),
      margin_(1e-9 * sceneSize(scene)),
      blockers_(possibleBlockers(scene, margin_)),
      tree_(scene, &blockers_) {}

template <class Visit>
bool OcclusionCuller::forEachCandidate(size_t i, size_t j, Visit&& visit) const {
    Box joint = tree_.patchBox(i);
    joint.extend(tree_.patchBox(j));
    const Patch& a = scene_.patches[i];
    const Patch& b = scene_.patches[j];
    std::vector<SupportPlane> hull;
    bool hullBuilt = false;
    return tree_.anyOverlapping(joint, margin_, [&](size_t k) {
        if (k == i || k == j) return false;
        const Patch& c = scene_.patches[k];
        if (!hasVertexInFront(c, a, margin_) || !hasVertexInFront(c, b, margin_)) return false;
        if (!hullBuilt) {
            addSupportingPlanes(a.vertices, b.vertices, margin_, hull);
            addSupportingPlanes(b.vertices, a.vertices, margin_, hull);
            hullBuilt = true;
        }
        for (const SupportPlane& plane : hull) {
            if (whollyOutside(c, plane, margin_)) return false;
        }
        return visit(k);
    });
}

bool OcclusionCuller::mayBeOccluded(size_t i, size_t j) const {
    return forEachCandidate(i, j, [](size_t) { return true; });
}

void OcclusionCuller::candidateBlockers(size_t i, size_t j, std::vector<uint32_t>& out) const {
    out.clear();
    forEachCandidate(i, j, [&](size_t k) {
        out.push_back(uint32_t(k));
        return false;
    });
    std::sort(out.begin(), out.end());
}

}  // namespace ff
