// View3D input (.vs3), its post-processing and its output file: the fixtures in tests/data/vs3 (valid)
// and tests/data/vs3/bad (one per failure, named after it), against closed forms (analytic/catalogue.h)
// and independent formulations.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "analytic/catalogue.h"
#include "analytic/pair_matrix.h"
#include "core/builtin_scenes.h"
#include "core/enclosure.h"
#include "core/error.h"
#include "io/matrix_writer.h"
#include "io/obj_reader.h"
#include "io/scene_loader.h"
#include "io/view3d_file.h"
#include "io/vs3_reader.h"
#include "io/vs3_writer.h"
#include "support/test_support.h"
#include "view3d/view3d.h"

namespace ff {
namespace {

const std::string kData = std::string(FF_TEST_DATA_DIR) + "/vs3";

Vs3Model fixture(const std::string& name) {
    return readVs3(kData + "/" + name);
}

// The exact method: these tests check the post-processing against closed forms to 1e-13.
View3DResult view3d(const Vs3Model& model) {
    return view3dPostProcess(model, computeView3DMatrix(model, model.controls.eps, 1, false));
}

Vs3Model parse(const std::string& text) {
    std::istringstream in(text);
    return parseVs3(in, "memory.vs3");
}

// Closed forms of the exact method are reproduced to ~1e-15 (analytic/exact_kernels_test); the
// post-processing adds a few roundings of sums of such terms.
constexpr double kExactTolerance = 1e-13;

// ---- reading --------------------------------------------------------------------------------

TEST(Vs3Reader, ManualCube) {
    const Vs3Model m = fixture("cube.vs3");
    EXPECT_EQ(m.title, "The unit cube (the View3D manual's example; faces listed as there)");
    EXPECT_TRUE(m.controls.encl);
    EXPECT_EQ(m.controls.list, 3);
    EXPECT_EQ(m.controls.eps, 1e-4);  // default
    EXPECT_EQ(m.controls.maxU, 12);
    ASSERT_EQ(m.vertices.size(), 8u);
    ASSERT_EQ(m.surfaces.size(), 6u);
    ASSERT_EQ(m.scene.patches.size(), 6u);
    EXPECT_EQ(m.surfaces[3].name, "zeq1");
    EXPECT_EQ(m.surfaces[3].line, 17);
    EXPECT_EQ(m.scene.patches[3].line, 17);
    EXPECT_EQ(m.surfaces[0].emit, 0.5);
    EXPECT_EQ(m.scene.surfaces[size_t(m.scene.patches[4].surface)], "xeq1");
    // View3D's surfaces face into the enclosure: z=0 faces +z, z=1 faces -z.
    EXPECT_EQ(m.scene.patches[0].normal, Vec3(0, 0, 1));
    EXPECT_EQ(m.scene.patches[3].normal, Vec3(0, 0, -1));
    for (const Patch& p : m.scene.patches) {
        EXPECT_DOUBLE_EQ(p.area, 1.0);
        EXPECT_FALSE(p.obstruction);
    }
    EXPECT_EQ(m.scene.patches[1].vertexIds, (std::vector<int>{0, 3, 7, 4}));
    EXPECT_EQ(m.scene.origin + m.scene.vertices[6], Vec3(1, 1, 1));
    // loadScene gives the same geometry.
    const Scene s = loadScene(kData + "/cube.vs3");
    ASSERT_EQ(s.patches.size(), 6u);
    EXPECT_EQ(s.patches[5].vertexIds, m.scene.patches[5].vertexIds);
}

TEST(Vs3Reader, TrianglesObstructionsAndLenientSyntax) {
    // No F line (as energyplus-viewfactors writes), lower-case records and controls, commas and '='
    // with blanks as separators, comments after data, an X record skipped, data after E ignored.
    const Vs3Model m = parse(
        "t  lower case title ! kept whole\n"
        "c EPS = 2e-5, maxo=9 ROW=2 col=1\n"
        "v 1 0 0 0\nv,2,1,0,0\nv 3 0 1 0 ! a comment\nv 4 0 0 1\n"
        "/ a comment line\n"
        "s 1 1 2 3 0 0 0 0.9 tri\n"
        "X 1 2 3\n"
        "S 2 1 4 2 0 0 0 0.7 side\n"
        "o 3 2 4 3 0\n"
        "e\n"
        "S 4 what follows the end is not read\n");
    EXPECT_EQ(m.title, "lower case title ! kept whole");
    EXPECT_EQ(m.controls.eps, 2e-5);
    EXPECT_EQ(m.controls.maxO, 9);
    EXPECT_EQ(m.controls.row, 2);
    EXPECT_EQ(m.controls.col, 1);
    ASSERT_EQ(m.surfaces.size(), 3u);
    EXPECT_EQ(m.scene.patches[0].vertices.size(), 3u);
    EXPECT_DOUBLE_EQ(m.scene.patches[0].area, 0.5);
    EXPECT_EQ(m.surfaces[2].type, Vs3Type::Obstruction);
    EXPECT_TRUE(m.scene.patches[2].obstruction);
    EXPECT_FALSE(m.scene.patches[1].obstruction);
    EXPECT_EQ(m.surfaces[2].name, "obstruction3");  // O records may omit base cmb emit name
}

TEST(Vs3Reader, WarnsWhereView3DWarns) {
    const Vs3Model m = parse("C eps=1e-7 maxU=2\nF 3\nV 1 0 0 0\nV 2 1 0 0\nV 3 0 1 0\nS 1 1 2 3 0 0 0 0.9 a\n");
    ASSERT_EQ(m.scene.warnings.size(), 2u);
    EXPECT_NE(m.scene.warnings[0].find("memory.vs3:1: eps below 1e-6"), std::string::npos) << m.scene.warnings[0];
    EXPECT_EQ(m.controls.maxU, 4);  // raised, as View3D raises it
}

// ---- malformed files: one fixture per failure -----------------------------------------------

struct BadFile {
    std::string name;     // under tests/data/vs3/bad
    int line;             // expected line (0: the whole file)
    std::string problem;  // a substring of the message
};

class Vs3ReaderRejects : public testing::TestWithParam<BadFile> {};

TEST_P(Vs3ReaderRejects, NamesFileLineAndProblem) {
    const BadFile& c = GetParam();
    const std::string path = kData + "/bad/" + c.name;
    try {
        readVs3(path);
        FAIL() << path << " was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.line(), c.line) << what;
        const std::string where = c.line > 0 ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
        EXPECT_EQ(what.rfind(where, 0), 0u) << what;
        EXPECT_NE(what.find(c.problem), std::string::npos) << what;
    }
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, Vs3ReaderRejects,
    testing::Values(BadFile{"glued_record.vs3", 3, "vertex number 0 is out of sequence: expected 1"},
                    BadFile{"bad_number.vs3", 4, "expected a number for y, got 'zero'"},
                    BadFile{"nan.vs3", 4, "x 'nan' is NaN"},
                    BadFile{"vertex_out_of_sequence.vs3", 4, "vertex number 3 is out of sequence: expected 2"},
                    BadFile{"duplicate_vertex_number.vs3", 4, "vertex number 1 is out of sequence: expected 2"},
                    BadFile{"surface_out_of_sequence.vs3", 8, "surface number 3 is out of sequence: expected 2"},
                    BadFile{"vertex_out_of_range.vs3", 7, "v4 = 9 is out of range: 4 vertices defined so far"},
                    BadFile{"record_ends_early.vs3", 6,
                            "S takes n v1 v2 v3 v4 base cmb emit name: the data ends "
                            "before v3"},
                    BadFile{"repeated_vertex.vs3", 7, "repeated vertex: vertices 2 and 3"},
                    BadFile{"base_later.vs3", 10, "base 2 of surface 1 is a later surface"},
                    BadFile{"base_missing.vs3", 7, "base 7 of surface 1 does not exist (1 surfaces)"},
                    BadFile{"cmb_later.vs3", 7, "cmb 2 of surface 1 must name an earlier surface"},
                    BadFile{"cmb_chain.vs3", 11, "is itself combined into surface 1"},
                    BadFile{"degenerate.vs3", 6, "zero area"},
                    BadFile{"nonconvex.vs3", 7, "non-convex quadrilateral: the interior angle at v3 (vertex 3)"},
                    BadFile{"unknown_format.vs3", 2, "unknown geometry format '2': View3D reads F 3 and F 3a"},
                    BadFile{"f3a_no_geometry.vs3", 3, "the data ends before the surface's x y z"},
                    BadFile{"f3a_unknown_shape.vs3", 3, "unknown shape 'P' of S 1: F 3a surfaces are R"},
                    BadFile{"eps_not_a_number.vs3", 2, "expected a number for eps"},
                    BadFile{"col_without_row.vs3", 2, "col is set without row"},
                    BadFile{"row_too_large.vs3", 2, "row=3 is beyond the 2 radiating surfaces"},
                    BadFile{"obstruction_first.vs3", 8, "surface 2 follows an obstruction surface (line 7)"},
                    BadFile{"subsurface_not_coplanar.vs3", 11, "surface 2 is not in the plane of its base 1"},
                    BadFile{"subsurface_outside.vs3", 11, "surface 2 is not inside its base 1: its vertex 6"},
                    BadFile{"subsurface_wrong_facing.vs3", 11, "must face the same way as its base 1"},
                    BadFile{"mask_without_base.vs3", 8, "mask surface 2 needs a base"},
                    BadFile{"no_surfaces.vs3", 0, "no surfaces"},
                    BadFile{"null_on_subsurface.vs3", 16, "masks and nulls on subsurfaces are not supported"},
                    BadFile{"out_two.vs3", 2, "out=2 names no output format"}),
    [](const testing::TestParamInfo<BadFile>& param) {
        std::string n = param.param.name.substr(0, param.param.name.size() - 4);
        for (char& ch : n)
            if (ch == '.' || ch == '-') ch = '_';
        return n;
    });

// ---- writing and round trips ----------------------------------------------------------------

TEST(Vs3Writer, TextRoundTripIsByteForByte) {
    for (const char* name : {"cube.vs3", "window.vs3", "obstruction.vs3", "combined.vs3", "mask.vs3", "null.vs3"}) {
        const Vs3Model a = fixture(name);
        const std::string text = formatVs3(a);
        const Vs3Model b = parse(text);
        EXPECT_EQ(formatVs3(b), text) << name;
        EXPECT_EQ(b.vertices, a.vertices) << name;  // bit for bit: shortest round-trip decimals
        ASSERT_EQ(b.surfaces.size(), a.surfaces.size());
        for (size_t k = 0; k < a.surfaces.size(); ++k) {
            EXPECT_EQ(int(b.surfaces[k].type), int(a.surfaces[k].type));
            EXPECT_EQ(b.surfaces[k].base, a.surfaces[k].base);
            EXPECT_EQ(b.surfaces[k].cmb, a.surfaces[k].cmb);
            EXPECT_EQ(b.surfaces[k].emit, a.surfaces[k].emit);
            EXPECT_EQ(b.surfaces[k].name, a.surfaces[k].name);
            EXPECT_EQ(b.scene.patches[k].vertexIds, a.scene.patches[k].vertexIds);
        }
        EXPECT_EQ(b.controls.encl, a.controls.encl);
        EXPECT_EQ(b.controls.eps, a.controls.eps);
        EXPECT_EQ(b.title, a.title);
    }
}

// scene -> .vs3 -> scene keeps every absolute vertex to the last bit of the written double, and the
// re-read scene (stored relative to its own origin) within an ulp of the coordinates' size.
TEST(Vs3Writer, SceneRoundTrip) {
    for (const char* spec : {"builtin:cube?n=2", "builtin:cornell?n=2&blocks=1", "builtin:hinge?angle=37",
                             "builtin:parallel-squares?tx=1e6&ty=-3.25&scale=0.1"}) {
        const Scene s = makeBuiltinScene(spec);
        const Vs3Model m = vs3ModelFromScene(s);
        const Vs3Model back = parse(formatVs3(m));
        ASSERT_EQ(back.scene.patches.size(), s.patches.size()) << spec;
        ASSERT_EQ(back.vertices.size(), s.vertices.size()) << spec;
        double size = 0.0;
        for (const Vec3& v : back.vertices) size = std::max({size, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
        for (size_t k = 0; k < s.vertices.size(); ++k) {
            EXPECT_EQ(back.vertices[k], s.origin + s.vertices[k]) << spec;
            const Vec3 d = (back.scene.origin + back.scene.vertices[k]) - (s.origin + s.vertices[k]);
            EXPECT_LE(std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}), 2.3e-16 * size) << spec;
        }
        for (size_t k = 0; k < s.patches.size(); ++k) {
            EXPECT_EQ(back.scene.patches[k].vertexIds, s.patches[k].vertexIds) << spec;
            EXPECT_EQ(back.scene.surfaces[size_t(back.scene.patches[k].surface)],
                      s.surfaces[size_t(s.patches[k].surface)])
                << spec;
            // The file holds absolute coordinates: each vertex carries the rounding of a coordinate of
            // the scene's size (tx=1e6 makes that 1e-10), which moves the area by at most perimeter × that.
            const Patch& p = s.patches[k];
            double perimeter = 0.0;
            for (size_t v = 0; v < p.vertices.size(); ++v)
                perimeter += length(p.vertices[(v + 1) % p.vertices.size()] - p.vertices[v]);
            const double tolerance = 1e-14 + perimeter * 2.3e-16 * size / p.area;
            EXPECT_LE(test::relativeError(back.scene.patches[k].area, p.area), tolerance) << spec;
        }
    }
}

// Polygons View3D cannot take are split into pieces combined with cmb; View3D's combination of the
// pieces then gives the factors of the whole polygons (exact method on the unsplit scene).
TEST(Vs3Writer, SplitPolygonsCombineBack) {
    for (const char* spec : {"builtin:coaxial-disks?n=7&r1=1&r2=0.7&h=0.8", "builtin:prism?n=6"}) {
        const Scene s = makeBuiltinScene(spec);
        const Vs3Model m = parse(formatVs3(vs3ModelFromScene(s)));
        EXPECT_GT(m.surfaces.size(), s.patches.size()) << spec;
        for (size_t k = 0; k < m.surfaces.size(); ++k) EXPECT_LE(m.scene.patches[k].vertices.size(), 4u);
        const View3DResult r = view3d(m);
        PairOptions o;
        o.threads = 1;
        const Matrix exact = computePairMatrix(s, o);
        ASSERT_EQ(r.file.f.n, s.patches.size()) << spec;
        for (size_t i = 0; i < exact.n; ++i) {
            EXPECT_LE(test::relativeError(r.file.area[i], s.patches[i].area), 1e-14);
            for (size_t j = 0; j < exact.n; ++j)
                EXPECT_NEAR(r.file.f(i, j), exact(i, j), kExactTolerance * std::max(1.0, exact(i, j)))
                    << spec << " F[" << i << "][" << j << "]";
        }
    }
}

TEST(Vs3Writer, ConcavePolygonIsTriangulated) {
    const Scene s = readObj(std::string(FF_TEST_DATA_DIR) + "/obj/concave_l.obj");
    const Vs3Model m = vs3ModelFromScene(s);
    ASSERT_EQ(m.surfaces.size(), 4u);  // an L hexagon: four ear-clipped triangles
    double area = 0.0;
    for (size_t k = 0; k < m.surfaces.size(); ++k) {
        EXPECT_EQ(m.scene.patches[k].vertices.size(), 3u);
        EXPECT_EQ(m.surfaces[k].cmb, k == 0 ? 0 : 1);
        area += m.scene.patches[k].area;
    }
    EXPECT_DOUBLE_EQ(area, 3.0);
}

// ---- View3D's post-processing ---------------------------------------------------------------

// The manual's cube: F14 = 0.199824896 (opposite faces, C-11) and F12 = (1 - F14)/4 = 0.200043776,
// the values the manual checks View3D against (to its 9 digits), here to the closed form's precision.
TEST(View3D, ManualCubeMatchesClosedForm) {
    const View3DResult r = view3d(fixture("cube.vs3"));
    const Matrix& f = r.file.f;
    ASSERT_EQ(f.n, 6u);
    const double opposite = catalogue::parallelAlignedRectangles(1, 1, 1);
    const double adjacent = catalogue::perpendicularSharedEdge(1, 1, 1);
    EXPECT_NEAR(opposite, 0.199824896, 5e-10);
    EXPECT_NEAR(adjacent, 0.200043776, 5e-10);
    EXPECT_LE(test::relativeError(f(0, 3), opposite), kExactTolerance);
    EXPECT_LE(test::relativeError(f(0, 1), adjacent), kExactTolerance);
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(f(i, i), 0.0);
        double sum = 0.0;
        for (size_t j = 0; j < 6; ++j) sum += f(i, j);
        EXPECT_NEAR(sum, 1.0, 1e-7);  // encl=1 normalised (View3D's limit)
    }
    EXPECT_EQ(r.file.encl, 1);
    EXPECT_EQ(r.file.emit, 0);
    EXPECT_EQ(r.file.emissivity, std::vector<double>(6, 0.5));
    EXPECT_EQ(r.file.area, std::vector<double>(6, 1.0));
}

// Floor z=0 (x 0..2, y 0..1) facing a wall y=0 (x 0..2, z 0..1) with a window 0.5..1.5 × 0.25..0.75:
// every factor is a superposition of C-13's perpendicular rectangles (catalogue), independent of the
// exact kernels and of the separation rule.
struct WallWindow {
    double floorToWall = catalogue::perpendicularRectangles(0, 2, 0, 1, 0, 2, 0, 1);
    double floorToWindow = catalogue::perpendicularRectangles(0, 2, 0, 1, 0.5, 1.5, 0.25, 0.75);
    double floorArea = 2.0, wallArea = 2.0, windowArea = 0.5;
};

TEST(View3D, SubsurfaceSeparationMatchesSplitGeometry) {
    const WallWindow w;
    const View3DResult r = view3d(fixture("window.vs3"));
    const Matrix& f = r.file.f;
    ASSERT_EQ(f.n, 3u);
    const double netWall = w.wallArea - w.windowArea;
    EXPECT_EQ(r.file.area, (std::vector<double>{2.0, netWall, 0.5}));
    const double floorToNet = w.floorToWall - w.floorToWindow;
    EXPECT_LE(test::relativeError(f(0, 1), floorToNet), kExactTolerance);
    EXPECT_LE(test::relativeError(f(0, 2), w.floorToWindow), kExactTolerance);
    EXPECT_LE(test::relativeError(f(1, 0), w.floorArea * floorToNet / netWall), kExactTolerance);
    EXPECT_LE(test::relativeError(f(2, 0), w.floorArea * w.floorToWindow / w.windowArea), kExactTolerance);
    EXPECT_EQ(f(1, 2), 0.0);  // coplanar
    EXPECT_EQ(f(2, 1), 0.0);
    EXPECT_EQ(r.names, (std::vector<std::string>{"floor", "wall", "window"}));
    EXPECT_EQ(r.file.emissivity, (std::vector<double>{0.9, 0.9, 0.8}));
}

// The same wall with the window's place a null (a hole): two surfaces, the wall's net part.
TEST(View3D, NullSurfaceRemovesAreaFromItsBase) {
    const WallWindow w;
    const View3DResult r = view3d(fixture("null.vs3"));
    const Matrix& f = r.file.f;
    ASSERT_EQ(f.n, 2u);
    EXPECT_EQ(r.file.area, (std::vector<double>{2.0, 1.5}));
    EXPECT_LE(test::relativeError(f(0, 1), w.floorToWall - w.floorToWindow), kExactTolerance);
    EXPECT_LE(test::relativeError(f(1, 0), w.floorArea * (w.floorToWall - w.floorToWindow) / 1.5), kExactTolerance);
    EXPECT_EQ(r.outputOf, (std::vector<int>{0, 1, -1}));
}

// A mask blocks the wall behind it and sees only its base: F(mask, wall) = 1; the wall keeps its
// whole area but its blocked part sees only the mask.
TEST(View3D, MaskSeesOnlyItsBase) {
    const WallWindow w;
    const View3DResult r = view3d(fixture("mask.vs3"));
    const Matrix& f = r.file.f;
    ASSERT_EQ(f.n, 3u);
    EXPECT_EQ(r.file.area, (std::vector<double>{2.0, 2.0, 0.5}));
    EXPECT_LE(test::relativeError(f(0, 1), w.floorToWall - w.floorToWindow), kExactTolerance);
    EXPECT_EQ(f(0, 2), 0.0);
    EXPECT_LE(test::relativeError(f(1, 0), w.floorArea * (w.floorToWall - w.floorToWindow) / w.wallArea),
              kExactTolerance);
    EXPECT_EQ(f(1, 2), 0.25);  // A_mask / A_wall
    EXPECT_EQ(f(2, 1), 1.0);
    EXPECT_EQ(f(2, 0), 0.0);
}

TEST(View3D, ObstructionOnlySurfacesHaveNoRowOrColumn) {
    const Vs3Model m = fixture("obstruction.vs3");
    ASSERT_EQ(m.surfaces.size(), 3u);
    EXPECT_TRUE(m.scene.patches[2].obstruction);
    EXPECT_EQ(m.surfaces[2].name, "blocker");
    const View3DResult r = view3d(m);
    ASSERT_EQ(r.file.f.n, 2u);
    EXPECT_EQ(r.names, (std::vector<std::string>{"zeq0.0", "zeq1.0"}));
    EXPECT_EQ(r.outputOf, (std::vector<int>{0, 1, -1}));
    EXPECT_EQ(r.file.area.size(), 2u);
    EXPECT_EQ(r.file.emissivity.size(), 2u);
    // The compute scene keeps the obstruction (for integrators that honour it), flagged.
    const Scene c = view3dComputeScene(m);
    ASSERT_EQ(c.patches.size(), 3u);
    EXPECT_TRUE(c.patches[2].obstruction);
}

// Where no surface is turned around and none has a base, the model's own scene is the compute scene
// (the integrators take it instead of building a second): the same patches, bit for bit, on a file
// of plain surfaces, with an obstruction or combinations, and not so with subsurfaces, masks or nulls.
TEST(View3D, PlainModelSceneIsTheComputeScene) {
    for (const char* name : {"cube.vs3", "obstruction.vs3", "combined.vs3", "view3d/test4.vs3", "view3d/gunter1.vs3"}) {
        const Vs3Model m = fixture(name);
        ASSERT_TRUE(modelSceneIsComputeScene(m)) << name;
        const Scene c = view3dComputeScene(m);
        ASSERT_EQ(c.patches.size(), m.scene.patches.size()) << name;
        for (size_t k = 0; k < c.patches.size(); ++k) {
            const Patch &a = c.patches[k], &b = m.scene.patches[k];
            EXPECT_EQ(a.vertices, b.vertices) << name << " " << k;
            EXPECT_EQ(a.vertexIds, b.vertexIds) << name << " " << k;
            EXPECT_EQ(a.normal, b.normal) << name << " " << k;
            EXPECT_EQ(a.area, b.area) << name << " " << k;
            EXPECT_EQ(a.obstruction, b.obstruction) << name << " " << k;
            EXPECT_EQ(a.base, b.base) << name << " " << k;
            EXPECT_EQ(a.twins, b.twins) << name << " " << k;
            EXPECT_EQ(a.surface, b.surface) << name << " " << k;
        }
        EXPECT_EQ(c.origin, m.scene.origin) << name;
    }
    for (const char* name : {"window.vs3", "mask.vs3", "null.vs3"})
        EXPECT_FALSE(modelSceneIsComputeScene(fixture(name))) << name;
}

// Combination against core's groupMatrix over the same raw matrix (an independent implementation of
// the area-weighted row sum), on the manual's L-shaped room without normalisation.
TEST(View3D, CombinationIsTheAreaWeightedGroupSum) {
    Vs3Model m = fixture("combined.vs3");
    m.controls.encl = false;
    const Matrix raw = computeView3DMatrix(m, m.controls.eps, 1, false);
    const View3DResult r = view3dPostProcess(m, raw);
    ASSERT_EQ(r.file.f.n, 8u);
    std::vector<int> group;
    std::vector<double> areas;
    for (size_t k = 0; k < m.surfaces.size(); ++k) {
        group.push_back(r.outputOf[k]);
        areas.push_back(m.scene.patches[k].area);
    }
    const Matrix g = groupMatrix(raw, areas, group, 8);
    EXPECT_EQ(r.file.area, (std::vector<double>{9, 3, 6, 6, 3, 9, 5, 5}));
    for (size_t i = 0; i < 8; ++i)
        for (size_t j = 0; j < 8; ++j) EXPECT_NEAR(r.file.f(i, j), g(i, j), 1e-15) << i << "," << j;
    EXPECT_EQ(r.names[6], "srf-7");
}

// encl=1: rows within View3D's 1e-7 and reciprocity kept to rounding, from rows that are far off
// (the L-shaped room is not convex, and the exact method ignores the corner that hides some pairs,
// so its rows sum to more than 1).
TEST(View3D, EnclosureNormalisationKeepsReciprocity) {
    const Vs3Model m = fixture("combined.vs3");
    // The exact method (unoccluded) so the rows start off 1; the adaptive one hides the corner itself.
    const Matrix raw = computeView3DMatrix(m, m.controls.eps, 1, false);
    Vs3Model open = m;
    open.controls.encl = false;
    const View3DResult before = view3dPostProcess(open, raw);
    const View3DResult r = view3dPostProcess(m, raw);
    const Matrix& f = r.file.f;
    double worstBefore = 0.0;
    for (size_t i = 0; i < f.n; ++i) {
        double sum = 0.0, sumBefore = 0.0;
        for (size_t j = 0; j < f.n; ++j) {
            sum += f(i, j);
            sumBefore += before.file.f(i, j);
            const double aij = r.file.area[i] * f(i, j), aji = r.file.area[j] * f(j, i);
            EXPECT_LE(std::abs(aij - aji), 1e-15 * std::max(aij, aji)) << i << "," << j;
        }
        worstBefore = std::max(worstBefore, std::abs(sumBefore - 1.0));
        EXPECT_NEAR(sum, 1.0, 1e-7) << i;
    }
    EXPECT_GT(worstBefore, 1e-3);  // the normalisation had work to do
    EXPECT_TRUE(r.normalization.converged);
    EXPECT_GT(r.normalization.iterations, 1);
    EXPECT_LE(r.normalization.iterations, 100);
}

TEST(View3D, NormalizeEnclosureRefusesASurfaceThatSeesNothing) {
    Matrix af(2);
    const std::vector<double> area{1, 1}, target{1, 1};
    try {
        normalizeEnclosure(af, area, target, 1e-7, 100, "x.vs3");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("surface 1 sees nothing"), std::string::npos) << e.what();
    }
}

