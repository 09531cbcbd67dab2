#include "core/message_number.h"
#include "render/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/polygon.h"

namespace ff {
namespace {

// Pieces smaller than this fraction of their patch are slivers of a cut along an existing edge.
constexpr double kSliverArea = 1e-10;

// Adds vertices to the builder, one id per position (positions closer than the quantum are one).
class VertexWelder {
public:
    VertexWelder(SceneBuilder& builder, double quantum) : builder_(builder), quantum_(quantum) {}
    int id(const Vec3& p) {
        const std::array<long long, 3> key{std::llround(p.x / quantum_), std::llround(p.y / quantum_),
                                           std::llround(p.z / quantum_)};
        const auto [at, inserted] = ids_.try_emplace(key, 0);
        if (inserted) at->second = builder_.addVertex(p);
        return at->second;
    }

private:
    SceneBuilder& builder_;
    double quantum_;
    std::map<std::array<long long, 3>, int> ids_;
};

// The polygon without repeated vertices and without vertices in the middle of a straight side (what
// clipping leaves where a cut passes through a corner or along an edge).
std::vector<Vec3> cleaned(std::vector<Vec3> polygon, double tolerance) {
    bool changed = true;
    while (changed && polygon.size() >= 3) {
        changed = false;
        for (size_t k = 0; k < polygon.size(); ++k) {
            const Vec3& a = polygon[(k + polygon.size() - 1) % polygon.size()];
            const Vec3& b = polygon[k];
            const Vec3& c = polygon[(k + 1) % polygon.size()];
            const bool repeated = length(b - a) <= tolerance;
            // b within the tolerance of the line a-c, between a and c.
            const bool straight = length(cross(b - a, c - a)) <= tolerance * length(c - a) && dot(b - a, c - b) > 0.0;
            if (repeated || straight) {
                polygon.erase(polygon.begin() + std::ptrdiff_t(k));
                changed = true;
                break;
            }
        }
    }
    return polygon;
}

struct Piece {
    std::vector<Vec3> polygon;
    int surface;
};

// The pieces of `polygon` inside and outside the cutout (scene-relative corner), or the polygon whole
// where the cutout is not in its plane or misses it.
std::vector<Piece> cut(const Patch& patch, std::vector<Vec3> polygon, const SurfaceCutout& c, const Vec3& corner,
                       int inside) {
    const Vec3 n = cross(c.edgeU, c.edgeV);
    const double extent = patch.radius + length(c.edgeU) + length(c.edgeV);
    const double tolerance = 1e-9 * extent;
    if (length(n) == 0.0 || std::abs(dot(patch.normal, n / length(n))) < 1.0 - 1e-9 ||
        std::abs(dot(patch.normal, corner - patch.vertices[0])) > tolerance)
        return {{std::move(polygon), patch.surface}};
    // In-plane normals of the rectangle's four sides, pointing inwards.
    Vec3 acrossU = cross(n, c.edgeU), acrossV = cross(n, c.edgeV);
    if (dot(acrossU, c.edgeV) < 0.0) acrossU = -acrossU;
    if (dot(acrossV, c.edgeU) < 0.0) acrossV = -acrossV;
    acrossU /= length(acrossU);
    acrossV /= length(acrossV);
    const std::array<std::pair<Vec3, Vec3>, 4> sides{
        {{corner, acrossU}, {corner + c.edgeV, -acrossU}, {corner, acrossV}, {corner + c.edgeU, -acrossV}}};
    // polygon minus the rectangle is the union of (inside sides 0..k-1) ∩ (outside side k).
    std::vector<Piece> pieces;
    std::vector<Vec3> rest = std::move(polygon);
    for (const auto& [point, normal] : sides) {
        if (rest.empty()) break;
        std::vector<Vec3> outside = clipToHalfSpace(rest, point, -normal, tolerance);
        if (!outside.empty()) pieces.push_back({std::move(outside), patch.surface});
        rest = clipToHalfSpace(rest, point, normal, tolerance);
    }
    if (!rest.empty()) pieces.push_back({std::move(rest), inside});
    return pieces;
}

bool convexQuad(std::span<const Vec3> q, const Vec3& normal) {
    if (q.size() != 4) return false;
    for (size_t k = 0; k < 4; ++k)
        if (dot(cross(q[(k + 1) % 4] - q[k], q[(k + 2) % 4] - q[(k + 1) % 4]), normal) <= 0.0) return false;
    return true;
}

int divisions(double length, double patchSize) {
    if (patchSize <= 0.0) return 1;
    return std::max(1, int(std::ceil(length / patchSize - 1e-9)));
}

// Splits one piece into sub-polygons with edges at most patchSize, calling emit(polygon) for each.
template <class Emit>
void split(const std::vector<Vec3>& p, const Vec3& normal, double patchSize, Emit&& emit) {
    if (convexQuad(p, normal)) {
        const int nu = divisions(std::max(length(p[1] - p[0]), length(p[2] - p[3])), patchSize);
        const int nv = divisions(std::max(length(p[3] - p[0]), length(p[2] - p[1])), patchSize);
        const auto at = [&](int a, int b) {
            const double s = double(a) / nu, t = double(b) / nv;
            return (1 - s) * (1 - t) * p[0] + s * (1 - t) * p[1] + s * t * p[2] + (1 - s) * t * p[3];
        };
        for (int b = 0; b < nv; ++b)
            for (int a = 0; a < nu; ++a)
                emit(std::vector<Vec3>{at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)});
        return;
    }
    for (const std::array<int, 3>& t : triangulatePolygon(p, normal)) {
        const Vec3 &a = p[size_t(t[0])], &b = p[size_t(t[1])], &c = p[size_t(t[2])];
        const int n = divisions(std::max({length(b - a), length(c - b), length(a - c)}), patchSize);
        const auto at = [&](int i, int j) { return a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a); };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i + j < n; ++i) {
                emit(std::vector<Vec3>{at(i, j), at(i + 1, j), at(i, j + 1)});
                if (i + j + 1 < n) emit(std::vector<Vec3>{at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
            }
    }
}

double sceneExtent(const Scene& scene) {
    Vec3 lo = scene.vertices.empty() ? Vec3{0.0} : scene.vertices[0], hi = lo;
    for (const Vec3& v : scene.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    return std::max(length(hi - lo), 1e-300);
}

}  // namespace

Scene refineScene(const Scene& scene, double patchSize, const std::vector<SurfaceCutout>& cutouts) {
    SceneBuilder builder(scene.source);
    builder.fixOrigin(scene.origin);
    for (const std::string& name : scene.surfaces) builder.surface(name);
    std::vector<int> cutoutSurface, cutFrom;
    for (const SurfaceCutout& c : cutouts) {
        const auto from = std::find(scene.surfaces.begin(), scene.surfaces.end(), c.surface);
        FF_CHECK(from != scene.surfaces.end(), ==, true);
        cutFrom.push_back(int(from - scene.surfaces.begin()));
        cutoutSurface.push_back(builder.surface(c.name));
    }
    VertexWelder welder(builder, 1e-9 * sceneExtent(scene));
    const auto add = [&](std::span<const Vec3> polygon, int surface, int line, bool obstruction) {
        if (builder.patchCount() >= kMaxRefinedPatches)
            throw InputError::ofParameter(
                "patch size", "splitting " + scene.source + "'s patches to at most " + messageNumber(patchSize) +
                                  " makes more than " + std::to_string(kMaxRefinedPatches) +
                                  " patches (a dense matrix of 3.2 GB): choose a larger patch size");
        std::vector<int> ids;
        for (const Vec3& v : polygon) ids.push_back(welder.id(v));
        builder.addPatch(ids, surface, line, obstruction);
    };
    std::vector<int> newIndex(scene.patches.size(), -1);
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& patch = scene.patches[i];
        if (patch.obstruction || patch.base >= 0 || !patch.subsurfaces.empty() || !patch.twins.empty()) {
            newIndex[i] = int(builder.patchCount());
            add(patch.vertices, patch.surface, patch.line, patch.obstruction);
            continue;
        }
        std::vector<Piece> pieces{{patch.vertices, patch.surface}};
        for (size_t c = 0; c < cutouts.size(); ++c) {
            if (patch.surface != cutFrom[c]) continue;
            std::vector<Piece> next;
            for (Piece& piece : pieces) {
                if (piece.surface != patch.surface) {
                    next.push_back(std::move(piece));
                    continue;
                }
                for (Piece& part : cut(patch, std::move(piece.polygon), cutouts[c], cutouts[c].corner - scene.origin,
                                       cutoutSurface[c]))
                    next.push_back(std::move(part));
            }
            pieces = std::move(next);
        }
        const double tolerance = 1e-9 * 2.0 * patch.radius;
        for (Piece& piece : pieces) {
            const std::vector<Vec3> polygon = cleaned(std::move(piece.polygon), tolerance);
            if (polygon.size() < 3 || length(areaVector(polygon)) <= kSliverArea * patch.area) continue;
            split(polygon, patch.normal, patchSize,
                  [&](const std::vector<Vec3>& part) { add(part, piece.surface, patch.line, false); });
        }
    }
    for (size_t i = 0; i < scene.patches.size(); ++i)
        if (scene.patches[i].base >= 0)
            builder.setBase(size_t(newIndex[i]), size_t(newIndex[size_t(scene.patches[i].base)]));
    Scene refined = builder.build();
    refined.warnings = scene.warnings;
    return refined;
}

}  // namespace ff
