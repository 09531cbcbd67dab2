#include "raster/gl/projection_method.h"

#include <vector>

namespace ff {

std::string ProjectionMatrixMethod::name() const {
    return options_.projection.method == ProjectionMethod::Plane ? "plane" : "hemicube";
}

void ProjectionMatrixMethod::prepareFor(const Scene& scene) {
    estimator_.reset();  // one GL context at a time
    estimator_ = std::make_unique<ProjectionRowEstimator>(scene, options_.projection);
    if (options_.dumpSelect && options_.dumpSink) estimator_->setDumpSink(options_.dumpSelect, options_.dumpSink);
}

void ProjectionMatrixMethod::fillReport(size_t receiverCount) {
    const nlohmann::json raster = estimator_->report();
    for (const auto& w : raster["warnings"]) report_.warnings.push_back(w.get<std::string>());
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
    estimator_->restart();
    MethodMatrix m;
    m.f = assembleFromReceivers(scene, receivers, *estimator_, options_.progress);
    fillReport(receivers.size());
    return m;
}

void ProjectionMatrixMethod::beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) {
    blocks_.begin(scene, options_.receivers, first, last, rowsPerBlock);
    estimator_->restart();
}

void ProjectionMatrixMethod::computeBlock(const Scene& scene, RowBlock& block) {
    assembleRowBlock(scene, blocks_.receivers(), blocks_.serving(block.first), *estimator_, block.first, block.rows,
                     block.values, blocks_.progress(options_.progress));
    blocks_.blockDone(block.first);
}

void ProjectionMatrixMethod::endBlocks(const Scene& scene) {
    static_cast<void>(scene);
    fillReport(blocks_.receivers().size());
    blocks_.clear();
}

}  // namespace ff
