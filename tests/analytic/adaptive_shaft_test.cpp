// The adaptive integrator's per-element shortcuts (analytic/adaptive_internal.h): the shaft test that
// drops blockers an element cannot see past, the proofs (one plate, or the plates of one plane together)
// that an element sees nothing of the target, convex groups' silhouettes, and the row repair judging
// rows as they are written (subsurfaces separated).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "analytic/adaptive.h"
#include "analytic/adaptive_internal.h"
#include "analytic/point_polygon.h"
#include "core/closed_solids.h"
#include "core/coincidence.h"
#include "core/matrix.h"
#include "core/quadrature.h"
#include "core/scene.h"
#include "support/boxes.h"

namespace ff {
namespace {

using namespace adaptive_detail;

// o: the unit square at z = 0 facing +z; q: the unit square at z = 2 facing -z; then the plates given,
// each a square [x0, x1] × [y0, y1] at z = 1 facing +z.
struct Plate {
    double x0, x1, y0, y1;
};

// One patch per quadrilateral (vertices in order), all of one surface.
Scene quadScene(const char* name, const std::vector<std::array<Vec3, 4>>& quads) {
    SceneBuilder b(name);
    const int s = b.surface("s");
    for (const auto& q : quads) b.addPatch({b.addVertex(q[0]), b.addVertex(q[1]), b.addVertex(q[2]), b.addVertex(q[3])}, s);
    return b.build();
}

Scene twoSquaresAnd(const std::vector<Plate>& plates) {
    std::vector<std::array<Vec3, 4>> quads{{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}},
                                           {Vec3{0, 0, 2}, Vec3{0, 1, 2}, Vec3{1, 1, 2}, Vec3{1, 0, 2}}};
    for (const Plate& p : plates)
        quads.push_back({Vec3{p.x0, p.y0, 1}, Vec3{p.x1, p.y0, 1}, Vec3{p.x1, p.y1, 1}, Vec3{p.x0, p.y1, 1}});
    return quadScene("shaft test", quads);
}

// The pair (viewer, target) with every patch from firstBlocker on as a blocker, prepared; with
// `solids`, convex groups cast one cone.
ShadowPair shadowPair(const Scene& scene, size_t viewer, size_t target, size_t firstBlocker,
                      const ClosedSolids* solids, double lengthTolerance) {
    ShadowPair pair;
    pair.outer = &scene.patches[viewer];
    pair.viewNormal = scene.patches[viewer].normal;
    pair.inner = &scene.patches[target];
    pair.target = scene.patches[target].vertices;
    pair.lengthTolerance = lengthTolerance;
    pair.solids = solids;
    pair.scenePatches = scene.patches.data();
    for (size_t k = firstBlocker; k < scene.patches.size(); ++k) pair.blockers.push_back(&scene.patches[k]);
    prepareBlockers(pair);
    return pair;
}

ShadowPair pairOf(const Scene& scene) { return shadowPair(scene, 0, 1, 2, nullptr, 1e-12 * 4.0); }

// The part [u0, u1] × [v0, v1] of o (the scene may have moved its origin: taken from o's vertices).
std::vector<Vec3> partOfO(const Scene& scene, double u0, double u1, double v0, double v1) {
    const std::vector<Vec3>& o = scene.patches[0].vertices;
    auto at = [&](double u, double v) { return o[0] + u * (o[1] - o[0]) + v * (o[3] - o[0]); };
    return {at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1)};
}

std::vector<AreaSample> pointsOf(const Patch& p) {
    std::vector<AreaSample> points;
    polygonQuadrature(p.vertices, p.normal, 4, points);
    return points;
}

