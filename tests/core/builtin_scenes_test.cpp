// Built-in scenes: counts, areas, orientation, exactness under translation, and every spec error.
#include "core/builtin_scenes.h"

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/polygon.h"

namespace ff {
namespace {

double totalArea(const Scene& s) {
    double a = 0.0;
    for (const Patch& p : s.patches) a += p.area;
    return a;
}

Vec3 totalAreaVector(const Scene& s) {
    Vec3 a{0.0};
    for (const Patch& p : s.patches) a += p.area * p.normal;
    return a;
}

// Every patch faces `centre` (relative to the scene's origin): the closed scenes' inward normals.
void expectFacing(const Scene& s, const Vec3& centre) {
    for (size_t k = 0; k < s.patches.size(); ++k) {
        const Patch& p = s.patches[k];
        EXPECT_LT(dot(p.normal, p.centroid - centre), 0.0) << s.source << " patch " << k;
    }
}

std::vector<std::string> surfaceOfEachPatch(const Scene& s) {
    std::vector<std::string> names;
    for (const Patch& p : s.patches) names.push_back(s.surfaces[static_cast<size_t>(p.surface)]);
    return names;
}

void expectSameRelativeGeometry(const Scene& a, const Scene& b) {
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    for (size_t k = 0; k < a.vertices.size(); ++k) EXPECT_EQ(a.vertices[k], b.vertices[k]) << "vertex " << k;
    ASSERT_EQ(a.patches.size(), b.patches.size());
    for (size_t k = 0; k < a.patches.size(); ++k) {
        EXPECT_EQ(a.patches[k].vertexIds, b.patches[k].vertexIds);
        EXPECT_EQ(a.patches[k].vertices, b.patches[k].vertices) << "patch " << k;
        EXPECT_EQ(a.patches[k].normal, b.patches[k].normal) << "patch " << k;
        EXPECT_EQ(a.patches[k].area, b.patches[k].area) << "patch " << k;
    }
}

// ---- every listed scene -------------------------------------------------------------------------

TEST(BuiltinScenes, ListingNamesEveryScene) {
    std::vector<std::string> names;
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        names.push_back(info.name);
        EXPECT_FALSE(info.description.empty()) << info.name;
        std::vector<std::string> keys;
        for (const auto& [key, text] : info.params) {
            keys.push_back(key);
            EXPECT_EQ(text.rfind("default ", 0), 0u) << info.name << " " << key << ": " << text;
        }
        for (const char* common : {"tx", "ty", "tz", "scale"})
            EXPECT_NE(std::find(keys.begin(), keys.end(), common), keys.end())
                << info.name << " lacks " << common;
    }
    EXPECT_EQ(names, (std::vector<std::string>{"cube", "cornell", "parallel-squares", "perpendicular-squares",
                                               "coaxial-disks", "tetrahedron", "prism", "hinge",
                                               "furnished-room", "blocker", "city", "canyon"}));
}

class EveryBuiltin : public testing::TestWithParam<BuiltinSceneInfo> {};

TEST_P(EveryBuiltin, BuildsWithDefaultsAndTheListedDefaultsMeanWhatTheySay) {
    const BuiltinSceneInfo& info = GetParam();
    const Scene plain = makeBuiltinScene("builtin:" + info.name);
    EXPECT_EQ(plain.source, "builtin:" + info.name);
    EXPECT_EQ(plain.origin, Vec3(0.0));
    for (const Patch& p : plain.patches) {
        EXPECT_NEAR(length(p.normal), 1.0, 1e-15);
        EXPECT_GT(p.area, 0.0);
        EXPECT_EQ(p.line, 0);
        const Vec3 a = areaVector(p.vertices);
        EXPECT_NEAR(length(a / p.area - p.normal), 0.0, 1e-15);
    }
    // Spelling every numeric default out gives the same scene, bit for bit.
    std::string spec = "builtin:" + info.name;
    char separator = '?';
    for (const auto& [key, text] : info.params) {
        const std::string value = text.substr(8, text.find(';') - 8);
        if (value == "a") continue;  // parallel-squares' b defaults to a
        spec += separator + key + "=" + value;
        separator = '&';
    }
    SCOPED_TRACE(spec);
    expectSameRelativeGeometry(makeBuiltinScene(spec), plain);
}

INSTANTIATE_TEST_SUITE_P(Builtin, EveryBuiltin, testing::ValuesIn(builtinScenes()),
                         [](const testing::TestParamInfo<BuiltinSceneInfo>& p) {
                             std::string n = p.param.name;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });

// ---- scene by scene -----------------------------------------------------------------------------

TEST(BuiltinScenes, BlockerIsTargetBlockerFloorInThatOrder) {
    const Scene s = makeBuiltinScene("builtin:blocker?h=0.4&z=1.5");
    ASSERT_EQ(s.patches.size(), 3u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"target", "blocker", "floor"}));
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, -1));
    EXPECT_EQ(s.patches[1].normal, Vec3(0, 0, -1));
    EXPECT_EQ(s.patches[2].normal, Vec3(0, 0, 1));
    EXPECT_NEAR(s.patches[0].area, 4.0, 1e-15);
    EXPECT_NEAR(s.patches[1].area, 0.64, 1e-15);
    EXPECT_NEAR(s.patches[2].area, 1.0, 1e-15);
    EXPECT_NEAR(s.origin.z + s.patches[0].centroid.z, 2.0, 1e-15);
    EXPECT_NEAR(s.origin.z + s.patches[1].centroid.z, 1.5, 1e-15);
}

