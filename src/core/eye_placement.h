// Where the point methods (hemicube, single plane, Malley's method) put their eye or ray origin for a
// receiving point, from the geometry around it, and when float positions cannot resolve that geometry.
//
// The eye must sit above the receiver's own plane by more than the rounding of the float positions the
// GL path and Embree see (relative to the scene's origin: ~6e-8 of the coordinates' size), and below
// every patch in front of the receiver. A fixed fraction of the scene's size (1e-6, what the methods
// used before) fails when a patch is closer than that: a huge scene with one patch 1e-8 of its size
// above a receiver returned 0 for it, silently. So, per receiver:
//   1. A point on another patch's outline (within onPolygonTolerance: on its edge, at its corner) is
//      first moved off it, along the receiver's tangent plane towards that patch's front, by a distance
//      that float positions resolve (kNudgeFloorMultiple floors, at most kMaxNudge of the patch's size):
//      the point methods then see what pointToPolygonFormFactor returns there, the limit from the patch's
//      front side (1/2 of the hemisphere at the foot of a perpendicular wall), instead of 0 or 1/2 by
//      rounding. A point inside a patch facing its front needs no nudge (the offset along the normal
//      leaves it on the front side); one facing its back is nudged too. Patches within kGrazingSine of
//      the tangent plane are left alone (their limit is below 2.5e-7).
//   2. Its clearance is the distance to the nearest patch with a part in front of its tangent plane
//      (patch BVH, nearest first; the part in front, clipped).
//   3. The eye goes kClearanceFraction of the clearance above it, at most kMaxOffset of the scene's size
//      (the old offset, so receivers with room around them see exactly what they saw before), at least
//      the float floor: kFloorUlps half-ulps of float at the largest coordinate (relative to the scene's
//      origin) of the point, of the patches it lies on and of the nearest patch in front (at least 1e-6
//      of the scene's size, so that it never vanishes): Embree and the GL transform round positions,
//      and their differences from the eye, relative to those coordinates.
//   4. Where the clearance is below kResolvedFloors floors, float positions do not resolve the patch in
//      front: the placement says so (`unresolved`), and the methods report it (counts, worst case)
//      instead of returning a silent 0. Below two floors no eye position is even both above the own
//      plane and below that patch: the eye goes halfway (best effort).
// The GL near plane follows the offset (item_buffer_renderer.cpp). Double precision throughout.
#pragma once
#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/patch_bvh.h"
#include "core/scene.h"

namespace ff {

inline constexpr double kClearanceFraction = 1e-3;
inline constexpr double kMaxOffset = 1e-6;   // of the scene's size
inline constexpr double kFloorUlps = 8.0;     // half-ulps of float (2^-24 relative each)
// Measured with the hemicube under a square 1e-6..1e-5 of its size above the receiver, in a general
// orientation (tests/raster_gl/stiff_points_test.cpp): clearances of 6 floors lost up to 2.3e-3 of F,
// 12 floors 6.6e-4, 24 floors 1.6e-4, 30 floors 6e-5 (N = 64..512); so 32 floors.
inline constexpr double kResolvedFloors = 32.0;
// Measured with Malley's method at the corner of a unit wall (F = 1/4): a nudge of 32 floors biased F by
// +2e-3 (rays grazing the corner's edges meet float rounding ~1 floor/nudge wide), 256 by < 7e-4; the
// nudge itself lowers F by ~0.8 nudge/size there. 256 floors are 1.2e-4 of the coordinates' size.
inline constexpr double kNudgeFloorMultiple = 256.0;
inline constexpr double kMaxNudge = 1e-3;     // of the touched patch's bounding radius

struct EyePlacement {
    Vec3 point{0.0};  // the receiving point after the nudge off touched patches (relative to the origin)
    Vec3 eye{0.0};    // point + offset · normal
    double offset = 0.0;
    double clearance = std::numeric_limits<double>::infinity();  // ∞ when nothing is in front
    double floor = 0.0;  // float resolution at the point (scene units)
    int touched = 0;     // patches the given point lay on (it was nudged off them when > 0)
    bool unresolved = false;  // clearance < kResolvedFloors floors
};

class EyePlacer {
public:
    // The scene must outlive the placer. sceneSize: the length the old fixed offset was relative to.
    EyePlacer(const Scene& scene, double sceneSize);
    // point relative to the scene's origin, unit normal. Thread-safe.
    EyePlacement place(const Vec3& point, const Vec3& normal) const;
    double sceneSize() const { return sceneSize_; }

private:
    const Scene& scene_;
    PatchBoxTree tree_;
    double sceneSize_;
    double maxTolerance_ = 0.0;              // largest onPolygonTolerance of any patch
    std::vector<double> largestCoordinate_;  // per patch: its vertices' largest |coordinate|
    double floorAt(double coordinate) const;
};

// What a method's placements came to, for its report and its warning.
struct EyeStats {
    size_t receivers = 0, nudged = 0, unresolved = 0;
    double minOffset = std::numeric_limits<double>::infinity(), maxOffset = 0.0;
    double minClearance = std::numeric_limits<double>::infinity();
    // The receiver with the smallest clearance / floor (the worst resolved), as placed.
    double worstClearance = std::numeric_limits<double>::infinity(), worstFloor = 0.0;
    Vec3 worstPoint{0.0};
    void add(const EyePlacement& e);
    void merge(const EyeStats& other);
    // {"offset_min", "offset_max", "clearance_min", "nudged_off_patches", "unresolved", "worst": {...}}
    // worstPoint is reported as origin + worstPoint (absolute scene coordinates).
    nlohmann::json json(const Vec3& origin) const;
    // One line naming the method when some receiver was unresolved, else "".
    std::string warning(const std::string& method, const Vec3& origin) const;
};

}  // namespace ff
