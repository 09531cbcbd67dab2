#include "core/estimator_pool.h"

#include <map>

#include "core/error.h"

namespace ff {

// One row block's batches: claimed in order by whichever estimator is free, at most `window` ahead of
// the next batch to be added, so the buffers in flight stay few.
struct EstimatorPool::Job {
    const Scene* scene = nullptr;
    const std::vector<Receiver>* receivers = nullptr;
    std::vector<detail::BatchPlan> plans;
    size_t n = 0;
    size_t claimed = 0, added = 0, window = 1;
    std::map<size_t, std::vector<double>> finished;  // by batch ordinal
    std::vector<std::vector<double>> spare;
    size_t working = 0;  // workers inside the job
    std::exception_ptr error;
};

EstimatorPool::EstimatorPool(RowEstimator& own, int extra, Make make) : own_(own) {
    const size_t count = size_t(std::max(0, extra));
    built_.resize(count);
    for (size_t w = 0; w < count; ++w) workers_.emplace_back([this, w, make] { workerLoop(w, make); });
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return ready_ == count; });
    if (startError_) {
        stop_ = true;
        lock.unlock();
        changed_.notify_all();
        for (std::thread& t : workers_) t.join();
        workers_.clear();
        std::rethrow_exception(startError_);
    }
}

EstimatorPool::~EstimatorPool() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    changed_.notify_all();
    for (std::thread& t : workers_)
        if (t.joinable()) t.join();
    workers_.clear();
}

void EstimatorPool::workerLoop(size_t index, const Make& make) {
    std::unique_ptr<RowEstimator> estimator;
    try {
        estimator = make(int(index) + 1);
    } catch (...) {
        std::lock_guard lock(mutex_);
        if (!startError_) startError_ = std::current_exception();
    }
    std::unique_lock lock(mutex_);
    RowEstimator* mine = estimator.get();
    built_[index] = mine;
    ++ready_;
    changed_.notify_all();
    size_t seen = generation_;
    while (mine) {
        changed_.wait(lock, [&] { return stop_ || (job_ && generation_ != seen); });
        if (stop_) break;
        seen = generation_;
        ++job_->working;
        work(*mine, lock);
        --job_->working;
        changed_.notify_all();
    }
    built_[index] = nullptr;
    lock.unlock();
    estimator.reset();  // on the thread that made it (its GL context is current here)
}

void EstimatorPool::work(RowEstimator& estimator, std::unique_lock<std::mutex>& lock) {
    Job& job = *job_;
    while (!job.error && job.claimed < job.plans.size()) {
        if (job.claimed >= job.added + job.window) {
            changed_.wait(lock);
            continue;
        }
        if (!estimateNext(job, estimator, lock)) return;
    }
}

bool EstimatorPool::estimateNext(Job& job, RowEstimator& estimator, std::unique_lock<std::mutex>& lock) {
    const size_t k = job.claimed++;
    std::vector<double> rows;
    if (!job.spare.empty()) {
        rows = std::move(job.spare.back());
        job.spare.pop_back();
    }
    lock.unlock();
    try {
        detail::estimateBatch(*job.receivers, job.plans[k], estimator, job.n, rows);
    } catch (...) {
        lock.lock();
        if (!job.error) job.error = std::current_exception();
        changed_.notify_all();
        return false;
    }
    lock.lock();
    job.finished.emplace(k, std::move(rows));
    changed_.notify_all();
    return true;
}

void EstimatorPool::assembleRowBlock(const Scene& scene, const std::vector<Receiver>& receivers,
                                     std::span<const size_t> selected, size_t firstRow, size_t rowCount,
                                     std::span<double> out, const std::function<void(size_t, size_t)>& progress) {
    const size_t n = scene.patches.size();
    FF_CHECK(out.size(), ==, rowCount * n);
    Job job;
    job.scene = &scene;
    job.receivers = &receivers;
    job.plans = detail::planBatches(receivers, selected, std::max<size_t>(1, own_.batchSize()));
    job.n = n;
    job.window = 2 * size();
    size_t done = 0;
    std::unique_lock lock(mutex_);
    job_ = &job;
    ++generation_;
    changed_.notify_all();
    while (!job.error && job.added < job.plans.size()) {
        auto it = job.finished.find(job.added);
        if (it != job.finished.end()) {  // add the next batch in order, outside the lock
            std::vector<double> rows = std::move(it->second);
            job.finished.erase(it);
            const detail::BatchPlan& plan = job.plans[job.added];
            lock.unlock();
            detail::addBatch(scene, receivers, plan, rows, firstRow, rowCount, out);
            done += plan.selected;
            if (progress) progress(done, selected.size());
            lock.lock();
            job.spare.push_back(std::move(rows));
            ++job.added;
            changed_.notify_all();
            continue;
        }
        if (job.claimed < job.plans.size() && job.claimed < job.added + job.window) {  // estimate one here
            if (!estimateNext(job, own_, lock)) break;
            continue;
        }
        changed_.wait(lock);
    }
    // Every worker out of the job before it goes out of scope.
    job.claimed = job.plans.size();
    changed_.notify_all();
    changed_.wait(lock, [&] { return job.working == 0; });
    job_ = nullptr;
    if (job.error) std::rethrow_exception(job.error);
}

std::vector<RowEstimator*> EstimatorPool::estimators() const {
    std::vector<RowEstimator*> all{&own_};
    for (RowEstimator* e : built_)
        if (e) all.push_back(e);
    return all;
}

}  // namespace ff