TEST(BuiltinScenes, CubeSubdividedIsClosedAndFacesInward) {
    const Scene s = makeBuiltinScene("builtin:cube?n=3");
    ASSERT_EQ(s.patches.size(), 54u);
    EXPECT_NEAR(totalArea(s), 6.0, 1e-14);
    EXPECT_NEAR(length(totalAreaVector(s)), 0.0, 1e-14);
    expectFacing(s, {0.5, 0.5, 0.5});
    // Grid points on shared edges are shared: (n+1)^3 - (n-1)^3 distinct surface points.
    EXPECT_EQ(s.vertices.size(), 64u - 8u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"x0", "x1", "y0", "y1", "z0", "z1"}));
    const std::vector<std::string> names = surfaceOfEachPatch(s);
    for (size_t k = 0; k < 54; ++k) EXPECT_EQ(names[k], s.surfaces[k / 9]) << k;
    // Face x0 is the plane x = 0 with normal +x; its first patch is the corner square at the origin.
    EXPECT_EQ(s.patches[0].normal, Vec3(1, 0, 0));
    EXPECT_EQ(s.patches[0].vertices[0], Vec3(0, 0, 0));
    EXPECT_EQ(s.patches[0].vertices[2], Vec3(0, 1.0 / 3, 1.0 / 3));
    for (const Patch& p : s.patches) EXPECT_NEAR(p.area, 1.0 / 9, 1e-15);
}

TEST(BuiltinScenes, CubeBoxIsAppendedAndLeavesTheCubeBitForBit) {
    const Scene plain = makeBuiltinScene("builtin:cube?n=3");
    expectSameRelativeGeometry(makeBuiltinScene("builtin:cube?n=3&box=0"), plain);
    const Scene s = makeBuiltinScene("builtin:cube?n=3&box=0.3");
    ASSERT_EQ(s.patches.size(), 54u + 6u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"x0", "x1", "y0", "y1", "z0", "z1", "box"}));
    for (size_t k = 0; k < 54; ++k) {
        EXPECT_EQ(s.patches[k].vertices, plain.patches[k].vertices) << k;
        EXPECT_EQ(s.patches[k].vertexIds, plain.patches[k].vertexIds) << k;
    }
    // Faces x0, x1, y0, y1, z0, z1 of [0.35, 0.65]^3, outward, so the normal's axis and sign follow
    // from the face's place in the order.
    const std::vector<std::string> names = surfaceOfEachPatch(s);
    for (size_t f = 0; f < 6; ++f) {
        const Patch& p = s.patches[54 + f];
        EXPECT_EQ(names[54 + f], "box");
        Vec3 outward{0.0};
        outward[static_cast<int>(f / 2)] = f % 2 == 0 ? -1.0 : 1.0;
        EXPECT_EQ(p.normal, outward) << f;
        EXPECT_NEAR(length(p.centroid - (Vec3(0.5) + 0.15 * outward)), 0.0, 1e-15) << f;
        EXPECT_NEAR(p.area, 0.09, 1e-15) << f;  // 0.3^2, rounded twice
        for (const Vec3& v : p.vertices)
            for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::abs(v[a] - 0.5), 0.15, 1e-15) << f;
    }
    // The box is closed too: its area vectors cancel, and so do the cube's.
    EXPECT_NEAR(length(totalAreaVector(s)), 0.0, 1e-14);
    EXPECT_NEAR(totalArea(s), 6.0 + 6 * 0.09, 1e-13);
}