// Script-F against the radiosity formulation SS = diag(εA) F (I − diag(ρ)F)^-1 diag(ε), solved here by
// Gaussian elimination (independent of the symmetric Cholesky form in core/enclosure.cpp).
TEST(View3D, ScriptFMatchesRadiositySolution) {
    Vs3Model m = fixture("cube.vs3");
    const std::vector<double> eps{0.2, 0.5, 0.9, 0.35, 0.7, 0.999};
    for (size_t k = 0; k < 6; ++k) m.surfaces[k].emit = eps[k];
    m.controls.emit = true;
    m.controls.encl = false;
    const Matrix raw = computeView3DMatrix(m, m.controls.eps, 1, false);
    const View3DResult r = view3dPostProcess(m, raw);
    EXPECT_EQ(r.file.emit, 1);
    const size_t n = 6;
    // Solve (I − ρF) X = diag(ε).
    std::vector<std::vector<double>> a(n, std::vector<double>(2 * n, 0.0));
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) a[i][j] = (i == j ? 1.0 : 0.0) - (1.0 - eps[i]) * raw(i, j);
        a[i][n + i] = eps[i];
    }
    for (size_t c = 0; c < n; ++c) {
        for (size_t i = 0; i < n; ++i) {
            if (i == c) continue;
            const double q = a[i][c] / a[c][c];
            for (size_t j = 0; j < 2 * n; ++j) a[i][j] -= q * a[c][j];
        }
    }
    for (size_t i = 0; i < n; ++i) {
        double rowSum = 0.0;
        for (size_t j = 0; j < n; ++j) {
            double fx = 0.0;  // (F X)_ij
            for (size_t k = 0; k < n; ++k) fx += raw(i, k) * a[k][n + j] / a[k][k];
            const double expected = eps[i] * fx;  // SS_ij / A_i, A_i = 1
            EXPECT_NEAR(r.file.f(i, j), expected, 1e-14) << i << "," << j;
            rowSum += r.file.f(i, j);
        }
        EXPECT_NEAR(rowSum, eps[i], 1e-14);  // a closed cube absorbs all that leaves
    }
    // With encl=1 the rows are normalised to ε (30 sweeps), reciprocity kept.
    m.controls.encl = true;
    const View3DResult e = view3dPostProcess(m, raw);
    for (size_t i = 0; i < n; ++i) {
        double sum = 0.0;
        for (size_t j = 0; j < n; ++j) sum += e.file.f(i, j);
        EXPECT_NEAR(sum, eps[i], 1e-7);
    }
}

