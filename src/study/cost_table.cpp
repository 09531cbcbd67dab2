// The cost to reach each tolerance (cost_table.md, cost_table.csv) and the study's check of auto
// against the single runs (study_internal.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "auto/error_model.h"
#include "study/study_internal.h"

namespace ff::study_internal {

namespace {

std::string runLabel(const StudyRun& r) {
    char p[48];
    std::snprintf(p, sizeof p, "%g", r.parameter);
    std::string s = r.method == "auto" || r.method == "adaptive" ? std::string("T=") + p : std::string(p);
    if (!r.receivers.empty()) s += " " + r.receivers;
    return s;
}

}  // namespace

bool metTolerance(const StudyRun& r, double tolerance) { return r.maxAbsError + r.referenceError <= tolerance; }

std::string familyOf(const StudyRun& r) { return r.method; }

const std::vector<std::string>& summaryFamilies() {
    static const std::vector<std::string> f = {
        "exact",    "contour",     "quadrature", "adaptive",   "contour+visibility",
        "hemicube", "plane(a=10)", "plane(a=3)", "montecarlo", "auto"};
    return f;
}

CostTable costTable(const std::vector<std::string>& scenes, const std::vector<StudyRun>& runs) {
    CostTable t;
    t.families = summaryFamilies();
    t.cells.assign(t.families.size(), std::vector<std::array<CostCell, 3>>(scenes.size()));
    for (size_t f = 0; f < t.families.size(); ++f) {
        for (size_t s = 0; s < scenes.size(); ++s) {
            for (size_t k = 0; k < 3; ++k) {
                const double tolerance = kAutoTolerances[k];
                const StudyRun* best = nullptr;
                for (const StudyRun& r : runs) {
                    if (r.scene != scenes[s] || familyOf(r) != t.families[f]) continue;
                    if (r.method == "auto" && r.parameter != tolerance) continue;
                    if (!metTolerance(r, tolerance)) continue;
                    if (!best || r.seconds < best->seconds) best = &r;
                }
                t.cells[f][s][k].run = best;
            }
        }
    }
    return t;
}

std::vector<OneSetting> oneSetting(const std::vector<std::string>& scenes, const std::vector<StudyRun>& runs) {
    std::vector<OneSetting> out;
    for (double tolerance : kAutoTolerances) {
        OneSetting o;
        o.tolerance = tolerance;
        std::map<std::tuple<std::string, double, std::string>, std::vector<const StudyRun*>> settings;
        for (const StudyRun& r : runs) {
            if (r.method == "receivers") continue;
            if (r.method == "auto") {
                if (r.parameter != tolerance) continue;
                o.autoSeconds += r.seconds;
                o.autoMet = o.autoMet && metTolerance(r, tolerance);
                ++o.autoRuns;
                continue;
            }
            settings[{r.method, r.parameter, r.receivers}].push_back(&r);
        }
        o.autoMet = o.autoMet && o.autoRuns == scenes.size();
        for (const auto& [key, list] : settings) {
            if (list.size() != scenes.size()) continue;  // not run on every scene (one run per scene each)
            double sum = 0.0;
            bool met = true;
            for (const StudyRun* r : list) {
                met = met && metTolerance(*r, tolerance);
                sum += r->seconds;
            }
            if (met && sum < o.seconds) {
                o.seconds = sum;
                o.example = list.front();
            }
        }
        out.push_back(o);
    }
    return out;
}

std::string costTableMarkdown(const CostTable& t, const std::vector<std::string>& scenes,
                              const std::vector<OneSetting>& settings, const std::string& suite) {
    std::ostringstream o;
    char text[160];
    o << "# Cost to reach a max abs error of 1e-2, 1e-3, 1e-4 (" << suite << " suite)\n\n";
    o << "Wall time (s) of the fastest run of each method whose max |F - F_ref| plus the reference's stated error "
         "is within the tolerance; for auto, its run at that tolerance when it met it. — : no run of the sweep got "
         "there. Geometric mean over the scenes the method reached (how many of "
      << scenes.size() << ").\n\n";
    o << "| method | 1e-2 | 1e-3 | 1e-4 |\n|---|---|---|---|\n";
    for (size_t f = 0; f < t.families.size(); ++f) {
        o << "| " << t.families[f];
        for (size_t k = 0; k < 3; ++k) {
            double logSum = 0.0;
            size_t reached = 0;
            for (size_t s = 0; s < scenes.size(); ++s) {
                if (const StudyRun* r = t.cells[f][s][k].run) {
                    logSum += std::log(std::max(r->seconds, 1e-7));
                    ++reached;
                }
            }
            if (reached == 0) {
                o << " | —";
            } else {
                std::snprintf(text, sizeof text, " | %.2g s (%zu/%zu)", std::exp(logSum / double(reached)), reached,
                              scenes.size());
                o << text;
            }
        }
        o << " |\n";
    }
    o << "\n## One setting for the whole suite\n\nThe cheapest single method at one parameter (and receiver rule) "
         "whose run met the tolerance on every one of the "
      << scenes.size()
      << " scenes, by its time summed over them, against auto's runs at that tolerance summed the same way.\n\n"
         "| tolerance | cheapest single setting that met it on every scene | its time | auto's time | auto met it "
         "everywhere |\n|---|---|---|---|---|\n";
    for (const OneSetting& one : settings) {
        std::snprintf(text, sizeof text, "| %g | ", one.tolerance);
        o << text;
        if (one.example) {
            o << one.example->method;
            if (one.example->method != "exact") o << " " << runLabel(*one.example);
            std::snprintf(text, sizeof text, " | %.3g s | %.3g s (%.2fx) |", one.seconds, one.autoSeconds,
                          one.autoSeconds / one.seconds);
        } else {
            std::snprintf(text, sizeof text, "none | — | %.3g s |", one.autoSeconds);
        }
        o << text << (one.autoMet ? " yes |\n" : " no |\n");
    }
    o << "\n## Per scene\n\nEach cell: seconds (the run) for 1e-2 / 1e-3 / 1e-4.\n\n| method |";
    for (const std::string& s : scenes) o << " `" << s << "` |";
    o << "\n|---|";
    for (size_t s = 0; s < scenes.size(); ++s) o << "---|";
    o << "\n";
    for (size_t f = 0; f < t.families.size(); ++f) {
        o << "| " << t.families[f] << " |";
        for (size_t s = 0; s < scenes.size(); ++s) {
            for (size_t k = 0; k < 3; ++k) {
                if (k) o << " /";
                if (const StudyRun* r = t.cells[f][s][k].run) {
                    if (r->method == "exact") std::snprintf(text, sizeof text, " %.2g", r->seconds);
                    else std::snprintf(text, sizeof text, " %.2g (%s)", r->seconds, runLabel(*r).c_str());
                    o << text;
                } else {
                    o << " —";
                }
            }
            o << " |";
        }
        o << "\n";
    }
    return o.str();
}

std::string costTableCsv(const CostTable& t) {
    std::ostringstream o;
    o.precision(17);
    o << "scene,method,tolerance,seconds,parameter,receivers,max_abs_error\n";
    for (size_t f = 0; f < t.families.size(); ++f) {
        for (size_t s = 0; s < t.cells[f].size(); ++s) {
            for (size_t k = 0; k < 3; ++k) {
                const StudyRun* r = t.cells[f][s][k].run;
                if (!r) continue;
                o << '"' << r->scene << "\"," << t.families[f] << ',' << kAutoTolerances[k] << ',' << r->seconds << ','
                  << r->parameter << ',' << r->receivers << ',' << r->maxAbsError << '\n';
            }
        }
    }
    return o.str();
}

std::string autoChoice(const nlohmann::json& autoReport) {
    const nlohmann::json& chosen = autoReport.at("chosen");
    std::string s;
    if (const nlohmann::json& o = chosen.at("occluded_pairs"); !o.is_null())
        s = o.at("method").get<std::string>() + " " + o.at("parameters").get<std::string>() +
            " on the pairs that may be occluded; ";
    s += chosen.at("unoccluded_pairs").at("parameters").get<std::string>();
    if (!autoReport.at("meets_tolerance").get<bool>()) s += " (none predicted to meet the tolerance)";
    return s;
}

std::string autoCheck(const std::vector<StudyRun>& runs, const StudyRun& a) {
    const double tolerance = a.parameter;
    const StudyRun* cheapest = nullptr;
    for (const StudyRun& r : runs) {
        if (r.scene != a.scene || r.method == "auto" || r.method == "receivers") continue;
        if (metTolerance(r, tolerance) && (!cheapest || r.seconds < cheapest->seconds)) cheapest = &r;
    }
    char text[320];
    std::vector<std::string> w;
    if (!metTolerance(a, tolerance)) {
        if (a.maxAbsError - a.referenceError <= tolerance) {
            std::snprintf(text, sizeof text, "auto: error %.3g undecided against tolerance %g (reference error %.2g)",
                          a.maxAbsError, tolerance, a.referenceError);
        } else {
            std::snprintf(text, sizeof text, "auto: error %.3g above tolerance %g%s", a.maxAbsError, tolerance,
                          cheapest ? "" : " (no single run of the sweep met it either)");
        }
        w.push_back(text);
    }
    if (cheapest && a.seconds > kAutoCostSlack * cheapest->seconds + kAutoCostFloorSeconds) {
        std::string name = cheapest->method;
        if (cheapest->method != "exact") {
            name += " ";
            char p[32];
            std::snprintf(p, sizeof p, "%g", cheapest->parameter);
            name += p;
        }
        if (!cheapest->receivers.empty()) name += " " + cheapest->receivers;
        std::snprintf(text, sizeof text, "auto: %.3g s, %.1fx the cheapest single run meeting %g (%s, %.3g s)",
                      a.seconds, a.seconds / cheapest->seconds, tolerance, name.c_str(), cheapest->seconds);
        w.push_back(text);
    }
    std::string out;
    for (const std::string& s : w) out = joinWarnings(out, s);
    return out;
}

}  // namespace ff::study_internal