// The box [lo, hi] of the patches of one surface.
std::pair<Vec3, Vec3> boundsOfSurface(const Scene& s, const std::string& name) {
    Vec3 lo(1e300), hi(-1e300);
    for (const Patch& p : s.patches)
        if (s.surfaces[static_cast<size_t>(p.surface)] == name)
            for (const Vec3& v : p.vertices) {
                lo = glm::min(lo, v);
                hi = glm::max(hi, v);
            }
    return {lo, hi};
}

TEST(BuiltinScenes, FurnishedRoomHasFurnitureOnTheFloorAndAgainstWalls) {
    const int n = 3;
    const Scene s = makeBuiltinScene("builtin:furnished-room?n=3");
    ASSERT_EQ(s.patches.size(), 6u * n * n + 22u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"wall_x0", "wall_x1", "wall_y0", "wall_y1", "floor", "ceiling",
                                                    "table", "cabinet", "bed", "sofa", "shelf"}));
    // The room: a closed 5 x 4 x 3 box, its patches facing the middle, 2 (20 + 15 + 12) m^2.
    const std::vector<std::string> names = surfaceOfEachPatch(s);
    double roomArea = 0.0;
    Vec3 roomAreaVector{0.0};
    for (size_t k = 0; k < 6u * n * n; ++k) {
        const Patch& p = s.patches[k];
        EXPECT_EQ(names[k], s.surfaces[k / (n * n)]) << k;
        EXPECT_LT(dot(p.normal, p.centroid - Vec3(2.5, 2.0, 1.5)), 0.0) << k;
        roomArea += p.area;
        roomAreaVector += p.area * p.normal;
    }
    EXPECT_NEAR(roomArea, 94.0, 1e-12);
    EXPECT_NEAR(length(roomAreaVector), 0.0, 1e-12);
    EXPECT_EQ(s.patches[4 * n * n].normal, Vec3(0, 0, 1));  // the floor's first patch

    // Each piece: its faces point away from its middle, and the faces it lacks are the ones that rest
    // on the floor or a wall, which its bounds touch.
    struct Piece {
        std::string name;
        size_t faces;
        double area;  // of the faces shown, m^2
    };
    const std::vector<Piece> pieces{{"table", 5, 1.4 * 0.8 + 2 * 0.75 * (1.4 + 0.8)},
                                    {"cabinet", 4, 0.6 * 1.2 + 2 * 2.0 * 0.6 + 2.0 * 1.2},
                                    {"bed", 4, 2.0 * 1.6 + 2 * 0.5 * 1.6 + 0.5 * 2.0},
                                    {"sofa", 4, 2.0 * 0.9 + 2 * 0.8 * 0.9 + 0.8 * 2.0},
                                    {"shelf", 5, 2 * 0.3 * 1.5 + 2 * 0.3 * 0.3 + 0.3 * 1.5}};
    size_t next = 6u * n * n;
    for (const Piece& piece : pieces) {
        SCOPED_TRACE(piece.name);
        const auto [lo, hi] = boundsOfSurface(s, piece.name);
        const Vec3 middle = 0.5 * (lo + hi);
        double area = 0.0;
        for (size_t f = 0; f < piece.faces; ++f, ++next) {
            const Patch& p = s.patches[next];
            ASSERT_EQ(names[next], piece.name);
            EXPECT_GT(dot(p.normal, p.centroid - middle), 0.0) << next;
            area += p.area;
            for (const Vec3& v : p.vertices)  // inside the room
                for (int a = 0; a < 3; ++a) {
                    EXPECT_GE(v[a], 0.0);
                    EXPECT_LE(v[a], Vec3(5, 4, 3)[a]);
                }
        }
        EXPECT_NEAR(area, piece.area, 1e-14);
        // No face lies where the piece touches the room.
        for (size_t k = 6u * n * n; k < s.patches.size(); ++k) {
            if (names[k] != piece.name) continue;
            const Vec3& c = s.patches[k].centroid;
            EXPECT_FALSE(lo.z == 0.0 && c.z == 0.0) << "face on the floor";
            EXPECT_FALSE(lo.x == 0.0 && c.x == 0.0) << "face on wall_x0";
            EXPECT_FALSE(hi.x == 5.0 && c.x == 5.0) << "face on wall_x1";
            EXPECT_FALSE(lo.y == 0.0 && c.y == 0.0) << "face on wall_y0";
            EXPECT_FALSE(hi.y == 4.0 && c.y == 4.0) << "face on wall_y1";
        }
    }
    EXPECT_EQ(next, s.patches.size());
    // The adjacent-obstruction cases the scene is for: on the floor, against a wall, both, and only
    // against a wall (the shelf).
    EXPECT_EQ(boundsOfSurface(s, "table").first.z, 0.0);
    EXPECT_EQ(boundsOfSurface(s, "cabinet").first, Vec3(0.0, 1.0, 0.0));
    EXPECT_EQ(boundsOfSurface(s, "bed").second.y, 4.0);
    EXPECT_EQ(boundsOfSurface(s, "sofa").first.y, 0.0);
    EXPECT_EQ(boundsOfSurface(s, "shelf").second.x, 5.0);
    EXPECT_GT(boundsOfSurface(s, "shelf").first.z, 0.0);
    // Pieces are apart: for every two, some axis separates their boxes by at least 0.2 m.
    for (size_t a = 0; a < pieces.size(); ++a)
        for (size_t b = a + 1; b < pieces.size(); ++b) {
            const auto [loA, hiA] = boundsOfSurface(s, pieces[a].name);
            const auto [loB, hiB] = boundsOfSurface(s, pieces[b].name);
            double gap = -1e300;
            for (int k = 0; k < 3; ++k) gap = std::max({gap, loB[k] - hiA[k], loA[k] - hiB[k]});
            EXPECT_GE(gap, 0.2 - 1e-15) << pieces[a].name << " and " << pieces[b].name;
        }
}

