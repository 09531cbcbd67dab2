// core/polygon.h, core/quadrature.h, core/receivers.h and core/matrix.h on shapes whose answers are
// known in closed form (areas, centroids, moments, row sums), each tested on its own.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "core/builtin_scenes.h"
#include "core/error.h"
#include "core/matrix.h"
#include "core/polygon.h"
#include "core/quadrature.h"
#include "core/receivers.h"

namespace ff {
namespace {

const std::vector<Vec3> kSquare{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};  // 2×1, facing +z
// An L: [0,2]² minus [1,2]², area 3, centroid (5/6, 5/6).
const std::vector<Vec3> kL{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
const Vec3 kUp{0, 0, 1};

TEST(Polygon, AreaVectorAndCentroid) {
    EXPECT_EQ(areaVector(kSquare), Vec3(0, 0, 2));
    EXPECT_EQ(areaVector(kL), Vec3(0, 0, 3));
    const Vec3 c = polygonCentroid(kL);
    EXPECT_NEAR(c.x, 5.0 / 6.0, 1e-15);
    EXPECT_NEAR(c.y, 5.0 / 6.0, 1e-15);
    // Far from the origin the centroid keeps its digits (computed relative to the first vertex).
    std::vector<Vec3> far = kL;
    for (Vec3& v : far) v += Vec3{1e6, 1e6, 1e6};
    EXPECT_NEAR(polygonCentroid(far).x - 1e6, 5.0 / 6.0, 1e-9);
}

TEST(Polygon, TriangulationCoversAConcavePolygon) {
    const auto triangles = triangulatePolygon(kL, kUp);
    ASSERT_EQ(triangles.size(), kL.size() - 2);
    double area = 0.0;
    for (const auto& t : triangles) {
        const Vec3 a = cross(kL[size_t(t[1])] - kL[size_t(t[0])], kL[size_t(t[2])] - kL[size_t(t[0])]);
        EXPECT_GT(dot(a, kUp), 0.0);  // counter-clockwise about the normal: no folded ear
        area += 0.5 * dot(a, kUp);
    }
    EXPECT_NEAR(area, 3.0, 1e-15);
}

TEST(Polygon, ClipToHalfSpaceKeepsThePartInFront) {
    // x >= 0.5 of the 2×1 rectangle: 1.5×1.
    const auto kept = clipToHalfSpace(kSquare, {0.5, 0, 0}, {1, 0, 0});
    EXPECT_NEAR(length(areaVector(kept)), 1.5, 1e-15);
    EXPECT_TRUE(clipToHalfSpace(kSquare, {3, 0, 0}, {1, 0, 0}).empty());
    EXPECT_NEAR(length(areaVector(clipToHalfSpace(kSquare, {-1, 0, 0}, {1, 0, 0}))), 2.0, 1e-15);
}

TEST(Polygon, Distances) {
    EXPECT_DOUBLE_EQ(pointPolygonDistance({1, 0.5, 3}, kSquare, kUp), 3.0);     // above the inside
    EXPECT_DOUBLE_EQ(pointPolygonDistance({5, 0.5, 0}, kSquare, kUp), 3.0);     // beside an edge
    EXPECT_DOUBLE_EQ(pointPolygonDistance({1.5, 1.5, 0}, kL, kUp), 0.5);        // in the L's notch
    EXPECT_DOUBLE_EQ(pointSegmentDistance({0, 1, 0}, {-1, 0, 0}, {1, 0, 0}), 1.0);
    EXPECT_DOUBLE_EQ(segmentSegmentDistance({0, 0, 0}, {1, 0, 0}, {0.5, -1, 2}, {0.5, 1, 2}), 2.0);
}

// The 2-D hull keeps the corners of a square, counter-clockwise, and leaves out a point inside it and
// one on an edge; the third coordinate (an index) rides along with its point. Empty in, empty out.
TEST(Polygon, ConvexHull2DKeepsTheCornersWithTheirTags) {
    std::vector<std::array<double, 3>> pts{{0, 0, 0}, {1, 0, 1}, {0.5, 0.5, 2}, {1, 1, 3}, {0.5, 0, 4}, {0, 1, 5}};
    std::vector<std::array<double, 3>> hull;
    convexHull2D(pts, hull);
    ASSERT_EQ(hull.size(), 4u);
    const std::vector<std::array<double, 3>> expected{{0, 0, 0}, {1, 0, 1}, {1, 1, 3}, {0, 1, 5}};
    EXPECT_EQ(hull, expected);
    std::vector<std::array<double, 2>> none, empty{{9, 9}};
    convexHull2D(none, empty);
    EXPECT_TRUE(empty.empty());
}

TEST(Quadrature, GaussRulesIntegratePolynomialsExactly) {
    for (int n : {1, 2, 5, 16}) {
        const GaussRule& g = gaussLegendre(n);
        double sum = 0.0, moment = 0.0;
        for (size_t k = 0; k < g.nodes.size(); ++k) {
            sum += g.weights[k];
            moment += g.weights[k] * std::pow(g.nodes[k], 2 * n - 2);  // degree 2n-2 <= 2n-1
        }
        EXPECT_NEAR(sum, 2.0, 1e-14) << n;
        EXPECT_NEAR(moment, 2.0 / double(2 * n - 1), 1e-14) << n;
    }
}

TEST(Quadrature, PolygonRulesGiveAreaAndMoments) {
    // ∫ x over the L = area × centroid = 3 · 5/6; ∫ x y = 1/4 + 3/4 + 3/4 = 7/4 (the three unit squares).
    for (int order : {2, 4}) {
        EXPECT_NEAR(integrateOverPolygon(kL, kUp, order, [](const Vec3&) { return 1.0; }), 3.0, 1e-14);
        EXPECT_NEAR(integrateOverPolygon(kL, kUp, order, [](const Vec3& p) { return p.x; }), 2.5, 1e-14);
        EXPECT_NEAR(integrateOverPolygon(kL, kUp, order, [](const Vec3& p) { return p.x * p.y; }), 1.75, 1e-14);
    }
    EXPECT_TRUE(isConvexQuad(kSquare, kUp));
    EXPECT_FALSE(isConvexQuad(kL, kUp));
    std::vector<AreaSample> mid;
    polygonMidpointSamples(kL, kUp, 3, mid);
    EXPECT_EQ(mid.size(), (kL.size() - 2) * 9);
    double area = 0.0;
    for (const AreaSample& s : mid) {
        EXPECT_GT(s.weight, 0.0);
        EXPECT_LT(pointPolygonDistance(s.point, kL, kUp), 1e-15);  // every point inside the L
        area += s.weight;
    }
    EXPECT_NEAR(area, 3.0, 1e-14);
}

TEST(Receivers, RulesAndTheirWeights) {
    const Scene cube = makeBuiltinScene("builtin:cube?n=2");
    for (const char* rule : {"centroid", "gauss:3", "vertices"}) {
        const std::vector<Receiver> receivers = makeReceivers(cube, parseReceiverRule(rule));
        std::vector<double> weight(cube.patches.size(), 0.0);
        for (const Receiver& r : receivers) {
            EXPECT_NEAR(length(r.normal), 1.0, 1e-15);
            for (const auto& [patch, w] : r.uses) weight[size_t(patch)] += w;
        }
        for (size_t i = 0; i < cube.patches.size(); ++i)
            EXPECT_NEAR(weight[i], cube.patches[i].area, 1e-15) << rule << " patch " << i;
    }
    EXPECT_EQ(makeReceivers(cube, parseReceiverRule("gauss:3")).size(), 24u * 9u);
    // Vertices of coplanar patches are shared: a 2×2 face has 9, of which the 4 corners and 4 edge
    // midpoints lie on other faces too but serve only patches with this face's normal.
    EXPECT_EQ(makeReceivers(cube, parseReceiverRule("vertices")).size(), 6u * 9u);
    EXPECT_EQ(parseReceiverRule("gauss:4").describe(), "gauss:4");
    EXPECT_THROW(parseReceiverRule("gauss:0"), InputError);
    EXPECT_THROW(parseReceiverRule("corners"), InputError);
    EXPECT_EQ(parseIndexList("3,0,1-2,2", "--list"), (std::vector<size_t>{0, 1, 2, 3}));
    EXPECT_THROW(parseIndexList("2-", "--list"), InputError);
}

// Large storage (LargeAllocator): from 256 KiB its own 2 MiB-aligned mapping, zeroed by assign, kept
// through growth, copies and moves; small storage from operator new.
TEST(Matrix, LargeStorageIsHugePageAlignedAndBehavesAsAVector) {
    Matrix big(300);  // 720,000 bytes
    ASSERT_EQ(big.values.size(), 90000u);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(big.values.data()) % (uintptr_t(2) << 20), 0u);
    double sum = 0.0;
    for (double v : big.values) sum += std::abs(v);
    EXPECT_EQ(sum, 0.0);
    big(299, 299) = 7.0;
    Matrix copy = big;
    EXPECT_EQ(copy(299, 299), 7.0);
    EXPECT_NE(copy.values.data(), big.values.data());
    const double* before = big.values.data();
    Matrix moved = std::move(big);
    EXPECT_EQ(moved.values.data(), before);
    LargeVector<float> grown;
    for (int k = 0; k < 200000; ++k) grown.push_back(float(k));  // through small and large capacities
    EXPECT_EQ(grown[123456], 123456.0f);
    Matrix small(4);
    EXPECT_EQ(small.values.size(), 16u);
    EXPECT_EQ(small(3, 3), 0.0);
}

TEST(Matrix, StatsGroupsAndSparseAgree) {
    // Two patches of areas 1 and 2 exchanging reciprocally, and a third with an empty row.
    Matrix f(3);
    f(0, 1) = 0.4;
    f(1, 0) = 0.2;
    f(0, 2) = 0.1;
    f(2, 0) = 0.05;
    const std::vector<double> areas{1, 2, 2};
    const MatrixStats s = matrixStats(f, areas);
    EXPECT_DOUBLE_EQ(s.maxRowSum, 0.5);
    EXPECT_DOUBLE_EQ(s.minRowSum, 0.05);
    EXPECT_DOUBLE_EQ(s.reciprocityError, 0.0);
    EXPECT_EQ(s.nonzeros, 4u);
    SparseMatrix sp;
    sp.n = 3;
    for (size_t i = 0; i < 3; ++i) {
        for (size_t j = 0; j < 3; ++j)
            if (f(i, j) != 0.0) {
                sp.column.push_back(uint32_t(j));
                sp.value.push_back(f(i, j));
            }
        sp.rowStart.push_back(sp.value.size());
    }
    EXPECT_EQ(toDense(sp).values, f.values);
    EXPECT_EQ(sp.at(0, 2), 0.1);
    EXPECT_EQ(sp.at(1, 1), 0.0);
    const MatrixStats t = matrixStats(sp, areas);
    EXPECT_EQ(t.maxRowSum, s.maxRowSum);
    EXPECT_EQ(t.nonzeros, s.nonzeros);
    // Patches 1 and 2 as one group: its row is the area-weighted mean (2·0.2 + 2·0.05)/4 to group 0.
    const std::vector<int> group{0, 1, 1};
    const Matrix g = groupMatrix(f, areas, group, 2);
    EXPECT_DOUBLE_EQ(g(1, 0), 0.125);
    EXPECT_DOUBLE_EQ(g(0, 1), 0.5);
    EXPECT_EQ(groupMatrix(sp, areas, group, 2).values, g.values);
}

}  // namespace
}  // namespace ff
