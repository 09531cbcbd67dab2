// Which patches can block the view between two patches: the conservative shaft test shared by every
// method that needs visibility (contour+visibility's ray casting, the adaptive integrator's shadow
// clipping). A candidate blocker k of the pair (i, j)
//   (a) has a bounding box overlapping the interior of the pair's joint bounding box (found in a BVH of
//       patch boxes, core/patch_bvh.h),
//   (b) has a vertex strictly in front of both patches' planes (segments between facing points lie there),
//   (c) is not wholly outside any supporting plane of the pair's convex hull through an edge of one patch
//       and a vertex of the other (a shaft of the two polygons themselves: Haines & Wallace's idea
//       without the boxes).
// Before all three, a patch with the whole scene on or in front of its plane (a wall of a room) is no
// candidate at all: the tree holds only the others.
// Every segment between facing points of i and j lies in the box, in front of both planes and in the
// hull, so a patch failing one test blocks none.
#pragma once
#include <cstdint>
#include <vector>

#include "core/patch_bvh.h"
#include "core/scene.h"

namespace ff {

class OcclusionCuller {
public:
    explicit OcclusionCuller(const Scene& scene);

    // False is a proof that no patch other than i and j blocks a segment between points of i and j that
    // face each other (up to `margin` = 1e-9 of the scene's size, the patches' own planarity slack);
    // true may be a false alarm.
    bool mayBeOccluded(size_t i, size_t j) const;

    // Every patch passing (a)-(c) for the pair, in ascending index order (cleared first).
    void candidateBlockers(size_t i, size_t j, std::vector<uint32_t>& out) const;

    double margin() const { return margin_; }

private:
    // Calls visit(k) for each candidate until it returns true.
    template <class Visit>
    bool forEachCandidate(size_t i, size_t j, Visit&& visit) const;

    const Scene& scene_;
    double margin_;
    std::vector<uint32_t> blockers_;  // patches with some scene vertex behind their plane
    PatchBoxTree tree_;               // over blockers_ only
};

}  // namespace ff
