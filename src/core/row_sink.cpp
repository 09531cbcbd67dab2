#include "core/row_sink.h"

#include "core/coincidence.h"
#include "core/error.h"

namespace ff {

namespace {

template <class Visit>
void forEntries(const RowView& r, Visit&& visit) {
    for (size_t k = 0; k < r.values.size(); ++k) {
        const size_t j = r.dense() ? k : size_t(r.columns[k]);
        visit(j, r.values[k], r.errors.empty() ? 0.0 : r.errors[k]);
    }
}

}  // namespace

void DenseSink::begin(const Scene& scene, bool withErrors) {
    f = Matrix(scene.patches.size());
    errors = withErrors ? Matrix(scene.patches.size()) : Matrix();
}

void DenseSink::put(const RowView& r) {
    FF_CHECK(r.row, <, f.n);
    forEntries(r, [&](size_t j, double v, double e) {
        f(r.row, j) = v;
        if (errors.n) errors(r.row, j) = e;
    });
}

void SparseSink::begin(const Scene& scene, bool withErrors) {
    f = SparseMatrix();
    f.n = scene.patches.size();
    f.rowStart.assign(1, 0);
    errors.clear();
    static_cast<void>(withErrors);
    next_ = 0;
}

void SparseSink::put(const RowView& r) {
    FF_CHECK(r.row, >=, next_);
    FF_CHECK(r.row, <, f.n);
    for (; next_ < r.row; ++next_) f.rowStart.push_back(f.value.size());  // rows not pushed: empty
    forEntries(r, [&](size_t j, double v, double e) {
        if (v == 0.0 && r.dense()) return;  // a sparse row's stored entries are kept as given
        f.column.push_back(uint32_t(j));
        f.value.push_back(v);
        if (!r.errors.empty()) errors.push_back(e);
    });
    f.rowStart.push_back(f.value.size());
    ++next_;
}

void SparseSink::end() {
    for (; next_ < f.n; ++next_) f.rowStart.push_back(f.value.size());
}

void RowSumSink::begin(const Scene& scene, bool withErrors) {
    static_cast<void>(withErrors);
    sums.assign(scene.patches.size(), 0.0);
    kept.clear();
    if (keptRow_ != kNoRow) {
        FF_CHECK(keptRow_, <, scene.patches.size());
        kept.assign(scene.patches.size(), 0.0);
    }
}

void RowSumSink::put(const RowView& r) {
    FF_CHECK(r.row, <, sums.size());
    double sum = 0.0;
    forEntries(r, [&](size_t j, double v, double) {
        sum += v;
        if (r.row == keptRow_) kept[j] = v;
    });
    sums[r.row] = sum;
}

void SurfaceSink::begin(const Scene& scene, bool withErrors) {
    const size_t groups = scene.surfaces.size();
    f = Matrix(groups);
    errors = withErrors ? Matrix(groups) : Matrix();
    withErrors_ = withErrors;
    patchAreas_ = separatedAreas(scene);
    group_.clear();
    for (const Patch& p : scene.patches) group_.push_back(p.surface);
    areas.assign(groups, 0.0);
    for (size_t i = 0; i < scene.patches.size(); ++i) areas[size_t(group_[i])] += patchAreas_[i];
}

void SurfaceSink::put(const RowView& r) {
    FF_CHECK(r.row, <, group_.size());
    const size_t a = size_t(group_[r.row]);
    const double w = patchAreas_[r.row];
    forEntries(r, [&](size_t j, double v, double e) {
        f(a, size_t(group_[j])) += w * v;
        if (withErrors_) errors(a, size_t(group_[j])) += w * e;
    });
}

void SurfaceSink::end() {
    for (size_t a = 0; a < f.n; ++a) {
        for (size_t b = 0; b < f.n; ++b) {
            f(a, b) = areas[a] > 0.0 ? f(a, b) / areas[a] : 0.0;
            if (withErrors_) errors(a, b) = areas[a] > 0.0 ? errors(a, b) / areas[a] : 0.0;
        }
    }
}

void TeeSink::begin(const Scene& scene, bool withErrors) {
    for (RowSink* s : sinks_) s->begin(scene, withErrors);
}

void TeeSink::put(const RowView& r) {
    for (RowSink* s : sinks_) s->put(r);
}

void TeeSink::end() {
    for (RowSink* s : sinks_) s->end();
}

void PaddedRangeSink::begin(const Scene& scene, bool withErrors) {
    to_.begin(scene, withErrors);
    n_ = scene.patches.size();
    pad(from_, std::min(first_, n_));
}

void PaddedRangeSink::end() {
    pad(std::max(last_, from_), n_);
    to_.end();
}

void PaddedRangeSink::pad(size_t begin, size_t end) {
    for (size_t r = begin; r < end; ++r) {
        RowView empty;  // no columns and no values: a sparse row without entries
        empty.row = r;
        to_.put(empty);
    }
}

}  // namespace ff
