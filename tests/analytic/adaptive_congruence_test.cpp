// Congruent obstructed pairs (analytic/adaptive_congruence.cpp): a pair whose patches and blockers are
// a rigid motion or a mirror image of an earlier pair's takes that pair's value; one whose blockers
// only share the invariants the pairs are binned by (counts, areas, distances) is integrated itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "analytic/adaptive.h"
#include "core/builtin_scenes.h"
#include "core/scene.h"
#include "support/boxes.h"

namespace ff {
namespace {

// Rotation of p by `angle` about the line through `origin` along unit `axis` (Rodrigues).
Vec3 rotated(const Vec3& p, const Vec3& origin, const Vec3& axis, double angle) {
    const Vec3 v = p - origin;
    return origin + v * std::cos(angle) + cross(axis, v) * std::sin(angle) +
           axis * dot(axis, v) * (1.0 - std::cos(angle));
}

// Three copies of one pair: a floor square and a ceiling square offset from it along x, a small plate
// between them (an obstruction). Copy 1 at x + 10 with its plate turned 90° about the line through
// the squares' centroids (the plate keeps its area and its distances to both centroids, so the copies
// share every invariant they are binned by, but it casts another shadow); copy 2 the mirror image of
// the first in the plane x = 25 (its vertex order reversed, so the normals face as the first's do).
// Patches 3k, 3k + 1, 3k + 2: copy k's floor, ceiling and plate.
Scene threeCopies() {
    SceneBuilder b("test:congruent-copies");
    const int floor = b.surface("floor"), ceiling = b.surface("ceiling"), plate = b.surface("plate");
    const std::vector<Vec3> a{{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};  // normal +z
    const std::vector<Vec3> c{{0, -0.5, 1}, {0, 0.5, 1}, {1, 0.5, 1}, {1, -0.5, 1}};            // normal -z
    const std::vector<Vec3> p{{0.05, 0, 0.5}, {0.35, 0, 0.5}, {0.35, 0.3, 0.5}, {0.05, 0.3, 0.5}};
    const Vec3 ca{0, 0, 0}, cc{0.5, 0, 1};
    const Vec3 axis = normalize(cc - ca);
    auto add = [&](const std::vector<Vec3>& poly, int surface, bool obstruction, auto&& map, bool reverse) {
        std::vector<int> ids;
        for (const Vec3& v : poly) ids.push_back(b.addVertex(map(v)));
        if (reverse) std::reverse(ids.begin(), ids.end());
        b.addPatch(ids, surface, 0, obstruction);
    };
    auto same = [](const Vec3& v) { return v; };
    add(a, floor, false, same, false);
    add(c, ceiling, false, same, false);
    add(p, plate, true, same, false);
    auto shift = [](const Vec3& v) { return v + Vec3(10, 0, 0); };
    add(a, floor, false, shift, false);
    add(c, ceiling, false, shift, false);
    add(
        p, plate, true, [&](const Vec3& v) { return shift(rotated(v, ca, axis, 0.5 * std::acos(-1.0))); }, false);
    auto mirror = [](const Vec3& v) { return Vec3(50.0 - v.x, v.y, v.z); };
    add(a, floor, false, mirror, true);
    add(c, ceiling, false, mirror, true);
    add(p, plate, true, mirror, true);
    return b.build();
}

AdaptiveResult elementTest(const Scene& s, double t, bool congruent) {
    AdaptiveOptions o;
    o.tolerance = t;
    o.obstructedTest = ObstructedTest::Element;  // no row repair: each pair as first computed
    o.congruentPairs = congruent;
    return computeAdaptiveMatrix(s, o);
}

TEST(CongruentPairs, MirrorImageTakesTheValueAndLookAlikeIsIntegrated) {
    const Scene s = threeCopies();
    const double t = 1e-4;
    const AdaptiveResult on = elementTest(s, t, true), off = elementTest(s, t, false);
    // The copies' pairs are obstructed, and the plates make a difference: copy 1's entry is another
    // number (a false match would hand it copy 0's, 10 T and more away).
    ASSERT_GT(off.stats.obstructedPairs, 0u);
    ASSERT_GT(std::abs(off.f(3, 4) - off.f(0, 1)), 10 * t);
    // The mirror image is the same problem: integrated, it agrees within the tolerance both ways.
    EXPECT_NEAR(off.f(6, 7), off.f(0, 1), 2 * t);
    EXPECT_GE(on.stats.congruentPairs, 1u);
    EXPECT_EQ(on.f(6, 7), on.f(0, 1));
    EXPECT_EQ(on.f(7, 6), on.f(1, 0));
    // Copy 0 is the representative and copy 1 matches nothing: both as integrated without the classes.
    EXPECT_EQ(on.f(0, 1), off.f(0, 1));
    EXPECT_EQ(on.f(3, 4), off.f(3, 4));
    EXPECT_EQ(on.f(4, 3), off.f(4, 3));
    EXPECT_LT(on.stats.shadowEvaluations, off.stats.shadowEvaluations);
}

// The room with a centred block has the cube's 48 symmetries: most obstructed pairs take another's
// value, and every entry stays within T of the classes-off result's own error band (both within T of
// exact: 2 T apart at most), rows and reciprocity as before.
TEST(CongruentPairs, SymmetricRoomWithABlock) {
    const Scene s = test::roomWithBlock(3, 0.3);
    const double t = 1e-4;
    const AdaptiveResult on = elementTest(s, t, true), off = elementTest(s, t, false);
    EXPECT_GT(on.stats.congruentPairs, on.stats.obstructedPairs / 2);
    EXPECT_LT(on.stats.shadowEvaluations, off.stats.shadowEvaluations / 4);
    const size_t n = s.patches.size();
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j) {
            ASSERT_NEAR(on.f(i, j), off.f(i, j), 2 * t) << i << " -> " << j;
            ASSERT_NEAR(s.patches[i].area * on.f(i, j), s.patches[j].area * on.f(j, i), 1e-15);
        }
}

// Unobstructed pairs that take the closed form are classed the same way (without blockers): in the
// meshed cube room most near pairs are a translate, rotation or mirror image of another, and the
// copies agree with their own closed forms to its rounding (the closed form is exact to ~1e-14 here).
TEST(CongruentPairs, ClosedFormsOfCongruentPairs) {
    const Scene s = makeBuiltinScene("builtin:cube?n=4");
    const double t = 1e-4;
    const AdaptiveResult on = elementTest(s, t, true), off = elementTest(s, t, false);
    EXPECT_EQ(off.stats.congruentClosedForms, 0u);
    EXPECT_GT(on.stats.congruentClosedForms, 10 * on.stats.exactPairs);
    EXPECT_EQ(on.stats.exactPairs + on.stats.congruentClosedForms, off.stats.exactPairs);
    for (size_t k = 0; k < on.f.values.size(); ++k)
        ASSERT_NEAR(on.f.values[k], off.f.values[k], 1e-14) << "entry " << k;
}

// From 4,096 obstructed pairs the signatures and the bins' comparisons run over threads: the classes,
// and so every bit of the result, stay those of one thread (the 8×8 room with a block: 14,064
// obstructed pairs, all but a few hundred in classes with another).
TEST(CongruentPairs, ClassesOverThreadsAreThoseOfOne) {
    const Scene s = test::roomWithBlock(8, 0.3);
    AdaptiveOptions o;
    o.tolerance = 1e-4;
    o.obstructedTest = ObstructedTest::Element;
    o.threads = 1;
    const AdaptiveResult one = computeAdaptiveMatrix(s, o);
    o.threads = 2;
    const AdaptiveResult two = computeAdaptiveMatrix(s, o);
    ASSERT_GE(one.stats.obstructedPairs, 4096u);
    EXPECT_GT(one.stats.congruentPairs, one.stats.obstructedPairs * 9 / 10);
    EXPECT_EQ(one.stats.congruentPairs, two.stats.congruentPairs);
    EXPECT_EQ(one.f.values, two.f.values);
}

}  // namespace
}  // namespace ff
