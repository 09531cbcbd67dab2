// STL reader: ASCII and binary files written by the tests into a temporary directory (binary byte by
// byte, little-endian, so the fixtures say exactly what they hold), and one negative test per failure.
#include "io/stl_reader.h"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/scene_loader.h"
#include "support/test_support.h"

namespace ff {
namespace {

struct Triangle {
    std::array<std::array<float, 3>, 3> v;
    std::array<float, 3> normal{0, 0, 0};
};

void appendU32(std::string& out, uint32_t x) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((x >> (8 * k)) & 0xFF));
}
void appendF32(std::string& out, float x) {
    appendU32(out, std::bit_cast<uint32_t>(x));
}

// A binary STL: `header` padded with spaces to 80 bytes, the facet count (`count`, or the number of
// triangles when < 0), then the triangles with attribute 0.
std::string binaryStl(const std::string& header, const std::vector<Triangle>& triangles, long long count = -1) {
    std::string out = header;
    out.resize(80, ' ');
    appendU32(out, static_cast<uint32_t>(count < 0 ? static_cast<long long>(triangles.size()) : count));
    for (const Triangle& t : triangles) {
        for (const float c : t.normal) appendF32(out, c);
        for (const auto& v : t.v)
            for (const float c : v) appendF32(out, c);
        out.append(2, '\0');
    }
    return out;
}

// The floor z = 0 (normal +z) and the wall x = 0 (normal +x) of unit size, two triangles each,
// counter-clockwise seen from the front: the wall and the floor share the edge x = z = 0.
const std::vector<Triangle> kFloor = {{{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, {0, 0, 1}},
                                      {{{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}}, {0, 0, 1}}};
const std::vector<Triangle> kWall = {{{{{0, 0, 0}, {0, 1, 0}, {0, 1, 1}}}, {1, 0, 0}},
                                     {{{{0, 0, 0}, {0, 1, 1}, {0, 0, 1}}}, {1, 0, 0}}};

std::vector<Triangle> operator+(std::vector<Triangle> a, const std::vector<Triangle>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

const char* const kTwoSolids =
    "solid floor\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 1 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 1 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid floor\n"
    // Other habits: CRLF, tabs, upper case, exponents and '+', no name after endsolid.
    "SOLID wall\r\n"
    "\tFACET NORMAL 1.0e+00 0 0\r\n"
    "\t\tOUTER LOOP\r\n"
    "\t\t\tVERTEX 0 0 0\r\n"
    "\t\t\tVertex 0.0E0 1 +0\r\n"
    "\t\t\tvertex 0 1e0 1\r\n"
    "\t\tENDLOOP\r\n"
    "\tENDFACET\r\n"
    "\tfacet normal 0 0 0\r\n"
    "\t\touter loop vertex 0 0 0 vertex 0 1 1 vertex 0 0 1 endloop\r\n"
    "\tendfacet\r\n"
    "ENDSOLID\r\n";

class StlReader : public testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-stl"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& bytes) const {
        const std::string path = dir_ + "/" + name;
        std::ofstream(path, std::ios::binary) << bytes;
        return path;
    }
    std::string dir_;
};

std::vector<std::string> surfaceOfEachPatch(const Scene& s) {
    std::vector<std::string> names;
    for (const Patch& p : s.patches) names.push_back(s.surfaces[static_cast<size_t>(p.surface)]);
    return names;
}

// ---- valid files --------------------------------------------------------------------------------

TEST_F(StlReader, AsciiSolidsBecomeSurfaces) {
    const std::string path = write("squares.stl", kTwoSolids);
    const Scene s = readStl(path);
    EXPECT_EQ(s.source, path);
    ASSERT_EQ(s.patches.size(), 4u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"floor", "wall"}));
    EXPECT_EQ(surfaceOfEachPatch(s), (std::vector<std::string>{"floor", "floor", "wall", "wall"}));
    std::vector<int> lines;
    for (const Patch& p : s.patches) lines.push_back(p.line);
    EXPECT_EQ(lines, (std::vector<int>{2, 9, 18, 25}));  // the `facet` lines
    for (size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(s.patches[k].normal, k < 2 ? Vec3(0, 0, 1) : Vec3(1, 0, 0)) << k;  // the winding's
        EXPECT_EQ(s.patches[k].area, 0.5) << k;
    }
    EXPECT_EQ(s.origin, Vec3(0.5, 0.5, 0.5));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