TEST(BuiltinScenes, CornellRoomIsOpenAtYZeroAndFacesInward) {
    const Scene s = makeBuiltinScene("builtin:cornell");
    ASSERT_EQ(s.patches.size(), 5u * 16u);
    EXPECT_NEAR(totalArea(s), 5.0, 1e-14);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"floor", "ceiling", "back", "left", "right"}));
    expectFacing(s, {0.5, 0.5, 0.5});
    // The open side's area vector is what is missing from a closed box.
    EXPECT_NEAR(length(totalAreaVector(s) - Vec3(0, -1, 0)), 0.0, 1e-14);
    EXPECT_EQ(s.vertices.size(), 98u - 9u);
}

TEST(BuiltinScenes, CornellBlocksStandOnTheFloorClearOfTheWalls) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=2&blocks=1");
    ASSERT_EQ(s.patches.size(), 5u * 4u + 10u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"floor", "ceiling", "back", "left", "right",
                                                    "short_block", "tall_block"}));
    const std::vector<std::string> names = surfaceOfEachPatch(s);
    for (size_t k = 20; k < 30; ++k) {
        const Patch& p = s.patches[k];
        const bool tall = names[k] == "tall_block";
        EXPECT_EQ(names[k], k < 25 ? "short_block" : "tall_block");
        const Vec3 axis = tall ? Vec3(0.33, 0.65, p.centroid.z) : Vec3(0.65, 0.30, p.centroid.z);
        if (k == 20 || k == 25) {
            EXPECT_NEAR(length(p.normal - Vec3(0, 0, 1)), 0.0, 1e-15) << k;  // top, outward
            EXPECT_NEAR(p.centroid.z, tall ? 0.6 : 0.3, 1e-15);
        } else {
            EXPECT_NEAR(p.normal.z, 0.0, 1e-15) << k;
            EXPECT_GT(dot(p.normal, p.centroid - axis), 0.0) << k;  // sides, outward
        }
        for (const Vec3& v : p.vertices) {
            EXPECT_GT(v.x, 0.05);
            EXPECT_LT(v.x, 0.95);
            EXPECT_GT(v.y, 0.05);
            EXPECT_LT(v.y, 0.95);
            EXPECT_GE(v.z, 0.0);
        }
        EXPECT_NEAR(p.area, tall ? (k == 25 ? 0.09 : 0.18) : 0.09, 1e-14) << k;
    }
}

