// formfactor solve end to end (solve/radiosity.h through the command line) on builtin:cube?n=2&box=0.3
// with exact factors (adaptive at 1e-10, shadow-clipped: rows 1 within 1e-13 measured), against closed
// forms: the box's loss in black walls, the balance of gray walls, an isothermal enclosure; open scenes
// and --ambient; and every bad boundary file with exit 2, the file, the line and the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;
const std::string kScene = "'builtin:cube?n=2&box=0.3'";
constexpr double kSigma = 5.670374419e-8;
constexpr double kBoxArea = 6 * 0.3 * 0.3;

test::CommandResult ff(const std::string& args) {
    return test::runCommand(kExe + " " + args);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// R.csv: patch,surface,area,emissivity,temperature,radiosity,flux.
struct Row {
    std::string surface;
    double area = 0, emissivity = 0, temperature = 0, radiosity = 0, flux = 0;
};
std::vector<Row> readResults(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "patch,surface,area,emissivity,temperature,radiosity,flux");
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        std::stringstream s(line);
        std::string f[7];
        for (std::string& x : f) std::getline(s, x, ',');
        EXPECT_EQ(f[0], std::to_string(rows.size()));
        rows.push_back({f[1], std::stod(f[2]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5]), std::stod(f[6])});
    }
    return rows;
}

// Σ A q over the patches of one surface (all surfaces for an empty name), W.
double power(const std::vector<Row>& rows, const std::string& surface = "") {
    double w = 0.0;
    for (const Row& r : rows)
        if (surface.empty() || r.surface == surface) w += r.area * r.flux;
    return w;
}

std::string boundary(const std::string& walls, const std::string& box) {
    std::string text = "surface,emissivity,temperature\n";
    for (const char* face : {"x0", "x1", "y0", "y1", "z0", "z1"}) text += std::string(face) + "," + walls + "\n";
    return text + "box," + box + "\n";
}

class SolveCli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-solve"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }

    // The factors options of a solve: the scene's .h5 computed once per test by `method` (CTest runs
    // each test in a process of its own), or the method itself in a build without HDF5.
    const std::string& factors(const std::string& method) {
        if (!factors_.empty()) return factors_;
        const auto r = ff("compute " + kScene + " " + method + " --quiet --output " + path("F.h5"));
        factors_ = r.exitCode == 0 ? "--matrix " + path("F.h5") : method;
        return factors_;
    }
    // Exact factors with visibility: adaptive at 1e-10 (rows 1 within 1e-13 measured; about 1.5 s).
    const std::string& exactFactors() { return factors("--method adaptive --tolerance 1e-10"); }

    // Solves the cube with box under `bc` with exactFactors(); the rows of R.csv.
    std::vector<Row> solve(const std::string& bc) {
        write(path("bc.csv"), bc);
        const auto r = ff("solve " + kScene + " " + exactFactors() + " --boundary " + path("bc.csv") + " --output " +
                          path("R.csv") + " --report " + path("r.json") + " --quiet");
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return readResults(path("R.csv"));
    }

    std::string dir_, factors_;
};

// A convex body in black walls loses ε1 σ A1 (T1⁴ − T2⁴), whatever the walls' factors: without
// --method, solve takes the exact (shadow-clipped) factors itself.
TEST_F(SolveCli, BoxInBlackWallsLosesTheClosedForm) {
    write(path("bc.csv"), boundary("1,300", "0.6,900"));
    const auto r = ff("solve " + kScene + " --boundary " + path("bc.csv") + " --output " + path("R.csv") +
                      " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("no --method: patches may hide one another, so adaptive at tolerance 1e-10"),
              std::string::npos)
        << r.out;
    const double closedForm = 0.6 * kSigma * kBoxArea * (std::pow(900.0, 4) - std::pow(300.0, 4));
    const std::vector<Row> rows = readResults(path("R.csv"));
    ASSERT_EQ(rows.size(), 30u);
    // The box's rows sum to 1 within 1e-13 (measured); the solve adds rounding (measured 2e-16).
    EXPECT_LT(std::abs(power(rows, "box") / closedForm - 1.0), 1e-12);
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_EQ(report["factors"]["method"], "adaptive");
    EXPECT_EQ(report["factors"]["parameters"]["tolerance"], 1e-10);
    EXPECT_LT(report["solver"]["residual"].get<double>(), 1e-14);  // LU on 30 unknowns: rounding
    EXPECT_NEAR(report["surfaces"][6]["power_w"].get<double>(), closedForm, 1e-12 * closedForm);
}

