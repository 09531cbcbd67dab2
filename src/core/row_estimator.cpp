#include "core/row_estimator.h"

namespace ff {

Matrix assembleFromReceivers(const Scene& scene, const std::vector<Receiver>& receivers, RowEstimator& estimator,
                             const std::function<void(size_t, size_t)>& progress) {
    const size_t n = scene.patches.size();
    Matrix f(n);
    std::vector<double> row(n);
    for (size_t r = 0; r < receivers.size(); ++r) {
        std::fill(row.begin(), row.end(), 0.0);
        estimator.addRow(receivers[r].point, receivers[r].normal, row);
        for (const auto& [patch, weight] : receivers[r].uses) {
            const double w = weight / scene.patches[size_t(patch)].area;
            double* out = f.values.data() + size_t(patch) * n;
            for (size_t j = 0; j < n; ++j) out[j] += w * row[j];
        }
        if (progress) progress(r + 1, receivers.size());
    }
    return f;
}

}  // namespace ff
