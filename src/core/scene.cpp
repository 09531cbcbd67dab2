#include "core/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/coincidence.h"
#include "core/error.h"
#include "core/polygon.h"
#include "core/validate.h"

namespace ff {

namespace {
// Non-planar polygons listed one by one in Scene::warnings; beyond, one line counts the rest.
constexpr size_t kListedWarnings = 10;
}  // namespace

SceneBuilder::SceneBuilder(std::string source) : source_(std::move(source)) {}

void SceneBuilder::fixOrigin(const Vec3& origin) {
    // Vertices added before were relative to the previous origin (0 unless fixed before): re-express
    // them, so every stored vertex is relative to the one origin.
    for (Vec3& v : vertices_) v += origin_ - origin;
    origin_ = origin;
    originFixed_ = true;
}

int SceneBuilder::surface(const std::string& name) {
    const auto found = surfaceIndex_.find(name);
    if (found != surfaceIndex_.end()) return found->second;
    const int index = static_cast<int>(surfaces_.size());
    surfaces_.push_back(name);
    surfaceIndex_.emplace(name, index);
    return index;
}

int SceneBuilder::addVertex(const Vec3& position, int line) {
    if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z)) {
        std::ostringstream s;
        s << "vertex has a non-finite coordinate (" << position.x << ", " << position.y << ", " << position.z
          << ")";
        throw InputError(source_, line, s.str());
    }
    vertices_.push_back(position);
    return static_cast<int>(vertices_.size() - 1);
}

void SceneBuilder::warn(int line, const std::string& message) {
    std::ostringstream s;
    s << source_;
    if (line > 0) s << ':' << line;
    s << ": " << message;
    warnings_.push_back(s.str());
}

void SceneBuilder::addPatch(const std::vector<int>& ids, int surface, int line, bool obstruction) {
    FF_CHECK(surface, >=, 0);
    FF_CHECK(static_cast<size_t>(surface), <, surfaces_.size());
    if (ids.size() < 3) {
        throw InputError(source_, line,
                         "face has " + std::to_string(ids.size()) +
                             (ids.size() == 1 ? " vertex" : " vertices") + "; at least 3 are needed");
    }
    for (const int id : ids) {
        if (id < 0 || static_cast<size_t>(id) >= vertices_.size()) {
            throw InputError(source_, line,
                             "vertex id " + std::to_string(id) + " is out of range (" +
                                 std::to_string(vertices_.size()) + " vertices defined so far)");
        }
    }
    faces_.push_back({ids, surface, line, obstruction});
}

void SceneBuilder::setBase(size_t sub, size_t base) {
    FF_CHECK(sub, <, faces_.size());
    FF_CHECK(base, <, faces_.size());
    FF_CHECK(sub, !=, base);
    faces_[sub].base = int(base);
}

Scene SceneBuilder::build() {
    if (faces_.empty()) throw InputError(source_, 0, "scene has no patches");

    Scene scene;
    scene.source = source_;
    scene.surfaces = surfaces_;
    scene.origin = origin_;
    scene.vertices = vertices_;
    if (!originFixed_) {
        // The centre of the bounding box of the vertices that faces use (an unused outlier in an OBJ
        // file should not move the origin away from the geometry).
        constexpr double inf = std::numeric_limits<double>::infinity();
        Vec3 lo{inf}, hi{-inf};
        for (const Face& face : faces_) {
            for (const int id : face.ids) {
                lo = glm::min(lo, vertices_[static_cast<size_t>(id)]);
                hi = glm::max(hi, vertices_[static_cast<size_t>(id)]);
            }
        }
        const Vec3 centre = 0.5 * (lo + hi);
        scene.origin = origin_ + centre;
        for (Vec3& v : scene.vertices) v -= centre;
    }

    scene.patches.reserve(faces_.size());
    size_t projected = 0;
    double worstRelative = 0.0;
    std::string worst;
    for (const Face& face : faces_) {
        Patch patch;
        patch.vertexIds = face.ids;
        patch.vertices.reserve(face.ids.size());
        for (const int id : face.ids) patch.vertices.push_back(scene.vertices[static_cast<size_t>(id)]);
        if (!strictPlanarity_) {
            // A warped polygon becomes its projection onto its best-fit plane. The moved vertices get
            // ids of their own, so a shared id still means a shared position (neighbours may now leave
            // a sliver between them of at most the distance reported).
            const Planarity p = measurePlanarity(patch.vertices);
            if (!p.planar() && length(areaVector(patch.vertices)) > 0.0) {
                patch.vertices = projectOntoBestFitPlane(patch.vertices);
                for (size_t k = 0; k < patch.vertices.size(); ++k) {
                    if (patch.vertices[k] == scene.vertices[static_cast<size_t>(patch.vertexIds[k])]) continue;
                    patch.vertexIds[k] = static_cast<int>(scene.vertices.size());
                    scene.vertices.push_back(patch.vertices[k]);
                }
                std::ostringstream m;
                m << "non-planar polygon: vertex " << p.vertex + 1 << " of " << patch.vertices.size() << " is "
                  << p.distance << " from its best-fit plane (" << p.distance / p.diameter
                  << " of the polygon's size " << p.diameter << "); projected onto that plane";
                if (projected < kListedWarnings) warn(face.line, m.str());
                if (p.distance / p.diameter > worstRelative) {
                    worstRelative = p.distance / p.diameter;
                    std::ostringstream w;
                    w << source_ << ':' << face.line << " (" << p.distance << " off plane)";
                    worst = w.str();
                }
                ++projected;
            }
        }
        validatePolygon(patch.vertices, source_, face.line);
        const Vec3 a = areaVector(patch.vertices);
        patch.area = length(a);
        patch.normal = a / patch.area;
        patch.centroid = polygonCentroid(patch.vertices);
        patch.radius = boundingRadius(patch.vertices, patch.centroid);
        patch.surface = face.surface;
        patch.line = face.line;
        patch.obstruction = face.obstruction;
        patch.base = face.base;
        scene.patches.push_back(std::move(patch));
    }
    scene.warnings = warnings_;
    if (projected > kListedWarnings)
        scene.warnings.push_back(source_ + ": " + std::to_string(projected) +
                                 " non-planar polygons projected onto their best-fit planes (the first " +
                                 std::to_string(kListedWarnings) + " listed above; the farthest off plane: " +
                                 worst + ")");
    resolveCoincidentGeometry(scene);
    return scene;
}

}  // namespace ff
