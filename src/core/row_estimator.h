// The one interface every point method implements (DESIGN.md: RowEstimator): a receiving point in,
// its differential row F(dA -> A_j) out. The analytic contour integral, the hemicube and the single
// plane sit behind it, so the CLI and the study treat them alike.
#pragma once
#include <algorithm>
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
    // Receivers the estimator prefers to take at once (the item-buffer methods draw several into one
    // framebuffer); addRows takes up to that many.
    virtual size_t batchSize() const { return 1; }
    // count receivers; rows holds count rows of one entry per patch, zeroed by the caller.
    virtual void addRows(const Vec3* points, const Vec3* normals, size_t count, std::span<double> rows) {
        const size_t n = rows.size() / std::max<size_t>(count, 1);
        for (size_t r = 0; r < count; ++r) addRow(points[r], normals[r], rows.subspan(r * n, n));
    }
    // Method-specific facts for the report (backend, counts, timings).
    virtual nlohmann::json report() const { return nlohmann::json::object(); }
};

// F_ij = Σ_r w_ir F(dA_r -> A_j) / A_i over the receivers, in order, on the calling thread, in batches
// of estimator.batchSize(). progress(done, total) after each batch.
Matrix assembleFromReceivers(const Scene& scene, const std::vector<Receiver>& receivers, RowEstimator& estimator,
                             const std::function<void(size_t, size_t)>& progress = {});

// Rows [firstRow, firstRow + rowCount) of the same sums from the receivers `selected` (indices into
// receivers, increasing; those serving a patch of the block): `out` holds rowCount rows of one entry per
// patch, zeroed by the caller. Each row gets its receivers' terms in receiver order, as
// assembleFromReceivers adds them, and each receiver is estimated in the batch of one pass over all
// receivers (the whole batch is estimated where one of it is selected), so a row is the same bit for
// bit whichever block computes it.
void assembleRowBlock(const Scene& scene, const std::vector<Receiver>& receivers, std::span<const size_t> selected,
                      RowEstimator& estimator, size_t firstRow, size_t rowCount, std::span<double> out,
                      const std::function<void(size_t, size_t)>& progress = {});

namespace detail {  // assembleRowBlock's steps, shared with EstimatorPool (core/estimator_pool.h)
struct BatchPlan {
    size_t first = 0, count = 0;  // receivers [first, first + count): one batch of the pass over all
    size_t selected = 0;          // of them selected (progress)
};
std::vector<BatchPlan> planBatches(const std::vector<Receiver>& receivers, std::span<const size_t> selected,
                                   size_t batch);
// The batch's rows (count rows of n entries) into `rows`, resized and zeroed here.
void estimateBatch(const std::vector<Receiver>& receivers, const BatchPlan& plan, RowEstimator& estimator, size_t n,
                   std::vector<double>& rows);
// Adds the batch's weighted terms into the block's rows [firstRow, firstRow + rowCount).
void addBatch(const Scene& scene, const std::vector<Receiver>& receivers, const BatchPlan& plan,
              const std::vector<double>& rows, size_t firstRow, size_t rowCount, std::span<double> out);
}  // namespace detail

// For each block of `rows` rows (block k: patches [k·rows, (k+1)·rows)), the receivers serving one of
// its patches, in increasing order.
std::vector<std::vector<size_t>> receiversByRowBlock(const std::vector<Receiver>& receivers, size_t patches,
                                                     size_t rows);

// A point method's run by row blocks (core/matrix_method.h): the rule's receivers, those serving each
// block, and progress counted over the receivers of all the run's blocks.
class ReceiverBlocks {
public:
    // Rows [first, last) in blocks of rowsPerBlock aligned to multiples of it.
    void begin(const Scene& scene, const ReceiverRule& rule, size_t first, size_t last, size_t rowsPerBlock);
    const std::vector<Receiver>& receivers() const { return receivers_; }
    // The receivers serving a patch of the block that starts at firstRow.
    const std::vector<size_t>& serving(size_t firstRow) const { return byBlock_[firstRow / rowsPerBlock_]; }
    // A block's own progress (done of its receivers) as the run's: to(done before + done, all).
    std::function<void(size_t, size_t)> progress(const std::function<void(size_t, size_t)>& to) const;
    void blockDone(size_t firstRow) { done_ += serving(firstRow).size(); }
    void clear();

private:
    std::vector<Receiver> receivers_;
    std::vector<std::vector<size_t>> byBlock_;
    size_t rowsPerBlock_ = 1, done_ = 0, total_ = 0;
};

}  // namespace ff
