// The adaptive integrator's pairs while they are computed (analytic/adaptive_internal.h): A_i F_ij
// for i < j and its stated bound, dense or by sparse rows, and the finished matrix in both directions.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analytic/adaptive.h"
#include "core/matrix.h"
#include "core/scene.h"

namespace ff::adaptive_detail {

// g = A_i F_ij (i < j) and its bound for every pair while they are computed. Dense: the output
// matrix's upper triangle and packed float bounds (an estimate needs no more; rounded up). Sparse:
// each row's pairs in column order, only those that exchange. A pair is named by (i, j, slot), the
// slot its place in row i (sparse only). Rows write only their own row.
class PairStore {
public:
    PairStore(size_t n, bool sparse);
    bool sparse() const { return sparse_; }
    // Row i's pair with j, j above every j row i had before; returns its slot.
    uint32_t add(size_t i, size_t j, double g, double bound);
    void set(size_t i, size_t j, uint32_t slot, double g, double bound);
    double g(size_t i, size_t j, uint32_t slot) const { return sparse_ ? rows_[i][slot].g : dense_(i, j); }
    // The slot of pair (i, j), i < j; false where the pair was never stored (sparse: it exchanges nothing).
    bool find(size_t i, size_t j, uint32_t& slot) const;
    double bound(size_t i, size_t j, uint32_t slot) const {
        return sparse_ ? double(rows_[i][slot].bound) : double(bounds_[packed(i, j)]);
    }
    // visit(i, j, g, bound) over the pairs stored (dense: every i < j).
    template <class Visit>
    void forEach(Visit&& visit) const {
        for (size_t i = 0; i < n_; ++i) {
            if (sparse_) {
                for (const Entry& e : rows_[i]) visit(i, size_t(e.j), e.g, double(e.bound));
            } else {
                for (size_t j = i + 1; j < n_; ++j) visit(i, j, dense_(i, j), double(bounds_[packed(i, j)]));
            }
        }
    }
    // Both directions into F (g / A): the dense matrix by tiles (the lower triangle is written
    // column-wise), or compressed rows (each row: its lower entries from the rows above, then its own).
    // visitBound(i, j, bound) for every pair with a bound.
    template <class VisitBound>
    void finish(std::span<const Patch> p, AdaptiveResult& out, VisitBound&& visitBound) {
        if (!sparse_) {
            constexpr size_t kTile = 64;
            for (size_t i0 = 0; i0 < n_; i0 += kTile)
                for (size_t j0 = i0; j0 < n_; j0 += kTile)
                    for (size_t i = i0; i < std::min(n_, i0 + kTile); ++i)
                        for (size_t j = std::max(j0, i + 1); j < std::min(n_, j0 + kTile); ++j) {
                            const double v = dense_(i, j);
                            dense_(i, j) = v / p[i].area;
                            dense_(j, i) = v / p[j].area;
                            const double b = bounds_[packed(i, j)];
                            if (b != 0.0) visitBound(i, j, b);
                        }
            bounds_ = {};
            out.f = std::move(dense_);
            return;
        }
        SparseMatrix& s = out.sparse;
        s.n = n_;
        std::vector<size_t> lower(n_, 0), upper(n_, 0);
        for (size_t i = 0; i < n_; ++i)
            for (const Entry& e : rows_[i]) {
                if (e.bound != 0.0f) visitBound(i, size_t(e.j), double(e.bound));
                if (e.g == 0.0) continue;
                ++upper[i];
                ++lower[e.j];
            }
        s.rowStart.assign(n_ + 1, 0);
        for (size_t i = 0; i < n_; ++i) s.rowStart[i + 1] = s.rowStart[i] + lower[i] + upper[i];
        s.column.resize(s.rowStart[n_]);
        s.value.resize(s.rowStart[n_]);
        std::vector<size_t> next(s.rowStart.begin(), s.rowStart.end() - 1);  // row j's next lower slot
        for (size_t i = 0; i < n_; ++i) {
            size_t own = s.rowStart[i] + lower[i];
            for (const Entry& e : rows_[i]) {
                if (e.g == 0.0) continue;
                s.column[own] = e.j;
                s.value[own++] = e.g / p[i].area;
                s.column[next[e.j]] = uint32_t(i);
                s.value[next[e.j]++] = e.g / p[e.j].area;
            }
            rows_[i] = {};
        }
    }

private:
    struct Entry {
        uint32_t j;
        float bound;
        double g;
    };
    static float roundedUp(double b);  // the least float >= b
    size_t packed(size_t i, size_t j) const { return i * (2 * n_ - i - 1) / 2 + (j - i - 1); }
    size_t n_;
    bool sparse_;
    Matrix dense_;
    LargeVector<float> bounds_;
    std::vector<std::vector<Entry>> rows_;
};

}  // namespace ff::adaptive_detail
