// compute: parse → method → sinks → writers. The method (methods/method_factory.h) computes the rows
// with the scene's meaning applied; the sinks keep them dense, sparse or per surface; the writers
// write the matrix, the stated errors and the report.
#include "cli/commands.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/coincidence.h"
#include "core/matrix.h"
#include "core/receivers.h"
#include "core/row_sink.h"
#include "io/matrix_writer.h"
#include "core/scene_hash.h"
#include "core/truncation.h"
#include "io/scene_loader.h"
#include "io/stream_writer.h"
#include "io/vs3_reader.h"
#include "io/vtu_writer.h"
#include "methods/run_options.h"
#include "methods/run_report.h"
#ifdef FF_WITH_HDF5
#include "h5/h5_matrix.h"
#endif
#ifdef FF_WITH_MPI
#include "mpi/mpi_rows.h"
#endif
#ifdef FF_WITH_EXR
#include "exr/item_buffer_exr.h"
#endif

namespace ff::cli {

namespace {

// The format of an output path from its extension; the error names the flag that names it instead.
MatrixFormat formatOfPath(const std::string& path) {
    try {
        return matrixFormatForPath(path);
    } catch (const InputError& e) {
        throw InputError(e.file(), e.line(), e.message() + " with --output-format");
    }
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What a resumed run must share with the run it continues (io/stream_writer.h).
nlohmann::json runIdentity(const ComputeArgs& a, const Scene& scene, bool withErrors) {
    return {{"method", a.method},
            {"options",
             {{"order", a.order},
              {"tolerance", a.tolerance},
              {"receivers", a.receivers},
              {"receivers_given", a.receiversGiven},
              {"resolution", a.projection.resolution},
              {"backend", a.projection.backend},
              {"plane_extent", a.projection.planeExtent},
              {"delta", a.projection.delta},
              {"rays", a.rays.rays},
              {"seed", a.rays.seed},
              {"sampling", a.rays.sampling},
              {"visibility_samples", a.rays.visibilitySamples},
              {"sparse", a.sparse},
              {"strict_planarity", a.strictPlanarity},
              {"rows", a.rows}}},
            {"scene_source", a.scene},
            {"scene_hash", sceneHashString(scene)},
            {"patches", scene.patches.size()},
            {"errors", withErrors},
            {"formfactor_version", FF_VERSION}};
}

// --rows A:B over a scene of n patches: [A, B), either end open.
RowRange parseRows(const std::string& text, size_t n) {
    RowRange r{0, n};
    if (text.empty()) return r;
    const size_t colon = text.find(':');
    const auto number = [&](const std::string& s, size_t fallback) {
        if (s.empty()) return fallback;
        size_t used = 0;
        unsigned long long v = 0;
        try {
            v = std::stoull(s, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != s.size() || s[0] == '-' || s[0] == '+')
            throw InputError("--rows", 0, "expected A:B with row numbers, got '" + text + "'");
        return size_t(v);
    };
    if (colon == std::string::npos) throw InputError("--rows", 0, "expected A:B (rows A to B-1), got '" + text + "'");
    r.first = number(text.substr(0, colon), 0);
    r.last = number(text.substr(colon + 1), n);
    checkRows(r, n, text);
    return r;
}

double peakRssBytes() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) * 1024.0;  // kilobytes on Linux
}

// A sink that keeps nothing: the rows of ranks other than 0 go to rank 0.
class NoSink final : public RowSink {
public:
    void begin(const Scene&, bool) override {}
    void put(const RowView&) override {}
};

}  // namespace

MethodSpec methodSpec(const ComputeArgs& a) {
    MethodSpec s = methodSpec(a.method, a.projection, a.rays);
    s.threads = a.threads;
    s.order = a.order;
    s.tolerance = a.tolerance;
    s.receivers = a.receivers;
    s.receiversGiven = a.receiversGiven;
    s.sparse = a.sparse;
    s.elementTest = a.obstructedTest == "element";
    s.keepErrors = !a.rays.errorOutput.empty();
    return s;
}

int runCompute(const ComputeArgs& args) {
#ifdef FF_WITH_MPI
    const int rank = MpiSession::rank(), ranks = MpiSession::size();
#else
    const int rank = 0, ranks = 1;
#endif
    // Under MPI every rank computes and rank 0 alone writes, reports and shows progress; the ranks
    // share the cores.
    ComputeArgs a = args;
    if (ranks > 1 && a.threads == 0) a.threads = std::max(1, int(std::thread::hardware_concurrency()) / ranks);
    if (rank != 0) {
        a.quiet = true;
        a.output.clear();
        a.report.clear();
        a.rays.errorOutput.clear();
        a.outputFormat.clear();
        a.resume = false;
        a.vtu.clear();
        a.vtuRow.reset();
    }
    if (ranks > 1 && !a.dumpDir.empty())
        throw InputError("--dump-item-buffers", 0, "item buffers are dumped by one process: run without mpirun");
    if (ranks > 1 && a.dropBelow > 0.0)
        throw InputError("--drop-below", 0, "needs the whole matrix in one process: run without mpirun");
    const auto t0 = Clock::now();
    std::vector<std::string> warnings;
    // Formats and flags are settled before the work, so a bad path or combination fails at once.
    if (!a.outputFormat.empty() && a.output.empty() && a.rays.errorOutput.empty())
        throw InputError("--output-format", 0, "needs --output (or --error-output)");
    const bool named = !a.outputFormat.empty();
    const MatrixFormat namedFormat = named ? matrixFormatFromName(a.outputFormat, "--output-format") : MatrixFormat::Csv;
    // .mtx and .h5 are streamed to disk (io/stream_writer.h), except per surface (a K×K matrix).
    const bool hdf5 = endsWith(a.output, ".h5") && !named;
#ifdef FF_LIGHT_BUILD
    if (hdf5) throw NeedsFullBuild{"HDF5"};
#endif
#ifndef FF_WITH_HDF5
    if (hdf5)
        throw InputError(a.output, 0, "this formfactor was built without HDF5, so .h5 output is not available "
                                      "(install libhdf5-dev: scripts/setup.sh)");
#endif
    if (hdf5 && a.bySurface) throw InputError(a.output, 0, "per surface the matrix is written dense: use .csv, .mtx or .npy");
    const MatrixFormat outputFormat = named ? namedFormat
                                      : a.output.empty() || hdf5 ? MatrixFormat::Csv
                                                                 : formatOfPath(a.output);
    const bool streamed = hdf5 || (!a.output.empty() && outputFormat == MatrixFormat::MatrixMarket && !a.bySurface);
    const bool truncate = a.dropBelow > 0.0;
    checkDropBelow(a.dropBelow, a.bySurface, !a.rays.errorOutput.empty(), a.resume, !a.rows.empty());
    if (a.resume && !streamed)
        throw InputError("--resume", 0, "needs a streamed --output: F.mtx or F.h5 (and no --by-surface)");
    checkErrorOutput(a.method, a.rays);
    if (a.vtuRow && a.vtu.empty()) throw InputError("--vtu-row", 0, "needs --vtu FILE.vtu");
    if (!a.vtu.empty() && !endsWith(a.vtu, ".vtu")) throw InputError(a.vtu, 0, "--vtu writes VTK XML: name it *.vtu");
    if (!a.vtu.empty() && a.resume)
        throw InputError("--vtu", 0, "needs every row, which a resumed run does not compute: leave out --resume");
    const VtuEncoding vtuEncoding = vtuEncodingFromName(a.vtuFormat, "--vtu-format");
    const MatrixFormat errorFormat = named                       ? namedFormat
                                     : a.rays.errorOutput.empty() ? MatrixFormat::Csv
                                                                  : formatOfPath(a.rays.errorOutput);
    const bool projection = isProjectionMethod(a.method);
    const bool adaptive = a.method == "adaptive";
    checkMethodOptions(methodSpec(a), a.toleranceGiven);
    if (a.sparse) {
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
    MethodSpec spec = methodSpec(a);
    Progress progress(!a.quiet, isPointMethod(a.method) ? "receivers"
                                : adaptive                 ? "adaptive (rows, obstructed pairs, repairs)"
                                                           : "rows");
    const std::function<void(size_t, size_t)> showProgress = [&](size_t done, size_t total) { progress(done, total); };
    // Under MPI, rank 0 shows the rows written (runDistributed), not one block's receivers.
    if (ranks == 1) spec.progress = showProgress;
#ifdef FF_WITH_EXR
    if (!dumpList.empty()) {
        spec.dumpSelect = [&](size_t r) { return std::binary_search(dumpList.begin(), dumpList.end(), r); };
        spec.dumpSink = [&](ItemBufferDump& d) {
            writeItemBufferExr(receiverDumpPath(a.dumpDir, size_t(d.receiverIndex)), d);
        };
    }
#endif
    const std::unique_ptr<MatrixMethod> method = makeMethod(spec);
    method->setRowBlock(a.rowBlock);
    method->preferBlocks(streamed || ranks > 1);  // memory for one block of rows; rows over the ranks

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
    if (!dumpList.empty()) {
        const size_t receiverCount = makeReceivers(scene, parseReceiverRule(a.receivers)).size();
        if (dumpList.back() >= receiverCount) {
            throw InputError("--dump-receivers", 0,
                             "there is no receiver " + std::to_string(dumpList.back()) + ": " + a.scene +
                                 " with --receivers " + parseReceiverRule(a.receivers).describe() + " has " +
                                 std::to_string(receiverCount) + " (0 to " + std::to_string(receiverCount - 1) + ")");
        }
    }
    if (a.vtuRow && (*a.vtuRow < 0 || size_t(*a.vtuRow) >= scene.patches.size()))
        throw InputError("--vtu-row", 0, "there is no patch " + std::to_string(*a.vtuRow) + ": " + a.scene + " has " +
                                             std::to_string(scene.patches.size()) + " (0 to " +
                                             std::to_string(scene.patches.size() - 1) + ")");
    bool occlusionChecked = false;
    const bool mayOcclude = sceneMayOcclude(scene, &occlusionChecked);

    // The sinks: the matrix streamed to disk, or kept dense or sparse; per surface label with
    // --by-surface; the stated errors dense for --error-output.
    const auto t1 = Clock::now();
    const std::vector<double> areas = separatedAreas(scene);
    const bool withErrors = statesErrors(a.method) && !a.sparse;
    std::unique_ptr<StreamWriter> stream;
    const auto makeStream = [&] {
        std::function<void(const StreamParts&)> finishHdf5;
#ifdef FF_WITH_HDF5
        finishHdf5 = writeHdf5Matrix;
#endif
        stream = std::make_unique<StreamWriter>(a.output, hdf5 ? StreamFormat::Hdf5 : StreamFormat::MatrixMarket,
                                                runIdentity(a, scene, withErrors), method->rowBlock(scene.patches.size()),
                                                a.resume, areas, finishHdf5);
        if (stream->resumed() && !a.quiet)
            std::printf("resume     %s after row %zu of %zu\n", streamPartialDirectory(a.output).c_str(),
                        stream->resumeRow(), scene.patches.size());
    };
    if (streamed && !truncate) makeStream();
    DenseSink dense;
    SparseSink sparse;
    SurfaceSink surfaces;
    // A method that computes its whole matrix before its rows has it in memory anyway: its nonzeros
    // are kept beside the stream for the statistics (reciprocity needs the transposes).
    SparseSink statsRows;
    const bool statsFromRows = stream && !method->streams(scene);
    std::vector<RowSink*> sinks;
    if (stream) sinks.push_back(stream.get());
    if (statsFromRows) sinks.push_back(&statsRows);
    else if (a.sparse || truncate) sinks.push_back(&sparse);
    if (!stream ? !(a.sparse || truncate) : !a.rays.errorOutput.empty()) sinks.push_back(&dense);
    if (a.bySurface) sinks.push_back(&surfaces);
    // The .vtu's row sums and chosen row, whatever keeps the matrix (a stream keeps none of it).
    RowSumSink rowSums(a.vtuRow ? size_t(*a.vtuRow) : RowSumSink::kNoRow);
    if (!a.vtu.empty()) sinks.push_back(&rowSums);
    TeeSink sink(sinks);
    NoSink none;
    const RowRange wanted = parseRows(a.rows, scene.patches.size());
    const size_t from = stream ? stream->resumeRow() : 0;
    const RowRange range{std::max(from, wanted.first), wanted.last};
    PaddedRangeSink padded(sink, from, wanted.first, wanted.last);  // the rows outside --rows, empty
    RowSink& rowsSink = a.rows.empty() ? static_cast<RowSink&>(sink) : padded;
#ifdef FF_WITH_MPI
    nlohmann::json mpiReport;
    if (ranks > 1) {
        // The resume row is rank 0's to know: every rank starts there.
        const uint64_t start = MpiSession::fromRank0(range.first);
        const DistributedStats d = runDistributed(*method, scene, rank == 0 ? rowsSink : none,
                                                  RowRange{size_t(start), range.last}, showProgress);
        if (rank != 0) return 0;
        mpiReport = {{"ranks", ranks}, {"blocks", d.blocks}, {"blocks_per_rank", d.blocksPerRank},
                     {"method_report", d.rankReports.empty() ? "rank 0 computed every row"
                                                             : "rank 0's blocks; each rank's in rank_reports"},
                     {"rank_reports", d.rankReports}};
        for (size_t r = 1; r < d.rankReports.size(); ++r)
            for (const auto& w : d.rankReports[r]["warnings"]) {
                const std::string text = "rank " + std::to_string(r) + ": " + w.get<std::string>();
                if (std::find(warnings.begin(), warnings.end(), text) == warnings.end()) warnings.push_back(text);
            }
    } else {
        method->run(scene, rowsSink, range);
    }
#else
    static_cast<void>(none);
    method->run(scene, rowsSink, range);
#endif
    const MethodReport& m = method->report();
    for (const std::string& w : m.warnings) warnings.push_back(w);
    nlohmann::json truncation;
    if (truncate) {
        TruncationResult t;
        sparse.f = dropBelow(sparse.f, areas, a.dropBelow, t);
        truncation = truncationJson(t, a.dropBelow);
        if (t.emptiedRows > 0)
            warnings.push_back(std::to_string(t.emptiedRows) + " rows lost every entry to --drop-below");
        if (!a.vtu.empty()) {  // the .vtu shows the matrix as written: the truncated one
            rowSums.begin(scene, false);
            for (size_t i = 0; i < sparse.f.n; ++i) {
                const size_t b = sparse.f.rowStart[i], e = sparse.f.rowStart[i + 1];
                rowSums.put(RowView{i, std::span<const uint32_t>(sparse.f.column.data() + b, e - b),
                                    std::span<const double>(sparse.f.value.data() + b, e - b), {}});
            }
        }
        if (streamed) {  // the truncated rows to the streamed file, as a method would push them
            makeStream();
            stream->begin(scene, false);
            for (size_t i = 0; i < sparse.f.n; ++i) {
                const size_t b = sparse.f.rowStart[i], e = sparse.f.rowStart[i + 1];
                stream->put(RowView{i, std::span<const uint32_t>(sparse.f.column.data() + b, e - b),
                                    std::span<const double>(sparse.f.value.data() + b, e - b), {}});
            }
            stream->end();
        }
    }
    const double tCompute = secondsSince(t1);

    MatrixStats stats;
    bool reciprocityChecked = true;
    if (statsFromRows && !truncate && (stream->resumeRow() == 0)) {
        stats = matrixStats(statsRows.f, areas);
    } else if (stream && !truncate) {
        const StreamParts& p = stream->parts();
        stats.minRowSum = p.minRowSum;
        stats.maxRowSum = p.maxRowSum;
        stats.minEntry = p.minEntry;
        stats.nonzeros = p.nonzeros;
        reciprocityChecked = false;  // it needs the transposed entries, which were not kept
    } else {
        stats = a.sparse || truncate ? matrixStats(sparse.f, areas) : matrixStats(dense.f, areas);
    }
    const auto t2 = Clock::now();
    std::vector<double> writtenAreas = areas;
    if (a.bySurface) {
        writtenAreas = surfaces.areas;
        emissivities.clear();  // per surface label there is no one emissivity: the View3D file gets the default
        if (!a.output.empty()) writeMatrix(a.output, surfaces.f, outputFormat, writtenAreas, emissivities);
    } else if (!a.output.empty() && !stream) {
        if (a.sparse || truncate)
            writeMatrix(a.output, sparse.f, outputFormat);
        else
            writeMatrix(a.output, dense.f, outputFormat, writtenAreas, emissivities);
    }
    // Per surface, the stated errors are summed with the same area weights: an upper bound by the
    // triangle inequality (it ignores that the errors of one receiver's entries partly cancel).
    if (!a.rays.errorOutput.empty())
        writeMatrix(a.rays.errorOutput, a.bySurface ? surfaces.errors : dense.errors, errorFormat, writtenAreas,
                    emissivities);
    if (!a.vtu.empty()) {
        std::vector<VtuField> fields{{"area", areas}, {"row_sum", rowSums.sums}};
        std::vector<VtuFieldInteger> fieldData;
        if (a.vtuRow) {
            fields.push_back({"F_row_" + std::to_string(*a.vtuRow), rowSums.kept});
            fieldData.push_back({"F_row_patch", *a.vtuRow});
        }
        writeVtu(a.vtu, scene, fields, vtuEncoding, fieldData);
    }
    const double tWrite = secondsSince(t2);

    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!a.report.empty()) {
        nlohmann::json report = computeReport(scene, a.method, m, {stats, reciprocityChecked, occlusionChecked, mayOcclude, warnings});
        if (!m.errorKind.empty()) report["error_output"] = a.rays.errorOutput;
        if (!a.dumpDir.empty()) report["item_buffer_dumps"] = {{"directory", a.dumpDir}, {"receivers", dumpList}};
        if (!a.rows.empty()) report["rows"] = {wanted.first, wanted.last};
        report["timings_s"] = {{"load", tLoad}, {"compute", tCompute}, {"write", tWrite}, {"total", secondsSince(t0)}};
        report["peak_rss_bytes"] = peakRssBytes();
        if (truncate) report["truncation"] = truncation;
#ifdef FF_WITH_MPI
        if (ranks > 1) report["mpi"] = mpiReport;
#endif
        if (stream)
            report["stream"] = {{"format", hdf5 ? "hdf5" : "mtx"},
                                {"rows_per_block", method->rowBlock(scene.patches.size())},
                                {"resumed_at_row", stream->resumeRow()},
                                {"rows_computed_by_blocks", method->streams(scene)},
                                {"file_bytes", double(std::filesystem::file_size(a.output))}};
        report["by_surface"] = a.bySurface;
        report["output"] = a.output;
        if (!a.vtu.empty())
            report["vtu"] = {{"path", a.vtu}, {"format", a.vtuFormat},
                             {"row", a.vtuRow ? nlohmann::json(*a.vtuRow) : nlohmann::json(nullptr)}};
        writeFileAtomically(a.report, report.dump(2) + "\n");
    }
    if (!a.quiet) {
        std::printf("scene      %s (%zu patches, %zu surfaces)\n", scene.source.c_str(), scene.patches.size(),
                    scene.surfaces.size());
        if (scene.coincidence.any()) std::printf("coincident %s\n", coincidenceLine(scene).c_str());
        std::printf("method     %s%s\n", a.method.c_str(), m.detail.c_str());
        std::printf("time       %.3f s (compute %.3f s)\n", secondsSince(t0), tCompute);
        std::printf("row sums   min %.17g  max %.17g\n", stats.minRowSum, stats.maxRowSum);
        if (reciprocityChecked)
            std::printf("reciprocity max |A_i F_ij - A_j F_ji| / max A_i F_ij = %.3g\n", stats.reciprocityError);
        else
            std::printf("reciprocity not checked (the rows were streamed to disk)\n");
        std::printf("memory     peak %.1f MiB\n", peakRssBytes() / 1048576.0);
        if (!a.output.empty())
            std::printf("matrix     %s (%zux%zu%s)\n", a.output.c_str(), writtenAreas.size(), writtenAreas.size(),
                        a.bySurface ? ", per surface" : stream ? (hdf5 ? ", HDF5 CSR, streamed" : ", streamed")
                                    : a.sparse ? ", sparse" : "");
        if (!a.rays.errorOutput.empty())
            std::printf("errors     %s (%s%s)\n", a.rays.errorOutput.c_str(), m.errorKind.c_str(),
                        a.bySurface ? ", per surface: bound by the triangle inequality" : "");
        if (!a.vtu.empty())
            std::printf("vtu        %s (%zu cells%s)\n", a.vtu.c_str(), scene.patches.size(),
                        a.vtuRow ? (", the row of patch " + std::to_string(*a.vtuRow)).c_str() : "");
        if (!a.report.empty()) std::printf("report     %s\n", a.report.c_str());
        if (!a.dumpDir.empty())
            std::printf("dumps      %zu item buffers in %s\n", dumpList.size(), a.dumpDir.c_str());
    }
    return 0;
}

}  // namespace ff::cli
