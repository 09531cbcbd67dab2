// Enclosure algebra on interchange areas AF[i][j] = A_i F_ij (symmetric when reciprocity holds):
// View3D's normalisation of an enclosure and Hottel's total interchange areas (script-F).
#pragma once
#include <span>
#include <string>

#include "core/matrix.h"

namespace ff {

struct NormalizeResult {
    int iterations = 0;
    double maxRowError = 0.0;  // max_i |Σ_j AF_ij / A_i − target_i| measured in the last sweep, before it scaled
    bool converged = false;    // maxRowError <= the limit within the iterations allowed
};

// View3D's NormAF (NREL/View3D-3.2 src/viewpp.c): sweeps i = 0..n-1 in order, each multiplying row i
// and column i of the symmetric `af` by target_i / (Σ_j af_ij / A_i) (the diagonal once), until a sweep
// starts with every row within `maxRowError` of its target, at most `maxIterations` sweeps. It is
// iterative proportional fitting, not least squares: symmetry (reciprocity) is kept exactly, rows
// converge. `af` must be symmetric (FF_CHECK); a row that sums to zero cannot be scaled and throws
// InputError(source, 0, ...) naming the surface (1-based), since it cannot belong to an enclosure.
NormalizeResult normalizeEnclosure(Matrix& af, std::span<const double> area, std::span<const double> target,
                                   double maxRowError, int maxIterations, const std::string& source = "");

// Hottel & Sarofim's total interchange areas (Radiative Transfer, 1967, pp. 84-86) of grey diffuse
// surfaces with emissivities 0 < emit_i < 1: SS = diag(εA) F (I − diag(ρ) F)^-1 diag(ε), ρ = 1 − ε,
// from the symmetric positive definite M = diag(A/ρ) − AF that View3D's IntFac factors:
// SS = diag(ε) AF M^-1 diag(Aε/ρ) (Cholesky, double), then symmetrised. IntFac's own form,
// diag(a) M^-1 diag(a) − diag(Aε²/ρ), is the same matrix but cancels digits as ε → 1.
// In an enclosure each row sums to A_i ε_i. `af` symmetric.
Matrix totalInterchangeAreas(const Matrix& af, std::span<const double> area, std::span<const double> emit);

}  // namespace ff
