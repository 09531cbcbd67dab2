// builtin:city and builtin:canyon: determinism, the patch count against facets, a closed oriented
// surface over the ground (every edge met by one other patch's edge the other way round, except the
// ground's rim), the ground tiled by streets and footprints, orientation, and refused parameters.
#include "core/city_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/builtin_scenes.h"
#include "core/error.h"
#include "core/scene_hash.h"

namespace ff {
namespace {

const std::string& surfaceOf(const Scene& s, const Patch& p) {
    return s.surfaces[static_cast<size_t>(p.surface)];
}

CityLayout layoutOf(const std::string& query) {
    // The same options as the spec: parse them through the scene's own defaults.
    CityOptions o;
    size_t at = 0;
    while (at < query.size()) {
        const size_t amp = std::min(query.find('&', at), query.size());
        const std::string item = query.substr(at, amp - at);
        const size_t eq = item.find('=');
        const std::string key = item.substr(0, eq);
        const double v = std::stod(item.substr(eq + 1));
        if (key == "facets") o.facets = static_cast<int>(v);
        if (key == "blocks") o.blocks = static_cast<int>(v);
        if (key == "seed") o.seed = static_cast<uint64_t>(v);
        if (key == "street") o.street = v;
        if (key == "block") o.block = v;
        if (key == "height") o.height = v;
        if (key == "spread") o.spread = v;
        at = amp + 1;
    }
    return cityLayout(o, "builtin:city?" + query);
}

void expectIdentical(const Scene& a, const Scene& b) {
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    for (size_t k = 0; k < a.vertices.size(); ++k) ASSERT_EQ(a.vertices[k], b.vertices[k]) << "vertex " << k;
    ASSERT_EQ(a.patches.size(), b.patches.size());
    for (size_t k = 0; k < a.patches.size(); ++k) {
        ASSERT_EQ(a.patches[k].vertexIds, b.patches[k].vertexIds) << "patch " << k;
        ASSERT_EQ(a.patches[k].surface, b.patches[k].surface) << "patch " << k;
    }
}

// ---- builtin:city --------------------------------------------------------------------------------

TEST(CityScene, IsTheSameSceneBitForBitOnEveryBuildAndMachine) {
    const std::string spec = "builtin:city?facets=3000&seed=7";
    const Scene a = makeBuiltinScene(spec), b = makeBuiltinScene(spec);
    expectIdentical(a, b);
    // Pinned: the coordinates are + - * / of the parameters and splitmix64's bits (no libm, no
    // std::uniform_real_distribution, no fused multiply-add), so every machine builds these bits.
    EXPECT_EQ(sceneHashString(a), "fnv1a64:e5280078dbe9c369");
    // The seed picks the heights, and only them.
    const Scene other = makeBuiltinScene("builtin:city?facets=3000&seed=8");
    EXPECT_NE(sceneHash(other), sceneHash(a));
    EXPECT_EQ(layoutOf("facets=3000&seed=8").heights.size(), layoutOf("facets=3000&seed=7").heights.size());
    // Translation moves the origin and leaves the stored coordinates as they are.
    const Scene moved = makeBuiltinScene(spec + "&tx=1e6&ty=-2e6&tz=3");
    EXPECT_EQ(moved.origin, Vec3(1e6, -2e6, 3));
    expectIdentical(moved, a);
}

class CityCount : public testing::TestWithParam<std::string> {};

// The layout's count is the scene's, and from 1000 facets up it is within 10% of facets (the rule
// aims at 1%; the sweep in the layout's comment reached 3.4% at worst).
TEST_P(CityCount, IsNearFacets) {
    const std::string query = GetParam();
    const CityLayout layout = layoutOf(query);
    const double facets = std::stod(query.substr(7, query.find('&') - 7));
    EXPECT_NEAR(static_cast<double>(layout.patches), facets, 0.1 * facets) << query;
    if (facets <= 30000) {
        const Scene s = makeBuiltinScene("builtin:city?" + query);
        EXPECT_EQ(static_cast<int64_t>(s.patches.size()), layout.patches) << query;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Builtin, CityCount,
    testing::Values("facets=1000", "facets=1300", "facets=2200", "facets=5000", "facets=22000", "facets=100000",
                    "facets=200000", "facets=1000000", "facets=1800&spread=0", "facets=22000&spread=0",
                    "facets=200000&spread=0", "facets=1500&street=5&block=5&height=5&spread=0",
                    "facets=2200&street=5&block=5&height=5&spread=0",
                    "facets=100000&street=5&block=5&height=5&spread=0", "facets=3000&street=30&block=10&height=5",
                    "facets=150000&street=30&block=10&height=5", "facets=50000&street=20&block=20&height=100",
                    "facets=200000&street=20&block=20&height=100&spread=0", "facets=3000&street=1&block=100&height=1",
                    "facets=200000&street=1&block=100&height=1", "facets=10000&street=100&block=1&height=1",
                    "facets=30000&blocks=10", "facets=1000&seed=12345&spread=0.9"),
    [](const testing::TestParamInfo<std::string>& p) { return "case" + std::to_string(p.index); });

TEST(CityScene, GrowsWithFacetsAndAFixedBlockCountOnlyRefinesIt) {
    int last = 0;
    for (const int facets : {100, 1000, 10000, 100000, 1000000}) {
        const CityLayout l = layoutOf("facets=" + std::to_string(facets));
        EXPECT_GT(l.blocksX, last) << facets;
        last = l.blocksX;
        // About sqrt(facets) / 8 a side.
        EXPECT_NEAR(l.blocksX, std::sqrt(facets) / 8.0, 0.3 * std::sqrt(facets) / 8.0 + 1.0) << facets;
        EXPECT_TRUE(l.blocksY == l.blocksX || l.blocksY == l.blocksX + 1) << facets;
    }
    const CityLayout coarse = layoutOf("facets=2000&blocks=6"), fine = layoutOf("facets=20000&blocks=6");
    EXPECT_EQ(coarse.blocksX, 6);
    EXPECT_EQ(fine.blocksY, 6);
    EXPECT_EQ(coarse.heights, fine.heights);
    EXPECT_EQ(coarse.sizeX, fine.sizeX);
    EXPECT_GT(fine.blockCuts, coarse.blockCuts);
}

class CityGeometry : public testing::TestWithParam<std::string> {};

TEST_P(CityGeometry, IsAClosedSurfaceOverATiledGround) {
    const std::string query = GetParam();
    const Scene s = makeBuiltinScene("builtin:city?" + query);
    const CityLayout layout = layoutOf(query);
    CityOptions defaults;
    const double street = query.find("street=5") != std::string::npos ? 5.0 : defaults.street;
    const double block = query.find("block=5") != std::string::npos ? 5.0 : defaults.block;
    EXPECT_EQ(s.surfaces,
              (std::vector<std::string>{"ground", "roofs", "walls_south", "walls_east", "walls_north", "walls_west"}));
    EXPECT_EQ(s.origin, Vec3(0.0));
    EXPECT_TRUE(s.warnings.empty());
    EXPECT_EQ(s.coincidence.twinPairs + s.coincidence.subsurfaces + s.coincidence.partialOverlaps, 0u);
    // Vertices are shared: about one per patch.
    EXPECT_LT(s.vertices.size(), s.patches.size() * 11 / 10 + 100);

    // Orientation and place of each kind of patch; nothing below the ground.
    const std::map<std::string, Vec3> normals{{"ground", {0, 0, 1}},       {"roofs", {0, 0, 1}},
                                              {"walls_south", {0, -1, 0}}, {"walls_east", {1, 0, 0}},
                                              {"walls_north", {0, 1, 0}},  {"walls_west", {-1, 0, 0}}};
    double groundArea = 0.0, roofArea = 0.0;
    const double lowest = defaults.height * (1.0 - defaults.spread),
                 highest = defaults.height * (1.0 + defaults.spread);
    for (size_t k = 0; k < s.patches.size(); ++k) {
        const Patch& p = s.patches[k];
        const std::string& name = surfaceOf(s, p);
        ASSERT_EQ(p.vertices.size(), 4u) << k;
        EXPECT_EQ(p.normal, normals.at(name)) << k << " " << name;
        for (const Vec3& v : p.vertices) EXPECT_GE(v.z, 0.0) << k;
        if (name == "ground") {
            groundArea += p.area;
            for (const Vec3& v : p.vertices) EXPECT_EQ(v.z, 0.0) << k;
            // Not under a building: the centroid is in a street along x or along y.
            const double period = street + block;
            const auto inBlock = [&](double c) { return std::fmod(c, period) > street; };
            EXPECT_FALSE(inBlock(p.centroid.x) && inBlock(p.centroid.y)) << k;
        } else if (name == "roofs") {
            roofArea += p.area;
            EXPECT_GE(p.centroid.z, query.find("spread=0") != std::string::npos ? defaults.height : lowest) << k;
            EXPECT_LE(p.centroid.z, query.find("spread=0") != std::string::npos ? defaults.height : highest) << k;
        }
    }
    // The ground facets and the footprints (the roofs, lifted) tile the ground rectangle.
    EXPECT_NEAR(groundArea + roofArea, layout.sizeX * layout.sizeY, 1e-9 * layout.sizeX * layout.sizeY);
    EXPECT_NEAR(roofArea, layout.blocksX * layout.blocksY * block * block, 1e-9 * roofArea);

    // Every directed edge is met by exactly one other patch's edge the other way round (wall to ground,
    // wall to roof, wall to wall, cell to cell), except the ground's outer rim; no edge is used twice
    // the same way. So every wall facet meets the ground or a neighbour edge to edge, and there are no
    // T-junctions or gaps.
    std::map<std::pair<int, int>, int> edges;  // directed (from, to) -> uses
    for (const Patch& p : s.patches)
        for (size_t k = 0; k < p.vertexIds.size(); ++k)
            ++edges[{p.vertexIds[k], p.vertexIds[(k + 1) % p.vertexIds.size()]}];
    const auto onRim = [&](int id) {
        const Vec3& v = s.vertices[static_cast<size_t>(id)];
        return v.z == 0.0 && (v.x == 0.0 || v.y == 0.0 || v.x == layout.sizeX || v.y == layout.sizeY);
    };
    size_t rim = 0;
    for (const auto& [edge, uses] : edges) {
        ASSERT_EQ(uses, 1) << edge.first << " -> " << edge.second;
        if (edges.count({edge.second, edge.first}) == 1) continue;
        EXPECT_TRUE(onRim(edge.first) && onRim(edge.second)) << "open edge " << edge.first << " -> " << edge.second;
        ++rim;
    }
    // The rim: every cut of the ground's four sides.
    const int cutsX = (layout.blocksX + 1) * layout.streetCuts + layout.blocksX * layout.blockCuts;
    const int cutsY = (layout.blocksY + 1) * layout.streetCuts + layout.blocksY * layout.blockCuts;
    EXPECT_EQ(rim, static_cast<size_t>(2 * (cutsX + cutsY)));
}

INSTANTIATE_TEST_SUITE_P(Builtin, CityGeometry,
                         testing::Values("facets=1000", "facets=22000", "facets=5000&spread=0",
                                         "facets=2000&street=5&block=5&seed=3", "facets=4000&blocks=2"),
                         [](const testing::TestParamInfo<std::string>& p) { return "case" + std::to_string(p.index); });

TEST(CityScene, WallsRiseFromTheGroundToTheirRoof) {
    const Scene s = makeBuiltinScene("builtin:city?facets=1000");
    const CityLayout layout = layoutOf("facets=1000");
    // Building by building: the roof's mb^2 patches, then the four walls' mb x storeys each.
    size_t next = 0;
    while (next < s.patches.size() && surfaceOf(s, s.patches[next]) == "ground") ++next;
    const size_t mb = static_cast<size_t>(layout.blockCuts);
    for (size_t k = 0; k < layout.heights.size(); ++k) {
        const double h = layout.heights[k];
        for (size_t r = 0; r < mb * mb; ++r, ++next) {
            ASSERT_EQ(surfaceOf(s, s.patches[next]), "roofs");
            EXPECT_EQ(s.patches[next].centroid.z, h);
        }
        double lo = 1e300, hi = -1e300;
        for (size_t w = 0; w < 4 * mb * static_cast<size_t>(layout.storeys[k]); ++w, ++next) {
            ASSERT_EQ(surfaceOf(s, s.patches[next]).rfind("walls_", 0), 0u);
            for (const Vec3& v : s.patches[next].vertices) {
                lo = std::min(lo, v.z);
                hi = std::max(hi, v.z);
            }
        }
        EXPECT_EQ(lo, 0.0);
        EXPECT_EQ(hi, h);
    }
    EXPECT_EQ(next, s.patches.size());
}

// ---- builtin:canyon ------------------------------------------------------------------------------

TEST(CanyonScene, IsAFloorBetweenTwoWallsFacingEachOther) {
    const Scene s = makeBuiltinScene("builtin:canyon?h=2&w=1&l=10&n=20");
    // 20 along; across the floor round(20 / 10) = 2, up each wall round(40 / 10) = 4.
    ASSERT_EQ(s.patches.size(), 20u * 2u + 2u * 20u * 4u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"floor", "wall_y0", "wall_y1"}));
    // The walls' lower edges are the floor's: (21 x 3) + 2 (21 x 4).
    EXPECT_EQ(s.vertices.size(), 21u * 3u + 2u * 21u * 4u);
    double area[3] = {0, 0, 0};
    const Vec3 normals[3] = {{0, 0, 1}, {0, 1, 0}, {0, -1, 0}};
    for (const Patch& p : s.patches) {
        EXPECT_EQ(p.normal, normals[p.surface]);
        EXPECT_NEAR(p.area, 0.25, 1e-15);
        area[p.surface] += p.area;
        for (const Vec3& v : p.vertices) {
            EXPECT_GE(v.x, 0.0);
            EXPECT_LE(v.x, 10.0);
            EXPECT_GE(v.y, 0.0);
            EXPECT_LE(v.y, 1.0);
            EXPECT_GE(v.z, 0.0);
            EXPECT_LE(v.z, 2.0);
        }
        if (p.surface != 0) {
            EXPECT_EQ(p.centroid.y, p.surface == 1 ? 0.0 : 1.0);
        }
    }
    EXPECT_NEAR(area[0], 10.0, 1e-12);
    EXPECT_NEAR(area[1], 20.0, 1e-12);
    EXPECT_NEAR(area[2], 20.0, 1e-12);
    EXPECT_EQ(makeBuiltinScene("builtin:canyon").patches.size(), 60u);
}

// ---- refused parameters --------------------------------------------------------------------------

class UrbanSpecError : public testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(UrbanSpecError, NamesTheParameter) {
    const auto& [spec, problem] = GetParam();
    try {
        makeBuiltinScene(spec);
        FAIL() << spec << " was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), spec);
        EXPECT_NE(e.message().find(problem), std::string::npos) << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(
    Builtin, UrbanSpecError,
    testing::Values(
        std::pair{"builtin:city?facets=99",
                  "bad value for 'facets': 99 is out of range; facets must be an integer from 100 to 2000000"},
        std::pair{"builtin:city?facets=2000001", "bad value for 'facets': 2000001 is out of range"},
        std::pair{"builtin:city?facets=1e4", "bad value for 'facets': expected an integer, got '1e4'"},
        std::pair{"builtin:city?facets=100&blocks=10",
                  "bad value for 'facets': 100 is too few for blocks=10, which needs at least 841 (one facet per face)"},
        std::pair{"builtin:city?blocks=-1", "bad value for 'blocks': -1 is out of range"},
        std::pair{"builtin:city?blocks=1001", "bad value for 'blocks': 1001 is out of range"},
        std::pair{"builtin:city?seed=-1",
                  "bad value for 'seed': -1 is out of range; seed must be an integer from 0 to 2147483647"},
        std::pair{"builtin:city?street=0", "bad value for 'street': 0 is out of range; street must be > 0"},
        std::pair{"builtin:city?block=-2", "bad value for 'block': -2 is out of range"},
        std::pair{"builtin:city?height=0", "bad value for 'height': 0 is out of range"},
        std::pair{"builtin:city?spread=1", "bad value for 'spread': 1 is out of range; spread must be >= 0 and < 1"},
        std::pair{"builtin:city?spread=-0.1", "bad value for 'spread': -0.1 is out of range"},
        std::pair{"builtin:city?n=3",
                  "unknown parameter 'n' for builtin:city; valid parameters: facets, blocks, "
                  "seed, street, block, height, spread, tx, ty, tz, scale"},
        std::pair{"builtin:canyon?h=0", "bad value for 'h': 0 is out of range; h must be > 0"},
        std::pair{"builtin:canyon?w=-1", "bad value for 'w': -1 is out of range"},
        std::pair{"builtin:canyon?l=0", "bad value for 'l': 0 is out of range"},
        std::pair{"builtin:canyon?n=0", "bad value for 'n': 0 is out of range; n must be an integer from 1 to 10000"},
        std::pair{"builtin:canyon?n=2.5", "bad value for 'n': expected an integer, got '2.5'"},
        std::pair{"builtin:canyon?facets=10",
                  "unknown parameter 'facets' for builtin:canyon; valid parameters: h, w, l, n, tx, ty, tz, scale"}),
    [](const testing::TestParamInfo<std::pair<std::string, std::string>>& p) {
        return "case" + std::to_string(p.index);
    });

}  // namespace
}  // namespace ff
