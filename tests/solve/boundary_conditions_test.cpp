// The boundary conditions file (solve/boundary_conditions.h): what it accepts, and a negative test for
// every malformed input, asserting the line and the problem named.
#include "solve/boundary_conditions.h"

#include <gtest/gtest.h>

#include <string>

#include "core/builtin_scenes.h"
#include "core/error.h"

namespace ff {
namespace {

// Surfaces x0, x1, y0, y1, z0, z1, box.
const Scene& cube() {
    static const Scene scene = makeBuiltinScene("builtin:cube?box=0.3");
    return scene;
}

const std::string kWalls = "x0,1,300\nx1,1,300\ny0,1,300\ny1,1,300\nz0,1,300\nz1,1,300\n";

TEST(BoundaryConditions, TemperaturesPerSurface) {
    const BoundaryConditions bc =
        parseBoundaryConditions("surface,emissivity,temperature\n" + kWalls + "box,0.25,900\n", "bc.csv", cube());
    ASSERT_EQ(bc.surfaces.size(), 7u);
    EXPECT_EQ(bc.source, "bc.csv");
    EXPECT_TRUE(bc.surfaces[6].temperatureGiven);
    EXPECT_EQ(bc.surfaces[6].emissivity, 0.25);
    EXPECT_EQ(bc.surfaces[6].temperature, 900.0);
    EXPECT_EQ(bc.surfaces[6].line, 8);
    EXPECT_EQ(bc.surfaces[0].line, 2);
}

TEST(BoundaryConditions, FluxesAndBothColumnsInAnyOrder) {
    const BoundaryConditions flux =
        parseBoundaryConditions("surface,emissivity,flux\nbox,1,-12.5\n" + kWalls, "bc.csv", cube());
    EXPECT_FALSE(flux.surfaces[6].temperatureGiven);
    EXPECT_EQ(flux.surfaces[6].flux, -12.5);
    // Both columns, reordered, spaces, a quoted name, comments, blank lines and CRLF line ends.
    const std::string text =
        "# walls hot, box adiabatic\r\n flux , surface, temperature ,emissivity\r\n\r\n"
        ",x0,300,1\r\n,x1,+300,1\r\n,y0,300,1\r\n,y1,300,1\r\n,z0,300,1\r\n,z1,3e2,1\r\n"
        "0, \"box\" ,,0.5\r\n";
    const BoundaryConditions both = parseBoundaryConditions(text, "bc.csv", cube());
    EXPECT_FALSE(both.surfaces[6].temperatureGiven);
    EXPECT_EQ(both.surfaces[6].flux, 0.0);
    EXPECT_EQ(both.surfaces[6].emissivity, 0.5);
    EXPECT_EQ(both.surfaces[5].temperature, 300.0);
    EXPECT_EQ(both.surfaces[6].line, 10);
    // A byte-order mark and CR line ends.
    const BoundaryConditions bom =
        parseBoundaryConditions("\xEF\xBB\xBFsurface,emissivity,temperature\rbox,1,1\r" + kWalls, "bc.csv", cube());
    EXPECT_EQ(bom.surfaces[6].temperature, 1.0);
}

TEST(BoundaryConditions, QuotedNamesKeepTheirCommasAndQuotes) {
    SceneBuilder b("test");
    const int s = b.surface("wall, \"north\"");
    b.addPatch({b.addVertex({0, 0, 0}), b.addVertex({1, 0, 0}), b.addVertex({1, 1, 0})}, s);
    const Scene scene = b.build();
    const BoundaryConditions bc = parseBoundaryConditions(
        "surface,emissivity,temperature\n\"wall, \"\"north\"\"\",0.9,273.15\n", "bc.csv", scene);
    EXPECT_EQ(bc.surfaces[0].temperature, 273.15);
}

struct BadCase {
    const char* name;
    std::string text;
    int line;
    const char* message;  // a part of the message
};

class BadBoundaryConditions : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadBoundaryConditions, AreRefusedWithLineAndProblem) {
    const BadCase& c = GetParam();
    try {
        parseBoundaryConditions(c.text, "bc.csv", cube());
        FAIL() << c.name << " was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "bc.csv") << c.name;
        EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
        EXPECT_NE(e.message().find(c.message), std::string::npos) << c.name << ": " << e.what();
    }
}

const std::string kHeader = "surface,emissivity,temperature\n";

INSTANTIATE_TEST_SUITE_P(
    Solve, BadBoundaryConditions,
    ::testing::Values(
        BadCase{"Empty", "", 0, "no header"}, BadCase{"CommentsOnly", "# nothing\n\n", 0, "no header"},
        BadCase{"UnknownColumn", "surface,emissivity,temp\n", 1, "unknown column 'temp'"},
        BadCase{"RepeatedColumn", "surface,emissivity,flux,flux\n", 1, "'flux' appears twice"},
        BadCase{"NoEmissivityColumn", "surface,temperature\n", 1, "bad header"},
        BadCase{"NeitherColumn", "surface,emissivity\n", 1, "bad header"},
        BadCase{"TooFewFields", kHeader + "box,1\n", 2, "expected 3 fields"},
        BadCase{"TooManyFields", kHeader + "box,1,300,4\n", 2, "expected 3 fields"},
        BadCase{"UnknownSurface", kHeader + "lid,1,300\n", 2, "unknown surface 'lid' (the scene's surfaces: x0, x1"},
        BadCase{"RepeatedSurface", kHeader + kWalls + "x1,0.5,300\n", 8, "'x1' is given twice (first on line 3)"},
        BadCase{"MissingSurface", kHeader + kWalls, 0, "surface 'box' of builtin:cube?box=0.3 is missing"},
        BadCase{"MissingSurfaces", kHeader + "box,1,300\nx0,1,300\n", 0, "surfaces 'x1', 'y0', 'y1', 'z0', 'z1'"},
        BadCase{"EmissivityZero", kHeader + "box,0,300\n", 2, "emissivity 0 is outside (0, 1]"},
        BadCase{"EmissivityAboveOne", kHeader + "box,1.01,300\n", 2, "emissivity 1.01 is outside (0, 1]"},
        BadCase{"EmissivityNegative", kHeader + "box,-0.5,300\n", 2, "outside (0, 1]"},
        BadCase{"EmissivityMissing", kHeader + "box,,300\n", 2, "the emissivity is missing"},
        BadCase{"EmissivityText", kHeader + "box,shiny,300\n", 2, "emissivity 'shiny' is not a number"},
        BadCase{"NegativeTemperature", kHeader + "box,1,-3\n", 2, "temperature -3 K is negative"},
        BadCase{"NaNTemperature", kHeader + "box,1,nan\n", 2, "temperature 'nan' is not a finite number"},
        BadCase{"InfiniteFlux", "surface,emissivity,flux\nbox,1,inf\n", 2, "flux 'inf' is not a finite number"},
        BadCase{"NaNEmissivity", kHeader + "box,NaN,300\n", 2, "not a finite number"},
        BadCase{"TrailingText", kHeader + "box,1,300K\n", 2, "temperature '300K' is not a number"},
        BadCase{"Both", "surface,emissivity,temperature,flux\nbox,1,300,0\n", 2, "both a temperature and a flux"},
        BadCase{"Neither", "surface,emissivity,temperature,flux\nbox,1,,\n", 2, "neither a temperature nor a flux"},
        BadCase{"NeitherOneColumn", kHeader + "box,1,\n", 2, "neither a temperature nor a flux"},
        BadCase{"UnclosedQuote", kHeader + "\"box,1,300\n", 2, "not closed"},
        BadCase{"TextAfterQuote", kHeader + "\"bo\"x,1,300\n", 2, "text after a quoted field"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

TEST(BoundaryConditions, AMissingFileIsNamed) {
    try {
        readBoundaryConditions("/nonexistent/bc.csv", cube());
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "/nonexistent/bc.csv");
        EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.what();
    }
    EXPECT_THROW(readBoundaryConditions("/tmp", cube()), InputError);
}

TEST(BoundaryConditions, ObstructionOnlySurfacesNeedNoRow) {
    SceneBuilder b("test");
    const int wall = b.surface("wall"), screen = b.surface("screen");
    b.addPatch({b.addVertex({0, 0, 0}), b.addVertex({1, 0, 0}), b.addVertex({1, 1, 0})}, wall);
    b.addPatch({b.addVertex({0, 0, 1}), b.addVertex({1, 1, 1}), b.addVertex({1, 0, 1})}, screen, 0, true);
    const Scene scene = b.build();
    EXPECT_EQ(exchangingSurfaces(scene), (std::vector<bool>{true, false}));
    const BoundaryConditions bc = parseBoundaryConditions(kHeader + "wall,0.5,300\n", "bc.csv", scene);
    EXPECT_EQ(bc.surfaces[1].line, 0);
}

}  // namespace
}  // namespace ff
