#include "raster/gl/hemicube_estimator.h"

#include <chrono>

#include "core/error.h"
#include "core/scene_hash.h"
#include "raster/reduce.h"

namespace ff {

namespace {

ItemBufferLayout layoutFor(const ProjectionOptions& o) {
    if (o.resolution < 2 || o.resolution % 2 != 0 || o.resolution > 4096)
        throw InputError::ofParameter("resolution", "N must be an even integer from 2 to 4096, got " + std::to_string(o.resolution));
    if (o.method == ProjectionMethod::Plane && !(o.planeHalfWidth > 0.0 && o.planeHalfWidth <= 1e3))
        throw InputError::ofParameter("plane half-width", "the plane's half-width must be in (0, 1000]");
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

ProjectionRowEstimator::ProjectionRowEstimator(const Scene& scene, const ProjectionOptions& options, int instance)
    : options_(options),
      context_(createOffscreenContext(options.backend, instance)),
      renderer_(std::make_unique<ItemBufferRenderer>(*context_, scene, layoutFor(options), batchFor(options, scene))),
      table_(cachedTable(renderer_->layout(), options.rule)),
      sceneOrigin_(scene.origin),
      sceneSource_(scene.source),
      sceneHash_(sceneHashString(scene)),
      patchCount_(scene.patches.size()) {}

void ProjectionRowEstimator::setDumpSink(DumpSelect select, DumpSink sink) {
    dumpSelect_ = std::move(select);
    dumpSink_ = std::move(sink);
}

void ProjectionRowEstimator::addRows(const Vec3* points, const Vec3* normals, size_t count, std::span<double> rows) {
    const size_t n = rows.size() / std::max<size_t>(count, 1);
    if (count == 1 || dumpSink_) {  // dumps need each receiver's depth: one at a time
        for (size_t r = 0; r < count; ++r) addRow(points[r], normals[r], rows.subspan(r * n, n));
        return;
    }
    receiversSeen_ += count;
    batchIds_.resize(size_t(renderer_->batchCapacity()));
    renderer_->renderBatch(points, normals, count, batchIds_.data());
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t r = 0; r < count; ++r) coveredSum_ += reduceItemBuffer(batchIds_[r], table_, rows.subspan(r * n, n));
    reduceSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ids_.swap(batchIds_[count - 1]);  // the last receiver's buffer, for dumps and tests
}

void ProjectionRowEstimator::addRow(const Vec3& point, const Vec3& normal, std::span<double> row) {
    const size_t receiver = receiversSeen_++;
    const bool dump = dumpSink_ && (!dumpSelect_ || dumpSelect_(receiver));
    if (dump) {
        renderer_->render(point, normal, ids_, depth_);
    } else {
        renderer_->render(point, normal, ids_);
    }
    const auto t0 = std::chrono::steady_clock::now();
    coveredSum_ += reduceItemBuffer(ids_, table_, row);
    reduceSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!dump) return;
    ItemBufferDump d;
    d.layout = renderer_->layout();
    d.rule = options_.rule;
    d.ids = ids_;
    d.depth = depth_;
    d.point = sceneOrigin_ + renderer_->lastPlacement().point;  // as rendered: nudged off touched patches
    d.normal = normal;
    d.eyeOffset = renderer_->eyeOffset();
    d.backend = context_->backend();
    d.renderer = context_->renderer();
    d.sceneSource = sceneSource_;
    d.sceneHash = sceneHash_;
    d.patchCount = patchCount_;
    d.receiverIndex = int(receiver);
    dumpSink_(d);
}

void ProjectionRowEstimator::restart() {
    receiversSeen_ = 0;
    reduceSeconds_ = 0.0;
    coveredSum_ = 0.0;
    renderer_->resetStats();
}

nlohmann::json ProjectionRowEstimator::report() const {
    const ProjectionRowEstimator* self = this;
    return report(std::span<const ProjectionRowEstimator* const>(&self, 1));
}

nlohmann::json ProjectionRowEstimator::report(std::span<const ProjectionRowEstimator* const> parts) {
    FF_CHECK(parts.size(), >, size_t(0));
    const ProjectionRowEstimator& first = *parts.front();
    const ProjectionOptions& options = first.options_;
    const OffscreenContext& context = *first.context_;
    const ItemBufferRenderer& renderer = *first.renderer_;
    RenderStats s;
    EyeStats eyes;
    double reduceSeconds = 0.0, coveredSum = 0.0;
    for (const ProjectionRowEstimator* p : parts) {
        s.merge(p->renderer_->stats());
        eyes.merge(p->renderer_->eyeStats());
        reduceSeconds += p->reduceSeconds_;
        coveredSum += p->coveredSum_;
    }
    nlohmann::json j;
    j["backend"] = context.backend();
    j["gl_renderer"] = context.renderer();
    j["gl_version"] = context.version();
    j["platform"] = context.platformInfo();
    j["layout"] = renderer.layout().describe();
    j["receivers_per_framebuffer"] = renderer.batchCapacity();
    j["gl_contexts"] = parts.size();  // each on a thread of its own
    j["resolution"] = options.resolution;
    j["delta_form_factors"] = options.rule == DeltaRule::Exact ? "exact" : "centre-point";
    j["table_total"] = first.table_.total;
    if (options.method == ProjectionMethod::Plane) {
        j["plane_half_width"] = options.planeHalfWidth;
        // Cosine-weighted fraction of the hemisphere outside the plane's view.
        j["plane_missed_fraction"] = 1.0 - first.table_.total;
    }
    j[options.method == ProjectionMethod::Hemicube ? "hemicubes_rendered" : "planes_rendered"] = s.receivers;
    j["triangles_submitted"] = s.trianglesSubmitted;
    j["triangles_culled"] = s.trianglesCulled;
    j["faces_drawn"] = s.facesDrawn;
    j["faces_skipped_empty"] = s.facesSkipped;
    j["eye_offset"] = eyes.maxOffset;  // the largest; per receiver: "eye"
    j["near_plane"] = (renderer.reversedDepth() ? 1e-3 : 0.5) * (eyes.receivers ? eyes.minOffset : 0.0);
    j["eye"] = eyes.json(first.sceneOrigin_);
    const std::string w = eyes.warning(options.method == ProjectionMethod::Hemicube ? "hemicube" : "plane", first.sceneOrigin_);
    j["warnings"] = w.empty() ? std::vector<std::string>{} : std::vector<std::string>{w};
    j["reversed_depth"] = renderer.reversedDepth();
    j["timings_s"] = {{"draw", s.drawSeconds}, {"readback", s.readSeconds}, {"reduce", reduceSeconds}};
    j["mean_covered_fraction"] = s.receivers ? coveredSum / double(s.receivers) : 0.0;
    return j;
}

}  // namespace ff
