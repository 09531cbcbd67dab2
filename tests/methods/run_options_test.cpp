// What the command line and the Python module check alike (methods/run_options.h, checkMethodSpec) and
// the point row by method name (methods/point_row.h): values out of the CLI parser's ranges are refused
// by meaning, in its words, and withFlag names the flag; a point row is its kernel's, patch by patch.
#include <gtest/gtest.h>

#include <string>

#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "core/error.h"
#include "methods/method_factory.h"
#include "methods/point_row.h"
#include "methods/run_options.h"

namespace ff {
namespace {

// The message the CLI prints for the spec's first bad value ("" when there is none).
std::string cliMessage(const MethodSpec& s) {
    try {
        checkMethodSpec(s);
    } catch (const InputError& e) {
        EXPECT_FALSE(e.parameter().empty());
        return withFlag(e);
    }
    return "";
}

TEST(RunOptions, ValuesOutOfTheParsersRangesAreRefusedInItsWords) {
    MethodSpec s;
    EXPECT_EQ(cliMessage(s), "");
    s.order = 0;
    EXPECT_EQ(cliMessage(s), "--order: Value 0 not in range 1 to 64");
    s = {};
    s.resolution = 4097;
    EXPECT_EQ(cliMessage(s), "--resolution: Value 4097 not in range 2 to 4096");
    s = {};
    s.planeExtent = 0.0;
    EXPECT_EQ(cliMessage(s), "--plane-extent: Value 0 not in range 0.001000 to 1000.000000");
    s = {};
    s.backend = "vulkan";
    EXPECT_EQ(cliMessage(s), "--backend: vulkan not in {auto,egl,osmesa}");
    s = {};
    s.delta = "corner";
    EXPECT_EQ(cliMessage(s), "--delta: corner not in {exact,centre}");
    s = {};
    s.rays = 0;
    EXPECT_EQ(cliMessage(s), "--rays: Value 0 not in range 1 to 1073741824");
    s = {};
    s.sampling = "sobol";
    EXPECT_EQ(cliMessage(s), "--sampling: sobol not in {jittered,independent}");
    s = {};
    s.visibilitySamples = 33;
    EXPECT_EQ(cliMessage(s), "--visibility-samples: Value 33 not in range 1 to 32");
    s = {};
    s.threads = -1;
    EXPECT_EQ(cliMessage(s), "--threads: Value -1 not in range 0 to 1024");
    s = {};
    s.tolerance = -1.0;
    EXPECT_EQ(cliMessage(s), "--tolerance: expected a positive number, got -1");
}

TEST(RunOptions, OptionsOfOtherMethodsAreRefused) {
    MethodSpec s;
    s.method = "exact";
    s.tolerance = 1e-3;
    try {
        checkMethodOptions(s, true);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(withFlag(e), "--tolerance: applies to --method auto and adaptive only (--method exact has its own "
                               "resolution options)");
    }
    s.method = "adaptive";
    checkMethodOptions(s, true);
    s.sparse = true;
    checkMethodOptions(s, true);
    s.method = "hemicube";
    s.tolerance = 0.0;
    EXPECT_THROW(checkMethodOptions(s, false), InputError);
    EXPECT_THROW(checkRows({3, 3}, 6, "3:3"), InputError);
    EXPECT_THROW(checkRows({0, 7}, 6, "0:7"), InputError);
    checkRows({0, 6}, 6, "0:6");
    EXPECT_THROW(checkDropBelow(1e-3, true, false, false, false), InputError);
    EXPECT_THROW(checkDropBelow(1e-3, false, false, false, true), InputError);
    checkDropBelow(0.0, true, true, true, true);  // nothing dropped: nothing to check
}

TEST(PointRow, ExactAndQuadratureAreTheirKernelsPatchByPatch) {
    const Scene scene = makeBuiltinScene("builtin:cube?n=2&tx=10");
    const Vec3 at{10.3, 0.6, 0.0}, normal = unitNormal({0, 0, 2});
    EXPECT_EQ(normal, Vec3(0, 0, 1));
    MethodSpec s;
    s.method = "exact";
    const PointRow exact = computePointRow(scene, at, normal, s);
    s.method = "quadrature";
    s.order = 5;
    const PointRow quadrature = computePointRow(scene, at, normal, s);
    ASSERT_EQ(exact.f.size(), scene.patches.size());
    for (size_t j = 0; j < scene.patches.size(); ++j) {
        const Patch& p = scene.patches[j];
        EXPECT_EQ(exact.f[j], pointToPolygonFormFactor(at - scene.origin, normal, p.vertices, p.normal)) << j;
        EXPECT_EQ(quadrature.f[j], pointToPolygonQuadrature(at - scene.origin, normal, p.vertices, p.normal, 5)) << j;
    }
    EXPECT_TRUE(exact.sigma.empty());
}

TEST(PointRow, RefusesMatrixMethodsAndZeroNormals) {
    MethodSpec s;
    s.method = "adaptive";
    try {
        checkPointSpec(s);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(withFlag(e), "--method: adaptive not in {exact,quadrature,hemicube,plane,montecarlo}");
    }
    try {
        unitNormal({0, 0, 0});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(withFlag(e), "--normal: the normal must not be the zero vector");
    }
}

}  // namespace
}  // namespace ff
