// CPU reference item buffer: brute-force ray casting through pixel centres (an "ideal" rasterizer
// with exact pixel-centre coverage and exact depth, cf. the sample rule of GL rasterization). Planar
// polygons, convex or concave: the ray meets the patch's plane, and the point is tested against the
// polygon projected onto the coordinate plane most nearly parallel to it (even-odd crossings).
#include "raster/cpu_reference.h"

#include <algorithm>
#include <cmath>
#include <glm/vec2.hpp>
#include <limits>

#include "core/error.h"

namespace ff {
namespace {

using Vec2 = glm::dvec2;

struct PreparedPatch {
    Vec3 normal;
    Vec3 anchor;                // a vertex, relative to the scene origin
    int dropAxis = 2;           // the coordinate dropped for the 2D test
    std::vector<Vec2> polygon;  // projected vertices
    double tolerance = 0.0;     // points this close to an edge (projected, scene units) count as inside
};

Vec2 project(const Vec3& p, int dropAxis) {
    switch (dropAxis) {
        case 0:
            return {p.y, p.z};
        case 1:
            return {p.z, p.x};
        default:
            return {p.x, p.y};
    }
}

PreparedPatch prepare(const Patch& patch) {
    PreparedPatch p;
    p.normal = patch.normal;
    p.anchor = patch.vertices.front();
    const Vec3 a = glm::abs(patch.normal);
    p.dropAxis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
    for (const Vec3& v : patch.vertices) p.polygon.push_back(project(v, p.dropAxis));
    // Boundary-inclusive by 1e-12 of the patch size: a ray through a shared edge or corner then hits at
    // least one of the patches despite the rounding of the hit point (~1e-16 relative), so a closed
    // enclosure renders without holes. Overlaps this thin are settled by depth.
    p.tolerance = 1e-12 * patch.radius;
    return p;
}

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

bool insidePolygon(const PreparedPatch& patch, const Vec2& q) {
    const std::vector<Vec2>& poly = patch.polygon;
    bool inside = false;
    for (size_t k = 0, prev = poly.size() - 1; k < poly.size(); prev = k++) {
        const Vec2& a = poly[prev];
        const Vec2& b = poly[k];
        if (distanceToSegment(q, a, b) <= patch.tolerance) return true;
        if ((a.y > q.y) != (b.y > q.y)) {
            const double x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (q.x < x) inside = !inside;
        }
    }
    return inside;
}

}  // namespace

std::vector<uint32_t> renderItemBufferCpu(const Scene& scene, const Vec3& point, const Vec3& normal,
                                          const ItemBufferLayout& layout, int skipPatch) {
    FF_CHECK(std::abs(length(normal) - 1.0), <=, 1e-9);
    FF_CHECK(scene.patches.size(), <, static_cast<size_t>(kBackFace));
    Vec3 u, v;
    tangentFrame(normal, u, v);

    std::vector<PreparedPatch> patches;
    patches.reserve(scene.patches.size());
    for (const Patch& p : scene.patches) patches.push_back(prepare(p));

    std::vector<uint32_t> ids(static_cast<size_t>(layout.width) * static_cast<size_t>(layout.height), kNoPatch);
    for (const FaceRect& face : layout.faces) {
        for (int j = 0; j < face.height; ++j) {
            const double t = faceT(face, j + 0.5);
            for (int i = 0; i < face.width; ++i) {
                const double s = faceS(face, i + 0.5);
                const Vec3 local = face.forward + s * face.right + t * face.up;
                const Vec3 dir = local.x * u + local.y * v + local.z * normal;

                double nearest = std::numeric_limits<double>::infinity();
                uint32_t id = kNoPatch;
                for (size_t k = 0; k < patches.size(); ++k) {
                    if (static_cast<int>(k) == skipPatch) continue;
                    const PreparedPatch& patch = patches[k];
                    const double facing = dot(dir, patch.normal);
                    if (facing == 0.0) continue;  // edge-on: the ray never meets the plane's area
                    const double lambda = dot(patch.anchor - point, patch.normal) / facing;
                    if (!(lambda > 0.0) || lambda >= nearest) continue;
                    const Vec3 hit = point + lambda * dir;
                    if (!insidePolygon(patch, project(hit, patch.dropAxis))) continue;
                    nearest = lambda;
                    id = facing < 0.0 ? static_cast<uint32_t>(k) : kBackFace;
                }
                ids[static_cast<size_t>(face.y0 + j) * static_cast<size_t>(layout.width) +
                    static_cast<size_t>(face.x0 + i)] = id;
            }
        }
    }
    return ids;
}

}  // namespace ff
