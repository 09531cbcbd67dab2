// solve: scene → factors (a method, as compute builds it, or the .h5 of an earlier compute) →
// boundary conditions → the radiosity system (solve/radiosity.h) → R.csv, the report, the .vtu.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/row_sink.h"
#include "core/scene_hash.h"
#include "io/scene_loader.h"
#include "io/vtu_writer.h"
#include "methods/run_report.h"
#include "solve/boundary_conditions.h"
#include "solve/radiosity.h"
#ifdef FF_WITH_HDF5
#include "h5/h5_matrix.h"
#endif

namespace ff::cli {

namespace {

// Without --method: adaptive's tolerance where patches may hide one another. Its rows then sum to 1
// within 1e-13 on builtin:cube?n=2&box=0.3 (1.5 s), so closed scenes balance to about that.
constexpr double kSolveTolerance = 1e-10;

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A CSV field: quoted where it holds a comma, a quote, a line end or edge spaces.
std::string csvField(const std::string& s) {
    const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                       (!s.empty() && (s.front() == ' ' || s.back() == ' ' || s.front() == '\t' || s.back() == '\t'));
    if (!quote) return s;
    std::string q = "\"";
    for (const char c : s) {
        if (c == '"') q.push_back('"');
        q.push_back(c);
    }
    q.push_back('"');
    return q;
}

void appendNumber(std::string& out, double v) {
    char buf[32];
    const int len = std::snprintf(buf, sizeof buf, "%.17g", v);
    out.append(buf, size_t(len));
}

// The factors of the run: a dense or a sparse matrix, and what made them.
struct Factors {
    Matrix dense;
    SparseMatrix sparse;
    bool isSparse = false;
    nlohmann::json report;
    std::string line;  // the console's
    std::vector<std::string> warnings;
};

#ifdef FF_WITH_HDF5
Factors readFactors(const std::string& path, const Scene& scene) {
    Hdf5Matrix h = readHdf5Matrix(path);
    nlohmann::json identity;
    try {
        identity = nlohmann::json::parse(h.identity);
    } catch (const nlohmann::json::exception&) {
        throw InputError(path, 0, "its identity attribute is not JSON: not a matrix of formfactor compute");
    }
    const std::string hash = identity.value("scene_hash", std::string());
    const size_t patches = identity.value("patches", size_t(0));
    if (hash != sceneHashString(scene) || patches != scene.patches.size() || h.f.n != scene.patches.size())
        throw InputError(path, 0,
                         "holds the factors of another scene: " + identity.value("scene_source", std::string("?")) +
                             " (" + std::to_string(h.f.n) + " patches, scene hash " + hash + "), not of " +
                             scene.source + " (" + std::to_string(scene.patches.size()) + " patches, scene hash " +
                             sceneHashString(scene) + ")");
    Factors f;
    f.sparse = std::move(h.f);
    f.isSparse = true;
    f.report = {{"source", "matrix"}, {"matrix", path}, {"identity", identity}};
    f.line = "from " + path + " (" + identity.value("method", std::string("?")) + ")";
    return f;
}
#endif

Factors computeFactors(SolveArgs& a, const Scene& scene, bool quiet) {
    ComputeArgs& m = a.factors;
    std::string choice = "given";
    if (!a.methodGiven) choice = chooseExactFactors(m, scene, kSolveTolerance);
    if (m.toleranceGiven && m.method != "auto" && m.method != "adaptive")
        throw InputError("--tolerance", 0,
                         "applies to --method auto and adaptive only (the factors here come from " + m.method + ")");
    if (m.sparse && m.method != "adaptive")
        throw InputError("--sparse", 0, "applies to --method adaptive only (the other methods fill the dense matrix)");
    if (m.obstructedTest != "sum" && m.method != "adaptive")
        throw InputError("--obstructed-test", 0, "applies to --method adaptive only (the factors here come from " +
                                                     m.method + ")");
    MethodSpec spec = methodSpec(m);
    Progress progress(!quiet, "rows");
    spec.progress = [&](size_t done, size_t total) { progress(done, total); };
    const std::unique_ptr<MatrixMethod> method = makeMethod(spec);
    DenseSink dense;
    SparseSink sparse;
    method->run(scene, m.sparse ? static_cast<RowSink&>(sparse) : static_cast<RowSink&>(dense));
    const MethodReport& r = method->report();
    Factors f;
    f.isSparse = m.sparse;
    f.dense = std::move(dense.f);
    f.sparse = std::move(sparse.f);
    f.warnings = r.warnings;
    f.report = {{"source", "method"},         {"method", m.method},         {"choice", choice},
                {"parameters", r.parameters}, {"visibility", r.visibility}, {"method_report", r.fragment}};
    f.line = m.method + r.detail + (a.methodGiven ? "" : " (no --method: " + choice + ")");
    return f;
}

LinearSolver linearSolver(const std::string& name) {
    if (name == "lu") return LinearSolver::DenseLu;
    if (name == "bicgstab") return LinearSolver::Iterative;
    return LinearSolver::Auto;
}

void writeResults(const std::string& path, const Scene& scene, const RadiosityProblem& p, const RadiositySolution& s) {
    std::string out = "patch,surface,area,emissivity,temperature,radiosity,flux\n";
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        out += std::to_string(i) + "," + csvField(p.surfaceNames[i]) + ",";
        appendNumber(out, p.areas[i]);
        // Patches that exchange nothing (obstruction-only, a base with no net area) have no values.
        if (p.exchanges[i]) {
            for (const double v : {p.conditions[i].emissivity, s.temperature[i], s.radiosity[i], s.flux[i]}) {
                out.push_back(',');
                appendNumber(out, v);
            }
        } else {
            out += ",,,,";
        }
        out.push_back('\n');
    }
    writeFileAtomically(path, out);
}

// Per surface: area, power Σ A q (W), the temperatures of its patches.
nlohmann::json surfaceTable(const Scene& scene, const RadiosityProblem& p, const RadiositySolution& s) {
    nlohmann::json table = nlohmann::json::array();
    for (size_t k = 0; k < scene.surfaces.size(); ++k) {
        double area = 0.0, power = 0.0, tMin = 0.0, tMax = 0.0;
        size_t patches = 0;
        for (size_t i = 0; i < scene.patches.size(); ++i) {
            if (size_t(scene.patches[i].surface) != k || !p.exchanges[i]) continue;
            area += p.areas[i];
            power += p.areas[i] * s.flux[i];
            tMin = patches ? std::min(tMin, s.temperature[i]) : s.temperature[i];
            tMax = patches ? std::max(tMax, s.temperature[i]) : s.temperature[i];
            ++patches;
        }
        if (patches == 0) continue;
        const SurfaceCondition* c = nullptr;
        for (size_t i = 0; i < scene.patches.size() && !c; ++i)
            if (size_t(scene.patches[i].surface) == k) c = &p.conditions[i];
        table.push_back({{"surface", scene.surfaces[k]},
                         {"patches", patches},
                         {"area_m2", area},
                         {"emissivity", c->emissivity},
                         {"given", c->temperatureGiven ? "temperature" : "flux"},
                         {"power_w", power},
                         {"mean_flux_w_m2", power / area},
                         {"temperature_k", {{"min", tMin}, {"max", tMax}}}});
    }
    return table;
}

// What can be refused before any work: the output names, the ambient, --matrix and its company.
void checkOptions(const SolveArgs& a) {
    if (!a.vtu.empty() && !endsWith(a.vtu, ".vtu")) throw InputError(a.vtu, 0, "--vtu writes VTK XML: name it *.vtu");
    if (!(a.ambient >= 0.0) || !std::isfinite(a.ambient))
        throw InputError("--ambient", 0, "the surroundings' temperature must be finite and >= 0 K");
    if (a.matrix.empty()) return;
    if (!a.methodOptionsGiven.empty()) {
        std::string given;
        for (const std::string& o : a.methodOptionsGiven) given += (given.empty() ? "" : ", ") + o;
        throw InputError("--matrix", 0,
                         "takes the factors from " + a.matrix + ", so no method is run: leave out " + given);
    }
    if (!endsWith(a.matrix, ".h5"))
        throw InputError(a.matrix, 0,
                         "--matrix reads the .h5 of `formfactor compute --output F.h5`, the one "
                         "matrix file that records the scene it belongs to");
#ifdef FF_LIGHT_BUILD
    throw NeedsFullBuild{"HDF5"};
#endif
#ifndef FF_WITH_HDF5
    throw InputError(a.matrix, 0,
                     "this formfactor was built without HDF5, so --matrix F.h5 is not available "
                     "(install libhdf5-dev: scripts/setup.sh)");
#endif
}

void writeResultVtu(const std::string& path, VtuEncoding encoding, const Scene& scene, const RadiosityProblem& p,
                    const RadiositySolution& s) {
    std::vector<double> emissivity(scene.patches.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; i < scene.patches.size(); ++i)
        if (p.exchanges[i]) emissivity[i] = p.conditions[i].emissivity;
    const std::vector<VtuField> fields{
        {"area", p.areas},          {"emissivity", emissivity}, {"temperature", s.temperature},
        {"radiosity", s.radiosity}, {"flux", s.flux},           {"irradiation", s.irradiation}};
    writeVtu(path, scene, fields, encoding);
}

double relativeImbalance(const EnergyBalance& e) {
    return e.leaving > 0.0 ? e.imbalance / e.leaving : 0.0;
}

nlohmann::json solveReport(const SolveArgs& a, const Scene& scene, const Factors& factors, const RadiositySolution& s,
                           const nlohmann::json& surfaces) {
    nlohmann::json report;
    report["formfactor_version"] = FF_VERSION;
    report["command"] = "solve";
    report["scene"] = sceneJson(scene);
    report["factors"] = factors.report;
    report["boundary"] = a.boundary;
    report["ambient_temperature_k"] = a.ambient;
    report["stefan_boltzmann"] = kStefanBoltzmann;
    report["solver"] = {{"name", s.solver},
                        {"unknowns", s.unknowns},
                        {"iterations", s.iterations},
                        {"residual", s.residual},
                        {"residual_definition", "max_i |b - M J|_i / max_i |b_i|, M = I - diag(c) F"}};
    report["row_sum"] = {{"min", s.minRowSum}, {"max", s.maxRowSum}};
    report["opening_m2"] = s.opening;
    report["energy_balance_w"] = {
        {"leaving", s.energy.leaving},
        {"net", s.energy.net},
        {"to_surroundings", s.energy.toSurroundings},
        {"imbalance", s.energy.imbalance},
        {"imbalance_relative", relativeImbalance(s.energy)},
        {"definition",
         "net = sum A_i q_i; to_surroundings = sum A_i max(0, 1 - row sum_i) (J_i - sigma T_amb^4); "
         "imbalance = net - to_surroundings; relative to leaving = sum A_i J_i"}};
    report["surfaces"] = surfaces;
    report["output"] = a.output;
    report["vtu"] = a.vtu;
    return report;
}

void printSummary(const SolveArgs& a, const Scene& scene, const Factors& factors, const RadiositySolution& s,
                  const nlohmann::json& surfaces) {
    std::printf("scene      %s (%zu patches, %zu surfaces)\n", scene.source.c_str(), scene.patches.size(),
                scene.surfaces.size());
    std::printf("factors    %s\n", factors.line.c_str());
    std::printf("solver     %s, %zu unknowns%s, residual %.3g\n", s.solver.c_str(), s.unknowns,
                s.iterations ? (", " + std::to_string(s.iterations) + " iterations").c_str() : "", s.residual);
    std::printf("row sums   min %.17g  max %.17g (opening %.3g m², surroundings at %g K)\n", s.minRowSum, s.maxRowSum,
                s.opening, a.ambient);
    std::printf("energy     net %.10g W, to surroundings %.10g W, imbalance %.3g W (%.3g of %.6g W leaving)\n",
                s.energy.net, s.energy.toSurroundings, s.energy.imbalance, relativeImbalance(s.energy),
                s.energy.leaving);
    // The first surfaces on the console; all of them in the report.
    constexpr size_t kShown = 20;
    for (size_t k = 0; k < std::min(surfaces.size(), kShown); ++k) {
        const nlohmann::json& row = surfaces[k];
        const double tMin = row["temperature_k"]["min"], tMax = row["temperature_k"]["max"];
        char range[64] = "";
        if (tMax != tMin) std::snprintf(range, sizeof range, "..%.6g", tMax);
        std::printf("surface    %-12s %-11s eps %-6g T %.6g%s K, %.10g W (%.6g W/m²)\n",
                    row["surface"].get<std::string>().c_str(), row["given"].get<std::string>().c_str(),
                    row["emissivity"].get<double>(), tMin, range, row["power_w"].get<double>(),
                    row["mean_flux_w_m2"].get<double>());
    }
    if (surfaces.size() > kShown) std::printf("surface    ... %zu more in the report\n", surfaces.size() - kShown);
    if (!a.output.empty()) std::printf("results    %s\n", a.output.c_str());
    if (!a.vtu.empty()) std::printf("vtu        %s\n", a.vtu.c_str());
    if (!a.report.empty()) std::printf("report     %s\n", a.report.c_str());
}

}  // namespace

