// Visible surfaces on the CPU: a z-buffer (Catmull 1974) rasterizer of the scene's patches with edge
// functions (Pineda 1988), no GL, s × s samples a pixel, each sample the patch whose front face is
// nearest along its ray. How it differs from a GL pipeline: double precision throughout, depth as 1/z
// compared with a relative tolerance for coplanar ties, and sample centres on an edge count as inside
// both of its triangles (no top-left rule; the z-buffer keeps one). Back faces are not drawn: a
// one-sided patch seen from behind lets the view through, so a camera outside a closed room looks in
// through its near walls (the Cornell box's open side, in effect, on every side that faces away).
// Coplanar patches (a subsurface on its base) go to the higher layer, as core/coincidence.h means them.
#pragma once
#include <cstdint>
#include <vector>

#include "core/scene.h"
#include "render/camera.h"

namespace ff {

struct SampleBuffer {
    int width = 0, height = 0;   // in samples: the image's pixels times perPixel
    int perPixel = 1;            // samples along each side of a pixel
    std::vector<int32_t> patch;  // row-major from the top row; kNoPatch where no front face is seen
    static constexpr int32_t kNoPatch = -1;
    int32_t at(int x, int y) const { return patch[size_t(y) * size_t(width) + size_t(x)]; }
};

// Sample (x, y) lies at the image point ((x + 0.5) / perPixel, (y + 0.5) / perPixel) in pixels
// (CameraFrame::direction). Obstruction-only patches are drawn like any other.
SampleBuffer rasterize(const Scene& scene, const CameraFrame& camera, int perPixel);

}  // namespace ff
