#include "cli/cli_support.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "analytic/pair_matrix.h"
#include "cli/commands.h"
#include "core/coincidence.h"
#include "methods/point_row.h"

namespace ff::cli {

Vec3 parseVector(const std::string& text, const std::string& option) {
    std::vector<double> v;
    std::stringstream s(text);
    std::string item;
    while (std::getline(s, item, ',')) {
        try {
            size_t used = 0;
            const double x = std::stod(item, &used);
            while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
            if (used != item.size()) throw std::invalid_argument(item);
            v.push_back(x);
        } catch (const std::exception&) {
            throw InputError(option, 0, "expected X,Y,Z with three numbers, got '" + text + "'");
        }
    }
    if (v.size() != 3) throw InputError(option, 0, "expected X,Y,Z with three numbers, got '" + text + "'");
    for (double x : v) {
        if (!std::isfinite(x)) throw InputError(option, 0, "coordinates must be finite, got '" + text + "'");
    }
    return {v[0], v[1], v[2]};
}

std::string chooseExactFactors(ComputeArgs& m, const Scene& scene, double tolerance) {
    if (!sceneMayOcclude(scene)) {
        m.method = "exact";
        return "no patch can hide another, so exact";
    }
    m.method = "adaptive";
    if (!m.toleranceGiven) m.tolerance = tolerance;
    char text[32];
    std::snprintf(text, sizeof text, "%g", m.tolerance);
    return std::string("patches may hide one another, so adaptive at tolerance ") + text + " (exact ignores visibility)";
}

// What the reader changed or dropped, and what coincident geometry it found, on stderr.
void printReaderWarnings(const Scene& scene) {
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

std::string coincidenceLine(const Scene& scene) {
    const CoincidenceSummary& c = scene.coincidence;
    std::string s = std::to_string(c.twinPairs) + " back-to-back twin pairs, " + std::to_string(c.subsurfaces) +
                    " subsurfaces (bases given as their net parts)";
    if (c.partialOverlaps > 0) s += ", " + std::to_string(c.partialOverlaps) + " partial overlaps (see warnings)";
    return s;
}

MethodSpec methodSpec(const std::string& method, const ProjectionArgs& projection, const RayArgs& rays) {
    MethodSpec s;
    s.method = method;
    s.resolution = projection.resolution;
    s.backend = projection.backend;
    s.planeExtent = projection.planeExtent;
    s.delta = projection.delta;
    s.rays = rays.rays;
    s.seed = rays.seed;
    s.sampling = rays.sampling;
    s.visibilitySamples = rays.visibilitySamples;
    return s;
}

#ifdef FF_WITH_GL
ProjectionOptions projectionOptions(const std::string& method, const ProjectionArgs& a) {
    return ff::projectionOptions(methodSpec(method, a, RayArgs{}));
}
#endif

void noGl(const std::string& method) {
#ifdef FF_LIGHT_BUILD
    throw NeedsFullBuild{"the GL rasterizers"};
#endif
    throw InputError("--method", 0, "this formfactor was built without the GL rasterizers, so --method " + method +
                                        " is not available (install the GL headers: scripts/setup.sh)");
}

void noExr(const std::string& what) {
#ifdef FF_LIGHT_BUILD
    throw NeedsFullBuild{"OpenEXR"};
#endif
    throw InputError(what, 0, "this formfactor was built without OpenEXR, so item-buffer dumps are not available "
                              "(install libopenexr-dev: scripts/setup.sh)");
}

PointReceiver parsePointReceiver(const std::string& at, const std::string& normal) {
    const Vec3 point = parseVector(at, "--at");
    return {point, unitNormal(parseVector(normal, "--normal"))};
}

void noEmbree(const std::string& method) {
#ifdef FF_LIGHT_BUILD
    throw NeedsFullBuild{"Embree"};
#endif
    throw InputError("--method", 0, "this formfactor was built without Embree, so --method " + method +
                                        " is not available (install libembree-dev: scripts/setup.sh)");
}

// --error-output: only the ray-cast methods state an error per entry; the path is checked before the work.
void checkErrorOutput(const std::string& method, const RayArgs& a) {
    if (a.errorOutput.empty()) return;
    if (!statesErrors(method))
        throw InputError("--error-output", 0,
                         "only --method montecarlo, contour+visibility and adaptive state an error per entry; "
                         "--method " + method + " has none to write");
}

}  // namespace ff::cli
