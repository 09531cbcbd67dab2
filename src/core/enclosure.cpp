// NormAF after NREL/View3D-3.2 src/viewpp.c (Walton): the same sweep order, stopping rule and
// diagonal treatment, on a full symmetric matrix in double instead of View3D's lower triangle (the two
// mirror entries get the same product, so symmetry stays exact). Total interchange areas after
// Hottel & Sarofim (1967) as View3D's IntFac forms them, with a Cholesky factorisation of our own.
#include "core/enclosure.h"

#include <cmath>
#include <vector>

#include "core/error.h"

namespace ff {

NormalizeResult normalizeEnclosure(Matrix& af, std::span<const double> area, std::span<const double> target,
                                   double maxRowError, int maxIterations, const std::string& source) {
    const size_t n = af.n;
    FF_CHECK(area.size(), ==, n);
    FF_CHECK(target.size(), ==, n);
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < i; ++j) FF_CHECK(af(i, j), ==, af(j, i));
    NormalizeResult r;
    double worst = 1.0;
    for (r.iterations = 0; r.iterations < maxIterations && worst > maxRowError; ++r.iterations) {
        worst = 0.0;
        for (size_t m = 0; m < n; ++m) {
            double sum = 0.0;
            for (size_t j = 0; j < n; ++j) sum += af(m, j);
            if (!(sum > 0.0))
                throw InputError(source, 0,
                                 "surface " + std::to_string(m + 1) +
                                     " sees nothing (its row sums to 0), so the surfaces are no enclosure: "
                                     "normalisation (encl=1) needs every surface to see another");
            const double rowF = sum / area[m];
            worst = std::max(worst, std::abs(rowF - target[m]));
            const double scale = target[m] / rowF;
            for (size_t j = 0; j < n; ++j) {
                af(m, j) *= scale;
                if (j != m) af(j, m) *= scale;
            }
        }
    }
    r.maxRowError = worst;
    r.converged = worst <= maxRowError;
    return r;
}

Matrix totalInterchangeAreas(const Matrix& af, std::span<const double> area, std::span<const double> emit) {
    const size_t n = af.n;
    FF_CHECK(area.size(), ==, n);
    FF_CHECK(emit.size(), ==, n);
    std::vector<double> a(n);
    Matrix m(n);
    for (size_t i = 0; i < n; ++i) {
        FF_CHECK(emit[i], >, 0.0);
        FF_CHECK(emit[i], <, 1.0);
        const double rho = 1.0 - emit[i];
        a[i] = area[i] * emit[i] / rho;
        for (size_t j = 0; j < n; ++j) m(i, j) = (i == j ? area[i] / rho : 0.0) - af(i, j);
    }
    // Cholesky M = L Lᵀ (M is symmetric and diagonally dominant: A_i/ρ_i > A_i ≥ Σ_j AF_ij).
    Matrix l(n);
    for (size_t j = 0; j < n; ++j) {
        double d = m(j, j);
        for (size_t k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
        FF_CHECK(d, >, 0.0);
        l(j, j) = std::sqrt(d);
        for (size_t i = j + 1; i < n; ++i) {
            double s = m(i, j);
            for (size_t k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
            l(i, j) = s / l(j, j);
        }
    }
    // X = M^-1 diag(a), column by column: L Lᵀ x = a_c e_c.
    Matrix x(n);
    std::vector<double> y(n);
    for (size_t c = 0; c < n; ++c) {
        for (size_t i = 0; i < n; ++i) {
            double s = i == c ? a[c] : 0.0;
            for (size_t k = 0; k < i; ++k) s -= l(i, k) * y[k];
            y[i] = s / l(i, i);
        }
        for (size_t i = n; i-- > 0;) {
            double s = y[i];
            for (size_t k = i + 1; k < n; ++k) s -= l(k, i) * y[k];
            y[i] = s / l(i, i);
        }
        for (size_t i = 0; i < n; ++i) x(i, c) = y[i];
    }
    // SS = diag(ε) AF X: the same as View3D's diag(a) M^-1 diag(a) − diag(Aε²/ρ) (since diag(a) D^-1 = diag(ε)
    // and M^-1 = D^-1 + D^-1 AF M^-1, D = diag(A/ρ)), without its subtraction, which cancels three digits
    // at ε = 0.999 (self term ~ A/ρ against a result ~ A).
    Matrix ss(n);
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < n; ++k) {
            const double g = emit[i] * af(i, k);
            if (g == 0.0) continue;
            for (size_t j = 0; j < n; ++j) ss(i, j) += g * x(k, j);
        }
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < i; ++j) ss(i, j) = ss(j, i) = 0.5 * (ss(i, j) + ss(j, i));
    return ss;
}

}  // namespace ff
