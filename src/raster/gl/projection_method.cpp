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

MethodMatrix ProjectionMatrixMethod::compute(const Scene& scene) {
    const std::vector<Receiver> receivers = makeReceivers(scene, options_.receivers);
    ProjectionRowEstimator& estimator = *estimator_;
    estimator.restart();
    MethodMatrix m;
    m.f = assembleFromReceivers(scene, receivers, estimator, options_.progress);
    const nlohmann::json raster = estimator.report();
    for (const auto& w : raster["warnings"]) report_.warnings.push_back(w.get<std::string>());
    report_.parameters = {{"resolution", options_.projection.resolution},
                          {"receivers", options_.receivers.describe()},
                          {"backend", options_.backendName},
                          {"delta", options_.deltaName}};
    if (options_.projection.method == ProjectionMethod::Plane)
        report_.parameters["plane_extent"] = options_.projection.planeHalfWidth;
    report_.fragment["receiver_count"] = receivers.size();
    report_.fragment["raster"] = raster;
    report_.visibility = "item-buffer";
    report_.detail = " (N=" + std::to_string(options_.projection.resolution) + ", receivers " +
                     options_.receivers.describe() + ", " + std::to_string(receivers.size()) + " rendered, " +
                     raster.value("backend", "?") + ")";
    return m;
}

}  // namespace ff
