#include "core/message_number.h"
#include "solve/radiosity.h"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/coincidence.h"
#include "core/error.h"

namespace ff {
namespace {

constexpr size_t kNone = std::numeric_limits<size_t>::max();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// BiCGSTAB stops at this relative residual: a few units of roundoff of a well-conditioned system
// (M = I − diag(c) F has spectral radius of diag(c) F at most 1).
constexpr double kIterativeTolerance = 1e-14;

// Row i of F as its nonzeros (j, F_ij), for a dense or a sparse matrix.
struct DenseRows {
    const Matrix& f;
    size_t size() const { return f.n; }
    template <class Visit>
    void forEach(size_t i, Visit visit) const {
        const std::span<const double> row = f.row(i);
        for (size_t j = 0; j < row.size(); ++j)
            if (row[j] != 0.0) visit(j, row[j]);
    }
};
struct SparseRows {
    const SparseMatrix& f;
    size_t size() const { return f.n; }
    template <class Visit>
    void forEach(size_t i, Visit visit) const {
        for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k) visit(size_t(f.column[k]), f.value[k]);
    }
};

// Rows of F that exceed 1 by more than kRowExcess: the warning of both systems.
std::string rowExcessWarning(double maxRowSum, const std::string& consequence) {
    std::string w = "rows of F sum to up to ";
    w += messageNumber(maxRowSum);
    w += ", more than 1: those patches send out more than leaves them";
    w += consequence;
    w += "; unoccluded factors of a scene whose patches hide one another do this: use a method with visibility "
         "(adaptive)";
    return w;
}

size_t findRoot(std::vector<size_t>& parent, size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
}

// The system M J = b over the unknowns (patches that take part): M = I − diag(c) F, with c_k = 1 − ε
// for a given temperature and 1 for a given flux.
struct System {
    std::vector<size_t> patchOf;    // unknown k -> patch
    std::vector<size_t> unknownOf;  // patch -> unknown k, or kNone
    std::vector<double> c, b, opening, rowSum;
};

template <class Rows>
System buildSystem(const Rows& rows, const RadiosityProblem& p) {
    const size_t n = rows.size();
    System s;
    s.unknownOf.assign(n, kNone);
    for (size_t i = 0; i < n; ++i) {
        if (!p.exchanges[i]) continue;
        s.unknownOf[i] = s.patchOf.size();
        s.patchOf.push_back(i);
    }
    const size_t m = s.patchOf.size();
    const double ambient = kStefanBoltzmann * std::pow(p.ambientTemperature, 4);
    s.c.resize(m), s.b.resize(m), s.opening.resize(m), s.rowSum.resize(m);
    for (size_t k = 0; k < m; ++k) {
        const size_t i = s.patchOf[k];
        // Only the patches that take part receive: what goes to the others leaves the scene.
        double sum = 0.0;
        rows.forEach(i, [&](size_t j, double v) {
            if (s.unknownOf[j] != kNone) sum += v;
        });
        s.rowSum[k] = sum;
        s.opening[k] = std::max(0.0, 1.0 - sum);
        const SurfaceCondition& bc = p.conditions[i];
        if (bc.temperatureGiven) {
            s.c[k] = 1.0 - bc.emissivity;
            s.b[k] = bc.emissivity * kStefanBoltzmann * std::pow(bc.temperature, 4) + s.c[k] * s.opening[k] * ambient;
        } else {
            s.c[k] = 1.0;
            s.b[k] = bc.flux + s.opening[k] * ambient;
        }
    }
    return s;
}

// Every part of the scene (patches linked by nonzero factors either way) needs a temperature or an
// opening: with fluxes alone in a closed part, J is fixed only up to a constant (M is singular).
template <class Rows>
void checkEveryPartIsFixed(const Rows& rows, const RadiosityProblem& p, const System& s) {
    const size_t m = s.patchOf.size();
    std::vector<size_t> parent(m);
    std::iota(parent.begin(), parent.end(), size_t(0));
    for (size_t k = 0; k < m; ++k) {
        rows.forEach(s.patchOf[k], [&](size_t j, double) {
            if (s.unknownOf[j] == kNone) return;
            const size_t a = findRoot(parent, k), b = findRoot(parent, s.unknownOf[j]);
            if (a != b) parent[std::max(a, b)] = std::min(a, b);
        });
    }
    std::vector<double> area(m, 0.0), opening(m, 0.0);
    std::vector<bool> fixed(m, false);
    for (size_t k = 0; k < m; ++k) {
        const size_t r = findRoot(parent, k), i = s.patchOf[k];
        area[r] += p.areas[i];
        opening[r] += p.areas[i] * s.opening[k];
        if (p.conditions[i].temperatureGiven) fixed[r] = true;
    }
    for (size_t k = 0; k < m; ++k) {
        if (findRoot(parent, k) != k || fixed[k] || opening[k] > kClosedOpening * area[k]) continue;
        std::string names;
        size_t count = 0;
        for (size_t q = 0; q < m; ++q) {
            if (findRoot(parent, q) != k) continue;
            const std::string& name = p.surfaceNames[s.patchOf[q]];
            if (names.find("'" + name + "'") != std::string::npos) continue;
            if (++count <= 8) names += std::string(count > 1 ? ", " : "") + "'" + name + "'";
        }
        if (count > 8) names += ", ...";
        throw InputError(p.source, 0,
                         "the part of the scene made of surfaces " + names + " is closed (open by " +
                             messageNumber(opening[k] / area[k]) +
                             " of its area) and has fluxes only: its temperatures "
                             "are fixed only up to a constant, and its fluxes must add to zero; give one of its "
                             "surfaces a temperature");
    }
}

std::vector<double> denseLu(const System& s, const auto& rows) {
    const size_t m = s.patchOf.size();
    const auto size = Eigen::Index(m);
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(size, size);
    for (size_t k = 0; k < m; ++k)
        rows.forEach(s.patchOf[k], [&](size_t j, double v) {
            if (s.unknownOf[j] != kNone) a(Eigen::Index(k), Eigen::Index(s.unknownOf[j])) -= s.c[k] * v;
        });
    const Eigen::Map<const Eigen::VectorXd> b(s.b.data(), size);
    const Eigen::VectorXd j = Eigen::PartialPivLU<Eigen::MatrixXd>(a).solve(b);
    return {j.data(), j.data() + m};
}

std::vector<double> iterative(const System& s, const auto& rows, RadiositySolution& out) {
    const size_t m = s.patchOf.size();
    const auto size = Eigen::Index(m);
    // Eigen's sparse matrices index with int; a scene's patch count is far below 2^31.
    std::vector<Eigen::Triplet<double>> entries;
    for (size_t k = 0; k < m; ++k) {
        entries.emplace_back(int(k), int(k), 1.0);
        rows.forEach(s.patchOf[k], [&](size_t j, double v) {
            if (s.unknownOf[j] != kNone) entries.emplace_back(int(k), int(s.unknownOf[j]), -s.c[k] * v);
        });
    }
    Eigen::SparseMatrix<double, Eigen::RowMajor> a(size, size);
    a.setFromTriplets(entries.begin(), entries.end());  // duplicates (a diagonal F_ii) are summed
    entries.clear();
    entries.shrink_to_fit();
    const Eigen::Map<const Eigen::VectorXd> b(s.b.data(), size);
    Eigen::BiCGSTAB<decltype(a), Eigen::DiagonalPreconditioner<double>> solver;
    solver.setTolerance(kIterativeTolerance);
    solver.compute(a);
    // First guess J = b: what each patch emits (a flux patch: its flux), the answer for black patches.
    Eigen::VectorXd j = solver.solveWithGuess(b, b);
    out.iterations = size_t(solver.iterations());
    out.solver = "BiCGSTAB (Eigen, diagonal preconditioner, relative residual 1e-14)";
    if (solver.info() != Eigen::Success) {
        // BiCGSTAB can stall (a breakdown of its recurrences): a sparse direct solve instead.
        const Eigen::SparseMatrix<double> ac = a;  // SparseLU factors column-major
        Eigen::SparseLU<decltype(ac), Eigen::COLAMDOrdering<int>> lu;
        lu.compute(ac);
        if (lu.info() != Eigen::Success)
            throw InputError(out.solver + " did not converge and SparseLU failed: " + lu.lastErrorMessage());
        j = lu.solve(b);
        out.solver =
            "SparseLU (Eigen, COLAMD ordering), after BiCGSTAB stalled at relative residual " + messageNumber(solver.error());
        out.warnings.push_back("BiCGSTAB did not converge (" + std::to_string(out.iterations) +
                               " iterations); solved with SparseLU");
    }
    return {j.data(), j.data() + m};
}

// Patch i's flux and temperature from its irradiation h: the one given, and the other from it.
void fluxAndTemperature(const RadiosityProblem& p, size_t i, double h, RadiositySolution& out) {
    const SurfaceCondition& bc = p.conditions[i];
    if (bc.temperatureGiven) {
        out.temperature[i] = bc.temperature;
        // ε(σT⁴ − H) rather than J − H: no cancellation where ε is small and J ≈ H.
        out.flux[i] = bc.emissivity * (kStefanBoltzmann * std::pow(bc.temperature, 4) - h);
        return;
    }
    out.flux[i] = bc.flux;
    double emitted = h + bc.flux / bc.emissivity;  // σT⁴
    // A flux that leaves exactly what a patch at 0 K would comes out a rounding below zero.
    const double scale = std::abs(h) + std::abs(bc.flux / bc.emissivity);
    if (emitted < 0.0 && emitted >= -1e-12 * scale) emitted = 0.0;
    if (emitted < 0.0)
        throw InputError(p.source, bc.line,
                         "the flux " + messageNumber(bc.flux) + " W/m² of surface '" + p.surfaceNames[i] +
                             "' asks for a negative T^4 at patch " + std::to_string(i) +
                             ": σT^4 = H + q/ε = " + messageNumber(emitted) + " W/m² with the irradiation H = " + messageNumber(h) +
                             " W/m² it receives (a surface at 0 K loses only εH)");
    out.temperature[i] = std::pow(emitted / kStefanBoltzmann, 0.25);
}

// Everything but the solver's own fields from J: per patch H, q, T; the residual, row sums, energy.
template <class Rows>
void fillSolution(const Rows& rows, const RadiosityProblem& p, const System& s, const std::vector<double>& j,
                  RadiositySolution& out) {
    const size_t n = rows.size(), m = s.patchOf.size();
    const double ambient = kStefanBoltzmann * std::pow(p.ambientTemperature, 4);
    out.radiosity.assign(n, kNaN), out.irradiation.assign(n, kNaN), out.flux.assign(n, kNaN);
    out.temperature.assign(n, kNaN);
    out.minRowSum = std::numeric_limits<double>::infinity();
    out.maxRowSum = -out.minRowSum;
    double maxResidual = 0.0, maxB = 0.0;
    for (size_t k = 0; k < m; ++k) {
        const size_t i = s.patchOf[k];
        double received = 0.0;
        rows.forEach(i, [&](size_t col, double v) {
            if (s.unknownOf[col] != kNone) received += v * j[s.unknownOf[col]];
        });
        maxResidual = std::max(maxResidual, std::abs(s.b[k] - (j[k] - s.c[k] * received)));
        maxB = std::max(maxB, std::abs(s.b[k]));
        const double h = received + s.opening[k] * ambient;
        out.radiosity[i] = j[k];
        out.irradiation[i] = h;
        fluxAndTemperature(p, i, h, out);
        out.minRowSum = std::min(out.minRowSum, s.rowSum[k]);
        out.maxRowSum = std::max(out.maxRowSum, s.rowSum[k]);
        const double a = p.areas[i];
        out.opening += a * s.opening[k];
        out.energy.leaving += a * j[k];
        out.energy.net += a * out.flux[i];
        out.energy.toSurroundings += a * s.opening[k] * (j[k] - ambient);
    }
    out.energy.imbalance = out.energy.net - out.energy.toSurroundings;
    out.residual = maxB > 0.0 ? maxResidual / maxB : maxResidual;
}

template <class Rows>
RadiositySolution solve(const Rows& rows, const RadiosityProblem& p, LinearSolver solver) {
    const size_t n = rows.size();
    FF_CHECK(p.areas.size(), ==, n);
    FF_CHECK(p.exchanges.size(), ==, n);
    FF_CHECK(p.conditions.size(), ==, n);
    FF_CHECK(p.surfaceNames.size(), ==, n);
    const System s = buildSystem(rows, p);
    const size_t m = s.patchOf.size();
    if (m == 0) throw InputError(p.source, 0, "no patch of the scene exchanges radiation (all obstruction-only)");
    checkEveryPartIsFixed(rows, p, s);

    RadiositySolution out;
    out.unknowns = m;
    const bool dense = solver == LinearSolver::DenseLu || (solver == LinearSolver::Auto && m <= kDenseSolveLimit);
    std::vector<double> j;
    if (dense) {
        j = denseLu(s, rows);
        out.solver = "dense LU with partial pivoting (Eigen)";
    } else {
        j = iterative(s, rows, out);
    }
    fillSolution(rows, p, s, j, out);
    if (out.maxRowSum > 1.0 + kRowExcess)
        out.warnings.push_back(rowExcessWarning(
            out.maxRowSum, ", so the energy does not balance (imbalance " + messageNumber(out.energy.imbalance) + " W)"));
    return out;
}

}  // namespace

