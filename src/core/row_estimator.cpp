#include "core/row_estimator.h"

namespace ff {

Matrix assembleFromReceivers(const Scene& scene, const std::vector<Receiver>& receivers, RowEstimator& estimator,
                             const std::function<void(size_t, size_t)>& progress) {
    const size_t n = scene.patches.size();
    Matrix f(n);
    const size_t batch = std::max<size_t>(1, estimator.batchSize());
    std::vector<double> rows(batch * n);
    std::vector<Vec3> points(batch), normals(batch);
    for (size_t first = 0; first < receivers.size(); first += batch) {
        const size_t count = std::min(batch, receivers.size() - first);
        for (size_t r = 0; r < count; ++r) {
            points[r] = receivers[first + r].point;
            normals[r] = receivers[first + r].normal;
        }
        std::fill(rows.begin(), rows.end(), 0.0);
        estimator.addRows(points.data(), normals.data(), count, std::span<double>(rows.data(), count * n));
        for (size_t r = 0; r < count; ++r) {
            const double* row = rows.data() + r * n;
            for (const auto& [patch, weight] : receivers[first + r].uses) {
                const double w = weight / scene.patches[size_t(patch)].area;
                double* out = f.values.data() + size_t(patch) * n;
                for (size_t j = 0; j < n; ++j) out[j] += w * row[j];
            }
        }
        if (progress) progress(first + count, receivers.size());
    }
    return f;
}

}  // namespace ff
