// hemicube and single plane as a MatrixMethod (core/matrix_method.h): the receivers of a rule, each
// rendered into an item buffer and reduced into its row (ProjectionRowEstimator), assembled into F.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/matrix_method.h"
#include "core/receivers.h"
#include "raster/gl/hemicube_estimator.h"

namespace ff {

struct ProjectionMethodOptions {
    ProjectionOptions projection;
    ReceiverRule receivers;
    // As the user named them, for the report's parameters.
    std::string backendName = "auto";
    std::string deltaName = "exact";
    std::function<void(size_t, size_t)> progress;  // receivers done
    // Item-buffer dumps (ProjectionRowEstimator::setDumpSink); empty: none.
    ProjectionRowEstimator::DumpSelect dumpSelect;
    ProjectionRowEstimator::DumpSink dumpSink;
};

class ProjectionMatrixMethod final : public MatrixMethod {
public:
    explicit ProjectionMatrixMethod(ProjectionMethodOptions options) : options_(std::move(options)) {}

protected:
    std::string name() const override;
    MethodMatrix compute(const Scene& scene) override;
    // The GL context and the scene uploaded (ProjectionRowEstimator).
    void prepareFor(const Scene& scene) override;
    void releasePrepared() override { estimator_.reset(); }
    // The receivers see the net parts of bases: a subsurface wins its depth ties.
    BaseColumns baseColumns() const override { return BaseColumns::Net; }
    // Block by block, each block rendering the receivers that serve its patches (a vertex receiver
    // serving patches of two blocks is rendered in both); not with item-buffer dumps, which count
    // receivers in the order of one pass.
    bool computesBlocks() const override { return !(options_.dumpSelect && options_.dumpSink); }
    void beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) override;
    void computeBlock(const Scene& scene, RowBlock& block) override;
    void endBlocks(const Scene& scene) override;

private:
    void fillReport(size_t receiverCount);
    ProjectionMethodOptions options_;
    std::unique_ptr<ProjectionRowEstimator> estimator_;
    ReceiverBlocks blocks_;
};

}  // namespace ff