RadiosityProblem radiosityProblem(const Scene& scene, const BoundaryConditions& bc, double ambientTemperature) {
    FF_CHECK(bc.surfaces.size(), ==, scene.surfaces.size());
    if (!(ambientTemperature >= 0.0) || !std::isfinite(ambientTemperature))
        throw InputError::ofParameter("ambient temperature",
                                      "must be a finite temperature >= 0 K, got " + messageNumber(ambientTemperature));
    RadiosityProblem p;
    p.areas = separatedAreas(scene);
    p.source = bc.source;
    p.ambientTemperature = ambientTemperature;
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& patch = scene.patches[i];
        p.exchanges.push_back(!patch.obstruction && p.areas[i] > 0.0);
        p.conditions.push_back(bc.surfaces[size_t(patch.surface)]);
        p.surfaceNames.push_back(scene.surfaces[size_t(patch.surface)]);
    }
    return p;
}

RadiositySolution solveRadiosity(const Matrix& f, const RadiosityProblem& problem, LinearSolver solver) {
    return solve(DenseRows{f}, problem, solver);
}

RadiositySolution solveRadiosity(const SparseMatrix& f, const RadiosityProblem& problem, LinearSolver solver) {
    return solve(SparseRows{f}, problem, solver);
}

LightSolution solveLight(const Matrix& f, const LightProblem& problem, LinearSolver solver) {
    const size_t n = f.n;
    FF_CHECK(problem.reflectance.size(), ==, n);
    FF_CHECK(problem.emission.size(), ==, n);
    FF_CHECK(problem.exchanges.size(), ==, n);
    const DenseRows rows{f};
    System s;
    s.unknownOf.assign(n, kNone);
    for (size_t i = 0; i < n; ++i) {
        if (!problem.exchanges[i]) continue;
        FF_CHECK(problem.reflectance[i] >= 0.0 && problem.reflectance[i] < 1.0, ==, true);
        FF_CHECK(problem.emission[i] >= 0.0, ==, true);
        s.unknownOf[i] = s.patchOf.size();
        s.patchOf.push_back(i);
    }
    LightSolution out;
    out.radiosity.assign(n, 0.0);
    const size_t m = s.patchOf.size();
    if (m == 0) return out;
    for (const size_t i : s.patchOf) {
        s.c.push_back(problem.reflectance[i]);
        s.b.push_back(problem.emission[i]);
        double sum = 0.0;
        rows.forEach(i, [&](size_t j, double v) {
            if (s.unknownOf[j] != kNone) sum += v;
        });
        out.maxRowSum = std::max(out.maxRowSum, sum);
    }
    std::vector<double> b;
    const bool dense = solver == LinearSolver::DenseLu || (solver == LinearSolver::Auto && m <= kDenseSolveLimit);
    if (dense) {
        b = denseLu(s, rows);
        out.solver = "dense LU with partial pivoting (Eigen)";
    } else {
        RadiositySolution iterations;
        b = iterative(s, rows, iterations);
        out.solver = iterations.solver;
        out.iterations = iterations.iterations;
        out.warnings = iterations.warnings;
    }
    double maxResidual = 0.0, maxE = 0.0;
    for (size_t k = 0; k < m; ++k) {
        double received = 0.0;
        rows.forEach(s.patchOf[k], [&](size_t j, double v) {
            if (s.unknownOf[j] != kNone) received += v * b[s.unknownOf[j]];
        });
        maxResidual = std::max(maxResidual, std::abs(s.b[k] - (b[k] - s.c[k] * received)));
        maxE = std::max(maxE, s.b[k]);
        out.radiosity[s.patchOf[k]] = b[k];
    }
    out.residual = maxE > 0.0 ? maxResidual / maxE : maxResidual;
    if (out.maxRowSum > 1.0 + kRowExcess)
        out.warnings.push_back(rowExcessWarning(out.maxRowSum, ", so the scene is lit brighter than it can be"));
    return out;
}

}  // namespace ff
