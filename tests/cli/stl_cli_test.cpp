// formfactor on STL input: two unit squares at 90 degrees sharing an edge, two triangles each, as
// ASCII (one solid per square) and as binary (one surface), against Howell C-14's closed form.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "analytic/catalogue.h"
#include "io/matrix_writer.h"
#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;

// F(floor -> wall) for unit squares on a shared edge at 90 degrees: Howell C-14 with W = H = 1,
// evaluated to 30 digits as 0.200043776075403154...
constexpr double kPerpendicularSquares = 0.2000437760754032;

// The floor z = 0 (normal +z) and the wall x = 0 (normal +x), counter-clockwise seen from the front.
const float kTriangles[4][3][3] = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}},
                                   {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                                   {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}},
                                   {{0, 0, 0}, {0, 1, 1}, {0, 0, 1}}};

std::string asciiStl() {
    std::string out;
    for (int square = 0; square < 2; ++square) {
        const std::string name = square == 0 ? "floor" : "wall";
        out += "solid " + name + "\n";
        for (int t = 2 * square; t < 2 * square + 2; ++t) {
            out += "  facet normal 0 0 0\n    outer loop\n";
            for (const auto& v : kTriangles[t])
                out += "      vertex " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
                       std::to_string(v[2]) + "\n";
            out += "    endloop\n  endfacet\n";
        }
        out += "endsolid " + name + "\n";
    }
    return out;
}

// Header "solid ..." as many exporters write it; zero normals; attribute 0.
std::string binaryStl() {
    std::string out = "solid squares (binary)";
    out.resize(80, ' ');
    const auto u32 = [&](uint32_t x) {
        for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((x >> (8 * k)) & 0xFF));
    };
    u32(4);
    for (const auto& t : kTriangles) {
        for (int k = 0; k < 3; ++k) u32(0);
        for (const auto& v : t)
            for (const float c : v) u32(std::bit_cast<uint32_t>(c));
        out.append(2, '\0');
    }
    return out;
}

class StlCli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-stl-cli"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string write(const std::string& name, const std::string& bytes) const {
        std::ofstream(path(name), std::ios::binary) << bytes;
        return path(name);
    }
    test::CommandResult ff(const std::string& args) const { return test::runCommand(kExe + " " + args); }
    std::string dir_;
};

TEST_F(StlCli, AsciiSolidsBySurface) {
    const std::string stl = write("squares.stl", asciiStl());
    const auto r = ff("compute " + stl + " --method exact --by-surface --quiet --output " + path("S.csv"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Matrix s = readMatrix(path("S.csv"));
    ASSERT_EQ(s.n, 2u);
    // Within 1e-9 of the constant, and 1e-12 relative of the catalogue's binary128 closed form (the exact
    // method's stated 1e-13, with room for summing four triangle pairs).
    EXPECT_NEAR(s(0, 1), kPerpendicularSquares, 1e-9);
    EXPECT_LE(test::relativeError(s(0, 1), catalogue::perpendicularSharedEdge(1, 1, 1)), 1e-12);
    EXPECT_NEAR(s(1, 0), kPerpendicularSquares, 1e-9);  // equal areas: reciprocity
    EXPECT_EQ(s(0, 0), 0.0);
}

// Binary STL is one surface, so the per-patch matrices are compared: the same 4 triangles in the
// same order, float32 coordinates that are exact in both files.
TEST_F(StlCli, BinaryMatchesAscii) {
    const std::string ascii = write("squares.stl", asciiStl()), binary = write("squares_bin.STL", binaryStl());
    ASSERT_EQ(ff("compute " + ascii + " --method exact --quiet --output " + path("A.csv")).exitCode, 0);
    const auto r = ff("compute " + binary + " --method exact --quiet --output " + path("B.csv"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Matrix a = readMatrix(path("A.csv")), b = readMatrix(path("B.csv"));
    ASSERT_EQ(a.n, 4u);
    ASSERT_EQ(b.n, 4u);
    for (size_t i = 0; i < 4; ++i)
        for (size_t j = 0; j < 4; ++j) EXPECT_NEAR(b(i, j), a(i, j), 1e-12) << i << "," << j;
    // Floor triangles (area 1/2 each) to the wall: together the closed form.
    const double floorToWall = 0.5 * (a(0, 2) + a(0, 3) + a(1, 2) + a(1, 3));
    EXPECT_NEAR(floorToWall, kPerpendicularSquares, 1e-9);
}

// The reader's warnings reach stderr and the report: a degenerate facet added as facet 5.
TEST_F(StlCli, ReaderWarningsAreReported) {
    std::string stl = asciiStl();
    stl.insert(stl.rfind("endsolid"),
               "  facet normal 0 0 0\n    outer loop\n      vertex 0 0 0\n      vertex 0 0.5 0.5\n"
               "      vertex 0 1 1\n    endloop\n  endfacet\n");
    const std::string path5 = write("sliver.stl", stl);
    const auto r =
        ff("compute " + path5 + " --method exact --quiet --output " + path("F.csv") + " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("warning: " + path5 + ": dropped 1 degenerate facet"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("zero area): 5 (line 32)"), std::string::npos) << r.err;
    EXPECT_EQ(readMatrix(path("F.csv")).n, 4u);
    std::ifstream report(path("r.json"));
    const std::string json{std::istreambuf_iterator<char>(report), std::istreambuf_iterator<char>()};
    EXPECT_NE(json.find("dropped 1 degenerate facet"), std::string::npos);
}

TEST_F(StlCli, TruncatedBinaryExitsWithTheFacet) {
    std::string bytes = binaryStl();
    bytes.resize(200);
    const std::string stl = write("cut.stl", bytes);
    const auto r = ff("compute " + stl + " --method exact --quiet --output " + path("F.csv"));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find(stl + ": truncated binary STL: the header declares 4 facets"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("data ends in facet 3"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("F.csv")));
}

}  // namespace
}  // namespace ff