TEST(ElementShaft, DropsABlockerBesideTheShaftAndKeepsOneInIt) {
    // Segments between the squares stay over [0, 1]²: a plate at x in [3, 4] meets none, one at
    // [0.4, 0.6]² meets some, one at x in [1.2, 2] (just outside the shaft's side at z = 1) none.
    const Scene scene = twoSquaresAnd({{3, 4, 0, 1}, {0.4, 0.6, 0.4, 0.6}, {1.2, 2, 0, 1}});
    const ShadowPair pair = pairOf(scene);
    ASSERT_EQ(pair.prepared.size(), 3u);
    Scratch s;
    std::vector<uint32_t> active;
    activeBlockers(scene.patches[0].vertices, pair, pair.all, s, active);
    EXPECT_EQ(active, std::vector<uint32_t>{1});
    // An element of o near x = 0 still sees past the middle plate: its shaft reaches x = 0.6.
    const std::vector<Vec3> corner = partOfO(scene, 0.0, 0.1, 0.0, 0.1);
    active.clear();
    activeBlockers(corner, pair, pair.all, s, active);
    EXPECT_EQ(active, std::vector<uint32_t>{1});
    // Dropped blockers change no visible point factor: each point's value with the shaft's blockers
    // equals the one with all of them (the same clipping: to the last bit).
    for (const AreaSample& x : pointsOf(scene.patches[0])) {
        unsigned seen = 0;
        const double all = visiblePointFactor(x.point, pair, pair.all, s, seen);
        const double some = visiblePointFactor(x.point, pair, std::vector<uint32_t>{1}, s, seen);
        EXPECT_EQ(all, some);
    }
}

TEST(ElementShaft, OneWidePlateProvesTheElementHidden) {
    Scratch s;
    unsigned seen = 0;
    // A plate wider than the shaft's section ([0, 1]² at z = 1) hides q from every point of o.
    const Scene wide = twoSquaresAnd({{-0.5, 1.5, -0.5, 1.5}});
    const ShadowPair hidden = pairOf(wide);
    EXPECT_TRUE(hiddenByOne(wide.patches[0].vertices, hidden, hidden.all));
    for (const AreaSample& x : pointsOf(wide.patches[0]))
        EXPECT_EQ(visiblePointFactor(x.point, hidden, hidden.all, s, seen), 0.0);
    // One that covers the section only in part: no proof, and some point of o sees q past it.
    const Scene narrow = twoSquaresAnd({{0.05, 0.95, 0.05, 0.95}});
    const ShadowPair partial = pairOf(narrow);
    EXPECT_FALSE(hiddenByOne(narrow.patches[0].vertices, partial, partial.all));
    double most = 0.0;
    for (const AreaSample& x : pointsOf(narrow.patches[0]))
        most = std::max(most, visiblePointFactor(x.point, partial, partial.all, s, seen));
    EXPECT_GT(most, 1e-3);
    // But it hides q from a small element under its middle: every segment from there crosses it.
    const std::vector<Vec3> middle = partOfO(narrow, 0.45, 0.55, 0.45, 0.55);
    EXPECT_TRUE(hiddenByOne(middle, partial, partial.all));
    // Two plates that together cover the section prove nothing one by one.
    const Scene halves = twoSquaresAnd({{-0.5, 0.5, -0.5, 1.5}, {0.5, 1.5, -0.5, 1.5}});
    const ShadowPair split = pairOf(halves);
    EXPECT_FALSE(hiddenByOne(halves.patches[0].vertices, split, split.all));
}

TEST(ElementShaft, CoplanarPlatesTogetherProveTheElementHidden) {
    Scratch s;
    unsigned seen = 0;
    // Two plates meeting along x = 0.5 cover the section together: proven, and every point sees 0.
    const Scene halves = twoSquaresAnd({{-0.5, 0.5, -0.5, 1.5}, {0.5, 1.5, -0.5, 1.5}});
    const ShadowPair split = pairOf(halves);
    ASSERT_EQ(split.planes.size(), 1u);
    EXPECT_TRUE(hiddenByCoplanar(halves.patches[0].vertices, split, split.all));
    for (const AreaSample& x : pointsOf(halves.patches[0]))
        EXPECT_EQ(visiblePointFactor(x.point, split, split.all, s, seen), 0.0);
    // Four plates, one per quadrant, meeting at the section's middle: proven.
    const Scene quarters = twoSquaresAnd(
        {{-0.5, 0.5, -0.5, 0.5}, {0.5, 1.5, -0.5, 0.5}, {-0.5, 0.5, 0.5, 1.5}, {0.5, 1.5, 0.5, 1.5}});
    const ShadowPair four = pairOf(quarters);
    EXPECT_TRUE(hiddenByCoplanar(quarters.patches[0].vertices, four, four.all));
    // A gap of 1e-3 between two halves: no proof, and a point of o sees q through it.
    const Scene gap = twoSquaresAnd({{-0.5, 0.4995, -0.5, 1.5}, {0.5005, 1.5, -0.5, 1.5}});
    const ShadowPair apart = pairOf(gap);
    EXPECT_FALSE(hiddenByCoplanar(gap.patches[0].vertices, apart, apart.all));
    const Vec3 under{0.5, 0.5, 0.0};
    EXPECT_GT(visiblePointFactor(under, apart, apart.all, s, seen), 0.0);
    // The halves a little short of the section's side (y up to 0.9 only): no proof.
    const Scene shortOf = twoSquaresAnd({{-0.5, 0.5, -0.5, 0.9}, {0.5, 1.5, -0.5, 0.9}});
    const ShadowPair partial = pairOf(shortOf);
    EXPECT_FALSE(hiddenByCoplanar(shortOf.patches[0].vertices, partial, partial.all));
    // Plates at different heights share no plane: nothing to prove with.
    EXPECT_TRUE(pairOf(twoSquaresAnd({{-0.5, 1.5, -0.5, 1.5}})).planes.empty());
}

