// core/sampling.h without Embree: the concentric map and its cosine lift, the serpentine grid, the
// seeded generator.
#include "core/sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace ff {
namespace {

TEST(Sampling, ConcentricMapIsUniformOnTheDiskAndLiftsToCosineDirections) {
    // A 256×256 grid of cell centres: the share inside radius 1/2 is 1/4 (area-preserving map), every
    // point in the disk, and the lifted directions' mean cosθ is 2/3 (cosine density: E[cosθ] = 2/3) up
    // to the midpoint rule's error at the rim, where cosθ = √(1 - r²) has an infinite slope (1.2e-4).
    const int m = 256;
    int inside = 0;
    double meanCos = 0.0, maxRadius = 0.0;
    for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) {
            const Vec2 u = gridSample({i, j}, m, 0.5, 0.5);
            const Vec2 d = sampleUniformDiskConcentric(u);
            const double r = std::hypot(d.x, d.y);
            maxRadius = std::max(maxRadius, r);
            inside += r < 0.5;
            const Vec3 w = sampleCosineHemisphere(u);
            EXPECT_NEAR(length(w), 1.0, 1e-15);
            meanCos += w.z;
        }
    }
    EXPECT_LE(maxRadius, 1.0);
    EXPECT_NEAR(double(inside) / (m * m), 0.25, 2.0 / m);
    EXPECT_NEAR(meanCos / (m * m), 2.0 / 3.0, 2e-4);
    EXPECT_EQ(sampleUniformDiskConcentric({0.5, 0.5}).x, 0.0);
    EXPECT_DOUBLE_EQ(cosineHemispherePdf(1.0), 1.0 / std::numbers::pi);
}

TEST(Sampling, SerpentineCellsAreNeighboursAndCoverTheGrid) {
    for (int m : {1, 2, 3, 7}) {
        std::vector<int> seen(size_t(m * m), 0);
        for (int k = 0; k < m * m; ++k) {
            const auto c = serpentineCell(k, m);
            ++seen[size_t(c[1] * m + c[0])];
            if (k > 0) {
                const auto p = serpentineCell(k - 1, m);
                EXPECT_EQ(std::abs(c[0] - p[0]) + std::abs(c[1] - p[1]), 1) << "m=" << m << " k=" << k;
            }
        }
        for (int s : seen) EXPECT_EQ(s, 1);
    }
    // (m - 1 + jitter)/m can round to 1: clamped below 1.
    EXPECT_LT(gridSample({2, 2}, 3, kOneMinusEpsilon, kOneMinusEpsilon).x, 1.0);
}

TEST(Rng, SameSeedAndStreamSameSequenceOtherwiseDifferent) {
    Rng a(7, 3), b(7, 3), c(7, 4), d(8, 3);
    for (int k = 0; k < 100; ++k) {
        const uint64_t x = a.nextU64();
        EXPECT_EQ(x, b.nextU64());
        EXPECT_NE(x, c.nextU64());
        EXPECT_NE(x, d.nextU64());
    }
    Rng u(1, 0);
    double mean = 0;
    for (int k = 0; k < 100000; ++k) {
        const double x = u.uniform();
        ASSERT_TRUE(x >= 0.0 && x < 1.0);
        mean += x;
    }
    EXPECT_NEAR(mean / 1e5, 0.5, 0.005);
}

}  // namespace
}  // namespace ff
