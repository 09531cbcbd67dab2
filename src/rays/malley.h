// Malley's method (Malley 1988, MS thesis, University of Utah): from a receiving point, directions
// uniform on the unit disk lifted to the hemisphere are cosine-distributed, so the fraction of N rays
// whose first hit is patch j estimates F(dA -> A_j), visibility included.
// How this differs from the thesis:
//   - Stratified: the disk is sampled through the concentric map (Shirley & Chiu 1997) of a jittered
//     m×m grid, m = floor(√N); the N - m² leftover rays (N not a square) are independent uniform.
//   - The standard error of each entry is estimated from the strata: consecutive grid cells (serpentine
//     order, so always neighbours) are paired and each pair treated as one stratum of two samples
//     ("collapsed strata"): Var(F̂_j) ≈ (D_j + L p̂(1 - p̂)) / N², D_j the pairs in which exactly one ray
//     hits j, L the unpaired rays. Its expectation is at least the true variance (the pairs' difference
//     in mean adds to it), so the estimate is conservative on average, and like the true error it falls
//     as N^-3/4 for patches with smooth outlines. With independent sampling, p̂(1 - p̂)/(N - 1).
//   - Each receiver's generator is seeded from (seed, receiver index), so results are identical for
//     any thread count.
//   - Back faces occlude and count for no patch; rays that leave the scene count for none either.
//   - Ray origins sit above the receiver along its normal by an offset chosen per receiver from the
//     geometry around it (core/eye_placement.h: 1e-3 of the distance to the nearest patch in front, at
//     most kOriginOffset × the scene's size, at least the float resolution of the positions Embree
//     sees there), with tnear = 0; a receiver on another patch's edge is first nudged off it. Where the
//     nearest patch in front is closer than float resolves, report() counts it and warns.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "core/eye_placement.h"
#include "core/matrix.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "rays/ray_scene.h"

namespace ff {

enum class Stratification { Jittered, Independent };

const char* stratificationName(Stratification s);  // "jittered", "independent"

struct MalleyOptions {
    int rays = 4096;  // N per receiver, >= 1
    uint64_t seed = 1;
    Stratification stratification = Stratification::Jittered;
};

inline constexpr double kOriginOffset = kMaxOffset;

// One receiver's row, sparse: the patches its rays ended on (ascending), their hit counts and the
// estimated variance of F = hits / rays.
struct MalleyRow {
    std::vector<uint32_t> patches;
    std::vector<uint32_t> hits;
    std::vector<double> variance;
    uint32_t rays = 0;
    uint32_t missed = 0;     // left the scene
    uint32_t backFaces = 0;  // hit a patch from behind
};

class MalleyRowEstimator final : public RowEstimator {
public:
    MalleyRowEstimator(const RayScene& rays, const MalleyOptions& options);

    // Per-caller working memory, so estimate() can run on many threads at once.
    struct Scratch {
        std::vector<int32_t> ids;
        std::vector<uint32_t> hits, discordant;
        std::vector<uint32_t> touched;
    };
    // The row of a receiving point (relative to the scene's origin, unit normal); `stream` (the
    // receiver's index) seeds its generator. Thread-safe.
    void estimate(const Vec3& point, const Vec3& normal, uint64_t stream, Scratch& scratch, MalleyRow& out) const;

    // RowEstimator: stream = the number of earlier addRow calls, so assembleFromReceivers gives
    // bit for bit what assembleMonteCarlo gives. Not thread-safe.
    void addRow(const Vec3& point, const Vec3& normal, std::span<double> row) override;
    // The variance hook: the estimated variance of each entry of the last addRow's row (dense).
    std::span<const double> lastVariance() const { return lastVariance_; }
    nlohmann::json report() const override;

    const MalleyOptions& options() const { return options_; }
    // m of the jittered m×m grid (0 for independent sampling).
    int gridSide() const;
    uint64_t raysCast() const { return raysCast_.load(); }
    // Every placement of a ray origin so far (all threads).
    EyeStats eyeStats() const;

private:
    const RayScene& rays_;
    MalleyOptions options_;
    std::unique_ptr<EyePlacer> placer_;
    mutable std::mutex eyeMutex_;
    mutable EyeStats eyeStats_;
    uint64_t calls_ = 0;
    Scratch scratch_;
    MalleyRow lastRow_;
    std::vector<double> lastVariance_;
    mutable std::atomic<uint64_t> raysCast_{0};
};

struct MonteCarloMatrix {
    Matrix f;
    Matrix sigma;  // standard error of each entry: σ_ij² = Σ_r (w_ir / A_i)² Var(F̂_rj), receivers independent
    uint64_t rays = 0, missed = 0, backFaces = 0;
};

// F_ij = Σ_r w_ir F̂(dA_r -> A_j) / A_i with rows estimated on `threads` threads (0: all cores) in
// blocks of receivers and added in receiver order on the calling thread: the result does not depend
// on the thread count. progress(done, total) after each block, on the calling thread.
MonteCarloMatrix assembleMonteCarlo(const Scene& scene, const std::vector<Receiver>& receivers,
                                    const MalleyRowEstimator& estimator, int threads,
                                    const std::function<void(size_t, size_t)>& progress = {});

struct MonteCarloCounts {
    uint64_t rays = 0, missed = 0, backFaces = 0;
};
// Rows [firstRow, firstRow + rowCount) of the same sums from the receivers `selected` (indices into
// receivers, increasing; each seeded by its index among all of them): f and variance hold rowCount
// rows of one entry per patch (zeroed by the caller; variance is σ², not σ). Each row gets its
// receivers' terms in receiver order, as assembleMonteCarlo adds them, so it is the same bit for bit
// whichever block computes it. counts adds what the selected receivers cast.
void assembleMonteCarloBlock(const Scene& scene, const std::vector<Receiver>& receivers,
                             std::span<const size_t> selected, const MalleyRowEstimator& estimator, int threads,
                             size_t firstRow, size_t rowCount, std::span<double> f, std::span<double> variance,
                             MonteCarloCounts& counts, const std::function<void(size_t, size_t)>& progress = {});

}  // namespace ff