// The scene's plane ids (computed once, PairContext::plane) group the plates as a pair's own grouping
// does, and the integrator settles a pair that coplanar plates hide before preparing its blockers: no
// visible point factor at all.
TEST(ElementShaft, ScenePlaneIdsGroupThePlatesAndSettleTheHiddenPair) {
    const Scene quarters = twoSquaresAnd(
        {{-0.5, 0.5, -0.5, 0.5}, {0.5, 1.5, -0.5, 0.5}, {-0.5, 0.5, 0.5, 1.5}, {0.5, 1.5, 0.5, 1.5}});
    std::vector<uint8_t> convex(quarters.patches.size(), 1);
    convex[3] = 0;  // not convex: no plane id
    std::vector<const Patch*> patches;
    for (const Patch& b : quarters.patches) patches.push_back(&b);
    const std::vector<int32_t> id = coplanarGroups(patches, convex, 1e-9);
    EXPECT_EQ(id[2], id[4]);
    EXPECT_EQ(id[2], id[5]);
    EXPECT_EQ(id[3], -1);
    EXPECT_NE(id[0], id[1]);  // z = 0 and z = 2: parallel, apart
    EXPECT_NE(id[0], id[2]);
    AdaptiveOptions options;
    options.tolerance = 1e-6;
    const AdaptiveResult r = computeAdaptiveMatrix(quarters, options);
    EXPECT_EQ(r.f(0, 1), 0.0);
    EXPECT_EQ(r.stats.shadowEvaluations, 0u);
    EXPECT_GE(r.stats.hiddenPairs, 1u);
}

// A wall standing beside q on q's edge lies on the plane through the viewpoint and that edge or
// outside it, and hides nothing of q (it is skipped before its cone is built: the view pyramid test);
// a plate across the pyramid still casts its shadow. Both against the unoccluded factor.
TEST(ElementShaft, AWallBesideTheTargetHidesNothingOfIt) {
    const std::array<Vec3, 4> floor{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}};  // o, up
    const std::array<Vec3, 4> ceiling{Vec3{0, 0, 2}, Vec3{0, 1, 2}, Vec3{1, 1, 2}, Vec3{1, 0, 2}};  // q, down
    // A wall x = 1 from q's edge up to z = 3 (above q, beside it), and one from z = 1 to 2 below it.
    const std::array<Vec3, 4> above{Vec3{1, 0, 2}, Vec3{1, 1, 2}, Vec3{1, 1, 3}, Vec3{1, 0, 3}};
    const std::array<Vec3, 4> below{Vec3{1, 0, 1}, Vec3{1, 1, 1}, Vec3{1, 1, 2}, Vec3{1, 0, 2}};
    const std::array<Vec3, 4> plate{Vec3{0.4, 0.4, 1}, Vec3{0.6, 0.4, 1}, Vec3{0.6, 0.6, 1}, Vec3{0.4, 0.6, 1}};
    for (const auto& [blocker, hides] : std::vector<std::pair<std::array<Vec3, 4>, bool>>{{above, false}, {below, false}, {plate, true}}) {
        const Scene scene = quadScene("beside", {floor, ceiling, blocker});
        const ShadowPair pair = shadowPair(scene, 0, 1, 2, nullptr, 1e-12 * 3.0);
        Scratch scratch;
        const std::vector<Vec3>& o = scene.patches[0].vertices;  // the scene may have moved its origin
        for (const auto& [u, v] : std::vector<std::pair<double, double>>{{0.5, 0.5}, {0.1, 0.9}, {0.95, 0.2}}) {
            const Vec3 x = o[0] + u * (o[1] - o[0]) + v * (o[3] - o[0]);
            unsigned seen = 0;
            const double vis = visiblePointFactor(x, pair, pair.all, scratch, seen);
            const double whole = pointToPolygonFormFactor(x, scene.patches[0].normal, scene.patches[1].vertices,
                                                          scene.patches[1].normal);
            if (hides)
                EXPECT_LT(vis, whole - 1e-3);  // the plate's shadow: 0.01 m² at half the height, ~1e-2 of F
            else
                EXPECT_NEAR(vis, whole, 1e-13 * whole);  // the same contour sum, to rounding
        }
    }
}

