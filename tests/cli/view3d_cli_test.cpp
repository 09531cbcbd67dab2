// End-to-end: `formfactor view3d` as a drop-in for `View3D IN.vs3 OUT`, `convert` to .vs3, and
// `compute` on .vs3 input with --output-format.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "analytic/catalogue.h"
#include "io/matrix_writer.h"
#include "io/view3d_file.h"
#include "io/vs3_reader.h"
#include "io/vs3_writer.h"
#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;
const std::string kVs3 = std::string(FF_TEST_DATA_DIR) + "/vs3";

test::CommandResult ff(const std::string& args) {
    return test::runCommand(kExe + " " + args);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class View3DCli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-v3cli"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

// The manual's cube: header as View3D writes it, F14 and F12 against C-11 and C-14 (the exact method
// reproduces closed forms to ~1e-15; the enclosure normalisation moves them by rounding only).
TEST_F(View3DCli, CubeLikeView3D) {
    const auto r = ff("view3d " + kVs3 + "/cube.vs3 " + path("cube.out") + " --method exact");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("6 surfaces, text, enclosure"), std::string::npos) << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;  // a convex room: nothing for the unoccluded method to miss
    const auto o = ff("view3d " + kVs3 + "/obstruction.vs3 " + path("o.out") + " --quiet --method exact");
    ASSERT_EQ(o.exitCode, 0) << o.err;
    EXPECT_NE(o.err.find("warning: the model has O (obstruction) surfaces; --method exact ignores visibility"),
              std::string::npos)
        << o.err;
    EXPECT_EQ(slurp(path("cube.out")).rfind("View3D 3.2 0 1 0 6            \n", 0), 0u);
    const View3DFile f = readView3DFile(path("cube.out"));
    ASSERT_EQ(f.f.n, 6u);
    EXPECT_LE(test::relativeError(f.f(0, 3), catalogue::parallelAlignedRectangles(1, 1, 1)), 1e-13);
    EXPECT_LE(test::relativeError(f.f(0, 1), catalogue::perpendicularSharedEdge(1, 1, 1)), 1e-13);
    EXPECT_EQ(f.emissivity, std::vector<double>(6, 0.5));
    // The default method, adaptive, to the file's eps (View3D's default 1e-4), absolute per entry.
    const auto a = ff("view3d " + kVs3 + "/cube.vs3 " + path("cube-adaptive.out") + " --quiet");
    ASSERT_EQ(a.exitCode, 0) << a.err;
    const View3DFile fa = readView3DFile(path("cube-adaptive.out"));
    ASSERT_EQ(fa.f.n, 6u);
    EXPECT_NEAR(fa.f(0, 3), catalogue::parallelAlignedRectangles(1, 1, 1), 1e-4);
    EXPECT_NEAR(fa.f(0, 1), catalogue::perpendicularSharedEdge(1, 1, 1), 1e-4);
}

// convert keeps View3D's numbering, so view3d on the converted file equals compute on the scene
// (one output row per patch; relative 1e-15: F is recovered from A_i F_ij by one division).
TEST_F(View3DCli, ConvertThenView3DEqualsCompute) {
    const std::string scene = "'builtin:coaxial-disks?n=6&h=0.5'";
    ASSERT_EQ(ff("convert " + scene + " " + path("d.vs3")).exitCode, 0);
    const Vs3Model m = readVs3(path("d.vs3"));
    EXPECT_EQ(m.surfaces.size(), 4u);  // two hexagons, each a quadrilateral and a combined one
    const auto v = ff("view3d " + path("d.vs3") + " " + path("d.out") + " --threads 2 --quiet --decimals -1");
    ASSERT_EQ(v.exitCode, 0) << v.err;
    EXPECT_TRUE(v.out.empty()) << v.out;
    ASSERT_EQ(ff("compute " + scene + " --quiet --output " + path("d.csv")).exitCode, 0);
    const Matrix expected = readMatrix(path("d.csv"));
    const View3DFile got = readView3DFile(path("d.out"));
    ASSERT_EQ(got.f.n, expected.n);
    for (size_t k = 0; k < expected.values.size(); ++k)
        EXPECT_NEAR(got.f.values[k], expected.values[k], 1e-15 * std::max(1.0, expected.values[k]));

    // By default the factors are rounded 2 places below the file's eps (1e-4: 6 decimals), trailing
    // zeros dropped: each within 5e-7 of the full value, and no factor written with more digits.
    ASSERT_EQ(ff("view3d " + path("d.vs3") + " " + path("r.out") + " --quiet").exitCode, 0);
    const View3DFile rounded = readView3DFile(path("r.out"));
    for (size_t k = 0; k < expected.values.size(); ++k)
        EXPECT_NEAR(rounded.f.values[k], expected.values[k], 5e-7 + 1e-16);
    std::ifstream text(path("r.out"));
    std::string line;
    for (int k = 0; k < 2; ++k) std::getline(text, line);  // header, areas
    size_t fields = 0;
    for (size_t row = 0; row < expected.n && std::getline(text, line); ++row) {
        std::istringstream numbers(line);
        for (std::string field; numbers >> field; ++fields) {
            const size_t dot = field.find('.');
            EXPECT_TRUE(dot == std::string::npos || field.size() - dot - 1 <= 6) << field;
        }
    }
    EXPECT_EQ(fields, expected.values.size());
}

