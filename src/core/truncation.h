// Truncation of small form factors that keeps reciprocity exact and rows closed (`--drop-below EPS`).
//
// Large scenes have many tiny factors (a far facet seen through a gap); users drop them to save memory
// and solve time, but plain dropping breaks A_i F_ij = A_j F_ji and lets rows lose energy. Here:
//  1. the interchange areas are made symmetric, G_ij = (A_i F_ij + A_j F_ji) / 2;
//  2. a pair is dropped, both directions at once, where F_ij or F_ji (= G_ij / A_i, G_ij / A_j) is
//     below EPS, so that no entry below EPS is left and the pattern stays symmetric;
//  3. the kept G is scaled symmetrically, G'_ij = s_i G_ij s_j, with the s_i found by the symmetric
//     Sinkhorn iteration s_i <- s_i sqrt(r_i / Σ_j s_i G_ij s_j / A_i) so that every row sums to its sum
//     r_i before the drop (a closed row stays 1), to 1e-14 relative or 10,000 sweeps; pairs the scaling
//     takes below EPS are dropped in turn and the scaling goes on, until none is;
//  4. F_ij = G'_ij / A_i: reciprocity holds to rounding (one product per pair, shared by both entries).
// Closed rows (an enclosure) come back to 1 within 1e-12, and so does every row where the drop leaves
// the scaling room; where a pair's two rows ask for different products (rows that lost a large share
// of their sum) no symmetric scaling meets both, and maxRowError states the largest change (measured
// on random matrices: below the largest mass dropped). A row whose every entry is dropped keeps
// nothing (its energy cannot be put back); the result counts it.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "core/matrix.h"

namespace ff {

struct TruncationResult {
    size_t keptEntries = 0, droppedEntries = 0;
    std::vector<double> droppedPerRow;  // Σ_j of the dropped F_ij of each row, before the rescaling
    double maxDroppedRow = 0.0;         // max over rows of droppedPerRow
    double maxRowError = 0.0;           // max_i |Σ_j F'_ij - r_i| after the rescaling (rows with any kept entry)
    size_t emptiedRows = 0;             // rows whose every entry was dropped (while their sum was > 0)
    int sweeps = 0;                     // Sinkhorn sweeps, all rounds
    int rounds = 0;                     // scalings (a round drops the pairs the last one took below EPS)
    double minScale = 1.0, maxScale = 1.0;  // range of the s_i
};

// eps > 0. The result's columns are increasing in each row.
SparseMatrix dropBelow(const SparseMatrix& f, std::span<const double> areas, double eps, TruncationResult& result);

}  // namespace ff
