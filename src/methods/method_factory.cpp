#include "methods/method_factory.h"

#include <algorithm>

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

}  // namespace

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
        o.projection.method = m == "plane" ? ProjectionMethod::Plane : ProjectionMethod::Hemicube;
        o.projection.resolution = s.resolution;
        o.projection.planeHalfWidth = s.planeExtent;
        o.projection.rule = s.delta == "exact" ? DeltaRule::Exact : DeltaRule::CentrePoint;
        o.projection.backend = parseGlBackend(s.backend);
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
        o.malley.rays = s.rays;
        o.malley.seed = s.seed;
        o.malley.stratification = s.sampling == "independent" ? Stratification::Independent : Stratification::Jittered;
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
