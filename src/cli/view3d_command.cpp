// convert and view3d: any scene to View3D input, and View3D's run of a .vs3 model (view3d/view3d.h).
#include "cli/commands.h"

#include <cmath>

#include "analytic/pair_matrix.h"
#include "io/scene_loader.h"
#include "io/vs3_reader.h"
#include "io/vs3_writer.h"
#include "view3d/view3d.h"

namespace ff::cli {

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

// `View3D INPUT.vs3 OUTPUT`: the model's controls decide what is written (encl, emit, out, row, col).
int runView3D(const View3DArgs& a) {
    const auto t0 = Clock::now();
    const Vs3Model model = readVs3(a.input, {.strictPlanarity = a.strictPlanarity});
    for (const std::string& w : model.scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const Vs3Controls& c = model.controls;
    if (a.method == "exact") {
        bool obstructions = false;
        for (const Vs3Surface& s : model.surfaces) obstructions = obstructions || s.type == Vs3Type::Obstruction;
        if (obstructions || withComputeScene(model, [](const Scene& scene) { return sceneMayOcclude(scene); }))
            std::fprintf(stderr, "warning: %s; --method exact ignores visibility (unoccluded factors)\n",
                         obstructions ? "the model has O (obstruction) surfaces" : "some surfaces may block others");
    }
    const auto t1 = Clock::now();
    const double tRead = std::chrono::duration<double>(t1 - t0).count();
    View3DMatrix computed;
    if (a.method == "adaptive")
        computed = computeView3DMatrix(model, c.eps, a.threads,
                                       a.obstructedTest == "sum" ? ObstructedTest::Sum : ObstructedTest::Element);
    else
        computed.f = computeView3DMatrix(model, c.eps, a.threads, false);
    Matrix raw = std::move(computed.f);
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
    const auto t2 = Clock::now();
    writeView3DFile(a.output, r.file);
    const double tWrite = secondsSince(t2);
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
        if (a.method == "adaptive")
            std::printf("method     adaptive, eps %.3g, obstructed test %s: stated error max %.3g per entry%s\n", c.eps,
                        a.obstructedTest.c_str(), computed.stats.maxBound,
                        computed.stats.unconvergedPairs ? " (some pairs reached maxO above the test)" : "");
        else
            std::printf("method     %s\n", a.method.c_str());
        std::printf("output     %s (%zu surfaces, %s%s%s)\n", a.output.c_str(), f.n, c.out ? "binary" : "text",
                    c.encl ? ", enclosure" : "", c.emit ? ", script-F" : "");
        if (c.encl)
            std::printf("normalise  %d sweeps, max row error before the last %.3g\n", r.normalization.iterations,
                        r.normalization.maxRowError);
        if (a.method == "adaptive") {
            const AdaptiveStats& s = computed.stats;
            std::printf(
                "pairs      %zu in view: %zu unobstructed (closed form %zu, %zu congruent), %zu obstructed (%zu "
                "hidden, %zu escalated, %zu congruent); %llu point factors, %llu visible point factors\n",
                s.pairs, s.pairs - s.obstructedPairs, s.exactPairs, s.congruentClosedForms, s.obstructedPairs,
                s.hiddenPairs, s.escalatedPairs, s.congruentPairs, static_cast<unsigned long long>(s.pointEvaluations),
                static_cast<unsigned long long>(s.shadowEvaluations));
        }
        std::printf("row sums   min %.17g  max %.17g\n", lo, hi);
        std::printf("time       %.3g s (read %.3g s, compute %.3g s, write %.3g s)\n", secondsSince(t0), tRead,
                    tCompute, tWrite);
    }
    return 0;
}

}  // namespace ff::cli
