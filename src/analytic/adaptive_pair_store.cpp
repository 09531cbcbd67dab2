#include "analytic/adaptive_pair_store.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ff::adaptive_detail {

PairStore::PairStore(size_t n, bool sparse) : n_(n), sparse_(sparse) {
    if (sparse)
        rows_.resize(n);
    else {
        dense_ = Matrix(n);
        bounds_.assign(n > 1 ? n * (n - 1) / 2 : 0, 0.0f);
    }
}

uint32_t PairStore::add(size_t i, size_t j, double g, double bound) {
    if (!sparse_) {
        set(i, j, 0, g, bound);
        return 0;
    }
    rows_[i].push_back({uint32_t(j), roundedUp(bound), g});
    return uint32_t(rows_[i].size() - 1);
}

void PairStore::set(size_t i, size_t j, uint32_t slot, double g, double bound) {
    if (sparse_) {
        rows_[i][slot].g = g;
        rows_[i][slot].bound = roundedUp(bound);
    } else {
        dense_(i, j) = g;
        bounds_[packed(i, j)] = roundedUp(bound);
    }
}

bool PairStore::find(size_t i, size_t j, uint32_t& slot) const {
    slot = 0;
    if (!sparse_) return true;
    const auto& row = rows_[i];
    const auto it = std::lower_bound(row.begin(), row.end(), uint32_t(j),
                                     [](const Entry& e, uint32_t column) { return e.j < column; });
    if (it == row.end() || it->j != j) return false;
    slot = uint32_t(it - row.begin());
    return true;
}

float PairStore::roundedUp(double b) {
    const float f = static_cast<float>(b);
    if (!(double(f) < b)) return f;
    // std::nextafter(f, +inf) by the bits (the library call costs ~2% of a small cube's run): away
    // from zero above it, towards zero below, and from either zero to the least subnormal.
    if (f == 0.0f) return std::numeric_limits<float>::denorm_min();
    const uint32_t bits = std::bit_cast<uint32_t>(f);
    return std::bit_cast<float>(f > 0.0f ? bits + 1 : bits - 1);
}

}  // namespace ff::adaptive_detail
