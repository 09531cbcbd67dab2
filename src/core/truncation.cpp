#include "core/truncation.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace ff {

SparseMatrix dropBelow(const SparseMatrix& f, std::span<const double> areas, double eps, TruncationResult& result) {
    const size_t n = f.n;
    FF_CHECK(areas.size(), ==, n);
    FF_CHECK(eps, >, 0.0);
    result = TruncationResult{};
    result.droppedPerRow.assign(n, 0.0);
    std::vector<double> target(n, 0.0);
    // The kept pairs' symmetric interchange areas, as compressed rows (both directions stored).
    SparseMatrix g;
    g.n = n;
    for (size_t i = 0; i < n; ++i) {
        for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k) {
            const size_t j = f.column[k];
            const double fij = f.value[k];
            target[i] += fij;
            const double fji = j == i ? fij : f.at(j, i);
            const double gij = 0.5 * (areas[i] * fij + areas[j] * fji);
            const bool keep = areas[i] > 0.0 && areas[j] > 0.0 && gij / areas[i] >= eps && gij / areas[j] >= eps;
            if (keep) {
                g.column.push_back(uint32_t(j));
                g.value.push_back(gij);
            } else {
                result.droppedPerRow[i] += fij;
                ++result.droppedEntries;
            }
        }
        g.rowStart.push_back(g.value.size());
    }
    // Entries absent in row i but present in row j (F_ij = 0 < F_ji) were judged from row j: the pair
    // is kept only where both rows hold it, so the pattern is symmetric.
    SparseMatrix sym;
    sym.n = n;
    for (size_t i = 0; i < n; ++i) {
        for (size_t k = g.rowStart[i]; k < g.rowStart[i + 1]; ++k) {
            const size_t j = g.column[k];
            const auto first = g.column.begin() + std::ptrdiff_t(g.rowStart[j]);
            const auto last = g.column.begin() + std::ptrdiff_t(g.rowStart[j + 1]);
            if (!std::binary_search(first, last, uint32_t(i))) {
                result.droppedPerRow[i] += g.value[k] / areas[i];
                ++result.droppedEntries;
                continue;
            }
            sym.column.push_back(uint32_t(j));
            sym.value.push_back(g.value[k]);
        }
        sym.rowStart.push_back(sym.value.size());
    }
    // Symmetric Sinkhorn scaling to the rows' sums before the drop. Scaling may take a kept entry
    // below eps (a row scaled down to make room for its neighbours'): such pairs are dropped too and
    // the scaling starts again from where it was, until none is left (each round drops at least one).
    std::vector<double> s(n, 1.0);
    const auto rowSum = [&](size_t i) {
        double sum = 0.0;
        for (size_t k = sym.rowStart[i]; k < sym.rowStart[i + 1]; ++k) sum += s[i] * sym.value[k] * s[sym.column[k]];
        return sum / areas[i];
    };
    for (;;) {
        for (int sweep = 0; sweep < 10000; ++sweep, ++result.sweeps) {
            double worst = 0.0;
            for (size_t i = 0; i < n; ++i) {
                if (sym.rowStart[i] == sym.rowStart[i + 1] || target[i] <= 0.0) continue;
                const double sum = rowSum(i);
                worst = std::max(worst, std::abs(sum - target[i]) / target[i]);
                if (sum > 0.0) s[i] *= std::sqrt(target[i] / sum);
            }
            if (worst <= 1e-14) break;
        }
        SparseMatrix next;
        next.n = n;
        for (size_t i = 0; i < n; ++i) {
            for (size_t k = sym.rowStart[i]; k < sym.rowStart[i + 1]; ++k) {
                const size_t j = sym.column[k];
                const double scaled = s[i] * sym.value[k] * s[j];
                if (scaled / areas[i] >= eps && scaled / areas[j] >= eps) {
                    next.column.push_back(uint32_t(j));
                    next.value.push_back(sym.value[k]);
                } else {
                    result.droppedPerRow[i] += sym.value[k] / areas[i];
                    ++result.droppedEntries;
                }
            }
            next.rowStart.push_back(next.value.size());
        }
        const bool done = next.nonzeros() == sym.nonzeros();
        sym = std::move(next);
        ++result.rounds;
        if (done) break;
    }
    SparseMatrix out;
    out.n = n;
    for (size_t i = 0; i < n; ++i) {
        double sum = 0.0;
        for (size_t k = sym.rowStart[i]; k < sym.rowStart[i + 1]; ++k) {
            const size_t j = sym.column[k];
            // One product per pair, the same for both of its entries: (s_i G s_j) with i, j ordered.
            const size_t a = std::min(i, j), b = std::max(i, j);
            const double gij = s[a] * sym.value[k] * s[b];
            const double v = gij / areas[i];
            out.column.push_back(uint32_t(j));
            out.value.push_back(v);
            sum += v;
        }
        out.rowStart.push_back(out.value.size());
        if (sym.rowStart[i] == sym.rowStart[i + 1]) {
            if (target[i] > 0.0) ++result.emptiedRows;
        } else {
            result.maxRowError = std::max(result.maxRowError, std::abs(sum - target[i]));
        }
        result.maxDroppedRow = std::max(result.maxDroppedRow, result.droppedPerRow[i]);
    }
    result.keptEntries = out.nonzeros();
    if (n > 0) {
        result.minScale = *std::min_element(s.begin(), s.end());
        result.maxScale = *std::max_element(s.begin(), s.end());
    }
    return out;
}

}  // namespace ff
