#include "core/matrix.h"

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <new>

#include "core/error.h"

namespace ff {

namespace {

// From this size on, storage has huge pages of its own (allocateLarge).
constexpr size_t kLargeBytes = size_t(256) << 10;
constexpr size_t kHugePage = size_t(2) << 20;

size_t largeMapping(size_t bytes) {
    return (bytes + kHugePage - 1) & ~(kHugePage - 1);
}

}  // namespace

void* allocateLarge(size_t bytes) {
#ifdef __linux__
    if (bytes >= kLargeBytes) {
        // Over-map by one huge page and trim to a 2 MiB-aligned span of whole huge pages.
        const size_t length = largeMapping(bytes);
        void* raw = mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (raw == MAP_FAILED) throw std::bad_alloc();
        const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
        const uintptr_t aligned = (start + kHugePage - 1) & ~(kHugePage - 1);
        if (aligned > start) munmap(raw, aligned - start);
        const uintptr_t end = start + length + kHugePage, used = aligned + length;
        if (end > used) munmap(reinterpret_cast<void*>(used), end - used);
        madvise(reinterpret_cast<void*>(aligned), length, MADV_HUGEPAGE);
        return reinterpret_cast<void*>(aligned);
    }
#endif
    return ::operator new(bytes);
}

void deallocateLarge(void* p, size_t bytes) noexcept {
#ifdef __linux__
    if (bytes >= kLargeBytes) {
        munmap(p, largeMapping(bytes));
        return;
    }
#endif
    ::operator delete(p);
}

namespace {

// One implementation for both storages: rowEntries(i, visit) calls visit(j, F_ij) for row i's stored
// entries (dense: all n; sparse: the nonzeros), stored(i) says how many, at(i, j) looks one up.
template <class RowEntries, class At>
MatrixStats statsOf(size_t n, std::span<const double> areas, RowEntries&& rowEntries, At&& at,
                    const std::function<size_t(size_t)>& stored) {
    FF_CHECK(areas.size(), ==, n);
    MatrixStats s;
    if (n == 0) return s;
    s.minRowSum = std::numeric_limits<double>::infinity();
    s.maxRowSum = -std::numeric_limits<double>::infinity();
    s.minEntry = std::numeric_limits<double>::infinity();
    double maxFlux = 0.0, maxAsym = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double sum = 0.0;
        if (stored(i) < n) s.minEntry = std::min(s.minEntry, 0.0);  // the absent zeros
        rowEntries(i, [&](size_t j, double v) {
            sum += v;
            s.minEntry = std::min(s.minEntry, v);
            s.nonzeros += v != 0.0;
            maxFlux = std::max(maxFlux, std::abs(areas[i] * v));
            // Each pair once: from the upper entry, or from the lower one where the upper is a zero.
            const double back = at(j, i);
            if (j > i || back == 0.0) maxAsym = std::max(maxAsym, std::abs(areas[i] * v - areas[j] * back));
        });
        s.minRowSum = std::min(s.minRowSum, sum);
        s.maxRowSum = std::max(s.maxRowSum, sum);
    }
    s.reciprocityError = maxFlux > 0.0 ? maxAsym / maxFlux : 0.0;
    return s;
}

template <class RowEntries>
Matrix groupOf(size_t n, std::span<const double> areas, std::span<const int> group, size_t groups,
               RowEntries&& rowEntries) {
    FF_CHECK(areas.size(), ==, n);
    FF_CHECK(group.size(), ==, n);
    Matrix g(groups);
    std::vector<double> groupArea(groups, 0.0);
    for (size_t i = 0; i < n; ++i) {
        const size_t a = size_t(group[i]);
        FF_CHECK(a, <, groups);
        groupArea[a] += areas[i];
        rowEntries(i, [&](size_t j, double v) { g(a, size_t(group[j])) += areas[i] * v; });
    }
    for (size_t a = 0; a < groups; ++a) {
        for (size_t b = 0; b < groups; ++b) g(a, b) = groupArea[a] > 0.0 ? g(a, b) / groupArea[a] : 0.0;
    }
    return g;
}

auto denseRows(const Matrix& f) {
    return [&f](size_t i, auto&& visit) {
        for (size_t j = 0; j < f.n; ++j) visit(j, f(i, j));
    };
}

auto sparseRows(const SparseMatrix& f) {
    return [&f](size_t i, auto&& visit) {
        for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k) visit(size_t(f.column[k]), f.value[k]);
    };
}

}  // namespace

MatrixStats matrixStats(const Matrix& f, std::span<const double> areas) {
    return statsOf(
        f.n, areas, denseRows(f), [&f](size_t i, size_t j) { return f(i, j); }, [&f](size_t) { return f.n; });
}

MatrixStats matrixStats(const SparseMatrix& f, std::span<const double> areas) {
    return statsOf(
        f.n, areas, sparseRows(f), [&f](size_t i, size_t j) { return f.at(i, j); },
        [&f](size_t i) { return f.rowStart[i + 1] - f.rowStart[i]; });
}

Matrix groupMatrix(const Matrix& f, std::span<const double> areas, std::span<const int> group, size_t groups) {
    return groupOf(f.n, areas, group, groups, denseRows(f));
}

Matrix groupMatrix(const SparseMatrix& f, std::span<const double> areas, std::span<const int> group, size_t groups) {
    return groupOf(f.n, areas, group, groups, sparseRows(f));
}

double SparseMatrix::at(size_t i, size_t j) const {
    const auto first = column.begin() + std::ptrdiff_t(rowStart[i]);
    const auto last = column.begin() + std::ptrdiff_t(rowStart[i + 1]);
    const auto it = std::lower_bound(first, last, uint32_t(j));
    return it != last && *it == j ? value[size_t(it - column.begin())] : 0.0;
}

SparseMatrix toSparse(const Matrix& f) {
    SparseMatrix s;
    s.n = f.n;
    for (size_t i = 0; i < f.n; ++i) {
        for (size_t j = 0; j < f.n; ++j)
            if (f(i, j) != 0.0) {
                s.column.push_back(uint32_t(j));
                s.value.push_back(f(i, j));
            }
        s.rowStart.push_back(s.value.size());
    }
    return s;
}

Matrix toDense(const SparseMatrix& f) {
    Matrix m(f.n);
    for (size_t i = 0; i < f.n; ++i)
        for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k) m(i, f.column[k]) = f.value[k];
    return m;
}

}  // namespace ff