TEST(View3D, RowReportIsTheRawRow) {
    Vs3Model m = fixture("window.vs3");
    const Matrix raw = computeView3DMatrix(m, m.controls.eps, 1, false);
    m.controls.row = 1;
    const std::string report = view3dRowReport(m, raw);
    std::istringstream in(report);
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    ASSERT_EQ(lines.size(), 4u) << report;
    for (size_t j = 0; j < 3; ++j) {
        const std::string head = "F[1][" + std::to_string(j + 1) + "] = ";
        ASSERT_EQ(lines[j].rfind(head, 0), 0u) << lines[j];
        EXPECT_EQ(std::stod(lines[j].substr(head.size())), raw(0, j));  // before separation: the whole wall
    }
    EXPECT_EQ(lines[3].rfind("    sum = ", 0), 0u);
    m.controls.col = 3;
    EXPECT_EQ(view3dRowReport(m, raw), lines[2] + "\n");
}

// ---- the output file ------------------------------------------------------------------------

class View3DFileTest : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-v3"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

View3DFile sample() {
    View3DFile f;
    f.encl = 1;
    f.f = Matrix(3);
    const double v[9] = {0, 0.19982489569838763, 1.0 / 3, 1e-9, 0, 0.8, 2.0 / 3, 0.2000437760754031, 0};
    for (size_t k = 0; k < 9; ++k) f.f.values[k] = v[k];
    f.area = {1.0, 0.1, 3.0e-7};
    f.emissivity = {0.9, 0.5, 0.999};
    return f;
}

