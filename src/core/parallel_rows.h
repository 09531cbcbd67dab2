// Rows over worker threads: each row is one task, taken in index order by whichever thread is free.
// Callers write only to what their row owns, so results do not depend on the thread count.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

namespace ff {

// std::thread::hardware_concurrency, asked once per process: glibc opens and reads sysfs for it on
// every call (tens of µs, as much as a small file's rows).
inline unsigned hardwareThreads() {
    static const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    return hw;
}

// threads: 0 = all hardware threads. progress(rows done, n) is called serialised after each row, with
// counts that only grow.
//
// The helper threads are detached, and the caller waits for the rows they took, not for them: on the
// 2-core VM a thread started on the idle core often runs only a millisecond or more later, when the
// caller has done every row of a small pass itself, and waiting for it to start and end cost up to
// 1 ms start to exit (the office zone model: 9.5 ms with the helpers joined, 6.9 ms so, after 50 ms of
// idle; as fast as before where the core is awake). A helper that starts after the last row was taken
// finds the job withdrawn and ends; only `state` outlives the call.
template <class RowFn>
void forEachRowParallel(size_t n, int threads, const std::function<void(size_t, size_t)>& progress, RowFn&& rowFn) {
    const size_t workers = std::min<size_t>(threads > 0 ? size_t(threads) : hardwareThreads(), std::max<size_t>(n, 1));
    std::atomic<size_t> next{0};
    size_t done = 0;  // rows finished, under progressMutex (only with progress)
    std::mutex progressMutex;
    auto work = [&] {
        for (;;) {
            const size_t i = next.fetch_add(1);
            if (i >= n) return;
            rowFn(i);
            if (progress) {
                // Counted under the lock, so the counts it reports only grow.
                std::lock_guard<std::mutex> lock(progressMutex);
                progress(++done, n);
            }
        }
    };
    if (workers <= 1) {
        work();
        return;
    }
    struct State {
        std::atomic<void*> job{nullptr};  // &work while the caller's frame holds it, then null
        void (*run)(void*) = nullptr;
        std::atomic<int> inside{0};  // helpers that may be using the job
    };
    auto state = std::make_shared<State>();
    state->run = [](void* job) { (*static_cast<decltype(work)*>(job))(); };
    state->job.store(&work);
    auto withdraw = [&] {
        state->job.store(nullptr);
        for (int k = state->inside.load(); k != 0; k = state->inside.load()) state->inside.wait(k);
    };
    try {
        for (size_t t = 1; t < workers; ++t)
            std::thread([state] {
                // inside before job, and the caller's job = null before its inside test (both
                // sequentially consistent): a helper either is waited for or finds no job.
                state->inside.fetch_add(1);
                if (void* job = state->job.load()) state->run(job);
                if (state->inside.fetch_sub(1) == 1) state->inside.notify_all();
            }).detach();
        work();
    } catch (...) {     // a row's exception, or no thread to be had
        next.store(n);  // the helpers take no further row
        withdraw();
        throw;
    }
    withdraw();
}

}  // namespace ff
