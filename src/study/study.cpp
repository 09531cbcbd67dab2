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

#include "analytic/adaptive.h"
#include "analytic/pair_matrix.h"
#include "core/matrix.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "core/scene_hash.h"
#include "io/scene_loader.h"
#include "auto/auto_method.h"
#include "study/occluded_reference.h"
#include "study/study_internal.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/malley.h"
#include "rays/visibility.h"
#endif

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
        for (PairMethod m : {PairMethod::Quadrature, PairMethod::Contour}) {
            for (int order : sweep.orders) {
                PairOptions po;
                po.method = m;
                po.order = order;
                Matrix f;
                StudyRun run;
                run.method = pairMethodName(m);
                run.parameter = order;
                run.seconds = timeRuns([&] { return computePairMatrix(scene, po); }, f);
                std::vector<std::string> warned = pairMethodWarnings(scene, po);
                if (!blindWarning.empty()) warned.insert(warned.begin(), blindWarning);
                record(run, f, warned);
            }
        }
        // adaptive (analytic/adaptive.h): its parameter is the tolerance asked of each entry, its note the
        // bound it stated (max over entries), which the fit compares with the measured error.
        for (double tolerance : sweep.adaptiveTolerances) {
            AdaptiveOptions ao;
            ao.tolerance = tolerance;
            AdaptiveStats stats;
            Matrix f;
            StudyRun run;
            run.method = "adaptive";
            run.parameter = tolerance;
            run.seconds = timeRuns(
                [&] {
                    AdaptiveResult r = computeAdaptiveMatrix(scene, ao);
                    stats = r.stats;
                    return std::move(r.f);
                },
                f);
            char text[160];
            std::snprintf(text, sizeof text, "stated bound %.3g; %zu obstructed pairs, %zu unconverged", stats.maxBound,
                          stats.obstructedPairs, stats.unconvergedPairs);
            run.note = text;
            std::vector<std::string> warned;
            if (stats.unconvergedPairs > 0) warned.push_back("obstructed pairs reached the refinement limit");
            record(run, f, warned);
        }

#ifdef FF_WITH_EMBREE
        double crossCheck = -1.0;
        for (int k : sweep.visibilitySamples) {
            VisibilityOptions vo;
            vo.samples = k;
            Matrix f;
            StudyRun run;
            run.method = "contour+visibility";
            run.parameter = k;
            run.seconds = timeRuns([&] { return computeContourVisibility(scene, vo).f; }, f);
            record(run, f);
            crossCheck = result.runs.back().maxAbsError;
        }
        if (crossCheck >= 0.0) {
            char text[96];
            std::snprintf(text, sizeof text, "contour+visibility K=%d", sweep.visibilitySamples.back());
            reference.crossCheckMethod = text;
            reference.crossCheckDifference = crossCheck;
        }
#endif

#ifdef FF_WITH_GL
        for (const std::string& rules : sweep.projectionReceivers) {
            const std::vector<Receiver> receivers = makeReceivers(scene, parseReceiverRule(rules));
            std::vector<std::pair<ProjectionMethod, double>> variants{{ProjectionMethod::Hemicube, 0.0}};
            for (double a : sweep.planeExtents) variants.push_back({ProjectionMethod::Plane, a});
            for (const auto& [method, extent] : variants) {
                for (int n : sweep.resolutions) {
                    ProjectionOptions po;
                    po.method = method;
                    po.resolution = n;
                    if (method == ProjectionMethod::Plane) po.planeHalfWidth = extent;
                    ProjectionRowEstimator estimator(scene, po);
                    Matrix f;
                    StudyRun run;
                    if (method == ProjectionMethod::Hemicube) {
                        run.method = "hemicube";
                    } else {
                        char name[32];
                        std::snprintf(name, sizeof name, "plane(a=%g)", extent);
                        run.method = name;
                    }
                    run.parameter = n;
                    run.receivers = rules;
                    run.seconds = timeRuns([&] { return assembleFromReceivers(scene, receivers, estimator); }, f);
                    record(run, f, estimator.report()["warnings"].get<std::vector<std::string>>());
                }
            }
        }
