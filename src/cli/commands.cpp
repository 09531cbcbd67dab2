// The formfactor command line: option parsing and output only; the work is in ff::core.
#include "cli/commands.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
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

#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "core/error.h"
#include "core/matrix.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "core/scene_hash.h"
#include "io/matrix_writer.h"
#include "io/scene_loader.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EXR
#include "io/exr/item_buffer_exr.h"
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
    void operator()(size_t done, size_t total) {
        if (!enabled_) return;
        const double t = secondsSince(start_);
        if (done < total && t - last_ < 0.5) return;
        last_ = t;
        const double rate = double(done) / std::max(t, 1e-9);
        const double left = rate > 0 ? double(total - done) / rate : 0.0;
        std::fprintf(stderr, "\r%s: %zu/%zu rows, %.1f rows/s, %.0f s left   ", what_, done, total, rate, left);
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }

private:
    bool enabled_;
    const char* what_;
    Clock::time_point start_ = Clock::now();
    double last_ = -1.0;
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

std::vector<double> patchAreas(const Scene& scene) {
    std::vector<double> a;
    for (const Patch& p : scene.patches) a.push_back(p.area);
    return a;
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

struct ComputeArgs {
    std::string scene = "builtin:cornell";
    std::string method = "exact";
    int order = 8;
    std::string receivers = "centroid";
    ProjectionArgs projection;
    std::string output;
    std::string report;
    bool bySurface = false;
    int threads = 0;
    bool quiet = false;
    std::string dumpDir;        // --dump-item-buffers
    std::string dumpReceivers;  // --dump-receivers; empty: receiver 0
};

int runCompute(const ComputeArgs& a) {
    const auto t0 = Clock::now();
    nlohmann::json report;
    std::vector<std::string> warnings;
    if (!a.output.empty()) matrixFormatForPath(a.output);  // fail before the work, not after
    const bool projection = isProjectionMethod(a.method);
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
    const Scene scene = loadScene(a.scene);
    const double tLoad = secondsSince(t0);
    PairOptions options;
    options.method = a.method == "exact" ? PairMethod::Exact
                     : a.method == "contour" ? PairMethod::Contour
                                             : PairMethod::Quadrature;
    options.order = a.order;
    options.threads = a.threads;
    Progress progress(!a.quiet, projection ? "receivers" : "rows");
    options.progress = [&](size_t done, size_t total) { progress(done, total); };

    bool occlusionChecked = false;
    const bool mayOcclude = sceneMayOcclude(scene, &occlusionChecked);
    if (mayOcclude && !projection) {
        warnings.push_back(occlusionChecked
                               ? "some patches may block others; --method " + a.method +
                                     " ignores visibility (unoccluded factors)"
                               : "scene too large for the occlusion check; --method " + a.method +
                                     " ignores visibility");
    }
    const auto t1 = Clock::now();
    Matrix f;
    nlohmann::json rasterReport;
    size_t receiverCount = 0;
    ReceiverRule rule;
    if (projection) {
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
#else
        noGl(a.method);
#endif
    } else {
        f = computePairMatrix(scene, options);
    }
    const double tCompute = secondsSince(t1);

    const std::vector<double> areas = patchAreas(scene);
    const MatrixStats stats = matrixStats(f, areas);
    const auto t2 = Clock::now();
    Matrix written = f;
    if (a.bySurface) {
        std::vector<int> group;
        for (const Patch& p : scene.patches) group.push_back(p.surface);
        written = groupMatrix(f, areas, group, scene.surfaces.size());
    }
    if (!a.output.empty()) writeMatrix(a.output, written);
    const double tWrite = secondsSince(t2);

    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!a.report.empty()) {
        report["formfactor_version"] = FF_VERSION;
        report["command"] = "compute";
        report["scene"] = sceneJson(scene);
        report["method"] = a.method;
        nlohmann::json params;
        if (projection) {
            params = {{"resolution", a.projection.resolution}, {"receivers", rule.describe()},
                      {"backend", a.projection.backend}, {"delta", a.projection.delta}};
            if (a.method == "plane") params["plane_extent"] = a.projection.planeExtent;
            report["receiver_count"] = receiverCount;
            if (!a.dumpDir.empty())
                report["item_buffer_dumps"] = {{"directory", a.dumpDir}, {"receivers", dumpList}};
            report["raster"] = rasterReport;
            report["visibility"] = "item-buffer";
        } else {
            params = {{"threads", a.threads > 0 ? a.threads : int(std::thread::hardware_concurrency())}};
            if (options.method != PairMethod::Exact) params["order"] = a.order;
            report["visibility"] = "none";
        }
        report["parameters"] = params;
        report["occlusion_check"] = {{"checked", occlusionChecked}, {"may_occlude", mayOcclude}};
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
        if (projection) {
            detail = " (N=" + std::to_string(a.projection.resolution) + ", receivers " + rule.describe() + ", " +
                     std::to_string(receiverCount) + " rendered, " + rasterReport.value("backend", "?") + ")";
        } else if (options.method != PairMethod::Exact) {
            detail = " (order " + std::to_string(a.order) + ")";
        }
        std::printf("method     %s%s\n", a.method.c_str(), detail.c_str());
        std::printf("time       %.3f s (compute %.3f s)\n", secondsSince(t0), tCompute);
        std::printf("row sums   min %.17g  max %.17g\n", stats.minRowSum, stats.maxRowSum);
        std::printf("reciprocity max |A_i F_ij - A_j F_ji| / max A_i F_ij = %.3g\n", stats.reciprocityError);
        if (!a.output.empty())
            std::printf("matrix     %s (%zux%zu%s)\n", a.output.c_str(), written.n, written.n,
                        a.bySurface ? ", per surface" : "");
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
};

int runPoint(const PointArgs& a) {
    const auto [at, n] = parsePointReceiver(a.at, a.normal);
    const Scene scene = loadScene(a.scene);
    const Vec3 p = at - scene.origin;
    std::vector<double> row;
    row.reserve(scene.patches.size());
    if (isProjectionMethod(a.method)) {
#ifdef FF_WITH_GL
        row.assign(scene.patches.size(), 0.0);
        ProjectionRowEstimator estimator(scene, projectionOptions(a.method, a.projection));
        estimator.addRow(p, n, row);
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
    layers += ")";
#ifndef FF_WITH_GL
    layers += "; built without GL";
#endif
#ifndef FF_WITH_EXR
    layers += "; built without OpenEXR";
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
                  "included), reduced on the CPU")
        ->check(CLI::IsMember({"exact", "contour", "quadrature", "hemicube", "plane"}))
        ->capture_default_str();
    c->add_option("--order", compute.order, "Gauss points per direction for contour and quadrature")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    c->add_option("--output", compute.output, "Write the matrix: F.csv (17 digits), F.mtx (Matrix Market), F.npy");
    c->add_option("--report", compute.report, "Write a JSON report (method, timings, row sums, reciprocity)");
    c->add_flag("--by-surface", compute.bySurface,
                "Sum the matrix per surface label (OBJ o/g names): area-weighted rows, K×K output");
    c->add_option("--threads", compute.threads, "Worker threads (0: all cores); results do not depend on it")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    c->add_flag("--quiet", compute.quiet, "No summary and no progress");
    c->add_option("--receivers", compute.receivers,
                  "Receiving points of hemicube/plane: vertices (shared vertices render once), centroid, or "
                  "gauss:K (K×K Gauss points per patch); rows are area-weighted")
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

    PointArgs point;
    CLI::App* p = app.add_subcommand("point", "Form factors from a differential area to every patch (one CSV line)");
    p->add_option("scene", point.scene, "OBJ file or builtin:NAME[?k=v&...]")->capture_default_str();
    p->add_option("--at", point.at, "Position X,Y,Z of the differential area (scene coordinates)")->required();
    p->add_option("--normal", point.normal, "Normal X,Y,Z of the differential area (normalised here)")->required();
    p->add_option("--method", point.method,
                  "exact: clipped Lambert contour integral; quadrature: Gauss rule of the point-to-point kernel; "
                  "hemicube / plane: one item buffer (visibility included)")
        ->check(CLI::IsMember({"exact", "quadrature", "hemicube", "plane"}))
        ->capture_default_str();
    p->add_option("--order", point.order, "Gauss points per direction for quadrature")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    addProjectionOptions(p, point.projection);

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

    app.add_subcommand("scenes", "List the built-in scenes and their parameters");

    if (argc > 1 && argv[1][0] != '-') {
        const std::string command = argv[1];
        if (command != "compute" && command != "point" && command != "dump" && command != "reduce" &&
            command != "scenes") {
            std::fprintf(stderr,
                         "formfactor: error: unknown command '%s' (expected compute, point, dump, reduce or scenes; "
                         "see --help)\n",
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
        if (c->parsed()) return runCompute(compute);
        if (p->parsed()) return runPoint(point);
        if (d->parsed()) return runDump(dump);
        if (rd->parsed()) return runReduce(reduce);
        return runScenes();
    } catch (const InputError& e) {
        std::fprintf(stderr, "formfactor: error: %s\n", e.what());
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
