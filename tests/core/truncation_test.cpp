// --drop-below (core/truncation.h): nothing below EPS is left, reciprocity stays exact to rounding,
// rows keep their sums (closed rows 1) on a closed cube, an open scene and random matrices, within the
// stated bound where the drop leaves no room.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "analytic/pair_matrix.h"
#include "core/truncation.h"
#include "io/scene_loader.h"

namespace ff {
namespace {

std::vector<double> areasOf(const Scene& s) {
    std::vector<double> a;
    for (const Patch& p : s.patches) a.push_back(p.area);
    return a;
}

// The checks of every case: none below eps, A_i F_ij = A_j F_ji within `reciprocity` of the largest
// A_i F_ij, each row's sum kept within `rows` (rows left with entries), and the pattern symmetric.
void expectTruncated(const SparseMatrix& before, const SparseMatrix& after, std::span<const double> areas, double eps,
                     const TruncationResult& r, double reciprocity, double rows) {
    double maxFlux = 0.0;
    for (size_t i = 0; i < after.n; ++i)
        for (size_t k = after.rowStart[i]; k < after.rowStart[i + 1]; ++k) maxFlux = std::max(maxFlux, areas[i] * after.value[k]);
    for (size_t i = 0; i < after.n; ++i) {
        double sum = 0.0, was = 0.0;
        for (size_t k = before.rowStart[i]; k < before.rowStart[i + 1]; ++k) was += before.value[k];
        for (size_t k = after.rowStart[i]; k < after.rowStart[i + 1]; ++k) {
            const size_t j = after.column[k];
            const double v = after.value[k];
            sum += v;
            EXPECT_GE(v, eps) << i << "," << j;
            const double back = after.at(j, i);
            ASSERT_GT(back, 0.0) << "pattern not symmetric at " << i << "," << j;
            EXPECT_LE(std::abs(areas[i] * v - areas[j] * back), reciprocity * maxFlux) << i << "," << j;
        }
        if (after.rowStart[i] < after.rowStart[i + 1]) {
            EXPECT_NEAR(sum, was, rows) << "row " << i;
        }
    }
    EXPECT_LE(r.maxRowError, rows);
    EXPECT_EQ(r.keptEntries + r.droppedEntries, before.nonzeros());
}

TEST(Truncation, ClosedCubeKeepsRowsOfOneAndExactReciprocity) {
    const Scene cube = loadScene("builtin:cube?n=6");
    PairOptions o;
    o.method = PairMethod::Exact;
    const SparseMatrix f = toSparse(computePairMatrix(cube, o));
    const std::vector<double> a = areasOf(cube);
    TruncationResult r;
    const SparseMatrix t = dropBelow(f, a, 1e-3, r);
    EXPECT_GT(r.droppedEntries, 0u);  // the cube has factors below 1e-3 to drop
    EXPECT_LT(r.keptEntries, f.nonzeros());
    // Rows 1 to 1e-12 (the exact matrix's rows are 1 to ~1e-14 and the scaling meets them to 1e-14
    // relative); reciprocity to 1e-15 of the largest interchange (one product per pair, two divisions).
    expectTruncated(f, t, a, 1e-3, r, 1e-15, 1e-12);
    for (size_t i = 0; i < t.n; ++i) {
        double sum = 0.0;
        for (size_t k = t.rowStart[i]; k < t.rowStart[i + 1]; ++k) sum += t.value[k];
        EXPECT_NEAR(sum, 1.0, 1e-12);
    }
    EXPECT_GT(r.maxDroppedRow, 0.0);
    EXPECT_EQ(r.emptiedRows, 0u);
}

TEST(Truncation, OpenSceneKeepsEachRowsOwnSum) {
    const Scene canyon = loadScene("builtin:canyon?h=1&w=1&l=10&n=10");
    PairOptions o;
    o.method = PairMethod::Exact;
    const SparseMatrix f = toSparse(computePairMatrix(canyon, o));
    const std::vector<double> a = areasOf(canyon);
    TruncationResult r;
    const SparseMatrix t = dropBelow(f, a, 1e-3, r);
    EXPECT_GT(r.droppedEntries, 0u);
    expectTruncated(f, t, a, 1e-3, r, 1e-15, 1e-12);
}

TEST(Truncation, RandomReciprocalMatricesKeepTheirRows) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        const size_t n = 5 + size_t(u(rng) * 60);
        std::vector<double> a(n);
        for (double& x : a) x = 0.1 + u(rng) * 10.0;
        // A random symmetric interchange matrix, sparse, scaled so that no row exceeds 1.
        Matrix g(n);
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j)
                if (u(rng) < 0.5) g(i, j) = g(j, i) = std::pow(u(rng), 4.0);
        double worst = 0.0;
        for (size_t i = 0; i < n; ++i) {
            double row = 0.0;
            for (size_t j = 0; j < n; ++j) row += g(i, j) / a[i];
            worst = std::max(worst, row);
        }
        Matrix f(n);
        for (size_t i = 0; i < n; ++i)
            for (size_t j = 0; j < n; ++j) f(i, j) = g(i, j) / a[i] / (worst > 0 ? worst : 1.0);
        const SparseMatrix s = toSparse(f);
        TruncationResult r;
        const double eps = 1e-3 * (1 + trial % 4);
        const SparseMatrix t = dropBelow(s, a, eps, r);
        // The symmetric scaling meets every row where the drop leaves it room: measured on these 20
        // matrices, to 1e-14 wherever no row lost 1/10 of its sum; where rows lost more (up to all of
        // it: pow(u, 4) makes most entries tiny) some pairs' two rows ask for different products, and
        // the change of a row stays below the largest mass dropped (measured 0.02 against 0.53).
        const double rows = r.maxDroppedRow < 0.1 ? 1e-12 : r.maxDroppedRow;
        expectTruncated(s, t, a, eps, r, 1e-15, rows);
    }
}

TEST(Truncation, ARowWithEverythingDroppedIsCounted) {
    // Two patches exchanging 1e-6: below eps, both rows empty.
    SparseMatrix f;
    f.n = 2;
    f.rowStart = {0, 1, 2};
    f.column = {1, 0};
    f.value = {1e-6, 1e-6};
    TruncationResult r;
    const SparseMatrix t = dropBelow(f, std::vector<double>{1.0, 1.0}, 1e-3, r);
    EXPECT_EQ(t.nonzeros(), 0u);
    EXPECT_EQ(r.emptiedRows, 2u);
    EXPECT_DOUBLE_EQ(r.maxDroppedRow, 1e-6);
}

}  // namespace
}  // namespace ff
