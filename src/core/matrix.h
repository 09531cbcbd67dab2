// A dense N×N form-factor matrix, row-major: F[i][j] = fraction of the energy leaving patch i that
// reaches patch j (heat-transfer convention).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ff {

// Storage for large arrays: from 256 KiB whole 2 MiB pages of their own, mapped 2 MiB-aligned and
// offered to transparent huge pages (madvise), so a first touch faults in 2 MiB at once. On the 2-core
// VM a 4 KiB page's first touch costs ~3 µs even after MADV_POPULATE_WRITE (1.2 MB zeroed in ~1 ms),
// on huge pages 1.2 MB in ~0.06 ms. Below 256 KiB, operator new. Stateless: any two compare equal.
void* allocateLarge(size_t bytes);
void deallocateLarge(void* p, size_t bytes) noexcept;

template <class T>
struct LargeAllocator {
    using value_type = T;
    LargeAllocator() = default;
    template <class U>
    LargeAllocator(const LargeAllocator<U>&) noexcept {}
    T* allocate(size_t count) { return static_cast<T*>(allocateLarge(count * sizeof(T))); }
    void deallocate(T* p, size_t count) noexcept { deallocateLarge(p, count * sizeof(T)); }
    template <class U>
    bool operator==(const LargeAllocator<U>&) const noexcept {
        return true;
    }
};
template <class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

struct Matrix {
    size_t n = 0;
    LargeVector<double> values;  // n*n, row-major

    explicit Matrix(size_t size = 0) : n(size), values(size * size, 0.0) {}
    double& operator()(size_t i, size_t j) { return values[i * n + j]; }
    double operator()(size_t i, size_t j) const { return values[i * n + j]; }
    std::span<const double> row(size_t i) const { return {values.data() + i * n, n}; }
};

// The same matrix with only its nonzeros, in compressed rows: row i's entries are column[k], value[k]
// for k in [rowStart[i], rowStart[i + 1]), columns increasing. Memory grows with the nonzeros.
struct SparseMatrix {
    size_t n = 0;
    std::vector<size_t> rowStart{0};  // n + 1
    std::vector<uint32_t> column;
    std::vector<double> value;
    size_t nonzeros() const { return value.size(); }
    double at(size_t i, size_t j) const;  // 0 where absent (binary search in row i)
};

Matrix toDense(const SparseMatrix& f);
// The nonzeros of a dense matrix (entries equal to 0 are left out).
SparseMatrix toSparse(const Matrix& f);

struct MatrixStats {
    double minRowSum = 0.0;
    double maxRowSum = 0.0;
    // max_ij |A_i F_ij - A_j F_ji| / max_ij A_i F_ij (0 for an all-zero matrix)
    double reciprocityError = 0.0;
    double minEntry = 0.0;
    size_t nonzeros = 0;
};

MatrixStats matrixStats(const Matrix& f, std::span<const double> areas);
// The same from the nonzeros (minEntry counts the absent zeros where a row has any).
MatrixStats matrixStats(const SparseMatrix& f, std::span<const double> areas);

// Sums a patch matrix per group: G[a][b] = Σ_{i∈a} A_i Σ_{j∈b} F_ij / Σ_{i∈a} A_i.
// group[i] in [0, groups). Groups without area get zero rows.
Matrix groupMatrix(const Matrix& f, std::span<const double> areas, std::span<const int> group, size_t groups);
Matrix groupMatrix(const SparseMatrix& f, std::span<const double> areas, std::span<const int> group, size_t groups);

}  // namespace ff
