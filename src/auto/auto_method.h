// `formfactor compute --method auto --tolerance T`: the matrix from the plan of auto/error_model.h.
// The pairs nothing can block (core/occlusion_culler.h) get exact or, where the model says it is
// enough and cheaper, the contour rule of the order it names; the pairs some patch may block get the
// cheapest visibility method predicted to meet T: hemicube, single plane or Monte Carlo on the rows
// that hold such pairs (their entries for those pairs only), or, computing the whole matrix,
// contour+visibility or adaptive (exact shadow clipping; also where no pair is flagged, when it is
// predicted cheaper than exact and contour per pair). The whole-matrix choices run as their
// MatrixMethods (computeRaw: auto's own run applies the scene's meaning once); the row choices run
// their RowEstimators on the flagged rows' receivers. Without GL or Embree (or with no GL context at
// run time) the candidates that need them are left out, and the report says so.
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/matrix.h"
#include "core/matrix_method.h"
#include "core/scene.h"
#include "auto/error_model.h"

namespace ff {

struct AutoOptions {
    double tolerance = 1e-3;                       // max |F_ij - F_ij,true| asked for
    int threads = 0;                               // 0: all cores; results do not depend on it
    std::string backend = "auto";                  // GL: auto, egl, osmesa
    std::string receivers;                         // "" lets the model choose gauss:K for the point methods
    uint64_t seed = 1;                             // Monte Carlo
    std::function<void(size_t, size_t)> progress;  // rows or receivers done (the visibility part)
};

struct AutoResult {
    Matrix f;
    AutoPlan plan;
    std::vector<std::string> warnings;  // what the run found against its plan (also in the report's "warnings")
    // What the report says besides the plan (autoReport builds it: the matrix's time leaves it out).
    AutoLayers layers;
    size_t exchangingPairs = 0, nearPairs = 0, flaggedPairs = 0, flaggedRows = 0;
    nlohmann::json ran;  // what the chosen method did (adaptive's runs, rays cast, receivers)
    double planSeconds = 0.0, computeSeconds = 0.0;
};

// The report's "auto" object: the choice with its parameters, every candidate's predicted error and
// cost, why, which layers were usable, what ran.
nlohmann::json autoReport(const AutoResult& result);

// Throws InputError for a tolerance that is not a positive finite number (its parameter "tolerance").
AutoResult computeAuto(const Scene& scene, const AutoOptions& options);

// auto as a MatrixMethod: computeAuto, with the plan in the report's "auto" object and its warnings
// prefixed "auto: ". Plans over the pair methods only where the scene has subsurfaces, so its base
// columns are whole polygons.
class AutoMatrixMethod final : public MatrixMethod {
public:
    explicit AutoMatrixMethod(AutoOptions options) : options_(std::move(options)) {}

protected:
    std::string name() const override { return "auto"; }
    MethodMatrix compute(const Scene& scene) override;

private:
    AutoOptions options_;
};

}  // namespace ff