// Welding: the two squares have 6 distinct corners; triangles of one square share their diagonal,
// and the squares share the edge from (0,0,0) to (0,1,0).
TEST_F(StlReader, WeldingSharesVertexIds) {
    const Scene s = readStl(write("squares.stl", kTwoSolids));
    EXPECT_EQ(s.vertices.size(), 6u);
    EXPECT_EQ(s.patches[0].vertexIds, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(s.patches[1].vertexIds, (std::vector<int>{0, 2, 3}));
    EXPECT_EQ(s.patches[2].vertexIds, (std::vector<int>{0, 3, 4}));
    EXPECT_EQ(s.patches[3].vertexIds, (std::vector<int>{0, 4, 5}));
    for (const Patch& p : s.patches)
        for (size_t k = 0; k < 3; ++k) EXPECT_EQ(p.vertices[k], s.vertices[static_cast<size_t>(p.vertexIds[k])]);
}

// A 100 × 100 grid of unit squares, two triangles each: (n + 1)² corners (the hash grid at work).
TEST_F(StlReader, WeldingAGrid) {
    constexpr int n = 100;
    std::vector<Triangle> triangles;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const auto x = static_cast<float>(i), y = static_cast<float>(j);
            triangles.push_back({{{{x, y, 0}, {x + 1, y, 0}, {x + 1, y + 1, 0}}}});
            triangles.push_back({{{{x, y, 0}, {x + 1, y + 1, 0}, {x, y + 1, 0}}}});
        }
    const Scene s = readStl(write("grid.stl", binaryStl("grid", triangles)));
    EXPECT_EQ(s.patches.size(), 2u * n * n);
    EXPECT_EQ(s.vertices.size(), static_cast<size_t>((n + 1) * (n + 1)));
}

TEST_F(StlReader, WeldToleranceOption) {
    // The wall's copy of the shared corner (0,1,0) is 1e-6 off: apart by default (1e-9 of the diagonal,
    // 1.7e-9) and with 0; one vertex at 1e-5.
    std::vector<Triangle> wall = kWall;
    wall[0].v[1] = {0, 1.000001f, 0};
    const std::string path = write("off.stl", binaryStl("off", kFloor + wall));
    EXPECT_EQ(readStl(path).vertices.size(), 7u);
    ReadOptions exact;
    exact.weldTolerance = 0.0;
    EXPECT_EQ(readStl(path, exact).vertices.size(), 7u);
    ReadOptions loose;
    loose.weldTolerance = 1e-5;
    const Scene s = readStl(path, loose);
    EXPECT_EQ(s.vertices.size(), 6u);
    EXPECT_EQ(s.patches[2].vertexIds[1], s.patches[1].vertexIds[2]);
}

TEST_F(StlReader, UnnamedSolids) {
    const std::string facet = "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 1 1 0 endloop endfacet\n";
    EXPECT_EQ(readStl(write("lonely.stl", "solid\n" + facet + "endsolid\n")).surfaces,
              (std::vector<std::string>{"lonely"}));
    // Several: solidK by position; a named one keeps its name, and a repeated name its surface.
    const Scene s =
        readStl(write("many.stl", "solid \n" + facet + "endsolid\nsolid top\n" + facet + "endsolid top\nsolid\n" +
                                      facet + "endsolid\nsolid top\n" + facet + "endsolid\n"));
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"solid1", "top", "solid3"}));
    EXPECT_EQ(surfaceOfEachPatch(s), (std::vector<std::string>{"solid1", "top", "solid3", "top"}));
    // A whole file on one line: the name is empty when the next word is a keyword.
    const Scene one = parseStl("solid " + facet.substr(0, facet.size() - 1) + " endsolid", "one.stl");
    EXPECT_EQ(one.surfaces, (std::vector<std::string>{"one"}));
}

TEST_F(StlReader, BinaryIsOneSurfaceNamedAfterTheStem) {
    const Scene s = readStl(write("part.stl", binaryStl("exported by something", kFloor + kWall)));
    ASSERT_EQ(s.patches.size(), 4u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"part"}));
    EXPECT_EQ(s.vertices.size(), 6u);
    EXPECT_EQ(s.patches[3].normal, Vec3(1, 0, 0));
    EXPECT_EQ(s.patches[3].line, 0);
    // The same scene as the ASCII file, surfaces aside.
    const Scene a = readStl(write("squares.stl", kTwoSolids));
    for (size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(s.patches[k].vertexIds, a.patches[k].vertexIds) << k;
        EXPECT_EQ(s.patches[k].vertices, a.patches[k].vertices) << k;
    }
    // float32 coordinates arrive as doubles unchanged.
    std::vector<Triangle> odd = {{{{{0.1f, 0, 0}, {1, 0, 0}, {1, 1, 0}}}}};
    const Scene t = readStl(write("odd.stl", binaryStl("", odd)));
    EXPECT_EQ((t.origin + t.patches[0].vertices[0]).x, static_cast<double>(0.1f));
}

