// The study's reference per scene and its measurement of each run against it (study_internal.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "auto/error_model.h"
#include "study/occluded_reference.h"
#include "study/study_internal.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/ray_scene.h"
#endif

namespace ff::study_internal {

void recordSceneInfo(const std::string& spec, const Scene& scene, StudySceneInfo& info) {
    {
        const SceneFeatures f = sceneFeatures(scene);
        info.features.push_back({{"scene", spec},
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
        info.glSetup.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
#endif
#ifdef FF_WITH_EMBREE
    {
        const auto t0 = Clock::now();
        const RayScene built(scene, 0);
        info.raySetup.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
#endif
}

SceneReference computeSceneReference(const std::string& spec, const Scene& scene, bool mayOcclude) {
    SceneReference out;
    StudyReference& reference = out.reference;
    PairOptions exactOptions;
    exactOptions.method = PairMethod::Exact;
    reference.scene = spec;
    out.exactSeconds = timeRuns([&] { return computePairMatrix(scene, exactOptions); }, out.exact);
    if (!mayOcclude) {
        out.truth = out.exact;
        reference.method = "exact (nothing can occlude)";
        reference.statedError = kExactError;
        reference.seconds = out.exactSeconds;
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
        out.truth = std::move(occluded.f);
    }
    return out;
}

std::string referenceLine(const StudyReference& reference) {
    char text[200];
    std::snprintf(text, sizeof text, "reference: %s; stated error %.2e; %.2f s", reference.method.c_str(),
                  reference.statedError, reference.seconds);
    return text;
}

std::vector<double> patchAreas(const Scene& scene) {
    std::vector<double> a;
    for (const Patch& p : scene.patches) a.push_back(p.area);
    return a;
}

bool rowsSumToOne(const Matrix& truth) {
    bool closed = truth.n > 0;
    for (size_t i = 0; i < truth.n && closed; ++i) {
        double row = 0.0;
        for (size_t j = 0; j < truth.n; ++j) row += truth(i, j);
        closed = std::abs(row - 1.0) < 1e-9;
    }
    return closed;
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

void ExactPointRows::addRow(const Vec3& point, const Vec3& normal, std::span<double> row) {
    for (size_t j = 0; j < scene_.patches.size(); ++j) {
        const Patch& p = scene_.patches[j];
        row[j] += pointToPolygonFormFactor(point, normal, p.vertices, p.normal);
    }
}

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

}  // namespace ff::study_internal
