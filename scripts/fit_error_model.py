#!/usr/bin/env python3
"""Fits auto's error and cost model (src/auto/error_model.h) and writes src/auto/error_model_fit.h.

    ./build/src/formfactor study --suite default --output study-results
    python3 scripts/fit_error_model.py study-results ./build/src/formfactor > src/auto/error_model_fit.h

From the study (DIR/study.csv and DIR/study.json): the receiver rule's error where patches may hide one
another, each point method's excess over that floor, contour+visibility's and adaptive's error, and every cost. From
`formfactor compute` runs on calibration scenes (two squares sharing an edge at 10..170 degrees, apart
by a gap): the contour rule's error per pair class. Plain Python 3, no packages.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
from datetime import date


def read_study(directory):
    with open(os.path.join(directory, "study.csv"), newline="") as f:
        runs = list(csv.DictReader(f))
    for r in runs:
        for k in ("parameter", "seconds", "max_abs_error", "reference_error"):
            r[k] = float(r[k])
    with open(os.path.join(directory, "study.json")) as f:
        meta = json.load(f)
    return runs, meta


def floors(runs):
    """(scene, rule) -> the receiver rule's own max error (the `receivers` runs)."""
    return {(r["scene"], r["receivers"]): r["max_abs_error"] for r in runs if r["method"] == "receivers"}


def table_max(runs, method, params, value):
    out = []
    for p in params:
        vals = [value(r) for r in runs if r["method"] == method and r["parameter"] == p]
        out.append(max(vals) if vals else float("inf"))
    return out


def fit_line(xs, ys):
    """y = a + b x, least squares on relative residuals (every run counts alike whatever its size)."""
    w = [1.0 / (y * y) for y in ys]
    sw = sum(w)
    sx = sum(wi * x for wi, x in zip(w, xs))
    sy = sum(wi * y for wi, y in zip(w, ys))
    sxx = sum(wi * x * x for wi, x in zip(w, xs))
    sxy = sum(wi * x * y for wi, x, y in zip(w, xs, ys))
    det = sw * sxx - sx * sx
    b = (sw * sxy - sx * sy) / det
    a = (sy - b * sx) / sw
    if a < 0.0:  # no negative fixed cost: refit through the origin
        a, b = 0.0, sxy / sxx
    return a, b


def fit_two(xs1, xs2, ys):
    """y = c1 x1 + c2 x2, least squares on relative residuals."""
    w = [1.0 / (y * y) for y in ys]
    a11 = sum(wi * x * x for wi, x in zip(w, xs1))
    a22 = sum(wi * x * x for wi, x in zip(w, xs2))
    a12 = sum(wi * x * z for wi, x, z in zip(w, xs1, xs2))
    b1 = sum(wi * x * y for wi, x, y in zip(w, xs1, ys))
    b2 = sum(wi * x * y for wi, x, y in zip(w, xs2, ys))
    det = a11 * a22 - a12 * a12
    c1 = (b1 * a22 - b2 * a12) / det
    c2 = (a11 * b2 - a12 * b1) / det
    if c1 <= 0.0 or c2 <= 0.0:  # degenerate: one cost per pair
        c = sum(wi * (x + z) * y for wi, x, z, y in zip(w, xs1, xs2, ys)) / sum(
            wi * (x + z) ** 2 for wi, x, z in zip(w, xs1, xs2))
        c1 = c2 = c
    return c1, c2


