// Closed solids for back-face skipping (core/closed_solids.h): which patch groups are closed and
// oriented, and on which side of them each patch lies.
#include "core/closed_solids.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/builtin_scenes.h"
#include "support/boxes.h"

using namespace ff;

namespace {

// Boxes of one quad per face, vertices not shared between faces (the analysis matches them by
// position).
void addBox(SceneBuilder& b, const Vec3& lo, const Vec3& hi, bool inward, test::BoxFace skip = test::kNoBoxFace) {
    test::addBox(b, lo, hi, 1, inward ? test::BoxNormals::Inward : test::BoxNormals::Outward, "box", skip);
}

}  // namespace

TEST(SignedSolidAngle, SquareOnItsAxisBothSides) {
    // A 2×2 square at distance 1 on its axis: 4 asin(ab / sqrt((a² + 4d²)(b² + 4d²))) = 2π/3.
    const std::vector<Vec3> square{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};  // normal +z
    EXPECT_NEAR(signedSolidAngle({0, 0, 1}, square), 2.0 * std::numbers::pi / 3.0, 1e-14);
    EXPECT_NEAR(signedSolidAngle({0, 0, -1}, square), -2.0 * std::numbers::pi / 3.0, 1e-14);
}

TEST(ClosedSolids, BoxInsideARoomBothOrientations) {
    SceneBuilder b("test:box-in-room");
    addBox(b, {0, 0, 0}, {4, 4, 4}, true);             // the room: patches 0..5, normals inward
    addBox(b, {1.5, 1.5, 1.5}, {2.5, 2.5, 2.5}, false);  // the block: patches 6..11, normals outward
    const Scene scene = b.build();
    const ClosedSolids solids(scene);
    ASSERT_EQ(solids.count(), 2u);
    EXPECT_NE(solids.component(0), solids.component(6));
    for (size_t i = 0; i < 12; ++i) {
        for (size_t j = 0; j < 12; ++j) {
            // Every patch lies in both groups' R+: the walls outside the block, the block inside the
            // room; so every face may be skipped when seen from behind.
            EXPECT_TRUE(solids.backFacesSkippable(i, j)) << i << " " << j;
        }
    }
    EXPECT_TRUE(solids.enclosed());  // every row of this scene sums to 1
}

TEST(ClosedSolids, OpenBoxAndAPatchInsideABoxAreNotSkipped) {
    SceneBuilder b("test:open");
    addBox(b, {0, 0, 0}, {1, 1, 1}, false, test::kBoxZ1);  // no lid: open, patches 0..4
    addBox(b, {3, 0, 0}, {5, 2, 2}, false);     // closed, patches 5..10
    // A small patch inside the closed box, facing up: it lies in the box's R-.
    const int s = b.surface("inner");
    std::vector<int> ids;
    for (const Vec3& v : std::vector<Vec3>{{3.5, 0.5, 1}, {4, 0.5, 1}, {4, 1, 1}, {3.5, 1, 1}}) ids.push_back(b.addVertex(v));
    b.addPatch(ids, s);
    const Scene scene = b.build();
    const ClosedSolids solids(scene);
    ASSERT_EQ(solids.count(), 1u);
    for (size_t j = 0; j < 5; ++j) EXPECT_EQ(solids.component(j), -1);
    EXPECT_EQ(solids.component(11), -1);
    EXPECT_FALSE(solids.backFacesSkippable(11, 5));  // inside: a ray may leave through a back face
    EXPECT_TRUE(solids.backFacesSkippable(0, 5));    // outside
    EXPECT_FALSE(solids.enclosed());
}

TEST(ClosedSolids, SubdividedRoomWithBlockIsTwoClosedGroups) {
    const Scene scene = makeBuiltinScene("builtin:cube?n=4&box=0.3");
    const ClosedSolids solids(scene);
    EXPECT_EQ(solids.count(), 2u);
    for (size_t i = 0; i < scene.patches.size(); ++i) EXPECT_GE(solids.component(i), 0) << i;
}