#endif

#ifdef FF_WITH_EMBREE
        const RayScene rays(scene, 0);
        for (const auto& [rules, maxRays] : sweep.rayReceivers) {
            const std::vector<Receiver> receivers = makeReceivers(scene, parseReceiverRule(rules));
            for (int n : sweep.rays) {
                if (n > maxRays) continue;
                // One seed's error on scenes of a few patches swings by 2x; the errors are the RMS over
                // kMonteCarloSeeds seeds (the time the median of their runs), so the law shows.
                StudyRun run;
                run.method = "montecarlo";
                run.parameter = n;
                run.receivers = rules;
                std::vector<double> seconds;
                StudyRun sum;
                std::string warnings;
                int seedsWarned = 0;
                for (uint64_t seed = 1; seed <= kMonteCarloSeeds; ++seed) {
                    MalleyOptions mo;
                    mo.rays = n;
                    mo.seed = seed;
                    mo.stratification = Stratification::Jittered;
                    const MalleyRowEstimator estimator(rays, mo);
                    const auto t0 = Clock::now();
                    const Matrix f = assembleMonteCarlo(scene, receivers, estimator, 0).f;
                    if (!run.matrixHash.empty()) run.matrixHash.push_back('+');
                    run.matrixHash.append(matrixHashString(f));
                    seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
                    StudyRun one = run;
                    measure(one, f, truth, areas);
                    // the first seed's symptoms that has any, and in how many seeds there were some
                    std::string w;
                    const nlohmann::json report = estimator.report();
                    for (const auto& m : report["warnings"]) w = joinWarnings(w, m.get<std::string>());
                    w = joinWarnings(w, selfWarnings(f, areas, closed));
                    if (!w.empty()) {
                        if (warnings.empty()) warnings = w;
                        ++seedsWarned;
                    }
                    const double atRules = rmsDifference(f, atReceivers.at(rules));
                    sum.maxAbsError += one.maxAbsError * one.maxAbsError;
                    sum.rmsError += one.rmsError * one.rmsError;
                    sum.rowSumDeviation += one.rowSumDeviation * one.rowSumDeviation;
                    sum.reciprocityError += one.reciprocityError * one.reciprocityError;
                    sum.receiverRmsError += atRules * atRules;
                }
                std::sort(seconds.begin(), seconds.end());
                const double k = double(kMonteCarloSeeds);
                run.seconds = seconds[seconds.size() / 2];
                run.maxAbsError = std::sqrt(sum.maxAbsError / k);
                run.rmsError = std::sqrt(sum.rmsError / k);
                run.rowSumDeviation = std::sqrt(sum.rowSumDeviation / k);
                run.reciprocityError = std::sqrt(sum.reciprocityError / k);
                run.receiverRmsError = std::sqrt(sum.receiverRmsError / k);
                if (seedsWarned > 0) {
                    char seedText[96];
                    std::snprintf(seedText, sizeof seedText, " (the first warned seed; %d of %d warned)", seedsWarned,
                                  int(kMonteCarloSeeds));
                    warnings += seedText;
                }
                run.warnings = warnings;
                run.scene = spec;
                run.referenceError = reference.statedError;
                say(line(spec, run));
                result.runs.push_back(run);
            }
        }
#endif
        // auto at each tolerance, then the check: did it meet the tolerance, and did it cost more than
        // kAutoCostSlack times the cheapest single run of this scene that met it?
        for (double tolerance : kAutoTolerances) {
            AutoOptions ao;
            ao.tolerance = tolerance;
            AutoResult last;
            Matrix f;
            StudyRun run;
            run.method = "auto";
            run.parameter = tolerance;
            run.seconds = timeRuns(
                [&] {
                    last = computeAuto(scene, ao);
                    return last.f;
                },
                f);
            run.note = autoChoice(last.plan);
            record(run, f, last.warnings);
            StudyRun& recorded = result.runs.back();
            recorded.warnings = joinWarnings(recorded.warnings, autoCheck(result.runs, recorded));
            if (!recorded.warnings.empty()) say("  check: " + recorded.warnings);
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
