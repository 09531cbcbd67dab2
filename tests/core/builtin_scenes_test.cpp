// Built-in scenes: counts, areas, orientation, exactness under translation, and every spec error.
#include "core/builtin_scenes.h"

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
                                               "blocker"}));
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
    "hinge, blocker";

INSTANTIATE_TEST_SUITE_P(
    Builtin, BuiltinSpecError,
    testing::Values(
        SpecError{"builtin:sphere", "unknown built-in scene 'sphere'; " + kAllNames},
        SpecError{"builtin:", "unknown built-in scene ''; " + kAllNames},
        SpecError{"builtin:Cube", "unknown built-in scene 'Cube'"},
        SpecError{"cube", "not a built-in scene (expected builtin:NAME"},
        SpecError{"builtin:cube?m=2",
                  "unknown parameter 'm' for builtin:cube; valid parameters: n, tx, ty, tz, scale"},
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
