// Coincident geometry (core/coincidence.h): what is found when a scene is built, and subsurface
// separation against the same geometry split by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/coincidence.h"
#include "core/scene.h"

namespace ff {
namespace {

using Quad = std::array<Vec3, 4>;

// An axis-aligned rectangle [x0,x1]×[y0,y1] in the plane z, facing +z (up) or -z.
Quad rect(double x0, double y0, double x1, double y1, double z, bool up) {
    Quad q{Vec3{x0, y0, z}, Vec3{x1, y0, z}, Vec3{x1, y1, z}, Vec3{x0, y1, z}};
    if (!up) std::reverse(q.begin(), q.end());
    return q;
}

Scene build(const std::vector<Quad>& quads) {
    SceneBuilder b("test");
    const int s = b.surface("s");
    for (const Quad& q : quads) {
        std::vector<int> ids;
        for (const Vec3& v : q) ids.push_back(b.addVertex(v));
        b.addPatch(ids, s);
    }
    return b.build();
}

Matrix exact(const Scene& scene) {
    PairOptions o;
    o.method = PairMethod::Exact;
    o.threads = 1;
    return computePairMatrix(scene, o);
}

TEST(Coincidence, PlateGivenByBothFacesIsOneTwinPair) {
    const Scene s = build({rect(0, 0, 1, 1, 0.5, true), rect(0, 0, 1, 1, 0.5, false), rect(0, 0, 1, 1, 1, false)});
    EXPECT_EQ(s.coincidence.twinPairs, 1u);
    EXPECT_EQ(s.coincidence.subsurfaces, 0u);
    EXPECT_EQ(s.patches[0].twins, std::vector<int>{1});
    EXPECT_EQ(s.patches[1].twins, std::vector<int>{0});
    EXPECT_TRUE(s.patches[2].twins.empty());
}

TEST(Coincidence, TwinsTessellatedDifferentlyPairEveryOverlappingPiece) {
    // The unit square facing up in 2×2 pieces, facing down in 3×3: each half-square piece overlaps 4
    // of the thirds, so 16 pairs; pieces that only share an edge do not pair.
    std::vector<Quad> q;
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) q.push_back(rect(a / 2.0, b / 2.0, (a + 1) / 2.0, (b + 1) / 2.0, 0, true));
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) q.push_back(rect(a / 3.0, b / 3.0, (a + 1) / 3.0, (b + 1) / 3.0, 0, false));
    const Scene s = build(q);
    EXPECT_EQ(s.coincidence.twinPairs, 16u);
    EXPECT_EQ(s.patches[4].twins, std::vector<int>{0});  // the corner third lies in one half only
    EXPECT_EQ(s.patches[8].twins.size(), 4u);            // the centre third overlaps all four halves
}

TEST(Coincidence, PlatesFacingEachOtherAcrossAThinGapAreNotTwins) {
    // 1e-6 apart on a unit plate: ten times kCoincidentPlaneTolerance of the diameter (1.4e-7).
    const Scene s = build({rect(0, 0, 1, 1, 0, true), rect(0, 0, 1, 1, 1e-6, false)});
    EXPECT_EQ(s.coincidence.twinPairs, 0u);
    const Scene t = build({rect(0, 0, 1, 1, 0, true), rect(0, 0, 1, 1, 1e-9, false)});
    EXPECT_EQ(t.coincidence.twinPairs, 1u);  // within rounding of one plane: one sheet
}

TEST(Coincidence, SharedEdgesAndCornersAreNoOverlap) {
    const Scene s = build({rect(0, 0, 1, 1, 0, true), rect(1, 0, 2, 1, 0, true), rect(1, 1, 2, 2, 0, false)});
    EXPECT_FALSE(s.coincidence.any());
    EXPECT_TRUE(s.warnings.empty());
}

TEST(Coincidence, WindowInDoorInWallAreNestedSubsurfaces) {
    const Scene s = build({rect(0, 0, 4, 2, 0, true), rect(1, 0, 2, 1.5, 0, true), rect(1.25, 0.5, 1.75, 1, 0, true)});
    EXPECT_EQ(s.coincidence.subsurfaces, 2u);
    EXPECT_EQ(s.patches[0].base, -1);
    EXPECT_EQ(s.patches[1].base, 0);
    EXPECT_EQ(s.patches[2].base, 1);  // the smallest patch that contains it
    EXPECT_EQ(s.patches[0].subsurfaces, std::vector<int>{1});
    EXPECT_EQ(s.patches[2].layer, 2);
    const std::vector<double> net = separatedAreas(s);
    EXPECT_NEAR(net[0], 8.0 - 1.5, 1e-15);
    EXPECT_NEAR(net[1], 1.5 - 0.25, 1e-15);
    EXPECT_NEAR(net[2], 0.25, 1e-15);
}

TEST(Coincidence, SameFacingPartialOverlapAndDuplicatesAreReported) {
    const Scene s = build({rect(0, 0, 2, 1, 0, true), rect(1, 0, 3, 1, 0, true)});
    EXPECT_EQ(s.coincidence.partialOverlaps, 1u);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("overlap in one plane facing the same way, neither inside the other (overlap 0.5"),
              std::string::npos)
        << s.warnings[0];
    const Scene d = build({rect(0, 0, 1, 1, 0, true), rect(0, 0, 1, 1, 0, true)});
    EXPECT_EQ(d.coincidence.duplicates, 1u);
    EXPECT_EQ(d.patches[1].base, 0);
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_NE(d.warnings[0].find("patch 1 (surface s) repeats patch 0 (surface s)"), std::string::npos) << d.warnings[0];
    EXPECT_EQ(separatedAreas(d)[0], 0.0);
}

