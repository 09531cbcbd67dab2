// Physical invariants of the exact matrix: closure in closed convex enclosures, reciprocity, F >= 0,
// coplanar patches exchange nothing, invariance under rigid motion and uniform scale; and the
// quadrature baseline's convergence to the exact value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "analytic/catalogue.h"
#include "analytic/pair_matrix.h"
#include "analytic/polygon_polygon.h"
#include "core/builtin_scenes.h"
#include "core/matrix.h"
#include "core/polygon.h"
#include "support/test_support.h"

namespace ff {
namespace {

std::vector<double> areas(const Scene& s) {
    std::vector<double> a;
    for (const Patch& p : s.patches) a.push_back(p.area);
    return a;
}

Matrix exactMatrix(const Scene& s) {
    PairOptions o;
    o.method = PairMethod::Exact;
    return computePairMatrix(s, o);
}

class ClosedEnclosure : public ::testing::TestWithParam<std::string> {};

// Closed convex enclosures: every row sums to 1. Each entry is exact to ~1e-15, and a row adds up to a
// few hundred of them, so 1e-12 is the bound with the rounding of the sum well inside it.
TEST_P(ClosedEnclosure, RowsSumToOne) {
    const Scene s = makeBuiltinScene(GetParam());
    const Matrix f = exactMatrix(s);
    const MatrixStats st = matrixStats(f, areas(s));
    EXPECT_NEAR(st.minRowSum, 1.0, 1e-12);
    EXPECT_NEAR(st.maxRowSum, 1.0, 1e-12);
    EXPECT_GE(st.minEntry, 0.0);
    // Exact computes each unordered pair once: reciprocity holds to the rounding of one division.
    EXPECT_LE(st.reciprocityError, 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Builtins, ClosedEnclosure,
                         ::testing::Values("builtin:cube", "builtin:cube?n=3", "builtin:cube?n=6", "builtin:tetrahedron",
                                           "builtin:prism?n=6&h=1", "builtin:prism?n=5&h=0.1",
                                           "builtin:cube?n=2&tx=1e6&ty=-1e6&tz=3e6", "builtin:cube?n=2&scale=1e-6",
                                           "builtin:cube?n=2&scale=1e6"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                             std::string n = param.param.substr(8);
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

TEST(Invariants, CoplanarPatchesExchangeNothing) {
    const Scene s = makeBuiltinScene("builtin:cube?n=4");
    const Matrix f = exactMatrix(s);
    size_t coplanarPairs = 0;
    for (size_t i = 0; i < f.n; ++i) {
        for (size_t j = 0; j < f.n; ++j) {
            const bool coplanar =
                std::abs(dot(s.patches[i].normal, s.patches[j].normal) - 1.0) < 1e-12 &&
                std::abs(dot(s.patches[i].normal, s.patches[j].centroid - s.patches[i].centroid)) < 1e-12;
            if (coplanar) {
                EXPECT_EQ(f(i, j), 0.0) << i << "," << j;
                ++coplanarPairs;
            }
        }
    }
    EXPECT_EQ(coplanarPairs, 6u * 16u * 16u);  // each face's 16 patches, self pairs included
}

// Rotates and translates a scene (normals too) by a fixed rigid motion, optionally scaling.
Scene moved(const Scene& s, double scale) {
    const double a = 0.7, b = -1.3;  // rotation about z then x
    auto rot = [&](Vec3 v) {
        v = {std::cos(a) * v.x - std::sin(a) * v.y, std::sin(a) * v.x + std::cos(a) * v.y, v.z};
        return Vec3{v.x, std::cos(b) * v.y - std::sin(b) * v.z, std::sin(b) * v.y + std::cos(b) * v.z};
    };
    Scene m = s;
    // The translation scales with the scene, so the rounding of the moved coordinates stays at ~1e-16 of
    // the patch size (a translation large against the patches is the large-coordinates test's job).
    const Vec3 t = scale * Vec3{0.3, -2.0, 5.5};
    for (Patch& p : m.patches) {
        for (Vec3& v : p.vertices) v = scale * rot(v) + t;
        p.normal = glm::normalize(areaVector(p.vertices));
        p.area = length(areaVector(p.vertices));
        p.centroid = polygonCentroid(p.vertices);
        p.radius = scale * p.radius;
    }
    for (Vec3& v : m.vertices) v = scale * rot(v) + t;
    return m;
}

// Rounding in the moved geometry (≈1e-16 relative per coordinate) is all that may change:
// entries agree to 1e-12 of the largest entry.
TEST(Invariants, RigidMotionAndUniformScale) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=3");
    const Matrix f = exactMatrix(s);
    for (double scale : {1.0, 1e-3, 1e4}) {
        const Matrix g = exactMatrix(moved(s, scale));
        double maxDiff = 0.0, maxEntry = 0.0;
        for (size_t k = 0; k < f.values.size(); ++k) {
            maxDiff = std::max(maxDiff, std::abs(f.values[k] - g.values[k]));
            maxEntry = std::max(maxEntry, f.values[k]);
        }
        EXPECT_LE(maxDiff, 1e-12 * maxEntry) << "scale " << scale;
    }
}

TEST(Invariants, OpenCornellRowsBelowOneAndReciprocal) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=4");
    const Matrix f = exactMatrix(s);
    const MatrixStats st = matrixStats(f, areas(s));
    EXPECT_GE(st.minEntry, 0.0);
    EXPECT_LT(st.maxRowSum, 1.0);  // the open front lets energy out
    EXPECT_GT(st.minRowSum, 0.0);
    EXPECT_LE(st.reciprocityError, 1e-15);
}

// Quadrature of the point-to-point kernel converges to the exact value: exponentially for separated
// patches, only slowly for patches with a common edge (the kernel is singular there). The contour method
// (Gauss over i, exact inner factor) converges exponentially in both.
double pairF(const Scene& s, PairMethod method, int order) {
    const Patch &a = s.patches[0], &b = s.patches[1];
    const double g = method == PairMethod::Quadrature
                         ? quadratureAreaFormFactor(a.vertices, a.normal, b.vertices, b.normal, order)
                         : contourAreaFormFactor(a.vertices, a.normal, b.vertices, b.normal, order);
    return g / a.area;
}

TEST(Quadrature, ConvergesExponentiallyForSeparatedPatches) {
    const Scene s = makeBuiltinScene("builtin:parallel-squares?d=1");
    const double exact = catalogue::parallelAlignedRectangles(1, 1, 1);
    const double e2 = test::relativeError(pairF(s, PairMethod::Quadrature, 2), exact);
    const double e4 = test::relativeError(pairF(s, PairMethod::Quadrature, 4), exact);
    const double e8 = test::relativeError(pairF(s, PairMethod::Quadrature, 8), exact);
    // Measured: 1.0e-2, 1.9e-5, 7.8e-11 at orders 2, 4, 8: each doubling of the order squares the error.
    EXPECT_LT(e4, e2 * 1e-2);
    EXPECT_LT(e8, 1e-9);
    EXPECT_LT(test::relativeError(pairF(s, PairMethod::Quadrature, 16), exact), 1e-13);  // measured 3.6e-15
}

TEST(Quadrature, ConvergesSlowlyAtASharedEdge) {
    const Scene s = makeBuiltinScene("builtin:perpendicular-squares");
    const double exact = catalogue::perpendicularSharedEdge(1, 1, 1);
    double previous = test::relativeError(pairF(s, PairMethod::Quadrature, 4), exact);
    for (int order : {8, 16, 32, 64}) {
        const double e = test::relativeError(pairF(s, PairMethod::Quadrature, order), exact);
        // Measured 0.42, 0.30, 0.20, 0.12, 0.071 at orders 4..64: 1.4x to 1.7x per doubling (~order^-0.7).
        EXPECT_LT(e, previous / 1.3) << "order " << order;
        previous = e;
    }
    EXPECT_GT(previous, 1e-2);  // still 7% off at order 64: the shared edge needs the closed form
}

TEST(Contour, ConvergesExponentiallyEvenAtASharedEdge) {
    const Scene shared = makeBuiltinScene("builtin:perpendicular-squares");
    const double exact = catalogue::perpendicularSharedEdge(1, 1, 1);
    // Measured 1.9e-6 at order 4, 1.0e-11 at 8, 1.2e-15 at 16: the inner factor is exact and bounded.
    EXPECT_LT(test::relativeError(pairF(shared, PairMethod::Contour, 4), exact), 1e-5);
    EXPECT_LT(test::relativeError(pairF(shared, PairMethod::Contour, 8), exact), 1e-10);
    EXPECT_LT(test::relativeError(pairF(shared, PairMethod::Contour, 16), exact), 1e-13);
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// Rectangles with a common edge at included angle Φ (Howell C-16, evaluated in binary128 by the
// catalogue): the exact method's coplanar closed form (shared vertices) and skew pairs. Measured
// agreement ≤ 9e-15 relative for Φ = 30..150°, 6e-13 at 170° (where F is 2.4e-3 and the catalogue's own
// adaptive quadrature sets the limit); asserted 1e-12.
TEST(ExactHinge, MatchesC16AtEveryAngle) {
    for (double angle : {30.0, 60.0, 120.0, 150.0, 170.0}) {
        for (auto [a, b] : {std::pair{1.0, 1.0}, std::pair{2.0, 0.5}}) {
            const std::string spec = "builtin:hinge?angle=" + std::to_string(angle) + "&a=" + std::to_string(a) +
                                     "&b=" + std::to_string(b);
            const Scene s = makeBuiltinScene(spec);
            const Patch &base = s.patches[0], &flap = s.patches[1];
            const double f = exactAreaFormFactor(base.vertices, base.normal, flap.vertices, flap.normal) / base.area;
            EXPECT_LE(test::relativeError(f, catalogue::hingedRectangles(angle, a, b, 1.0)), 1e-12) << spec;
        }
    }
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// Nearly flat creases (included angle 180° − θ, F ≈ 0.0775 θ²): the O(1) edge-pair terms cancel to θ²,
// so the wider precisions must also form the edges' directions from the endpoints (a cosine rounded to
// double carries θ² only to 1e-16/θ²). Found by the stiff study (θ = 1e-6 gave 3.9e-5 before the fix).
// The oracle takes the nominal angle in degrees; the scene's vertices hold cos/sin of its double
// rounding, whose crease differs from θ by up to ulp(angle)·π/180, so F differs by 2× that relative to
// θ: measured 4.7e-12, 4.6e-11, 8.4e-10 at θ = 1e-4, 1e-5, 1e-6 and 4e-7 at 1e-9, all within
// 1e-12 + 4 ulp(angle) π/180 / θ (before the fixes: 1e-4 at θ = 1e-3, 5e8× at 1e-6, and 0 at 1e-8 —
// the lines' intersection of nearly collinear edges, now from cross products).
TEST(ExactHinge, NearlyFlatCreases) {
    for (double theta : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
        const double angle = 180.0 - theta * 180.0 / std::numbers::pi;
        const double ulp = std::nextafter(angle, 360.0) - angle;
        const double tolerance = 1e-12 + 4.0 * ulp * std::numbers::pi / 180.0 / theta;
        char spec[64];
        std::snprintf(spec, sizeof spec, "builtin:hinge?angle=%.17g", angle);
        const Scene s = makeBuiltinScene(spec);
        const Patch &base = s.patches[0], &flap = s.patches[1];
        const double f = exactAreaFormFactor(base.vertices, base.normal, flap.vertices, flap.normal) / base.area;
        EXPECT_LE(test::relativeError(f, catalogue::hingedRectangles(angle, 1.0, 1.0, 1.0)), tolerance) << spec;
    }
}

}  // namespace
}  // namespace ff
