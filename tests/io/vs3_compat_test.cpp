// What View3D 3.2 reads, read as it reads it (io/vs3_reader.h, docs/view3d.md): View3D's own example
// files (tests/data/vs3/view3d, CRLF as shipped), F 3a against the equivalent F 3 file, line ends,
// tabs and comments, records over several lines, and what View3D only warns about.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "view3d/view3d.h"
#include "io/vs3_reader.h"
#include "io/vs3_writer.h"

namespace ff {
namespace {

const std::string kData = std::string(FF_TEST_DATA_DIR) + "/vs3";

Vs3Model parse(const std::string& text, const ReadOptions& options = {}) {
    std::istringstream in(text);
    return parseVs3(in, "memory.vs3", options);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The warnings that contain `part`.
size_t warningsWith(const Vs3Model& m, const std::string& part) {
    return size_t(std::count_if(m.scene.warnings.begin(), m.scene.warnings.end(),
                                [&](const std::string& w) { return w.find(part) != std::string::npos; }));
}

std::string allWarnings(const Vs3Model& m) {
    std::string out;
    for (const std::string& w : m.scene.warnings) out += w + "\n";
    return out;
}

// Two models read the same: the .vs3 text formatVs3 writes (title, every control, vertices to the
// last bit, surfaces) and the scenes' patches.
void expectSameModel(const Vs3Model& a, const Vs3Model& b) {
    EXPECT_EQ(formatVs3(a), formatVs3(b));
    ASSERT_EQ(a.scene.patches.size(), b.scene.patches.size());
    for (size_t k = 0; k < a.scene.patches.size(); ++k) {
        EXPECT_EQ(a.scene.patches[k].vertexIds, b.scene.patches[k].vertexIds) << k;
        EXPECT_EQ(a.scene.patches[k].vertices, b.scene.patches[k].vertices) << k;
    }
}

// The View3D manual's cube, clean.
const std::string kCube =
    "T The unit cube\n"
    "C encl=1 eps=1e-5\n"
    "F 3\n"
    "! # x y z\n"
    "V 1 0 0 0\nV 2 1 0 0\nV 3 1 1 0\nV 4 0 1 0\nV 5 0 0 1\nV 6 1 0 1\nV 7 1 1 1\nV 8 0 1 1\n"
    "S 1 1 2 3 4 0 0 0.5 zeq0\nS 2 1 4 8 5 0 0 0.5 xeq0\nS 3 1 5 6 2 0 0 0.5 yeq0\n"
    "S 4 7 6 5 8 0 0 0.5 zeq1\nS 5 7 3 2 6 0 0 0.5 xeq1\nS 6 7 8 4 3 0 0 0.5 yeq1\n"
    "End of data\n";

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

// ---- line ends, separators, comments --------------------------------------------------------

TEST(Vs3Compat, LineEndsTabsAndCommentsReadAsTheCleanFile) {
    const Vs3Model clean = parse(kCube);
    EXPECT_TRUE(clean.scene.warnings.empty()) << allWarnings(clean);
    const std::string crlf = replaceAll(kCube, "\n", "\r\n");
    const std::string cr = replaceAll(kCube, "\n", "\r");
    // Mixed: CRLF, lone CR and LF; tabs and commas between words, blank and comment lines, comments
    // after data.
    std::string mixed = replaceAll(replaceAll(kCube, " ", "\t"), "V\t2", "V,2");
    mixed = replaceAll(mixed, "T\tThe\tunit\tcube", "T\tThe unit cube");  // a title is its line as written
    mixed = replaceAll(mixed, "S\t3", "\r\n  / a comment line\r\nS\t3");
    mixed = replaceAll(mixed, "zeq1\n", "zeq1\t! after data\r");
    mixed = replaceAll(mixed, "\nV\t5", "\r\n\r\n\t\nV\t5");
    for (const std::string& text : {crlf, cr, mixed}) {
        const Vs3Model m = parse(text);
        EXPECT_EQ(m.title, "The unit cube");
        EXPECT_EQ(m.controls.eps, 1e-5);
        EXPECT_TRUE(m.scene.warnings.empty()) << allWarnings(m);
        expectSameModel(m, clean);
    }
    // Line numbers count CRLF once and a lone CR as a line end.
    EXPECT_EQ(parse(crlf).surfaces[3].line, clean.surfaces[3].line);
    EXPECT_EQ(parse(cr).surfaces[3].line, clean.surfaces[3].line);
    // An unknown control word: a warning naming file, line and word; the rest of the C line is read.
    const Vs3Model warned = parse(replaceAll(crlf, "C encl=1", "C\tfoo=3\tencl=1"));
    ASSERT_EQ(warned.scene.warnings.size(), 1u) << allWarnings(warned);
    EXPECT_EQ(warned.scene.warnings[0].rfind("memory.vs3:2: unknown control word 'foo' ignored", 0), 0u)
        << warned.scene.warnings[0];
    expectSameModel(warned, clean);
}

TEST(Vs3Compat, StarEndsTheDataAnywhereAWordStarts) {
    const Vs3Model m = parse(replaceAll(kCube, "End of data\n", "*\nS 7 what follows is not read\n"));
    EXPECT_EQ(m.surfaces.size(), 6u);
    // T and C take their line as written: a * there is part of the title.
    EXPECT_EQ(parse(replaceAll(kCube, "T The unit cube", "T cube * 2 ! kept")).title, "cube * 2 ! kept");
}

// ---- what View3D only warns about ------------------------------------------------------------

TEST(Vs3Compat, ControlWordsAsView3DReadsThem) {
    const Vs3Model m = parse(replaceAll(kCube, "C encl=1 eps=1e-5",
                                        "C encl=1 eps=0 maxU=-3 maxO=2 minO=-1 row=-1 list=9 maxV=300 prjD=1\n"
                                        "C ! no comments on a C line"));
    EXPECT_EQ(m.controls.eps, 1e-6) << allWarnings(m);  // eps <= 0: View3D's useful floor
    EXPECT_EQ(m.controls.maxU, 4);
    EXPECT_EQ(m.controls.maxO, 4);
    EXPECT_EQ(m.controls.minO, 0);
    EXPECT_EQ(m.controls.row, 0);
    EXPECT_EQ(m.controls.list, 9);
    EXPECT_EQ(m.controls.prjD, 1);
    EXPECT_EQ(warningsWith(m, "memory.vs3:2: eps=0 is no convergence limit"), 1u) << allWarnings(m);
    EXPECT_EQ(warningsWith(m, "maxU=-3 is raised to 4"), 1u);
    EXPECT_EQ(warningsWith(m, "maxO=2 is raised to 4"), 1u);
    EXPECT_EQ(warningsWith(m, "row=-1 is read as 0"), 1u);
    EXPECT_EQ(warningsWith(m, "control word 'maxV' (View3D 3.3's polygon buffer size)"), 1u);
    // View3D reads "!" as a control word and the word after it as its value.
    EXPECT_EQ(warningsWith(m, "memory.vs3:3: unknown control word '!' ignored with the word after it, 'no'"), 1u);
    EXPECT_EQ(warningsWith(m, "unknown control word 'comments' ignored with the word after it, 'on'"), 1u);
    EXPECT_EQ(m.scene.warnings.size(), 9u) << allWarnings(m);
}

TEST(Vs3Compat, EpsuAndEpsoGiveTheSmallestTolerance) {
    const Vs3Model m = parse(replaceAll(kCube, "C encl=1 eps=1e-5", "C encl=1 epsu=2e-5 eps=1e-4 EPSO=3e-6"));
    EXPECT_EQ(m.controls.eps, 3e-6);
    EXPECT_EQ(warningsWith(m, "'epsu' is no control word of View3D 3.2 to 3.5"), 1u) << allWarnings(m);
    EXPECT_EQ(warningsWith(m, "'EPSO' is no control word"), 1u);
    EXPECT_EQ(parse(replaceAll(kCube, "eps=1e-5", "epsu=1e-3")).controls.eps, 1e-3);
    // As John Pye's copy of the manual's example has them: U+2011 for the minus, not a number. View3D
    // ignores both words anyway; so does formfactor, with a warning.
    const Vs3Model pinney =
        parse(replaceAll(kCube, "C encl=1 eps=1e-5", "C encl=1 list=2 epsu=1.e\u20114 epso=1.e\u20114 maxu=8"));
    EXPECT_EQ(pinney.controls.eps, 1e-4);
    EXPECT_EQ(pinney.controls.maxU, 8);
    EXPECT_EQ(warningsWith(pinney, "control word 'epsu' ignored: '1.e\u20114' is not a number"), 1u)
        << allWarnings(pinney);
}

TEST(Vs3Compat, UnknownRecordsAndTrailingWordsAreSkippedWithAWarning) {
    std::string text = replaceAll(kCube, "S 2 1 4 8 5 0 0 0.5 xeq0", "S 2 1 4 8 5 0 0 0.5 x eq 0");
    text = replaceAll(text, "V 3 1 1 0", "V 3 1 1 0 7");
    text = replaceAll(text, "F 3\n", "F 3 3a\nQ 1 2 3\n# a shell comment\n");
    text = replaceAll(text, "End of data", "O 7 1 2 6 5 3 0 0.2 blocker extra\nO 8 1 2 6 5 1 0 0.2 pane\nEnd");
    const Vs3Model m = parse(text);
    EXPECT_EQ(m.surfaces.size(), 8u);
    EXPECT_EQ(m.surfaces[1].name, "x");
    EXPECT_EQ(m.vertices[2], Vec3(1, 1, 0));
    EXPECT_EQ(m.surfaces[6].name, "obstruction7");  // a tail that is no "base cmb emit name"
    EXPECT_EQ(m.surfaces[7].name, "pane");
    EXPECT_EQ(m.surfaces[7].base, 0);  // View3D never reads an O surface's base
    EXPECT_EQ(warningsWith(m, "memory.vs3:3: '3a' after the F record ignored"), 1u) << allWarnings(m);
    EXPECT_EQ(warningsWith(m, "memory.vs3:4: unknown record 'Q': line skipped"), 1u);
    EXPECT_EQ(warningsWith(m, "memory.vs3:5: unknown record '#'"), 1u);
    EXPECT_EQ(warningsWith(m, "'7' after V 3 ignored"), 1u);
    EXPECT_EQ(warningsWith(m, "'eq 0' after the name of S 2 (a name is one word) ignored"), 1u);
    EXPECT_EQ(warningsWith(m, "'3 0 0.2 blocker extra' after O 7 ignored"), 1u);
    EXPECT_EQ(warningsWith(m, "base 1 and cmb 0 of obstruction surface 8 ignored"), 1u);
    EXPECT_EQ(m.scene.warnings.size(), 7u) << allWarnings(m);
}

TEST(Vs3Compat, RecordsRunOverLinesAsView3DReadsThem) {
    std::string text = replaceAll(kCube, "V 2 1 0 0", "V 2\n 1 0\n ! a comment between fields\n 0");
    text = replaceAll(text, "S 3 1 5 6 2 0 0 0.5 yeq0", "S 3 1 5 6 2\n 0 0 0.5 yeq0");
    const Vs3Model m = parse(text);
    expectSameModel(m, parse(kCube));
    EXPECT_EQ(warningsWith(m, "memory.vs3:7: V 2 continues on this line"), 1u) << allWarnings(m);
    EXPECT_EQ(warningsWith(m, "S 3 continues on this line"), 1u);
    EXPECT_EQ(m.surfaces[2].line, 18);  // the record's first line
    EXPECT_EQ(m.scene.warnings.size(), 2u) << allWarnings(m);
}

TEST(Vs3Compat, AMissingLastNameIsWarnedNotRead) {
    // View3D would read "End" as the name (and at the end of the file an empty one).
    const Vs3Model m = parse(replaceAll(kCube, "0.5 yeq1\n", "0.5\n"));
    EXPECT_EQ(m.surfaces[5].name, "surface6");
    EXPECT_EQ(warningsWith(m,
                           "memory.vs3:18: S 6 has no name (View3D would read the next line's 'End' as its "
                           "name): named 'surface6'"),
              1u)
        << allWarnings(m);
    const Vs3Model atEnd = parse(replaceAll(kCube, "0.5 yeq1\nEnd of data\n", "0.5"));
    EXPECT_EQ(atEnd.surfaces[5].name, "surface6");
}

TEST(Vs3Compat, RecordWordsAreTheirFirstLetter) {
    std::string text = replaceAll(kCube, "T The", "Title The");
    text = replaceAll(text, "V 1 ", "Vertex 1 ");
    text = replaceAll(text, "S 1 ", "Surface 1 ");
    text = replaceAll(text, "S 2 ", "S2 2 ");
    const Vs3Model m = parse(text);
    EXPECT_EQ(m.title, "The unit cube");
    expectSameModel(m, parse(kCube));
    ASSERT_EQ(m.scene.warnings.size(), 1u) << allWarnings(m);  // only the word glued to a number
    EXPECT_NE(m.scene.warnings[0].find("memory.vs3:14: record word 'S2' is read as S"), std::string::npos);
}

TEST(Vs3Compat, TheLastFRecordDecidesWhereverItIs) {
    const Vs3Model m = parse(replaceAll(replaceAll(kCube, "F 3\n", ""), "End of data", "F 3\nEnd of data"));
    expectSameModel(m, parse(kCube));
    EXPECT_TRUE(m.scene.warnings.empty()) << allWarnings(m);
    const Vs3Model twice = parse(replaceAll(kCube, "F 3\n", "F 3a\nF 3\n"));
    EXPECT_EQ(warningsWith(twice, "memory.vs3:4: F 3 after F 3a on line 3: the last F record decides"), 1u)
        << allWarnings(twice);
}

// ---- non-planar polygons ----------------------------------------------------------------------

TEST(Vs3Compat, NonPlanarPolygonsAreProjectedUnlessStrict) {
    const std::string path = kData + "/nonplanar.vs3";
    const Vs3Model m = readVs3(path);
    ASSERT_EQ(m.scene.warnings.size(), 1u);
    EXPECT_EQ(m.scene.warnings[0].rfind(path + ":7: non-planar polygon: vertex", 0), 0u) << m.scene.warnings[0];
    EXPECT_NE(m.scene.warnings[0].find("0.0249377 from its best-fit plane"), std::string::npos) << m.scene.warnings[0];
    // The model lists the moved vertices after the V records, so the patch's ids index it.
    for (const int id : m.scene.patches[0].vertexIds) ASSERT_LT(size_t(id), m.vertices.size());
    EXPECT_GT(m.vertices.size(), 4u);
    const Vs3Model back = parse(formatVs3(m));
    EXPECT_TRUE(back.scene.warnings.empty()) << allWarnings(back);  // written planar
    EXPECT_NEAR(back.scene.patches[0].area, m.scene.patches[0].area, 1e-15);
    try {
        ReadOptions strict;
        strict.strictPlanarity = true;
        readVs3(path, strict);
        FAIL() << "accepted with strict planarity";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 7);
        EXPECT_NE(std::string(e.what()).find("non-planar polygon"), std::string::npos) << e.what();
    }
}

// A window warped ±ε about its wall's plane (4e-5 of its radius, four times View3D's coplanarity
// tolerance): projected onto its best-fit plane, the wall's own, it passes View3D's subsurface tests.
TEST(Vs3Compat, SubsurfaceChecksSeeTheProjectedPolygon) {
    const std::string text =
        "F 3\nV 1 0 0 0\nV 2 2 0 0\nV 3 2 0 1\nV 4 0 0 1\n"
        "V 5 0.5 2.24e-5 0.25\nV 6 1.5 -2.24e-5 0.25\nV 7 1.5 2.24e-5 0.75\nV 8 0.5 -2.24e-5 0.75\n"
        "V 9 0 3 0\nV 10 0 3 1\nV 11 2 3 1\nV 12 2 3 0\n"
        "S 1 1 4 3 2 0 0 0.9 wall\nS 2 5 8 7 6 1 0 0.9 window\nS 3 9 12 11 10 0 0 0.9 opposite\n";
    const Vs3Model m = parse(text);
    EXPECT_EQ(warningsWith(m, "memory.vs3:15: non-planar polygon"), 1u) << allWarnings(m);
    for (const Vec3& v : m.scene.patches[1].vertices) EXPECT_NEAR(v.y + m.scene.origin.y, 0.0, 1e-15);
    const View3DResult r = view3dPostProcess(m, computeView3DMatrix(m, m.controls.eps, 1, false));
    EXPECT_NEAR(r.file.area[0], 1.5, 1e-12);  // the wall less its window
    EXPECT_NEAR(r.file.area[1], 0.5, 1e-12);
    ReadOptions strict;
    strict.strictPlanarity = true;
    EXPECT_THROW(parse(text, strict), InputError);
}

// ---- F 3a ------------------------------------------------------------------------------------

// Every shape, subsurfaces, a null and an obstruction in F 3a, and the F 3 file with the corners
// GetVS3Da computes (x - u cos a - v cos t sin a, y + u sin a - v cos t cos a, z + v sin t), each
// surface with vertices of its own in the same order.
const std::string kBlast =
    "T F 3a shapes\n"
    "F 3a\n"
    "S 1 R 0 0 0.9 wall       ! azimuth 0 faces +y (north)\n"
    "  0 0 0   0 90   2 1.5\n"
    "S 2 T 0 0 0.8 east\n"
    "  1 2 3  90 90\n"
    "  0 0  1 0  0 1          ! the vertices on a line of their own\n"
    "s 3 q 0 0 0.7 roof\n"
    "  0 0 5  180 0  0 0 2 0 2 1 0 1\n"
    "S 4 Q 0 0 0.6 slope\n"
    "  10 0 0  30 60  0 0 1 0 1 1 0 1\n"
    "S 5 R 1 0 0.9 window\n"
    "  -0.2 0 0.2  0 90  0.1 0.1\n"
    "N 6 R 1 0 0.9 hole\n"
    "  -1.5 0 0.5  180 90  1 0.5\n"
    "S 7 R 0 1 0.9 floor      ! combined into the wall\n"
    "  0 0 0  0 180  4 3\n"
    "O 8 T\n"
    "  0 5 0  90 90  0 0 1 0 0 1\n"
    "End of data\n";

const std::string kBlastAsF3 =
    "T F 3a shapes\n"
    "F 3\n"
    "V 1 0 0 1.5\nV 2 0 0 0\nV 3 -2 0 0\nV 4 -2 0 1.5\n"
    "V 5 1 2 3\nV 6 1 3 3\nV 7 1 2 4\n"
    "V 8 0 0 5\nV 9 2 0 5\nV 10 2 1 5\nV 11 0 1 5\n"
    "V 12 10 0 0\nV 13 9.13397459621556 0.5 0\nV 14 8.88397459621556 0.0669872981077807 0.8660254037844386\n"
    "V 15 9.75 -0.4330127018922193 0.8660254037844386\n"
    "V 16 -0.2 0 0.3\nV 17 -0.2 0 0.2\nV 18 -0.3 0 0.2\nV 19 -0.3 0 0.3\n"
    "V 20 -1.5 0 1\nV 21 -1.5 0 0.5\nV 22 -0.5 0 0.5\nV 23 -0.5 0 1\n"
    "V 24 0 3 0\nV 25 0 0 0\nV 26 -4 0 0\nV 27 -4 3 0\n"
    "V 28 0 5 0\nV 29 0 6 0\nV 30 0 5 1\n"
    "S 1 1 2 3 4 0 0 0.9 wall\nS 2 5 6 7 0 0 0 0.8 east\nS 3 8 9 10 11 0 0 0.7 roof\n"
    "S 4 12 13 14 15 0 0 0.6 slope\nS 5 16 17 18 19 1 0 0.9 window\nN 6 20 21 22 23 1 0 0.9 hole\n"
    "S 7 24 25 26 27 0 1 0.9 floor\nO 8 28 29 30 0\n"
    "End of data\n";

TEST(Vs3Compat, F3aReadsAsTheEquivalentF3File) {
    const Vs3Model a = parse(kBlast);
    const Vs3Model b = parse(kBlastAsF3);
    EXPECT_TRUE(a.scene.warnings.empty()) << allWarnings(a);
    ASSERT_EQ(a.surfaces.size(), 8u);
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    for (size_t k = 0; k < a.vertices.size(); ++k)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.vertices[k][c], b.vertices[k][c], 2e-15) << "vertex " << k + 1;
    for (size_t k = 0; k < a.surfaces.size(); ++k) {
        EXPECT_EQ(int(a.surfaces[k].type), int(b.surfaces[k].type)) << k;
        EXPECT_EQ(a.surfaces[k].base, b.surfaces[k].base) << k;
        EXPECT_EQ(a.surfaces[k].cmb, b.surfaces[k].cmb) << k;
        EXPECT_EQ(a.surfaces[k].emit, b.surfaces[k].emit) << k;
        EXPECT_EQ(a.surfaces[k].name, b.surfaces[k].name) << k;
        EXPECT_EQ(a.scene.patches[k].vertexIds, b.scene.patches[k].vertexIds) << k;
        EXPECT_EQ(a.scene.patches[k].obstruction, b.scene.patches[k].obstruction) << k;
        EXPECT_NEAR(a.scene.patches[k].area, b.scene.patches[k].area, 1e-15) << k;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.scene.patches[k].normal[c], b.scene.patches[k].normal[c], 1e-15);
    }
    // Axis-aligned planes land exactly where the F 3 file puts them.
    for (const size_t k : {0u, 1u, 2u, 5u, 6u, 7u}) {
        for (const int id : a.scene.patches[k].vertexIds)
            EXPECT_EQ(a.vertices[size_t(id)], b.vertices[size_t(id)]) << "surface " << k + 1;
    }
    // And View3D's post-processing of both gives the same factors.
    const View3DResult fa = view3dPostProcess(a, computeView3DMatrix(a, a.controls.eps, 1, false));
    const View3DResult fb = view3dPostProcess(b, computeView3DMatrix(b, b.controls.eps, 1, false));
    ASSERT_EQ(fa.file.f.n, fb.file.f.n);
    for (size_t k = 0; k < fa.file.f.values.size(); ++k) EXPECT_NEAR(fa.file.f.values[k], fb.file.f.values[k], 1e-13);
}