TEST_F(View3DFileTest, TextLayoutAndExactRoundTrip) {
    const View3DFile f = sample();
    writeView3DFile(path("out.txt"), f);
    std::ifstream in(path("out.txt"));
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), 6u);                            // header, areas, 3 rows, emissivities
    EXPECT_EQ(lines[0], "View3D 3.2 0 1 0 3            ");  // padded to 30 as View3D pads it
    EXPECT_EQ(lines[1], "1 0.1 3e-07");
    EXPECT_EQ(lines[2], "0 0.19982489569838763 0.3333333333333333");
    EXPECT_EQ(lines[5], "0.9 0.5 0.999");
    const View3DFile g = readView3DFile(path("out.txt"));
    EXPECT_EQ(g.program, "View3D");
    EXPECT_EQ(g.version, "3.2");
    EXPECT_EQ(g.encl, 1);
    EXPECT_EQ(g.emit, 0);
    EXPECT_EQ(g.f.values, f.f.values);  // bit for bit
    EXPECT_EQ(g.area, f.area);
    EXPECT_EQ(g.emissivity, f.emissivity);
    // And through the matrix writer's view3d format.
    writeMatrix(path("m.txt"), f.f, MatrixFormat::View3D, f.area, f.emissivity);
    EXPECT_EQ(readMatrix(path("m.txt"), MatrixFormat::View3D).values, f.f.values);
}

