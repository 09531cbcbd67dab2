// The gray diffuse radiosity system over a scene's patches: the net radiation method of radiative heat
// transfer (Hottel & Sarofim, Radiative Transfer, 1967; Siegel & Howell, Thermal Radiation Heat
// Transfer, "enclosures of diffuse-gray surfaces"). Each patch i (area A_i, emissivity ε_i) has a
// uniform radiosity J_i and irradiation H_i, with, in W/m²,
//   H_i = Σ_j F_ij J_j + o_i σ T_amb⁴,      o_i = max(0, 1 − Σ_j F_ij)  (what leaves the scene)
//   J_i = ε_i σ T_i⁴ + (1 − ε_i) H_i         (emitted plus reflected)
//   q_i = J_i − H_i = ε_i (σ T_i⁴ − H_i)     (net flux, leaving positive)
// A patch with a given temperature gives the row J_i − (1 − ε_i) Σ_j F_ij J_j = ε_i σT_i⁴ + (1 − ε_i) o_i σT_amb⁴,
// one with a given flux J_i − Σ_j F_ij J_j = q_i + o_i σT_amb⁴; its temperature is then
// σT_i⁴ = H_i + q_i/ε_i. How the code differs from the textbook form: it solves for J alone (no
// 1/(1 − ε) terms, so black patches need no special case), the opening of a row (o_i) goes to
// surroundings at T_amb instead of being an error, and the energy balance is checked, not assumed.
// H_i = Σ_j F_ij J_j is the irradiation only where A_i F_ij = A_j F_ji (reciprocity).
#pragma once
#include <string>
#include <vector>

#include "core/matrix.h"
#include "core/scene.h"
#include "solve/boundary_conditions.h"

namespace ff {

// W m^-2 K^-4 (CODATA 2018; exact, since h, k and c are exact in the SI of 2019).
inline constexpr double kStefanBoltzmann = 5.670374419e-8;

struct RadiosityProblem {
    std::vector<double> areas;                 // m² per patch (core/coincidence.h separatedAreas)
    std::vector<bool> exchanges;               // per patch: takes part (not obstruction-only, area > 0)
    std::vector<SurfaceCondition> conditions;  // per patch: its surface's
    std::vector<std::string> surfaceNames;     // per patch, for messages
    std::string source;                        // where the conditions came from, for messages
    double ambientTemperature = 0.0;           // K: the surroundings that the rows' openings see
};

// The problem of `scene` under `bc` (per surface), with subsurface bases at their net areas.
RadiosityProblem radiosityProblem(const Scene& scene, const BoundaryConditions& bc, double ambientTemperature);

enum class LinearSolver {
    Auto,       // dense LU up to kDenseSolveLimit patches that take part, BiCGSTAB beyond
    DenseLu,    // Eigen's LU with partial pivoting on the dense system
    Iterative,  // Eigen's BiCGSTAB (diagonal preconditioner) on the nonzeros; SparseLU if it stalls
};
inline constexpr size_t kDenseSolveLimit = 4096;  // 128 MiB of system, a few seconds of LU

// Where the energy goes, in W (patches that take part).
struct EnergyBalance {
    double leaving = 0.0;         // Σ A_i J_i: the power that leaves the patches
    double net = 0.0;             // Σ A_i q_i: what the patches lose together
    double toSurroundings = 0.0;  // Σ A_i o_i (J_i − σT_amb⁴): what the openings carry away
    double imbalance = 0.0;       // net − toSurroundings: zero, up to rounding, for reciprocal F with rows ≤ 1
};

struct RadiositySolution {
    // Per patch, in W/m², W/m², W/m² and K; NaN for patches that take no part.
    std::vector<double> radiosity, irradiation, flux, temperature;
    std::string solver;                       // what solved the system
    size_t unknowns = 0;                      // patches that take part
    size_t iterations = 0;                    // BiCGSTAB's iterations (0 for a direct solve)
    double residual = 0.0;                    // max_i |b − M J|_i / max_i |b_i| of the system M J = b
    double minRowSum = 0.0, maxRowSum = 0.0;  // Σ_j F_ij over the patches that take part
    double opening = 0.0;                     // Σ A_i o_i, m²: how open the scene is
    EnergyBalance energy;
    std::vector<std::string> warnings;
};

// Solves the system for F (N×N, the patches' order; N = problem's size). Throws InputError where the
// conditions leave it without a solution: a part of the scene (patches linked by nonzero factors)
// closed within kClosedOpening that has fluxes only (its temperatures are fixed only up to a constant),
// or a flux that asks for T⁴ < 0. Rows summing above 1 + kRowExcess get a warning (their energy does
// not balance: unoccluded factors of a scene whose patches hide one another).
RadiositySolution solveRadiosity(const Matrix& f, const RadiosityProblem& problem,
                                 LinearSolver solver = LinearSolver::Auto);
RadiositySolution solveRadiosity(const SparseMatrix& f, const RadiosityProblem& problem,
                                 LinearSolver solver = LinearSolver::Auto);

// Light instead of heat (render/): the same system per colour channel with c = ρ and b = E,
//   B_i = E_i + ρ_i Σ_j F_ij B_j      (Goral, Torrance, Greenberg & Battaile 1984)
// with B the radiosity and E the emitted radiosity of each patch (any unit: B comes in E's), ρ the
// reflectance in [0, 1). What a row lacks of 1 leaves the scene and returns nothing (a black sky).
struct LightProblem {
    std::vector<double> reflectance;  // per patch, in [0, 1)
    std::vector<double> emission;     // per patch, >= 0
    std::vector<bool> exchanges;      // per patch: takes part (not obstruction-only, area > 0)
};

struct LightSolution {
    std::vector<double> radiosity;  // per patch; 0 for patches that take no part
    std::string solver;
    size_t iterations = 0;
    double residual = 0.0;  // max_i |E − (B − ρ F B)|_i / max_i E_i
    double maxRowSum = 0.0;
    std::vector<std::string> warnings;  // rows above 1 + kRowExcess, as solveRadiosity warns
};

// FF_CHECKs the sizes and ρ in [0, 1), E >= 0 (the caller's readers refuse anything else); with ρ < 1
// the system is never singular.
LightSolution solveLight(const Matrix& f, const LightProblem& problem, LinearSolver solver = LinearSolver::Auto);

// A part whose opening Σ A_i o_i is below this fraction of its area counts as closed: rows that sum
// to 1 within the factors' own errors (adaptive's default tolerance is 1e-4) are a closed room.
inline constexpr double kClosedOpening = 1e-4;
// Rows above 1 by more than this send out more energy than leaves the patch. Methods with visibility
// stay below it (hemicube, plane and Monte Carlo rows are at most 1 by construction, adaptive's are
// within 0.75 of its tolerance, 1e-4 by default); unoccluded factors of patches that hide one another do not.
inline constexpr double kRowExcess = 1e-3;

}  // namespace ff
