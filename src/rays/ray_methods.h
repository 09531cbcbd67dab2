// The ray-cast methods as MatrixMethods (core/matrix_method.h): Malley's Monte Carlo over the
// receivers of a rule (rays/malley.h) and contour+visibility (rays/visibility.h). Both state an error
// per entry.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/matrix_method.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "rays/malley.h"
#include "rays/ray_scene.h"
#include "rays/visibility.h"

namespace ff {

struct MonteCarloMethodOptions {
    MalleyOptions malley;
    ReceiverRule receivers;
    std::string samplingName = "jittered";  // as the user named it, for the report
    int threads = 0;                        // 0: all cores; results do not depend on it
    std::function<void(size_t, size_t)> progress;  // receivers done
};

class MonteCarloMethod final : public MatrixMethod {
public:
    explicit MonteCarloMethod(MonteCarloMethodOptions options) : options_(std::move(options)) {}

protected:
    std::string name() const override { return "montecarlo"; }
    MethodMatrix compute(const Scene& scene) override;
    // The Embree scene.
    void prepareFor(const Scene& scene) override;
    void releasePrepared() override { rays_.reset(); }
    // Rays end on the net parts of bases: a subsurface wins its ties.
    BaseColumns baseColumns() const override { return BaseColumns::Net; }
    // Block by block, each block casting from the receivers that serve its patches (each seeded by its
    // index among all receivers, so its rays are the same in any block).
    bool computesBlocks() const override { return true; }
    bool blockErrors() const override { return true; }
    void beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) override;
    void computeBlock(const Scene& scene, RowBlock& block) override;
    void endBlocks(const Scene& scene) override;

private:
    void fillReport(const MalleyRowEstimator& estimator, size_t receiverCount, const MonteCarloCounts& counts,
                    double seconds, const nlohmann::json& sigma);
    MonteCarloMethodOptions options_;
    std::unique_ptr<RayScene> rays_;
    ReceiverBlocks blocks_;
    std::unique_ptr<MalleyRowEstimator> estimator_;
    MonteCarloCounts counts_;
    double seconds_ = 0.0, sigmaMax_ = 0.0, sigmaSum_ = 0.0;
    size_t sigmaCount_ = 0;
};

class ContourVisibilityMethod final : public MatrixMethod {
public:
    explicit ContourVisibilityMethod(VisibilityOptions options) : options_(std::move(options)) {}

protected:
    std::string name() const override { return "contour+visibility"; }
    MethodMatrix compute(const Scene& scene) override;

private:
    VisibilityOptions options_;
};

}  // namespace ff
