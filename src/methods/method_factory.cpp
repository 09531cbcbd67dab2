#include "methods/method_factory.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>

#include "analytic/pair_methods.h"
#ifndef FF_LIGHT_BUILD
#include "auto/auto_method.h"
#endif
#include "core/error.h"
#ifdef FF_WITH_GL
#include "raster/gl/projection_method.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/ray_methods.h"
#endif

namespace ff {

namespace {

const std::vector<std::string>& allMethods() {
    static const std::vector<std::string> all{"exact",    "contour", "quadrature", "adaptive",          "hemicube",
                                              "plane",    "montecarlo", "contour+visibility", "auto"};
    return all;
}

[[maybe_unused]] [[noreturn]] void notBuilt(const std::string& method, const std::string& what) {
#ifdef FF_LIGHT_BUILD
    static_cast<void>(method);
    static_cast<void>(what);
    throw NeedsFullBuild{"a method of the full build"};
#endif
    throw InputError::ofParameter("method", "this formfactor was built without " + what + ", so the method " +
                                                method + " is not available (scripts/setup.sh installs it)");
}

// The command line parser's wording (CLI11), so the Python module's messages read as the CLI's.
void checkRange(const char* meaning, int value, int lo, int hi) {
    if (value < lo || value > hi)
        throw InputError::ofParameter(meaning, std::string("Value ") + std::to_string(value) + " not in range " + std::to_string(lo) +
                                                   " to " + std::to_string(hi));
}

std::string shortest(double value) {
    char text[32];
    const auto [end, ec] = std::to_chars(text, text + sizeof text, value);
    return ec == std::errc{} ? std::string(text, end) : std::to_string(value);
}

void checkRange(const char* meaning, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi))
        throw InputError::ofParameter(meaning, std::string("Value ") + shortest(value) + " not in range " + std::to_string(lo) +
                                                   " to " + std::to_string(hi));
}

void checkMember(const char* meaning, const std::string& value, std::initializer_list<const char*> names) {
    std::string list;
    for (const char* n : names) {
        if (value == n) return;
        list += list.empty() ? "" : ",";
        list += n;
    }
    throw InputError::ofParameter(meaning, value + " not in {" + list + "}");
}

}  // namespace

void checkMethodSpec(const MethodSpec& s) {
    checkRange("order", s.order, 1, 64);
    if (!(s.tolerance >= 0.0) || std::isinf(s.tolerance))
        throw InputError::ofParameter("tolerance", std::string("expected a positive number, got ") + shortest(s.tolerance));
    checkRange("resolution", s.resolution, 2, 4096);
    checkMember("GL backend", s.backend, {"auto", "egl", "osmesa"});
    checkRange("plane half-width", s.planeExtent, 1e-3, 1e3);
    checkMember("delta rule", s.delta, {"exact", "centre"});
    checkRange("rays", s.rays, 1, 1 << 30);
    checkMember("sampling", s.sampling, {"jittered", "independent"});
    checkRange("visibility samples", s.visibilitySamples, 1, 32);
    checkRange("threads", s.threads, 0, 1024);
}

#ifdef FF_WITH_GL
ProjectionOptions projectionOptions(const MethodSpec& s) {
    ProjectionOptions o;
    o.method = s.method == "plane" ? ProjectionMethod::Plane : ProjectionMethod::Hemicube;
    o.resolution = s.resolution;
    o.planeHalfWidth = s.planeExtent;
    o.rule = s.delta == "exact" ? DeltaRule::Exact : DeltaRule::CentrePoint;
    o.backend = parseGlBackend(s.backend);
    return o;
}
#endif

#ifdef FF_WITH_EMBREE
MalleyOptions malleyOptions(const MethodSpec& s) {
    MalleyOptions o;
    o.rays = s.rays;
    o.seed = s.seed;
    o.stratification = s.sampling == "independent" ? Stratification::Independent : Stratification::Jittered;
    return o;
}
#endif