// Many CAD exporters begin the binary header with "solid": the bytes after it decide.
TEST_F(StlReader, BinaryHeaderBeginningWithSolid) {
    const Scene s = readStl(write("cad.stl", binaryStl("solid cad-part exported as binary", kFloor + kWall)));
    EXPECT_EQ(s.patches.size(), 4u);
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"cad"}));
    EXPECT_EQ(s.vertices.size(), 6u);
}

TEST_F(StlReader, DegenerateFacetsDroppedWithAWarning) {
    // Facet 2: collinear; facet 4: its third vertex is its first again.
    const std::string stl =
        "solid s\n"
        "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"
        "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\nendfacet\n"
        "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n"
        "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 0 0\nendloop\nendfacet\n"
        "endsolid s\n";
    const std::string path = write("degenerate.stl", stl);
    const Scene s = readStl(path);
    ASSERT_EQ(s.patches.size(), 2u);
    EXPECT_EQ(s.vertices.size(), 4u);  // the dropped facets' own vertex (2,0,0) is not kept
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0], path + ": dropped 2 degenerate facets (a repeated vertex after welding at tolerance " +
                                 "2.23607e-09, or zero area): 2 (line 9), 4 (line 23)");
}

TEST_F(StlReader, DegenerateFacetsListedUpToTenThenCounted) {
    std::vector<Triangle> triangles = kFloor;
    for (int k = 0; k < 12; ++k) triangles.push_back({{{{0, 0, 0}, {0.5f, 0.5f, 0}, {1, 1, 0}}}});
    const Scene s = readStl(write("many.stl", binaryStl("", triangles)));
    EXPECT_EQ(s.patches.size(), 2u);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("dropped 12 degenerate facets"), std::string::npos) << s.warnings[0];
    EXPECT_NE(s.warnings[0].find("): 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 and 2 more"), std::string::npos) << s.warnings[0];
}

TEST_F(StlReader, NormalsAgainstTheWindingWarnOnce) {
    std::vector<Triangle> triangles = kFloor + kWall;
    triangles[1].normal = {0, 0, -1};
    triangles[3].normal = {-1, 0, 0};
    triangles[2].normal = {std::numeric_limits<float>::quiet_NaN(), 0, 0};  // unusable: no disagreement
    const std::string path = write("flipped.stl", binaryStl("", triangles));
    const Scene s = readStl(path);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0], path + ": 2 facets' stored normal points against its vertex winding (the first: facet " +
                                 "2); the winding decides the front (STL vertices are counter-clockwise seen from "
                                 "outside)");
    EXPECT_EQ(s.patches[1].normal, Vec3(0, 0, 1));  // the winding's, not the stored one
}

TEST_F(StlReader, LoadSceneDispatchesOnTheExtension) {
    const Scene s = loadScene(write("UPPER.STL", binaryStl("", kFloor)));
    EXPECT_EQ(s.surfaces, (std::vector<std::string>{"UPPER"}));
    EXPECT_EQ(loadScene(write("lower.stl", kTwoSolids)).patches.size(), 4u);
    EXPECT_TRUE(isStlPath("a.Stl"));
    EXPECT_FALSE(isStlPath("a.stlx"));
}

// ---- malformed files: one per failure -----------------------------------------------------------

struct BadStl {
    std::string name;     // the test's name
    std::string bytes;    // the file
    int line;             // expected line (0: none, binary or the whole file)
    std::string message;  // the whole message after "file[:line]: "
};

std::string asciiFacet(const std::string& loop, const std::string& normal = "0 0 1") {
    return "facet normal " + normal + "\nouter loop\n" + loop + "endloop\nendfacet\n";
}
const std::string kGoodLoop = "vertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n";
const std::string kGoodFacet = asciiFacet(kGoodLoop);  // 7 lines

std::string truncated(std::string bytes, size_t size) {
    bytes.resize(size);
    return bytes;
}

