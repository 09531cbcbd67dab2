// SceneBuilder: origin handling, derived patch quantities, and the input errors it raises itself.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/scene.h"

namespace ff {
namespace {

template <class F>
InputError expectInputError(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError thrown";
    return InputError("", 0, "");
}

TEST(SceneBuilder, OriginIsBoundingBoxCentre) {
    SceneBuilder b("scene.obj");
    const int s = b.surface("quad");
    b.addVertex({10, 20, 30});
    b.addVertex({12, 20, 30});
    b.addVertex({12, 24, 30});
    b.addVertex({10, 24, 30});
    b.addVertex({1000, 1000, 1000});  // unused by any face: does not move the origin
    b.addPatch({0, 1, 2, 3}, s, 7);
    const Scene scene = b.build();
    EXPECT_EQ(scene.source, "scene.obj");
    EXPECT_EQ(scene.origin, Vec3(11, 22, 30));
    ASSERT_EQ(scene.vertices.size(), 5u);
    EXPECT_EQ(scene.vertices[0], Vec3(-1, -2, 0));
    EXPECT_EQ(scene.vertices[2], Vec3(1, 2, 0));
    ASSERT_EQ(scene.patches.size(), 1u);
    const Patch& p = scene.patches[0];
    EXPECT_EQ(p.vertexIds, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(p.vertices[1], Vec3(1, -2, 0));
    EXPECT_EQ(p.normal, Vec3(0, 0, 1));
    EXPECT_DOUBLE_EQ(p.area, 8.0);
    EXPECT_NEAR(length(p.centroid), 0.0, 1e-15);
    EXPECT_NEAR(p.radius, std::sqrt(5.0), 1e-14);
    EXPECT_EQ(p.surface, s);
    EXPECT_EQ(p.line, 7);
    EXPECT_EQ(scene.surfaces, (std::vector<std::string>{"quad"}));
}

TEST(SceneBuilder, FixedOriginKeepsCoordinates) {
    SceneBuilder b("builtin:x");
    b.fixOrigin({1e6, 0, 0});
    const int s = b.surface("t");
    b.addVertex({0, 0, 0});
    b.addVertex({1, 0, 0});
    b.addVertex({0, 1, 0});
    b.addPatch({0, 1, 2}, s);
    const Scene scene = b.build();
    EXPECT_EQ(scene.origin, Vec3(1e6, 0, 0));
    EXPECT_EQ(scene.vertices[1], Vec3(1, 0, 0));
    EXPECT_EQ(scene.patches[0].line, 0);
}

TEST(SceneBuilder, FixOriginReexpressesEarlierVertices) {
    SceneBuilder b("s");
    b.addVertex({5, 0, 0});  // absolute (origin 0 so far)
    b.fixOrigin({4, 0, 0});
    b.addVertex({2, 0, 0});  // relative to (4, 0, 0)
    b.addVertex({1, 1, 0});
    b.addPatch({0, 1, 2}, b.surface("t"));
    const Scene scene = b.build();
    EXPECT_EQ(scene.vertices[0], Vec3(1, 0, 0));
    EXPECT_EQ(scene.vertices[1], Vec3(2, 0, 0));
}

TEST(SceneBuilder, SurfaceNamesAreReused) {
    SceneBuilder b("s");
    EXPECT_EQ(b.surface("a"), 0);
    EXPECT_EQ(b.surface("b"), 1);
    EXPECT_EQ(b.surface("a"), 0);
}

TEST(SceneBuilder, NoPatches) {
    SceneBuilder b("empty.obj");
    b.addVertex({0, 0, 0});
    const InputError e = expectInputError([&] { b.build(); });
    EXPECT_EQ(e.file(), "empty.obj");
    EXPECT_EQ(e.line(), 0);
    EXPECT_STREQ(e.what(), "empty.obj: scene has no patches");
}

TEST(SceneBuilder, NonFiniteVertex) {
    SceneBuilder b("s.obj");
    const InputError e = expectInputError([&] {
        b.addVertex({0, std::numeric_limits<double>::quiet_NaN(), 0}, 3);
    });
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(e.message().find("non-finite coordinate"), std::string::npos) << e.what();
}

TEST(SceneBuilder, PatchWithTooFewOrBadIds) {
    SceneBuilder b("s.obj");
    for (int k = 0; k < 3; ++k) b.addVertex({k, k * k, 0});
    const int s = b.surface("x");
    InputError e = expectInputError([&] { b.addPatch({0, 1}, s, 9); });
    EXPECT_EQ(e.line(), 9);
    EXPECT_EQ(e.message(), "face has 2 vertices; at least 3 are needed");
    e = expectInputError([&] { b.addPatch({0, 1, 3}, s, 10); });
    EXPECT_EQ(e.line(), 10);
    EXPECT_EQ(e.message(), "vertex id 3 is out of range (3 vertices defined so far)");
}

TEST(SceneBuilder, ValidationErrorNamesTheFaceLine) {
    SceneBuilder b("s.obj");
    b.addVertex({0, 0, 0});
    b.addVertex({1, 1, 0});
    b.addVertex({1, 0, 0});
    b.addVertex({0, 1, 0});
    const int s = b.surface("x");
    b.addPatch({0, 2, 1}, s, 5);     // fine
    b.addPatch({0, 1, 2, 3}, s, 6);  // bow-tie
    const InputError e = expectInputError([&] { b.build(); });
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(std::string(e.what()), "s.obj:6: self-intersecting polygon: edge 1-2 crosses edge 3-4");
}

}  // namespace
}  // namespace ff
