// Where the point methods put their eye (core/eye_placement.h), and the geometry queries under it:
// point-to-polygon distance and the patch BVH's nearest-first search.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/builtin_scenes.h"
#include "core/eye_placement.h"
#include "core/patch_bvh.h"
#include "core/polygon.h"
#include "support/stiff_scenes.h"

namespace ff {
namespace {

const std::vector<Vec3> kUnitSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

TEST(PointPolygonDistance, InsideOutsideAndOnTheOutline) {
    const Vec3 up{0, 0, 1};
    EXPECT_DOUBLE_EQ(pointPolygonDistance({0.5, 0.5, 2}, kUnitSquare, up), 2.0);    // above the inside
    EXPECT_DOUBLE_EQ(pointPolygonDistance({0.5, 0.5, -3}, kUnitSquare, up), 3.0);   // below it
    EXPECT_DOUBLE_EQ(pointPolygonDistance({2, 0.5, 0}, kUnitSquare, up), 1.0);      // beside an edge
    EXPECT_DOUBLE_EQ(pointPolygonDistance({4, 5, 0}, kUnitSquare, up), 5.0);        // off a corner (3-4-5)
    EXPECT_DOUBLE_EQ(pointPolygonDistance({1.5, 0.5, 2}, kUnitSquare, up), std::sqrt(0.25 + 4.0));
    EXPECT_EQ(pointPolygonDistance({0.5, 0, 0}, kUnitSquare, up), 0.0);             // on an edge
    // Concave: an L whose notch [1,2]² is outside.
    const std::vector<Vec3> l = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    EXPECT_DOUBLE_EQ(pointPolygonDistance({1.75, 1.5, 0}, l, up), 0.5);
    EXPECT_DOUBLE_EQ(pointPolygonDistance({0.5, 1.5, 1}, l, up), 1.0);
}

TEST(PointPolygonDistance, OnPolygonToleranceIsRelativeAndCoversRoundoff) {
    EXPECT_DOUBLE_EQ(onPolygonTolerance(kUnitSquare), kOnPolygonTolerance * std::sqrt(2.0));
    // Far from the origin the absolute rounding of the coordinates dominates: 64 units of 1e7.
    std::vector<Vec3> far = kUnitSquare;
    for (Vec3& v : far) v += Vec3{1e7, 0, 0};
    EXPECT_NEAR(onPolygonTolerance(far), 64 * 1.1102230246251565e-16 * (1e7 + 1), 1e-20);
}

// Nearest-first search with the bound returned by visit finds the brute-force nearest patch.
TEST(PatchBoxTree, NearestFirstFindsTheNearestPatch) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=4&blocks=1");
    const PatchBoxTree tree(s);
    for (const Vec3& p : {Vec3{0.5, 0.5, 0.5}, Vec3{0.1, 0.9, 0.05}, Vec3{0.62, 0.31, 0.35}, Vec3{3, -2, 1}}) {
        double brute = std::numeric_limits<double>::infinity();
        for (const Patch& q : s.patches) brute = std::min(brute, pointPolygonDistance(p - s.origin, q.vertices, q.normal));
        double best = std::numeric_limits<double>::infinity();
        size_t visited = 0;
        tree.nearestFirst(p - s.origin, best, [&](size_t j) {
            ++visited;
            best = std::min(best, pointPolygonDistance(p - s.origin, s.patches[j].vertices, s.patches[j].normal));
            return best;
        });
        EXPECT_EQ(best, brute) << p.x << ' ' << p.y << ' ' << p.z;
        EXPECT_LT(visited, s.patches.size()) << "the bound prunes";
    }
}

// With room around the receiver the eye sits where it always did, 1e-6 of the scene's size up.
TEST(EyePlacer, RoomyReceiverKeepsTheSceneRelativeOffset) {
    const Scene s = makeBuiltinScene("builtin:cube?n=2");
    const EyePlacer placer(s, 2.0);
    const EyePlacement e = placer.place({0.3, 0.6, 0}, {0, 0, 1});
    EXPECT_EQ(e.offset, kMaxOffset * 2.0);
    EXPECT_EQ(e.point, Vec3(0.3, 0.6, 0));
    EXPECT_EQ(e.eye, Vec3(0.3, 0.6, kMaxOffset * 2.0));
    EXPECT_EQ(e.touched, 0);
    EXPECT_FALSE(e.unresolved);
    // The wall x = 0, its part above the float floor (2.4e-7 up): 0.3 + floor²/0.6.
    EXPECT_NEAR(e.clearance, 0.3, 1e-12);
}

// A receiver under a patch closer than the old offset: the eye goes 1e-3 of the gap up while the float
// floor allows it, to the floor beyond that, halfway below two floors; under 32 floors it is unresolved.
TEST(EyePlacer, OffsetFollowsTheClearanceDownToTheFloatFloor) {
    for (double gap : {1e-2, 1e-4, 1e-6, 1e-8}) {
        const test::HugeClose h = test::hugeClose(1.0, gap);
        const EyePlacer placer(h.scene, std::sqrt(2.0));
        const EyePlacement e = placer.place(h.point, h.normal);
        EXPECT_NEAR(e.clearance, gap, 1e-12) << gap;
        // Coordinates here are at most ~0.9 (relative to the centre): the floor is 8 half-ulps of them.
        EXPECT_GT(e.floor, 8 * 0x1p-24 * 0.3);
        EXPECT_LT(e.floor, 8 * 0x1p-24 * 1.0);
        const double expected = gap < 2 * e.floor
                                    ? 0.5 * e.clearance
                                    : std::max(std::min(kMaxOffset * std::sqrt(2.0), 1e-3 * e.clearance), e.floor);
        EXPECT_EQ(e.offset, expected) << gap;
        EXPECT_LT(e.offset, gap) << gap;
        EXPECT_EQ(e.unresolved, gap < kResolvedFloors * e.floor) << gap;
        EXPECT_EQ(e.unresolved, gap < 1e-5) << gap << ": 32 floors are ~1e-5 here";
    }
}

// A point on another patch's edge is nudged off it, towards the patch's front, along the tangent plane;
// a point on a shared edge of coplanar tiles is left where it is.
TEST(EyePlacer, PointOnAnEdgeIsNudgedTowardsThePatchFront) {
    const Scene s = makeBuiltinScene("builtin:perpendicular-squares");  // the wall y = 0 faces +y
    const EyePlacer placer(s, std::sqrt(3.0));
    const EyePlacement e = placer.place({0.5, 0, 0}, {0, 0, 1});
    EXPECT_EQ(e.touched, 1);
    EXPECT_EQ(e.point.x, 0.5);
    EXPECT_EQ(e.point.z, 0.0);
    EXPECT_NEAR(e.point.y, kNudgeFloorMultiple * e.floor, 1e-18);
    // to the wall's part above the floor: √(y² + floor²)
    EXPECT_NEAR(e.clearance, std::hypot(e.point.y, e.floor), 1e-18);
    EXPECT_FALSE(e.unresolved);
    EXPECT_EQ(e.eye, e.point + e.offset * Vec3(0, 0, 1));

    const Scene cube = makeBuiltinScene("builtin:cube?n=2");
    const EyePlacer cubePlacer(cube, std::sqrt(3.0));
    const EyePlacement c = cubePlacer.place({0.5, 0.5, 0}, {0, 0, 1});  // the floor tiles' common corner
    EXPECT_EQ(c.touched, 0);
    EXPECT_EQ(c.point, Vec3(0.5, 0.5, 0));
}

TEST(EyeStats, CountsWorstCaseAndWarning) {
    EyeStats s;
    EyePlacement a;
    a.offset = 1e-6;
    a.clearance = 1.0;
    a.floor = 1e-7;
    EyePlacement b = a;
    b.offset = 1e-7;
    b.clearance = 1e-7;
    b.unresolved = true;
    b.point = {1, 2, 3};
    b.touched = 1;
    s.add(a);
    EXPECT_EQ(s.warning("hemicube", Vec3{0.0}), "");
    s.add(b);
    EXPECT_EQ(s.receivers, 2u);
    EXPECT_EQ(s.unresolved, 1u);
    EXPECT_EQ(s.nudged, 1u);
    EXPECT_EQ(s.minOffset, 1e-7);
    EXPECT_EQ(s.worstPoint, Vec3(1, 2, 3));
    const nlohmann::json j = s.json(Vec3{10, 0, 0});
    EXPECT_EQ(j["unresolved"], 1);
    EXPECT_EQ(j["worst"]["point"][0], 11.0);
    const std::string w = s.warning("hemicube", Vec3{10, 0, 0});
    EXPECT_NE(w.find("hemicube: 1 of 2 receivers"), std::string::npos) << w;
    EXPECT_NE(w.find("(11 2 3)"), std::string::npos) << w;
    EXPECT_EQ(w.find(','), std::string::npos) << w;
    EyeStats merged;
    merged.merge(s);
    merged.merge(EyeStats{});
    EXPECT_EQ(merged.receivers, 2u);
    EXPECT_EQ(merged.worstPoint, Vec3(1, 2, 3));
}

}  // namespace
}  // namespace ff
