// The accuracy study (`formfactor study`): every method over a sweep of its resolution on a suite of
// scenes whose reference is the exact matrix (computePairMatrix, PairMethod::Exact, ~1e-14) where
// nothing can occlude, and the shadow-clipped occluded reference (study/occluded_reference.h, its
// error stated) where patches may hide one another.
// Each run records its wall time and its errors against that reference; runStudy writes them as
// DIR/study.csv and DIR/study.json, the cost to reach each tolerance as DIR/cost_table.md and
// DIR/cost_table.csv, and a gnuplot script per scene and a summary (DIR/*.gp), which it draws (error
// against time, log-log, .png and .svg) when gnuplot is on PATH.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace ff {

// "quick" (four small scenes, one of them occluded; the CI test), "default" (adds two Cornell boxes, one
// with its blocks, a hinge and a finer cube), "stiff" (near-singular configurations: tiny gaps, shared
// edges, grazing hinges, aspect 1e3..1e4, tiny-far and huge-close patches, translations 1e3..1e7, many
// small patches, a patch through the receivers' plane, a file at coordinates ~1e6; a reduced sweep, see
// docs/accuracy.md) or "all" (default then stiff). Throws InputError naming the suite for anything else.
std::vector<std::string> studySuiteScenes(const std::string& suite);

struct StudyRun {
    std::string scene;      // builtin spec
    // exact, quadrature, contour, adaptive, contour+visibility, hemicube, plane(a=10), plane(a=3),
    // montecarlo, auto; "receivers": exact rows (with exact point visibility where patches may hide one another)
    // at the receiving points, the receiver rule's own error (the floor under the point methods)
    std::string method;
    // order, N, rays per receiver, K (contour+visibility), the tolerance (adaptive, auto), 0 (exact), or
    // (receivers) the number of receivers
    double parameter = 0;
    std::string receivers;  // receiver rule of the point methods, "" for the pair methods
    // The median of 3 repeats when a run takes under 2 s (under 1 ms: up to 9, until 5 ms of runs), else
    // one run; montecarlo: the median over its seeds.
    double seconds = 0;
    double maxAbsError = 0;      // max_ij |F_ij - F_exact_ij|
    double rmsError = 0;         // over all n² entries
    double rowSumDeviation = 0;  // max_i |Σ_j F_ij - Σ_j F_exact_ij|
    double reciprocityError = 0; // matrixStats: max |A_i F_ij - A_j F_ji| / max A_i F_ij
    // Point methods: RMS against the exact rows at the same receivers, the method's own error without
    // the receiver rule's; pair methods: rms_error.
    double receiverRmsError = 0;
    double referenceError = 0;   // the scene's reference's stated error (StudyReference)
    // What the run itself flags without the reference matrix: entries negative or not finite, a row
    // sum above 1, reciprocity off by more than 1e-3, a closed scene's row sum off 1 by more than 1e-3,
    // an unoccluded method on a scene whose patches may hide others; for auto, the study's check of it
    // (tolerance not met, or more than kAutoCostSlack times the cheapest single run that met it plus
    // kAutoCostFloorSeconds).
    // "; "-separated, "" when none.
    std::string warnings;
    std::string note;  // auto: what it chose; adaptive: the bound it stated; else ""
    // matrixHashString of the run's matrix (montecarlo: of its seeds' hashes, "+"-joined): equal hashes
    // mean bit-identical matrices, so a change to the code can show it left every result as it was.
    std::string matrixHash;
};

// The reference of one scene: the exact matrix where nothing can occlude, else exact minus the hidden
// parts by shadow clipping (study/occluded_reference.h), cross-checked by contour+visibility at K = 32
// when Embree is built.
struct StudyReference {
    std::string scene;
    std::string method;
    double statedError = 0;
    double seconds = 0;
    std::string crossCheckMethod;       // "" when none ran
    double crossCheckDifference = -1;   // max |F_check - F_reference|; < 0 when none ran
};

// The tolerances auto runs at in every suite, and the slack of the study's cost check: auto may take
// up to kAutoCostSlack times the cheapest single run that met the tolerance plus kAutoCostFloorSeconds.
// The ratio because run times vary by ±15-25 % from run to run (README) and auto's time includes its
// plan (the culler over all pairs) and the GL context or Embree scene it builds, which the single runs'
// times leave out; the floor because thread start-up makes sub-millisecond runs vary by milliseconds,
// so their ratios say nothing.
inline constexpr double kAutoTolerances[] = {1e-2, 1e-3, 1e-4};
inline constexpr double kAutoCostSlack = 1.5;
inline constexpr double kAutoCostFloorSeconds = 5e-3;

// True for the scenes of the stiff suite (they run its reduced sweep, also within "all").
bool isStiffStudyScene(const std::string& scene);

struct StudyOptions {
    std::string suite = "quick";
    std::string outputDir = "study-results";
    // Non-empty: these scenes instead of the suite's (the sweep: with suite "stiff" the stiff sweep for
    // all, else the stiff sweep for the stiff scenes and the suite's for the others). For tests.
    std::vector<std::string> scenes;
    std::function<void(const std::string&)> progress;  // one line per run or note
};

struct StudyResult {
    std::vector<StudyRun> runs;
    std::vector<StudyReference> references;  // one per scene
    std::vector<std::string> skipped;  // methods whose layer is not built, one line each
    bool plotted = false;              // gnuplot ran and every plot was written
    std::string plotNote;              // why the plots were skipped or failed, else ""
    double seconds = 0;                // the whole study
};

// Creates outputDir if missing (InputError naming the output directory when that fails; writing a file
// there throws InputError naming the file).
StudyResult runStudy(const StudyOptions& options);

}  // namespace ff
