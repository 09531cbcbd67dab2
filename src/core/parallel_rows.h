// Rows over worker threads: each row is one task, taken in index order by whichever thread is free.
// Callers write only to what their row owns, so results do not depend on the thread count.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ff {

// threads: 0 = all hardware threads. progress(rows done, n) is called serialised after each row.
template <class RowFn>
void forEachRowParallel(size_t n, int threads, const std::function<void(size_t, size_t)>& progress, RowFn&& rowFn) {
    // Asked once: glibc reads sysfs for it on every call (a few µs, as much as a small row's work).
    static const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const size_t workers = std::min<size_t>(threads > 0 ? size_t(threads) : hw, std::max<size_t>(n, 1));
    std::atomic<size_t> next{0};
    std::atomic<size_t> done{0};
    std::mutex progressMutex;
    auto work = [&] {
        for (;;) {
            const size_t i = next.fetch_add(1);
            if (i >= n) return;
            rowFn(i);
            const size_t d = done.fetch_add(1) + 1;
            if (progress) {
                std::lock_guard<std::mutex> lock(progressMutex);
                progress(d, n);
            }
        }
    };
    std::vector<std::thread> pool;
    for (size_t t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
}

}  // namespace ff
