// EstimatorPool (core/estimator_pool.h): batches shared by estimators on their own threads give
// assembleRowBlock's rows bit for bit, each estimator is used only on the thread that made it, and a
// failure anywhere ends the block with that failure instead of a hang or a partial matrix.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "core/builtin_scenes.h"
#include "core/estimator_pool.h"
#include "core/receivers.h"

namespace ff {
namespace {

// Rows that depend on the receiver and on its place in the batch (as a rasteriser's can), with
// values whose sums round differently in another order.
class FakeEstimator final : public RowEstimator {
public:
    explicit FakeEstimator(size_t batch, long failAt = -1, bool slow = false) : batch_(batch), failAt_(failAt), slow_(slow) {}
    void addRow(const Vec3& point, const Vec3& normal, std::span<double> row) override {
        addRows(&point, &normal, 1, row);
    }
    size_t batchSize() const override { return batch_; }
    void addRows(const Vec3* points, const Vec3*, size_t count, std::span<double> rows) override {
        EXPECT_EQ(std::this_thread::get_id(), owner_) << "an estimator used off the thread that made it";
        const size_t n = rows.size() / count;
        for (size_t r = 0; r < count; ++r) {
            if (failAt_ >= 0 && seen_++ == size_t(failAt_)) throw std::runtime_error("receiver failed");
            for (size_t j = 0; j < n; ++j)
                rows[r * n + j] += std::sin(points[r].x * 1e3 + double(j)) * 1e-3 + double(r) * 1e-17;
        }
        if (slow_) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // every thread gets batches
    }

private:
    size_t batch_;
    long failAt_;
    bool slow_;
    size_t seen_ = 0;
    std::thread::id owner_ = std::this_thread::get_id();
};

Scene scene() { return makeBuiltinScene("builtin:cornell?n=2&blocks=1"); }

TEST(EstimatorPool, RowsAreOneEstimatorsBitForBit) {
    const Scene s = scene();
    const size_t n = s.patches.size();
    const std::vector<Receiver> receivers = makeReceivers(s, parseReceiverRule("gauss:2"));
    std::vector<size_t> selected;
    for (size_t r = 0; r < receivers.size(); r += 1 + r % 3) selected.push_back(r);
    for (size_t batch : {size_t(1), size_t(4)}) {
        FakeEstimator alone(batch);
        std::vector<double> expected(n * n, 0.0);
        assembleRowBlock(s, receivers, selected, alone, 0, n, expected);
        for (int extra : {1, 3}) {
            FakeEstimator own(batch);
            EstimatorPool pool(own, extra, [batch](int) { return std::make_unique<FakeEstimator>(batch); });
            ASSERT_EQ(pool.size(), size_t(extra + 1));
            for (int repeat = 0; repeat < 2; ++repeat) {  // the workers wait for the next block
                std::vector<double> got(n * n, 0.0);
                size_t last = 0;
                pool.assembleRowBlock(s, receivers, selected, 0, n, got, [&](size_t done, size_t total) {
                    EXPECT_GT(done, last);
                    EXPECT_EQ(total, selected.size());
                    last = done;
                });
                EXPECT_EQ(last, selected.size());
                EXPECT_EQ(got, expected) << "batch " << batch << " extra " << extra;
            }
        }
    }
}

TEST(EstimatorPool, AFailingEstimatorEndsTheBlockWithItsError) {
    const Scene s = scene();
    const size_t n = s.patches.size();
    const std::vector<Receiver> receivers = makeReceivers(s, parseReceiverRule("gauss:2"));
    std::vector<size_t> all(receivers.size());
    for (size_t r = 0; r < all.size(); ++r) all[r] = r;
    for (bool ownFails : {false, true}) {
        // Every estimator is slow (1 ms a batch, 128 batches), so whichever fails, the others are still
        // working when it does (the failure must end them, not wait for the whole block); a failing
        // worker fails on its first receiver, so it fails as soon as it gets any batch.
        FakeEstimator own(2, ownFails ? 5 : -1, true);
        EstimatorPool pool(own, 2, [&](int) { return std::make_unique<FakeEstimator>(2, ownFails ? -1 : 0, true); });
        std::vector<double> out(n * n, 0.0);
        EXPECT_THROW(pool.assembleRowBlock(s, receivers, all, 0, n, out), std::runtime_error) << ownFails;
    }
}

TEST(EstimatorPool, AWorkerThatCannotStartIsTheConstructorsError) {
    FakeEstimator own(1);
    EXPECT_THROW(EstimatorPool(own, 3,
                               [](int worker) -> std::unique_ptr<RowEstimator> {
                                   if (worker == 2) throw std::runtime_error("no context");
                                   return std::make_unique<FakeEstimator>(1);
                               }),
                 std::runtime_error);
}

}  // namespace
}  // namespace ff