TEST_F(View3DCli, ComputeOnVs3WithView3DFormat) {
    const auto r = ff("compute " + kVs3 + "/window.vs3 --quiet --output " + path("F.txt") + " --output-format view3d");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const View3DFile f = readView3DFile(path("F.txt"));
    // One row per patch; the window replaces its wall where they overlap, so the wall's row and area
    // are its net part's (core/coincidence.h), as in `formfactor view3d`.
    ASSERT_EQ(f.f.n, 3u);
    EXPECT_EQ(f.area, (std::vector<double>{2.0, 1.5, 0.5}));
    // Per surface (one patch each here) the areas are the same net ones.
    const auto g = ff("compute " + kVs3 + "/window.vs3 --quiet --by-surface --output " + path("G.out") +
                      " --output-format view3d");
    ASSERT_EQ(g.exitCode, 0) << g.err;
    EXPECT_EQ(readView3DFile(path("G.out")).area, f.area);
    EXPECT_EQ(f.emissivity, (std::vector<double>{0.9, 0.9, 0.8}));
    EXPECT_EQ(f.encl, 0);
    // Without --output-format an unknown extension is refused before any work, naming the option.
    const auto bad = ff("compute " + kVs3 + "/window.vs3 --quiet --output " + path("G.txt"));
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("--output-format"), std::string::npos) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(path("G.txt")));
}

