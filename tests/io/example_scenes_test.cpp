// The example scenes shipped in data/ read back valid, labelled and oriented as their comments say.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/obj_reader.h"
#include "io/stl_reader.h"

namespace ff {
namespace {

Vec3 absolute(const Scene& s, const Vec3& relative) { return s.origin + relative; }

TEST(ExampleScenes, TwoSquares) {
    const Scene s = readObj(std::string(FF_SOURCE_DIR) + "/data/two_squares.obj");
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"bottom", "top"}));
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
    EXPECT_EQ(s.patches[1].normal, Vec3(0, 0, -1));
}

// Two unit squares at 90 degrees sharing the edge x = z = 0 (STL has no comments: the README gives the
// reference, F(floor -> wall) = 0.2000437760752, the closed form for perpendicular squares on a shared edge).
TEST(ExampleScenes, TwoSquaresAt90Stl) {
    const Scene s = readStl(std::string(FF_SOURCE_DIR) + "/data/two_squares_90.stl");
    ASSERT_EQ(s.patches.size(), 4u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"floor", "wall"}));
    EXPECT_EQ(s.vertices.size(), 6u);  // welded: the squares share an edge, the triangles a diagonal
    for (size_t k = 0; k < 4; ++k) EXPECT_EQ(s.patches[k].normal, k < 2 ? Vec3(0, 0, 1) : Vec3(1, 0, 0)) << k;
    EXPECT_TRUE(s.warnings.empty());
}

TEST(ExampleScenes, CornellBox) {
    const Scene s = readObj(std::string(FF_SOURCE_DIR) + "/data/cornell_box.obj");
    ASSERT_EQ(s.patches.size(), 19u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"floor", "ceiling", "light", "back", "left", "right",
                                                    "short_block", "tall_block"}));
    const Vec3 roomCentre = Vec3(278, 274.4, 279.6) - s.origin;
    double ceiling = 0.0;
    for (size_t k = 0; k < s.patches.size(); ++k) {
        const Patch& p = s.patches[k];
        const std::string& surface = s.surfaces[static_cast<size_t>(p.surface)];
        if (surface == "ceiling" || surface == "light") ceiling += p.area;
        if (surface.ends_with("_block")) {
            // Outward: away from the block's vertical axis, or up for the top.
            const Vec3 axis = surface == "short_block" ? Vec3(185.5, 0, 169) : Vec3(368.5, 0, 351.25);
            Vec3 fromAxis = absolute(s, p.centroid) - axis;
            fromAxis.y = 0.0;
            if (p.normal.y > 0.5)
                EXPECT_NEAR(length(p.normal - Vec3(0, 1, 0)), 0.0, 1e-15) << k;
            else
                EXPECT_GT(dot(p.normal, fromAxis), 0.0) << k;
        } else {
            EXPECT_GT(dot(p.normal, roomCentre - p.centroid), 0.0) << k;  // room: inward
        }
    }
    EXPECT_NEAR(ceiling, 556 * 559.2, 1e-6);
}

}  // namespace
}  // namespace ff
