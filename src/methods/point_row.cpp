#include "methods/point_row.h"

#include <algorithm>
#include <cmath>

#include "analytic/point_polygon.h"
#include "core/error.h"
#ifdef FF_WITH_EMBREE
#include "rays/ray_scene.h"
#endif

namespace ff {

namespace {

[[maybe_unused]] void addWarnings(const nlohmann::json& report, std::vector<std::string>& out) {
    if (!report.contains("warnings")) return;
    for (const auto& w : report["warnings"]) out.push_back(w.get<std::string>());
}

}  // namespace

const std::vector<std::string>& pointMethods() {
    static const std::vector<std::string> all{"exact", "quadrature", "hemicube", "plane", "montecarlo"};
    return all;
}

Vec3 unitNormal(const Vec3& normal) {
    const double len = length(normal);
    if (!(len > 0.0)) throw InputError::ofParameter("normal", "the normal must not be the zero vector");
    Vec3 n = normal;
    n /= len;
    return n;
}

void checkPointSpec(const MethodSpec& spec) {
    const auto& all = pointMethods();
    if (std::find(all.begin(), all.end(), spec.method) == all.end()) {
        std::string list;
        for (const std::string& name : all) list += (list.empty() ? "" : ",") + name;
        throw InputError::ofParameter("method", spec.method + " not in {" + list + "}");
    }
    checkMethodSpec(spec);
}

PointRow computePointRow(const Scene& scene, const Vec3& at, const Vec3& normal, const MethodSpec& spec) {
    checkPointSpec(spec);
    const std::string& m = spec.method;
    const Vec3 p = at - scene.origin;
    PointRow out;
    out.f.reserve(scene.patches.size());
    if (m == "montecarlo") {
#ifdef FF_WITH_EMBREE
        out.f.assign(scene.patches.size(), 0.0);
        const RayScene rays(scene);
        MalleyRowEstimator estimator(rays, malleyOptions(spec));
        estimator.addRow(p, normal, out.f);
        for (double v : estimator.lastVariance()) out.sigma.push_back(std::sqrt(v));
        addWarnings(estimator.report(), out.warnings);
#else
        makeMethod(spec);  // throws: this build has no Embree
#endif
    } else if (isProjectionMethod(m)) {
#ifdef FF_WITH_GL
        out.f.assign(scene.patches.size(), 0.0);
        ProjectionRowEstimator estimator(scene, projectionOptions(spec));
        estimator.addRow(p, normal, out.f);
        addWarnings(estimator.report(), out.warnings);
#else
        makeMethod(spec);  // throws: this build has no GL
#endif
    } else {
        for (const Patch& patch : scene.patches) {
            out.f.push_back(m == "exact" ? pointToPolygonFormFactor(p, normal, patch.vertices, patch.normal)
                                         : pointToPolygonQuadrature(p, normal, patch.vertices, patch.normal, spec.order));
        }
    }
    return out;
}

}  // namespace ff
