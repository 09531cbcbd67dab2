// The render mesh (render/mesh.h): areas kept surface by surface, pieces no larger than asked, shared
// vertices welded, the Cornell light cut out to its exact rectangle, coincident geometry kept whole, and
// the patch-count limit.
#include "render/mesh.h"

#include <gtest/gtest.h>

#include <map>

#include "core/builtin_scenes.h"
#include "core/error.h"
#include "render/preset.h"

namespace ff {
namespace {

std::map<std::string, double> areaBySurface(const Scene& scene) {
    std::map<std::string, double> area;
    for (const Patch& p : scene.patches) area[scene.surfaces[size_t(p.surface)]] += p.area;
    return area;
}

double longestEdge(const Patch& p) {
    double longest = 0.0;
    for (size_t k = 0; k < p.vertices.size(); ++k)
        longest = std::max(longest, length(p.vertices[(k + 1) % p.vertices.size()] - p.vertices[k]));
    return longest;
}

TEST(MeshTest, QuadsSplitIntoTheirGridKeepingEachSurfacesArea) {
    const Scene cube = makeBuiltinScene("builtin:cube?n=1");
    const Scene mesh = refineScene(cube, 0.25);
    EXPECT_EQ(mesh.patches.size(), 6u * 16u);
    EXPECT_EQ(mesh.surfaces, cube.surfaces);
    for (const auto& [surface, area] : areaBySurface(mesh)) EXPECT_NEAR(area, 1.0, 1e-14) << surface;
    for (const Patch& p : mesh.patches) {
        EXPECT_EQ(p.vertices.size(), 4u);
        EXPECT_LE(longestEdge(p), 0.25 * (1 + 1e-12));
    }
    // Welded: the 5 × 5 grid points of each face, shared along the cube's edges and corners.
    EXPECT_EQ(mesh.vertices.size(), size_t(5 * 5 * 5 - 3 * 3 * 3));
}

TEST(MeshTest, TrianglesSplitIntoTheirBarycentricGrid) {
    const Scene tetrahedron = makeBuiltinScene("builtin:tetrahedron");
    double longest = 0.0;
    for (const Patch& p : tetrahedron.patches) longest = std::max(longest, longestEdge(p));
    const Scene mesh = refineScene(tetrahedron, longest / 3.0);
    EXPECT_EQ(mesh.patches.size(), tetrahedron.patches.size() * 9u);
    const auto before = areaBySurface(tetrahedron);
    for (const auto& [surface, area] : areaBySurface(mesh)) EXPECT_NEAR(area, before.at(surface), 1e-14 * area);
}

TEST(MeshTest, ZeroPatchSizeKeepsThePatches) {
    const Scene room = makeBuiltinScene("builtin:cornell?n=3");
    const Scene mesh = refineScene(room, 0.0);
    ASSERT_EQ(mesh.patches.size(), room.patches.size());
    for (size_t i = 0; i < room.patches.size(); ++i) EXPECT_EQ(mesh.patches[i].vertices, room.patches[i].vertices);
}

TEST(MeshTest, TheCornellLightIsCutOutOfTheCeilingToItsRectangle) {
    struct Case {
        const char* spec;
        double scale;
    };
    for (const Case& c : {Case{"builtin:cornell", 1.0}, Case{"builtin:cornell?blocks=1&scale=2&tx=10&ty=-3&tz=1e3", 2.0}}) {
        const Scene room = makeBuiltinScene(c.spec);
        const RenderPreset preset = renderPreset(room);
        ASSERT_EQ(preset.name, "cornell") << c.spec;
        const Scene mesh = refineScene(room, 0.1 * c.scale, preset.cutouts);
        const auto area = areaBySurface(mesh);
        // The original's light: 130 × 105 mm of a 556 × 559.2 mm ceiling; sums of ~200 pieces' areas.
        const double ceiling = c.scale * c.scale, light = (130.0 / 556.0) * (105.0 / 559.2) * ceiling;
        EXPECT_NEAR(area.at("light"), light, 1e-13 * ceiling) << c.spec;
        EXPECT_NEAR(area.at("ceiling") + area.at("light"), ceiling, 1e-13 * ceiling) << c.spec;
        for (const Patch& p : mesh.patches) {
            if (mesh.surfaces[size_t(p.surface)] != "light") continue;
            EXPECT_LT(p.normal.z, -0.999999) << c.spec;
            EXPECT_LE(longestEdge(p), 0.1 * c.scale * (1 + 1e-12)) << c.spec;
        }
    }
}

TEST(MeshTest, CoincidentGeometryIsKeptWhole) {
    // A .vs3-like subsurface: a small square on a larger one, coplanar, the same facing.
    SceneBuilder b("test");
    for (const Vec3& v : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}, Vec3{0.25, 0.25, 0},
                          Vec3{0.75, 0.25, 0}, Vec3{0.75, 0.75, 0}, Vec3{0.25, 0.75, 0}, Vec3{0, 0, 1},
                          Vec3{0, 1, 1}, Vec3{1, 1, 1}, Vec3{1, 0, 1}})
        b.addVertex(v);
    b.addPatch({0, 1, 2, 3}, b.surface("base"));
    b.addPatch({4, 5, 6, 7}, b.surface("window"));
    b.addPatch({8, 9, 10, 11}, b.surface("top"));
    const Scene scene = b.build();
    ASSERT_EQ(scene.patches[1].base, 0);
    const Scene mesh = refineScene(scene, 0.25);
    EXPECT_EQ(mesh.patches.size(), 2u + 16u);
    EXPECT_EQ(mesh.patches[1].base, 0);
    EXPECT_EQ(mesh.coincidence.subsurfaces, 1u);
}

TEST(MeshTest, TooManyPatchesIsRefusedWithItsParameter) {
    const Scene cube = makeBuiltinScene("builtin:cube");
    try {
        refineScene(cube, 1e-3);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.parameter(), "patch size");
        EXPECT_NE(e.message().find(std::to_string(kMaxRefinedPatches)), std::string::npos) << e.message();
    }
}

}  // namespace
}  // namespace ff
