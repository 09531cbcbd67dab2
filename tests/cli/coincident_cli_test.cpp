// Coincident geometry end to end (core/coincidence.h): the test models of data/ (written by
// scripts/make_coincident_scenes.py) through every method, against adaptive at 1e-6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/matrix_writer.h"
#include "io/view3d_file.h"
#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;
const std::string kDataDir = std::string(FF_SOURCE_DIR) + "/data";

struct Computed {
    Matrix f;
    nlohmann::json report;
};

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs compute; an item-buffer run without GL skips (and fails under CI=true), one without Embree skips.
Computed compute(const std::string& scene, const std::string& method) {
    const std::string dir = test::makeTempDir("ff-coincident");
    const auto r = test::runCommand(kExe + " compute " + kDataDir + "/" + scene + " --quiet --method " + method +
                                    " --output " + dir + "/F.csv --report " + dir + "/r.json");
    Computed run;
    if (r.exitCode == 0) {
        run.f = readMatrix(dir + "/F.csv");
        run.report = nlohmann::json::parse(slurp(dir + "/r.json"));
    } else {
        run.report["error"] = r.err;
    }
    std::filesystem::remove_all(dir);
    return run;
}

bool skipped(const Computed& r) {
    if (!r.report.contains("error")) return false;
    const std::string e = r.report["error"];
    if (e.find("no headless OpenGL") != std::string::npos) {
        if (test::inCi()) ADD_FAILURE() << "CI must run the GL tests: " << e;
        return true;
    }
    return e.find("built without") != std::string::npos;
}

struct MethodCase {
    std::string method;
    double rowTolerance;    // closed rows: |row sum − 1|
    double entryTolerance;  // every entry: |F − adaptive|
};

struct Model {
    std::string scene;
    size_t twins, subsurfaces;
    std::vector<MethodCase> methods;
};

void PrintTo(const Model& m, std::ostream* os) { *os << m.scene; }

