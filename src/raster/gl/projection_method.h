// hemicube and single plane as a MatrixMethod (core/matrix_method.h): the receivers of a rule, each
// rendered into an item buffer and reduced into its row (ProjectionRowEstimator), assembled into F.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/estimator_pool.h"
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
    // GL contexts, each drawing on a thread of its own (0: one per hardware thread), used where the
    // run is long enough to repay a context's start (contextsFor); rows do not depend on it.
    int threads = 0;
    int contexts = 0;  // exactly this many contexts instead (tests); 0: contextsFor decides
    // Item-buffer dumps (ProjectionRowEstimator::setDumpSink); empty: none.
    ProjectionRowEstimator::DumpSelect dumpSelect;
    ProjectionRowEstimator::DumpSink dumpSink;
};

class ProjectionMatrixMethod final : public MatrixMethod {
public:
    explicit ProjectionMatrixMethod(ProjectionMethodOptions options) : options_(std::move(options)) {}
    // GL contexts for a run of `receivers` item buffers of a scene of `triangles`: `threads` (0: the
    // hardware threads) where the run is long enough that another context's start (~0.1 s with llvmpipe)
    // is repaid, else 1. One llvmpipe context transforms and bins on the thread that draws, so each
    // context adds that thread's throughput (measured in the README).
    static int contextsFor(int threads, size_t receivers, size_t triangles, int resolution);

protected:
    std::string name() const override;
    MethodMatrix compute(const Scene& scene) override;
    // The GL context and the scene uploaded (ProjectionRowEstimator).
    void prepareFor(const Scene& scene) override;
    void releasePrepared() override {
        pool_.reset();
        estimator_.reset();
    }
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
    void restartEstimators();
    void assemble(const Scene& scene, const std::vector<Receiver>& receivers, std::span<const size_t> selected,
                  size_t firstRow, size_t rowCount, std::span<double> out,
                  const std::function<void(size_t, size_t)>& progress);
    ProjectionMethodOptions options_;
    std::unique_ptr<ProjectionRowEstimator> estimator_;
    std::unique_ptr<EstimatorPool> pool_;  // the other contexts' estimators, when there are any
    std::string poolWarning_;               // why there is no pool where one was wanted
    ReceiverBlocks blocks_;
};

}  // namespace ff
