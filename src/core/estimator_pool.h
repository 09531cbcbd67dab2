// Several RowEstimators sharing the batches of one row block (core/row_estimator.h): the caller's
// estimator on the calling thread and `extra` more, each built by `make` on a worker thread of its own
// and only ever used there (a GL context is current on one thread at a time). The rows are those of
// assembleRowBlock with one estimator, bit for bit: each batch is estimated whole, at its place in the
// pass over all receivers, into a buffer of its own, and the buffers are added into the block in batch
// order on the calling thread, which also reports progress.
#pragma once
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "core/row_estimator.h"

namespace ff {

class EstimatorPool {
public:
    using Make = std::function<std::unique_ptr<RowEstimator>(int worker)>;  // worker 1, 2, ...
    // Starts the workers and waits until each has built its estimator; rethrows the first failure.
    EstimatorPool(RowEstimator& own, int extra, Make make);
    ~EstimatorPool();
    EstimatorPool(const EstimatorPool&) = delete;
    EstimatorPool& operator=(const EstimatorPool&) = delete;

    // assembleRowBlock's contract, the batches spread over the estimators. Rethrows the first
    // estimator failure after every worker has left the block.
    void assembleRowBlock(const Scene& scene, const std::vector<Receiver>& receivers,
                          std::span<const size_t> selected, size_t firstRow, size_t rowCount, std::span<double> out,
                          const std::function<void(size_t, size_t)>& progress = {});

    // The estimators, the caller's first (for reports); only between assembleRowBlock calls.
    std::vector<RowEstimator*> estimators() const;
    size_t size() const { return 1 + workers_.size(); }

private:
    struct Job;
    void workerLoop(size_t index, const Make& make);
    // Claims and estimates batches of the current job until none is left; `lock` held on entry and exit.
    void work(RowEstimator& estimator, std::unique_lock<std::mutex>& lock);
    // Claims the job's next batch and estimates it outside the lock; false (the job's error set) when
    // the estimator failed. `lock` held on entry and exit.
    bool estimateNext(Job& job, RowEstimator& estimator, std::unique_lock<std::mutex>& lock);

    RowEstimator& own_;
    std::vector<RowEstimator*> built_;  // the workers' estimators, owned by their threads
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable changed_;
    Job* job_ = nullptr;
    size_t generation_ = 0;
    size_t ready_ = 0;
    bool stop_ = false;
    std::exception_ptr startError_;
};

}  // namespace ff
