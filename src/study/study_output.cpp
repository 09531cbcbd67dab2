// The files the study writes beside its plot scripts: study.csv, study.json and the cost tables
// (study_internal.h).
#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/scene_loader.h"
#include "study/study_internal.h"

namespace ff::study_internal {

namespace fs = std::filesystem;

fs::path prepareStudyDir(const std::string& outputDir) {
    const fs::path dir(outputDir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        throw InputError::ofParameter("output directory", "cannot create the directory '" + outputDir + "': " + ec.message());
    }
    // Fail before the work, not after it.
    writeFileAtomically((dir / "study.csv").string(), "");
    return dir;
}

void writeStudyCsv(const fs::path& dir, const StudyResult& result) {
    writeFileAtomically((dir / "study.csv").string(), [&](std::ostream& o) {
        o.precision(17);
        o << "scene,method,parameter,receivers,seconds,max_abs_error,rms_error,row_sum_deviation,reciprocity_error,"
             "receiver_rms_error,reference_error,warnings,note\n";
        for (const StudyRun& r : result.runs) {
            o << '"' << r.scene << "\"," << r.method << ',' << r.parameter << ',' << r.receivers << ',' << r.seconds
              << ',' << r.maxAbsError << ',' << r.rmsError << ',' << r.rowSumDeviation << ',' << r.reciprocityError
              << ',' << r.receiverRmsError << ',' << r.referenceError << ",\"" << r.warnings << "\",\"" << r.note
              << "\"\n";
        }
    });
}

void writeCostTables(const fs::path& dir, const std::string& suite, const std::vector<std::string>& scenes,
                     const CostTable& costs, const std::vector<OneSetting>& settings) {
    writeFileAtomically((dir / "cost_table.md").string(), costTableMarkdown(costs, scenes, settings, suite));
    writeFileAtomically((dir / "cost_table.csv").string(), costTableCsv(costs));
}

void writeStudyJson(const fs::path& dir, const std::string& suite, const std::vector<std::string>& scenes,
                    const StudyResult& result, const StudySceneInfo& info, const std::vector<OneSetting>& settings,
                    const std::vector<std::string>& scripts) {
    nlohmann::json j;
    j["formfactor_version"] = FF_VERSION;
    j["suite"] = suite;
    j["scenes"] = scenes;
    j["reference"] = "exact where nothing can occlude; else exact minus the shadow-clipped hidden parts "
                     "(study/occluded_reference.h), cross-checked by contour+visibility";
    nlohmann::json refs = nlohmann::json::array();
    for (const StudyReference& r : result.references) {
        nlohmann::json one = {{"scene", r.scene},
                              {"method", r.method},
                              {"stated_error", r.statedError},
                              {"seconds", r.seconds}};
        if (r.crossCheckDifference >= 0.0)
            one["cross_check"] = {{"method", r.crossCheckMethod}, {"max_abs_difference", r.crossCheckDifference}};
        refs.push_back(one);
    }
    j["references"] = refs;
    j["features"] = info.features;
    const auto medianOf = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() / 2];
    };
    j["setup_seconds"] = {{"gl", medianOf(info.glSetup)}, {"rays", medianOf(info.raySetup)}};
    nlohmann::json one = nlohmann::json::array();
    for (const OneSetting& o : settings) {
        nlohmann::json x = {{"tolerance", o.tolerance},
                            {"auto_seconds", o.autoSeconds},
                            {"auto_met_everywhere", o.autoMet}};
        if (o.example)
            x["cheapest_single_setting"] = {{"method", o.example->method},
                                            {"parameter", o.example->parameter},
                                            {"receivers", o.example->receivers},
                                            {"seconds", o.seconds}};
        one.push_back(x);
    }
    j["one_setting"] = one;
    j["skipped"] = result.skipped;
    j["plots"] = {{"drawn", result.plotted}, {"note", result.plotNote}, {"scripts", scripts}};
    j["seconds"] = result.seconds;
    j["timing"] = "runs under 2 s: the median of 3 repeats (under 1 ms: up to 9, until 5 ms of runs), else one run";
    nlohmann::json runs = nlohmann::json::array();
    for (const StudyRun& r : result.runs) {
        runs.push_back({{"scene", r.scene},
                        {"method", r.method},
                        {"parameter", r.parameter},
                        {"receivers", r.receivers},
                        {"seconds", r.seconds},
                        {"max_abs_error", r.maxAbsError},
                        {"rms_error", r.rmsError},
                        {"row_sum_deviation", r.rowSumDeviation},
                        {"reciprocity_error", r.reciprocityError},
                        {"receiver_rms_error", r.receiverRmsError},
                        {"reference_error", r.referenceError},
                        {"warnings", r.warnings},
                        {"note", r.note},
                        {"matrix_hash", r.matrixHash}});
    }
    j["runs"] = runs;
    writeFileAtomically((dir / "study.json").string(), j.dump(2) + "\n");
}

}  // namespace ff::study_internal