TEST_F(View3DFileTest, FixedDecimalsRoundAndDropTrailingZeros) {
    View3DFile f;
    f.f = Matrix(3);
    // Halves away from 0 are avoided: their binary values sit on either side of the tie.
    const double v[9] = {0.25, 1.4e-7, -3e-7, 0.1234566, 2.6e-6, 12.5, -0.75, 1e20, 0.0};
    for (size_t k = 0; k < 9; ++k) f.f.values[k] = v[k];
    f.area = {1.0, 2.0, 0.5};
    f.emissivity = {0.9, 0.9, 0.9};
    f.decimals = 6;
    std::istringstream text(formatView3DText(f));
    std::vector<std::string> lines;
    for (std::string l; std::getline(text, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), 6u);
    EXPECT_EQ(lines[1], "1 2 0.5");  // areas and emissivities keep the shortest form
    EXPECT_EQ(lines[2], "0.25 0 0");
    EXPECT_EQ(lines[3], "0.123457 0.000003 12.5");
    EXPECT_EQ(lines[4], "-0.75 100000000000000000000.000000 0");  // past 2^53: to_chars' fixed form
    // Longer than any factor: written whole, digit for digit as to_chars writes it.
    f.f.values[7] = 1e300;
    {
        std::istringstream huge(formatView3DText(f));
        for (int k = 0; k < 5; ++k) std::getline(huge, lines[0]);
        char buf[400];
        const auto r = std::to_chars(buf, buf + sizeof buf, 1e300, std::chars_format::fixed, 6);
        EXPECT_EQ(lines[0], "-0.75 " + std::string(buf, r.ptr) + " 0");
    }
    f.f.values[7] = 1e20;
    f.decimals = 0;
    std::istringstream whole(formatView3DText(f));
    for (int k = 0; k < 3; ++k) std::getline(whole, lines[0]);
    EXPECT_EQ(lines[0], "0 0 0");
}

