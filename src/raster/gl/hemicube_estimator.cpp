#include "raster/gl/hemicube_estimator.h"

#include <chrono>

#include "core/error.h"
#include "raster/reduce.h"

namespace ff {

namespace {

ItemBufferLayout layoutFor(const ProjectionOptions& o) {
    if (o.resolution < 2 || o.resolution % 2 != 0 || o.resolution > 4096)
        throw InputError("--resolution", 0, "N must be an even integer from 2 to 4096, got " + std::to_string(o.resolution));
    if (o.method == ProjectionMethod::Plane && !(o.planeHalfWidth > 0.0 && o.planeHalfWidth <= 1e3))
        throw InputError("--plane-extent", 0, "the plane's half-width must be in (0, 1000]");
    return o.method == ProjectionMethod::Hemicube ? ItemBufferLayout::hemicube(o.resolution)
                                                  : ItemBufferLayout::plane(o.resolution, o.planeHalfWidth);
}

int batchFor(const ProjectionOptions& o, const Scene& scene) {
    if (o.batch > 0) return o.batch;
    size_t triangles = 0;
    for (const Patch& p : scene.patches) triangles += p.vertices.size() - 2;
    // Measured (README): 1.2-1.6x at N <= 128 for up to 1k triangles, a loss from N = 256 on.
    return o.resolution <= 128 && triangles <= 20000 ? 16 : 1;
}

}  // namespace

ProjectionRowEstimator::ProjectionRowEstimator(const Scene& scene, const ProjectionOptions& options)
    : options_(options),
      context_(createOffscreenContext(options.backend)),
      renderer_(std::make_unique<ItemBufferRenderer>(*context_, scene, layoutFor(options), batchFor(options, scene))),
      table_(cachedTable(renderer_->layout(), options.rule)) {}

void ProjectionRowEstimator::addRows(const Vec3* points, const Vec3* normals, size_t count, std::span<double> rows) {
    if (count == 1) {
        addRow(points[0], normals[0], rows);
        return;
    }
    batchIds_.resize(size_t(renderer_->batchCapacity()));
    renderer_->renderBatch(points, normals, count, batchIds_.data());
    const auto t0 = std::chrono::steady_clock::now();
    const size_t n = rows.size() / count;
    for (size_t r = 0; r < count; ++r) coveredSum_ += reduceItemBuffer(batchIds_[r], table_, rows.subspan(r * n, n));
    reduceSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ids_.swap(batchIds_[count - 1]);  // the last receiver's buffer, for dumps and tests
}

void ProjectionRowEstimator::addRow(const Vec3& point, const Vec3& normal, std::span<double> row) {
    renderer_->render(point, normal, ids_);
    const auto t0 = std::chrono::steady_clock::now();
    coveredSum_ += reduceItemBuffer(ids_, table_, row);
    reduceSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json ProjectionRowEstimator::report() const {
    const RenderStats& s = renderer_->stats();
    nlohmann::json j;
    j["backend"] = context_->backend();
    j["gl_renderer"] = context_->renderer();
    j["gl_version"] = context_->version();
    j["platform"] = context_->platformInfo();
    j["layout"] = renderer_->layout().describe();
    j["receivers_per_framebuffer"] = renderer_->batchCapacity();
    j["resolution"] = options_.resolution;
    j["delta_form_factors"] = options_.rule == DeltaRule::Exact ? "exact" : "centre-point";
    j["table_total"] = table_.total;
    if (options_.method == ProjectionMethod::Plane) {
        j["plane_half_width"] = options_.planeHalfWidth;
        // Cosine-weighted fraction of the hemisphere outside the plane's view.
        j["plane_missed_fraction"] = 1.0 - table_.total;
    }
    j[options_.method == ProjectionMethod::Hemicube ? "hemicubes_rendered" : "planes_rendered"] = s.receivers;
    j["triangles_submitted"] = s.trianglesSubmitted;
    j["triangles_culled"] = s.trianglesCulled;
    j["faces_drawn"] = s.facesDrawn;
    j["faces_skipped_empty"] = s.facesSkipped;
    j["eye_offset"] = renderer_->eyeOffset();
    j["near_plane"] = renderer_->nearPlane();
    j["reversed_depth"] = renderer_->reversedDepth();
    j["timings_s"] = {{"draw", s.drawSeconds}, {"readback", s.readSeconds}, {"reduce", reduceSeconds_}};
    j["mean_covered_fraction"] = s.receivers ? coveredSum_ / double(s.receivers) : 0.0;
    return j;
}

}  // namespace ff
