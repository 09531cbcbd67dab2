// Scenes from polygons in memory (io/polygon_scene.h, the Python module's arrays): patches in order,
// exactly equal vertices shared, labels as surfaces, and one negative test per refusal, naming the
// polygon as the line.
#include "io/polygon_scene.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/error.h"

namespace ff {
namespace {

const std::vector<Vec3> kFloor{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<Vec3> kWall{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}};

std::string refusal(const std::vector<std::vector<Vec3>>& polygons, const std::vector<std::string>& labels = {},
                    const ReadOptions& options = {}) {
    try {
        polygonScene(polygons, labels, options);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

TEST(PolygonScene, PatchesInOrderWithSharedVerticesAndLabels) {
    const Scene s = polygonScene({kFloor, kWall}, {"floor", "wall"});
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.source, "polygons");
    EXPECT_EQ(s.vertices.size(), 6u);  // the common edge's two vertices once
    EXPECT_EQ(s.patches[0].vertexIds[0], s.patches[1].vertexIds[0]);
    EXPECT_EQ(s.patches[0].vertexIds[1], s.patches[1].vertexIds[3]);
    EXPECT_DOUBLE_EQ(s.patches[0].normal.z, 1.0);
    EXPECT_DOUBLE_EQ(s.patches[1].normal.y, 1.0);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"floor", "wall"}));
    EXPECT_EQ(s.patches[1].surface, 1);
    // Positions relative to the bounding box's centre, as a file's.
    EXPECT_EQ(s.origin, Vec3(0.5, 0.5, 0.5));
    EXPECT_EQ(s.origin + s.patches[1].vertices[2], Vec3(1, 0, 1));
}

TEST(PolygonScene, WithoutLabelsOneDefaultSurface) {
    const Scene s = polygonScene({kFloor, kWall}, {});
    EXPECT_EQ(s.surfaces, std::vector<std::string>{"default"});
    const Scene same = polygonScene({kFloor, kWall}, {"x", "x"});
    EXPECT_EQ(same.surfaces, std::vector<std::string>{"x"});
    EXPECT_EQ(same.patches[1].surface, 0);
}

TEST(PolygonScene, RefusesWhatAFileWouldBeRefusedFor) {
    EXPECT_EQ(refusal({}), "polygons: no polygons: a scene needs at least one patch");
    EXPECT_EQ(refusal({kFloor, kWall}, {"a"}), "polygons: 1 surface labels for 2 polygons: give one label per "
                                               "polygon, or none");
    EXPECT_EQ(refusal({kFloor, {{0, 0, 0}, {1, 0, 0}}}), "polygons:2: face has 2 vertices; at least 3 are needed");
    EXPECT_EQ(refusal({kFloor, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}).rfind("polygons:2: ", 0), 0u);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(refusal({kFloor, kWall, {{0, 0, 0}, {1, 0, nan}, {1, 1, 0}}}).rfind("polygons:3: vertex has a non-finite", 0),
              0u);
    const std::vector<Vec3> warped{{0, 0, 0}, {1, 0, 0}, {1, 1, 1e-3}, {0, 1, 0}};
    EXPECT_EQ(polygonScene({warped}, {}).warnings.size(), 1u);
    ReadOptions strict;
    strict.strictPlanarity = true;
    EXPECT_EQ(refusal({warped}, {}, strict).rfind("polygons:1: non-planar polygon", 0), 0u);
}

}  // namespace
}  // namespace ff