std::vector<BadStl> badFiles() {
    const std::string three = binaryStl("", kFloor + std::vector<Triangle>{kWall[0]});  // 234 bytes
    std::vector<Triangle> nan = kFloor;
    nan[1].v[2][1] = std::numeric_limits<float>::quiet_NaN();
    std::vector<Triangle> inf = kFloor;
    inf[0].v[0][2] = -std::numeric_limits<float>::infinity();
    return {
        {"Empty", "", 0, "empty file: neither ASCII nor binary STL"},
        {"TruncatedBinary", truncated(three, 200), 0,
         "truncated binary STL: the header declares 3 facets (84 + 50 * 3 = 234 bytes) but the file has 200 "
         "bytes; data ends in facet 3 (2 whole facets)"},
        {"TruncatedBetweenFacets", truncated(three, 134), 0,
         "truncated binary STL: the header declares 3 facets (84 + 50 * 3 = 234 bytes) but the file has 134 "
         "bytes; data ends before facet 2 (1 whole facet)"},
        {"CountBelowSize", three + std::string(7, '\0'), 0,
         "binary STL size does not match its facet count: the header declares 3 facets (84 + 50 * 3 = 234 bytes) "
         "but the file has 241 bytes, 7 more after facet 3"},
        {"ShorterThanHeader", std::string(40, 'x'), 0,
         "binary STL of 40 bytes is shorter than its 80-byte header and 4-byte facet count"},
        {"SolidHeaderTruncatedBinary", truncated(binaryStl("solid part", kFloor), 150), 0,
         "truncated binary STL: the header declares 2 facets (84 + 50 * 2 = 184 bytes) but the file has 150 "
         "bytes; data ends in facet 2 (1 whole facet) (the file begins with 'solid' but byte 80 is not text, so "
         "it was read as binary STL)"},
        {"NoFacetsBinary", binaryStl("", {}), 0, "binary STL has 0 facets"},
        {"NanBinary", binaryStl("", nan), 0, "facet 2: vertex 3 has a non-finite coordinate (0, nan, 0)"},
        {"InfBinary", binaryStl("", inf), 0, "facet 1: vertex 1 has a non-finite coordinate (0, 0, -inf)"},
        {"NanAscii",
         "solid s\n" + kGoodFacet + asciiFacet("vertex 0 0 0\nvertex 1 nan 0\nvertex 1 1 0\n") + "endsolid\n", 12,
         "facet 2: coordinate 'nan' is NaN"},
        {"InfAscii", "solid s\n" + asciiFacet("vertex 0 0 -inf\nvertex 1 0 0\nvertex 1 1 0\n") + "endsolid\n", 4,
         "facet 1: coordinate '-inf' is infinite"},
        {"OverflowAscii", "solid s\n" + asciiFacet("vertex 0 0 1e400\nvertex 1 0 0\nvertex 1 1 0\n") + "endsolid\n", 4,
         "facet 1: number '1e400' is too large for a double"},
        {"BadNumber", "solid s\n" + asciiFacet("vertex 0 0 0\nvertex 1 zero 0\nvertex 1 1 0\n") + "endsolid\n", 5,
         "facet 1: expected a number, got 'zero'"},
        {"BadKeyword",
         "solid s\n" + kGoodFacet + kGoodFacet + asciiFacet("vertex 0 0 0\nvertx 1 0 0\nvertex 1 1 0\n") + "endsolid\n",
         19, "facet 3: expected 'vertex' or 'endloop', got 'vertx'"},
        {"MissingLoop", "solid s\nfacet normal 0 0 1\nvertex 0 0 0\n", 3, "facet 1: expected 'outer', got 'vertex'"},
        {"FourVertices", "solid s\n" + kGoodFacet + asciiFacet(kGoodLoop + "vertex 0 1 0\n") + "endsolid\n", 14,
         "facet 2 has a 4th vertex; STL facets are triangles of 3 vertices"},
        {"TwoVertices", "solid s\n" + asciiFacet("vertex 0 0 0\nvertex 1 0 0\n") + "endsolid\n", 6,
         "facet 1 has 2 vertices; STL facets are triangles of 3 vertices"},
        {"MissingEndsolid", "solid s\n" + kGoodFacet, 8,
         "expected 'facet' or 'endsolid' in solid 1, got the end of the file"},
        {"JunkAfterEndsolid", "solid s\n" + kGoodFacet + "endsolid s\nfacet\n", 10, "expected 'solid', got 'facet'"},
        {"NoFacetsAscii", "solid s\nendsolid s\n", 0, "no facets in any solid"},
        {"AllDegenerate", "solid s\n" + asciiFacet("vertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\n") + "endsolid\n", 0,
         "no valid facets: all 1 are degenerate (a repeated vertex after welding, or zero area)"},
    };
}

class StlReaderRejects : public testing::TestWithParam<BadStl> {};

TEST_P(StlReaderRejects, NamesFileLineFacetAndProblem) {
    const BadStl& c = GetParam();
    const std::string dir = test::makeTempDir("ff-stl-bad");
    const std::string path = dir + "/bad.stl";
    std::ofstream(path, std::ios::binary) << c.bytes;
    try {
        readStl(path);
        ADD_FAILURE() << c.name << " was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.line(), c.line) << e.what();
        EXPECT_EQ(e.message(), c.message);
        const std::string where = c.line > 0 ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
        EXPECT_EQ(std::string(e.what()), where + c.message);
    }
    std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Bad, StlReaderRejects, testing::ValuesIn(badFiles()),
                         [](const testing::TestParamInfo<BadStl>& p) { return p.param.name; });

TEST_F(StlReader, DirectoryIsNotAFile) {
    try {
        readStl(dir_);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), dir_ + ": cannot open file: it is a directory");
    }
}

}  // namespace
}  // namespace ff
