// A CPU item buffer: one ray per pixel centre, nearest patch wins. The oracle the GL renderers are
// compared against (IDs exactly, away from pixel-centre ties), and a GL-free backend for tests.
#pragma once
#include <cstdint>
#include <vector>

#include "core/scene.h"
#include "raster/item_buffer.h"

namespace ff {

// point: the receiver, relative to scene.origin; normal: its unit normal, whose tangentFrame (u, v, n)
// orients the layout's faces. Pixel (i, j) of a face casts the ray point + λ (forward + s·right + t·up)
// mapped to the world by (u, v, n), with (s, t) its centre (faceS/faceT at i + 0.5, j + 0.5), and gets
// the nearest patch hit at λ > 0: its index if the ray meets the front (dot(ray, normal) < 0), kBackFace
// if it meets the back, kNoPatch if nothing (and off the faces). skipPatch (the receiver's own patch,
// or -1) is never hit. Returns layout.width × layout.height IDs, row 0 at the bottom.
std::vector<uint32_t> renderItemBufferCpu(const Scene& scene, const Vec3& point, const Vec3& normal,
                                          const ItemBufferLayout& layout, int skipPatch = -1);

}  // namespace ff
