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
#include "core/coincidence.h"
#include "core/receivers.h"
#include "core/row_sink.h"
#include "io/scene_loader.h"
#include "io/vs3_reader.h"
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

// The point methods compute block by block where no subsurface couples rows: any block size gives the
// whole-matrix computation's rows bit for bit, obstruction-only zeros included.
Matrix wholeWithMeaning(MatrixMethod& m, const Scene& scene, BaseColumns columns, Matrix* errors = nullptr) {
    MethodMatrix raw = m.computeRaw(scene);
    applySceneMeaning(raw.f, scene, columns);
    if (errors) {
        zeroObstructionOnly(raw.errors, scene);
        *errors = raw.errors;
    }
    return raw.f;
}

TEST(MethodBlocks, AnyRowBlockGivesTheWholeMatrixBitForBit) {
    const Scene obstruction = readVs3(std::string(FF_TEST_DATA_DIR) + "/vs3/obstruction.vs3").scene;
    ASSERT_TRUE(std::any_of(obstruction.patches.begin(), obstruction.patches.end(),
                            [](const Patch& p) { return p.obstruction; }));
    std::vector<MethodSpec> specs;
    for (const std::string rule : {"gauss:2", "vertices"}) {
        MethodSpec mc = spec("montecarlo");
        mc.rays = 64;
        mc.receivers = rule;
        if (std::find(builtMethods().begin(), builtMethods().end(), "montecarlo") != builtMethods().end())
            specs.push_back(mc);
        MethodSpec h = spec("hemicube");
        h.resolution = 16;
        h.receivers = rule;
        if (std::find(builtMethods().begin(), builtMethods().end(), "hemicube") != builtMethods().end())
            specs.push_back(h);
    }
    for (const Scene* scene : {&blocker(), &obstruction}) {
        for (const MethodSpec& s : specs) {
            Matrix expected, expectedErrors;
            try {  // one GL context at a time: this method's goes before the next is made
                const std::unique_ptr<MatrixMethod> whole = makeMethod(s);
                expected = wholeWithMeaning(*whole, *scene, BaseColumns::Net, &expectedErrors);
            } catch (const InputError& e) {
                FF_GL_SKIP(e.what());
            }
            for (size_t rows : {size_t(1), size_t(3), size_t(16), size_t(1000)}) {
                const auto m = makeMethod(s);
                ASSERT_TRUE(m->streams(*scene)) << s.method;
                m->setRowBlock(rows);
                DenseSink sink;
                m->run(*scene, sink);
                EXPECT_EQ(sink.f.values, expected.values) << s.method << " " << s.receivers << " rows " << rows;
                if (s.method == "montecarlo") {
                    EXPECT_EQ(sink.errors.values, expectedErrors.values) << s.receivers << " rows " << rows;
                }
            }
        }
    }
}

// Item buffers drawn by several GL contexts on threads of their own (core/estimator_pool.h) give the
// rows of one context bit for bit, whichever context draws which batch, and the report counts them all.
TEST(MethodBlocks, SeveralGlContextsGiveOneContextsRows) {
    if (std::find(builtMethods().begin(), builtMethods().end(), "hemicube") == builtMethods().end())
        GTEST_SKIP() << "built without GL";
    const Scene obstruction = readVs3(std::string(FF_TEST_DATA_DIR) + "/vs3/obstruction.vs3").scene;
    for (const std::string rule : {"gauss:2", "vertices", "centroid"}) {
        MethodSpec s = spec("hemicube");
        s.resolution = 16;
        s.receivers = rule;
        s.glContexts = 1;
        Matrix one;
        size_t rendered = 0;
        try {
            const auto m = makeMethod(s);
            DenseSink sink;
            m->run(obstruction, sink);
            one = sink.f;
            rendered = m->report().fragment["raster"]["hemicubes_rendered"].get<size_t>();
        } catch (const InputError& e) {
            FF_GL_SKIP(e.what());
        }
        for (int contexts : {2, 3}) {
            for (size_t rows : {size_t(1), size_t(5), size_t(1000)}) {
                s.glContexts = contexts;
                const auto m = makeMethod(s);
                m->setRowBlock(rows);
                DenseSink sink;
                m->run(obstruction, sink);
                EXPECT_EQ(sink.f.values, one.values) << rule << " contexts " << contexts << " rows " << rows;
                const nlohmann::json& raster = m->report().fragment["raster"];
                EXPECT_EQ(raster["gl_contexts"], contexts) << m->report().warnings.size();
                if (rows == 1000) {  // one block: each receiver drawn once, by one of the contexts
                    EXPECT_EQ(raster["hemicubes_rendered"].get<size_t>(), rendered) << rule;
                }
            }
        }
    }
}

// The pair methods by row blocks: contour and quadrature always, exact where blocks are preferred
// (each pair with the lower index first, so both its entries keep their bits).
TEST(MethodBlocks, PairMethodsByRowBlocksAreTheWholeMatrix) {
    for (const std::string name : {"exact", "contour", "quadrature"}) {
        MethodSpec s = spec(name);
        s.order = 3;
        Matrix expected;
        {
            const auto whole = makeMethod(s);
            expected = wholeWithMeaning(*whole, blocker(), BaseColumns::Whole);
        }
        EXPECT_EQ(makeMethod(s)->streams(blocker()), name != "exact") << name;
        for (size_t rows : {size_t(1), size_t(2), size_t(7)}) {
            const auto m = makeMethod(s);
            m->preferBlocks(true);
            m->setRowBlock(rows);
            ASSERT_TRUE(m->streams(blocker()));
            DenseSink sink;
            m->run(blocker(), sink);
            EXPECT_EQ(sink.f.values, expected.values) << name << " rows " << rows;
            EXPECT_FALSE(m->report().warnings.empty()) << name;  // it still says it ignores visibility
        }
    }
}

TEST(MethodBlocks, SubsurfacesComputeTheWholeMatrix) {
    const Scene window = readVs3(std::string(FF_TEST_DATA_DIR) + "/vs3/window.vs3").scene;
    ASSERT_GT(window.coincidence.subsurfaces, 0u);
    MethodSpec mc = spec("montecarlo");
    if (std::find(builtMethods().begin(), builtMethods().end(), "montecarlo") == builtMethods().end())
        GTEST_SKIP() << "built without Embree";
    EXPECT_FALSE(makeMethod(mc)->streams(window));
    EXPECT_TRUE(makeMethod(mc)->streams(blocker()));
    EXPECT_FALSE(makeMethod(spec("exact"))->streams(blocker()));
}

TEST(MethodBlocks, DefaultRowBlockBoundsABlocksEntries) {
    EXPECT_EQ(MatrixMethod::defaultRowBlock(10), 1024u);
    EXPECT_EQ(MatrixMethod::defaultRowBlock(22176), 128u);  // 189 rows of 4 Mi entries, down to 64s
    EXPECT_LE(MatrixMethod::defaultRowBlock(100000) * 100000, size_t(1) << 22);
    EXPECT_EQ(MatrixMethod::defaultRowBlock(size_t(1) << 23), 1u);
}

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
