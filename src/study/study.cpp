// The accuracy study: see study.h. Every method runs unoccluded scenes against the exact matrix, so the
// errors are the methods' own (discretisation, aliasing, sampling, receiver rule), not visibility.
#include "study/study.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <tuple>

#include "analytic/adaptive.h"
#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "core/error.h"
#include "core/matrix.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "core/scene_hash.h"
#include "io/scene_loader.h"
#include "auto/auto_method.h"
#include "auto/error_model.h"
#include "study/occluded_reference.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/malley.h"
#include "rays/visibility.h"
#endif

namespace ff {

namespace {

using Clock = std::chrono::steady_clock;

struct Sweep {
    std::vector<int> orders{1, 2, 4, 8, 16};
    std::vector<int> resolutions;
    std::vector<double> planeExtents;
    std::vector<std::string> projectionReceivers;
    std::vector<int> rays;
    // Monte Carlo's receiver rules, each with the most rays per receiver it runs.
    std::vector<std::pair<std::string, int>> rayReceivers{{"gauss:2", 1 << 30}};
    std::vector<int> visibilitySamples;  // contour+visibility's K (scenes that may occlude only)
    // adaptive's tolerances (its per-entry target; exact shadow clipping where patches may hide others)
    std::vector<double> adaptiveTolerances{1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
};

// The reference's own error where nothing can occlude: the exact method's, ≤ 2e-14 relative on the
// catalogue (README), so below 1e-13 for entries ≤ 1.
constexpr double kExactError = 1e-13;
// Where patches may hide one another: the error asked of each entry of the shadow-clipped reference.
// Measured on cornell?n=2&blocks=1 (2 cores, loaded): 1e-6 states 2.4e-5 in 4.7 s, 1e-7 states 6.0e-6
// in 24 s (the two differ by 7.8e-6, within the coarser one's statement): a 17th of the finest
// tolerance auto is asked for.
constexpr double kReferenceTolerance = 1e-7;

const std::vector<std::string>& stiffScenes() {
    static const std::vector<std::string> scenes = {
        // touching or nearly touching: gap/size 1e-1 .. 1e-8, and the shared edge
        "builtin:perpendicular-squares?gap=1e-1", "builtin:perpendicular-squares?gap=1e-4",
        "builtin:perpendicular-squares?gap=1e-8", "builtin:perpendicular-squares?gap=0",
        // nearly closed hinge (shared edge, 1 degree)
        "builtin:hinge?angle=1",
        // grazing, nearly coplanar: angle = 180 deg - 1e-3 rad, - 1e-6 rad, - 1e-9 rad
        "builtin:hinge?angle=179.94270422048791", "builtin:hinge?angle=179.99994270422049",
        "builtin:hinge?angle=179.99999994270422",
        // aspect ratios 1e3 and 1e4
        "builtin:parallel-squares?a=1e3&b=1&d=1", "builtin:parallel-squares?a=1e4&b=1&d=1",
        // tiny far, huge close
        "builtin:parallel-squares?a=1e-6&d=1e3", "builtin:parallel-squares?a=1e3&d=1e-3",
        // translated closed room: the float limits of the GL path
        "builtin:cube?n=2&tx=1e3", "builtin:cube?n=2&tx=1e5", "builtin:cube?n=2&tx=1e7",
        // many small patches around each receiver
        "builtin:cube?n=8",
        // many small patches around one receiver: a 0.1 square under a 2 x 2 ceiling of 32 x 32 tiles
        "data/receiver_under_grid.obj",
        // a patch partly behind the receivers' plane (a wall leaning through the floor's plane)
        "data/wall_through_floor.obj",
        // receivers on edges: the vertices rule (stiffVertexReceivers) where patches share an edge at 60
        // and 90 degrees
        "builtin:hinge?angle=60",
        // a scene from a file with coordinates ~1e6 (re-centred by the reader): builtin:cube?n=2 there
        "data/cube_at_1e6.obj"};
    return scenes;
}

// Stiff scenes whose point methods also run with the vertices rule: receivers at the patches' corners,
// on the edges they share with their neighbours (nudged 1e-3 of the way into their patch, receivers.h).
bool stiffVertexReceivers(const std::string& scene) {
    return scene == "builtin:hinge?angle=60" || scene == "builtin:perpendicular-squares?gap=0";
}

// The stiff suite's OBJ scenes are named data/NAME.obj: found from the working directory, else in the
// source tree's data/ this was built from.
std::string studySceneSource(const std::string& spec) {
    if (!spec.starts_with("data/") || std::filesystem::exists(spec)) return spec;
    return std::string(FF_DATA_DIR) + spec.substr(4);
}

Sweep stiffSweep() {
    Sweep s;
    s.orders = {4, 16};
    s.resolutions = {64, 256};
    s.planeExtents = {10.0};
    s.projectionReceivers = {"gauss:2"};
    s.rays = {1000, 10000};
    s.adaptiveTolerances.clear();  // not part of the stiff study (its own tests cover those pairs)
    return s;
}

Sweep suiteSweep(const std::string& suite) {
    Sweep s;
    if (suite == "quick") {
        s.adaptiveTolerances = {1e-2, 1e-3, 1e-4};
        s.resolutions = {16, 32, 64, 128};
        s.planeExtents = {10.0};
        s.projectionReceivers = {"gauss:2"};
        s.rays = {100, 1000, 10000};
    } else {
        s.resolutions = {16, 32, 64, 128, 256, 512};
        s.planeExtents = {10.0, 3.0};
        s.projectionReceivers = {"gauss:2", "centroid"};
        s.rays = {100, 1000, 10000, 100000};
    }
    return s;
}

// Where patches may hide one another: the receiver rule's error is what dominates the point methods
// (visibility makes the integrand jump across a patch), so gauss:4 and gauss:8 join, Monte Carlo's only
// up to 1e4 rays (1e3 in the quick suite; the study's time), the single plane keeps its default extent only, and
// contour+visibility runs K = 2..32 (its K = 32 is the reference's cross-check).
Sweep occludedSweep(Sweep s, bool quick) {
    std::vector<std::string> rules;
    for (const std::string& r : s.projectionReceivers)
        if (r != "centroid") rules.push_back(r);
    for (const char* r : {"gauss:4", "gauss:8"})
        if (std::find(rules.begin(), rules.end(), r) == rules.end()) rules.push_back(r);
    s.projectionReceivers = rules;
    s.planeExtents = {10.0};
    const int most = quick ? 1000 : 10000;  // the quick suite is the CI test: its time counts
    s.rayReceivers = {{"gauss:2", 1 << 30}, {"gauss:4", most}, {"gauss:8", most}};
    s.visibilitySamples = {2, 4, 8, 16, 32};
    return s;
}

// Runs under 2 s are repeated 3 times and the median is the time (one run of 1.3-1.6 s swung by 20-30 %
// between studies, enough to flip auto against the single runs); sub-millisecond runs on until 9
// repeats or 5 ms of runs, since on the loaded 2-core machine they swing by milliseconds (thread
// start-up), which 3 repeats did not tame. The last run's matrix is returned through `out`.
constexpr double kRepeatBelowSeconds = 2.0;

template <class F>
double timeRuns(F&& compute, Matrix& out) {
    std::vector<double> t;
    double total = 0.0;
    for (int k = 0; k < 9; ++k) {
        const auto t0 = Clock::now();
        out = compute();
        t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        total += t.back();
        if (t.front() >= kRepeatBelowSeconds || (k >= 2 && (t.front() >= 1e-3 || total >= 5e-3))) break;
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

std::vector<double> patchAreas(const Scene& scene) {
    std::vector<double> a;
    for (const Patch& p : scene.patches) a.push_back(p.area);
    return a;
}

void measure(StudyRun& run, const Matrix& f, const Matrix& exact, std::span<const double> areas) {
    double maxAbs = 0.0, sumSq = 0.0, rowDev = 0.0;
    for (size_t i = 0; i < f.n; ++i) {
        double rowF = 0.0, rowE = 0.0;
        for (size_t j = 0; j < f.n; ++j) {
            const double d = f(i, j) - exact(i, j);
            maxAbs = std::max(maxAbs, std::abs(d));
            sumSq += d * d;
            rowF += f(i, j);
            rowE += exact(i, j);
        }
        rowDev = std::max(rowDev, std::abs(rowF - rowE));
    }
    run.maxAbsError = maxAbs;
    run.rmsError = f.n ? std::sqrt(sumSq / double(f.n * f.n)) : 0.0;
    run.rowSumDeviation = rowDev;
    run.reciprocityError = matrixStats(f, areas).reciprocityError;
}

// Symptoms a run shows without the reference (see StudyRun::warnings). `closed`: the reference's rows
// all sum to 1 (a closed room), so every row of a consistent method should too.
std::string selfWarnings(const Matrix& f, std::span<const double> areas, bool closed) {
    std::vector<std::string> w;
    bool negative = false, nonFinite = false;
    double maxRow = 0.0, maxClosedDev = 0.0;
    for (size_t i = 0; i < f.n; ++i) {
        double row = 0.0;
        for (size_t j = 0; j < f.n; ++j) {
            const double v = f(i, j);
            if (!std::isfinite(v)) nonFinite = true;
            else if (v < -1e-12) negative = true;
            row += v;
        }
        maxRow = std::max(maxRow, row);
        maxClosedDev = std::max(maxClosedDev, std::abs(row - 1.0));
    }
    char text[96];
    if (nonFinite) w.push_back("non-finite entries");
    if (negative) w.push_back("negative entries");
    if (maxRow > 1.0 + 1e-6) {
        std::snprintf(text, sizeof text, "row sum %.6g > 1", maxRow);
        w.push_back(text);
    }
    if (closed && maxClosedDev > 1e-3) {
        std::snprintf(text, sizeof text, "closed scene: row sum off 1 by %.3g", maxClosedDev);
        w.push_back(text);
    }
    const double recip = matrixStats(f, areas).reciprocityError;
    if (!(recip <= 1e-3)) {
        std::snprintf(text, sizeof text, "reciprocity error %.3g", recip);
        w.push_back(text);
    }
    std::string out;
    for (const std::string& s : w) {
        if (!out.empty()) out += "; ";
        out += s;
    }
    return out;
}

std::string joinWarnings(const std::string& a, const std::string& b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    std::string out = a;
    out += "; ";
    out += b;
    return out;
}

// The receiver rule's own error: each receiver's row exact (the clipped contour integral), so what
// is left against the exact matrix is the rule alone: the floor under hemicube, plane and montecarlo.
class ExactPointRows final : public RowEstimator {
public:
    explicit ExactPointRows(const Scene& scene) : scene_(scene) {}
    void addRow(const Vec3& point, const Vec3& normal, std::span<double> row) override {
        for (size_t j = 0; j < scene_.patches.size(); ++j) {
            const Patch& p = scene_.patches[j];
            row[j] += pointToPolygonFormFactor(point, normal, p.vertices, p.normal);
        }
    }

private:
    const Scene& scene_;
};

double rmsDifference(const Matrix& a, const Matrix& b) {
    double sumSq = 0.0;
    for (size_t k = 0; k < a.values.size(); ++k) sumSq += (a.values[k] - b.values[k]) * (a.values[k] - b.values[k]);
    return a.values.empty() ? 0.0 : std::sqrt(sumSq / double(a.values.size()));
}

std::string line(const std::string& scene, const StudyRun& run) {
    char text[320];
    std::snprintf(text, sizeof text, "%-32s %-14s %8g %-9s %9.4f s  max %.3e  rms %.3e  rms@receivers %.3e",
                  scene.c_str(), run.method.c_str(), run.parameter, run.receivers.c_str(), run.seconds,
                  run.maxAbsError, run.rmsError, run.receiverRmsError);
    std::string out = text;
    if (!run.note.empty()) {
        out += "  {";
        out += run.note;
        out += "}";
    }
    if (!run.warnings.empty()) {
        out += "  [";
        out += run.warnings;
        out += "]";
    }
    return out;
}

[[maybe_unused]] constexpr uint64_t kMonteCarloSeeds = 5;

std::string slug(const std::string& scene) {
    std::string s;
    for (char c : scene) {
        const bool keep = std::isalnum(static_cast<unsigned char>(c)) != 0;
        if (keep) s += c;
        else if (!s.empty() && s.back() != '_') s += '_';
    }
    while (!s.empty() && s.back() == '_') s.pop_back();
    return s;
}

std::string seriesName(const StudyRun& r) {
    return r.receivers.empty() ? r.method : r.method + " " + r.receivers;
}

bool gnuplotOnPath() {
    const char* path = std::getenv("PATH");
    if (!path) return false;
    std::stringstream s(path);
    std::string dir;
    while (std::getline(s, dir, ':')) {
        if (dir.empty()) continue;
        std::error_code ec;
        if (std::filesystem::exists(std::filesystem::path(dir) / "gnuplot", ec)) return true;
    }
    return false;
}

// One gnuplot script drawing `runs` (max error against seconds, one line per series) as NAME.png and
// NAME.svg. The data sit in the script as datablocks, so each .gp file stands alone.
std::string plotScript(const std::string& name, const std::string& title, const std::vector<StudyRun>& runs,
                       bool seriesWithScene) {
    std::vector<std::string> series;
    for (const StudyRun& r : runs) {
        std::string key = seriesName(r);
        if (seriesWithScene) key = r.scene + ": " + key;
        if (std::find(series.begin(), series.end(), key) == series.end()) series.push_back(key);
    }
    std::ostringstream o;
    o.precision(17);
    o << "# formfactor study: max |F - F_exact| against wall time\n";
    for (size_t k = 0; k < series.size(); ++k) {
        o << "$s" << k << " << EOD\n";
        for (const StudyRun& r : runs) {
            std::string key = seriesName(r);
            if (seriesWithScene) key = r.scene + ": " + key;
            // log axes: an error of 0 (exact to the last bit) is drawn at 1e-17
            if (key == series[k]) o << std::max(r.seconds, 1e-7) << ' ' << std::max(r.maxAbsError, 1e-17) << '\n';
        }
        o << "EOD\n";
    }
    o << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n";
    o << "set xlabel 'wall time (s)'\nset ylabel 'max |F - F_{exact}|'\nset grid\n";
    o << "set key outside right top font ',8'\nset title \"" << title << "\" noenhanced\n";
    std::ostringstream plot;
    plot << "plot ";
    for (size_t k = 0; k < series.size(); ++k) {
        if (k) plot << ", ";
        plot << "$s" << k << " using 1:2 with linespoints title \"" << series[k] << "\" noenhanced";
    }
    plot << "\n";
    o << "set terminal pngcairo size 1100,700\nset output '" << name << ".png'\n" << plot.str();
    o << "set terminal svg size 1100,700\nset output '" << name << ".svg'\n" << plot.str();
    o << "set output\n";
    return o.str();
}

// Met for sure: the run's error plus the reference's own stays within the tolerance.
bool metTolerance(const StudyRun& r, double tolerance) { return r.maxAbsError + r.referenceError <= tolerance; }

// The families the summary and the cost table put side by side: the method, the point methods' runs
// of every receiver rule together (the cheapest or most accurate of them counts).
std::string familyOf(const StudyRun& r) { return r.method; }

const std::vector<std::string>& summaryFamilies() {
    static const std::vector<std::string> f = {
        "exact",    "contour",     "quadrature", "adaptive",   "contour+visibility",
        "hemicube", "plane(a=10)", "plane(a=3)", "montecarlo", "auto"};
    return f;
}

// One panel per scene: per family the lower envelope of its runs (for each run time, the smallest
// error any run of the family reached by then), so the point methods' receiver rules show as one line;
// auto as its three tolerances, the tolerances as dashed lines.
std::string summaryScript(const std::string& name, const std::string& title, const std::vector<std::string>& scenes,
                          const std::vector<StudyRun>& runs) {
    std::ostringstream o;
    o.precision(6);
    o << "# formfactor study summary: per scene, max |F - F_reference| against wall time, every method\n";
    const std::vector<std::string>& families = summaryFamilies();
    for (size_t s = 0; s < scenes.size(); ++s) {
        for (size_t f = 0; f < families.size(); ++f) {
            std::vector<std::pair<double, double>> points;
            for (const StudyRun& r : runs)
                if (r.scene == scenes[s] && familyOf(r) == families[f])
                    points.push_back({std::max(r.seconds, 1e-7), std::max(r.maxAbsError, 1e-17)});
            std::sort(points.begin(), points.end());
            o << "$d" << s << "_" << f << " << EOD\n";
            double best = INFINITY;
            for (const auto& [t, e] : points) {
                if (families[f] != "auto" && !(e < best)) continue;  // the envelope keeps improvements only
                best = std::min(best, e);
                o << t << ' ' << e << '\n';
            }
            if (points.empty()) o << "NaN NaN\n";
            o << "EOD\n";
        }
    }
    const size_t columns = scenes.size() <= 4 ? 2 : 3;
    const size_t rows = (scenes.size() + 1 + columns - 1) / columns;  // one more panel for the key
    const auto body = [&](std::ostream& out) {
        out << "set multiplot layout " << rows << "," << columns << " title \"" << title
            << ": max |F - F_{ref}| against wall time (lower envelope per method)\" noenhanced\n";
        out << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\nset grid\n";
        out << "set xlabel 'wall time (s)'\nset ylabel 'max error'\nunset key\n";
        for (size_t s = 0; s < scenes.size(); ++s) {
            out << "set title \"" << scenes[s] << "\" noenhanced\n";
            out << "plot 1e-2 with lines lc rgb '#bbbbbb' dt 2 notitle, 1e-3 with lines lc rgb '#bbbbbb' dt 2 notitle, "
                   "1e-4 with lines lc rgb '#bbbbbb' dt 2 notitle";
            for (size_t f = 0; f < families.size(); ++f) {
                out << ", $d" << s << "_" << f << " using 1:2 with "
                    << (families[f] == "auto" ? "points pt 7 ps 1.6" : "linespoints pt 7 ps 0.5") << " lt " << f + 1
                    << " title \"" << families[f] << "\" noenhanced";
            }
            out << "\n";
        }
        // The key alone in the last panel.
        out << "set key center center font ',11'\nunset border\nunset tics\nunset xlabel\nunset ylabel\nunset grid\n"
               "set title ''\nunset logscale\nset xrange [0:1]\nset yrange [0:1]\nplot ";
        for (size_t f = 0; f < families.size(); ++f) {
            if (f) out << ", ";
            out << "NaN with " << (families[f] == "auto" ? "points pt 7 ps 1.6" : "linespoints pt 7 ps 0.5") << " lt "
                << f + 1 << " title \"" << (families[f] == "auto" ? "auto (T = 1e-2, 1e-3, 1e-4)" : families[f])
                << "\" noenhanced";
        }
        out << "\nunset multiplot\n";
        out << "set border\nset tics\nunset xrange\nunset yrange\nset key default\n";
    };
    const char* colours[] = {"#000000", "#1f77b4", "#8c564b", "#e377c2", "#17becf",
                             "#d62728", "#ff7f0e", "#e6c229", "#2ca02c", "#9467bd"};
    for (size_t f = 0; f < families.size(); ++f)
        o << "set linetype " << f + 1 << " lc rgb '" << colours[f % 10] << "' lw 1.5\n";
    o << "set terminal pngcairo size " << 520 * columns << "," << 400 * rows << " font ',9'\n";
    o << "set output '" << name << ".png'\n";
    body(o);
    o << "set terminal svg size " << 520 * columns << "," << 400 * rows << " font ',9'\n";
    o << "set output '" << name << ".svg'\n";
    body(o);
    o << "set output\n";
    return o.str();
}

// Cost to reach each tolerance: per scene and family the fastest run whose max error plus the
// reference's stated error is within it (for auto: its run at that tolerance, if it met it).
struct CostCell {
    const StudyRun* run = nullptr;
};
struct CostTable {
    std::vector<std::string> families;
    // [family][scene][tolerance]
    std::vector<std::vector<std::array<CostCell, 3>>> cells;
};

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

// One setting for the whole suite: per tolerance, the cheapest single method at one parameter and
// receiver rule (what a user who does not know the answers would run) whose run met the tolerance on
// every scene of the suite, by its time summed over them; and auto's sum at that tolerance (all runs
// met it, or not).
struct OneSetting {
    double tolerance = 0.0;
    const StudyRun* example = nullptr;  // the setting's run on the first scene (method, parameter, receivers)
    double seconds = INFINITY;          // summed over the scenes
    double autoSeconds = 0.0;
    bool autoMet = true;
    size_t autoRuns = 0;
};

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

std::string runLabel(const StudyRun& r) {
    char p[48];
    std::snprintf(p, sizeof p, "%g", r.parameter);
    std::string s = r.method == "auto" || r.method == "adaptive" ? std::string("T=") + p : std::string(p);
    if (!r.receivers.empty()) s += " " + r.receivers;
    return s;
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

std::string quoteShell(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') q += "'\\''";
        else q += c;
    }
    return q + "'";
}

// What auto chose, in one line: the occluded pairs' method (if any) and the analytic part.
std::string autoChoice(const AutoPlan& plan) {
    std::string s;
    if (!plan.occluded.method.empty()) {
        s = plan.occluded.method + " " + plan.occluded.parameters + " on the pairs that may be occluded; ";
    }
    s += plan.unoccluded.parameters;
    if (!plan.meetsTolerance) s += " (none predicted to meet the tolerance)";
    return s;
}

// The study's check of an auto run against the other runs of its scene (see StudyRun::warnings).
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

}  // namespace

bool isStiffStudyScene(const std::string& scene) {
    const std::vector<std::string>& s = stiffScenes();
    return std::find(s.begin(), s.end(), scene) != s.end();
}

std::vector<std::string> studySuiteScenes(const std::string& suite) {
    // The blocker oracle is the occluded scene of the quick suite (3 patches; its reference has a
    // closed form to check against), the Cornell box with its two blocks the default suite's furniture.
    std::vector<std::string> scenes = {"builtin:cube?n=2", "builtin:perpendicular-squares",
                                       "builtin:parallel-squares?d=0.5", "builtin:blocker?h=0.4&z=1.5"};
    if (suite == "quick") return scenes;
    if (suite == "stiff") return stiffScenes();
    if (suite == "default" || suite == "all") {
        scenes.insert(scenes.end(), {"builtin:cornell?n=3", "builtin:hinge?angle=120", "builtin:cube?n=4",
                                     "builtin:cornell?n=2&blocks=1"});
        if (suite == "all") scenes.insert(scenes.end(), stiffScenes().begin(), stiffScenes().end());
        return scenes;
    }
    std::string message = "expected quick, default, stiff or all, got '";
    message += suite;
    message += "'";
    throw InputError::ofParameter("suite", message);
}

StudyResult runStudy(const StudyOptions& options) {
    const auto tStudy = Clock::now();
    const std::vector<std::string> scenes =
        options.scenes.empty() ? studySuiteScenes(options.suite) : options.scenes;
    if (!options.scenes.empty()) studySuiteScenes(options.suite);  // validates the suite name
    const Sweep suiteSweepOf = suiteSweep(options.suite);
    const auto say = [&](const std::string& line) {
        if (options.progress) options.progress(line);
    };

    namespace fs = std::filesystem;
    const fs::path dir(options.outputDir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        throw InputError::ofParameter("output directory", "cannot create the directory '" + options.outputDir + "': " + ec.message());
    }
    // Fail before the work, not after it.
    writeFileAtomically((dir / "study.csv").string(), "");

    StudyResult result;
#ifndef FF_WITH_GL
    result.skipped.push_back("hemicube, plane: built without the GL rasterizers (ff::raster)");
#endif
#ifndef FF_WITH_EMBREE
    result.skipped.push_back("montecarlo: built without Embree (ff::rays)");
#endif
    for (const std::string& s : result.skipped) say("skipped " + s);
    nlohmann::json featuresJson = nlohmann::json::array();
    std::vector<double> glSetup, raySetup;

    for (const std::string& spec : scenes) {
        const Scene scene = loadScene(studySceneSource(spec));
        const std::vector<double> areas = patchAreas(scene);
        const bool mayOcclude = sceneMayOcclude(scene);
        {
            const SceneFeatures f = sceneFeatures(scene);
            featuresJson.push_back({{"scene", spec},
                                    {"patches", f.patches},
                                    {"triangles", f.triangles},
                                    {"pairs", f.exchangingPairs},
                                    {"near_pairs", f.nearPairs},
                                    {"flagged_pairs", f.flaggedPairs},
                                    {"flagged_rows", f.flaggedRows}});
        }
#ifdef FF_WITH_GL
        {
            // What a first item buffer costs before any receiver: a context and the scene uploaded.
            const auto t0 = Clock::now();
            ProjectionRowEstimator estimator(scene, ProjectionOptions{});
            glSetup.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        }
#endif
#ifdef FF_WITH_EMBREE
        {
            const auto t0 = Clock::now();
            const RayScene built(scene, 0);
            raySetup.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        }
#endif
        PairOptions exactOptions;
        exactOptions.method = PairMethod::Exact;
        StudyReference reference;
        reference.scene = spec;
        Matrix exact;
        const double exactSeconds = timeRuns([&] { return computePairMatrix(scene, exactOptions); }, exact);
        Matrix truth;
        if (!mayOcclude) {
            truth = exact;
            reference.method = "exact (nothing can occlude)";
            reference.statedError = kExactError;
            reference.seconds = exactSeconds;
        } else {
            const auto t0 = Clock::now();
            OccludedReference occluded = computeOccludedReference(scene, kReferenceTolerance);
            reference.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
            char text[160];
            std::snprintf(text, sizeof text,
                          "exact minus shadow-clipped hidden parts, adaptive to %g per entry (%zu of %zu pairs)",
                          kReferenceTolerance, occluded.visibilityPairs, occluded.pairs);
            reference.method = text;
            reference.statedError = occluded.maxError;
            truth = std::move(occluded.f);
        }
        {
            char text[200];
            std::snprintf(text, sizeof text, "reference: %s; stated error %.2e; %.2f s", reference.method.c_str(),
                          reference.statedError, reference.seconds);
            say(spec + " " + text);
        }
        Sweep sweep = mayOcclude ? occludedSweep(options.suite == "stiff" || isStiffStudyScene(spec)
                                                            ? stiffSweep()
                                                            : suiteSweepOf,
                                                        options.suite == "quick")
                            : options.suite == "stiff" || isStiffStudyScene(spec) ? stiffSweep()
                                                                                  : suiteSweepOf;
        if (isStiffStudyScene(spec) && stiffVertexReceivers(spec)) {
            sweep.projectionReceivers.push_back("vertices");
            sweep.rayReceivers.push_back({"vertices", 1 << 30});
        }
        bool closed = truth.n > 0;
        for (size_t i = 0; i < truth.n && closed; ++i) {
            double row = 0.0;
            for (size_t j = 0; j < truth.n; ++j) row += truth(i, j);
            closed = std::abs(row - 1.0) < 1e-9;
        }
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

    // CSV and the plot scripts.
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
    std::vector<std::string> scripts;
    for (const std::string& spec : scenes) {
        std::vector<StudyRun> mine;
        for (const StudyRun& r : result.runs)
            if (r.scene == spec) mine.push_back(r);
        const std::string name = slug(spec);
        writeFileAtomically((dir / (name + ".gp")).string(), plotScript(name, spec, mine, false));
        scripts.push_back(name);
    }
    writeFileAtomically(
        (dir / "summary.gp").string(),
        summaryScript("summary", "formfactor study (" + options.suite + " suite)", scenes, result.runs));
    scripts.push_back("summary");
    const CostTable costs = costTable(scenes, result.runs);
    const std::vector<OneSetting> settings = oneSetting(scenes, result.runs);
    writeFileAtomically((dir / "cost_table.md").string(), costTableMarkdown(costs, scenes, settings, options.suite));
    writeFileAtomically((dir / "cost_table.csv").string(), costTableCsv(costs));

    if (!gnuplotOnPath()) {
        result.plotNote = "gnuplot not on PATH: plots skipped (the .gp scripts are written; apt-get install gnuplot-nox)";
        say(result.plotNote);
    } else {
        result.plotted = true;
        for (const std::string& name : scripts) {
            std::string command = "cd ";
            command += quoteShell(dir.string());
            command += " && gnuplot ";
            command += quoteShell(name + ".gp");
            command += " 2>>gnuplot.log";
            const int rc = std::system(command.c_str());
            if (rc != 0 || !fs::exists(dir / (name + ".png")) || !fs::exists(dir / (name + ".svg"))) {
                result.plotted = false;
                result.plotNote = "gnuplot failed on " + name + ".gp (see gnuplot.log)";
                say(result.plotNote);
            }
        }
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - tStudy).count();

    nlohmann::json j;
    j["formfactor_version"] = FF_VERSION;
    j["suite"] = options.suite;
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
    j["features"] = featuresJson;
    const auto medianOf = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() / 2];
    };
    j["setup_seconds"] = {{"gl", medianOf(glSetup)}, {"rays", medianOf(raySetup)}};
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
    return result;
}

}  // namespace ff
