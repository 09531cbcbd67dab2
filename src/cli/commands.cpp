// The formfactor command line: option parsing and output only; the work is in ff::core.
#include "cli/commands.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analytic/adaptive.h"
#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "core/coincidence.h"
#include "core/error.h"
#include "core/matrix.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "core/scene_hash.h"
#include "io/matrix_writer.h"
#include "io/scene_loader.h"
#include "view3d/view3d.h"
#include "io/vs3_reader.h"
#include "io/vs3_writer.h"
#include "auto/auto_method.h"
#include "study/study.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EXR
#include "exr/item_buffer_exr.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/malley.h"
#include "rays/visibility.h"
#endif

namespace ff::cli {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Vec3 parseVector(const std::string& text, const std::string& option) {
    std::vector<double> v;
    std::stringstream s(text);
    std::string item;
    while (std::getline(s, item, ',')) {
        try {
            size_t used = 0;
            const double x = std::stod(item, &used);
            while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
            if (used != item.size()) throw std::invalid_argument(item);
            v.push_back(x);
        } catch (const std::exception&) {
            throw InputError(option, 0, "expected X,Y,Z with three numbers, got '" + text + "'");
        }
    }
    if (v.size() != 3) throw InputError(option, 0, "expected X,Y,Z with three numbers, got '" + text + "'");
    for (double x : v) {
        if (!std::isfinite(x)) throw InputError(option, 0, "coordinates must be finite, got '" + text + "'");
    }
    return {v[0], v[1], v[2]};
}

// Progress on a terminal only: rows done, rate, time left.
class Progress {
public:
    Progress(bool enabled, const char* what) : enabled_(enabled && isatty(STDERR_FILENO)), what_(what) {}
    // A new total, or a count below half the last one (threads report a little out of order), starts
    // a new pass: its own clock and rate.
    void operator()(size_t done, size_t total) {
        if (!enabled_) return;
        if (2 * done < lastDone_ || total != lastTotal_) {
            start_ = Clock::now();
            last_ = -1.0;
            lastDone_ = done;
        }
        lastDone_ = std::max(lastDone_, done);
        lastTotal_ = total;
        const double t = secondsSince(start_);
        if (done < total && t - last_ < 0.5) return;
        last_ = t;
        const double rate = double(done) / std::max(t, 1e-9);
        const double left = rate > 0 ? double(total - done) / rate : 0.0;
        std::fprintf(stderr, "\r%s: %zu/%zu, %.1f/s, %.0f s left   ", what_, done, total, rate, left);
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }

private:
    bool enabled_;
    const char* what_;
    Clock::time_point start_ = Clock::now();
    double last_ = -1.0;
    size_t lastDone_ = 0, lastTotal_ = 0;
};

nlohmann::json sceneJson(const Scene& scene) {
    double area = 0.0;
    for (const Patch& p : scene.patches) area += p.area;
    return {{"source", scene.source},
            {"patches", scene.patches.size()},
            {"surfaces", scene.surfaces},
            {"origin", {scene.origin.x, scene.origin.y, scene.origin.z}},
            {"total_area", area}};
}

// A library error about a value names its meaning; the message names the flag that set it.
std::string withFlag(const InputError& e) {
    static const std::pair<const char*, const char*> kFlags[] = {
        {"tolerance", "--tolerance"},       {"resolution", "--resolution"},   {"plane half-width", "--plane-extent"},
        {"GL backend", "--backend"},        {"receiver rule", "--receivers"}, {"dump directory", "--dump-item-buffers"},
        {"suite", "--suite"},               {"output directory", "--output"}};
    if (e.parameter().empty()) return e.what();
    for (const auto& [meaning, flag] : kFlags)
        if (e.parameter() == meaning) return std::string(flag) + ": " + e.message();
    return e.what();
}

// What the reader changed or dropped, and what coincident geometry it found, on stderr.
void printReaderWarnings(const Scene& scene) {
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

// What core/coincidence.h found and did, for the report.
nlohmann::json coincidenceJson(const Scene& scene) {
    const CoincidenceSummary& c = scene.coincidence;
    return {{"twin_pairs", c.twinPairs},
            {"subsurfaces", c.subsurfaces},
            {"explicit_bases", c.explicitBases},
            {"duplicates", c.duplicates},
            {"partial_overlaps", c.partialOverlaps},
            {"meaning",
             "twins (coplanar, facing opposite ways, overlapping) are one opaque sheet, each face exchanging with its "
             "own side; a subsurface (coplanar, same facing, inside its base) replaces its base where they overlap: "
             "the base's row and column are its net part's, and its area the net area"}};
}

std::string coincidenceLine(const Scene& scene) {
    const CoincidenceSummary& c = scene.coincidence;
    std::string s = std::to_string(c.twinPairs) + " back-to-back twin pairs, " + std::to_string(c.subsurfaces) +
                    " subsurfaces (bases given as their net parts)";
    if (c.partialOverlaps > 0) s += ", " + std::to_string(c.partialOverlaps) + " partial overlaps (see warnings)";
    return s;
}

// Options of the item-buffer methods, shared by compute and point.
struct ProjectionArgs {
    int resolution = 128;
    std::string backend = "auto";
    double planeExtent = 10.0;  // measured: the smallest worst-case error at N = 128..512 (README)
    std::string delta = "exact";
};

bool isProjectionMethod(const std::string& m) { return m == "hemicube" || m == "plane"; }

#ifdef FF_WITH_GL
ProjectionOptions projectionOptions(const std::string& method, const ProjectionArgs& a) {
    ProjectionOptions o;
    o.method = method == "plane" ? ProjectionMethod::Plane : ProjectionMethod::Hemicube;
    o.resolution = a.resolution;
    o.planeHalfWidth = a.planeExtent;
    o.rule = a.delta == "exact" ? DeltaRule::Exact : DeltaRule::CentrePoint;
    o.backend = parseGlBackend(a.backend);
    return o;
}
#endif

[[maybe_unused]] [[noreturn]] void noGl(const std::string& method) {
    throw InputError("--method", 0, "this formfactor was built without the GL rasterizers, so --method " + method +
                                        " is not available (install the GL headers: scripts/setup.sh)");
}

[[maybe_unused]] [[noreturn]] void noExr(const std::string& what) {
    throw InputError(what, 0, "this formfactor was built without OpenEXR, so item-buffer dumps are not available "
                              "(install libopenexr-dev: scripts/setup.sh)");
}

// --at and --normal (normalised), shared by point and dump.
struct PointReceiver {
    Vec3 at, normal;
};

PointReceiver parsePointReceiver(const std::string& at, const std::string& normal) {
    PointReceiver r{parseVector(at, "--at"), parseVector(normal, "--normal")};
    const double len = length(r.normal);
    if (!(len > 0.0)) throw InputError("--normal", 0, "the normal must not be the zero vector");
    r.normal /= len;
    return r;
}

// Options of the ray-cast methods (montecarlo, contour+visibility), shared by compute and point.
struct RayArgs {
    int rays = 4096;
    uint64_t seed = 1;
    std::string sampling = "jittered";
    int visibilitySamples = 4;
    std::string errorOutput;
};

bool isRayMethod(const std::string& m) { return m == "montecarlo" || m == "contour+visibility"; }

[[maybe_unused]] [[noreturn]] void noEmbree(const std::string& method) {
    throw InputError("--method", 0, "this formfactor was built without Embree, so --method " + method +
                                        " is not available (install libembree-dev: scripts/setup.sh)");
}

#ifdef FF_WITH_EMBREE
MalleyOptions malleyOptions(const RayArgs& a) {
    MalleyOptions o;
    o.rays = a.rays;
    o.seed = a.seed;
    o.stratification = a.sampling == "independent" ? Stratification::Independent : Stratification::Jittered;
    return o;
}

nlohmann::json sigmaJson(const Matrix& sigma) {
    double max = 0.0, sum = 0.0;
    for (double v : sigma.values) {
        max = std::max(max, v);
        sum += v;
    }
    return {{"max", max}, {"mean", sigma.values.empty() ? 0.0 : sum / double(sigma.values.size())}};
}
#endif

// --error-output: only the ray-cast methods state an error per entry; the path is checked before the work.
void checkErrorOutput(const std::string& method, const RayArgs& a) {
    if (a.errorOutput.empty()) return;
    if (!isRayMethod(method) && method != "adaptive")
        throw InputError("--error-output", 0,
                         "only --method montecarlo, contour+visibility and adaptive state an error per entry; "
                         "--method " + method + " has none to write");
}

std::string formatShort(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
    return buffer;
}

nlohmann::json adaptiveJson(const AdaptiveStats& s, const AdaptiveOptions& o) {
    nlohmann::json orders = nlohmann::json::object();
    for (int m = 1; m <= kMaxAdaptiveOrder; ++m)
        if (s.orderCounts[m] > 0) orders[std::to_string(m)] = s.orderCounts[m];
    return {{"tolerance", o.tolerance},
            {"achieved_bound", s.maxBound},
            {"achieved_row_bound", s.maxRowBound},
            {"bound_meaning", "max over entries of the stated |F_ij error| bound: the centroid rules' a-priori Taylor "
                              "bound, the Gauss rules' difference or the closed form's 1e-12 relative (unobstructed), "
                              "the refinement's difference (obstructed)"},
            {"pairs", s.pairs},
            {"centroid_pairs", s.centroidPairs},
            {"centroid_point_pairs", s.centroidPointPairs},
            {"rule_pairs", s.rulePairs},
            {"rule_orders", orders},
            {"exact_pairs", s.exactPairs},
            {"obstructed_pairs", s.obstructedPairs},
            {"hidden_pairs", s.hiddenPairs},
            {"unconverged_pairs", s.unconvergedPairs},
            {"repaired_pairs", s.repairedPairs},
            {"escalated_pairs", s.escalatedPairs},
            {"point_evaluations", s.pointEvaluations},
            {"shadow_evaluations", s.shadowEvaluations},
            {"max_depth", o.maxDepth},
            {"compute_s", s.seconds}};
}

struct ComputeArgs {
    std::string scene = "builtin:cornell";
    std::string method = "exact";
    int order = 8;
    double tolerance = 0.0;  // --tolerance; 0: the method's default (auto 1e-3, adaptive 1e-4)
    bool toleranceGiven = false;
    std::string receivers = "centroid";
    bool receiversGiven = false;   // auto chooses gauss:K unless --receivers was given
    ProjectionArgs projection;
    RayArgs rays;
    std::string output;
    std::string outputFormat;  // --output-format; empty: from the extension
    std::string report;
    bool bySurface = false;
    bool sparse = false;  // --sparse: adaptive keeps only the nonzeros
    int threads = 0;
    bool quiet = false;
    bool strictPlanarity = false;  // --strict-planarity
    std::string dumpDir;        // --dump-item-buffers
    std::string dumpReceivers;  // --dump-receivers; empty: receiver 0
};

int runCompute(const ComputeArgs& a) {
    const auto t0 = Clock::now();
    nlohmann::json report;
    std::vector<std::string> warnings;
    // Formats are settled before the work, so a bad path fails at once.
    if (!a.outputFormat.empty() && a.output.empty() && a.rays.errorOutput.empty())
        throw InputError("--output-format", 0, "needs --output (or --error-output)");
    const std::optional<MatrixFormat> namedFormat =
        a.outputFormat.empty() ? std::nullopt
                               : std::optional<MatrixFormat>(matrixFormatFromName(a.outputFormat, "--output-format"));
    const MatrixFormat outputFormat =
        namedFormat ? *namedFormat : a.output.empty() ? MatrixFormat::Csv : matrixFormatForPath(a.output);
    checkErrorOutput(a.method, a.rays);
    const MatrixFormat errorFormat = namedFormat                 ? *namedFormat
                                     : a.rays.errorOutput.empty() ? MatrixFormat::Csv
                                                                  : matrixFormatForPath(a.rays.errorOutput);
    const bool projection = isProjectionMethod(a.method);
    const bool rayCast = isRayMethod(a.method);
    const bool automatic = a.method == "auto";
    if (a.toleranceGiven && !automatic && a.method != "adaptive")
        throw InputError("--tolerance", 0, "applies to --method auto and adaptive only (--method " + a.method +
                                               " has its own resolution options)");
    if (a.sparse) {
        if (a.method != "adaptive")
            throw InputError("--sparse", 0, "applies to --method adaptive only (the other methods fill the dense matrix)");
        if (!a.output.empty() && outputFormat == MatrixFormat::View3D)
            throw InputError("--sparse", 0, "the View3D output format needs the dense matrix: write .mtx, .csv or .npy");
        if (!a.rays.errorOutput.empty())
            throw InputError("--sparse", 0, "--error-output needs the dense bounds: leave out one of the two");
    }
    std::vector<size_t> dumpList;
    if (!a.dumpReceivers.empty() && a.dumpDir.empty())
        throw InputError("--dump-receivers", 0, "needs --dump-item-buffers DIR");
    if (!a.dumpDir.empty()) {
        if (!projection)
            throw InputError("--dump-item-buffers", 0, "item buffers exist only for --method hemicube or plane");
        dumpList = parseIndexList(a.dumpReceivers.empty() ? "0" : a.dumpReceivers, "--dump-receivers");
#ifdef FF_WITH_EXR
        prepareDumpDirectory(a.dumpDir);
#else
        noExr("--dump-item-buffers");
#endif
    }
    // A .vs3 scene brings its emissivities for the View3D output format (its geometry is all the rest uses).
    std::vector<double> emissivities;
    Scene loaded;
    ReadOptions readOptions;
    readOptions.strictPlanarity = a.strictPlanarity;
    if (isVs3Path(a.scene)) {
        Vs3Model model = readVs3(a.scene, readOptions);
        for (const Vs3Surface& s : model.surfaces) emissivities.push_back(s.emit);
        loaded = std::move(model.scene);
    } else {
        loaded = loadScene(a.scene, readOptions);
    }
    // What the reader changed or dropped (projected polygons, degenerate STL facets).
    for (const std::string& w : loaded.warnings) warnings.push_back(w);
    const Scene& scene = loaded;
    const double tLoad = secondsSince(t0);
    PairOptions options;
    options.method = a.method == "exact" ? PairMethod::Exact
                     : a.method == "contour" ? PairMethod::Contour
                                             : PairMethod::Quadrature;
    options.order = a.order;
    options.threads = a.threads;
    Progress progress(!a.quiet, projection || a.method == "montecarlo" ? "receivers"
                                : a.method == "adaptive"                 ? "adaptive (rows, obstructed pairs, repairs)"
                                                                         : "rows");
    options.progress = [&](size_t done, size_t total) { progress(done, total); };

    bool occlusionChecked = false;
    const bool mayOcclude = sceneMayOcclude(scene, &occlusionChecked);
    const bool adaptive = a.method == "adaptive";
    if (mayOcclude && !projection && !rayCast && !automatic && !adaptive) {
        warnings.push_back(occlusionChecked
                               ? "some patches may block others; --method " + a.method +
                                     " ignores visibility (unoccluded factors)"
                               : "scene too large for the occlusion check; --method " + a.method +
                                     " ignores visibility");
    }
    const auto t1 = Clock::now();
    Matrix f, sigma;
    std::optional<SparseMatrix> sparse;  // --sparse (adaptive): f stays 0×0
    nlohmann::json rasterReport, rayReport, adaptiveReport, autoReport;
    size_t receiverCount = 0;
    ReceiverRule rule;
    if (a.method == "montecarlo") {
        rule = parseReceiverRule(a.receivers);
#ifdef FF_WITH_EMBREE
        const std::vector<Receiver> receivers = makeReceivers(scene, rule);
        receiverCount = receivers.size();
        const RayScene rays(scene, a.threads);
        const MalleyRowEstimator estimator(rays, malleyOptions(a.rays));
        const auto tRays = Clock::now();
        MonteCarloMatrix mc = assembleMonteCarlo(scene, receivers, estimator, a.threads, options.progress);
        const double seconds = secondsSince(tRays);
        f = std::move(mc.f);
        sigma = std::move(mc.sigma);
        rayReport = estimator.report();
        rayReport["rays_cast"] = mc.rays;
        rayReport["rays_per_second"] = double(mc.rays) / std::max(seconds, 1e-9);
        rayReport["rays_missed"] = mc.missed;
        rayReport["rays_back_face"] = mc.backFaces;
        rayReport["sigma"] = sigmaJson(sigma);
        rayReport["sigma_covers"] = "ray sampling only, receivers independent; not the receiver rule's own error";
        for (const auto& w : rayReport["warnings"]) warnings.push_back(w.get<std::string>());
#else
        noEmbree(a.method);
#endif
    } else if (a.method == "contour+visibility") {
#ifdef FF_WITH_EMBREE
        VisibilityOptions vo;
        vo.samples = a.rays.visibilitySamples;
        vo.threads = a.threads;
        vo.progress = options.progress;
        VisibilityMatrix v = computeContourVisibility(scene, vo);
        f = std::move(v.f);
        sigma = std::move(v.sigma);
        rayReport = {{"embree", RayScene::embreeVersion()},
                     {"scene_may_occlude", v.sceneMayOcclude},
                     {"pairs", v.pairs},
                     {"visibility_pairs", v.visibilityPairs},
                     {"rays_cast", v.raysCast},
                     {"rays_per_thread_second", double(v.raysCast) / std::max(v.visibilitySeconds, 1e-9)},
                     {"visibility_thread_seconds", v.visibilitySeconds},
                     {"triangles", v.triangles},
                     {"bvh_build_s", v.bvhBuildSeconds},
                     {"points", "K×K midpoint rule per patch, kernel-weighted visible fraction of facing pairs"},
                     {"culling", "another patch's box overlaps the pair's joint box (BVH), it has a vertex in front "
                                 "of both planes, and no supporting plane of the pair's convex hull excludes it"},
                     {"sigma", sigmaJson(sigma)},
                     {"sigma_estimate", "F sqrt(V(1-V))/K"}};
#else
        noEmbree(a.method);
#endif
    } else if (automatic) {
        AutoOptions ao;
        ao.tolerance = a.tolerance > 0.0 ? a.tolerance : 1e-3;
        ao.threads = a.threads;
        ao.backend = a.projection.backend;
        ao.seed = a.rays.seed;
        if (a.receiversGiven) ao.receivers = a.receivers;
        ao.progress = options.progress;
        AutoResult r = computeAuto(scene, ao);
        f = std::move(r.f);
        autoReport = ff::autoReport(r);
        if (!r.plan.meetsTolerance) warnings.push_back("auto: " + r.plan.reason);
        for (const std::string& w : r.warnings) warnings.push_back("auto: " + w);
        if (!autoReport["layers"].value("note", std::string()).empty())
            warnings.push_back("auto: " + autoReport["layers"].value("note", std::string()));
    } else if (projection) {
        rule = parseReceiverRule(a.receivers);
#ifdef FF_WITH_GL
        const std::vector<Receiver> receivers = makeReceivers(scene, rule);
        receiverCount = receivers.size();
        if (!dumpList.empty() && dumpList.back() >= receiverCount) {
            throw InputError("--dump-receivers", 0,
                             "there is no receiver " + std::to_string(dumpList.back()) + ": " + a.scene + " with --receivers " +
                                 rule.describe() + " has " + std::to_string(receiverCount) + " (0 to " +
                                 std::to_string(receiverCount - 1) + ")");
        }
        ProjectionRowEstimator estimator(scene, projectionOptions(a.method, a.projection));
#ifdef FF_WITH_EXR
        if (!dumpList.empty()) {
            estimator.setDumpSink(
                [&](size_t r) { return std::binary_search(dumpList.begin(), dumpList.end(), r); },
                [&](ItemBufferDump& d) { writeItemBufferExr(receiverDumpPath(a.dumpDir, size_t(d.receiverIndex)), d); });
        }
#endif
        f = assembleFromReceivers(scene, receivers, estimator, options.progress);
        rasterReport = estimator.report();
        for (const auto& w : rasterReport["warnings"]) warnings.push_back(w.get<std::string>());
#else
        noGl(a.method);
#endif
    } else if (adaptive) {
        AdaptiveOptions ao;
        ao.tolerance = a.tolerance > 0.0 ? a.tolerance : 1e-4;
        ao.threads = a.threads;
        ao.progress = options.progress;
        ao.keepBounds = !a.rays.errorOutput.empty();
        ao.sparse = a.sparse;
        AdaptiveResult r = computeAdaptiveMatrix(scene, ao);
        f = std::move(r.f);
        if (a.sparse) sparse = std::move(r.sparse);
        sigma = std::move(r.bound);
        adaptiveReport = adaptiveJson(r.stats, ao);
        if (r.stats.unconvergedPairs > 0)
            warnings.push_back(std::to_string(r.stats.unconvergedPairs) +
                               " obstructed pairs reached the refinement limit above their share of --tolerance; "
                               "their stated bounds are the last level's rule difference");
    } else {
        f = computePairMatrix(scene, options);
        for (const std::string& w : pairMethodWarnings(scene, options)) warnings.push_back(w);
    }
    // Subsurfaces replace their bases where they overlap (core/coincidence.h): the visibility methods'
    // base columns are already the net parts (subsurfaces win their ties), the pair methods' are whole.
    const BaseColumns baseColumns = projection || a.method == "montecarlo" ? BaseColumns::Net : BaseColumns::Whole;
    if (sparse)
        applySceneMeaning(*sparse, scene, baseColumns);
    else
        applySceneMeaning(f, scene, baseColumns);
    if (!sigma.values.empty()) {
        separateErrorBounds(sigma, scene, baseColumns);
        zeroObstructionOnly(sigma, scene);
    }
    if (adaptive) {
        const double tolerance = a.tolerance > 0.0 ? a.tolerance : 1e-4;
        size_t overfull = 0;
        double worst = 0.0;
        for (size_t i = 0; i < scene.patches.size(); ++i) {
            double sum = 0.0;
            if (sparse)
                for (size_t k = sparse->rowStart[i]; k < sparse->rowStart[i + 1]; ++k) sum += sparse->value[k];
            else
                for (size_t j = 0; j < f.n; ++j) sum += f(i, j);
            if (sum > 1.0 + tolerance) ++overfull;
            worst = std::max(worst, sum - 1.0);
        }
        if (overfull > 0)
            warnings.push_back(std::to_string(overfull) + " rows sum above 1 + tolerance (worst 1 + " + formatShort(worst) +
                               "): the entries meet it but obstructed entries' errors add up with one sign");
    }
    const double tCompute = secondsSince(t1);

    const std::vector<double> areas = separatedAreas(scene);
    const MatrixStats stats = sparse ? matrixStats(*sparse, areas) : matrixStats(f, areas);
    const auto t2 = Clock::now();
    std::vector<double> writtenAreas = areas;
    if (a.bySurface) {
        std::vector<int> group;
        for (const Patch& p : scene.patches) group.push_back(p.surface);
        const Matrix written = sparse ? groupMatrix(*sparse, areas, group, scene.surfaces.size())
                                      : groupMatrix(f, areas, group, scene.surfaces.size());
        writtenAreas.assign(scene.surfaces.size(), 0.0);
        for (size_t i = 0; i < scene.patches.size(); ++i) writtenAreas[size_t(scene.patches[i].surface)] += areas[i];
        emissivities.clear();  // per surface label there is no one emissivity: the View3D file gets the default
        if (!a.output.empty()) writeMatrix(a.output, written, outputFormat, writtenAreas, emissivities);
    } else if (!a.output.empty()) {
        if (sparse)
            writeMatrix(a.output, *sparse, outputFormat);
        else
            writeMatrix(a.output, f, outputFormat, writtenAreas, emissivities);
    }
    if (!a.rays.errorOutput.empty()) {
        // Per surface, Σ of the σ with the same area weights: an upper bound by the triangle inequality
        // (it ignores that the errors of one receiver's entries partly cancel).
        std::vector<int> group;
        for (const Patch& p : scene.patches) group.push_back(p.surface);
        writeMatrix(a.rays.errorOutput, a.bySurface ? groupMatrix(sigma, areas, group, scene.surfaces.size()) : sigma,
                    errorFormat, writtenAreas, emissivities);
    }
    const double tWrite = secondsSince(t2);

    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!a.report.empty()) {
        report["formfactor_version"] = FF_VERSION;
        report["command"] = "compute";
        report["scene"] = sceneJson(scene);
        report["method"] = a.method;
        nlohmann::json params;
        const int threadsUsed = a.threads > 0 ? a.threads : int(std::thread::hardware_concurrency());
        if (a.method == "montecarlo") {
            params = {{"rays", a.rays.rays}, {"seed", a.rays.seed}, {"sampling", a.rays.sampling},
                      {"receivers", rule.describe()}, {"threads", threadsUsed}};
            report["receiver_count"] = receiverCount;
            report["rays"] = rayReport;
            report["visibility"] = "ray-cast";
            report["error_output"] = a.rays.errorOutput;
        } else if (a.method == "contour+visibility") {
            params = {{"visibility_samples", a.rays.visibilitySamples}, {"threads", threadsUsed}};
            report["rays"] = rayReport;
            report["visibility"] = "ray-cast";
            report["error_output"] = a.rays.errorOutput;
        } else if (automatic) {
            params = {{"tolerance", a.tolerance}, {"threads", threadsUsed}};
            report["auto"] = autoReport;
            report["visibility"] = autoReport["chosen"]["occluded_pairs"].is_null() ? "none" : "by auto's choice";
        } else if (projection) {
            params = {{"resolution", a.projection.resolution}, {"receivers", rule.describe()},
                      {"backend", a.projection.backend}, {"delta", a.projection.delta}};
            if (a.method == "plane") params["plane_extent"] = a.projection.planeExtent;
            report["receiver_count"] = receiverCount;
            if (!a.dumpDir.empty())
                report["item_buffer_dumps"] = {{"directory", a.dumpDir}, {"receivers", dumpList}};
            report["raster"] = rasterReport;
            report["visibility"] = "item-buffer";
        } else if (adaptive) {
            params = {{"threads", a.threads > 0 ? a.threads : int(std::thread::hardware_concurrency())},
                      {"tolerance", adaptiveReport["tolerance"]}};
            report["adaptive"] = adaptiveReport;
            report["visibility"] = "shadow-clipped";
            report["error_output"] = a.rays.errorOutput;
        } else {
            params = {{"threads", a.threads > 0 ? a.threads : int(std::thread::hardware_concurrency())}};
            if (options.method != PairMethod::Exact) params["order"] = a.order;
            report["visibility"] = "none";
        }
        report["parameters"] = params;
        report["occlusion_check"] = {{"checked", occlusionChecked}, {"may_occlude", mayOcclude}};
        report["coincidence"] = coincidenceJson(scene);
        report["patch_count"] = scene.patches.size();
        report["timings_s"] = {{"load", tLoad}, {"compute", tCompute}, {"write", tWrite}, {"total", secondsSince(t0)}};
        report["row_sum"] = {{"min", stats.minRowSum}, {"max", stats.maxRowSum}};
        report["reciprocity_error"] = stats.reciprocityError;
        report["min_entry"] = stats.minEntry;
        report["nonzeros"] = stats.nonzeros;
        report["by_surface"] = a.bySurface;
        report["output"] = a.output;
        report["warnings"] = warnings;
        writeFileAtomically(a.report, report.dump(2) + "\n");
    }
    if (!a.quiet) {
        std::printf("scene      %s (%zu patches, %zu surfaces)\n", scene.source.c_str(), scene.patches.size(),
                    scene.surfaces.size());
        std::string detail;
        if (a.method == "montecarlo") {
            char buffer[256];
            std::snprintf(buffer, sizeof buffer,
                          " (N=%d rays, seed %llu, %s, receivers %s, %zu receivers; %.3g rays at %.3g rays/s; "
                          "sigma max %.3g)",
                          a.rays.rays, static_cast<unsigned long long>(a.rays.seed), a.rays.sampling.c_str(),
                          rule.describe().c_str(), receiverCount, rayReport.value("rays_cast", 0.0),
                          rayReport.value("rays_per_second", 0.0), rayReport["sigma"].value("max", 0.0));
            detail = buffer;
        } else if (a.method == "contour+visibility") {
            char buffer[256];
            std::snprintf(buffer, sizeof buffer, " (K=%d; %zu of %zu pairs needed visibility, %.3g rays; sigma max %.3g)",
                          a.rays.visibilitySamples, rayReport.value("visibility_pairs", size_t(0)),
                          rayReport.value("pairs", size_t(0)), rayReport.value("rays_cast", 0.0),
                          rayReport["sigma"].value("max", 0.0));
            detail = buffer;
        } else if (projection) {
            detail = " (N=" + std::to_string(a.projection.resolution) + ", receivers " + rule.describe() + ", " +
                     std::to_string(receiverCount) + " rendered, " + rasterReport.value("backend", "?") + ")";
        } else if (automatic) {
            char buffer[64];
            std::snprintf(buffer, sizeof buffer, " (tolerance %g): ", a.tolerance);
            detail = buffer + autoReport.value("why", std::string());
        } else if (options.method != PairMethod::Exact) {
            detail = " (order " + std::to_string(a.order) + ")";
        }
        if (scene.coincidence.any()) std::printf("coincident %s\n", coincidenceLine(scene).c_str());
        std::printf("method     %s%s\n", a.method.c_str(), detail.c_str());
        std::printf("time       %.3f s (compute %.3f s)\n", secondsSince(t0), tCompute);
        std::printf("row sums   min %.17g  max %.17g\n", stats.minRowSum, stats.maxRowSum);
        std::printf("reciprocity max |A_i F_ij - A_j F_ji| / max A_i F_ij = %.3g\n", stats.reciprocityError);
        if (!a.output.empty())
            std::printf("matrix     %s (%zux%zu%s)\n", a.output.c_str(), writtenAreas.size(), writtenAreas.size(),
                        a.bySurface ? ", per surface" : sparse ? ", sparse" : "");
        if (!a.rays.errorOutput.empty())
            std::printf("errors     %s (%s%s)\n", a.rays.errorOutput.c_str(),
                        a.method == "montecarlo" ? "standard errors" : "stated errors",
                        a.bySurface ? ", per surface: bound by the triangle inequality" : "");
        if (!a.report.empty()) std::printf("report     %s\n", a.report.c_str());
        if (!a.dumpDir.empty())
            std::printf("dumps      %zu item buffers in %s\n", dumpList.size(), a.dumpDir.c_str());
    }
    return 0;
}

struct PointArgs {
    std::string scene = "builtin:cornell";
    std::string at, normal;
    std::string method = "exact";
    int order = 8;
    ProjectionArgs projection;
    RayArgs rays;
};

int runPoint(const PointArgs& a) {
    const auto [at, n] = parsePointReceiver(a.at, a.normal);
    checkErrorOutput(a.method, a.rays);
    const Scene scene = loadScene(a.scene);
    printReaderWarnings(scene);
    const Vec3 p = at - scene.origin;
    std::vector<double> row;
    row.reserve(scene.patches.size());
    std::vector<double> sigma;
    if (a.method == "montecarlo") {
#ifdef FF_WITH_EMBREE
        row.assign(scene.patches.size(), 0.0);
        const RayScene rays(scene);
        MalleyRowEstimator estimator(rays, malleyOptions(a.rays));
        estimator.addRow(p, n, row);
        for (double v : estimator.lastVariance()) sigma.push_back(std::sqrt(v));
        const nlohmann::json report = estimator.report();
        for (const auto& w : report["warnings"]) std::fprintf(stderr, "warning: %s\n", w.get<std::string>().c_str());
#else
        noEmbree(a.method);
#endif
    } else if (isProjectionMethod(a.method)) {
#ifdef FF_WITH_GL
        row.assign(scene.patches.size(), 0.0);
        ProjectionRowEstimator estimator(scene, projectionOptions(a.method, a.projection));
        estimator.addRow(p, n, row);
        const nlohmann::json report = estimator.report();
        for (const auto& w : report["warnings"]) std::fprintf(stderr, "warning: %s\n", w.get<std::string>().c_str());
#else
        noGl(a.method);
#endif
    } else {
        for (const Patch& patch : scene.patches) {
            row.push_back(a.method == "exact"
                              ? pointToPolygonFormFactor(p, n, patch.vertices, patch.normal)
                              : pointToPolygonQuadrature(p, n, patch.vertices, patch.normal, a.order));
        }
    }
    if (!a.rays.errorOutput.empty()) writeFileAtomically(a.rays.errorOutput, csvLine(sigma.data(), sigma.size()) + "\n");
    std::printf("%s\n", csvLine(row.data(), row.size()).c_str());
    return 0;
}

struct DumpArgs {
    std::string scene = "builtin:cornell";
    std::string at, normal;
    std::string method = "hemicube";
    ProjectionArgs projection;
    std::string output;
};

// One receiver's item buffer, rendered exactly as `point` renders it, written as OpenEXR.
int runDump(const DumpArgs& a) {
    const PointReceiver receiver = parsePointReceiver(a.at, a.normal);
    const std::string ext = a.output.size() >= 4 ? a.output.substr(a.output.size() - 4) : "";
    if (ext != ".exr" && ext != ".EXR") throw InputError(a.output, 0, "the dump is OpenEXR: --output must end in .exr");
#if defined(FF_WITH_GL) && defined(FF_WITH_EXR)
    const Scene scene = loadScene(a.scene);
    printReaderWarnings(scene);
    ProjectionRowEstimator estimator(scene, projectionOptions(a.method, a.projection));
    ItemBufferDump dump;
    estimator.setDumpSink({}, [&](ItemBufferDump& d) {
        d.point = receiver.at;  // as given, not origin + (at - origin)
        d.receiverIndex = -1;
        dump = std::move(d);
    });
    std::vector<double> row(scene.patches.size(), 0.0);
    estimator.addRow(receiver.at - scene.origin, receiver.normal, row);
    writeItemBufferExr(a.output, dump);
    size_t seen = 0;
    for (double f : row) seen += f > 0.0;
    std::printf("item buffer %s: %s, %s, %zu of %zu patches seen\n", a.output.c_str(), dump.layout.describe().c_str(),
                dump.backend.c_str(), seen, row.size());
    return 0;
#elif defined(FF_WITH_EXR)
    static_cast<void>(receiver);
    noGl(a.method);
#else
    static_cast<void>(receiver);
    noExr("dump");
#endif
}

struct ReduceArgs {
    std::string input;
    std::string scene;  // optional: checked against the dump's scene hash
};

// The row of a dump from its IDs alone: the same reduction as `point`, so the same CSV line.
int runReduce(const ReduceArgs& a) {
#ifdef FF_WITH_EXR
    const ItemBufferDump dump = readItemBufferExr(a.input);
    if (!a.scene.empty()) {
        const Scene scene = loadScene(a.scene);
        printReaderWarnings(scene);
        const std::string hash = sceneHashString(scene);
        if (hash != dump.sceneHash || scene.patches.size() != dump.patchCount) {
            throw InputError(a.input, 0,
                             "was rendered from another scene: the dump's scene (" + dump.sceneSource + ", " +
                                 std::to_string(dump.patchCount) + " patches) has hash " + dump.sceneHash + ", " +
                                 a.scene + " (" + std::to_string(scene.patches.size()) + " patches) has " + hash);
        }
    }
    const std::vector<double> row = reduceItemBufferDump(dump);
    std::printf("%s\n", csvLine(row.data(), row.size()).c_str());
    return 0;
#else
    static_cast<void>(a);
    noExr("reduce");
#endif
}

struct StudyArgs {
    std::string suite = "quick";
    std::string output = "study-results";
    bool quiet = false;
};

int runStudyCommand(const StudyArgs& a) {
    StudyOptions o;
    o.suite = a.suite;
    o.outputDir = a.output;
    if (!a.quiet) o.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const StudyResult r = runStudy(o);
    if (a.quiet) return 0;
    // Summary: per scene and series, the finest run's error and time.
    std::printf("%-32s %-22s %10s %10s %10s\n", "scene", "method (finest)", "parameter", "seconds", "max error");
    for (size_t k = 0; k < r.runs.size(); ++k) {
        const StudyRun& x = r.runs[k];
        const bool last = k + 1 == r.runs.size() || r.runs[k + 1].scene != x.scene ||
                          r.runs[k + 1].method != x.method || r.runs[k + 1].receivers != x.receivers;
        if (!last) continue;
        std::string series = x.method;
        if (!x.receivers.empty()) {
            series += " ";
            series += x.receivers;
        }
        std::printf("%-32s %-22s %10g %10.4f %10.3e\n", x.scene.c_str(), series.c_str(), x.parameter, x.seconds,
                    x.maxAbsError);
    }
    for (const std::string& s : r.skipped) std::printf("skipped %s\n", s.c_str());
    std::printf("%zu runs in %.1f s; %s/study.csv, study.json%s\n", r.runs.size(), r.seconds, a.output.c_str(),
                r.plotted ? ", *.png, *.svg" : "");
    if (!r.plotNote.empty()) std::printf("plots: %s\n", r.plotNote.c_str());
    return 0;
}

struct ConvertArgs {
    std::string scene;
    std::string output;
    bool strictPlanarity = false;
};

// Any scene to a .vs3 file for View3D; a .vs3 input keeps its controls, types, bases and combinations.
int runConvert(const ConvertArgs& a) {
    if (!isVs3Path(a.output)) throw InputError(a.output, 0, "convert writes View3D input: the output must end in .vs3");
    Vs3Model model;
    if (isVs3Path(a.scene)) {
        model = readVs3(a.scene, {.strictPlanarity = a.strictPlanarity});
    } else {
        model = vs3ModelFromScene(loadScene(a.scene, {.strictPlanarity = a.strictPlanarity}));
    }
    for (const std::string& w : model.scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    writeVs3(a.output, model);
    size_t patches = 0;
    for (const Vs3Surface& s : model.surfaces) patches += s.cmb == 0;
    std::printf("%s: %zu vertices, %zu View3D surfaces (%zu after combination)\n", a.output.c_str(),
                model.vertices.size(), model.surfaces.size(), patches);
    return 0;
}

struct View3DArgs {
    std::string input;
    std::string output;
    std::string method = "adaptive";
    int threads = 0;
    std::optional<int> decimals;  // unset: auto
    bool quiet = false;
    bool strictPlanarity = false;
};

// `View3D INPUT.vs3 OUTPUT`: the model's controls decide what is written (encl, emit, out, row, col).
int runView3D(const View3DArgs& a) {
    const auto t0 = Clock::now();
    const Vs3Model model = readVs3(a.input, {.strictPlanarity = a.strictPlanarity});
    for (const std::string& w : model.scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const Vs3Controls& c = model.controls;
    if (a.method == "exact") {
        bool obstructions = false;
        for (const Vs3Surface& s : model.surfaces) obstructions = obstructions || s.type == Vs3Type::Obstruction;
        if (obstructions || sceneMayOcclude(view3dComputeScene(model)))
            std::fprintf(stderr, "warning: %s; --method exact ignores visibility (unoccluded factors)\n",
                         obstructions ? "the model has O (obstruction) surfaces" : "some surfaces may block others");
    }
    const auto t1 = Clock::now();
    Matrix raw = computeView3DMatrix(model, c.eps, a.threads, a.method == "adaptive");
    const double tCompute = secondsSince(t1);
    if (c.row > 0) {
        // View3D leaves its output file empty in row mode and logs the row; we write that log's lines.
        const std::string report = view3dRowReport(model, raw);
        writeFileAtomically(a.output, report);
        if (!a.quiet) std::printf("%s", report.c_str());
        return 0;
    }
    View3DResult r = view3dPostProcess(model, std::move(raw));
    if (a.decimals)
        r.file.decimals = *a.decimals;
    else if (a.method == "adaptive")
        r.file.decimals = std::clamp(int(std::ceil(-std::log10(std::clamp(c.eps, 1e-13, 0.1)) - 1e-9)) + 2, 0,
                                     kMaxDecimals);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    writeView3DFile(a.output, r.file);
    if (!a.quiet) {
        const Matrix& f = r.file.f;
        double lo = 0.0, hi = 0.0;
        for (size_t i = 0; i < f.n; ++i) {
            double sum = 0.0;
            for (size_t j = 0; j < f.n; ++j) sum += f(i, j);
            lo = i == 0 ? sum : std::min(lo, sum);
            hi = i == 0 ? sum : std::max(hi, sum);
        }
        std::printf("input      %s (%s; %zu surfaces)\n", a.input.c_str(), model.title.c_str(), model.surfaces.size());
        std::printf("method     %s\n", a.method.c_str());
        std::printf("output     %s (%zu surfaces, %s%s%s)\n", a.output.c_str(), f.n, c.out ? "binary" : "text",
                    c.encl ? ", enclosure" : "", c.emit ? ", script-F" : "");
        if (c.encl)
            std::printf("normalise  %d sweeps, max row error before the last %.3g\n", r.normalization.iterations,
                        r.normalization.maxRowError);
        std::printf("row sums   min %.17g  max %.17g\n", lo, hi);
        std::printf("time       %.3f s (compute %.3f s)\n", secondsSince(t0), tCompute);
    }
    return 0;
}

int runScenes() {
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        std::printf("builtin:%s\n    %s\n", info.name.c_str(), info.description.c_str());
        for (const auto& [key, meaning] : info.params) std::printf("    %-8s %s\n", key.c_str(), meaning.c_str());
    }
    return 0;
}

}  // namespace

int run(int argc, char** argv) {
    CLI::App app{"formfactor: radiosity form factors (view factors) between the polygons of a scene.\n"
                 "F[i][j] is the fraction of the energy leaving patch i that reaches patch j."};
    std::string layers = " (layers: core, itembuffer";
#ifdef FF_WITH_GL
    layers += ", raster: EGL + OSMesa";
#endif
#ifdef FF_WITH_EXR
    layers += ", exr: OpenEXR ";
    layers += openExrVersion();
#endif
#ifdef FF_WITH_EMBREE
    layers += ", rays: Embree ";
    layers += RayScene::embreeVersion();
#endif
    layers += ")";
#ifndef FF_WITH_GL
    layers += "; built without GL";
#endif
#ifndef FF_WITH_EXR
    layers += "; built without OpenEXR";
#endif
#ifndef FF_WITH_EMBREE
    layers += "; built without Embree";
#endif
    app.set_version_flag("--version", std::string("formfactor ") + FF_VERSION + layers);
    app.require_subcommand(1);

    ComputeArgs compute;
    CLI::App* c = app.add_subcommand("compute", "Compute the N×N form-factor matrix of a scene");
    c->add_option("scene", compute.scene, "OBJ file or builtin:NAME[?k=v&...] (see `formfactor scenes`)")
        ->capture_default_str();
    c->add_option("--method", compute.method,
                  "exact: closed-form double contour integral (near pairs) / exact area rule (far pairs); "
                  "contour: Gauss rule over patch i of the analytic point-to-polygon factor; "
                  "quadrature: Gauss rules over both patches of the point-to-point kernel; "
                  "hemicube / plane: item buffers rendered with headless OpenGL at receiving points (visibility "
                  "included), reduced on the CPU; "
                  "montecarlo: Malley's method, --rays cosine-distributed rays from each receiving point (Embree), "
                  "with a standard error per entry; "
                  "contour+visibility: exact factors times the visible fraction of K×K point pairs per patch, "
                  "ray cast only for pairs some patch may block; "
                  "adaptive: per pair the cheapest analytic rule whose error bound meets --tolerance, obstruction "
                  "by exact shadow clipping (View3D-class); "
                  "auto: per pair the cheapest method the study's error model expects to meet --tolerance "
                  "(exact or contour where nothing can block, else hemicube, plane, montecarlo or "
                  "contour+visibility); the report says what was chosen and why")
        ->check(CLI::IsMember({"exact", "contour", "quadrature", "hemicube", "plane", "montecarlo",
                               "contour+visibility", "adaptive", "auto"}))
        ->capture_default_str();
    c->add_option("--order", compute.order, "Gauss points per direction for contour and quadrature")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    c->add_option("--tolerance", compute.tolerance,
                  "auto: the max error |F_ij - F_ij,true| asked of every entry (default 1e-3); adaptive: absolute "
                  "bound on every entry's error (default 1e-4, 1e-13..0.1)")
        ->check(CLI::PositiveNumber);
    c->add_option("--output", compute.output, "Write the matrix: F.csv (17 digits), F.mtx (Matrix Market), F.npy");
    c->add_option("--output-format", compute.outputFormat,
                  "Format of --output and --error-output instead of their extension: csv, mtx, npy, or view3d "
                  "(View3D's text output: header, areas, F, emissivities; shortest round-trip digits)")
        ->check(CLI::IsMember({"csv", "mtx", "npy", "view3d"}));
    c->add_option("--report", compute.report, "Write a JSON report (method, timings, row sums, reciprocity)");
    c->add_flag("--by-surface", compute.bySurface,
                "Sum the matrix per surface label (OBJ o/g names): area-weighted rows, K×K output");
    c->add_flag("--sparse", compute.sparse,
                "--method adaptive: keep only the nonzeros (memory grows with the pairs that see each other, "
                "not N²); best written as .mtx (the nonzeros), .csv and .npy are written row by row");
    c->add_option("--threads", compute.threads, "Worker threads (0: all cores); results do not depend on it")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    c->add_flag("--quiet", compute.quiet, "No summary and no progress");
    c->add_flag("--strict-planarity", compute.strictPlanarity,
                "Refuse non-planar polygons (by default each is projected onto its best-fit plane, with a warning)");
    c->add_option("--receivers", compute.receivers,
                  "Receiving points of hemicube/plane/montecarlo: vertices (shared vertices render once), centroid, "
                  "or gauss:K (K×K Gauss points per patch); rows are area-weighted")
        ->capture_default_str();
    const auto addProjectionOptions = [](CLI::App* cmd, ProjectionArgs& pa) {
        cmd->add_option("--resolution", pa.resolution,
                        "N: hemicube top face N×N and four N×N/2 half sides, or the single plane N×N (even)")
            ->check(CLI::Range(2, 4096))
            ->capture_default_str();
        cmd->add_option("--backend", pa.backend, "Headless GL: auto (EGL, then OSMesa), egl or osmesa")
            ->check(CLI::IsMember({"auto", "egl", "osmesa"}))
            ->capture_default_str();
        cmd->add_option("--plane-extent", pa.planeExtent,
                        "Single plane: half-width a of the plane at distance 1 (it sees 4F_corner(a,a,1) of the "
                        "hemisphere: the default a=10 misses 0.8%, a=3 misses 8.3%)")
            ->check(CLI::Range(1e-3, 1e3))
            ->capture_default_str();
        cmd->add_option("--delta", pa.delta,
                        "Per-pixel delta form factors: exact (each pixel's analytic factor; the hemicube sums to 1) "
                        "or centre (Cohen & Greenberg's centre-point table)")
            ->check(CLI::IsMember({"exact", "centre"}))
            ->capture_default_str();
    };
    addProjectionOptions(c, compute.projection);
    c->add_option("--dump-item-buffers", compute.dumpDir,
                  "hemicube/plane: write the item buffers of the receivers chosen by --dump-receivers as OpenEXR to "
                  "DIR/receiver-NNNNNN.exr (DIR is created if missing; see `formfactor dump`)");
    c->add_option("--dump-receivers", compute.dumpReceivers,
                  "Receivers to dump, by index in rendering order (patch order; --receivers gauss:K gives K×K per "
                  "patch): indices and ranges like 0,5,10-12. Default: receiver 0 only");
    const auto addRayOptions = [](CLI::App* cmd, RayArgs& ra, bool visibility) {
        cmd->add_option("--rays", ra.rays, "montecarlo: rays N per receiving point")
            ->check(CLI::Range(1, 1 << 30))
            ->capture_default_str();
        cmd->add_option("--seed", ra.seed,
                        "montecarlo: seed; each receiver's generator is seeded from (seed, receiver index), so "
                        "results do not depend on --threads")
            ->check(CLI::Validator(
                [](const std::string& text) {
                    // CLI11 would wrap "-1" and 2^64 into range: only digits that fit are a seed.
                    uint64_t value = 0;
                    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
                    if (!text.empty() && text[0] != '-' && ec == std::errc{} && end == text.data() + text.size())
                        return std::string();
                    return "expected a non-negative integer below 2^64, got '" + text + "'";
                },
                "UINT64"))
            ->capture_default_str();
        cmd->add_option("--sampling", ra.sampling,
                        "montecarlo: jittered (floor(sqrt N)^2 jittered grid on the disk, the rest independent; "
                        "error ~ N^-3/4) or independent (error ~ N^-1/2)")
            ->check(CLI::IsMember({"jittered", "independent"}))
            ->capture_default_str();
        if (visibility) {
            cmd->add_option("--visibility-samples", ra.visibilitySamples,
                            "contour+visibility: K, the K×K points per patch between which visibility is ray cast")
                ->check(CLI::Range(1, 32))
                ->capture_default_str();
            cmd->add_option("--error-output", ra.errorOutput,
                            "montecarlo, contour+visibility: write each entry's standard error (stated error) as a "
                            "matrix in the format of --output (.csv, .mtx, .npy)");
        } else {
            cmd->add_option("--error-output", ra.errorOutput,
                            "montecarlo: write each entry's standard error as one CSV line");
        }
    };
    addRayOptions(c, compute.rays, true);

    PointArgs point;
    CLI::App* p = app.add_subcommand("point", "Form factors from a differential area to every patch (one CSV line)");
    p->add_option("scene", point.scene, "OBJ file or builtin:NAME[?k=v&...]")->capture_default_str();
    p->add_option("--at", point.at, "Position X,Y,Z of the differential area (scene coordinates)")->required();
    p->add_option("--normal", point.normal, "Normal X,Y,Z of the differential area (normalised here)")->required();
    p->add_option("--method", point.method,
                  "exact: clipped Lambert contour integral; quadrature: Gauss rule of the point-to-point kernel; "
                  "hemicube / plane: one item buffer (visibility included); montecarlo: Malley's method, --rays rays "
                  "(visibility included)")
        ->check(CLI::IsMember({"exact", "quadrature", "hemicube", "plane", "montecarlo"}))
        ->capture_default_str();
    p->add_option("--order", point.order, "Gauss points per direction for quadrature")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    addProjectionOptions(p, point.projection);
    addRayOptions(p, point.rays, false);

    DumpArgs dump;
    CLI::App* d = app.add_subcommand(
        "dump", "Write one receiver's item buffer as OpenEXR (IDs, delta form factors, depth, colour preview)");
    d->add_option("scene", dump.scene, "OBJ file or builtin:NAME[?k=v&...]")->capture_default_str();
    d->add_option("--at", dump.at, "Position X,Y,Z of the receiver (scene coordinates)")->required();
    d->add_option("--normal", dump.normal, "Normal X,Y,Z of the receiver (normalised here)")->required();
    d->add_option("--method", dump.method, "hemicube (N×3N atlas) or plane (N×N)")
        ->check(CLI::IsMember({"hemicube", "plane"}))
        ->capture_default_str();
    addProjectionOptions(d, dump.projection);
    d->add_option("--output", dump.output, "FILE.exr to write")->required();

    ReduceArgs reduce;
    CLI::App* rd = app.add_subcommand(
        "reduce", "Recompute the row of an item-buffer dump from its IDs (the same CSV line as `point`)");
    rd->add_option("file", reduce.input, "FILE.exr written by `dump` or `compute --dump-item-buffers`")->required();
    rd->add_option("scene", reduce.scene,
                   "Optional: the scene it was rendered from, checked against the dump's scene hash");

    ConvertArgs convert;
    CLI::App* cv = app.add_subcommand(
        "convert", "Write a scene as View3D input (.vs3, F 3): polygons View3D cannot take (more than 4 vertices, "
                   "concave) are split into convex pieces combined with cmb, so View3D's output has one row per patch");
    cv->add_option("scene", convert.scene, "OBJ file, .vs3 file or builtin:NAME[?k=v&...]")->required();
    cv->add_option("output", convert.output, "OUT.vs3 to write")->required();
    cv->add_flag("--strict-planarity", convert.strictPlanarity, "Refuse non-planar polygons instead of projecting them");

    View3DArgs view3d;
    CLI::App* v3 = app.add_subcommand(
        "view3d", "Drop-in for `View3D INPUT.vs3 OUTPUT`: View3D's post-processing (nulls, subsurfaces, combinations, "
                  "encl, emit) and its output file; row/col write the row (entry) instead");
    v3->add_option("input", view3d.input, "View3D input file (.vs3, F 3)")->required();
    v3->add_option("output", view3d.output, "View3D output file to write")->required();
    v3->add_option("--method", view3d.method,
                   "adaptive: View3D-class per-pair rules to the file's eps with exact obstruction; exact: "
                   "closed-form factors (unoccluded; eps is not needed)")
        ->check(CLI::IsMember({"adaptive", "exact"}))
        ->capture_default_str();
    v3->add_option("--threads", view3d.threads, "Worker threads (0: all cores); results do not depend on it")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    v3->add_option("--decimals", view3d.decimals,
                   "Decimals of the factors in the text output: -1 writes the shortest form that reads back to "
                   "the same double; the default (auto) is 2 places below eps for adaptive (rounding adds at most "
                   "eps/200) and -1 for exact")
        ->check(CLI::Range(-1, kMaxDecimals));
    v3->add_flag("--quiet", view3d.quiet, "No summary");
    v3->add_flag("--strict-planarity", view3d.strictPlanarity, "Refuse non-planar polygons instead of projecting them");

    StudyArgs study;
    CLI::App* st = app.add_subcommand(
        "study", "Accuracy study: every built method over a sweep, errors against exact references, "
                 "as CSV, JSON and log-log plots of error against time (gnuplot)");
    st->add_option("--suite", study.suite, "quick (three scenes, under a minute), default (six scenes), stiff (near-singular cases, see "
                   "docs/accuracy.md) or all (default and stiff)")
        ->capture_default_str();
    st->add_option("--output", study.output, "Directory for study.csv, study.json, *.gp, *.png, *.svg (created)")
        ->capture_default_str();
    st->add_flag("--quiet", study.quiet, "No progress and no summary");

    app.add_subcommand("scenes", "List the built-in scenes and their parameters");

    if (argc > 1 && argv[1][0] != '-') {
        const std::string command = argv[1];
        if (command != "compute" && command != "point" && command != "dump" && command != "reduce" &&
            command != "study" && command != "scenes" && command != "convert" &&
            command != "view3d") {
            std::fprintf(stderr,
                         "formfactor: error: unknown command '%s' (expected compute, point, dump, reduce, study, scenes, "
                         "convert or view3d; see --help)\n",
                         command.c_str());
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    try {
        if (c->parsed()) {
            compute.toleranceGiven = c->get_option("--tolerance")->count() > 0;
            compute.receiversGiven = c->get_option("--receivers")->count() > 0;
            return runCompute(compute);
        }
        if (p->parsed()) return runPoint(point);
        if (d->parsed()) return runDump(dump);
        if (rd->parsed()) return runReduce(reduce);
        if (st->parsed()) return runStudyCommand(study);
        if (cv->parsed()) return runConvert(convert);
        if (v3->parsed()) return runView3D(view3d);
        return runScenes();
    } catch (const InputError& e) {
        std::fprintf(stderr, "formfactor: error: %s\n", withFlag(e).c_str());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "formfactor: error: out of memory\n");
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "formfactor: internal error: %s\n", e.what());
        return 1;
    }
}

}  // namespace ff::cli
