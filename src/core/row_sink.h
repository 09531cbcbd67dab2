// Where a method's rows go (DESIGN.md: RowSink). A MatrixMethod (core/matrix_method.h) pushes each row
// of F once, in increasing row order, as a dense row or as its nonzeros; a sink keeps it (dense or
// sparse in memory), reduces it (per surface) or hands it on (a file, another rank). Rows carry the
// method's stated error of each entry where it states one.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/matrix.h"
#include "core/scene.h"

namespace ff {

// One row of F. Dense: columns is empty and values has one entry per patch. Sparse: values[k] is
// F_{row, columns[k]}, columns increasing, absent entries 0. errors is empty or parallel to values.
struct RowView {
    size_t row = 0;
    std::span<const uint32_t> columns;
    std::span<const double> values;
    std::span<const double> errors;
    bool dense() const { return columns.empty() && !values.empty(); }
};

class RowSink {
public:
    virtual ~RowSink() = default;
    // Once, before the first row: the scene the rows belong to (its patches' order), and whether the
    // rows carry stated errors.
    virtual void begin(const Scene& scene, bool withErrors) = 0;
    virtual void put(const RowView& row) = 0;
    // Once, after the last row.
    virtual void end() {}
};

// The dense N×N matrix (and the N×N stated errors when the rows carry them; else errors stays 0×0).
// Rows not pushed stay zero.
class DenseSink final : public RowSink {
public:
    void begin(const Scene& scene, bool withErrors) override;
    void put(const RowView& row) override;
    Matrix f;
    Matrix errors;
};

// Compressed rows of the nonzeros: memory grows with them, not N². Rows not pushed are empty.
// Entries pushed as 0 (dense or sparse) are not stored. Errors, when the rows carry them, are kept
// parallel to f.value.
class SparseSink final : public RowSink {
public:
    void begin(const Scene& scene, bool withErrors) override;
    void put(const RowView& row) override;
    void end() override;
    SparseMatrix f;
    std::vector<double> errors;

private:
    size_t next_ = 0;
};

// Per surface label (Scene::surfaces): G_ab = Σ_{i∈a} A_i Σ_{j∈b} F_ij / Σ_{i∈a} A_i with the separated
// areas (core/coincidence.h separatedAreas), the same sums in the same order as groupMatrix. Stated
// errors are grouped with the same weights (an upper bound by the triangle inequality).
class SurfaceSink final : public RowSink {
public:
    void begin(const Scene& scene, bool withErrors) override;
    void put(const RowView& row) override;
    void end() override;
    Matrix f;
    Matrix errors;
    std::vector<double> areas;  // per surface: the sum of its patches' separated areas

private:
    std::vector<int> group_;
    std::vector<double> patchAreas_;
    bool withErrors_ = false;
};

// Each row's sum and, when asked, one row in full (the .vtu output's row_sum and F_row fields, next to
// any other sink): memory for N values, not N². Rows not pushed sum to 0.
class RowSumSink final : public RowSink {
public:
    static constexpr size_t kNoRow = static_cast<size_t>(-1);
    explicit RowSumSink(size_t keptRow = kNoRow) : keptRow_(keptRow) {}
    void begin(const Scene& scene, bool withErrors) override;
    void put(const RowView& row) override;
    std::vector<double> sums;  // per patch: Σ_j F_ij
    std::vector<double> kept;  // F of the kept row, per patch; empty without one

private:
    size_t keptRow_;
};

// Every row to each of several sinks, in the order given.
class TeeSink final : public RowSink {
public:
    explicit TeeSink(std::vector<RowSink*> sinks) : sinks_(std::move(sinks)) {}
    void begin(const Scene& scene, bool withErrors) override;
    void put(const RowView& row) override;
    void end() override;

private:
    std::vector<RowSink*> sinks_;
};

// A run of rows [first, last) for a sink that expects every row of the scene in order from `from`
// (a stream, resumed at `from`): the rows outside the range are pushed empty, those before it after
// begin and those after it before end.
class PaddedRangeSink final : public RowSink {
public:
    PaddedRangeSink(RowSink& to, size_t from, size_t first, size_t last)
        : to_(to), from_(from), first_(first), last_(last) {}
    void begin(const Scene& scene, bool withErrors) override;
    void put(const RowView& row) override { to_.put(row); }
    void end() override;

private:
    void pad(size_t begin, size_t end);
    RowSink& to_;
    size_t from_, first_, last_, n_ = 0;
};

}  // namespace ff
