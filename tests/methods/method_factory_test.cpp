// Every method through the seam (methods/method_factory.h): built by name, run into a sink, it gives
// bit for bit the matrix of its own library call, names its parameters and says what it did; bad
// names and rules are refused by meaning.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "analytic/adaptive.h"
#include "analytic/pair_matrix.h"
#include "auto/auto_method.h"
#include "core/error.h"
#include "core/receivers.h"
#include "core/row_sink.h"
#include "io/scene_loader.h"
#include "methods/method_factory.h"
#include "support/test_support.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/malley.h"
#include "rays/ray_scene.h"
#include "rays/visibility.h"
#endif

namespace ff {
namespace {

Matrix viaSeam(const Scene& scene, const MethodSpec& spec, MethodReport* report = nullptr) {
    const auto m = makeMethod(spec);
    DenseSink sink;
    m->run(scene, sink);
    if (report) *report = m->report();
    return sink.f;
}

MethodSpec spec(const std::string& method) {
    MethodSpec s;
    s.method = method;
    s.threads = 2;
    return s;
}

// The blocker scene: patches hide one another, so every method's visibility work runs.
const Scene& blocker() {
    static const Scene s = loadScene("builtin:blocker");
    return s;
}

TEST(MethodFactory, PairMethodsAreTheirLibraryCalls) {
    for (const auto& [name, method] : {std::pair{"exact", PairMethod::Exact}, std::pair{"contour", PairMethod::Contour},
                                       std::pair{"quadrature", PairMethod::Quadrature}}) {
        MethodSpec s = spec(name);
        s.order = 3;
        PairOptions o;
        o.method = method;
        o.order = 3;
        MethodReport r;
        EXPECT_EQ(viaSeam(blocker(), s, &r).values, computePairMatrix(blocker(), o).values) << name;
        EXPECT_EQ(r.method, name);
        EXPECT_EQ(r.visibility, "none");
        // unoccluded on a scene whose patches hide one another: said so
        ASSERT_FALSE(r.warnings.empty()) << name;
        EXPECT_NE(r.warnings[0].find("ignores visibility"), std::string::npos) << r.warnings[0];
        EXPECT_EQ(r.parameters.contains("order"), method != PairMethod::Exact) << name;
    }
}

TEST(MethodFactory, AdaptiveIsItsLibraryCallDenseSparseAndWithBounds) {
    MethodSpec s = spec("adaptive");
    s.tolerance = 1e-3;
    s.keepErrors = true;
    AdaptiveOptions o;
    o.tolerance = 1e-3;
    o.keepBounds = true;
    const AdaptiveResult direct = computeAdaptiveMatrix(blocker(), o);
    const auto m = makeMethod(s);
    DenseSink dense;
    m->run(blocker(), dense);
    EXPECT_EQ(dense.f.values, direct.f.values);
    EXPECT_EQ(dense.errors.values, direct.bound.values);
    EXPECT_EQ(m->report().errorKind, "stated errors");
    EXPECT_EQ(m->report().visibility, "shadow-clipped");
    EXPECT_TRUE(m->report().fragment.contains("adaptive"));

    s.sparse = true;
    s.keepErrors = false;
    SparseSink sparse;
    makeMethod(s)->run(blocker(), sparse);
    EXPECT_EQ(toDense(sparse.f).values, direct.f.values);
}

TEST(MethodFactory, AutoIsComputeAuto) {
    MethodSpec s = spec("auto");
    s.tolerance = 1e-2;
    AutoOptions o;
    o.tolerance = 1e-2;
    o.threads = 2;
    MethodReport r;
    EXPECT_EQ(viaSeam(blocker(), s, &r).values, computeAuto(blocker(), o).f.values);
    EXPECT_EQ(r.parameters["tolerance"], 1e-2);
    EXPECT_TRUE(r.fragment.contains("auto"));
}

#ifdef FF_WITH_EMBREE
TEST(MethodFactory, RayMethodsAreTheirLibraryCalls) {
    MethodSpec mc = spec("montecarlo");
    mc.rays = 64;
    mc.receivers = "gauss:2";
    const std::vector<Receiver> receivers = makeReceivers(blocker(), parseReceiverRule("gauss:2"));
    const RayScene rays(blocker(), 2);
    MalleyOptions mo;
    mo.rays = 64;
    const MalleyRowEstimator estimator(rays, mo);
    const MonteCarloMatrix direct = assembleMonteCarlo(blocker(), receivers, estimator, 2);
    MethodReport r;
    EXPECT_EQ(viaSeam(blocker(), mc, &r).values, direct.f.values);
    EXPECT_EQ(r.errorKind, "standard errors");
    EXPECT_EQ(r.fragment["receiver_count"], receivers.size());

    MethodSpec cv = spec("contour+visibility");
    cv.visibilitySamples = 3;
    VisibilityOptions vo;
    vo.samples = 3;
    EXPECT_EQ(viaSeam(blocker(), cv, &r).values, computeContourVisibility(blocker(), vo).f.values);
    EXPECT_EQ(r.visibility, "ray-cast");
}
#endif

#ifdef FF_WITH_GL
TEST(MethodFactory, ProjectionMethodsAreTheirLibraryCalls) {
    for (const std::string name : {"hemicube", "plane"}) {
        MethodSpec s = spec(name);
        s.resolution = 16;
        ProjectionOptions po;
        po.method = name == "plane" ? ProjectionMethod::Plane : ProjectionMethod::Hemicube;
        po.resolution = 16;
        Matrix direct;
        try {
            ProjectionRowEstimator estimator(blocker(), po);
            direct = assembleFromReceivers(blocker(), makeReceivers(blocker(), parseReceiverRule("centroid")), estimator);
        } catch (const InputError& e) {
            FF_GL_SKIP(e.what());
        }
        MethodReport r;
        EXPECT_EQ(viaSeam(blocker(), s, &r).values, direct.values) << name;
        EXPECT_EQ(r.visibility, "item-buffer");
        EXPECT_EQ(r.parameters["resolution"], 16);
    }
}
#endif

TEST(MethodFactory, BuiltMethodsAreKnownAndExactAndAutoAlwaysBuilt) {
    const std::vector<std::string> built = builtMethods();
    for (const std::string& m : built) EXPECT_TRUE(isKnownMethod(m)) << m;
    EXPECT_NE(std::find(built.begin(), built.end(), "exact"), built.end());
    EXPECT_NE(std::find(built.begin(), built.end(), "auto"), built.end());
    EXPECT_FALSE(isKnownMethod("radiosity"));
    EXPECT_TRUE(statesErrors("adaptive"));
    EXPECT_FALSE(statesErrors("exact"));
    EXPECT_TRUE(isPointMethod("montecarlo"));
}

TEST(MethodFactory, BadNamesAndRulesAreRefusedByMeaning) {
    try {
        makeMethod(spec("radiosity"));
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.parameter(), "method");
        EXPECT_EQ(std::string(e.message()).find("--"), std::string::npos) << e.message();
    }
    for (const std::string& m : builtMethods()) {
        if (!isPointMethod(m)) continue;
        MethodSpec s = spec(m);
        s.receivers = "gauss:99";
        try {
            makeMethod(s);
            FAIL() << m << ": no error";
        } catch (const InputError& e) {
            EXPECT_EQ(e.parameter(), "receiver rule") << m;
        }
    }
}

}  // namespace
}  // namespace ff
