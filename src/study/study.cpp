// The accuracy study: see study.h. runStudy runs every method over its sweep on each scene against the
// scene's reference; the suites, the measurement, the cost table, the plots and the files it writes
// are in the other sources of src/study (study_internal.h).
#include "study/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/matrix.h"
#include "core/matrix_method.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "core/row_sink.h"
#include "core/scene_hash.h"
#include "io/scene_loader.h"
#include "methods/method_factory.h"
#include "study/occluded_reference.h"
#include "study/study_internal.h"

namespace ff {

using namespace study_internal;

StudyResult runStudy(const StudyOptions& options) {
    const auto tStudy = Clock::now();
    const std::vector<std::string> scenes =
        options.scenes.empty() ? studySuiteScenes(options.suite) : options.scenes;
    if (!options.scenes.empty()) studySuiteScenes(options.suite);  // validates the suite name
    const Sweep suiteSweepOf = suiteSweep(options.suite);
    const auto say = [&](const std::string& line) {
        if (options.progress) options.progress(line);
    };

    const std::filesystem::path dir = prepareStudyDir(options.outputDir);

    StudyResult result;
#ifndef FF_WITH_GL
    result.skipped.push_back("hemicube, plane: built without the GL rasterizers (ff::raster)");
#endif
#ifndef FF_WITH_EMBREE
    result.skipped.push_back("montecarlo: built without Embree (ff::rays)");
#endif
    for (const std::string& s : result.skipped) say("skipped " + s);
    StudySceneInfo sceneInfo;

    for (const std::string& spec : scenes) {
        const Scene scene = loadScene(studySceneSource(spec));
        const std::vector<double> areas = patchAreas(scene);
        const bool mayOcclude = sceneMayOcclude(scene);
        recordSceneInfo(spec, scene, sceneInfo);
        SceneReference sceneReference = computeSceneReference(spec, scene, mayOcclude);
        StudyReference& reference = sceneReference.reference;
        const Matrix& exact = sceneReference.exact;
        const double exactSeconds = sceneReference.exactSeconds;
        const Matrix& truth = sceneReference.truth;
        say(spec + " " + referenceLine(reference));
        const Sweep sweep = sceneSweep(options.suite, spec, mayOcclude, suiteSweepOf);
        const bool closed = rowsSumToOne(truth);
        // The unoccluded methods on a scene whose patches may hide one another.
        const std::string blindWarning = mayOcclude ? "ignores visibility: patches of this scene may hide others" : "";

        std::map<std::string, Matrix> atReceivers;
        // methodWarnings: what the method itself reported (pairMethodWarnings, the point methods' report).
        const auto record = [&](StudyRun run, const Matrix& f, const std::vector<std::string>& methodWarnings = {}) {
            run.scene = spec;
            run.referenceError = reference.statedError;
            measure(run, f, truth, areas);
            run.matrixHash = matrixHashString(f);
            run.warnings.clear();
            for (const std::string& w : methodWarnings) run.warnings = joinWarnings(run.warnings, w);
            run.warnings = joinWarnings(run.warnings, selfWarnings(f, areas, closed));
            run.receiverRmsError =
                run.receivers.empty() ? run.rmsError : rmsDifference(f, atReceivers.at(run.receivers));
            say(line(spec, run));
            result.runs.push_back(run);
        };

        // The receiver rules' exact matrices (with exact point visibility where patches may hide one
        // another): the reference of receiver_rms_error. gauss:2 is among them (montecarlo's rule).
        std::vector<std::string> allRules = sweep.projectionReceivers;
        for (const auto& [rule, rays] : sweep.rayReceivers) {
            static_cast<void>(rays);
            if (std::find(allRules.begin(), allRules.end(), rule) == allRules.end()) allRules.push_back(rule);
        }
        for (const std::string& rule : allRules) {
            const std::vector<Receiver> receivers = makeReceivers(scene, parseReceiverRule(rule));
            ExactPointRows estimator(scene);
            Matrix f;
            StudyRun run;
            run.method = "receivers";
            run.parameter = double(receivers.size());
            run.receivers = rule;
            run.seconds = mayOcclude ? timeRuns([&] { return visibleReceiverMatrix(scene, receivers); }, f)
                                     : timeRuns([&] { return assembleFromReceivers(scene, receivers, estimator); }, f);
            atReceivers[rule] = f;
            record(run, f, {});
        }

        {
            StudyRun run;
            run.method = "exact";
            run.parameter = 0;
            run.seconds = exactSeconds;
            record(run, exact, blindWarning.empty() ? std::vector<std::string>{} : std::vector<std::string>{blindWarning});
        }
        // Every method of the sweep through the seam (methods/method_factory.h): what a run needs before
        // its first row (a GL context, an Embree scene) is prepared outside the time.
        double crossCheck = -1.0;
        int crossCheckK = 0;
        for (const SweepRun& sr : sweepRuns(sweep)) {
            StudyRun run;
            run.method = sr.method;
            run.parameter = sr.parameter;
            run.receivers = sr.receivers;
            if (sr.seeds == 1) {
                const std::unique_ptr<MatrixMethod> method = makeMethod(sr.spec);
                method->prepare(scene);
                Matrix f;
                run.seconds = timeRuns(
                    [&] {
                        DenseSink sink;
                        method->run(scene, sink);
                        return std::move(sink.f);
                    },
                    f);
                const MethodReport& report = method->report();
                if (sr.spec.method == "adaptive") {
                    // its note: the bound it stated (max over entries), which the fit compares with the error
                    const nlohmann::json& a = report.fragment.at("adaptive");
                    char text[160];
                    std::snprintf(text, sizeof text, "stated bound %.3g; %zu obstructed pairs, %zu unconverged",
                                  a.at("achieved_bound").get<double>(), a.at("obstructed_pairs").get<size_t>(),
                                  a.at("unconverged_pairs").get<size_t>());
                    run.note = text;
                } else if (sr.spec.method == "auto") {
                    run.note = autoChoice(report.fragment.at("auto"));
                }
                record(run, f, report.warnings);
                if (sr.spec.method == "contour+visibility") {
                    crossCheck = result.runs.back().maxAbsError;
                    crossCheckK = sr.spec.visibilitySamples;
                }
                if (sr.spec.method == "auto") {
                    // Did it meet the tolerance, and did it cost more than kAutoCostSlack times the cheapest
                    // single run of this scene that met it?
                    StudyRun& recorded = result.runs.back();
                    recorded.warnings = joinWarnings(recorded.warnings, autoCheck(result.runs, recorded));
                    if (!recorded.warnings.empty()) say("  check: " + recorded.warnings);
                }
                continue;
            }
            // One seed's error on scenes of a few patches swings by 2x; the errors are the RMS over the
            // seeds (the time the median of their runs), so the law shows.
            std::vector<double> seconds;
            StudyRun sum;
            std::string warnings;
            int seedsWarned = 0;
            for (int seed = 1; seed <= sr.seeds; ++seed) {
                MethodSpec seeded = sr.spec;
                seeded.seed = uint64_t(seed);
                const std::unique_ptr<MatrixMethod> method = makeMethod(seeded);
                method->prepare(scene);
                DenseSink sink;
                const auto t0 = Clock::now();
                method->run(scene, sink);
                seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
                const Matrix& f = sink.f;
                if (!run.matrixHash.empty()) run.matrixHash.push_back('+');
                run.matrixHash.append(matrixHashString(f));
                StudyRun one = run;
                measure(one, f, truth, areas);
                // the first seed's symptoms that has any, and in how many seeds there were some
                std::string w;
                for (const std::string& m : method->report().warnings) w = joinWarnings(w, m);
                w = joinWarnings(w, selfWarnings(f, areas, closed));
                if (!w.empty()) {
                    if (warnings.empty()) warnings = w;
                    ++seedsWarned;
                }
                const double atRules = rmsDifference(f, atReceivers.at(run.receivers));
                sum.maxAbsError += one.maxAbsError * one.maxAbsError;
                sum.rmsError += one.rmsError * one.rmsError;
                sum.rowSumDeviation += one.rowSumDeviation * one.rowSumDeviation;
                sum.reciprocityError += one.reciprocityError * one.reciprocityError;
                sum.receiverRmsError += atRules * atRules;
            }
            std::sort(seconds.begin(), seconds.end());
            const double k = double(sr.seeds);
            run.seconds = seconds[seconds.size() / 2];
            run.maxAbsError = std::sqrt(sum.maxAbsError / k);
            run.rmsError = std::sqrt(sum.rmsError / k);
            run.rowSumDeviation = std::sqrt(sum.rowSumDeviation / k);
            run.reciprocityError = std::sqrt(sum.reciprocityError / k);
            run.receiverRmsError = std::sqrt(sum.receiverRmsError / k);
            if (seedsWarned > 0) {
                char seedText[96];
                std::snprintf(seedText, sizeof seedText, " (the first warned seed; %d of %d warned)", seedsWarned,
                              sr.seeds);
                warnings += seedText;
            }
            run.warnings = warnings;
            run.scene = spec;
            run.referenceError = reference.statedError;
            say(line(spec, run));
            result.runs.push_back(run);
        }
        if (crossCheck >= 0.0) {
            char text[96];
            std::snprintf(text, sizeof text, "contour+visibility K=%d", crossCheckK);
            reference.crossCheckMethod = text;
            reference.crossCheckDifference = crossCheck;
        }
        result.references.push_back(reference);
    }

    writeStudyCsv(dir, result);
    const std::vector<std::string> scripts = writePlotScripts(dir, options.suite, scenes, result.runs);
    const CostTable costs = costTable(scenes, result.runs);
    const std::vector<OneSetting> settings = oneSetting(scenes, result.runs);
    writeCostTables(dir, options.suite, scenes, costs, settings);
    runGnuplot(dir, scripts, result, say);
    result.seconds = std::chrono::duration<double>(Clock::now() - tStudy).count();
    writeStudyJson(dir, options.suite, scenes, result, sceneInfo, settings, scripts);
    return result;
}

}  // namespace ff
