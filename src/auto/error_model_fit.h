// auto's measured error and cost tables (auto/error_model.h). Generated, do not edit: refit with
//   ./build/src/formfactor study --suite default --output study-results
//   python3 scripts/fit_error_model.py study-results ./build/src/formfactor > src/auto/error_model_fit.h
// Fitted 2026-12-25 from the default suite (520 runs, formfactor 0.1.0) on the 2-core build machine (Release,
// llvmpipe); costs are seconds there with all threads. Errors are max |F - F_reference| per entry.
#pragma once
#include <limits>

namespace ff::fit {

inline constexpr double kNotMeasured = std::numeric_limits<double>::infinity();

// Where patches may hide one another: the receiver rule's own error (the `receivers` runs: exact
// point visibility at the gauss:K points), max over those scenes:
//   builtin:blocker?h=0.4&z=1.5
//   builtin:cornell?n=2&blocks=1
inline constexpr int kRuleOrders[] = {2, 4, 8};
inline constexpr double kRuleOccludedError[] = {0.0459, 0.0378, 0.00745};
// Each point method's excess over its receiver rule's floor (max over scenes and gauss rules of
// max(0, error - floor)); Monte Carlo's is the RMS over its 5 seeds, jittered.
inline constexpr int kResolutions[] = {16, 32, 64, 128, 256, 512};
inline constexpr double kHemicubeExcess[] = {0.0223, 0.00707, 0.00717, 0.00172, 0.000235, 0.000145};
inline constexpr double kPlaneExcess[] = {0.25, 0.12, 0.0777, 0.0332, 0.0185, 0.00403};  // extent a = 10
inline constexpr int kRays[] = {100, 1000, 10000, 100000};
inline constexpr double kMonteCarloExcess[] = {0.0186, 0.00438, 0.000547, 0.000105};
// contour+visibility's max error on the occluded scenes (exact on the cleared pairs).
inline constexpr int kVisibilitySamples[] = {2, 4, 8, 16, 32};
inline constexpr double kContourVisibilityError[] = {0.0279, 0.0152, 0.00762, 0.00274, 0.00128};
// adaptive (the whole matrix, exact shadow clipping) at each tolerance asked: the max over the suite's
// scenes where patches may hide one another (kAdaptiveError) and over the others (kAdaptiveOpenError)
// of its measured error plus the reference's stated error, and the largest ratio of a run's max error
// to the max bound it stated.
inline constexpr double kAdaptiveTolerances[] = {0.1, 0.01, 0.001, 0.0001, 1e-05, 1e-06};
inline constexpr double kAdaptiveError[] = {0.0137, 0.00639, 0.000125, 2.82e-05, 2.19e-05, 1.24e-05};
inline constexpr double kAdaptiveOpenError[] = {0.011, 0.0024, 2.18e-05, 4.39e-06, 8.72e-08, 1.07e-08};
inline constexpr double kAdaptiveErrorOverBound = 0.984;

// contour, order 1, 2, 4, 8, 16: two unit squares sharing an edge at an included angle (hinge),
// at exactly 90 degrees (perpendicular-squares: much smaller, a cancellation of that angle alone),
// and apart by a gap d, facing (parallel-squares?d) or at a right angle (perpendicular-squares?gap),
// tabulated by d / radius of a square.
inline constexpr double kTouchingAngles[] = {10, 30, 60, 120, 150, 170};
inline constexpr double kTouchingError[][5] = {
    {0.112, 0.0494, 0.00344, 0.000278, 1.91e-05},  // 10 degrees
    {0.117, 0.0165, 0.00155, 0.000116, 8.1e-06},  // 30 degrees
    {0.0247, 0.00638, 0.000588, 4.91e-05, 3.54e-06},  // 60 degrees
    {0.0106, 0.0013, 0.000112, 8.95e-06, 6.37e-07},  // 120 degrees
    {0.00341, 0.000569, 4.59e-05, 3.62e-06, 2.56e-07},  // 150 degrees
    {0.000402, 7.16e-05, 5.73e-06, 4.5e-07, 3.18e-08},  // 170 degrees
};
inline constexpr double kTouchingRightAngle[] = {0.00991, 0.000363, 3.79e-07, 2.03e-12, 2.78e-16};
inline constexpr double kParallelSeparations[] = {0.07071, 0.1414, 0.2828, 0.495, 0.7071, 1.414, 2.828, 5.657};
inline constexpr double kParallelSeparatedError[][5] = {
    {0.0841, 0.0668, 0.022, 0.00104, 1.22e-06},  // gap 0.0707 radii
    {0.142, 0.0824, 0.00347, 3.02e-06, 6.49e-08},  // gap 0.141 radii
    {0.195, 0.0524, 0.00258, 3.04e-06, 1.05e-11},  // gap 0.283 radii
    {0.184, 0.0115, 0.000261, 1.84e-07, 1.19e-13},  // gap 0.495 radii
    {0.139, 0.00092, 6.67e-05, 1.97e-08, 3.89e-16},  // gap 0.707 radii
    {0.0397, 0.00145, 1.52e-06, 8.12e-12, 2.78e-17},  // gap 1.41 radii
    {0.00489, 8.99e-05, 1.57e-08, 1.56e-15, 1.09e-15},  // gap 2.83 radii
    {0.000382, 2.2e-06, 4.71e-11, 0, 1.39e-17},  // gap 5.66 radii
};
inline constexpr double kPerpendicularSeparations[] = {0.01414, 0.04243, 0.1414, 0.4243, 1.414, 2.828, 5.657};
inline constexpr double kPerpendicularSeparatedError[][5] = {
    {0.00956, 0.00499, 0.00397, 0.00188, 5.49e-05},  // gap 0.0141 radii
    {0.00903, 0.0123, 0.00669, 8.24e-05, 5.52e-06},  // gap 0.0424 radii
    {0.0276, 0.0209, 0.000866, 7.54e-07, 1.63e-08},  // gap 0.141 radii
    {0.0438, 0.0054, 0.000183, 2.55e-07, 3.6e-13},  // gap 0.424 radii
    {0.00869, 0.00034, 3.83e-07, 2.03e-12, 3.27e-16},  // gap 1.41 radii
    {0.000939, 1.98e-05, 3.77e-09, 1.22e-16, 6.94e-18},  // gap 2.83 radii
    {5.53e-05, 3.97e-07, 1.04e-11, 3.69e-18, 6.51e-19},  // gap 5.66 radii
};

// Costs. exact: per pair, near (closed form) and far (area rule), fitted over the scenes' exact runs;
// contour: per point evaluation (median over the runs of order >= 4); the point methods per
// receiver a + b N^2 (a + b rays), fitted; contour+visibility per ray beyond exact (median, K >= 8);
// set-up: a GL context with the scene uploaded, an Embree scene (median over the scenes).
inline constexpr double kExactNearPairSeconds = 1.43e-06;
inline constexpr double kExactFarPairSeconds = 5.62e-06;
inline constexpr double kContourPointSeconds = 1.15e-07;
inline constexpr double kHemicubeReceiver[] = {2.16e-05, 3.02e-09};
inline constexpr double kPlaneReceiver[] = {1.24e-05, 1.32e-09};
inline constexpr double kMonteCarloReceiver[] = {4.54e-06, 2.06e-08};
inline constexpr double kVisibilityRaySeconds = 8.08e-08;
// adaptive: a + b pairs per tolerance over the scenes nothing can occlude, plus per pair the culler
// flags (median over the occluded scenes of what is left per flagged pair).
inline constexpr double kAdaptiveSetupSeconds[] = {1.52e-05, 1.46e-05, 1.44e-05, 1.42e-05, 1.41e-05, 1.4e-05};
inline constexpr double kAdaptivePairSeconds[] = {1.75e-07, 1.93e-07, 2.75e-07, 4.08e-07, 5.04e-07, 5.62e-07};
inline constexpr double kAdaptiveObstructedPairSeconds[] = {2.79e-05, 3.18e-05, 5.66e-05, 0.000242, 0.00124, 0.00199};
inline constexpr double kGlSetupSeconds = 0.0159;
inline constexpr double kRaySetupSeconds = 0.000285;

}  // namespace ff::fit
