// The CPU rasterizer (render/rasterizer.h): the exact coverage of a square whose edges fall between
// sample centres, the coverage of a turned square against its area, back faces not drawn, the nearer of
// two patches, the near plane from inside a closed room, and a subsurface over its base.
#include "render/rasterizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/builtin_scenes.h"

namespace ff {
namespace {

// Squares [x0, x1] × [y0, y1] at height z facing +z (down: facing -z), one surface each.
struct Square {
    double x0, y0, x1, y1, z;
    bool down = false;
};
Scene squares(const std::vector<Square>& list, double turn = 0.0) {
    SceneBuilder b("test");
    const double c = std::cos(turn), s = std::sin(turn);
    for (const Square& q : list) {
        std::vector<int> ids;
        for (const auto& [x, y] : {std::pair{q.x0, q.y0}, {q.x1, q.y0}, {q.x1, q.y1}, {q.x0, q.y1}}) {
            const double u = x - 0.5, v = y - 0.5;  // turned about the square's centre
            ids.push_back(b.addVertex({0.5 + c * u - s * v, 0.5 + s * u + c * v, q.z}));
        }
        if (q.down) std::reverse(ids.begin(), ids.end());
        std::string name = "s";  // not "s" + std::string&&: GCC 12's false -Wrestrict
        name += std::to_string(b.patchCount());
        b.addPatch(ids, b.surface(name));
    }
    b.fixOrigin(Vec3{0.0});
    return b.build();
}

// Looking down on the unit square from (0.5, 0.5, h) with a 90° field of view: the image spans
// [0.5 - h, 0.5 + h] in x and y.
CameraFrame lookingDown(const Scene& scene, double h, int pixels) {
    Camera c;
    c.eye = {0.5, 0.5, h};
    c.target = {0.5, 0.5, 0.0};
    c.up = {0.0, 1.0, 0.0};
    c.fovY = 90.0;
    c.width = c.height = pixels;
    return cameraFrame(c, scene);
}

size_t covered(const SampleBuffer& b, int32_t patch) { return size_t(std::count(b.patch.begin(), b.patch.end(), patch)); }

TEST(RasterizerTest, ASquareBetweenSampleCentresCoversExactlyItsSamples) {
    const Scene scene = squares({{0, 0, 1, 1, 0}});
    for (const int perPixel : {1, 3}) {
        // 64 pixels over 2 units: the square spans pixels 16..47, its edges on pixel borders.
        const SampleBuffer b = rasterize(scene, lookingDown(scene, 1.0, 64), perPixel);
        ASSERT_EQ(b.width, 64 * perPixel);
        const int lo = 16 * perPixel, hi = 48 * perPixel;
        EXPECT_EQ(covered(b, 0), size_t(hi - lo) * size_t(hi - lo));
        // Row 0 is the top of the image: up is +y, so sample (x, y) sees y = 1.5 - 2 (y + 0.5) / width.
        for (int y = 0; y < b.height; ++y)
            for (int x = 0; x < b.width; ++x)
                ASSERT_EQ(b.at(x, y), (x >= lo && x < hi && y >= lo && y < hi) ? 0 : SampleBuffer::kNoPatch)
                    << x << "," << y;
    }
}

TEST(RasterizerTest, ATurnedSquareCoversItsAreaInSamples) {
    const Scene scene = squares({{0, 0, 1, 1, 0}}, 30.0 * std::numbers::pi / 180.0);
    const SampleBuffer b = rasterize(scene, lookingDown(scene, 1.0, 256), 1);
    // 128 samples a unit: area 16384 samples, perimeter 512. Samples at the centres of a lattice count a
    // convex polygon's area to within a fraction of its perimeter; a tenth is generous.
    EXPECT_NEAR(double(covered(b, 0)), 128.0 * 128.0, 512.0 / 10.0);
}

TEST(RasterizerTest, BackFacesAreNotDrawn) {
    const Scene scene = squares({{0, 0, 1, 1, 0, true}});
    const SampleBuffer b = rasterize(scene, lookingDown(scene, 1.0, 32), 2);
    EXPECT_EQ(covered(b, SampleBuffer::kNoPatch), b.patch.size());
}

TEST(RasterizerTest, TheNearerPatchHidesTheFarther) {
    const Scene scene = squares({{0, 0, 1, 1, 0}, {0.375, 0.375, 0.625, 0.625, 0.5}});
    const SampleBuffer b = rasterize(scene, lookingDown(scene, 1.0, 64), 1);
    // Half the distance away, the upper square's 0.25 units span 16 pixels (the lower square's 1 unit 32).
    EXPECT_EQ(covered(b, 1), 16u * 16u);
    EXPECT_EQ(covered(b, 0), 32u * 32u - 16u * 16u);
}

TEST(RasterizerTest, FromInsideAClosedRoomEverySampleSeesAWall) {
    const Scene cube = makeBuiltinScene("builtin:cube?n=2");
    Camera c;
    c.eye = {0.5, 0.5, 0.5};
    c.target = {0.5, 1.0, 0.5};
    c.fovY = 120.0;
    c.width = c.height = 48;
    const SampleBuffer b = rasterize(cube, cameraFrame(c, cube), 2);
    EXPECT_EQ(covered(b, SampleBuffer::kNoPatch), 0u);
    // The centre of the image is the middle of the far wall y = 1 (surface y1), where its 4 patches meet.
    EXPECT_EQ(cube.surfaces[size_t(cube.patches[size_t(b.at(b.width / 2 - 1, b.height / 2 - 1))].surface)], "y1");
}

TEST(RasterizerTest, ASubsurfaceIsDrawnOverItsBase) {
    SceneBuilder builder("test");
    for (const Vec3& v : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}, Vec3{0.25, 0.25, 0},
                          Vec3{0.75, 0.25, 0}, Vec3{0.75, 0.75, 0}, Vec3{0.25, 0.75, 0}})
        builder.addVertex(v);
    builder.addPatch({4, 5, 6, 7}, builder.surface("window"));  // first, so that draw order cannot decide
    builder.addPatch({0, 1, 2, 3}, builder.surface("wall"));
    builder.fixOrigin(Vec3{0.0});
    const Scene scene = builder.build();
    ASSERT_EQ(scene.patches[0].base, 1);
    const SampleBuffer b = rasterize(scene, lookingDown(scene, 1.0, 64), 1);
    EXPECT_EQ(covered(b, 0), 16u * 16u);
    EXPECT_EQ(covered(b, 1), 32u * 32u - 16u * 16u);
}

}  // namespace
}  // namespace ff
