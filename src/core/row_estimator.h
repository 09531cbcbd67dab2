// The one interface every point method implements (DESIGN.md: RowEstimator): a receiving point in,
// its differential row F(dA -> A_j) out. The analytic contour integral, the hemicube and the single
// plane sit behind it, so the CLI and the study treat them alike.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/matrix.h"
#include "core/receivers.h"
#include "core/scene.h"

namespace ff {

class RowEstimator {
public:
    virtual ~RowEstimator() = default;
    // point relative to the scene's origin, unit normal; row has one entry per patch, zeroed by the
    // caller; the estimator adds F(dA -> A_j).
    virtual void addRow(const Vec3& point, const Vec3& normal, std::span<double> row) = 0;
    // Method-specific facts for the report (backend, counts, timings).
    virtual nlohmann::json report() const { return nlohmann::json::object(); }
};

// F_ij = Σ_r w_ir F(dA_r -> A_j) / A_i over the receivers; one row per receiver, in order, on the
// calling thread. progress(done, total) after each receiver.
Matrix assembleFromReceivers(const Scene& scene, const std::vector<Receiver>& receivers, RowEstimator& estimator,
                             const std::function<void(size_t, size_t)>& progress = {});

}  // namespace ff
