#include "cli/cli_support.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "analytic/pair_matrix.h"
#include "cli/commands.h"
#include "core/coincidence.h"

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

nlohmann::json sceneJson(const Scene& scene) {
    double area = 0.0;
    for (const Patch& p : scene.patches) area += p.area;
    return {{"source", scene.source},
            {"patches", scene.patches.size()},
            {"surfaces", scene.surfaces},
            {"origin", {scene.origin.x, scene.origin.y, scene.origin.z}},
            {"total_area", area}};
}

// A library error about a value names its meaning; the message names the flag that set it.
std::string withFlag(const InputError& e) {
    static const std::pair<const char*, const char*> kFlags[] = {
        {"tolerance", "--tolerance"},       {"resolution", "--resolution"},   {"plane half-width", "--plane-extent"},
        {"GL backend", "--backend"},        {"receiver rule", "--receivers"}, {"dump directory", "--dump-item-buffers"},
        {"suite", "--suite"},               {"output directory", "--output"}, {"method", "--method"},
        {"ambient temperature", "--ambient"}, {"patch size", "--patch-size"},  {"camera", "--camera"},
        {"field of view", "--fov"},         {"image size", "--width/--height"}, {"lights", "--lights"}};
    if (e.parameter().empty()) return e.what();
    for (const auto& [meaning, flag] : kFlags)
        if (e.parameter() == meaning) return std::string(flag) + ": " + e.message();
    return e.what();
}

// What the reader changed or dropped, and what coincident geometry it found, on stderr.
void printReaderWarnings(const Scene& scene) {
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

// What core/coincidence.h found and did, for the report.
nlohmann::json coincidenceJson(const Scene& scene) {
    const CoincidenceSummary& c = scene.coincidence;
    return {{"twin_pairs", c.twinPairs},
            {"subsurfaces", c.subsurfaces},
            {"explicit_bases", c.explicitBases},
            {"duplicates", c.duplicates},
            {"partial_overlaps", c.partialOverlaps},
            {"meaning",
             "twins (coplanar, facing opposite ways, overlapping) are one opaque sheet, each face exchanging with its "
             "own side; a subsurface (coplanar, same facing, inside its base) replaces its base where they overlap: "
             "the base's row and column are its net part's, and its area the net area"}};
}

std::string coincidenceLine(const Scene& scene) {
    const CoincidenceSummary& c = scene.coincidence;
    std::string s = std::to_string(c.twinPairs) + " back-to-back twin pairs, " + std::to_string(c.subsurfaces) +
                    " subsurfaces (bases given as their net parts)";
    if (c.partialOverlaps > 0) s += ", " + std::to_string(c.partialOverlaps) + " partial overlaps (see warnings)";
    return s;
}



#ifdef FF_WITH_GL
ProjectionOptions projectionOptions(const std::string& method, const ProjectionArgs& a) {
    ProjectionOptions o;
    o.method = method == "plane" ? ProjectionMethod::Plane : ProjectionMethod::Hemicube;
    o.resolution = a.resolution;
    o.planeHalfWidth = a.planeExtent;
    o.rule = a.delta == "exact" ? DeltaRule::Exact : DeltaRule::CentrePoint;
    o.backend = parseGlBackend(a.backend);
    return o;
}
#endif

void noGl(const std::string& method) {
    throw InputError("--method", 0, "this formfactor was built without the GL rasterizers, so --method " + method +
                                        " is not available (install the GL headers: scripts/setup.sh)");
}

void noExr(const std::string& what) {
    throw InputError(what, 0, "this formfactor was built without OpenEXR, so item-buffer dumps are not available "
                              "(install libopenexr-dev: scripts/setup.sh)");
}


PointReceiver parsePointReceiver(const std::string& at, const std::string& normal) {
    PointReceiver r{parseVector(at, "--at"), parseVector(normal, "--normal")};
    const double len = length(r.normal);
    if (!(len > 0.0)) throw InputError("--normal", 0, "the normal must not be the zero vector");
    r.normal /= len;
    return r;
}



void noEmbree(const std::string& method) {
    throw InputError("--method", 0, "this formfactor was built without Embree, so --method " + method +
                                        " is not available (install libembree-dev: scripts/setup.sh)");
}

#ifdef FF_WITH_EMBREE
MalleyOptions malleyOptions(const RayArgs& a) {
    MalleyOptions o;
    o.rays = a.rays;
    o.seed = a.seed;
    o.stratification = a.sampling == "independent" ? Stratification::Independent : Stratification::Jittered;
    return o;
}

#endif

// --error-output: only the ray-cast methods state an error per entry; the path is checked before the work.
void checkErrorOutput(const std::string& method, const RayArgs& a) {
    if (a.errorOutput.empty()) return;
    if (!statesErrors(method))
        throw InputError("--error-output", 0,
                         "only --method montecarlo, contour+visibility and adaptive state an error per entry; "
                         "--method " + method + " has none to write");
}

}  // namespace ff::cli
