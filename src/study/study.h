// The accuracy study (`formfactor study`): every method over a sweep of its resolution on a suite of
// unoccluded scenes whose exact matrix (computePairMatrix, PairMethod::Exact, ~1e-14) is the reference.
// Each run records its wall time and its errors against that reference; runStudy writes them as
// DIR/study.csv and DIR/study.json and, with gnuplot on PATH, draws error against time (log-log).
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace ff {

// "quick" (three small scenes, the CI test) or "default" (adds cornell, hinge and a finer cube).
// Throws InputError naming --suite for anything else.
std::vector<std::string> studySuiteScenes(const std::string& suite);

struct StudyRun {
    std::string scene;      // builtin spec
    // quadrature, contour, hemicube, plane(a=10), montecarlo; "receivers": exact rows at the receiving
    // points, the receiver rule's own error (the floor under the point methods)
    std::string method;
    double parameter = 0;   // order, N, rays per receiver, or (receivers) the number of receivers
    std::string receivers;  // receiver rule of the point methods, "" for the pair methods
    double seconds = 0;     // median of 3 repeats when one run takes under 0.2 s, else one run
    double maxAbsError = 0;      // max_ij |F_ij - F_exact_ij|
    double rmsError = 0;         // over all n² entries
    double rowSumDeviation = 0;  // max_i |Σ_j F_ij - Σ_j F_exact_ij|
    double reciprocityError = 0; // matrixStats: max |A_i F_ij - A_j F_ji| / max A_i F_ij
    // Point methods: RMS against the exact rows at the same receivers, the method's own error without
    // the receiver rule's; pair methods: rms_error.
    double receiverRmsError = 0;
};

struct StudyOptions {
    std::string suite = "quick";
    std::string outputDir = "study-results";
    std::function<void(const std::string&)> progress;  // one line per run or note
};

struct StudyResult {
    std::vector<StudyRun> runs;
    std::vector<std::string> skipped;  // methods whose layer is not built, one line each
    bool plotted = false;              // gnuplot ran and every plot was written
    std::string plotNote;              // why the plots were skipped or failed, else ""
    double seconds = 0;                // the whole study
};

// Creates outputDir if missing (InputError naming --output when that or writing fails).
StudyResult runStudy(const StudyOptions& options);

}  // namespace ff