TEST(Coincidence, OverlapAreaOfConcaveAndFlippedPolygons) {
    SceneBuilder b("test");
    const int s = b.surface("s");
    // An L (the square [0,2]² minus [1,2]²), and the square [0.5,1.5]² facing the other way:
    // overlap = 1 − 0.25 = 0.75.
    const std::vector<Vec3> l{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    std::vector<int> ids;
    for (const Vec3& v : l) ids.push_back(b.addVertex(v));
    b.addPatch(ids, s);
    ids.clear();
    for (const Vec3& v : rect(0.5, 0.5, 1.5, 1.5, 0, false)) ids.push_back(b.addVertex(v));
    b.addPatch(ids, s);
    const Scene scene = b.build();
    EXPECT_NEAR(coplanarOverlapArea(scene.patches[0], scene.patches[1]), 0.75, 1e-14);
    EXPECT_NEAR(coplanarOverlapArea(scene.patches[1], scene.patches[0]), 0.75, 1e-14);
    EXPECT_TRUE(pointInPatch(scene.patches[0], Vec3{0.5, 1.5, 0} - scene.origin));
    EXPECT_FALSE(pointInPatch(scene.patches[0], Vec3{1.5, 1.5, 0} - scene.origin));
}

// A wall [0,2]×[0,1] facing up with a window [0.5,1]×[0.25,0.75] on it, a ceiling above; separation
// must give the wall's net part exactly what the same scene gives with the net part cut by hand into
// four rectangles (combined per surface by area).
TEST(Coincidence, SeparationEqualsTheNetPartCutByHand) {
    const Quad ceiling = rect(-0.5, -0.5, 2.5, 1.5, 1, false), wall = rect(0, 0, 2, 1, 0, true),
               window = rect(0.5, 0.25, 1, 0.75, 0, true);
    const Scene s = build({wall, window, ceiling});
    ASSERT_EQ(s.coincidence.subsurfaces, 1u);
    Matrix f = exact(s);
    separateSubsurfaces(f, s, BaseColumns::Whole);

    const std::vector<Quad> net{rect(0, 0, 0.5, 1, 0, true), rect(1, 0, 2, 1, 0, true), rect(0.5, 0, 1, 0.25, 0, true),
                                rect(0.5, 0.75, 1, 1, 0, true)};
    std::vector<Quad> cut = net;
    cut.push_back(window);
    cut.push_back(ceiling);
    const Scene c = build(cut);
    const Matrix g = exact(c);
    double netArea = 0.0, toCeiling = 0.0, fromCeiling = 0.0;
    for (size_t k = 0; k < 4; ++k) {
        netArea += c.patches[k].area;
        toCeiling += c.patches[k].area * g(k, 5);
        fromCeiling += g(5, k);
    }
    // Both are exact closed forms summed in another order: 1e-14 of factors of order 0.5.
    EXPECT_NEAR(f(0, 2), toCeiling / netArea, 1e-14);
    EXPECT_NEAR(f(2, 0), fromCeiling, 1e-14);
    EXPECT_NEAR(f(2, 1), g(5, 4), 1e-15);
    EXPECT_NEAR(f(1, 2), g(4, 5), 1e-15);
    EXPECT_EQ(f(0, 1), 0.0);  // coplanar
    // Reciprocity with the net area.
    EXPECT_NEAR(separatedAreas(s)[0] * f(0, 2), s.patches[2].area * f(2, 0), 1e-14);

    // The same from the nonzeros, and from net columns (what the raster and the rays count).
    const Matrix whole = exact(s);
    SparseMatrix sparse = toSparse(whole);
    separateSubsurfaces(sparse, s, BaseColumns::Whole);
    const Matrix dense = toDense(sparse);
    for (size_t i = 0; i < f.n; ++i)
        for (size_t j = 0; j < f.n; ++j) EXPECT_NEAR(dense(i, j), f(i, j), 1e-15) << i << "," << j;
    Matrix netColumns = exact(s);
    netColumns(2, 0) -= netColumns(2, 1);
    separateSubsurfaces(netColumns, s, BaseColumns::Net);
    for (size_t i = 0; i < f.n; ++i)
        for (size_t j = 0; j < f.n; ++j) EXPECT_NEAR(netColumns(i, j), f(i, j), 1e-15) << i << "," << j;
}

TEST(Coincidence, ObstructionOnlyPatchesLoseTheirRowsAndColumns) {
    SceneBuilder b("test");
    const int s = b.surface("s");
    const std::vector<Quad> quads{rect(0, 0, 1, 1, 0, true), rect(0, 0, 1, 1, 1, false)};
    for (size_t k = 0; k < quads.size(); ++k) {
        std::vector<int> ids;
        for (const Vec3& v : quads[k]) ids.push_back(b.addVertex(v));
        b.addPatch(ids, s, 0, k == 1);
    }
    const Scene scene = b.build();
    Matrix f(2);
    f(0, 1) = f(1, 0) = 0.2;
    applySceneMeaning(f, scene, BaseColumns::Net);
    EXPECT_EQ(f(0, 1), 0.0);
    EXPECT_EQ(f(1, 0), 0.0);
}

}  // namespace
}  // namespace ff
