// The tests' own box builder (tests/support/boxes.h) against builtin:cube?n=K&box=S: the same room and
// block, patch for patch, up to the patch order and each patch's first vertex.
#include "support/boxes.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/builtin_scenes.h"

namespace ff {
namespace {

// The index in `patches` of the one that walks the same absolute corners as `p` (from any first
// corner; `origin` is theirs), and that first corner's offset; -1 if none does.
std::pair<int, size_t> findRotation(const Patch& p, const Vec3& pOrigin, const std::vector<Patch>& patches,
                                    const Vec3& origin) {
    for (size_t j = 0; j < patches.size(); ++j) {
        const Patch& q = patches[j];
        if (q.vertices.size() != p.vertices.size()) continue;
        for (size_t r = 0; r < q.vertices.size(); ++r) {
            bool same = true;
            for (size_t m = 0; m < p.vertices.size() && same; ++m)
                same = p.vertices[m] + pOrigin == q.vertices[(m + r) % q.vertices.size()] + origin;
            if (same) return {static_cast<int>(j), r};
        }
    }
    return {-1, 0};
}

TEST(TestBoxes, RoomWithBlockIsTheBuiltinCubeUpToOrderAndFirstVertex) {
    for (int k : {1, 2, 3, 4}) {
        for (double side : {0.0, 0.3}) {
            const std::string spec = "builtin:cube?n=" + std::to_string(k) + "&box=" + (side > 0.0 ? "0.3" : "0");
            const Scene builtin = makeBuiltinScene(spec), ours = test::roomWithBlock(k, side);
            const size_t room = 6u * static_cast<size_t>(k * k);
            ASSERT_EQ(ours.patches.size(), builtin.patches.size()) << spec;
            ASSERT_EQ(ours.patches.size(), room + (side > 0.0 ? 6u : 0u)) << spec;
            std::vector<int> matchedBy(ours.patches.size(), -1);
            for (size_t i = 0; i < builtin.patches.size(); ++i) {
                const Patch& p = builtin.patches[i];
                const auto [j, first] = findRotation(p, builtin.origin, ours.patches, ours.origin);
                ASSERT_GE(j, 0) << spec << " patch " << i;
                const Patch& q = ours.patches[static_cast<size_t>(j)];
                EXPECT_EQ(matchedBy[static_cast<size_t>(j)], -1) << spec << " patch " << i;
                matchedBy[static_cast<size_t>(j)] = static_cast<int>(i);
                EXPECT_EQ(q.normal, p.normal) << spec << " patch " << i;
                EXPECT_EQ(q.area, p.area) << spec << " patch " << i;
                // Room patches are room patches in both (the first 6k²), the block's the last 6.
                EXPECT_EQ(i < room, static_cast<size_t>(j) < room) << spec << " patch " << i;
                EXPECT_EQ(ours.surfaces[static_cast<size_t>(q.surface)], i < room ? "room" : "block");
            }
        }
    }
}

// Every patch has vertices of its own (code under test that matches vertices by position sees them
// apart), the builtin shares those that coincide.
TEST(TestBoxes, VerticesAreNotShared) {
    const Scene s = test::roomWithBlock(2, 0.3);
    EXPECT_EQ(s.vertices.size(), 4 * s.patches.size());
    for (size_t i = 0; i < s.patches.size(); ++i)
        for (size_t m = 0; m < 4; ++m) EXPECT_EQ(s.patches[i].vertexIds[m], static_cast<int>(4 * i + m));
    EXPECT_LT(makeBuiltinScene("builtin:cube?n=2&box=0.3").vertices.size(), s.vertices.size());
}

}  // namespace
}  // namespace ff