TEST_F(View3DFileTest, ReadsView3DsOwnDigits) {
    // The manual's output for the cube (View3D 3.3.1, %.6f): our reader takes View3D's files too.
    std::ofstream(path("cube.out")) << "View3D 3.3.1 0 1 0 2          \n1 1\n0.000000 0.200044\n0.200044 0.000000\n"
                                       "0.500 0.500\n";
    const View3DFile g = readView3DFile(path("cube.out"));
    EXPECT_EQ(g.version, "3.3.1");
    ASSERT_EQ(g.f.n, 2u);
    EXPECT_EQ(g.f(0, 1), 0.200044);
    EXPECT_EQ(g.emissivity[1], 0.5);
}

TEST_F(View3DFileTest, BinaryRoundTripInFloat) {
    View3DFile f = sample();
    f.format = 1;
    writeView3DFile(path("out.bin"), f);
    EXPECT_EQ(std::filesystem::file_size(path("out.bin")), 32u + 4u * (9 + 6));
    const View3DFile g = readView3DFile(path("out.bin"));
    EXPECT_EQ(g.format, 1);
    for (size_t k = 0; k < 9; ++k) EXPECT_EQ(g.f.values[k], double(float(f.f.values[k])));
    for (size_t k = 0; k < 3; ++k) EXPECT_EQ(g.area[k], double(float(f.area[k])));
}

