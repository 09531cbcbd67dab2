#include "core/matrix.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace ff {

MatrixStats matrixStats(const Matrix& f, std::span<const double> areas) {
    FF_CHECK(areas.size(), ==, f.n);
    MatrixStats s;
    if (f.n == 0) return s;
    s.minRowSum = std::numeric_limits<double>::infinity();
    s.maxRowSum = -std::numeric_limits<double>::infinity();
    s.minEntry = std::numeric_limits<double>::infinity();
    double maxFlux = 0.0, maxAsym = 0.0;
    for (size_t i = 0; i < f.n; ++i) {
        double sum = 0.0;
        for (size_t j = 0; j < f.n; ++j) {
            const double v = f(i, j);
            sum += v;
            s.minEntry = std::min(s.minEntry, v);
            s.nonzeros += v != 0.0;
            maxFlux = std::max(maxFlux, std::abs(areas[i] * v));
            if (j > i) maxAsym = std::max(maxAsym, std::abs(areas[i] * v - areas[j] * f(j, i)));
        }
        s.minRowSum = std::min(s.minRowSum, sum);
        s.maxRowSum = std::max(s.maxRowSum, sum);
    }
    s.reciprocityError = maxFlux > 0.0 ? maxAsym / maxFlux : 0.0;
    return s;
}

Matrix groupMatrix(const Matrix& f, std::span<const double> areas, std::span<const int> group, size_t groups) {
    FF_CHECK(areas.size(), ==, f.n);
    FF_CHECK(group.size(), ==, f.n);
    Matrix g(groups);
    std::vector<double> groupArea(groups, 0.0);
    for (size_t i = 0; i < f.n; ++i) {
        const size_t a = size_t(group[i]);
        FF_CHECK(a, <, groups);
        groupArea[a] += areas[i];
        for (size_t j = 0; j < f.n; ++j) g(a, size_t(group[j])) += areas[i] * f(i, j);
    }
    for (size_t a = 0; a < groups; ++a) {
        for (size_t b = 0; b < groups; ++b) g(a, b) = groupArea[a] > 0.0 ? g(a, b) / groupArea[a] : 0.0;
    }
    return g;
}

double SparseMatrix::at(size_t i, size_t j) const {
    const auto first = column.begin() + std::ptrdiff_t(rowStart[i]);
    const auto last = column.begin() + std::ptrdiff_t(rowStart[i + 1]);
    const auto it = std::lower_bound(first, last, uint32_t(j));
    return it != last && *it == j ? value[size_t(it - column.begin())] : 0.0;
}

Matrix toDense(const SparseMatrix& f) {
    Matrix m(f.n);
    for (size_t i = 0; i < f.n; ++i)
        for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k) m(i, f.column[k]) = f.value[k];
    return m;
}

MatrixStats matrixStats(const SparseMatrix& f, std::span<const double> areas) {
    FF_CHECK(areas.size(), ==, f.n);
    MatrixStats s;
    if (f.n == 0) return s;
    s.minRowSum = std::numeric_limits<double>::infinity();
    s.maxRowSum = -std::numeric_limits<double>::infinity();
    s.minEntry = std::numeric_limits<double>::infinity();
    double maxFlux = 0.0, maxAsym = 0.0;
    for (size_t i = 0; i < f.n; ++i) {
        double sum = 0.0;
        const size_t first = f.rowStart[i], last = f.rowStart[i + 1];
        if (last - first < f.n) s.minEntry = std::min(s.minEntry, 0.0);
        for (size_t k = first; k < last; ++k) {
            const size_t j = f.column[k];
            const double v = f.value[k];
            sum += v;
            s.minEntry = std::min(s.minEntry, v);
            s.nonzeros += v != 0.0;
            maxFlux = std::max(maxFlux, std::abs(areas[i] * v));
            // Each pair once: from the upper entry, or from the lower where the upper is absent.
            if (j > i || f.at(j, i) == 0.0) maxAsym = std::max(maxAsym, std::abs(areas[i] * v - areas[j] * f.at(j, i)));
        }
        s.minRowSum = std::min(s.minRowSum, sum);
        s.maxRowSum = std::max(s.maxRowSum, sum);
    }
    s.reciprocityError = maxFlux > 0.0 ? maxAsym / maxFlux : 0.0;
    return s;
}

Matrix groupMatrix(const SparseMatrix& f, std::span<const double> areas, std::span<const int> group, size_t groups) {
    FF_CHECK(areas.size(), ==, f.n);
    FF_CHECK(group.size(), ==, f.n);
    Matrix g(groups);
    std::vector<double> groupArea(groups, 0.0);
    for (size_t i = 0; i < f.n; ++i) {
        const size_t a = size_t(group[i]);
        FF_CHECK(a, <, groups);
        groupArea[a] += areas[i];
        for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k)
            g(a, size_t(group[f.column[k]])) += areas[i] * f.value[k];
    }
    for (size_t a = 0; a < groups; ++a) {
        for (size_t b = 0; b < groups; ++b) g(a, b) = groupArea[a] > 0.0 ? g(a, b) / groupArea[a] : 0.0;
    }
    return g;
}

}  // namespace ff
