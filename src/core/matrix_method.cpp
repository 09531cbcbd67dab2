#include "core/matrix_method.h"

#include <algorithm>

#include "core/parallel_rows.h"
#include "core/scene_hash.h"

namespace ff {

void MatrixMethod::prepare(const Scene& scene) {
    // The same object with the same geometry (another scene may live at a freed one's address).
    const uint64_t hash = sceneHash(scene);
    if (prepared_ == &scene && preparedHash_ == hash) return;
    prepareFor(scene);
    prepared_ = &scene;
    preparedHash_ = hash;
}

MethodMatrix MatrixMethod::computeRaw(const Scene& scene) {
    prepare(scene);
    report_ = MethodReport{};
    MethodMatrix m = compute(scene);
    report_.method = name();
    return m;
}

int MatrixMethod::threadsUsed(int threads) {
    return threads > 0 ? threads : int(hardwareThreads());
}

size_t MatrixMethod::defaultRowBlock(size_t patches) {
    // A multiple of 64 where it can be, so that blocks of centroid and Gauss receivers hold whole
    // item-buffer batches (16 receivers).
    const size_t rows = std::clamp<size_t>((size_t(1) << 22) / std::max<size_t>(patches, 1), 1, 1024);
    return rows >= 64 ? rows / 64 * 64 : rows;
}

void MatrixMethod::beginBlockRun(const Scene& scene, RowRange rows) {
    prepare(scene);
    report_ = MethodReport{};
    const size_t n = scene.patches.size();
    obstructions_.clear();
    for (size_t j = 0; j < n; ++j)
        if (scene.patches[j].obstruction) obstructions_.push_back(j);
    beginBlocks(scene, std::min(rows.first, n), std::min(rows.last, n), rowBlock(n));
}

void MatrixMethod::pushBlock(const Scene& scene, RowSink& sink, size_t first, size_t last, RowBlock& block) {
    const size_t n = scene.patches.size();
    const bool withErrors = blockErrors();
    block.n = n;
    block.first = first;
    block.rows = last - first;
    block.values.assign(block.rows * n, 0.0);
    block.errors.assign(withErrors ? block.rows * n : 0, 0.0);
    computeBlock(scene, block);
    // The scene's meaning, row by row: obstruction-only patches have no rows or columns.
    for (size_t r = 0; r < block.rows; ++r) {
        double* v = block.values.data() + r * n;
        double* e = withErrors ? block.errors.data() + r * n : nullptr;
        if (scene.patches[first + r].obstruction) {
            std::fill(v, v + n, 0.0);
            if (e) std::fill(e, e + n, 0.0);
        }
        for (const size_t j : obstructions_) {
            v[j] = 0.0;
            if (e) e[j] = 0.0;
        }
        RowView row;
        row.row = first + r;
        row.values = std::span<const double>(v, n);
        if (e) row.errors = std::span<const double>(e, n);
        sink.put(row);
    }
}

void MatrixMethod::runBlock(const Scene& scene, RowSink& sink, size_t first, size_t last) {
    RowBlock block;
    sink.begin(scene, blockErrors());
    pushBlock(scene, sink, first, last, block);
    sink.end();
}

void MatrixMethod::endBlockRun(const Scene& scene) {
    endBlocks(scene);
    report_.method = name();
}

void MatrixMethod::runBlocks(const Scene& scene, RowSink& sink, size_t first, size_t last) {
    beginBlockRun(scene, RowRange{first, last});
    const size_t per = rowBlock(scene.patches.size());
    sink.begin(scene, blockErrors());
    RowBlock block;
    for (size_t b = first; b < last;) {
        const size_t end = std::min(last, (b / per + 1) * per);  // blocks aligned to multiples of `per`
        pushBlock(scene, sink, b, end, block);
        b = end;
    }
    endBlockRun(scene);
    sink.end();
}

void MatrixMethod::run(const Scene& scene, RowSink& sink, RowRange rows) {
    if (streams(scene)) {
        const size_t n = scene.patches.size();
        runBlocks(scene, sink, std::min(rows.first, n), std::min(rows.last, n));
        return;
    }
    MethodMatrix m = computeRaw(scene);
    const BaseColumns columns = baseColumns();
    if (m.sparse)
        applySceneMeaning(*m.sparse, scene, columns);
    else
        applySceneMeaning(m.f, scene, columns);
    if (!m.errors.values.empty()) {
        separateErrorBounds(m.errors, scene, columns);
        zeroObstructionOnly(m.errors, scene);
    }
    finish(scene, m);

    const size_t n = scene.patches.size();
    const size_t first = std::min(rows.first, n), last = std::min(rows.last, n);
    const bool withErrors = !m.errors.values.empty();
    sink.begin(scene, withErrors);
    for (size_t i = first; i < last; ++i) {
        RowView r;
        r.row = i;
        if (m.sparse) {
            const size_t a = m.sparse->rowStart[i], b = m.sparse->rowStart[i + 1];
            r.columns = std::span<const uint32_t>(m.sparse->column.data() + a, b - a);
            r.values = std::span<const double>(m.sparse->value.data() + a, b - a);
        } else {
            r.values = m.f.row(i);
        }
        if (withErrors) r.errors = m.errors.row(i);
        sink.put(r);
    }
    sink.end();
}

nlohmann::json errorSummaryJson(const Matrix& errors) {
    double max = 0.0, sum = 0.0;
    for (double v : errors.values) {
        max = std::max(max, v);
        sum += v;
    }
    return {{"max", max}, {"mean", errors.values.empty() ? 0.0 : sum / double(errors.values.size())}};
}

}  // namespace ff