// A file past the writer's 64 KiB buffer (150 surfaces: 91,200 bytes of floats) goes out in several
// writes and reads back whole: every value in its place, nothing twice, nothing left out.
TEST_F(View3DFileTest, BinaryFileLargerThanOneBufferRoundTrips) {
    View3DFile f;
    f.format = 1;
    const size_t n = 150;
    f.f = Matrix(n);
    for (size_t k = 0; k < n * n; ++k) f.f.values[k] = double(k % 977) / 977.0;
    f.area.resize(n);
    f.emissivity.resize(n);
    for (size_t k = 0; k < n; ++k) {
        f.area[k] = 1.0 + double(k);
        f.emissivity[k] = 0.5 + double(k) / 1000.0;
    }
    writeView3DFile(path("big.bin"), f);
    EXPECT_EQ(std::filesystem::file_size(path("big.bin")), 32u + 4u * (n * n + 2 * n));
    const View3DFile g = readView3DFile(path("big.bin"));
    ASSERT_EQ(g.f.n, n);
    for (size_t k = 0; k < n * n; ++k) ASSERT_EQ(g.f.values[k], double(float(f.f.values[k]))) << k;
    for (size_t k = 0; k < n; ++k) {
        EXPECT_EQ(g.area[k], double(float(f.area[k])));
        EXPECT_EQ(g.emissivity[k], double(float(f.emissivity[k])));
    }
}

TEST_F(View3DFileTest, MalformedFilesNameTheLine) {
    auto errorOf = [&](const std::string& text) -> std::string {
        std::ofstream(path("bad.txt")) << text;
        try {
            readView3DFile(path("bad.txt"));
        } catch (const InputError& e) {
            return e.what();
        }
        return "accepted";
    };
    EXPECT_NE(errorOf("hello\n").find("bad.txt:1: not a View3D output header"), std::string::npos);
    EXPECT_NE(errorOf("View3D 3.2 0 0 0 2\n1 1\n0 0.5\n0.5\n").find("bad.txt:4: file ends before view factor 4"),
              std::string::npos)
        << errorOf("View3D 3.2 0 0 0 2\n1 1\n0 0.5\n0.5\n");
    EXPECT_NE(errorOf("View3D 3.2 0 0 0 1\n1\nx\n0.5\n").find("bad.txt:3: expected a finite number for view factor 1"),
              std::string::npos);
    EXPECT_NE(errorOf("View3D 3.2 0 0 0 1\n1\n0\n0.5\n7\n").find("bad.txt:5: unexpected data"), std::string::npos);
}

}  // namespace
}  // namespace ff