TEST(BuiltinScenes, ParallelSquares) {
    const Scene s = makeBuiltinScene("builtin:parallel-squares?a=2&d=0.5");
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.patches[0].vertices, (std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}}));
    EXPECT_EQ(s.patches[1].vertices, (std::vector<Vec3>{{0, 0, 0.5}, {0, 2, 0.5}, {2, 2, 0.5}, {2, 0, 0.5}}));
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
    EXPECT_EQ(s.patches[1].normal, Vec3(0, 0, -1));
    EXPECT_EQ(s.patches[0].area, 4.0);  // b defaults to a
    EXPECT_EQ(makeBuiltinScene("builtin:parallel-squares?a=2&b=3").patches[1].area, 6.0);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"bottom", "top"}));
}

TEST(BuiltinScenes, TranslationKeepsRelativeCoordinatesExact) {
    const Scene here = makeBuiltinScene("builtin:parallel-squares");
    const Scene far = makeBuiltinScene("builtin:parallel-squares?tx=1e6");
    EXPECT_EQ(far.origin, Vec3(1e6, 0, 0));
    expectSameRelativeGeometry(far, here);

    const Scene cube = makeBuiltinScene("builtin:cube?n=2&scale=3");
    const Scene moved = makeBuiltinScene("builtin:cube?n=2&scale=3&tx=-5e7&ty=1e8&tz=0.25");
    EXPECT_EQ(moved.origin, Vec3(-5e7, 1e8, 0.25));
    expectSameRelativeGeometry(moved, cube);
}

TEST(BuiltinScenes, ScaleScalesLengths) {
    const Scene s = makeBuiltinScene("builtin:cube?scale=0.5");
    EXPECT_NEAR(totalArea(s), 1.5, 1e-15);
    expectFacing(s, {0.25, 0.25, 0.25});
}

TEST(BuiltinScenes, PerpendicularSquares) {
    const Scene s = makeBuiltinScene("builtin:perpendicular-squares?w=2&h=3&l=4");
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.patches[0].vertices, (std::vector<Vec3>{{0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {0, 2, 0}}));
    EXPECT_EQ(s.patches[1].vertices, (std::vector<Vec3>{{0, 0, 0}, {0, 0, 3}, {4, 0, 3}, {4, 0, 0}}));
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
    EXPECT_EQ(s.patches[1].normal, Vec3(0, 1, 0));
    EXPECT_EQ(s.vertices.size(), 6u);  // the common edge is shared
    const Scene gap = makeBuiltinScene("builtin:perpendicular-squares?gap=0.5");
    EXPECT_EQ(gap.patches[1].vertices[0], Vec3(0, 0, 0.5));
    EXPECT_EQ(gap.patches[1].vertices[1], Vec3(0, 0, 1.5));
    EXPECT_EQ(gap.vertices.size(), 8u);
}

TEST(BuiltinScenes, CoaxialDisks) {
    const Scene s = makeBuiltinScene("builtin:coaxial-disks?n=4&r1=1&r2=2&h=3");
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.patches[0].vertices, (std::vector<Vec3>{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}));
    EXPECT_EQ(s.patches[1].vertices, (std::vector<Vec3>{{2, 0, 3}, {0, -2, 3}, {-2, 0, 3}, {0, 2, 3}}));
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
    EXPECT_EQ(s.patches[1].normal, Vec3(0, 0, -1));
    const Scene d = makeBuiltinScene("builtin:coaxial-disks");
    const double ngon =
        0.5 * 64 * std::sin(2 * std::numbers::pi / 64);  // area of the unit-circumradius 64-gon
    EXPECT_NEAR(d.patches[0].area, ngon, 1e-14);
    EXPECT_NEAR(d.patches[1].area, ngon, 1e-14);
    EXPECT_NEAR(d.patches[1].centroid.z, 1.0, 1e-15);
}

