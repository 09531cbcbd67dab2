// contour+visibility: the exact unoccluded factor of each pair times the visible fraction of point
// pairs between the two patches (the practice the seed names: scale an unoccluded analytic factor by
// the average visibility between the patches).
// How this differs from the plain practice:
//   - Points: the K×K midpoint rule on each patch (core/quadrature.h polygonMidpointSamples: cell centres
//     of the bilinear map of a convex quad, or of the collapsed square on each triangle of other
//     polygons, with their area weights w), so K⁴ segments per pair of quads, each an Embree occlusion
//     ray that skips the pair's own patches.
//   - The fraction counts only point pairs that face each other and is weighted by the point-to-point
//     kernel G = cosθ_i cosθ_j / r² of each segment: V = Σ w w' G v / Σ w w' G (v = 1 for a clear
//     segment), the midpoint-rule estimate of F_visible / F_unoccluded, which it converges to as K
//     grows. The plain area-weighted fraction (kernelWeighted = false) converges to the average
//     visibility instead, which differs where blocked segments are the short or the head-on ones.
//   - Stated error: σ_ij = F_ij · sqrt(V (1 - V)) / K, the binomial error of K² effective samples (the K⁴
//     segments share K² points per patch); measured on the occluded oracle it is 1.8 to 100 times the
//     actual error (tests/mc). It is zero when every or no segment is blocked and does not
//     cover blockers that fall between the sample points.
//   - Leaving out what a scene does not need: with sceneMayOcclude(scene) false nothing is cast and
//     the matrix is computePairMatrix's exact one, bit for bit. Otherwise (OcclusionCuller in
//     core/occlusion_culler.h, so that `auto` can ask it without Embree) a pair needs visibility only
//     when some other patch (a) has a bounding box overlapping the interior of the pair's joint bounding box
//     (found in a BVH of patch boxes, core/patch_bvh.h), (b) has a vertex strictly in front of both
//     patches' planes (the segments between facing points lie there), and (c) is not wholly outside any
//     supporting plane of the pair's convex hull through an edge of one patch and a vertex of the other
//     (a shaft of the two polygons themselves, Haines & Wallace's idea without the boxes). Every segment
//     between the two lies in the box, in front of both planes (when the points face each other) and in
//     the hull, so a patch failing one test blocks none. Pairs cleared keep their exact value bit for bit.
#pragma once
#include <cstdint>
#include <functional>

#include "core/matrix.h"
#include "core/occlusion_culler.h"
#include "core/scene.h"

namespace ff {

struct VisibilityOptions {
    int samples = 4;             // K: K×K points per patch, 1..32
    int threads = 0;             // 0: all cores; results do not depend on it
    bool kernelWeighted = true;  // false: the plain fraction of facing point pairs (to measure its bias)
    std::function<void(size_t, size_t)> progress;  // rows done, from worker threads, serialised
};

struct VisibilityMatrix {
    Matrix f;
    Matrix sigma;                   // stated error per entry (0 where no visibility was needed)
    bool sceneMayOcclude = true;    // false: nothing was cast
    bool occlusionChecked = false;  // whether sceneMayOcclude ran (it is skipped for big scenes)
    size_t pairs = 0;               // unordered pairs that exchange energy
    size_t visibilityPairs = 0;     // of those, the ones the culling could not clear
    uint64_t raysCast = 0;
    size_t triangles = 0;  // in the Embree scene (0 when none was built)
    double bvhBuildSeconds = 0.0;
    double visibilitySeconds = 0.0;  // spent on the visible fractions, summed over the worker threads
};

VisibilityMatrix computeContourVisibility(const Scene& scene, const VisibilityOptions& options);

}  // namespace ff