int runSolve(const SolveArgs& args) {
    const auto t0 = Clock::now();
    SolveArgs a = args;
    checkOptions(a);
    const VtuEncoding vtuEncoding = vtuEncodingFromName(a.vtuFormat, "--vtu-format");
    ReadOptions readOptions;
    readOptions.strictPlanarity = a.factors.strictPlanarity;
    const Scene scene = loadScene(a.factors.scene, readOptions);
    std::vector<std::string> warnings = scene.warnings;
    const BoundaryConditions bc = readBoundaryConditions(a.boundary, scene);
    const RadiosityProblem problem = radiosityProblem(scene, bc, a.ambient);
    const double tLoad = secondsSince(t0);

    const auto t1 = Clock::now();
    Factors factors;
#ifdef FF_WITH_HDF5
    if (!a.matrix.empty()) factors = readFactors(a.matrix, scene);
#endif
    if (a.matrix.empty()) factors = computeFactors(a, scene, a.quiet);
    for (const std::string& w : factors.warnings) warnings.push_back(w);
    const double tFactors = secondsSince(t1);

    const auto t2 = Clock::now();
    const LinearSolver solver = linearSolver(a.solver);
    const RadiositySolution s = factors.isSparse ? solveRadiosity(factors.sparse, problem, solver)
                                                 : solveRadiosity(factors.dense, problem, solver);
    for (const std::string& w : s.warnings) warnings.push_back(w);
    const double tSolve = secondsSince(t2);

    const auto t3 = Clock::now();
    if (!a.output.empty()) writeResults(a.output, scene, problem, s);
    if (!a.vtu.empty()) writeResultVtu(a.vtu, vtuEncoding, scene, problem, s);
    const double tWrite = secondsSince(t3);

    const nlohmann::json surfaces = surfaceTable(scene, problem, s);
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!a.report.empty()) {
        nlohmann::json report = solveReport(a, scene, factors, s, surfaces);
        report["timings_s"] = {
            {"load", tLoad}, {"factors", tFactors}, {"solve", tSolve}, {"write", tWrite}, {"total", secondsSince(t0)}};
        report["warnings"] = warnings;
        writeFileAtomically(a.report, report.dump(2) + "\n");
    }
    if (!a.quiet) printSummary(a, scene, factors, s, surfaces);
    return 0;
}

}  // namespace ff::cli