TEST(BuiltinScenes, TetrahedronIsClosedRegularAndFacesInward) {
    const Scene s = makeBuiltinScene("builtin:tetrahedron");
    ASSERT_EQ(s.patches.size(), 4u);
    EXPECT_EQ(s.vertices.size(), 4u);
    EXPECT_NEAR(length(totalAreaVector(s)), 0.0, 1e-14);
    expectFacing(s, {0, 0, 0});
    const double face = std::sqrt(3.0) / 4 * 8;  // edge 2*sqrt(2)
    for (const Patch& p : s.patches) EXPECT_NEAR(p.area, face, 1e-14);
}

TEST(BuiltinScenes, PrismIsClosedAndFacesInward) {
    const Scene s = makeBuiltinScene("builtin:prism?n=5&h=2");
    ASSERT_EQ(s.patches.size(), 7u);
    EXPECT_NEAR(length(totalAreaVector(s)), 0.0, 1e-14);
    expectFacing(s, {0, 0, 1});
    EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
    EXPECT_EQ(s.patches[1].normal, Vec3(0, 0, -1));
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"bottom", "top", "side"}));
    const double side = 2 * std::sin(std::numbers::pi / 5);
    for (size_t k = 2; k < 7; ++k) EXPECT_NEAR(s.patches[k].area, 2 * side, 1e-14);
    EXPECT_EQ(makeBuiltinScene("builtin:prism").patches.size(), 8u);
}

TEST(BuiltinScenes, HingeFacesIntoTheWedge) {
    for (const double angle : {10.0, 60.0, 90.0, 135.0, 170.0}) {
        SCOPED_TRACE(angle);
        const Scene s = makeBuiltinScene("builtin:hinge?angle=" + std::to_string(angle) + "&a=2&b=0.5&l=3");
        ASSERT_EQ(s.patches.size(), 2u);
        const Patch &p0 = s.patches[0], &p1 = s.patches[1];
        EXPECT_GT(dot(p0.normal, p1.centroid - p0.centroid), 0.0);
        EXPECT_GT(dot(p1.normal, p0.centroid - p1.centroid), 0.0);
        EXPECT_NEAR(dot(p0.normal, p1.normal), -std::cos(angle * std::numbers::pi / 180), 1e-15);
        EXPECT_NEAR(p0.area, 6.0, 1e-14);
        EXPECT_NEAR(p1.area, 1.5, 1e-14);
        EXPECT_EQ(s.vertices.size(), 6u);
    }
}

TEST(BuiltinScenes, RightAngleHingeIsPerpendicularSquares) {
    expectSameRelativeGeometry(makeBuiltinScene("builtin:hinge?a=2&b=3&l=4"),
                               makeBuiltinScene("builtin:perpendicular-squares?w=2&h=3&l=4"));
}

// ---- spec errors --------------------------------------------------------------------------------

struct SpecError {
    std::string spec;
    std::string problem;  // a substring of the message
};

class BuiltinSpecError : public testing::TestWithParam<SpecError> {};

TEST_P(BuiltinSpecError, NamesTheSpecAndTheProblem) {
    const SpecError& c = GetParam();
    try {
        makeBuiltinScene(c.spec);
        FAIL() << c.spec << " was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), c.spec);
        EXPECT_EQ(e.line(), 0);
        EXPECT_EQ(std::string(e.what()).rfind(c.spec + ": ", 0), 0u) << e.what();
        EXPECT_NE(e.message().find(c.problem), std::string::npos) << e.what();
    }
}

const std::string kAllNames =
    "valid names: cube, cornell, parallel-squares, perpendicular-squares, coaxial-disks, tetrahedron, prism, "
    "hinge, furnished-room, blocker, city, canyon";