TEST_F(View3DCli, RowModeWritesTheRow) {
    std::string text = slurp(kVs3 + "/window.vs3");
    text.replace(text.find("C encl=0"), 8, "C row=1 col=3");
    std::ofstream(path("row.vs3")) << text;
    const auto r = ff("view3d " + path("row.vs3") + " " + path("row.out"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string out = slurp(path("row.out"));
    EXPECT_EQ(out.rfind("F[1][3] = 0.06195", 0), 0u) << out;
    EXPECT_EQ(r.out, out);
}

// A file as Windows editors and old Macs leave it (CRLF, a lone CR, tabs) with a control word View3D
// does not know reads as the clean file: the same model, the same output file byte for byte, and
// the warning on stderr naming file, line and word.
TEST_F(View3DCli, LineEndsTabsAndUnknownControlWordsChangeNothing) {
    const std::string clean = slurp(kVs3 + "/cube.vs3");
    std::string messy;
    for (const char c : clean) {
        if (c == '\n')
            messy += "\r\n";
        else
            messy.push_back(c == ' ' && messy.rfind('\n') != std::string::npos ? '\t' : c);  // not in the title
    }
    const size_t control = messy.find("C\tencl=1"), format = messy.find("\r\nF\t3");
    ASSERT_TRUE(control < format && format != std::string::npos);
    messy.erase(format + 1, 1);  // a lone CR ends the C line
    messy.insert(control + 2, "foo=3\t");
    std::ofstream(path("messy.vs3"), std::ios::binary) << messy;
    EXPECT_EQ(formatVs3(readVs3(path("messy.vs3"))), formatVs3(readVs3(kVs3 + "/cube.vs3")));

    const auto a = ff("view3d " + kVs3 + "/cube.vs3 " + path("clean.out") + " --quiet");
    const auto b = ff("view3d " + path("messy.vs3") + " " + path("messy.out") + " --quiet");
    ASSERT_EQ(a.exitCode, 0) << a.err;
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_TRUE(a.err.empty()) << a.err;
    std::string warning = "warning: ";  // piecewise: GCC 12's false -Wrestrict on "literal" + std::string
    warning += path("messy.vs3");
    warning += ":2: unknown control word 'foo'";
    EXPECT_EQ(b.err, warning +
                         " ignored with the word after it, '3', as View3D does; View3D's control words: eps, maxU, "
                         "maxO, minO, row, col, encl, emit, out, list, prjD\n");
    EXPECT_EQ(slurp(path("messy.out")), slurp(path("clean.out")));
    // compute prints the reader's warnings too.
    const auto c = ff("compute " + path("messy.vs3") + " --quiet --output " + path("F.csv"));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    EXPECT_NE(c.err.find(warning), std::string::npos) << c.err;
}

// A non-planar quadrilateral is projected with a warning giving its distance off plane, from both
// commands; the F 3a form of View3D's L-shaped room gives the F 3 form's output.
TEST_F(View3DCli, WarningsAndF3a) {
    const std::string warped = kVs3 + "/nonplanar.vs3";
    std::string expected = "warning: ";
    expected += warped;
    expected += ":7: non-planar polygon: vertex 3 of 4 is 0.0249377 from its";
    const auto v = ff("view3d " + warped + " " + path("w.out") + " --quiet");
    ASSERT_EQ(v.exitCode, 0) << v.err;
    EXPECT_EQ(v.err.rfind(expected, 0), 0u) << v.err;
    const auto c = ff("compute " + warped + " --quiet --output " + path("w.csv"));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    EXPECT_EQ(c.err.rfind(expected, 0), 0u) << c.err;
    const auto f3 = ff("view3d " + kVs3 + "/view3d/test4.vs3 " + path("f3.out") + " --quiet --method exact");
    const auto f3a = ff("view3d " + kVs3 + "/view3d/test4a.vs3 " + path("f3a.out") + " --quiet --method exact");
    ASSERT_EQ(f3.exitCode, 0) << f3.err;
    ASSERT_EQ(f3a.exitCode, 0) << f3a.err;
    EXPECT_EQ(slurp(path("f3a.out")), slurp(path("f3.out")));
}

// The stated error the summary prints ("stated error max X per entry"), or -1 when it is missing.
double statedError(const std::string& out) {
    const std::string key = "stated error max ";
    const size_t at = out.find(key);
    return at == std::string::npos ? -1.0 : std::stod(out.substr(at + key.size()));
}

// By default obstructed pairs stop at View3D's own test (each element's estimate within eps · min
// area) and the summary says so with the stated error; --obstructed-test sum makes eps a bound on
// every entry. On the IEA L-shaped room (eps 1e-6, obstructed pairs; written without encl and emit,
// so the output is F with its combinations): the sum's stated error is at most eps, the default's is
// larger (measured 1.8e-5), and the two outputs agree within three times the two stated errors (cmb
// sums up to three surfaces' columns; measured 1.6e-7).
TEST_F(View3DCli, ObstructedTestIsView3DsByDefaultAndSumOnRequest) {
    std::string text = slurp(kVs3 + "/view3d/test4.vs3");
    const std::string controls = "C  encl=1 list=1 eps=1.0e-6 emit=1 out=1";
    ASSERT_NE(text.find(controls), std::string::npos);
    text.replace(text.find(controls), controls.size(), "C eps=1.0e-6");
    const std::string in = path("room.vs3");
    std::ofstream(in) << text;
    const auto element = ff("view3d " + in + " " + path("e.out") + " --decimals -1");
    const auto sum = ff("view3d " + in + " " + path("s.out") + " --decimals -1 --obstructed-test sum");
    ASSERT_EQ(element.exitCode, 0) << element.err;
    ASSERT_EQ(sum.exitCode, 0) << sum.err;
    EXPECT_NE(element.out.find("obstructed test element"), std::string::npos) << element.out;
    const double statedElement = statedError(element.out), statedSum = statedError(sum.out);
    EXPECT_GT(statedSum, 0.0) << sum.out;
    EXPECT_LE(statedSum, 1e-6) << sum.out;
    EXPECT_GT(statedElement, statedSum) << element.out;
    const View3DFile e = readView3DFile(path("e.out")), s = readView3DFile(path("s.out"));
    ASSERT_EQ(e.f.n, 8u);
    ASSERT_EQ(s.f.n, 8u);
    double worst = 0.0;
    for (size_t k = 0; k < e.f.values.size(); ++k) worst = std::max(worst, std::abs(e.f.values[k] - s.f.values[k]));
    EXPECT_LE(worst, 3.0 * (statedElement + statedSum));
    const auto bad = ff("view3d " + in + " " + path("b.out") + " --obstructed-test rows");
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("--obstructed-test"), std::string::npos) << bad.err;
    // compute takes the same choice for adaptive (default sum) and refuses it for other methods.
    const auto other = ff("compute builtin:cube --quiet --method exact --obstructed-test element");
    EXPECT_EQ(other.exitCode, 2);
    EXPECT_NE(other.err.find("--obstructed-test"), std::string::npos) << other.err;
}

TEST_F(View3DCli, BadInputNamesFileAndLineAndLeavesNoOutput) {
    const std::string bad = kVs3 + "/bad/nonconvex.vs3";
    const auto r = ff("view3d " + bad + " " + path("x.out"));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find(bad + ":7: non-convex quadrilateral"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("x.out")));
    const auto c = ff("convert builtin:cube " + path("cube.obj"));
    EXPECT_EQ(c.exitCode, 2);
    EXPECT_NE(c.err.find("must end in .vs3"), std::string::npos) << c.err;
    const auto m = ff("view3d " + kVs3 + "/cube.vs3 " + path("x.out") + " --method hemicube");
    EXPECT_EQ(m.exitCode, 2);
}

