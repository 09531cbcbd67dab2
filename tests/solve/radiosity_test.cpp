// The radiosity solve (solve/radiosity.h) against closed forms of radiative exchange (Siegel & Howell,
// Thermal Radiation Heat Transfer, gray diffuse enclosures): infinite and finite parallel plates, a
// convex body in a black enclosure, two-surface enclosures where symmetry makes each surface's
// radiosity uniform, isothermal enclosures; and its invariants: energy balance, dense against
// iterative, a flux given back for a temperature. Factors are the exact method's (unoccluded, 2e-14).
#include "solve/radiosity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analytic/catalogue.h"
#include "analytic/pair_matrix.h"
#include "core/builtin_scenes.h"
#include "core/error.h"

namespace ff {
namespace {

constexpr double kSigma = kStefanBoltzmann;

Matrix exactFactors(const Scene& scene) {
    return computePairMatrix(scene, PairOptions{});
}

SurfaceCondition temperature(double emissivity, double kelvin) {
    SurfaceCondition c;
    c.emissivity = emissivity;
    c.temperatureGiven = true;
    c.temperature = kelvin;
    return c;
}

SurfaceCondition flux(double emissivity, double wattsPerSquareMetre) {
    SurfaceCondition c;
    c.emissivity = emissivity;
    c.temperatureGiven = false;
    c.flux = wattsPerSquareMetre;
    return c;
}

// The scene's problem with one condition per surface, in Scene::surfaces order.
RadiosityProblem problemOf(const Scene& scene, const std::vector<SurfaceCondition>& perSurface, double ambient = 0.0) {
    BoundaryConditions bc;
    bc.source = "test";
    bc.surfaces = perSurface;
    return radiosityProblem(scene, bc, ambient);
}

// A problem without a scene: n patches with the given areas and conditions.
RadiosityProblem problemOf(const std::vector<double>& areas, const std::vector<SurfaceCondition>& conditions,
                           double ambient = 0.0) {
    RadiosityProblem p;
    p.areas = areas;
    p.exchanges.assign(areas.size(), true);
    p.conditions = conditions;
    p.surfaceNames.assign(areas.size(), "s");
    p.source = "test";
    p.ambientTemperature = ambient;
    return p;
}

// Σ A_i q_i over the patches of `surface`, W.
double powerOf(const Scene& scene, const RadiosityProblem& p, const RadiositySolution& s, int surface) {
    double w = 0.0;
    for (size_t i = 0; i < scene.patches.size(); ++i)
        if (scene.patches[i].surface == surface) w += p.areas[i] * s.flux[i];
    return w;
}

int surfaceIndex(const Scene& scene, const std::string& name) {
    for (size_t s = 0; s < scene.surfaces.size(); ++s)
        if (scene.surfaces[s] == name) return int(s);
    ADD_FAILURE() << "no surface " << name;
    return -1;
}

struct PlateCase {
    double e1, e2, t1, t2;
};

class InfinitePlates : public ::testing::TestWithParam<PlateCase> {};

// F = [[0, 1], [1, 0]]: q1 = σ(T1⁴ − T2⁴) / (1/ε1 + 1/ε2 − 1) = −q2.
TEST_P(InfinitePlates, ExchangeTheClosedForm) {
    const PlateCase c = GetParam();
    Matrix f(2);
    f(0, 1) = f(1, 0) = 1.0;
    const RadiosityProblem p = problemOf({1.0, 1.0}, {temperature(c.e1, c.t1), temperature(c.e2, c.t2)});
    const RadiositySolution s = solveRadiosity(f, p);
    const double q = kSigma * (std::pow(c.t1, 4) - std::pow(c.t2, 4)) / (1.0 / c.e1 + 1.0 / c.e2 - 1.0);
    // A 2×2 LU and a few products: rounding of order 1e-16 times the condition, below 1e-13 of σT⁴.
    const double tol = 1e-13 * kSigma * std::pow(std::max(c.t1, c.t2), 4);
    EXPECT_NEAR(s.flux[0], q, tol);
    EXPECT_NEAR(s.flux[1], -q, tol);
    EXPECT_NEAR(s.energy.net, 0.0, tol);
    // Rounding times the condition number of I − diag(1 − ε) F, (2 − ε)/ε ≤ 39 here.
    EXPECT_LT(s.residual, 1e-14);
}

INSTANTIATE_TEST_SUITE_P(Radiosity, InfinitePlates,
                         ::testing::Values(PlateCase{1.0, 1.0, 600.0, 300.0}, PlateCase{0.8, 0.3, 1000.0, 400.0},
                                           PlateCase{0.05, 0.05, 300.0, 290.0}, PlateCase{1.0, 0.1, 0.0, 500.0}));

// Two unit squares one apart (builtin:parallel-squares), the rest of the view open to surroundings:
// J1 = E1 + ρ1 (F J2 + (1 − F) Ea), J2 likewise, solved by hand for the 2×2 system.
TEST(Radiosity, FiniteParallelPlatesSeeTheSurroundings) {
    const Scene scene = makeBuiltinScene("builtin:parallel-squares");
    const Matrix f = exactFactors(scene);
    const double fc = catalogue::parallelAlignedRectangles(1.0, 1.0, 1.0);
    for (const double ambient : {0.0, 250.0}) {
        const double e1 = 0.7, e2 = 0.4, t1 = 800.0, t2 = 350.0;
        const RadiosityProblem p = problemOf(scene, {temperature(e1, t1), temperature(e2, t2)}, ambient);
        const RadiositySolution s = solveRadiosity(f, p);
        const double ea = kSigma * std::pow(ambient, 4);
        const double b1 = e1 * kSigma * std::pow(t1, 4) + (1 - e1) * (1 - fc) * ea;
        const double b2 = e2 * kSigma * std::pow(t2, 4) + (1 - e2) * (1 - fc) * ea;
        const double r1 = (1 - e1) * fc, r2 = (1 - e2) * fc;
        const double j1 = (b1 + r1 * b2) / (1 - r1 * r2), j2 = (b2 + r2 * b1) / (1 - r1 * r2);
        // The exact method's F is within 2e-14 of the catalogue's; the 2×2 solve adds rounding.
        const double tol = 1e-12 * kSigma * std::pow(t1, 4);
        EXPECT_NEAR(s.radiosity[0], j1, tol) << "ambient " << ambient;
        EXPECT_NEAR(s.radiosity[1], j2, tol) << "ambient " << ambient;
        EXPECT_NEAR(s.flux[0], e1 * (kSigma * std::pow(t1, 4) - fc * j2 - (1 - fc) * ea), tol);
        // Open scene: what the plates lose together is what the opening carries away.
        EXPECT_NEAR(s.opening, 2.0 * (1.0 - fc), 1e-13);
        EXPECT_NEAR(s.energy.imbalance, 0.0, 1e-13 * s.energy.leaving);  // exact reciprocity: rounding only
        EXPECT_GT(s.energy.toSurroundings, 0.0);
    }
}

// A convex body (box, ε1, T1) in black walls (T2): every ray from the body meets a wall, whose
// radiosity is σT2⁴, so the body loses exactly ε1 σ A1 (T1⁴ − T2⁴). The body's rows are exact even
// unoccluded (nothing lies between a convex body and the walls it faces); the walls' rows see through
// the box (sums 1.09), which the solve warns about, but black walls' radiosity does not depend on them.
TEST(Radiosity, ConvexBodyInABlackEnclosureLosesTheClosedForm) {
    const Scene scene = makeBuiltinScene("builtin:cube?n=2&box=0.3");
    const Matrix f = exactFactors(scene);
    const int box = surfaceIndex(scene, "box");
    for (const double e1 : {1.0, 0.6, 0.05}) {
        std::vector<SurfaceCondition> bc(scene.surfaces.size(), temperature(1.0, 300.0));
        bc[size_t(box)] = temperature(e1, 900.0);
        const RadiosityProblem p = problemOf(scene, bc);
        const RadiositySolution s = solveRadiosity(f, p);
        const double closedForm = e1 * kSigma * 6 * 0.3 * 0.3 * (std::pow(900.0, 4) - std::pow(300.0, 4));
        // Box rows sum to 1 within 5e-16 (exact method); the solve adds rounding of order 1e-15.
        EXPECT_LT(std::abs(powerOf(scene, p, s, box) / closedForm - 1.0), 1e-12) << "emissivity " << e1;
        ASSERT_FALSE(s.warnings.empty());
        EXPECT_NE(s.warnings[0].find("more than 1"), std::string::npos) << s.warnings[0];
    }
}

// All patches at one temperature, any emissivities: J = σT⁴ everywhere solves the system exactly in a
// closed scene, so no patch has a net flux.
TEST(Radiosity, IsothermalEnclosuresHaveNoFlux) {
    for (const char* spec : {"builtin:cube?n=3", "builtin:tetrahedron", "builtin:prism"}) {
        const Scene scene = makeBuiltinScene(spec);
        const Matrix f = exactFactors(scene);
        std::vector<SurfaceCondition> bc;
        for (size_t k = 0; k < scene.surfaces.size(); ++k)
            bc.push_back(temperature(0.05 + 0.9 * double(k % 4) / 3.0, 500.0));
        const RadiosityProblem p = problemOf(scene, bc);
        const RadiositySolution s = solveRadiosity(f, p);
        const double e = kSigma * std::pow(500.0, 4);
        // Closed rows sum to 1 within 1e-15 (exact method); the residual of LU is rounding.
        for (size_t i = 0; i < scene.patches.size(); ++i) {
            EXPECT_LT(std::abs(s.flux[i]), 1e-12 * e) << spec << " patch " << i;
            EXPECT_LT(std::abs(s.radiosity[i] / e - 1.0), 1e-12) << spec << " patch " << i;
        }
        EXPECT_TRUE(s.warnings.empty());
    }
}

// The same with some surfaces given zero flux instead (adiabatic): they come out at the temperature
// of the rest.
TEST(Radiosity, AdiabaticSurfacesOfAnIsothermalEnclosureTakeItsTemperature) {
    const Scene scene = makeBuiltinScene("builtin:cube?n=2");
    const Matrix f = exactFactors(scene);
    std::vector<SurfaceCondition> bc;
    for (size_t k = 0; k < scene.surfaces.size(); ++k) bc.push_back(k % 2 ? flux(0.3, 0.0) : temperature(0.8, 420.0));
    const RadiositySolution s = solveRadiosity(f, problemOf(scene, bc));
    for (size_t i = 0; i < scene.patches.size(); ++i) EXPECT_NEAR(s.temperature[i], 420.0, 1e-10) << "patch " << i;
}

// Two surfaces whose radiosity is uniform by symmetry: Q12 = σ(T1⁴ − T2⁴) / ((1−ε1)/(ε1A1) +
// 1/(A1F12) + (1−ε2)/(ε2A2)). Tetrahedron: one face (F12 = 1) against the other three; unit cube:
// floor and ceiling (F12 = 1 − F_parallel(1,1,1)) against the four sides.
TEST(Radiosity, TwoSurfaceEnclosuresExchangeTheClosedForm) {
    struct Case {
        const char* spec;
        std::vector<std::string> first;  // surface 1; the others are surface 2
        double f12;
    };
    const double fParallel = catalogue::parallelAlignedRectangles(1.0, 1.0, 1.0);
    for (const Case& c :
         {Case{"builtin:tetrahedron", {"face0"}, 1.0}, Case{"builtin:cube", {"z0", "z1"}, 1.0 - fParallel}}) {
        const Scene scene = makeBuiltinScene(c.spec);
        const Matrix f = exactFactors(scene);
        const double e1 = 0.35, e2 = 0.8, t1 = 700.0, t2 = 320.0;
        std::vector<SurfaceCondition> bc(scene.surfaces.size(), temperature(e2, t2));
        std::vector<bool> inFirst(scene.surfaces.size(), false);
        for (const std::string& name : c.first) {
            inFirst[size_t(surfaceIndex(scene, name))] = true;
            bc[size_t(surfaceIndex(scene, name))] = temperature(e1, t1);
        }
        const RadiosityProblem p = problemOf(scene, bc);
        const RadiositySolution s = solveRadiosity(f, p);
        double a1 = 0.0, a2 = 0.0, q1 = 0.0;
        for (size_t i = 0; i < scene.patches.size(); ++i) {
            const bool first = inFirst[size_t(scene.patches[i].surface)];
            (first ? a1 : a2) += p.areas[i];
            if (first) q1 += p.areas[i] * s.flux[i];
        }
        const double closedForm = kSigma * (std::pow(t1, 4) - std::pow(t2, 4)) /
                                  ((1 - e1) / (e1 * a1) + 1.0 / (a1 * c.f12) + (1 - e2) / (e2 * a2));
        // Exact factors within 2e-14, rows 1 within 1e-15: the two agree to rounding.
        EXPECT_LT(std::abs(q1 / closedForm - 1.0), 1e-12) << c.spec;
        EXPECT_LT(std::abs(s.energy.net), 1e-12 * std::abs(closedForm)) << c.spec;
    }
}

// Energy: in a closed scene with reciprocal factors Σ A_i q_i = 0 for any conditions; in an open one
// it equals what the openings carry away.
TEST(Radiosity, EnergyBalancesInClosedAndOpenScenes) {
    for (const char* spec : {"builtin:cube?n=4", "builtin:tetrahedron", "builtin:cornell?n=3", "builtin:hinge"}) {
        const Scene scene = makeBuiltinScene(spec);
        const Matrix f = exactFactors(scene);
        std::vector<SurfaceCondition> bc;
        for (size_t k = 0; k < scene.surfaces.size(); ++k)
            bc.push_back(k == 0  ? temperature(0.9, 1200.0)
                         : k % 2 ? flux(0.5, 40.0 * double(k))
                                 : temperature(0.2, 300.0));
        for (const double ambient : {0.0, 290.0}) {
            const RadiositySolution s = solveRadiosity(f, problemOf(scene, bc, ambient));
            // Exact reciprocity and rows within 1e-15 of their sums: rounding of N sums of N terms.
            EXPECT_LT(std::abs(s.energy.imbalance), 1e-12 * s.energy.leaving) << spec << " ambient " << ambient;
            EXPECT_LT(s.residual, 1e-14) << spec;
        }
    }
}

// BiCGSTAB on the nonzeros gives the dense LU's answer.
TEST(Radiosity, IterativeAgreesWithDenseLu) {
    const Scene scene = makeBuiltinScene("builtin:cornell?n=4");
    const Matrix f = exactFactors(scene);
    std::vector<SurfaceCondition> bc;
    for (size_t k = 0; k < scene.surfaces.size(); ++k)
        bc.push_back(k == 1 ? flux(0.6, 500.0) : temperature(0.3 + 0.1 * double(k), 300.0 + 50.0 * double(k)));
    const RadiosityProblem p = problemOf(scene, bc, 280.0);
    const RadiositySolution dense = solveRadiosity(f, p, LinearSolver::DenseLu);
    const RadiositySolution sparse = solveRadiosity(toSparse(f), p, LinearSolver::Iterative);
    EXPECT_GT(sparse.iterations, 0u);
    EXPECT_LT(sparse.residual, 1e-13);  // BiCGSTAB stops at 1e-14 in its own (2-)norm
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        // Both within their residuals of one system whose condition number is a few units.
        EXPECT_NEAR(sparse.radiosity[i], dense.radiosity[i], 1e-12 * dense.radiosity[i]) << "patch " << i;
        EXPECT_NEAR(sparse.temperature[i], dense.temperature[i], 1e-12 * dense.temperature[i]) << "patch " << i;
    }
}

// The flux a temperature gives, given back as a patch's condition, gives the temperature back and
// leaves every other patch as it was.
TEST(Radiosity, AFluxGivenBackGivesItsTemperature) {
    const Scene scene = makeBuiltinScene("builtin:cube?n=2");
    const Matrix f = exactFactors(scene);
    std::vector<SurfaceCondition> bc;
    for (size_t k = 0; k < scene.surfaces.size(); ++k)
        bc.push_back(temperature(0.25 + 0.125 * double(k), 300.0 + 100.0 * double(k)));
    const RadiosityProblem p = problemOf(scene, bc);
    const RadiositySolution s = solveRadiosity(f, p);
    for (const size_t patch : {size_t(0), size_t(13), size_t(23)}) {
        RadiosityProblem back = p;
        back.conditions[patch] = flux(p.conditions[patch].emissivity, s.flux[patch]);
        const RadiositySolution t = solveRadiosity(f, back);
        // Two solves of systems with condition numbers of a few units: rounding, far below 1e-9 K.
        for (size_t i = 0; i < scene.patches.size(); ++i) {
            EXPECT_NEAR(t.temperature[i], s.temperature[i], 1e-9) << "patch " << i << " given back " << patch;
            EXPECT_NEAR(t.flux[i], s.flux[i], 1e-9) << "patch " << i << " given back " << patch;
        }
    }
}

// One patch alone: it sees only the surroundings, q = εσ(T⁴ − Ta⁴).
TEST(Radiosity, APatchAloneSeesOnlyTheSurroundings) {
    const Matrix f(1);
    for (const double ambient : {0.0, 300.0}) {
        const RadiositySolution s = solveRadiosity(f, problemOf({2.0}, {temperature(0.4, 600.0)}, ambient));
        const double q = 0.4 * kSigma * (std::pow(600.0, 4) - std::pow(ambient, 4));
        EXPECT_NEAR(s.flux[0], q, 1e-13 * std::abs(q));
        EXPECT_NEAR(s.energy.toSurroundings, 2.0 * q, 1e-12 * std::abs(q));
    }
}

TEST(Radiosity, AClosedPartWithFluxesOnlyIsRefused) {
    const Scene scene = makeBuiltinScene("builtin:cube");
    const Matrix f = exactFactors(scene);
    const std::vector<SurfaceCondition> bc(scene.surfaces.size(), flux(0.5, 0.0));
    try {
        solveRadiosity(f, problemOf(scene, bc));
        FAIL() << "a closed cube with fluxes only was solved";
    } catch (const InputError& e) {
        EXPECT_NE(e.message().find("is closed"), std::string::npos) << e.what();
        EXPECT_NE(e.message().find("give one of its surfaces a temperature"), std::string::npos) << e.what();
    }
    // Open (the Cornell box has no front wall): fluxes alone fix it.
    const Scene cornell = makeBuiltinScene("builtin:cornell?n=2");
    const RadiositySolution s =
        solveRadiosity(exactFactors(cornell),
                       problemOf(cornell, std::vector<SurfaceCondition>(cornell.surfaces.size(), flux(0.5, 100.0))));
    EXPECT_NEAR(s.energy.net, s.energy.toSurroundings, 1e-12 * s.energy.leaving);
}

TEST(Radiosity, AFluxBelowWhatZeroKelvinLosesIsRefused) {
    const Matrix f(1);
    RadiosityProblem p = problemOf({1.0}, {flux(1.0, -50.0)});
    p.conditions[0].line = 7;
    try {
        solveRadiosity(f, p);
        FAIL() << "a patch alone absorbing 50 W/m² from 0 K surroundings was solved";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 7);
        EXPECT_NE(e.message().find("negative T^4"), std::string::npos) << e.what();
    }
}

TEST(Radiosity, ANegativeAmbientIsRefused) {
    const Scene scene = makeBuiltinScene("builtin:cube");
    BoundaryConditions bc;
    bc.surfaces.assign(scene.surfaces.size(), temperature(1.0, 300.0));
    EXPECT_THROW(radiosityProblem(scene, bc, -1.0), InputError);
}

}  // namespace
}  // namespace ff
