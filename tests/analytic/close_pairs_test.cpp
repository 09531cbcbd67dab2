// Touching and nearly touching pairs (analytic/pair_matrix.h closePairs) and the warnings contour and
// quadrature carry for them; polygonDistance underneath.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/builtin_scenes.h"
#include "core/polygon.h"
#include "io/obj_reader.h"

namespace ff {
namespace {

using Poly = std::vector<Vec3>;

TEST(PolygonDistance, TouchingCrossingParallelAndSkew) {
    const Poly floor = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const Vec3 up{0, 0, 1};
    const Poly wall = {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}};  // shares the edge y = 0
    EXPECT_EQ(polygonDistance(floor, up, wall, {0, 1, 0}), 0.0);
    const Poly lifted = {{0, 0, 0.25}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0.25}};
    EXPECT_DOUBLE_EQ(polygonDistance(floor, up, lifted, {0, 1, 0}), 0.25);
    const Poly through = {{0.5, -1, -1}, {0.5, 2, -1}, {0.5, 2, 1}, {0.5, -1, 1}};  // crosses the floor
    EXPECT_EQ(polygonDistance(floor, up, through, {-1, 0, 0}), 0.0);
    const Poly above = {{0.2, 0.2, 3}, {0.2, 0.8, 3}, {0.8, 0.8, 3}, {0.8, 0.2, 3}};
    EXPECT_DOUBLE_EQ(polygonDistance(floor, up, above, -up), 3.0);
    // A parallelogram in x = 2 whose lowest edge (z = 1) runs beside the floor: √2 from its edge x = 1.
    const Poly skew = {{2, -0.5, 1}, {2, 0.5, 2}, {2, 1.5, 2}, {2, 0.5, 1}};
    EXPECT_NEAR(polygonDistance(floor, up, skew, glm::normalize(cross(skew[1] - skew[0], skew[2] - skew[1]))),
                std::sqrt(2.0), 1e-15);
    EXPECT_DOUBLE_EQ(segmentSegmentDistance({0, 0, 0}, {2, 0, 0}, {1, -1, 1}, {1, 1, 1}), 1.0);
}

// Touching pairs counted independently: pairs of facing patches that share a vertex id.
size_t sharingAVertex(const Scene& s) {
    size_t n = 0;
    for (size_t i = 0; i < s.patches.size(); ++i)
        for (size_t j = i + 1; j < s.patches.size(); ++j) {
            const auto& a = s.patches[i].vertexIds;
            const auto& b = s.patches[j].vertexIds;
            const bool shared = std::any_of(a.begin(), a.end(), [&](int v) { return std::find(b.begin(), b.end(), v) != b.end(); });
            n += shared && std::abs(dot(s.patches[i].normal, s.patches[j].normal)) < 1.0 - 1e-12;
        }
    return n;
}

TEST(ClosePairs, CountsTouchingAndNearPairs) {
    for (const char* spec : {"builtin:cube?n=2", "builtin:cube?n=3", "builtin:hinge?angle=60"}) {
        const Scene s = makeBuiltinScene(spec);
        EXPECT_EQ(closePairs(s, 16).touching, sharingAVertex(s)) << spec;
    }
    const ClosePairs cube = closePairs(makeBuiltinScene("builtin:cube?n=2"), 16);
    EXPECT_EQ(cube.touchingOblique, 0u);  // every touching pair of a cube meets at a right angle
    EXPECT_EQ(closePairs(makeBuiltinScene("builtin:hinge?angle=60"), 16).touchingOblique, 1u);

    // gap 1e-8 of a unit square: not touching (1e-9 of the size), near at any order.
    const ClosePairs g8 = closePairs(makeBuiltinScene("builtin:perpendicular-squares?gap=1e-8"), 64);
    EXPECT_EQ(g8.touching, 0u);
    EXPECT_EQ(g8.near, 1u);
    EXPECT_NEAR(g8.smallestNearGap, 1e-8 / (2.0 * std::sqrt(0.5)), 1e-20);  // size: the diameter √2
    // gap 0.1 is 0.0707 of the size: near below order 14, not at 16.
    EXPECT_EQ(closePairs(makeBuiltinScene("builtin:perpendicular-squares?gap=0.1"), 8).near, 1u);
    EXPECT_EQ(closePairs(makeBuiltinScene("builtin:perpendicular-squares?gap=0.1"), 16).near, 0u);
    // Coplanar neighbours share edges but exchange nothing: not counted.
    EXPECT_EQ(closePairs(makeBuiltinScene("builtin:cornell?n=3"), 16).touching, sharingAVertex(makeBuiltinScene("builtin:cornell?n=3")));
}

TEST(ClosePairs, WarningsNameTheMethodAndTheMeasuredRate) {
    PairOptions o;
    o.order = 16;
    const Scene perpendicular = makeBuiltinScene("builtin:perpendicular-squares");
    const Scene hinge = makeBuiltinScene("builtin:hinge?angle=60");
    o.method = PairMethod::Exact;
    EXPECT_TRUE(pairMethodWarnings(hinge, o).empty());
    o.method = PairMethod::Quadrature;
    std::vector<std::string> w = pairMethodWarnings(perpendicular, o);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].rfind("quadrature: 1 pair of patches touches", 0), 0u) << w[0];
    EXPECT_NE(w[0].find("order^-0.7"), std::string::npos) << w[0];
    o.method = PairMethod::Contour;
    EXPECT_TRUE(pairMethodWarnings(perpendicular, o).empty());  // spectral at a right angle
    w = pairMethodWarnings(hinge, o);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].rfind("contour: 1 pair of patches touches at an angle other than 90 degrees", 0), 0u) << w[0];
    o.method = PairMethod::Quadrature;
    w = pairMethodWarnings(makeBuiltinScene("builtin:perpendicular-squares?gap=1e-4"), o);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("1 pair of patches is closer than 1/order"), std::string::npos) << w[0];
    EXPECT_TRUE(pairMethodWarnings(makeBuiltinScene("builtin:parallel-squares"), o).empty());
}

// Two patches can never block each other (a third would have to be in the way), whatever their planes:
// the leaning wall of data/wall_through_floor.obj crosses the floor's plane.
TEST(SceneMayOcclude, TwoPatchesNever) {
    const Scene s = readObj(std::string(FF_SOURCE_DIR) + "/data/wall_through_floor.obj");
    ASSERT_EQ(s.patches.size(), 2u);
    bool checked = false;
    EXPECT_FALSE(sceneMayOcclude(s, &checked));
    EXPECT_TRUE(checked);
    EXPECT_TRUE(sceneMayOcclude(makeBuiltinScene("builtin:cornell?n=1&blocks=1")));
}

}  // namespace
}  // namespace ff
