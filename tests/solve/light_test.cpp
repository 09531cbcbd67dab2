// The light system B = E + ρ F B (solve/radiosity.h: solveLight) against closed forms: the furnace (a
// closed enclosure with uniform emission and reflectance has the uniform radiosity E / (1 − ρ), the
// sum of the geometric series of its interreflections), two infinite parallel plates solved by hand,
// and the dense solve against the iterative one. Factors are the exact method's (unoccluded, rows of a
// closed cube 1 within 2e-14).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/builtin_scenes.h"
#include "solve/radiosity.h"

namespace ff {
namespace {

LightProblem uniformProblem(size_t n, double reflectance, double emission) {
    LightProblem p;
    p.reflectance.assign(n, reflectance);
    p.emission.assign(n, emission);
    p.exchanges.assign(n, true);
    return p;
}

TEST(LightTest, FurnaceHasTheUniformRadiosityOfTheGeometricSeries) {
    const Scene cube = makeBuiltinScene("builtin:cube?n=3");
    const Matrix f = computePairMatrix(cube, PairOptions{});
    for (const double rho : {0.0, 0.5, 0.9, 0.99}) {
        const LightSolution s = solveLight(f, uniformProblem(cube.patches.size(), rho, 2.0));
        const double expected = 2.0 / (1.0 - rho);
        // Rows that sum to 1 − δ give B = E / (1 − ρ(1 − δ)): a relative change of ρδ / (1 − ρ), 2e-12 at
        // ρ = 0.99 for δ = 2e-14, plus the LU's rounding (κ ~ 1 / (1 − ρ)).
        for (const double b : s.radiosity) EXPECT_NEAR(b, expected, 1e-11 * expected) << "rho " << rho;
        // A backward-stable LU leaves a few roundoffs of ρ F B, which is up to 1 / (1 − ρ) = 100 times E.
        EXPECT_LT(s.residual, 1e-16 * 100.0 / (1.0 - rho));
        EXPECT_TRUE(s.warnings.empty());
    }
}

TEST(LightTest, ParallelPlatesAsSolvedByHand) {
    // Infinite plates: F = [[0, 1], [1, 0]]; B1 = E1 + ρ1 B2, B2 = E2 + ρ2 B1.
    Matrix f(2);
    f(0, 1) = f(1, 0) = 1.0;
    LightProblem p;
    p.reflectance = {0.3, 0.8};
    p.emission = {5.0, 0.0};
    p.exchanges = {true, true};
    const LightSolution s = solveLight(f, p);
    const double b1 = (5.0 + 0.3 * 0.0) / (1.0 - 0.3 * 0.8);
    EXPECT_NEAR(s.radiosity[0], b1, 1e-15 * b1);
    EXPECT_NEAR(s.radiosity[1], 0.8 * b1, 1e-15 * b1);
}

TEST(LightTest, PatchesThatTakeNoPartAreDarkAndIgnored) {
    Matrix f(3);
    f(0, 1) = f(1, 0) = 1.0;
    f(0, 2) = f(2, 0) = 0.5;  // the obstruction's entries do not reach the others
    LightProblem p = uniformProblem(3, 0.5, 1.0);
    p.exchanges[2] = false;
    const LightSolution s = solveLight(f, p);
    EXPECT_NEAR(s.radiosity[0], 2.0, 1e-15);
    EXPECT_EQ(s.radiosity[2], 0.0);
}

TEST(LightTest, DenseAndIterativeAgree) {
    const Scene room = makeBuiltinScene("builtin:cornell?n=3");
    const Matrix f = computePairMatrix(room, PairOptions{});
    LightProblem p = uniformProblem(room.patches.size(), 0.7, 0.0);
    for (size_t i = 0; i < room.patches.size(); ++i) p.reflectance[i] = 0.2 + 0.7 * double(i % 5) / 5.0;
    p.emission[9 + 4] = 10.0;  // the centre of the ceiling
    const LightSolution lu = solveLight(f, p, LinearSolver::DenseLu);
    const LightSolution it = solveLight(f, p, LinearSolver::Iterative);
    EXPECT_GT(it.iterations, 0u);
    // BiCGSTAB stops at a relative residual of 1e-14; the system's condition number is below 1 / (1 − 0.9).
    for (size_t i = 0; i < room.patches.size(); ++i) EXPECT_NEAR(it.radiosity[i], lu.radiosity[i], 1e-12 * 10.0);
}

TEST(LightTest, RowsAboveOneAreWarnedAbout) {
    Matrix f(2);
    f(0, 1) = 1.2;
    f(1, 0) = 0.5;
    const LightSolution s = solveLight(f, uniformProblem(2, 0.5, 1.0));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("rows of F sum to up to 1.2"), std::string::npos) << s.warnings[0];
}

}  // namespace
}  // namespace ff
