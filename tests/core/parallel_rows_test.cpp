#include "core/parallel_rows.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace ff {
namespace {

// Every row runs exactly once, whatever the thread count, and all of them have finished when the call
// returns (the helpers are detached: the caller waits for their rows, not for them).
TEST(ForEachRowParallel, RunsEveryRowOnceAndReturnsAfterTheLast) {
    for (int threads : {0, 1, 2, 3, 8}) {
        for (size_t n : {size_t(0), size_t(1), size_t(2), size_t(7), size_t(200)}) {
            std::vector<std::atomic<int>> runs(n);
            std::atomic<size_t> finished{0};
            size_t progressCalls = 0, lastDone = 0;
            forEachRowParallel(
                n, threads,
                [&](size_t done, size_t total) {
                    ++progressCalls;
                    EXPECT_EQ(total, n);
                    EXPECT_GT(done, lastDone);  // serialised and increasing
                    lastDone = done;
                },
                [&](size_t i) {
                    // Rows long enough that helpers start while rows remain.
                    if (i % 16 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
                    runs[i].fetch_add(1);
                    finished.fetch_add(1);
                });
            EXPECT_EQ(finished.load(), n) << "threads " << threads;
            EXPECT_EQ(progressCalls, n);
            for (size_t i = 0; i < n; ++i) EXPECT_EQ(runs[i].load(), 1) << "row " << i << ", threads " << threads;
        }
    }
}

// A row that throws on the calling thread ends the call with its exception once the rows in progress
// are done: no row begins after it returns.
TEST(ForEachRowParallel, ARowsExceptionReachesTheCallerAfterTheRowsInProgress) {
    std::atomic<int> inProgress{0}, afterReturn{0};
    std::atomic<bool> returned{false};
    const auto caller = std::this_thread::get_id();
    EXPECT_THROW(forEachRowParallel(1000, 2, nullptr,
                                    [&](size_t i) {
                                        if (returned.load()) afterReturn.fetch_add(1);
                                        inProgress.fetch_add(1);
                                        std::this_thread::sleep_for(std::chrono::microseconds(50));
                                        inProgress.fetch_sub(1);
                                        if (i >= 10 && std::this_thread::get_id() == caller)
                                            throw std::runtime_error("row failed");
                                    }),
                 std::runtime_error);
    returned.store(true);
    EXPECT_EQ(inProgress.load(), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_EQ(afterReturn.load(), 0);
}

}  // namespace
}  // namespace ff