// With exact factors, computed once for these checks (about 1.5 s): black walls again, through
// --matrix; gray walls; an isothermal enclosure; a flux given back for the box.
TEST_F(SolveCli, ExactFactorsMeetTheClosedForms) {
    const double closedForm = 0.6 * kSigma * kBoxArea * (std::pow(900.0, 4) - std::pow(300.0, 4));
    EXPECT_LT(std::abs(power(solve(boundary("1,300", "0.6,900")), "box") / closedForm - 1.0), 1e-12);

    // Gray walls: the box's loss has no closed form, but what every patch loses adds to zero in a closed
    // scene (rows within 1e-13 of 1: an imbalance of that order of the power leaving; measured 8.6e-14
    // of the box's loss).
    const std::vector<Row> rows = solve(boundary("0.3,300", "0.6,900"));
    const double box = power(rows, "box");
    EXPECT_GT(box, 0.0);
    EXPECT_LT(std::abs(power(rows)), 1e-11 * box);
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_LT(std::abs(report["energy_balance_w"]["net"].get<double>()), 1e-11 * box);
    EXPECT_LT(std::abs(report["energy_balance_w"]["imbalance_relative"].get<double>()), 1e-12);
    EXPECT_TRUE(report["warnings"].empty()) << report["warnings"];
    // Gray walls reflect part of the box's emission back: it loses less than in black walls.
    EXPECT_LT(box, closedForm);

    // Isothermal: J = σT⁴ everywhere, no net flux, whatever the emissivities.
    std::string bc = "surface,emissivity,temperature\n";
    const char* faces[] = {"x0", "x1", "y0", "y1", "z0", "z1", "box"};
    const double emissivity[] = {0.1, 0.9, 0.5, 1.0, 0.02, 0.7, 0.35};
    for (int k = 0; k < 7; ++k) bc += std::string(faces[k]) + "," + std::to_string(emissivity[k]) + ",500\n";
    const std::vector<Row> iso = solve(bc);
    const double e = kSigma * std::pow(500.0, 4);
    // Rows within 1e-13 of 1 (openings of 1e-13 see 0 K): fluxes of that order of σT⁴.
    for (size_t i = 0; i < iso.size(); ++i) {
        EXPECT_LT(std::abs(iso[i].flux), 1e-11 * e) << "patch " << i;
        EXPECT_LT(std::abs(iso[i].radiosity / e - 1.0), 1e-11) << "patch " << i;
    }

    // The flux of the black-walls case, given back for the box, gives its temperature back.
    const double q = 0.6 * kSigma * (std::pow(900.0, 4) - std::pow(300.0, 4));  // W/m² on every box face
    std::string both = "surface,emissivity,temperature,flux\n";
    for (const char* face : {"x0", "x1", "y0", "y1", "z0", "z1"}) both += std::string(face) + ",1,300,\n";
    char line[64];
    std::snprintf(line, sizeof line, "box,0.6,,%.17g\n", q);
    const std::vector<Row> given = solve(both + line);
    for (size_t i = 24; i < 30; ++i) {
        EXPECT_EQ(given[i].surface, "box");
        // σT⁴ = H + q/ε with H within 1e-13 of σ 300⁴: T within 1e-12 relative.
        EXPECT_NEAR(given[i].temperature, 900.0, 1e-9) << "patch " << i;
    }
}

// An open scene: each row's missing part sees the surroundings, at 0 K or at --ambient.
TEST_F(SolveCli, OpenScenesSeeTheAmbient) {
    write(path("bc.csv"),
          "surface,emissivity,temperature\nfloor,0.5,300\nceiling,0.5,300\nback,0.8,300\n"
          "left,0.2,300\nright,1,300\n");
    for (const char* ambient : {"0", "300"}) {
        const auto r = ff("solve 'builtin:cornell?n=2' --method exact --boundary " + path("bc.csv") + " --output " +
                          path("R.csv") + " --quiet --ambient " + ambient + " --report " + path("r.json"));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const std::vector<Row> rows = readResults(path("R.csv"));
        const auto report = nlohmann::json::parse(slurp(path("r.json")));
        const auto& energy = report["energy_balance_w"];
        // Exact reciprocity: what the room loses is what its opening carries away, to rounding.
        EXPECT_NEAR(energy["net"].get<double>(), energy["to_surroundings"].get<double>(),
                    1e-12 * energy["leaving"].get<double>());
        for (const Row& row : rows) {
            if (std::string(ambient) == "300") {
                // Surroundings at the room's temperature: isothermal, no flux (rows exact to 1e-15).
                EXPECT_LT(std::abs(row.flux), 1e-12 * kSigma * std::pow(300.0, 4)) << row.surface;
            } else {
                EXPECT_GT(row.flux, 0.0) << row.surface;  // a room open to 0 K loses heat everywhere
            }
        }
    }
}

struct BadFile {
    const char* name;
    std::string text;
    std::string where;  // "bc.csv:LINE: " or "bc.csv: "
    const char* message;
};