def median(v):
    v = sorted(v)
    return v[len(v) // 2]


def contour_errors(formfactor, spec, orders):
    with tempfile.TemporaryDirectory() as tmp:
        def matrix(method, order):
            out = os.path.join(tmp, "f.csv")
            cmd = [formfactor, "compute", spec, "--method", method, "--output", out, "--quiet"]
            if order:
                cmd += ["--order", str(order)]
            subprocess.run(cmd, check=True)
            with open(out) as f:
                return [[float(x) for x in line.split(",")] for line in f]
        exact = matrix("exact", 0)
        errs = []
        for q in orders:
            c = matrix("contour", q)
            errs.append(max(abs(a - b) for ra, rb in zip(c, exact) for a, b in zip(ra, rb)))
        return errs


def up(v):
    """v rounded up to 3 significant digits: the tables are upper bounds, so they round away from 0."""
    if v <= 0.0 or not math.isfinite(v):
        return v
    e = math.floor(math.log10(v)) - 2
    return math.ceil(v / 10.0 ** e - 1e-9) * 10.0 ** e


def cxx(values):
    return "{" + ", ".join("%.3g" % up(v) if math.isfinite(v) else "kNotMeasured" for v in values) + "}"


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    runs, meta = read_study(sys.argv[1])
    formfactor = sys.argv[2]
    features = {f["scene"]: f for f in meta["features"]}
    occluded = {s for s, f in features.items() if f["flagged_pairs"] > 0}
    floor = floors(runs)

    rule_orders = [2, 4, 8]
    # A rule some occluded scene did not run is not measured (infinity), never 0.
    rule_error = [max(floor.get((s, "gauss:%d" % k), float("inf")) for s in occluded) for k in rule_orders]

    def excess(r):
        return max(0.0, r["max_abs_error"] - floor[(r["scene"], r["receivers"])])

    resolutions = sorted({int(r["parameter"]) for r in runs if r["method"] == "hemicube"})
    rays = sorted({int(r["parameter"]) for r in runs if r["method"] == "montecarlo"})
    samples = sorted({int(r["parameter"]) for r in runs if r["method"] == "contour+visibility"})
    point = [r for r in runs if r["receivers"].startswith("gauss:")]
    hemicube_excess = table_max(point, "hemicube", resolutions, excess)
    plane_excess = table_max(point, "plane(a=10)", resolutions, excess)
    mc_excess = table_max(point, "montecarlo", rays, excess)
    cv = [r for r in runs if r["scene"] in occluded]
    cv_error = table_max(cv, "contour+visibility", samples, lambda r: r["max_abs_error"])

    # Costs.
    receivers = {(r["scene"], r["receivers"]): r["parameter"] for r in runs if r["method"] == "receivers"}
    ex = [r for r in runs if r["method"] == "exact"]
    near = [features[r["scene"]]["near_pairs"] for r in ex]
    far = [features[r["scene"]]["pairs"] - features[r["scene"]]["near_pairs"] for r in ex]
    exact_near, exact_far = fit_two(near, far, [r["seconds"] for r in ex])
    contour_point = median([r["seconds"] / (2 * features[r["scene"]]["pairs"] * r["parameter"] ** 2)
                            for r in runs if r["method"] == "contour" and r["parameter"] >= 4])

    def per_receiver(method, x):
        sel = [r for r in point if r["method"] == method]
        return fit_line([x(r) for r in sel], [r["seconds"] / receivers[(r["scene"], r["receivers"])] for r in sel])

    hemi = per_receiver("hemicube", lambda r: r["parameter"] ** 2)
    plane = per_receiver("plane(a=10)", lambda r: r["parameter"] ** 2)
    mc = per_receiver("montecarlo", lambda r: r["parameter"])
    exact_seconds = {r["scene"]: r["seconds"] for r in ex}
    ray = median([(r["seconds"] - exact_seconds[r["scene"]]) /
                  (features[r["scene"]]["flagged_pairs"] * r["parameter"] ** 4)
                  for r in cv if r["method"] == "contour+visibility" and r["parameter"] >= 8])
    setup = meta["setup_seconds"]

    # adaptive, per tolerance asked (coarsest first): the max over every scene of its error plus the
    # reference's, the largest measured error over its stated bound (the run's note), and its cost
    # a + b pairs over the scenes nothing can occlude, plus per flagged pair the median over the
    # occluded scenes of what is left.
    ad = [r for r in runs if r["method"] == "adaptive"]
    ad_tolerances = sorted({r["parameter"] for r in ad}, reverse=True)
    def ad_max(t, want_occluded):
        vals = [r["max_abs_error"] + r["reference_error"] for r in ad
                if r["parameter"] == t and (r["scene"] in occluded) == want_occluded]
        return max(vals) if vals else float("inf")
    ad_error = [ad_max(t, True) for t in ad_tolerances]
    ad_open_error = [ad_max(t, False) for t in ad_tolerances]
    # Only the error beyond the reference's own stated error is certainly adaptive's: below it the
    # ratio is not resolved (the Cornell box's reference states 6e-6; adaptive at 1e-6 states 1e-6).
    over_bound = 0.0
    for r in ad:
        bound = float(r["note"].split("stated bound ")[1].split(";")[0])
        if bound > 0.0:
            over_bound = max(over_bound, max(0.0, r["max_abs_error"] - r["reference_error"]) / bound)
    ad_setup, ad_pair, ad_flagged = [], [], []
    for t in ad_tolerances:
        open_runs = [r for r in ad if r["parameter"] == t and r["scene"] not in occluded]
        a, b = fit_line([features[r["scene"]]["pairs"] for r in open_runs], [r["seconds"] for r in open_runs])
        left = [max(0.0, r["seconds"] - a - b * features[r["scene"]]["pairs"]) / features[r["scene"]]["flagged_pairs"]
                for r in ad if r["parameter"] == t and r["scene"] in occluded]
        ad_setup.append(a)
        ad_pair.append(b)
        ad_flagged.append(median(left) if left else float("inf"))

    # Contour per pair class (calibration scenes, unit squares).
    orders = [1, 2, 4, 8, 16]
    angles = [10, 30, 60, 120, 150, 170]
    touching = [contour_errors(formfactor, "builtin:hinge?angle=%g" % a, orders) for a in angles]
    right = contour_errors(formfactor, "builtin:perpendicular-squares", orders)
    radius = math.sqrt(0.5)  # of a unit square
    parallel = [(d / radius, contour_errors(formfactor, "builtin:parallel-squares?d=%g" % d, orders))
                for d in (0.05, 0.1, 0.2, 0.35, 0.5, 1, 2, 4)]
    perpendicular = [(g / radius, contour_errors(formfactor, "builtin:perpendicular-squares?gap=%g" % g, orders))
                     for g in (0.01, 0.03, 0.1, 0.3, 1, 2, 4)]

    o = []
    o.append("// auto's measured error and cost tables (auto/error_model.h). Generated, do not edit: refit with")
    o.append("//   ./build/src/formfactor study --suite default --output study-results")
    o.append("//   python3 scripts/fit_error_model.py study-results ./build/src/formfactor > src/auto/error_model_fit.h")
    o.append("// Fitted %s from the %s suite (%d runs, formfactor %s) on the 2-core build machine (Release," %
             (date.today().isoformat(), meta["suite"], len(runs), meta["formfactor_version"]))
    o.append("// llvmpipe); costs are seconds there with all threads. Errors are max |F - F_reference| per entry.")
    o.append("#pragma once")
    o.append("#include <limits>")
    o.append("")
    o.append("namespace ff::fit {")
    o.append("")
    o.append("inline constexpr double kNotMeasured = std::numeric_limits<double>::infinity();")
    o.append("")
    o.append("// Where patches may hide one another: the receiver rule's own error (the `receivers` runs: exact")
    o.append("// point visibility at the gauss:K points), max over those scenes:")
    for scene in sorted(occluded):
        o.append("//   %s" % scene)
    o.append("inline constexpr int kRuleOrders[] = %s;" % cxx(rule_orders).replace(".0", ""))
    o.append("inline constexpr double kRuleOccludedError[] = %s;" % cxx(rule_error))
    o.append("// Each point method's excess over its receiver rule's floor (max over scenes and gauss rules of")
    o.append("// max(0, error - floor)); Monte Carlo's is the RMS over its 5 seeds, jittered.")
    o.append("inline constexpr int kResolutions[] = {%s};" % ", ".join(str(n) for n in resolutions))
    o.append("inline constexpr double kHemicubeExcess[] = %s;" % cxx(hemicube_excess))
    o.append("inline constexpr double kPlaneExcess[] = %s;  // extent a = 10" % cxx(plane_excess))
    o.append("inline constexpr int kRays[] = {%s};" % ", ".join(str(n) for n in rays))
    o.append("inline constexpr double kMonteCarloExcess[] = %s;" % cxx(mc_excess))
    o.append("// contour+visibility's max error on the occluded scenes (exact on the cleared pairs).")
    o.append("inline constexpr int kVisibilitySamples[] = {%s};" % ", ".join(str(k) for k in samples))
    o.append("inline constexpr double kContourVisibilityError[] = %s;" % cxx(cv_error))
    o.append("// adaptive (the whole matrix, exact shadow clipping) at each tolerance asked: the max over the suite's")
    o.append("// scenes where patches may hide one another (kAdaptiveError) and over the others (kAdaptiveOpenError)")
    o.append("// of its measured error plus the reference's stated error, and the largest ratio of a run's max error")
    o.append("// to the max bound it stated.")
    o.append("inline constexpr double kAdaptiveTolerances[] = {%s};" % ", ".join("%g" % t for t in ad_tolerances))
    o.append("inline constexpr double kAdaptiveError[] = %s;" % cxx(ad_error))
    o.append("inline constexpr double kAdaptiveOpenError[] = %s;" % cxx(ad_open_error))
    o.append("inline constexpr double kAdaptiveErrorOverBound = %.3g;" % up(over_bound))
    o.append("")
    o.append("// contour, order 1, 2, 4, 8, 16: two unit squares sharing an edge at an included angle (hinge),")
    o.append("// at exactly 90 degrees (perpendicular-squares: much smaller, a cancellation of that angle alone),")
    o.append("// and apart by a gap d, facing (parallel-squares?d) or at a right angle (perpendicular-squares?gap),")
    o.append("// tabulated by d / radius of a square.")
    o.append("inline constexpr double kTouchingAngles[] = {%s};" % ", ".join("%g" % a for a in angles))
    o.append("inline constexpr double kTouchingError[][5] = {")
    for a, e in zip(angles, touching):
        o.append("    %s,  // %g degrees" % (cxx(e), a))
    o.append("};")
    o.append("inline constexpr double kTouchingRightAngle[] = %s;" % cxx(right))
    for name, table in (("Parallel", parallel), ("Perpendicular", perpendicular)):
        o.append("inline constexpr double k%sSeparations[] = {%s};" % (name, ", ".join("%.4g" % d for d, _ in table)))
        o.append("inline constexpr double k%sSeparatedError[][5] = {" % name)
        for d, e in table:
            o.append("    %s,  // gap %.3g radii" % (cxx(e), d))
        o.append("};")
    o.append("")
    o.append("// Costs. exact: per pair, near (closed form) and far (area rule), fitted over the scenes' exact runs;")
    o.append("// contour: per point evaluation (median over the runs of order >= 4); the point methods per")
    o.append("// receiver a + b N^2 (a + b rays), fitted; contour+visibility per ray beyond exact (median, K >= 8);")
    o.append("// set-up: a GL context with the scene uploaded, an Embree scene (median over the scenes).")
    o.append("inline constexpr double kExactNearPairSeconds = %.3g;" % exact_near)
    o.append("inline constexpr double kExactFarPairSeconds = %.3g;" % exact_far)
    o.append("inline constexpr double kContourPointSeconds = %.3g;" % contour_point)
    o.append("inline constexpr double kHemicubeReceiver[] = {%.3g, %.3g};" % hemi)
    o.append("inline constexpr double kPlaneReceiver[] = {%.3g, %.3g};" % plane)
    o.append("inline constexpr double kMonteCarloReceiver[] = {%.3g, %.3g};" % mc)
    o.append("inline constexpr double kVisibilityRaySeconds = %.3g;" % ray)
    o.append("// adaptive: a + b pairs per tolerance over the scenes nothing can occlude, plus per pair the culler")
    o.append("// flags (median over the occluded scenes of what is left per flagged pair).")
    o.append("inline constexpr double kAdaptiveSetupSeconds[] = {%s};" % ", ".join("%.3g" % v for v in ad_setup))
    o.append("inline constexpr double kAdaptivePairSeconds[] = {%s};" % ", ".join("%.3g" % v for v in ad_pair))
    o.append("inline constexpr double kAdaptiveObstructedPairSeconds[] = %s;" % cxx(ad_flagged))
    o.append("inline constexpr double kGlSetupSeconds = %.3g;" % setup["gl"])
    o.append("inline constexpr double kRaySetupSeconds = %.3g;" % setup["rays"])
    o.append("")
    o.append("}  // namespace ff::fit")
    print("\n".join(o))


if __name__ == "__main__":
    main()
