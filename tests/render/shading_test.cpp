// Shading (render/shading.h): mean value coordinates against their defining properties (partition of
// unity, linear precision, barycentric on triangles, linear on edges, 1 at vertices) on convex and
// concave polygons; smooth shading's vertex values (constant fields stay constant, surfaces do not mix);
// flat shading's image of a uniformly lit square.
#include "render/shading.h"

#include <gtest/gtest.h>

#include "core/builtin_scenes.h"

namespace ff {
namespace {

const Vec3 kUp{0.0, 0.0, 1.0};

double linear(const Vec3& p) { return 0.3 + 1.7 * p.x - 0.9 * p.y; }

void expectLinearPrecision(const std::vector<Vec3>& polygon, const Vec3& p) {
    std::vector<double> w;
    meanValueWeights(polygon, kUp, p, w);
    ASSERT_EQ(w.size(), polygon.size());
    double sum = 0.0, value = 0.0;
    Vec3 position{0.0};
    for (size_t k = 0; k < w.size(); ++k) {
        sum += w[k];
        value += w[k] * linear(polygon[k]);
        position += w[k] * polygon[k];
    }
    // Sums of a few terms of size 1: rounding only.
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_NEAR(value, linear(p), 1e-13);
    EXPECT_NEAR(length(position - p), 0.0, 1e-13);
}

TEST(ShadingTest, MeanValueCoordinatesReproduceLinearFunctions) {
    const std::vector<Vec3> quad{{0, 0, 0}, {2, 0, 0}, {2.5, 1, 0}, {-0.2, 1.3, 0}};
    const std::vector<Vec3> lShape{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};  // concave
    for (const Vec3& p : {Vec3{1, 0.5, 0}, Vec3{0.1, 0.1, 0}, Vec3{1.9, 0.8, 0}}) expectLinearPrecision(quad, p);
    for (const Vec3& p : {Vec3{0.5, 0.5, 0}, Vec3{0.5, 1.5, 0}, Vec3{1.5, 0.5, 0}, Vec3{0.9, 0.9, 0}})
        expectLinearPrecision(lShape, p);
}

TEST(ShadingTest, MeanValueCoordinatesAreBarycentricOnATriangle) {
    const std::vector<Vec3> t{{0, 0, 0}, {3, 0, 0}, {0, 2, 0}};
    std::vector<double> w;
    meanValueWeights(t, kUp, Vec3{1, 0.5, 0}, w);
    EXPECT_NEAR(w[1], 1.0 / 3.0, 1e-15);
    EXPECT_NEAR(w[2], 0.25, 1e-15);
    EXPECT_NEAR(w[0], 1.0 - 1.0 / 3.0 - 0.25, 1e-15);
}

TEST(ShadingTest, MeanValueCoordinatesOnEdgesAndVertices) {
    const std::vector<Vec3> quad{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    std::vector<double> w;
    meanValueWeights(quad, kUp, Vec3{1, 0.25, 0}, w);
    EXPECT_EQ(w, (std::vector<double>{0.0, 0.75, 0.25, 0.0}));
    meanValueWeights(quad, kUp, Vec3{0, 1, 0}, w);
    EXPECT_EQ(w, (std::vector<double>{0.0, 0.0, 0.0, 1.0}));
}

TEST(ShadingTest, VertexValuesKeepAConstantFieldAndDoNotMixSurfaces) {
    const Scene room = makeBuiltinScene("builtin:cornell?n=3");
    std::vector<Rgb> radiosity;
    for (const Patch& p : room.patches) radiosity.push_back(Rgb{double(p.surface + 1)});  // constant per surface
    const std::vector<std::vector<Rgb>> corners = vertexRadiosity(room, radiosity);
    for (size_t i = 0; i < room.patches.size(); ++i)
        for (const Rgb& c : corners[i]) EXPECT_NEAR(length(c - radiosity[i]), 0.0, 1e-15 * 6.0) << i;  // Σ A v / Σ A
}

TEST(ShadingTest, VertexValuesAverageTheNeighboursOfASurface) {
    // A 2 × 2 floor: the centre vertex takes the mean of the four, each outer corner its own patch.
    const Scene floor = makeBuiltinScene("builtin:cube?n=2");
    std::vector<Rgb> radiosity(floor.patches.size(), Rgb{0.0});
    for (size_t i = 0; i < 4; ++i) radiosity[i] = Rgb{double(i)};  // the x0 face's four patches
    const std::vector<std::vector<Rgb>> corners = vertexRadiosity(floor, radiosity);
    for (size_t i = 0; i < 4; ++i) {
        int centre = 0;
        for (size_t k = 0; k < 4; ++k) {
            if (length(floor.origin + floor.patches[i].vertices[k] - Vec3{0.0, 0.5, 0.5}) < 1e-12) {
                EXPECT_NEAR(corners[i][k].r, 1.5, 1e-15);
                ++centre;
            }
        }
        EXPECT_EQ(centre, 1) << "patch " << i << " has the face's centre as one corner";
    }
}

TEST(ShadingTest, AUniformSquareShadesUniformlyFlatOrSmooth) {
    const Scene cube = makeBuiltinScene("builtin:cube?n=2");
    Camera c;
    c.eye = {0.5, 0.5, 0.5};
    c.target = {0.5, 1.0, 0.5};
    c.fovY = 60.0;
    c.width = c.height = 16;
    const CameraFrame frame = cameraFrame(c, cube);
    const SampleBuffer samples = rasterize(cube, frame, 2);
    const std::vector<Rgb> radiosity(cube.patches.size(), Rgb{0.2, 0.4, 0.6});
    for (const bool smooth : {false, true}) {
        const LinearImage image =
            shadeImage(cube, frame, samples, radiosity, smooth ? vertexRadiosity(cube, radiosity) : std::vector<std::vector<Rgb>>{});
        ASSERT_EQ(image.pixels.size(), 256u);
        for (size_t k = 0; k < image.pixels.size(); ++k) {
            EXPECT_EQ(image.coverage[k], 1.0f);
            EXPECT_NEAR(length(image.pixels[k] - Rgb{0.2, 0.4, 0.6}), 0.0, 1e-14) << k;
        }
    }
}

}  // namespace
}  // namespace ff