std::vector<std::string> builtMethods() {
    std::vector<std::string> out;
    for (const std::string& m : allMethods()) {
#ifndef FF_WITH_GL
        if (isProjectionMethod(m)) continue;
#endif
#ifndef FF_WITH_EMBREE
        if (m == "montecarlo" || m == "contour+visibility") continue;
#endif
        out.push_back(m);
    }
    return out;
}

bool isKnownMethod(const std::string& name) {
    return std::find(allMethods().begin(), allMethods().end(), name) != allMethods().end();
}

bool isPointMethod(const std::string& name) { return isProjectionMethod(name) || name == "montecarlo"; }
bool isProjectionMethod(const std::string& name) { return name == "hemicube" || name == "plane"; }
bool statesErrors(const std::string& name) {
    return name == "montecarlo" || name == "contour+visibility" || name == "adaptive";
}

std::unique_ptr<MatrixMethod> makeMethod(const MethodSpec& s) {
    checkMethodSpec(s);
    const std::string& m = s.method;
    if (m == "exact" || m == "contour" || m == "quadrature") {
        PairOptions o;
        o.method = m == "exact" ? PairMethod::Exact : m == "contour" ? PairMethod::Contour : PairMethod::Quadrature;
        o.order = s.order;
        o.threads = s.threads;
        o.progress = s.progress;
        return std::make_unique<PairMatrixMethod>(std::move(o));
    }
    if (m == "adaptive") {
        AdaptiveOptions o;
        o.tolerance = s.tolerance > 0.0 ? s.tolerance : 1e-4;
        o.threads = s.threads;
        o.progress = s.progress;
        o.keepBounds = s.keepErrors;
        o.sparse = s.sparse;
        o.obstructedTest = s.elementTest ? ObstructedTest::Element : ObstructedTest::Sum;
        return std::make_unique<AdaptiveMethod>(std::move(o));
    }
    if (m == "auto") {
#ifdef FF_LIGHT_BUILD
        throw NeedsFullBuild{"auto plans over every method of the full build"};
#else
        AutoOptions o;
        o.tolerance = s.tolerance > 0.0 ? s.tolerance : 1e-3;
        o.threads = s.threads;
        o.backend = s.backend;
        o.seed = s.seed;
        if (s.receiversGiven) o.receivers = s.receivers;
        o.progress = s.progress;
        return std::make_unique<AutoMatrixMethod>(std::move(o));
#endif
    }
    if (isProjectionMethod(m)) {
#ifdef FF_WITH_GL
        ProjectionMethodOptions o;
        o.projection = projectionOptions(s);
        o.receivers = parseReceiverRule(s.receivers);
        o.backendName = s.backend;
        o.deltaName = s.delta;
        o.progress = s.progress;
        o.threads = s.threads;
        o.contexts = s.glContexts;
        o.dumpSelect = s.dumpSelect;
        o.dumpSink = s.dumpSink;
        return std::make_unique<ProjectionMatrixMethod>(std::move(o));
#else
        notBuilt(m, "the GL rasterizers (the GL headers)");
#endif
    }
    if (m == "montecarlo" || m == "contour+visibility") {
#ifdef FF_WITH_EMBREE
        if (m == "contour+visibility") {
            VisibilityOptions o;
            o.samples = s.visibilitySamples;
            o.threads = s.threads;
            o.progress = s.progress;
            return std::make_unique<ContourVisibilityMethod>(std::move(o));
        }
        MonteCarloMethodOptions o;
        o.malley = malleyOptions(s);
        o.receivers = parseReceiverRule(s.receivers);
        o.samplingName = s.sampling;
        o.threads = s.threads;
        o.progress = s.progress;
        return std::make_unique<MonteCarloMethod>(std::move(o));
#else
        notBuilt(m, "Embree (libembree-dev)");
#endif
    }
    throw InputError::ofParameter("method", "unknown method '" + m + "'");
}

}  // namespace ff