// The front normal of an F 3a plane points at the azimuth (clockwise from +y) and the tilt (from +z).
TEST(Vs3Compat, F3aAzimuthAndTilt) {
    for (const double azimuth : {0.0, 30.0, 90.0, 135.0, 180.0, 270.0, -45.0, 400.0}) {
        for (const double tilt : {0.0, 45.0, 90.0, 120.0, 180.0}) {
            std::ostringstream text;
            text << "F 3a\nS 1 R 0 0 0.9 r\n 1 2 3 " << azimuth << ' ' << tilt << " 2 1\n"
                 << "S 2 Q 0 0 0.9 q\n 1 2 3 " << azimuth << ' ' << tilt << " 0 0 2 0 2 1 0 1\n";
            const Vs3Model m = parse(text.str());
            const double a = azimuth * std::numbers::pi / 180, t = tilt * std::numbers::pi / 180;
            const Vec3 expected{std::sin(a) * std::sin(t), std::cos(a) * std::sin(t), std::cos(t)};
            for (const Patch& p : m.scene.patches) {
                EXPECT_NEAR(length(p.normal - expected), 0.0, 4e-15) << azimuth << " " << tilt;
                EXPECT_NEAR(p.area, 2.0, 1e-14);
            }
            // R w h is the quadrilateral (0,h) (0,0) (w,0) (w,h); the plane's origin is its lower left corner.
            EXPECT_EQ(m.vertices[1], Vec3(1, 2, 3));
            for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(length(m.vertices[k] - m.vertices[4 + (k + 3) % 4]), 0.0, 1e-15);
        }
    }
}