// Every problem of a boundary file: exit 2, the file and line named, and no result left behind.
TEST_F(SolveCli, BadBoundaryFilesExitTwoNamingFileLineAndProblem) {
    const std::string header = "surface,emissivity,temperature\n";
    const std::string walls = "x0,1,300\nx1,1,300\ny0,1,300\ny1,1,300\nz0,1,300\nz1,1,300\n";
    const BadFile cases[] = {
        {"unknown surface", header + walls + "lid,1,300\n", ":8: ", "unknown surface 'lid'"},
        {"missing surface", header + walls, ": ", "surface 'box' of builtin:cube?n=2&box=0.3 is missing"},
        {"emissivity above 1", header + walls + "box,1.2,300\n", ":8: ", "emissivity 1.2 is outside (0, 1]"},
        {"emissivity 0", header + walls + "box,0,300\n", ":8: ", "emissivity 0 is outside (0, 1]"},
        {"negative temperature", header + walls + "box,1,-20\n", ":8: ", "temperature -20 K is negative"},
        {"NaN", header + walls + "box,1,nan\n", ":8: ", "temperature 'nan' is not a finite number"},
        {"both", "surface,emissivity,temperature,flux\nbox,1,300,5\n", ":2: ", "both a temperature and a flux"},
        {"neither", "surface,emissivity,temperature,flux\nbox,1,,\n", ":2: ", "neither a temperature nor a flux"},
        {"bad header", "name,emissivity,temperature\n", ":1: ", "unknown column 'name'"},
        {"no header", "", ": ", "no header"},
        {"repeated surface", header + "box,1,300\nbox,1,300\n", ":3: ", "surface 'box' is given twice"},
        {"wrong field count", header + "box,1\n", ":2: ", "expected 3 fields"},
        {"closed with fluxes only",
         "surface,emissivity,flux\nx0,1,0\nx1,1,0\ny0,1,0\ny1,1,0\nz0,1,0\nz1,1,0\nbox,1,10\n", ": ",
         "the part of the scene made of surfaces 'x0'"},
    };
    for (const BadFile& c : cases) {
        write(path("bc.csv"), c.text);
        const auto r = ff("solve " + kScene + " --method exact --boundary " + path("bc.csv") + " --output " +
                          path("R.csv") + " --quiet");
        EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.err;
        EXPECT_NE(r.err.find(path("bc.csv") + c.where + c.message), std::string::npos) << c.name << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(path("R.csv"))) << c.name;
    }
    const auto missing = ff("solve " + kScene + " --boundary " + path("none.csv") + " --quiet");
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find(path("none.csv") + ": cannot open the boundary conditions file"), std::string::npos)
        << missing.err;
    const auto ambient = ff("solve " + kScene + " --boundary " + path("bc.csv") + " --ambient -1 --quiet");
    EXPECT_EQ(ambient.exitCode, 2);
    EXPECT_NE(ambient.err.find("--ambient"), std::string::npos) << ambient.err;
    // The obstructed test belongs to the adaptive factors only.
    write(path("bc.csv"), header + walls + "box,1,300\n");
    const auto test = ff("solve " + kScene + " --method exact --obstructed-test element --boundary " + path("bc.csv") +
                         " --output " + path("R.csv") + " --quiet");
    EXPECT_EQ(test.exitCode, 2);
    EXPECT_NE(test.err.find("--obstructed-test: applies to --method adaptive only"), std::string::npos) << test.err;
    EXPECT_FALSE(std::filesystem::exists(path("R.csv")));
}

// --matrix takes the factors of the scene it was computed for, and no method options.
TEST_F(SolveCli, AMatrixOfAnotherSceneIsRefused) {
    // Any factors of the scene do here: the exact method's take milliseconds.
    if (factors("--method exact").rfind("--matrix", 0) != 0) GTEST_SKIP() << "built without HDF5";
    write(path("bc.csv"), boundary("1,300", "1,900"));
    const auto other =
        ff("solve 'builtin:cube?n=3&box=0.3' " + factors_ + " --boundary " + path("bc.csv") + " --quiet");
    EXPECT_EQ(other.exitCode, 2);
    EXPECT_NE(other.err.find("holds the factors of another scene: builtin:cube?n=2&box=0.3 (30 patches"),
              std::string::npos)
        << other.err;
    const auto moved =
        ff("solve 'builtin:cube?n=2&box=0.3&tx=1' " + factors_ + " --boundary " + path("bc.csv") + " --quiet");
    EXPECT_EQ(moved.exitCode, 2) << "the scene hash covers the origin";
    const auto method =
        ff("solve " + kScene + " " + factors_ + " --method exact --boundary " + path("bc.csv") + " --quiet");
    EXPECT_EQ(method.exitCode, 2);
    EXPECT_NE(method.err.find("--matrix: takes the factors from"), std::string::npos) << method.err;
    write(path("F.csv"), "0\n");
    const auto csv =
        ff("solve " + kScene + " --matrix " + path("F.csv") + " --boundary " + path("bc.csv") + " --quiet");
    EXPECT_EQ(csv.exitCode, 2);
    EXPECT_NE(csv.err.find("--matrix reads the .h5"), std::string::npos) << csv.err;
}

// Unoccluded factors of a scene whose patches hide one another: solved, with the imbalance stated.
TEST_F(SolveCli, UnoccludedFactorsOfAnOccludingSceneAreWarnedAbout) {
    write(path("bc.csv"), boundary("0.3,300", "0.6,900"));
    const auto r =
        ff("solve " + kScene + " --method exact --boundary " + path("bc.csv") + " --quiet --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("rows of F sum to up to 1.09, more than 1"), std::string::npos) << r.err;
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_GT(std::abs(report["energy_balance_w"]["imbalance_relative"].get<double>()), 1e-3);
}

}  // namespace
}  // namespace ff
