// Sampling routines as pure functions of u ∈ [0,1)^2 with their pdf (pbrt-v4 util/sampling.h), the
// tangent frame they are lifted into, and the seeded generator the estimators own.
//   - Concentric disk map: Shirley & Chiu, "A Low Distortion Map Between Disk and Square" (JGT 1997).
//   - Uniform disk lifted to the hemisphere = cosine-weighted directions: Malley (1988, MS thesis, Utah),
//     the estimator of src/rays/malley.h.
//   - Jittered grid: cells visited in serpentine order, so consecutive cells (the pairs the collapsed-strata
//     variance estimate uses) are always neighbours.
// Double precision throughout: the ray layer converts to float only at Embree's interface.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/vec.h"

namespace ff {

struct Vec2 {
    double x = 0.0, y = 0.0;
};

// An orthonormal tangent frame for a unit normal (Duff, Burgess, Christensen, Hery, Kensler, Liani,
// Villemin: "Building an Orthonormal Basis, Revisited", JCGT 2017; branchless and continuous except at
// n.z = -1's seam): u × v = n.
void tangentFrame(const Vec3& n, Vec3& u, Vec3& v);

// Largest double below 1: clamps u = (cell + jitter) / m, which can round up to 1.
inline constexpr double kOneMinusEpsilon = 0x1.fffffffffffffp-1;

// Uniform on the unit disk (pdf 1/π), area-preserving and continuous (Shirley & Chiu 1997, the
// polar form of pbrt-v4's SampleUniformDiskConcentric).
inline Vec2 sampleUniformDiskConcentric(Vec2 u) {
    const double ox = 2.0 * u.x - 1.0, oy = 2.0 * u.y - 1.0;
    if (ox == 0.0 && oy == 0.0) return {0.0, 0.0};
    constexpr double kQuarterPi = std::numbers::pi / 4.0;
    double r, theta;
    if (std::abs(ox) > std::abs(oy)) {
        r = ox;
        theta = kQuarterPi * (oy / ox);
    } else {
        r = oy;
        theta = 2.0 * kQuarterPi - kQuarterPi * (ox / oy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

// Cosine-weighted direction about +z in the local frame (x, y, z), pdf cosθ/π: the uniform disk point
// lifted to the hemisphere (Malley's method). z > 0 for u in [0,1)^2 up to rounding of 1 - r².
inline Vec3 sampleCosineHemisphere(Vec2 u) {
    const Vec2 d = sampleUniformDiskConcentric(u);
    return {d.x, d.y, std::sqrt(std::max(0.0, 1.0 - d.x * d.x - d.y * d.y))};
}

inline double cosineHemispherePdf(double cosTheta) {
    return cosTheta * std::numbers::inv_pi;
}

// Cell of the k-th sample of a jittered m×m grid in serpentine order (row k / m, the column reversed on
// odd rows): consecutive k are edge neighbours, also across row ends.
inline std::array<int, 2> serpentineCell(int k, int m) {
    const int row = k / m;
    int col = k % m;
    if (row % 2 == 1) col = m - 1 - col;
    return {col, row};
}

// The point of cell (col, row) of an m×m grid at offset (jx, jy) ∈ [0,1)^2 inside the cell, in [0,1)^2.
inline Vec2 gridSample(std::array<int, 2> cell, int m, double jx, double jy) {
    const double inv = 1.0 / double(m);
    return {std::min((double(cell[0]) + jx) * inv, kOneMinusEpsilon),
            std::min((double(cell[1]) + jy) * inv, kOneMinusEpsilon)};
}

// Deterministic pseudo-random numbers: xoshiro256** (Blackman & Vigna 2018) seeded through SplitMix64
// from (seed, stream), so every receiver has its own reproducible sequence whatever the thread count.
class Rng {
public:
    // The state is a SplitMix64 chain started at hash(seed) ^ stream: distinct streams of one seed start
    // distinct chains (SplitMix64 is a bijection of its counter), and every word is fully mixed.
    Rng(uint64_t seed, uint64_t stream) {
        uint64_t x = splitMix64(seed) ^ stream;
        for (uint64_t& s : state_) s = splitMix64(x);
    }
    uint64_t nextU64() {
        const uint64_t result = rotl(state_[1] * 5, 7) * 9;
        const uint64_t t = state_[1] << 17;
        state_[2] ^= state_[0];
        state_[3] ^= state_[1];
        state_[1] ^= state_[2];
        state_[0] ^= state_[3];
        state_[2] ^= t;
        state_[3] = rotl(state_[3], 45);
        return result;
    }
    // Uniform in [0, 1): the top 53 bits.
    double uniform() { return double(nextU64() >> 11) * 0x1p-53; }

private:
    static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    static uint64_t splitMix64(uint64_t& x) {  // advances x
        uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    std::array<uint64_t, 4> state_{};
};

}  // namespace ff
