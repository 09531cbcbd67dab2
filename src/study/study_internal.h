// The accuracy study's parts (study.h), shared by its source files and used by runStudy (study.cpp):
// the suites and their sweeps (suites.cpp), the measurement of a run (measure.cpp), the cost table
// and the check of auto (cost_table.cpp), the gnuplot scripts (plots.cpp) and the files it writes
// (study_output.cpp). Internal to src/study.
#pragma once
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/matrix.h"
#include "core/row_estimator.h"
#include "core/scene.h"
#include "methods/method_factory.h"
#include "study/study.h"

namespace ff {


namespace study_internal {

using Clock = std::chrono::steady_clock;
// The progress callback of runStudy: one line per run or note.
using Say = std::function<void(const std::string&)>;

// --- suites and sweeps (suites.cpp) ---------------------------------------------------------------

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

// The stiff suite's OBJ scenes are named data/NAME.obj: found from the working directory, else in the
// source tree's data/ this was built from.
std::string studySceneSource(const std::string& spec);
// The quick suite's sweep, else the default suite's (the stiff scenes run the stiff sweep: sceneSweep).
Sweep suiteSweep(const std::string& suite);
// The sweep one scene runs: the stiff sweep for the stiff scenes (and for every scene with suite
// "stiff"), else `suiteSweepOf` (suiteSweep(suite)); widened where patches may hide one another (more
// receiver rules, contour+visibility's K); the vertices rule as well on the stiff scenes whose
// receivers sit on shared edges.
Sweep sceneSweep(const std::string& suite, const std::string& spec, bool mayOcclude, const Sweep& suiteSweepOf);

// One run of a sweep: the method's spec (methods/method_factory.h) and how the study names it.
struct SweepRun {
    std::string method;     // StudyRun::method: the method's name, or plane(a=A) for the single plane
    double parameter = 0;   // StudyRun::parameter
    std::string receivers;  // the point methods' rule, "" for the others
    MethodSpec spec;
    int seeds = 1;          // montecarlo: kMonteCarloSeeds runs with seeds 1.. (their errors' RMS)
};
// The sweep's runs of the methods this build has, in the study's order: quadrature and contour by
// order, adaptive by tolerance, contour+visibility by K, hemicube and the planes per receiver rule by
// N, montecarlo per rule by rays, auto at kAutoTolerances.
std::vector<SweepRun> sweepRuns(const Sweep& sweep);

// --- the reference and the measurement of a run (measure.cpp) --------------------------------------

// The reference's own error where nothing can occlude: the exact method's, ≤ 2e-14 relative on the
// catalogue (README), so below 1e-13 for entries ≤ 1.
inline constexpr double kExactError = 1e-13;
// Where patches may hide one another: the error asked of each entry of the shadow-clipped reference.
// On cornell?n=2&blocks=1 it states 6.0e-6, a 17th of the finest tolerance auto is asked for (1e-6
// states 2.4e-5 there, in a fifth of the time; the two differ by 7.8e-6, within the coarser one's
// statement).
inline constexpr double kReferenceTolerance = 1e-7;

// Runs under kRepeatBelowSeconds are repeated 3 times and the median is the time, since a single
// run's time varies by tens of percent, enough to flip auto against the single runs; runs under 1 ms
// go on until 9 repeats or 5 ms of runs, since thread start-up makes them vary by milliseconds. The
// last run's matrix is returned through `out`.
inline constexpr double kRepeatBelowSeconds = 2.0;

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

// Monte Carlo's runs: the errors are the RMS over this many seeds, the time the median of their runs.
inline constexpr uint64_t kMonteCarloSeeds = 5;

// What study.json records of each scene beside its runs, in the order of the scenes.
struct StudySceneInfo {
    nlohmann::json features = nlohmann::json::array();  // sceneFeatures' counts
    // What a first item buffer costs before any receiver (a context and the scene uploaded), and an
    // Embree scene; empty without the layer.
    std::vector<double> glSetup, raySetup;
};
// Appends the scene's features and set-up times to `info`.
void recordSceneInfo(const std::string& spec, const Scene& scene, StudySceneInfo& info);

// One scene's reference (StudyReference) with the exact matrix it starts from and that matrix's time.
struct SceneReference {
    StudyReference reference;
    Matrix exact;
    double exactSeconds = 0;
    Matrix truth;  // the reference matrix: exact where nothing can occlude, else the occluded reference
};
SceneReference computeSceneReference(const std::string& spec, const Scene& scene, bool mayOcclude);
// "reference: METHOD; stated error E; S s", the progress line of a scene's reference.
std::string referenceLine(const StudyReference& reference);

std::vector<double> patchAreas(const Scene& scene);
// True when every row of `truth` sums to 1 (a closed room; within 1e-9), and it has rows.
bool rowsSumToOne(const Matrix& truth);
// The run's errors against the reference `exact` (StudyRun's max, rms, row-sum and reciprocity errors).
void measure(StudyRun& run, const Matrix& f, const Matrix& exact, std::span<const double> areas);
// Symptoms a run shows without the reference (see StudyRun::warnings). `closed`: the reference's rows
// all sum to 1 (a closed room), so every row of a consistent method should too.
std::string selfWarnings(const Matrix& f, std::span<const double> areas, bool closed);
// a and b "; "-joined, either alone when the other is empty.
std::string joinWarnings(const std::string& a, const std::string& b);
double rmsDifference(const Matrix& a, const Matrix& b);
// One run's progress line.
std::string line(const std::string& scene, const StudyRun& run);

// The receiver rule's own error: each receiver's row exact (the clipped contour integral), so what
// is left against the exact matrix is the rule alone: the floor under hemicube, plane and montecarlo.
class ExactPointRows final : public RowEstimator {
public:
    explicit ExactPointRows(const Scene& scene) : scene_(scene) {}
    void addRow(const Vec3& point, const Vec3& normal, std::span<double> row) override;

private:
    const Scene& scene_;
};

// --- the cost table and the check of auto (cost_table.cpp) -----------------------------------------

// Met for sure: the run's error plus the reference's own stays within the tolerance.
bool metTolerance(const StudyRun& r, double tolerance);
// The families the summary and the cost table put side by side: the method, the point methods' runs
// of every receiver rule together (the cheapest or most accurate of them counts).
std::string familyOf(const StudyRun& r);
const std::vector<std::string>& summaryFamilies();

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
CostTable costTable(const std::vector<std::string>& scenes, const std::vector<StudyRun>& runs);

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
std::vector<OneSetting> oneSetting(const std::vector<std::string>& scenes, const std::vector<StudyRun>& runs);

std::string costTableMarkdown(const CostTable& t, const std::vector<std::string>& scenes,
                              const std::vector<OneSetting>& settings, const std::string& suite);
std::string costTableCsv(const CostTable& t);

// What auto chose, in one line: the occluded pairs' method (if any) and the analytic part.
std::string autoChoice(const nlohmann::json& autoReport);  // from the report's "auto" object
// The study's check of an auto run against the other runs of its scene (see StudyRun::warnings).
std::string autoCheck(const std::vector<StudyRun>& runs, const StudyRun& a);

// --- plots (plots.cpp) -----------------------------------------------------------------------------

// Writes DIR/SLUG.gp per scene (its runs) and DIR/summary.gp (every scene), and returns the scripts'
// names (without .gp), in that order.
std::vector<std::string> writePlotScripts(const std::filesystem::path& dir, const std::string& suite,
                                          const std::vector<std::string>& scenes, const std::vector<StudyRun>& runs);
// Runs gnuplot on each script in `dir`, its errors appended to DIR/gnuplot.log: result.plotted when
// every script drew its .png and .svg, else result.plotNote says why not (also said).
void runGnuplot(const std::filesystem::path& dir, const std::vector<std::string>& scripts, StudyResult& result,
                const Say& say);

// --- the files (study_output.cpp) ------------------------------------------------------------------

// Creates the output directory (InputError naming the output directory when that fails) and writes an
// empty DIR/study.csv, so that a directory that cannot be written fails before the work, not after it.
std::filesystem::path prepareStudyDir(const std::string& outputDir);
void writeStudyCsv(const std::filesystem::path& dir, const StudyResult& result);
// DIR/cost_table.md and DIR/cost_table.csv.
void writeCostTables(const std::filesystem::path& dir, const std::string& suite, const std::vector<std::string>& scenes,
                     const CostTable& costs, const std::vector<OneSetting>& settings);
void writeStudyJson(const std::filesystem::path& dir, const std::string& suite, const std::vector<std::string>& scenes,
                    const StudyResult& result, const StudySceneInfo& info, const std::vector<OneSetting>& settings,
                    const std::vector<std::string>& scripts);

}  // namespace study_internal
}  // namespace ff