// The drop-in's common command lines (INPUT OUTPUT with --quiet and --threads) skip CLI11 (cli/commands.h
// parseView3DQuick); they must mean what CLI11 makes of them, and every other form stays CLI11's, errors
// included.
TEST_F(View3DCli, CommonCommandLinesParseAsCli11Does) {
    const std::string in = kVs3 + "/view3d/test4.vs3";
    const auto quick = ff("view3d " + in + " " + path("quick.out"));
    ASSERT_EQ(quick.exitCode, 0) << quick.err;
    EXPECT_NE(quick.out.find("pairs "), std::string::npos) << quick.out;
    const auto quiet = ff("view3d --quiet " + in + " " + path("quiet.out") + " --threads=1");
    ASSERT_EQ(quiet.exitCode, 0) << quiet.err;
    EXPECT_EQ(quiet.out, "");
    const auto spaced = ff("view3d " + in + " --threads 2 " + path("spaced.out") + " --quiet");
    ASSERT_EQ(spaced.exitCode, 0) << spaced.err;
    EXPECT_EQ(spaced.out, "");
    // Through CLI11 (an option the quick form does not take), the same bytes.
    const auto full = ff("view3d " + in + " " + path("full.out") + " --method adaptive --quiet");
    ASSERT_EQ(full.exitCode, 0) << full.err;
    for (const char* name : {"quick.out", "quiet.out", "spaced.out"})
        EXPECT_EQ(slurp(path(name)), slurp(path("full.out"))) << name;
    // CLI11's errors: a count out of range, a repeated option, a missing or an extra positional.
    for (const std::string& args :
         {in + " " + path("x.out") + " --threads 2000", in + " " + path("x.out") + " --threads 1 --threads 2",
          in + " " + path("x.out") + " --threads", in, in + " " + path("x.out") + " " + path("y.out")}) {
        const auto r = ff("view3d " + args);
        EXPECT_EQ(r.exitCode, 2) << args;
        EXPECT_NE(r.err.find("Run with --help"), std::string::npos) << args << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(path("x.out"))) << args;
    }
}

}  // namespace
}  // namespace ff
