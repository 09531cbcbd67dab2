#include "io/polygon_scene.h"

#include <array>
#include <cmath>
#include <map>

#include "core/error.h"

namespace ff {

Scene polygonScene(const std::vector<std::vector<Vec3>>& polygons, const std::vector<std::string>& surfaces,
                   const ReadOptions& options, const std::string& source) {
    if (polygons.empty()) throw InputError(source, 0, "no polygons: a scene needs at least one patch");
    if (!surfaces.empty() && surfaces.size() != polygons.size()) {
        throw InputError(source, 0,
                         std::to_string(surfaces.size()) + " surface labels for " + std::to_string(polygons.size()) +
                             " polygons: give one label per polygon, or none");
    }
    SceneBuilder builder(source);
    builder.setStrictPlanarity(options.strictPlanarity);
    std::map<std::array<double, 3>, int> ids;  // exact positions: equal coordinates are one vertex
    for (size_t k = 0; k < polygons.size(); ++k) {
        const int line = int(k + 1);
        std::vector<int> face;
        face.reserve(polygons[k].size());
        for (const Vec3& v : polygons[k]) {
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
                builder.addVertex(v, line);  // throws, naming the polygon (NaN has no place in the map's order)
            }
            const std::array<double, 3> key{v.x, v.y, v.z};
            const auto found = ids.find(key);
            if (found != ids.end()) {
                face.push_back(found->second);
            } else {
                const int id = builder.addVertex(v, line);
                ids.emplace(key, id);
                face.push_back(id);
            }
        }
        builder.addPatch(face, builder.surface(surfaces.empty() ? "default" : surfaces[k]), line);
    }
    return builder.build();
}

}  // namespace ff
