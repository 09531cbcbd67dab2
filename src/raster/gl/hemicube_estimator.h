// RowEstimator for the hemicube and the single plane: render the receiver's item buffer with GL, reduce
// it on the CPU with the delta form-factor table (double accumulators).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/row_estimator.h"
#include "raster/delta_form_factors.h"
#include "raster/item_buffer_dump.h"
#include "raster/gl/item_buffer_renderer.h"

namespace ff {

struct ProjectionOptions {
    ProjectionMethod method = ProjectionMethod::Hemicube;
    int resolution = 128;          // N (even)
    double planeHalfWidth = 10.0;  // single plane: half-width at distance 1 (measured default, README)
    DeltaRule rule = DeltaRule::Exact;
    GlBackend backend = GlBackend::Auto;
    // Receivers per framebuffer: 0 picks from the measured gain (16 for N <= 128 and scenes up to 20k
    // triangles, else 1); 1 renders one at a time.
    int batch = 0;
};

class ProjectionRowEstimator final : public RowEstimator {
public:
    // Creates the context (throws InputError when none can be had) and uploads the scene; `instance`
    // as createOffscreenContext's.
    ProjectionRowEstimator(const Scene& scene, const ProjectionOptions& options, int instance = 0);
    void addRow(const Vec3& point, const Vec3& normal, std::span<double> row) override;
    size_t batchSize() const override { return size_t(renderer_->batchCapacity()); }
    void addRows(const Vec3* points, const Vec3* normals, size_t count, std::span<double> rows) override;
    nlohmann::json report() const override;
    // One report for estimators of the same scene and options that shared a run (EstimatorPool):
    // counts and timings summed (timings are then CPU seconds over their threads), the first's GL facts.
    static nlohmann::json report(std::span<const ProjectionRowEstimator* const> parts);

    // Item-buffer dumps: addRow counts receivers from 0; for each receiver that `select` accepts, the
    // item buffer is rendered with depth (a second readback) and, after its row is reduced, handed to
    // `sink` with the point in absolute scene coordinates and receiverIndex set to that count. Without a
    // sink (the default) addRow renders the IDs alone.
    using DumpSelect = std::function<bool(size_t receiver)>;
    using DumpSink = std::function<void(ItemBufferDump& dump)>;
    void setDumpSink(DumpSelect select, DumpSink sink);
    // Another run over the same scene: receivers counted from 0 again (for the dumps), and the
    // report's counts and timings from zero. The context and the uploaded scene are kept.
    void restart();

    const DeltaFormFactorTable& table() const { return table_; }
    ItemBufferRenderer& renderer() { return *renderer_; }
    OffscreenContext& context() { return *context_; }

private:
    ProjectionOptions options_;
    std::unique_ptr<OffscreenContext> context_;
    std::unique_ptr<ItemBufferRenderer> renderer_;
    const DeltaFormFactorTable& table_;
    std::vector<uint32_t> ids_;
    std::vector<std::vector<uint32_t>> batchIds_;
    std::vector<float> depth_;
    DumpSelect dumpSelect_;
    DumpSink dumpSink_;
    size_t receiversSeen_ = 0;
    Vec3 sceneOrigin_;
    std::string sceneSource_, sceneHash_;
    size_t patchCount_ = 0;
    double reduceSeconds_ = 0.0;
    double coveredSum_ = 0.0;
};

}  // namespace ff
