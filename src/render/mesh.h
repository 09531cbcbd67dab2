// The render mesh: a scene's patches cut into pieces small enough for the radiosity solution to show
// shading, shadows and colour bleeding (uniform meshing, Cohen & Wallace, Radiosity and Realistic Image
// Synthesis, 1993, ch. 8), and rectangles cut out of a surface to become a surface of their own (the
// Cornell box's ceiling light). How it differs from adaptive meshing: every patch is split uniformly by
// its own size, once, before the factors; nothing is refined where the solution varies.
#pragma once
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff {

// The rectangle corner + s·edgeU + t·edgeV (s, t in [0, 1]; absolute coordinates) cut out of every patch
// of `surface` whose plane holds it; the parts inside become patches of the surface `name`.
struct SurfaceCutout {
    std::string surface;
    std::string name;
    Vec3 corner{0.0}, edgeU{0.0}, edgeV{0.0};
};

// The most patches a refinement may make: their dense matrix is 3.2 GB.
inline constexpr size_t kMaxRefinedPatches = 20000;

// The scene with each patch cut by the cutouts and split into pieces whose edges are at most
// `patchSize` (scene units; 0: the patches are not split). Convex quadrilaterals become nu × nv
// quadrilaterals of their bilinear grid, other polygons triangles (ear clipping, then each triangle
// into n² by its barycentric grid). Surfaces keep their indices; the cutouts' names follow. Obstruction-
// only patches and coincident geometry (subsurfaces, their bases, back-to-back twins) are kept whole, so
// that their meaning (core/coincidence.h) stays. Vertices that coincide (within 1e-9 of the scene's
// size) are shared. Throws InputError::ofParameter("patch size", ...) where the result would exceed
// kMaxRefinedPatches.
Scene refineScene(const Scene& scene, double patchSize, const std::vector<SurfaceCutout>& cutouts = {});

}  // namespace ff
