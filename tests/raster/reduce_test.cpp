// Item-buffer reduction: the run-length loop against a pixel-by-pixel one, reserved IDs, the covered
// weight, the out-of-range check, and its speed.
#include "raster/reduce.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "support/test_support.h"

namespace ff {
namespace {

// The obvious loop the fast reduction must agree with.
double reduceNaive(const std::vector<uint32_t>& ids, const DeltaFormFactorTable& t, std::vector<double>& row) {
    return reduceItemBufferPixelByPixel(ids, t, row);
}

// Runs of geometric length (mean `meanRun`) of IDs drawn from 0..patches-1 and both reserved values.
std::vector<uint32_t> randomBuffer(size_t n, uint32_t patches, double meanRun, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<uint32_t> pick(0, patches + 1);
    std::geometric_distribution<int> run(1.0 / meanRun);
    std::vector<uint32_t> ids;
    while (ids.size() < n) {
        uint32_t id = pick(rng);
        if (id == patches) id = kNoPatch;
        if (id == patches + 1) id = kBackFace;
        const size_t len = static_cast<size_t>(run(rng)) + 1;
        for (size_t k = 0; k < len && ids.size() < n; ++k) ids.push_back(id);
    }
    return ids;
}


// The prefix-sum runs and the pixel-by-pixel loop differ only by rounding: each run's weight is a
// difference of two row partial sums (each within 2^-53 of a value <= the row's total, itself <= 1/N),
// while the pixel-by-pixel loop rounds once per pixel (12k adds at N = 64: up to ~1e-14 on a sum near
// 1). Entries and the covered sum agree to 2e-14 absolute (measured: at most 5.6e-15).
TEST(ReduceItemBuffer, RunLengthMatchesPixelByPixel) {
    for (const DeltaRule rule : {DeltaRule::Exact, DeltaRule::CentrePoint}) {
        const DeltaFormFactorTable& t = cachedTable(ItemBufferLayout::hemicube(64), rule);
        for (double meanRun : {1.0, 3.0, 40.0}) {
            for (uint64_t seed = 1; seed <= 5; ++seed) {
                const std::vector<uint32_t> ids = randomBuffer(t.weights.size(), 37, meanRun, seed);
                // Start from non-zero rows: the reduction adds to what is there.
                std::vector<double> fast(37, 0.125), naive(37, 0.125);
                const double coveredFast = reduceItemBuffer(ids, t, fast);
                const double coveredNaive = reduceNaive(ids, t, naive);
                ASSERT_NEAR(coveredFast, coveredNaive, 2e-14) << meanRun << " " << seed;
                for (size_t k = 0; k < fast.size(); ++k) ASSERT_NEAR(fast[k], naive[k], 2e-14) << k;
            }
        }
    }
}

TEST(ReduceItemBuffer, ReservedIdsAreIgnoredAndCoveredWeightIsReturned) {
    const DeltaFormFactorTable& t = cachedTable(ItemBufferLayout::hemicube(32), DeltaRule::Exact);
    std::vector<double> row(3, 0.0);
    for (uint32_t reserved : {kNoPatch, kBackFace}) {
        const std::vector<uint32_t> ids(t.weights.size(), reserved);
        EXPECT_EQ(reduceItemBuffer(ids, t, row), 0.0);
        EXPECT_EQ(row, std::vector<double>(3, 0.0));
    }
    // Top face to patch 2, sides alternate back faces and misses: the covered weight is the top share.
    std::vector<uint32_t> ids(t.weights.size(), kNoPatch);
    for (size_t i = 0; i < 32u * 32u; ++i) ids[i] = 2;
    for (size_t i = 32u * 32u; i < ids.size(); i += 2) ids[i] = kBackFace;
    const double covered = reduceItemBuffer(ids, t, row);
    EXPECT_EQ(covered, row[2]);
    EXPECT_EQ(row[0], 0.0);
    EXPECT_EQ(row[1], 0.0);
    // The top face of the exact table is 4 S(1,1) = (4/(π√2)) atan(1/√2), to the rounding of 1024
    // additions of numbers < 1 (< 1024 · 1.1e-16).
    EXPECT_NEAR(covered, 4.0 / (std::numbers::pi * std::sqrt(2.0)) * std::atan(std::sqrt(0.5)), 1e-13);
    // Everything to patch 0: the whole table.
    std::vector<double> all(1, 0.0);
    EXPECT_NEAR(reduceItemBuffer(std::vector<uint32_t>(t.weights.size(), 0u), t, all), 1.0, 1e-14);
}

TEST(ReduceItemBufferDeathTest, IdOutOfRangeIsABug) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const DeltaFormFactorTable& t = cachedTable(ItemBufferLayout::hemicube(8), DeltaRule::Exact);
    std::vector<uint32_t> ids(t.weights.size(), 0u);
    ids[100] = 5;
    std::vector<double> row(5, 0.0);
    EXPECT_DEATH(reduceItemBuffer(ids, t, row),
                 "FF_CHECK\\(static_cast<size_t>\\(current\\) < rowSize\\) failed: 5 vs 5");
    std::vector<uint32_t> shortBuffer(10, 0u);
    EXPECT_DEATH(reduceItemBuffer(shortBuffer, t, row), "ids.size\\(\\) == table.weights.size\\(\\)");
}

TEST(ReduceItemBuffer, Speed) {
    // Informative timing at N = 1024 (3.1 Mpixel). Mean runs of 1 (worst case: every pixel a new ID)
    // and 64 (a typical scene): measured 1.0 and 0.6 ns/pixel (Release, shared 2-core build machine).
    // The bound (20 ns/pixel) catches a per-pixel allocation or map lookup, not jitter.
    const DeltaFormFactorTable& t = cachedTable(ItemBufferLayout::hemicube(1024), DeltaRule::Exact);
    for (double meanRun : {1.0, 64.0}) {
        const std::vector<uint32_t> ids = randomBuffer(t.weights.size(), 5000, meanRun, 99);
        std::vector<double> row(5000, 0.0);
        double best = 1e9;
        for (int rep = 0; rep < 5; ++rep) {
            const auto start = std::chrono::steady_clock::now();
            const double covered = reduceItemBuffer(ids, t, row);
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            EXPECT_GT(covered, 0.0);
            best = std::min(best, s);
        }
        const double nsPerPixel = best * 1e9 / static_cast<double>(ids.size());
        std::printf("reduce N=1024, mean run %g: %.2f ns/pixel\n", meanRun, nsPerPixel);
        if (!test::kSanitized) {
            EXPECT_LT(nsPerPixel, 20.0);
        }
    }
}

}  // namespace
}  // namespace ff