std::string modelName(const testing::TestParamInfo<Model>& info) {
    std::string s = info.param.scene;
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

class CoincidentScenes : public testing::TestWithParam<Model> {};

// The reference is adaptive at 1e-4 (entries within 1e-4, closed rows within 1e-4 of 1), computed once
// per model; every method's closed rows must sum to 1 and its entries match within the case's bound.
TEST_P(CoincidentScenes, RowsCloseAndEntriesMatchAdaptive) {
    const Model& model = GetParam();
    const Computed ref = compute(model.scene, "adaptive --tolerance 1e-4");
    ASSERT_FALSE(ref.report.contains("error")) << ref.report["error"];
    EXPECT_EQ(ref.report["coincidence"]["twin_pairs"], model.twins);
    EXPECT_EQ(ref.report["coincidence"]["subsurfaces"], model.subsurfaces);
    const size_t n = ref.f.n;
    std::vector<char> closedRow(n);
    size_t closed = 0;
    for (size_t i = 0; i < n; ++i) {
        double r = 0.0;
        for (size_t j = 0; j < n; ++j) r += ref.f(i, j);
        // A closed row: adaptive's sums to 1 within its tolerance (rows beside obstruction-only patches
        // lose what those stop, obstruction-only rows are zero, and the Cornell box is open).
        closedRow[i] = std::abs(r - 1.0) <= 1e-4;
        closed += size_t(closedRow[i]);
    }
    EXPECT_GT(closed, 0u);
    for (const MethodCase& c : model.methods) {
        SCOPED_TRACE("--method " + c.method);
        const Computed run = compute(model.scene, c.method);
        if (skipped(run)) {
            std::printf("skipped --method %s: %s\n", c.method.c_str(), run.report["error"].get<std::string>().c_str());
            continue;
        }
        ASSERT_FALSE(run.report.contains("error")) << run.report["error"];
        ASSERT_EQ(run.f.n, n);
        double worstEntry = 0.0, worstRow = 0.0;
        for (size_t i = 0; i < n; ++i) {
            double m = 0.0;
            for (size_t j = 0; j < n; ++j) {
                m += run.f(i, j);
                worstEntry = std::max(worstEntry, std::abs(run.f(i, j) - ref.f(i, j)));
            }
            if (closedRow[i]) worstRow = std::max(worstRow, std::abs(m - 1.0));
        }
        EXPECT_LE(worstRow, c.rowTolerance);
        EXPECT_LE(worstEntry, c.entryTolerance);
    }
}

// Rows: gauss:2 receivers at N = 256 and 16384 rays, within 2e-3 of 1 (adaptive's are within 1e-4).
// Entries at gauss:2 differ by the receiver rule's own error (two points a direction over a patch: up
// to 0.045 on the floor under the table); with gauss:8 within 0.03 (measured ≤ 1e-3 there, so the bound
// leaves room for the rays' noise and the reference's 1e-4).
const MethodCase kHemicube2{"hemicube --resolution 256 --receivers gauss:2", 2e-3, 0.05};
const MethodCase kMonteCarlo2{"montecarlo --rays 16384 --receivers gauss:2", 2e-3, 0.05};
const MethodCase kHemicube8{"hemicube --resolution 256 --receivers gauss:8", 2e-3, 0.03};
const MethodCase kMonteCarlo8{"montecarlo --rays 16384 --receivers gauss:8", 2e-3, 0.03};
// The single plane (extent 10) misses 0.8 % of every hemisphere by design (README, Methods): its rows
// are 0.992 at best; 0.011 is that plus the receiver rule's and the raster's 2e-3. Its twins rule is
// the hemicube's (one renderer).
const MethodCase kPlane8{"plane --resolution 256 --receivers gauss:8", 0.011, 0.03};
INSTANTIATE_TEST_SUITE_P(
    Models, CoincidentScenes,
    testing::Values(
        Model{"two_rooms_shared_wall.obj", 16, 0,
              {kHemicube2, kMonteCarlo2, kHemicube8, kPlane8,
               // The wall hides nothing in its own rooms: c+v's visibility is exact here.
               {"contour+visibility", 2e-4, 2e-4}, {"auto --tolerance 1e-3", 2e-3, 1e-3}}},
        Model{"room_with_plate.obj", 1, 0,
              {kHemicube2, kMonteCarlo2, kHemicube8, kMonteCarlo8, {"auto --tolerance 1e-3", 2e-3, 1e-3}}},
        Model{"two_zones.vs3", 4, 4, {kHemicube2, kMonteCarlo2, kHemicube8, kMonteCarlo8}},
        Model{"cornell_box_original.obj", 0, 1, {kHemicube8, kMonteCarlo8}}),
    modelName);

// The measured Cornell box: its left wall is 0.8 mm off plane; by default projected with a warning,
// refused with --strict-planarity.
TEST(CoincidentCli, NonPlanarWallProjectedOrRefused) {
    const std::string scene = kDataDir + "/cornell_box_original.obj";
    const auto r = test::runCommand(kExe + " compute " + scene + " --quiet --method exact");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("cornell_box_original.obj:41: non-planar polygon: vertex 1 of 4 is 0.0007999"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("projected onto that plane"), std::string::npos) << r.err;
    const auto s = test::runCommand(kExe + " compute " + scene + " --quiet --method exact --strict-planarity");
    EXPECT_EQ(s.exitCode, 2);
    EXPECT_NE(s.err.find("cornell_box_original.obj:41: non-planar polygon"), std::string::npos) << s.err;
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// "In compute as in view3d": the subsurface separation of compute equals View3D's post-processing
// (io/view3d.h step 3) on the radiating surfaces, both with the exact method (the same closed forms,
// so to rounding: 1e-12 of factors of order 0.1–1).
TEST(CoincidentCli, ComputeSeparatesSubsurfacesAsView3DDoes) {
    const std::string dir = test::makeTempDir("ff-coincident");
    const std::string scene = kDataDir + "/two_zones.vs3";
    const auto c = test::runCommand(kExe + " compute " + scene + " --quiet --method exact --output " + dir + "/F.csv");
    ASSERT_EQ(c.exitCode, 0) << c.err;
    const auto v = test::runCommand(kExe + " view3d " + scene + " " + dir + "/out.txt --quiet --method exact");
    ASSERT_EQ(v.exitCode, 0) << v.err;
    const Matrix f = readMatrix(dir + "/F.csv");
    const View3DFile out = readView3DFile(dir + "/out.txt");
    std::filesystem::remove_all(dir);
    ASSERT_EQ(out.f.n, 16u);  // the 16 S surfaces; the O surfaces come last and have no rows
    for (size_t i = 0; i < out.f.n; ++i)
        for (size_t j = 0; j < out.f.n; ++j) EXPECT_NEAR(f(i, j), out.f(i, j), 1e-12) << i << "," << j;
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// The EnergyPlus-style office zone of bench/make_models.py (a window and a door as subsurfaces, a
// partition stub and a desk standing on the floor): compute at 1e-4 agrees with 1e-6 within 1e-4 + 1e-6
// per entry (both claims; View3D is 1.7e-2 off here), and no row is "off" for the window and door, so
// the row repair recomputes nothing (judged on the raw sums, it did).
TEST(CoincidentCli, OfficeZoneAtLooseToleranceMeetsItAndRepairsNothing) {
    const std::string dir = test::makeTempDir("ff-office");
    const std::string scene = kDataDir + "/zone_office.vs3";
    const auto loose = test::runCommand(kExe + " compute " + scene + " --quiet --method adaptive --tolerance 1e-4 " +
                                        "--output " + dir + "/loose.csv --report " + dir + "/loose.json");
    ASSERT_EQ(loose.exitCode, 0) << loose.err;
    const auto tight = test::runCommand(kExe + " compute " + scene +
                                        " --quiet --method adaptive --tolerance 1e-6 --output " + dir + "/tight.csv");
    ASSERT_EQ(tight.exitCode, 0) << tight.err;
    const Matrix a = readMatrix(dir + "/loose.csv"), b = readMatrix(dir + "/tight.csv");
    std::ifstream in(dir + "/loose.json");
    const nlohmann::json report = nlohmann::json::parse(in);
    std::filesystem::remove_all(dir);
    ASSERT_EQ(a.n, b.n);
    double worst = 0.0;
    for (size_t k = 0; k < a.values.size(); ++k) worst = std::max(worst, std::abs(a.values[k] - b.values[k]));
    EXPECT_LE(worst, 1e-4 + 1e-6);
    EXPECT_EQ(report["adaptive"]["repaired_pairs"].get<int>(), 0);
    EXPECT_GT(report["adaptive"]["obstructed_pairs"].get<int>(), 0);
}

}  // namespace
}  // namespace ff