// A floor and the neighbour room's ceiling both touch the wall between them (its foot and its top
// edge): the proof holds with the element and the target on the wall's plane at their edges.
TEST(ElementShaft, WallProvesTheNeighboursCeilingHiddenFromTheFloor) {
    const std::array<Vec3, 4> floor{Vec3{0, 0, 0}, Vec3{4, 0, 0}, Vec3{4, 3, 0}, Vec3{0, 3, 0}};  // room [0, 4] x [0, 3], up
    const std::array<Vec3, 4> ceiling{Vec3{4, 0, 2.7}, Vec3{4, 3, 2.7}, Vec3{8, 3, 2.7}, Vec3{8, 0, 2.7}};  // room [4, 8], down
    // The wall between the rooms, up to the ceiling, and 1 cm short of it (a slit).
    auto wall = [](double top) { return std::array<Vec3, 4>{Vec3{4, 0, 0}, Vec3{4, 3, 0}, Vec3{4, 3, top}, Vec3{4, 0, top}}; };
    const Scene scene = quadScene("twin rooms", {floor, ceiling, wall(2.7)});
    const ShadowPair pair = shadowPair(scene, 0, 1, 2, nullptr, 1e-12 * 8.0);
    EXPECT_TRUE(hiddenByOne(scene.patches[0].vertices, pair, pair.all));
    Scratch scratch;
    unsigned seen = 0;
    for (const AreaSample& x : pointsOf(scene.patches[0]))
        EXPECT_EQ(visiblePointFactor(x.point, pair, pair.all, scratch, seen), 0.0);
    // A wall 1 cm short of the ceiling leaves a slit: no proof.
    const Scene slit = quadScene("twin rooms with a slit", {floor, ceiling, wall(2.69)});
    const ShadowPair open = shadowPair(slit, 0, 1, 2, nullptr, 1e-12 * 8.0);
    EXPECT_FALSE(hiddenByOne(slit.patches[0].vertices, open, open.all));
}

// An open box (a desk: five faces, no bottom) standing on the floor z = 0 of a room [0, 4]³: seen from
// outside, its faces hide what its convex hull hides, so they cast one cone over the silhouette. At
// viewpoints on a wall and on the floor, the merged cone leaves the same visible factor as the faces one
// by one (1e-12 relative: the same shadow, clipped along other planes); under the desk (inside the hull)
// the faces go one by one and nothing is seen.
TEST(ShellSilhouette, OpenBoxCastsTheShadowOfItsFaces) {
    SceneBuilder b("desk");
    test::addBox(b, {0, 0, 0}, {4, 4, 4}, 1, test::BoxNormals::Inward, "room");
    test::addBox(b, {1.5, 1.0, 0.0}, {2.5, 3.0, 0.8}, 1, test::BoxNormals::Outward, "desk", test::kBoxZ0);
    const Scene scene = b.build();
    const ClosedSolids solids(scene);
    ASSERT_GE(solids.convexShell(6), 0);
    ASSERT_EQ(solids.groupHoles(solids.convexGroup(6)).size(), 1u);
    auto pairFor = [&](size_t viewer, size_t target, bool merge) {
        return shadowPair(scene, viewer, target, 6, merge ? &solids : nullptr, 1e-12 * 8.0);
    };
    Scratch s;
    unsigned seen = 0;
    // Viewers: the wall x = 0 (patch 0) and the floor (patch 4); targets: the wall x = 4 (1) and y = 4 (3).
    size_t compared = 0;
    for (const auto& [viewer, target] : std::vector<std::pair<size_t, size_t>>{{0, 1}, {4, 1}, {4, 3}, {0, 3}}) {
        const ShadowPair merged = pairFor(viewer, target, true), plain = pairFor(viewer, target, false);
        ASSERT_EQ(merged.groups.size(), 1u) << viewer << " -> " << target;
        ASSERT_TRUE(plain.groups.empty());
        std::vector<AreaSample> points;
        polygonQuadrature(scene.patches[viewer].vertices, scene.patches[viewer].normal, 6, points);
        for (const AreaSample& x : points) {
            const double one = visiblePointFactor(x.point, merged, merged.all, s, seen);
            const double each = visiblePointFactor(x.point, plain, plain.all, s, seen);
            EXPECT_NEAR(one, each, 1e-12 * std::max(each, 1e-3)) << viewer << " -> " << target;
            ++compared;
        }
    }
    EXPECT_EQ(compared, 4u * 36u);
    // Under the desk the floor sees only the desk's inside: nothing of the far wall.
    const ShadowPair under = pairFor(4, 1, true);
    const Vec3 x = Vec3{2.0, 2.0, 0.0} - scene.origin;
    EXPECT_EQ(visiblePointFactor(x, under, under.all, s, seen), 0.0);
}

