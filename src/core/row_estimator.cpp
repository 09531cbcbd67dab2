#include "core/row_estimator.h"

#include "core/error.h"

namespace ff {

namespace detail {

std::vector<BatchPlan> planBatches(const std::vector<Receiver>& receivers, std::span<const size_t> selected,
                                   size_t batch) {
    // Batches are those of one pass over all receivers (batch b: receivers [b·batch, (b+1)·batch)),
    // estimated whole wherever one of them is selected: a receiver's row may depend on its place in the
    // batch (a rasteriser's snapping depends on the tile's offset), so it must keep that place.
    std::vector<BatchPlan> plans;
    for (size_t k = 0; k < selected.size();) {
        const size_t b = selected[k] / batch;
        BatchPlan p{b * batch, std::min(batch, receivers.size() - b * batch), 0};
        while (k < selected.size() && selected[k] / batch == b) ++k, ++p.selected;
        plans.push_back(p);
    }
    return plans;
}

void estimateBatch(const std::vector<Receiver>& receivers, const BatchPlan& plan, RowEstimator& estimator, size_t n,
                   std::vector<double>& rows) {
    std::vector<Vec3> points(plan.count), normals(plan.count);
    for (size_t r = 0; r < plan.count; ++r) {
        points[r] = receivers[plan.first + r].point;
        normals[r] = receivers[plan.first + r].normal;
    }
    rows.assign(plan.count * n, 0.0);
    estimator.addRows(points.data(), normals.data(), plan.count, std::span<double>(rows.data(), rows.size()));
}

void addBatch(const Scene& scene, const std::vector<Receiver>& receivers, const BatchPlan& plan,
              const std::vector<double>& rows, size_t firstRow, size_t rowCount, std::span<double> out) {
    const size_t n = scene.patches.size();
    for (size_t r = 0; r < plan.count; ++r) {
        const double* row = rows.data() + r * n;
        for (const auto& [patch, weight] : receivers[plan.first + r].uses) {
            const size_t i = size_t(patch);
            if (i < firstRow || i >= firstRow + rowCount) continue;
            const double w = weight / scene.patches[i].area;
            double* o = out.data() + (i - firstRow) * n;
            for (size_t j = 0; j < n; ++j) o[j] += w * row[j];
        }
    }
}

}  // namespace detail

void assembleRowBlock(const Scene& scene, const std::vector<Receiver>& receivers, std::span<const size_t> selected,
                      RowEstimator& estimator, size_t firstRow, size_t rowCount, std::span<double> out,
                      const std::function<void(size_t, size_t)>& progress) {
    const size_t n = scene.patches.size();
    FF_CHECK(out.size(), ==, rowCount * n);
    std::vector<double> rows;
    size_t done = 0;
    for (const detail::BatchPlan& plan :
         detail::planBatches(receivers, selected, std::max<size_t>(1, estimator.batchSize()))) {
        detail::estimateBatch(receivers, plan, estimator, n, rows);
        detail::addBatch(scene, receivers, plan, rows, firstRow, rowCount, out);
        done += plan.selected;
        if (progress) progress(done, selected.size());
    }
}

Matrix assembleFromReceivers(const Scene& scene, const std::vector<Receiver>& receivers, RowEstimator& estimator,
                             const std::function<void(size_t, size_t)>& progress) {
    const size_t n = scene.patches.size();
    Matrix f(n);
    std::vector<size_t> all(receivers.size());
    for (size_t r = 0; r < all.size(); ++r) all[r] = r;
    assembleRowBlock(scene, receivers, all, estimator, 0, n, f.values, progress);
    return f;
}

std::vector<std::vector<size_t>> receiversByRowBlock(const std::vector<Receiver>& receivers, size_t patches,
                                                     size_t rows) {
    FF_CHECK(rows, >, size_t(0));
    std::vector<std::vector<size_t>> blocks((patches + rows - 1) / rows);
    for (size_t r = 0; r < receivers.size(); ++r) {
        for (const auto& use : receivers[r].uses) {
            std::vector<size_t>& b = blocks[size_t(use.first) / rows];
            if (b.empty() || b.back() != r) b.push_back(r);  // a receiver serving two patches of one block
        }
    }
    return blocks;
}

void ReceiverBlocks::begin(const Scene& scene, const ReceiverRule& rule, size_t first, size_t last,
                           size_t rowsPerBlock) {
    receivers_ = makeReceivers(scene, rule);
    byBlock_ = receiversByRowBlock(receivers_, scene.patches.size(), rowsPerBlock);
    rowsPerBlock_ = rowsPerBlock;
    done_ = total_ = 0;
    for (size_t b = first; b < last; b = (b / rowsPerBlock + 1) * rowsPerBlock) total_ += byBlock_[b / rowsPerBlock].size();
}

std::function<void(size_t, size_t)> ReceiverBlocks::progress(const std::function<void(size_t, size_t)>& to) const {
    if (!to) return {};
    return [this, to](size_t done, size_t) { to(done_ + done, total_); };
}

void ReceiverBlocks::clear() {
    receivers_.clear();
    byBlock_.clear();
}

}  // namespace ff