TEST(Vs3Compat, F3aIgnoresVRecords) {
    const Vs3Model m = parse("F 3a\nV 1 0 0 0\nS 1 T 0 0 0.9 t\n0 0 0 0 0 0 0 1 0 0 1\n");
    ASSERT_EQ(m.vertices.size(), 3u);
    EXPECT_EQ(warningsWith(m, "memory.vs3:2: V record ignored"), 1u) << allWarnings(m);
}

// ---- View3D's own examples --------------------------------------------------------------------

struct Example {
    std::string name;
    size_t surfaces;
    size_t outputRows;  // after nulls and combinations
};

class View3DExamples : public testing::TestWithParam<Example> {};

TEST_P(View3DExamples, ReadWithoutWarnings) {
    const Example& e = GetParam();
    const std::string path = kData + "/view3d/" + e.name;
    ASSERT_NE(slurp(path).find("\r\n"), std::string::npos) << "CRLF as shipped";
    const Vs3Model m = readVs3(path);
    EXPECT_TRUE(m.scene.warnings.empty()) << allWarnings(m);
    EXPECT_EQ(m.surfaces.size(), e.surfaces);
    size_t rows = 0;
    for (const Vs3Surface& s : m.surfaces)
        rows += s.type != Vs3Type::Obstruction && s.type != Vs3Type::Null && s.cmb == 0;
    EXPECT_EQ(rows, e.outputRows);
}