// The room [0, 4]³ (inward faces, patches 0..5; 4 the floor, 5 the ceiling) with a table leg standing on
// its floor: a square tube over [1.8, 2.2]² up to z = 1, open at both ends, its four sides built face by
// face (patches 6..9); then `extra` plates (lower corner, two edges) of surface "plate".
SceneBuilder legRoom(const char* name, const std::vector<std::array<Vec3, 3>>& extra = {}) {
    SceneBuilder b(name);
    test::addBox(b, {0, 0, 0}, {4, 4, 4}, 1, test::BoxNormals::Inward, "room");
    auto quad = [&](int surface, Vec3 p, Vec3 u, Vec3 v) {
        b.addPatch({b.addVertex(p), b.addVertex(p + u), b.addVertex(p + u + v), b.addVertex(p + v)}, surface);
    };
    const int leg = b.surface("leg");
    const Vec3 lo{1.8, 1.8, 0.0}, X{0.4, 0, 0}, Y{0, 0.4, 0}, Z{0, 0, 1.0};
    quad(leg, lo, Z, Y);      // x = 1.8, facing -x
    quad(leg, lo + X, Y, Z);  // x = 2.2, facing +x
    quad(leg, lo, X, Z);      // y = 1.8, facing -y
    quad(leg, lo + Y, Z, X);  // y = 2.2, facing +y
    if (!extra.empty()) {
        const int plate = b.surface("plate");
        for (const auto& [p, u, v] : extra) quad(plate, p, u, v);
    }
    return b;
}

// A table leg: a square tube standing on the floor, open at both ends. Between two walls (their
// bottom edges away from the tube's foot) no segment can pass through both holes, so its faces cast one
// cone, with the same visible factors as one by one. From the ceiling to the floor under it a segment
// can (down the tube): there the faces go one by one and the floor under the tube is seen.
TEST(ShellSilhouette, TubeMergesOnlyWhereNoSegmentPassesThroughIt) {
    const Scene scene = legRoom("leg").build();
    const ClosedSolids solids(scene);
    ASSERT_GE(solids.convexGroup(6), 0);
    ASSERT_EQ(solids.groupHoles(solids.convexGroup(6)).size(), 2u);
    EXPECT_LT(solids.convexShell(6), 0);  // seen through: no convex blocker
    auto pairFor = [&](size_t viewer, size_t target, bool merge) {
        return shadowPair(scene, viewer, target, 6, merge ? &solids : nullptr, 1e-12 * 8.0);
    };
    Scratch s;
    unsigned seen = 0;
    const ShadowPair merged = pairFor(0, 1, true), plain = pairFor(0, 1, false);
    ASSERT_EQ(merged.groups.size(), 1u);
    std::vector<AreaSample> points;
    polygonQuadrature(scene.patches[0].vertices, scene.patches[0].normal, 6, points);
    for (const AreaSample& x : points) {
        const double each = visiblePointFactor(x.point, plain, plain.all, s, seen);
        EXPECT_NEAR(visiblePointFactor(x.point, merged, merged.all, s, seen), each, 1e-12 * std::max(each, 1e-3));
    }
    // Ceiling (5) to floor (4): the floor under the tube is open to the ceiling above it.
    const ShadowPair down = pairFor(5, 4, true);
    EXPECT_TRUE(down.groups.empty());
    const Vec3 above = Vec3{2.0, 2.0, 4.0} - scene.origin;
    EXPECT_GT(visiblePointFactor(above, down, down.all, s, seen), 0.0);
}

