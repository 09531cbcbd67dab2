#include "core/matrix_method.h"

#include <algorithm>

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

void MatrixMethod::run(const Scene& scene, RowSink& sink, RowRange rows) {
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