INSTANTIATE_TEST_SUITE_P(Files, View3DExamples,
                         testing::Values(Example{"ParallelPlanes.vs3", 2, 2}, Example{"facet.vs3", 8, 8},
                                         Example{"gunter1.vs3", 25, 16}, Example{"gunter2.vs3", 398, 33},
                                         Example{"test4.vs3", 12, 8}, Example{"test4a.vs3", 12, 8},
                                         Example{"wdwdoor.vs3", 15, 10}),
                         [](const testing::TestParamInfo<Example>& p) {
                             return p.param.name.substr(0, p.param.name.size() - 4);
                         });

// The manual's L-shaped room in F 3 and in F 3a: the same surfaces (each with its own corners, from
// another first corner), so the same factors.
TEST(Vs3Compat, View3DsTest4InF3aEqualsF3) {
    const Vs3Model f3 = readVs3(kData + "/view3d/test4.vs3");
    const Vs3Model f3a = readVs3(kData + "/view3d/test4a.vs3");
    ASSERT_EQ(f3a.surfaces.size(), f3.surfaces.size());
    for (size_t k = 0; k < f3.surfaces.size(); ++k) {
        EXPECT_EQ(f3a.surfaces[k].name, f3.surfaces[k].name);
        EXPECT_EQ(f3a.surfaces[k].cmb, f3.surfaces[k].cmb);
        EXPECT_EQ(f3a.scene.patches[k].area, f3.scene.patches[k].area) << k;
        EXPECT_EQ(f3a.scene.patches[k].normal, f3.scene.patches[k].normal) << k;
        const Vec3 d =
            (f3a.scene.origin + f3a.scene.patches[k].centroid) - (f3.scene.origin + f3.scene.patches[k].centroid);
        EXPECT_LE(length(d), 1e-15) << k;
    }
    EXPECT_EQ(f3a.controls.eps, f3.controls.eps);
    const View3DResult a = view3dPostProcess(f3a, computeView3DMatrix(f3a, 1e-6, 1, false));
    const View3DResult b = view3dPostProcess(f3, computeView3DMatrix(f3, 1e-6, 1, false));
    ASSERT_EQ(a.file.f.n, 8u);
    for (size_t k = 0; k < a.file.f.values.size(); ++k) EXPECT_NEAR(a.file.f.values[k], b.file.f.values[k], 1e-14);
}

}  // namespace
}  // namespace ff
