// Renders receivers' item buffers (hemicube atlas or single plane, see raster/item_buffer.h) with a
// headless OpenGL context. Cohen & Greenberg 1985 (hemicube), Sillion & Puech 1989 (single plane).
// Differences from the papers: patch IDs through a flat vertex attribute into an R32UI target; all
// faces in one framebuffer with one readback; reversed-Z float depth (GL 4.5 clip control) so the near
// plane can sit close to the receiver; back faces occlude and are marked kBackFace; triangles are
// culled on the CPU per receiver (behind the tangent plane) and per face (clusters outside the frustum),
// and faces with nothing in view are not drawn. The eye's offset above the receiver and the near plane
// are chosen per receiver from the geometry around it (core/eye_placement.h). Coincident patches (twins
// and subsurfaces, core/coincidence.h) are drawn last with a fragment shader that biases their depth,
// so that a front face wins over a coincident back face and a subsurface over its base.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "core/eye_placement.h"
#include "core/scene.h"
#include "raster/gl/offscreen_context.h"
#include "raster/item_buffer.h"

namespace ff {

struct RenderStats {
    size_t receivers = 0;            // item buffers rendered (hemicubes or planes)
    size_t trianglesSubmitted = 0;   // triangles sent to GL, all faces
    size_t trianglesCulled = 0;      // triangles the CPU culling kept from GL, all faces
    size_t facesDrawn = 0, facesSkipped = 0;
    double drawSeconds = 0, readSeconds = 0;  // CPU wall time in draw calls and in glReadPixels
    void merge(const RenderStats& o) {
        receivers += o.receivers;
        trianglesSubmitted += o.trianglesSubmitted;
        trianglesCulled += o.trianglesCulled;
        facesDrawn += o.facesDrawn;
        facesSkipped += o.facesSkipped;
        drawSeconds += o.drawSeconds;
        readSeconds += o.readSeconds;
    }
};

class ItemBufferRenderer {
public:
    // Uploads the scene once: positions relative to the scene's origin as float (so positions carry
    // ~6e-8 of the scene's size), one patch ID per vertex. The scene must outlive the renderer.
    // batchCapacity: how many receivers renderBatch() can draw side by side into one framebuffer (one
    // readback for all); clamped so the framebuffer stays within 16384 pixels wide.
    ItemBufferRenderer(OffscreenContext& context, const Scene& scene, const ItemBufferLayout& layout,
                       int batchCapacity = 1);
    ~ItemBufferRenderer();
    ItemBufferRenderer(const ItemBufferRenderer&) = delete;
    ItemBufferRenderer& operator=(const ItemBufferRenderer&) = delete;

    // One receiver: point relative to the scene's origin, unit normal. The eye sits `eyeOffset()`
    // above the point along the normal (after nudging the point off any patch it lies on; see
    // core/eye_placement.h), so the receiver's own plane is just below the horizon.
    // ids: layout.width × layout.height, rows bottom-up.
    void render(const Vec3& point, const Vec3& normal, std::vector<uint32_t>& ids);
    // The same, also reading back each pixel's depth as the distance from the eye along its face's
    // forward axis (scene units; +inf where nothing was hit). For dumps: it costs a second readback.
    void render(const Vec3& point, const Vec3& normal, std::vector<uint32_t>& ids, std::vector<float>& depth);

    // With synchronous timing, glFinish ends the draw stage so that drawSeconds holds the rasterisation
    // and readSeconds the transfer alone (for benchmarks; it costs the CPU/GPU overlap).
    void setSynchronousTiming(bool on) { synchronousTiming_ = on; }

    // Several receivers in one framebuffer, one readback: ids[r] gets receiver r's buffer (as render()).
    // count <= batchCapacity(). Edge-tie pixels may differ from render() (rasteriser snapping depends
    // on the tile's offset).
    void renderBatch(const Vec3* points, const Vec3* normals, size_t count, std::vector<uint32_t>* ids);
    int batchCapacity() const { return batchCapacity_; }

    const ItemBufferLayout& layout() const { return layout_; }
    const RenderStats& stats() const { return stats_; }
    // Counts and timings from zero again, for another run over the same scene.
    void resetStats() {
        stats_ = RenderStats{};
        eyeStats_ = EyeStats{};
    }
    // The last receiver's placement (its eye, offset and clearance).
    const EyePlacement& lastPlacement() const { return last_; }
    double eyeOffset() const { return last_.offset; }
    // Every placement so far (for the report and its warning).
    const EyeStats& eyeStats() const { return eyeStats_; }
    bool reversedDepth() const { return reversedDepth_; }

private:
    struct Cluster {
        Vec3 lo, hi;  // bounding box, relative to the scene's origin
        GLint first;
        GLsizei count;  // vertices
        bool coincident;  // twins and subsurfaces: drawn with the depth-biased program
    };
    struct DrawRanges {
        std::vector<GLint> firsts;
        std::vector<GLsizei> counts;
    };
    OffscreenContext& context_;
    const gl::Functions& gl_;
    ItemBufferLayout layout_;
    std::vector<Cluster> clusters_;
    double sceneSize_ = 1.0;
    double near_ = 0.0, far_ = 0.0;
    std::unique_ptr<EyePlacer> placer_;
    EyePlacement last_;
    EyeStats eyeStats_;
    bool reversedDepth_ = false;
    bool synchronousTiming_ = false;
    int batchCapacity_ = 1;
    std::vector<uint32_t> staging_;
    void clear(int tiles);
    void drawReceiver(const Vec3& point, const Vec3& normal, int tileX);
    GLuint program_ = 0, vao_ = 0, vbo_ = 0, fbo_ = 0, colour_ = 0, depth_ = 0;
    GLint viewProjectionLocation_ = -1;
    GLuint coincidentProgram_ = 0;
    GLint coincidentViewProjectionLocation_ = -1;
    bool hasCoincident_ = false;
    RenderStats stats_;
    DrawRanges ranges_[2];  // per face: plain clusters, coincident clusters
};

}  // namespace ff