// The same tube with a plate on top (a table top over its leg): the top hole is covered, so a segment
// through the tube meets the plate unless it ends on it. From the wall to the floor (the bottom hole
// open: the floor is the target) and from the ceiling to the floor, the tube now merges, and the merged
// cone leaves the same visible factor as the faces one by one, the plate a blocker in both (1e-12
// relative: the same shadow, clipped along other planes).
TEST(ShellSilhouette, TubeUnderACoverMerges) {
    // The plate over the tube (patch 10), facing up.
    const Scene scene = legRoom("table leg", {{Vec3{1.6, 1.6, 1.0}, Vec3{0.8, 0, 0}, Vec3{0, 0.8, 0}}}).build();
    const ClosedSolids solids(scene);
    const int g = solids.convexGroup(6);
    ASSERT_GE(g, 0);
    ASSERT_EQ(solids.groupHoles(g).size(), 2u);
    std::vector<int> covers;
    for (const ClosedSolids::Hole& h : solids.groupHoles(g)) covers.push_back(h.cover);
    std::sort(covers.begin(), covers.end());
    EXPECT_EQ(covers, (std::vector<int>{4, 10}));  // the floor under it, the plate over it
    Scratch s;
    unsigned seen = 0;
    for (const auto& [viewer, target] : std::vector<std::pair<size_t, size_t>>{{0, 4}, {5, 4}}) {
        const ShadowPair merged = shadowPair(scene, viewer, target, 6, &solids, 1e-12 * 8.0);
        const ShadowPair plain = shadowPair(scene, viewer, target, 6, nullptr, 1e-12 * 8.0);
        ASSERT_EQ(merged.groups.size(), 1u) << viewer << " -> " << target;
        std::vector<AreaSample> points;
        polygonQuadrature(scene.patches[viewer].vertices, scene.patches[viewer].normal, 6, points);
        for (const AreaSample& x : points) {
            const double each = visiblePointFactor(x.point, plain, plain.all, s, seen);
            EXPECT_NEAR(visiblePointFactor(x.point, merged, merged.all, s, seen), each, 1e-12 * std::max(each, 1e-3));
        }
    }
}

// A room with a window on one wall (a subsurface) and a floating block: the pairs' store holds the wall's whole
// polygon, so its rows counted the window twice (1 + the window's share) and the row repair recomputed
// pairs that could not bring them down. Judged as written, the rows are within the tolerance with no
// pair recomputed for it, and the written matrix closes.
TEST(AdaptiveRowRepair, JudgesRowsWithSubsurfacesSeparated) {
    SceneBuilder b("room with a window");
    test::addBox(b, {0, 0, 0}, {1, 1, 1}, 1, test::BoxNormals::Inward, "room");
    test::addBox(b, {0.3, 0.3, 0.2}, {0.7, 0.7, 0.6}, 1, test::BoxNormals::Outward, "block");
    // The window on the wall x = 0 (facing +x, the room's first patch), counter-clockwise about +x.
    const int w = b.surface("window");
    b.addPatch({b.addVertex({0, 0.2, 0.3}), b.addVertex({0, 0.8, 0.3}), b.addVertex({0, 0.8, 0.7}),
                b.addVertex({0, 0.2, 0.7})},
               w);
    b.setBase(b.patchCount() - 1, 0);
    const Scene scene = b.build();
    ASSERT_EQ(scene.coincidence.subsurfaces, 1u);
    AdaptiveOptions options;
    options.tolerance = 1e-4;
    AdaptiveResult r = computeAdaptiveMatrix(scene, options);
    EXPECT_EQ(r.stats.repairedPairs, 0u);
    applySceneMeaning(r.f, scene, BaseColumns::Whole);
    // Every row of the closed room (the block floats: each of its faces' rows closes too) within the
    // tolerance of 1: 1e-4, the row repair's own aim.
    const std::vector<double> area = separatedAreas(scene);
    for (size_t i = 0; i < r.f.n; ++i) {
        if (!(area[i] > 0.0)) continue;
        double sum = 0.0;
        for (size_t j = 0; j < r.f.n; ++j) sum += r.f(i, j);
        EXPECT_NEAR(sum, 1.0, 1e-4) << "row " << i;
    }
}

}  // namespace
}  // namespace ff
