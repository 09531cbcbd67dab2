// Which pairs of patches some third patch might block: the conservative culling test of
// contour+visibility (mc/visibility.h), here in ff::core so that code without Embree or GL (the
// `auto` method's choice, the study's occluded references) asks the same question.
// A pair needs visibility only when some other patch (a) has a bounding box overlapping the interior
// of the pair's joint bounding box (found in a BVH of patch boxes, core/patch_bvh.h), (b) has a vertex
// strictly in front of both patches' planes (the segments between facing points lie there), and (c) is
// not wholly outside any supporting plane of the pair's convex hull through an edge of one patch and a
// vertex of the other (a shaft of the two polygons themselves, Haines & Wallace's idea without the
// boxes). Every segment between the two lies in the box, in front of both planes (when the points face
// each other) and in the hull, so a patch failing one test blocks none.
#pragma once
#include <cstddef>

#include "core/patch_bvh.h"
#include "core/scene.h"

namespace ff {

// Can a patch other than i and j block a segment between points of i and j that face each other?
// False is a proof that none can (up to `margin` = 1e-9 of the scene's size, the patches' own
// planarity slack); true may be a false alarm.
class OcclusionCuller {
public:
    explicit OcclusionCuller(const Scene& scene);
    bool mayBeOccluded(size_t i, size_t j) const;

private:
    const Scene& scene_;
    PatchBoxTree tree_;
    double margin_;
};

}  // namespace ff
