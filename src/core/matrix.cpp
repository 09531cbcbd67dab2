#include "core/matrix.h"

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

#include "core/error.h"

namespace ff {

namespace {

// Before anything touches [data, data + bytes): its 2 MiB-aligned interior marked MADV_HUGEPAGE
// (from 4 MiB), and its pages faulted in by one call (MADV_POPULATE_WRITE, Linux 5.14) instead of one
// trap each: on the 2-core VM a first-touch fault costs ~15 µs, 300 of them a 384-patch matrix's. Both
// are advice; a kernel without them leaves the pages to fault as before.
void prepareLarge([[maybe_unused]] void* data, [[maybe_unused]] size_t bytes) {
#ifdef __linux__
    const uintptr_t start = reinterpret_cast<uintptr_t>(data), stop = start + bytes;
    constexpr uintptr_t kHuge = uintptr_t(2) << 20, kPage = uintptr_t(4) << 10;
    if (bytes >= 2 * kHuge) {
        const uintptr_t begin = (start + kHuge - 1) & ~(kHuge - 1), end = stop & ~(kHuge - 1);
        if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
    }
#ifdef MADV_POPULATE_WRITE
    const uintptr_t begin = (start + kPage - 1) & ~(kPage - 1), end = stop & ~(kPage - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#endif
#endif
}

// From this size on, storage is prepared (prepareLarge) before it is zeroed.
constexpr size_t kLargeBytes = size_t(256) << 10;

template <class T>
void zeros(std::vector<T>& v, size_t count) {
    if (count * sizeof(T) >= kLargeBytes && v.capacity() < count) {
        std::vector<T>().swap(v);
        v.reserve(count);
        prepareLarge(v.data(), count * sizeof(T));
    }
    v.assign(count, T(0));
}

}  // namespace

void assignZeros(std::vector<double>& v, size_t count) {
    zeros(v, count);
}
void assignZeros(std::vector<float>& v, size_t count) {
    zeros(v, count);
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
