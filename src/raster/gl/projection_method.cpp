#include "raster/gl/projection_method.h"

#include <algorithm>
#include <vector>

namespace ff {

std::string ProjectionMatrixMethod::name() const {
    return options_.projection.method == ProjectionMethod::Plane ? "plane" : "hemicube";
}

int ProjectionMatrixMethod::contextsFor(int threads, size_t receivers, size_t triangles, int resolution) {
    // Work in units of ~0.17 µs of one llvmpipe thread (measured on the city scenes at N = 128: about
    // 0.7 ms a receiver plus 0.17 µs a triangle), with pixels counted like triangles beyond N = 128.
    const double pixels = double(resolution) * double(resolution) * 3.0;
    const double perReceiver = double(triangles) + 4000.0 + std::max(0.0, pixels - 49152.0) / 8.0;
    if (double(receivers) * perReceiver < 6e6) return 1;  // under ~1 s: a context's start would not pay
    return std::max(1, MatrixMethod::threadsUsed(threads));
}

void ProjectionMatrixMethod::prepareFor(const Scene& scene) {
    pool_.reset();
    estimator_.reset();  // the previous scene's contexts gone first
    poolWarning_.clear();
    estimator_ = std::make_unique<ProjectionRowEstimator>(scene, options_.projection);
    if (options_.dumpSelect && options_.dumpSink) {
        estimator_->setDumpSink(options_.dumpSelect, options_.dumpSink);
        return;  // dumps count receivers in the order of one pass, on one context
    }
    size_t triangles = 0;
    for (const Patch& p : scene.patches) triangles += p.vertices.size() - 2;
    const size_t receivers = makeReceivers(scene, options_.receivers).size();
    const int contexts = options_.contexts > 0
                             ? options_.contexts
                             : contextsFor(options_.threads, receivers, triangles, options_.projection.resolution);
    if (contexts <= 1) return;
    const ProjectionOptions projection = options_.projection;
    const std::string renderer = estimator_->context().renderer();
    const bool osmesa = estimator_->context().backend() == "osmesa";
    try {
        pool_ = std::make_unique<EstimatorPool>(*estimator_, contexts - 1, [&scene, projection, renderer, osmesa](int worker) {
            auto e = std::make_unique<ProjectionRowEstimator>(scene, projection, worker);
            // Rows are the same bit for bit only from the same rasterizer.
            if (e->context().renderer() != renderer || (e->context().backend() == "osmesa") != osmesa)
                throw std::runtime_error("another context got " + e->context().backend() + " / " +
                                         e->context().renderer());
            return e;
        });
    } catch (const std::exception& e) {
        poolWarning_ = name() + ": drawing with one GL context: " + e.what();
    }
}

void ProjectionMatrixMethod::assemble(const Scene& scene, const std::vector<Receiver>& receivers,
                                      std::span<const size_t> selected, size_t firstRow, size_t rowCount,
                                      std::span<double> out, const std::function<void(size_t, size_t)>& progress) {
    if (pool_) {
        pool_->assembleRowBlock(scene, receivers, selected, firstRow, rowCount, out, progress);
    } else {
        assembleRowBlock(scene, receivers, selected, *estimator_, firstRow, rowCount, out, progress);
    }
}

void ProjectionMatrixMethod::restartEstimators() {
    if (!pool_) {
        estimator_->restart();
        return;
    }
    for (RowEstimator* e : pool_->estimators()) static_cast<ProjectionRowEstimator*>(e)->restart();
}

void ProjectionMatrixMethod::fillReport(size_t receiverCount) {
    std::vector<const ProjectionRowEstimator*> parts{estimator_.get()};
    if (pool_) {
        parts.clear();
        for (RowEstimator* e : pool_->estimators()) parts.push_back(static_cast<const ProjectionRowEstimator*>(e));
    }
    const nlohmann::json raster = ProjectionRowEstimator::report(parts);
    for (const auto& w : raster["warnings"]) report_.warnings.push_back(w.get<std::string>());
    if (!poolWarning_.empty()) report_.warnings.push_back(poolWarning_);
    report_.parameters = {{"resolution", options_.projection.resolution},
                          {"receivers", options_.receivers.describe()},
                          {"backend", options_.backendName},
                          {"delta", options_.deltaName}};
    if (options_.projection.method == ProjectionMethod::Plane)
        report_.parameters["plane_extent"] = options_.projection.planeHalfWidth;
    report_.fragment["receiver_count"] = receiverCount;
    report_.fragment["raster"] = raster;
    report_.visibility = "item-buffer";
    report_.detail = " (N=" + std::to_string(options_.projection.resolution) + ", receivers " +
                     options_.receivers.describe() + ", " + std::to_string(receiverCount) + " rendered, " +
                     raster.value("backend", "?") + ")";
}

MethodMatrix ProjectionMatrixMethod::compute(const Scene& scene) {
    const std::vector<Receiver> receivers = makeReceivers(scene, options_.receivers);
    restartEstimators();
    MethodMatrix m;
    const size_t n = scene.patches.size();
    m.f = Matrix(n);
    std::vector<size_t> all(receivers.size());
    for (size_t r = 0; r < all.size(); ++r) all[r] = r;
    assemble(scene, receivers, all, 0, n, m.f.values, options_.progress);
    fillReport(receivers.size());
    return m;
}

void ProjectionMatrixMethod::beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) {
    blocks_.begin(scene, options_.receivers, first, last, rowsPerBlock);
    restartEstimators();
}

void ProjectionMatrixMethod::computeBlock(const Scene& scene, RowBlock& block) {
    assemble(scene, blocks_.receivers(), blocks_.serving(block.first), block.first, block.rows, block.values,
             blocks_.progress(options_.progress));
    blocks_.blockDone(block.first);
}

void ProjectionMatrixMethod::endBlocks(const Scene& scene) {
    static_cast<void>(scene);
    fillReport(blocks_.receivers().size());
    blocks_.clear();
}

}  // namespace ff