INSTANTIATE_TEST_SUITE_P(
    Builtin, BuiltinSpecError,
    testing::Values(
        SpecError{"builtin:sphere", "unknown built-in scene 'sphere'; " + kAllNames},
        SpecError{"builtin:", "unknown built-in scene ''; " + kAllNames},
        SpecError{"builtin:Cube", "unknown built-in scene 'Cube'"},
        SpecError{"cube", "not a built-in scene (expected builtin:NAME"},
        SpecError{"builtin:cube?m=2",
                  "unknown parameter 'm' for builtin:cube; valid parameters: n, box, tx, ty, tz, scale"},
        SpecError{"builtin:tetrahedron?n=3",
                  "unknown parameter 'n' for builtin:tetrahedron; valid parameters: tx, ty, tz, scale"},
        SpecError{"builtin:cube?n=abc",
                  "bad value for 'n': expected an integer, got 'abc'; n must be an integer from 1 to 200"},
        SpecError{"builtin:cube?n=2.5", "bad value for 'n': expected an integer, got '2.5'"},
        SpecError{"builtin:cube?n=0",
                  "bad value for 'n': 0 is out of range; n must be an integer from 1 to 200"},
        SpecError{"builtin:cube?n=201", "bad value for 'n': 201 is out of range"},
        SpecError{"builtin:cube?n=99999999999999999999",
                  "bad value for 'n': '99999999999999999999' is out of range"},
        SpecError{"builtin:cube?box=1", "bad value for 'box': 1 is out of range; box must be >= 0 and < 1"},
        SpecError{"builtin:cube?box=-0.1", "bad value for 'box': -0.1 is out of range"},
        SpecError{"builtin:furnished-room?n=0",
                  "bad value for 'n': 0 is out of range; n must be an integer from 1 to 200"},
        SpecError{"builtin:furnished-room?box=0.3",
                  "unknown parameter 'box' for builtin:furnished-room; valid parameters: n, tx, ty, tz, scale"},
        SpecError{"builtin:cornell?blocks=2",
                  "bad value for 'blocks': 2 is out of range; blocks must be an integer from 0 to 1"},
        SpecError{"builtin:prism?n=2",
                  "bad value for 'n': 2 is out of range; n must be an integer from 3 to 1024"},
        SpecError{"builtin:hinge?angle=180",
                  "bad value for 'angle': 180 is out of range; angle must be > 0 and < 180"},
        SpecError{"builtin:hinge?angle=0", "bad value for 'angle': 0 is out of range"},
        SpecError{"builtin:parallel-squares?d=-1", "bad value for 'd': -1 is out of range; d must be > 0"},
        SpecError{"builtin:parallel-squares?b=0", "bad value for 'b': 0 is out of range; b must be > 0"},
        SpecError{"builtin:parallel-squares?d=1x", "bad value for 'd': expected a number, got '1x'"},
        SpecError{"builtin:parallel-squares?d=nan", "bad value for 'd': 'nan' is not a finite double"},
        SpecError{"builtin:parallel-squares?d=1e999", "bad value for 'd': '1e999' is not a finite double"},
        SpecError{"builtin:perpendicular-squares?gap=-0.1",
                  "bad value for 'gap': -0.1 is out of range; gap must be >= 0"},
        SpecError{"builtin:cube?scale=0", "bad value for 'scale': 0 is out of range; scale must be > 0"},
        SpecError{"builtin:cube?tx=inf", "bad value for 'tx': 'inf' is not a finite double"},
        SpecError{"builtin:cube?n=2&n=3", "parameter 'n' is given twice"},
        SpecError{"builtin:cube?n", "parameter 'n' has no value (expected n=VALUE)"},
        SpecError{"builtin:cube?n=", "parameter 'n' has no value"},
        SpecError{"builtin:cube?", "empty parameter"},
        SpecError{"builtin:cube?n=2&&scale=2", "empty parameter"},
        SpecError{"builtin:cube?n=2&", "empty parameter"}),
    [](const testing::TestParamInfo<SpecError>& p) { return "case" + std::to_string(p.index); });

}  // namespace
}  // namespace ff
