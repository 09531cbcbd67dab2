// End-to-end tests of the formfactor executable: the CLI contract later checks rely on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "analytic/catalogue.h"
#include "io/matrix_writer.h"
#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;

test::CommandResult ff(const std::string& args) { return test::runCommand(kExe + " " + args); }

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-cli"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

// The exact method reproduces C-11 (relative 1e-12: see exact_kernels_test for the measured error);
// CSV carries 17 significant digits, enough to round-trip binary64.
TEST_F(Cli, ComputeParallelSquaresCsv) {
    const auto r = ff("compute 'builtin:parallel-squares?d=0.5' --method exact --output " + path("F.csv") +
                      " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Matrix m = readMatrix(path("F.csv"));
    ASSERT_EQ(m.n, 2u);
    const double expected = catalogue::parallelAlignedRectangles(1, 1, 0.5);
    EXPECT_LE(test::relativeError(m(0, 1), expected), 1e-12);
    EXPECT_EQ(m(0, 0), 0.0);
    EXPECT_EQ(m(0, 1), m(1, 0));
    // Exactly N lines of N values.
    const std::string text = slurp(path("F.csv"));
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);
    EXPECT_EQ(std::count(text.begin(), text.end(), ','), 2);

    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_EQ(report["method"], "exact");
    EXPECT_EQ(report["visibility"], "none");
    EXPECT_EQ(report["patch_count"], 2);
    EXPECT_TRUE(report["timings_s"].contains("compute"));
    EXPECT_DOUBLE_EQ(report["row_sum"]["max"].get<double>(), m(0, 1));
    EXPECT_EQ(report["reciprocity_error"].get<double>(), 0.0);
}

TEST_F(Cli, MatrixFormatsAgree) {
    for (const char* ext : {"csv", "mtx", "npy"}) {
        const auto r = ff("compute 'builtin:cube?n=2' --quiet --output " + path(std::string("F.") + ext));
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const Matrix csv = readMatrix(path("F.csv")), mtx = readMatrix(path("F.mtx")), npy = readMatrix(path("F.npy"));
    ASSERT_EQ(csv.n, 24u);
    EXPECT_EQ(csv.values, mtx.values);
    EXPECT_EQ(csv.values, npy.values);
    // Matrix Market omits zeros: coplanar patches of one face exchange nothing.
    const std::string text = slurp(path("F.mtx"));
    EXPECT_EQ(text.rfind("%%MatrixMarket matrix coordinate real general", 0), 0u);
}

// --sparse (adaptive): the same matrix in every format, bit for bit, with the report's stats; refused
// with other methods, the View3D format and --error-output.
TEST_F(Cli, SparseAdaptiveWritesTheSameMatrix) {
    const std::string scene = "'builtin:cornell?n=2&blocks=1' --method adaptive --tolerance 1e-3 --quiet";
    ASSERT_EQ(ff("compute " + scene + " --output " + path("D.mtx") + " --report " + path("d.json")).exitCode, 0);
    for (const char* ext : {"mtx", "csv", "npy"}) {
        const std::string out = path(std::string("S.") + ext);
        const auto r = ff("compute " + scene + " --sparse --output " + out + " --report " + path("s.json"));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(readMatrix(out).values, readMatrix(path("D.mtx")).values) << ext;
    }
    EXPECT_EQ(slurp(path("S.mtx")), slurp(path("D.mtx")));
    const auto d = nlohmann::json::parse(slurp(path("d.json"))), s = nlohmann::json::parse(slurp(path("s.json")));
    for (const char* key : {"row_sum", "reciprocity_error", "min_entry", "nonzeros"}) EXPECT_EQ(d[key], s[key]) << key;
    for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
             {"--method exact --sparse --output " + path("x.mtx"), "--method adaptive only"},
             {"--method adaptive --sparse --output " + path("x.out") + " --output-format view3d", "dense matrix"},
             {"--method adaptive --sparse --error-output " + path("e.csv"), "--error-output"}}) {
        const auto r = ff("compute 'builtin:cube?n=2' " + args);
        EXPECT_EQ(r.exitCode, 2) << args;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    }
}

TEST_F(Cli, ThreadCountDoesNotChangeResults) {
    ASSERT_EQ(ff("compute 'builtin:cube?n=3' --quiet --threads 1 --output " + path("a.csv")).exitCode, 0);
    ASSERT_EQ(ff("compute 'builtin:cube?n=3' --quiet --threads 2 --output " + path("b.csv")).exitCode, 0);
    EXPECT_EQ(slurp(path("a.csv")), slurp(path("b.csv")));
}

TEST_F(Cli, BySurfaceSumsPerLabel) {
    ASSERT_EQ(ff("compute 'builtin:cube?n=2' --quiet --by-surface --output " + path("S.csv")).exitCode, 0);
    const Matrix s = readMatrix(path("S.csv"));
    ASSERT_EQ(s.n, 6u);  // six faces
    for (size_t i = 0; i < 6; ++i) {
        double sum = 0.0;
        for (size_t j = 0; j < 6; ++j) sum += s(i, j);
        EXPECT_NEAR(sum, 1.0, 1e-12);  // closed cube, exact factors
        EXPECT_EQ(s(i, i), 0.0);       // a flat face does not see itself
    }
    // Opposite unit-cube faces: C-11 with X = Y = 1.
    EXPECT_LE(test::relativeError(s(0, 1), catalogue::parallelAlignedRectangles(1, 1, 1)), 1e-12);
}

TEST_F(Cli, PointPrintsOneCsvLine) {
    const auto r = ff("point builtin:parallel-squares --at 0.5,0.5,0 --normal 0,0,1 --method exact");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::istringstream s(r.out);
    std::string line, rest;
    std::getline(s, line);
    EXPECT_FALSE(std::getline(s, rest)) << "more than one line";
    const auto comma = line.find(',');
    ASSERT_NE(comma, std::string::npos);
    EXPECT_EQ(std::stod(line.substr(0, comma)), 0.0);  // its own plane
    const double expected = catalogue::pointToParallelRectangle(-0.5, 0.5, -0.5, 0.5, 1.0);
    EXPECT_LE(test::relativeError(std::stod(line.substr(comma + 1)), expected), 1e-12);
    const auto q = ff("point builtin:parallel-squares --at 0.5,0.5,0 --normal 0,0,2 --method quadrature --order 12");
    ASSERT_EQ(q.exitCode, 0) << q.err;
    EXPECT_LE(test::relativeError(std::stod(q.out.substr(q.out.find(',') + 1)), expected), 1e-6);
}

TEST_F(Cli, HelpExplainsEveryOption) {
    const auto top = ff("--help");
    EXPECT_EQ(top.exitCode, 0);
    for (const char* cmd : {"compute", "point", "scenes"}) EXPECT_NE(top.out.find(cmd), std::string::npos) << cmd;
    const auto c = ff("compute --help");
    EXPECT_EQ(c.exitCode, 0);
    for (const char* opt : {"--method", "--order", "--output", "--report", "--by-surface", "--threads"})
        EXPECT_NE(c.out.find(opt), std::string::npos) << opt;
    const auto p = ff("point --help");
    for (const char* opt : {"--at", "--normal", "--method"}) EXPECT_NE(p.out.find(opt), std::string::npos) << opt;
    const auto s = ff("scenes");
    EXPECT_EQ(s.exitCode, 0);
    for (const char* name :
         {"cornell", "cube", "parallel-squares", "perpendicular-squares", "coaxial-disks", "furnished-room"})
        EXPECT_NE(s.out.find(std::string("builtin:") + name), std::string::npos) << name;
}

struct BadCall {
    std::string args, message;
};

void PrintTo(const BadCall& c, std::ostream* os) { *os << c.args; }

class CliRejects : public Cli, public ::testing::WithParamInterface<BadCall> {};

// Every bad call exits 2 with a message that says what was wrong, and writes no output file.
TEST_P(CliRejects, WithExitCode2) {
    const auto r = ff(GetParam().args + " --output " + path("F.csv"));
    EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("F.csv")));
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, CliRejects,
    ::testing::Values(BadCall{"compute --no-such-option", "no-such-option"},
                      BadCall{"compute --method hemicubez", "hemicubez"},
                      BadCall{"compute --order 0", "order"},
                      BadCall{"compute --order x", "order"},
                      BadCall{"compute /no/such/file.obj", "/no/such/file.obj"},
                      BadCall{"compute builtin:no-such-scene", "no-such-scene"},
                      BadCall{"compute 'builtin:cube?n=0'", "n"},
                      BadCall{"frobnicate", "frobnicate"}),
    [](const ::testing::TestParamInfo<BadCall>& param) {
        std::string n = param.param.args;
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return n;
    });

TEST_F(Cli, RejectsBadPointArguments) {
    for (const std::string args : {"point --at 1,2 --normal 0,0,1", "point --at 1,2,x --normal 0,0,1",
                                   "point --at 0,0,0 --normal 0,0,0", "point --at nan,0,0 --normal 0,0,1",
                                   "point --normal 0,0,1"}) {
        const auto r = ff(args);
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
        EXPECT_FALSE(r.err.empty()) << args;
    }
}

TEST_F(Cli, RejectsUnknownOutputFormatBeforeComputing) {
    const auto r = ff("compute builtin:cube --output " + path("F.txt"));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find(".csv, .mtx or .npy"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("F.txt")));
}

TEST_F(Cli, UnwritableOutputIsAnError) {
    const auto r = ff("compute builtin:cube --output /no/such/dir/F.csv");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("/no/such/dir/F.csv"), std::string::npos) << r.err;
}

TEST_F(Cli, WarnsWhenUnoccludedMethodMeetsPossibleOccluders) {
    const auto r = ff("compute 'builtin:cornell?n=1&blocks=1' --quiet --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("ignores visibility"), std::string::npos) << r.err;
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_TRUE(report["occlusion_check"]["may_occlude"].get<bool>());
    EXPECT_EQ(report["warnings"].size(), 1u);
    const auto convex = ff("compute builtin:cube --quiet --report " + path("c.json"));
    EXPECT_TRUE(convex.err.empty()) << convex.err;
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// A run that found no headless GL skips, except under CI=true, where GL must be there (Mesa llvmpipe,
// installed by scripts/setup.sh).

// The item-buffer methods through the CLI (GL through Mesa llvmpipe; scripts/setup.sh installs it).
class CliProjection : public Cli {};

TEST_F(CliProjection, HemicubeComputeReportsBackendAndCounts) {
    const auto r = ff("compute 'builtin:cube?n=2' --method hemicube --resolution 32 --receivers gauss:2 --quiet "
                      "--output " + path("F.csv") + " --report " + path("r.json"));
    FF_SKIP_WITHOUT_GL(r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_EQ(report["method"], "hemicube");
    EXPECT_EQ(report["visibility"], "item-buffer");
    EXPECT_EQ(report["receiver_count"], 24 * 4);  // gauss:2 on 24 patches
    const auto& raster = report["raster"];
    EXPECT_EQ(raster["hemicubes_rendered"], 96);
    EXPECT_FALSE(raster["gl_renderer"].get<std::string>().empty());
    EXPECT_NE(raster["gl_version"].get<std::string>().find("Core Profile"), std::string::npos);
    EXPECT_TRUE(raster.contains("triangles_culled"));
    // Closed cube, exact pixel weights: rows sum to 1 (the bound is 1e-6).
    EXPECT_NEAR(report["row_sum"]["min"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(report["row_sum"]["max"].get<double>(), 1.0, 1e-12);
}

TEST_F(CliProjection, PlaneReportsMissedFraction) {
    const auto r = ff("compute builtin:cube --method plane --resolution 32 --plane-extent 2 --quiet --report " +
                      path("r.json"));
    FF_SKIP_WITHOUT_GL(r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    // 1 - 4 F_corner(2, 2, 1): the plane of half-width 2 misses 16.9% of the cosine-weighted hemisphere.
    EXPECT_NEAR(report["raster"]["plane_missed_fraction"].get<double>(), 0.16898, 1e-4);
}

TEST_F(CliProjection, PointMatchesExactWhereEdgesFallOnPixelBoundaries) {
    // From the floor centre the ceiling's edges lie on hemicube pixel boundaries (N divisible by 4), so
    // exact pixel weights give the ceiling's factor up to the 5e-7 sliver above the raised eye.
    const auto r = ff("point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method hemicube --resolution 64");
    FF_SKIP_WITHOUT_GL(r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto e = ff("point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method exact");
    const double hemicubeCeiling = std::stod(r.out.substr(r.out.rfind(',') + 1));
    const double exactCeiling = std::stod(e.out.substr(e.out.rfind(',') + 1));
    EXPECT_NEAR(hemicubeCeiling, exactCeiling, 2e-6);
}

TEST_F(CliProjection, RejectsBadProjectionOptions) {
    for (const std::string args : {"point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method hemicube --resolution 63",
                                   "compute builtin:cube --method hemicube --backend vulkan",
                                   "compute builtin:cube --method hemicube --receivers gauss:0",
                                   "compute builtin:cube --method hemicube --receivers corners",
                                   "compute builtin:cube --method plane --plane-extent 0"}) {
        const auto r = ff(args);
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
        EXPECT_FALSE(r.err.empty()) << args;
    }
}

// A ceiling 1e-6 of the scene's size above the receiver, in coordinates up to 1e3: closer than float
// positions resolve there, so the point methods warn on stderr and in the report (they used to print
// 0, silently); 1e-3 above, nothing to warn about.
TEST_F(CliProjection, UnresolvedReceiverWarnsOnStderrAndInTheReport) {
    const std::string scene = "'builtin:parallel-squares?a=1e3&d=1e-3'";
    const auto r = ff("point " + scene + " --at 300,400,0 --normal 0,0,1 --method hemicube --resolution 32");
    FF_SKIP_WITHOUT_GL(r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("warning: hemicube: 1 of 1 receivers have a patch in front closer than float"),
              std::string::npos)
        << r.err;
    const auto c = ff("compute " + scene + " --method plane --resolution 32 --receivers centroid --quiet --report " +
                      path("r.json"));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    EXPECT_NE(c.err.find("warning: plane: 2 of 2 receivers"), std::string::npos) << c.err;
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    ASSERT_EQ(report["warnings"].size(), 1u) << report["warnings"];
    EXPECT_EQ(report["raster"]["eye"]["unresolved"], 2);
    const auto roomy = ff("point 'builtin:parallel-squares?a=1&d=1e-3' --at 0.3,0.4,0 --normal 0,0,1 --method hemicube");
    ASSERT_EQ(roomy.exitCode, 0) << roomy.err;
    EXPECT_TRUE(roomy.err.empty()) << roomy.err;
}

// No GL at all (both libraries made unloadable): a clear error and exit code 2, never a crash.
TEST_F(CliProjection, MissingGlIsAClearError) {
    const auto r = test::runCommand("FF_EGL_LIBRARY=/nonexistent/libEGL.so FF_OSMESA_LIBRARY=/nonexistent/libOSMesa.so " +
                                    kExe + " point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method hemicube");
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("no headless OpenGL"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("EGL: cannot load /nonexistent/libEGL.so"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("OSMesa: cannot load /nonexistent/libOSMesa.so"), std::string::npos) << r.err;
    const auto o = test::runCommand("FF_OSMESA_LIBRARY=/nonexistent/libOSMesa.so " + kExe +
                                    " point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method hemicube --backend osmesa");
    EXPECT_EQ(o.exitCode, 2) << o.err;
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// The ray-cast methods through the CLI (Embree 3; scripts/setup.sh installs it). Built without Embree,
// they must fail with exit code 2 and say why.
class CliRays : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        const auto v = ff("--version");
        if (v.out.find("rays: Embree") == std::string::npos) {
            const auto r = ff("compute builtin:cube --method montecarlo --quiet");
            EXPECT_EQ(r.exitCode, 2);
            EXPECT_NE(r.err.find("built without Embree"), std::string::npos) << r.err;
            GTEST_SKIP() << "built without Embree";
        }
    }
};

TEST_F(CliRays, UnresolvedReceiverWarnsOnStderrAndInTheReport) {
    const std::string scene = "'builtin:parallel-squares?a=1e3&d=1e-3'";
    const auto r = ff("point " + scene + " --at 300,400,0 --normal 0,0,1 --method montecarlo --rays 64");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("warning: montecarlo: 1 of 1 receivers"), std::string::npos) << r.err;
    const auto c = ff("compute " + scene + " --method montecarlo --rays 64 --receivers centroid --quiet --report " +
                      path("r.json"));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    ASSERT_EQ(report["warnings"].size(), 1u) << report["warnings"];
    EXPECT_EQ(report["rays"]["eye"]["unresolved"], 2);
}

TEST_F(CliRays, MonteCarloWritesMatrixErrorsAndReport) {
    const auto r = ff("compute 'builtin:cube?n=2' --method montecarlo --rays 1000 --seed 3 --receivers gauss:2 --quiet "
                      "--output " + path("F.csv") + " --error-output " + path("S.mtx") + " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // no "ignores visibility" warning
    const Matrix f = readMatrix(path("F.csv")), s = readMatrix(path("S.mtx"));
    ASSERT_EQ(f.n, 24u);
    ASSERT_EQ(s.n, 24u);
    for (size_t i = 0; i < f.n; ++i) {
        double sum = 0;
        for (size_t j = 0; j < f.n; ++j) {
            sum += f(i, j);
            EXPECT_GE(s(i, j), 0.0);
            if (f(i, j) == 0.0) {
                EXPECT_EQ(s(i, j), 0.0);
            }
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);  // closed cube: every ray lands on a patch
    }
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_EQ(report["method"], "montecarlo");
    EXPECT_EQ(report["visibility"], "ray-cast");
    EXPECT_EQ(report["parameters"]["seed"], 3);
    EXPECT_EQ(report["parameters"]["rays"], 1000);
    EXPECT_EQ(report["parameters"]["sampling"], "jittered");
    EXPECT_EQ(report["receiver_count"], 96);
    const auto& rays = report["rays"];
    EXPECT_EQ(rays["rays_cast"], 96000);
    EXPECT_EQ(rays["rays_missed"], 0);
    EXPECT_GT(rays["rays_per_second"].get<double>(), 0.0);
    EXPECT_EQ(rays["stratification"], "jittered 31x31 grid, serpentine order, 39 independent leftovers");
    EXPECT_GT(rays["sigma"]["max"].get<double>(), rays["sigma"]["mean"].get<double>());
    EXPECT_EQ(report["error_output"], path("S.mtx"));
}

TEST_F(CliRays, MonteCarloSameSeedSameMatrixForAnyThreadCount) {
    const std::string base = "compute 'builtin:cornell?n=2&blocks=1' --method montecarlo --rays 256 --quiet ";
    ASSERT_EQ(ff(base + "--threads 1 --output " + path("a.csv") + " --error-output " + path("sa.csv")).exitCode, 0);
    ASSERT_EQ(ff(base + "--threads 2 --output " + path("b.csv") + " --error-output " + path("sb.csv")).exitCode, 0);
    ASSERT_EQ(ff(base + "--seed 2 --output " + path("c.csv")).exitCode, 0);
    EXPECT_EQ(slurp(path("a.csv")), slurp(path("b.csv")));
    EXPECT_EQ(slurp(path("sa.csv")), slurp(path("sb.csv")));
    EXPECT_NE(slurp(path("a.csv")), slurp(path("c.csv")));
}

// A convex room: contour+visibility casts nothing and writes exactly what `exact` writes.
TEST_F(CliRays, ContourVisibilityOnAConvexRoomIsExactWithoutRays) {
    ASSERT_EQ(ff("compute 'builtin:cube?n=3' --method exact --quiet --output " + path("e.csv")).exitCode, 0);
    const auto r = ff("compute 'builtin:cube?n=3' --method contour+visibility --quiet --output " + path("v.csv") +
                      " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(slurp(path("e.csv")), slurp(path("v.csv")));
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_EQ(report["visibility"], "ray-cast");
    EXPECT_EQ(report["rays"]["visibility_pairs"], 0);
    EXPECT_EQ(report["rays"]["rays_cast"], 0);
    EXPECT_FALSE(report["rays"]["scene_may_occlude"].get<bool>());
}

TEST_F(CliRays, ContourVisibilityWithBlocksReportsWhatItCast) {
    const auto r = ff("compute 'builtin:cornell?n=2&blocks=1' --method contour+visibility --visibility-samples 3 "
                      "--quiet --by-surface --output " + path("S.csv") + " --error-output " + path("E.csv") +
                      " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    const auto& rays = report["rays"];
    EXPECT_EQ(report["parameters"]["visibility_samples"], 3);
    EXPECT_GT(rays["visibility_pairs"].get<int>(), 0);
    EXPECT_LT(rays["visibility_pairs"].get<int>(), rays["pairs"].get<int>());
    EXPECT_GT(rays["rays_cast"].get<int>(), 0);
    EXPECT_EQ(readMatrix(path("E.csv")).n, 7u);  // per surface, like the matrix
}

TEST_F(CliRays, PointMonteCarloWithinFourSigma) {
    const auto r = ff("point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method montecarlo --rays 65536 --seed 4 "
                      "--error-output " + path("s.csv"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto e = ff("point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method exact");
    const double mc = std::stod(r.out.substr(r.out.rfind(',') + 1));
    const double exact = std::stod(e.out.substr(e.out.rfind(',') + 1));
    const std::string sigmaLine = slurp(path("s.csv"));
    const double sigma = std::stod(sigmaLine.substr(sigmaLine.rfind(',') + 1));
    EXPECT_GT(sigma, 0.0);
    EXPECT_LE(std::abs(mc - exact), 4.0 * sigma);
}

TEST_F(CliRays, HelpAndVersionNameTheRayOptions) {
    const auto c = ff("compute --help");
    for (const char* opt : {"montecarlo", "contour+visibility", "--rays", "--seed", "--sampling", "--error-output",
                            "--visibility-samples"})
        EXPECT_NE(c.out.find(opt), std::string::npos) << opt;
    EXPECT_NE(ff("point --help").out.find("--rays"), std::string::npos);
    EXPECT_NE(ff("--version").out.find("rays: Embree 3."), std::string::npos);
}

// Bad values of the ray options exit 2, say what was wrong and write nothing.
TEST_F(CliRays, RejectsBadRayOptions) {
    const std::vector<std::pair<std::string, std::string>> calls = {
        {"compute builtin:cube --method montecarlo --rays 0", "--rays"},
        {"compute builtin:cube --method montecarlo --rays many", "--rays"},
        {"compute builtin:cube --method montecarlo --seed -1", "--seed"},
        {"compute builtin:cube --method montecarlo --seed 18446744073709551616", "--seed"},
        {"compute builtin:cube --method montecarlo --sampling sobol", "sobol"},
        {"compute builtin:cube --method montecarlo --receivers gauss:0", "gauss:K"},
        {"compute builtin:cube --method contour+visibility --visibility-samples 0", "--visibility-samples"},
        {"compute builtin:cube --method contour+visibility --visibility-samples 33", "--visibility-samples"},
        {"compute builtin:cube --method exact --error-output " + path("S.csv"), "--error-output"},
        {"compute builtin:cube --method hemicube --error-output " + path("S.csv"), "--error-output"},
        {"compute builtin:cube --method montecarlo --error-output " + path("S.txt"), ".csv, .mtx or .npy"},
        {"point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method contour+visibility", "contour+visibility"},
        {"point builtin:cube --at 0.5,0.5,0 --normal 0,0,1 --method exact --error-output " + path("s.csv"),
         "--error-output"},
    };
    for (const auto& [args, message] : calls) {
        const auto r = ff(args + (args.rfind("point", 0) == 0 ? "" : " --output " + path("F.csv")));
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
        EXPECT_FALSE(std::filesystem::exists(path("F.csv"))) << args;
        EXPECT_FALSE(std::filesystem::exists(path("S.csv"))) << args;
        EXPECT_FALSE(std::filesystem::exists(path("s.csv"))) << args;
    }
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// --method auto: the report says what was chosen, for which pairs and why, with every candidate's
// prediction; the matrix meets the tolerance against exact (a convex room: nothing to occlude).
TEST(CliAuto, ConvexRoomIsAnalyticAndMeetsTheTolerance) {
    const std::string dir = test::makeTempDir("ff-cli-auto");
    const auto r = ff("compute 'builtin:cube?n=3' --method auto --tolerance 1e-3 --output " + dir +
                      "/F.csv --report " + dir + "/r.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("method     auto (tolerance 0.001): no patch can hide another"), std::string::npos) << r.out;
    ASSERT_EQ(ff("compute 'builtin:cube?n=3' --method exact --quiet --output " + dir + "/E.csv").exitCode, 0);
    const Matrix f = readMatrix(dir + "/F.csv"), e = readMatrix(dir + "/E.csv");
    double d = 0.0;
    for (size_t k = 0; k < f.values.size(); ++k) d = std::max(d, std::abs(f.values[k] - e.values[k]));
    EXPECT_LE(d, 1e-3);
    const auto report = nlohmann::json::parse(slurp(dir + "/r.json"));
    EXPECT_EQ(report["method"], "auto");
    EXPECT_EQ(report["parameters"]["tolerance"], 1e-3);
    const auto& a = report["auto"];
    EXPECT_TRUE(a["meets_tolerance"].get<bool>());
    EXPECT_TRUE(a["chosen"]["occluded_pairs"].is_null());
    EXPECT_EQ(a["pairs"]["may_be_occluded"], 0);
    EXPECT_LE(a["predicted_error"].get<double>(), 1e-3);
    EXPECT_FALSE(a["why"].get<std::string>().empty());
    std::filesystem::remove_all(dir);
}

TEST(CliAuto, OccludedPairsGetAVisibilityMethodAndTheCandidatesAreListed) {
    const std::string dir = test::makeTempDir("ff-cli-auto");
    const auto r = ff("compute 'builtin:blocker?h=0.4&z=1.5' --method auto --tolerance 1e-2 --quiet --output " + dir +
                      "/F.csv --report " + dir + "/r.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto a = nlohmann::json::parse(slurp(dir + "/r.json"))["auto"];
    EXPECT_EQ(a["pairs"]["may_be_occluded"], 1);  // floor-target, across the blocker
    ASSERT_EQ(a["candidates_for_occluded_pairs"].size(), 5u);
    for (const auto& c : a["candidates_for_occluded_pairs"]) {
        EXPECT_TRUE(c.contains("predicted_error") && c.contains("predicted_seconds") && c.contains("basis")) << c;
    }
#if defined(FF_WITH_GL) || defined(FF_WITH_EMBREE)
    EXPECT_FALSE(a["chosen"]["occluded_pairs"].is_null());
    // The blocker's closed form (tests/study/occluded_reference_test): F(floor -> target) is the
    // unoccluded factor less the blocker's, 0.15489 for these sizes.
    const Matrix f = readMatrix(dir + "/F.csv");
    EXPECT_NEAR(f(2, 0), 0.154884568782, 1e-2);
#endif
    std::filesystem::remove_all(dir);
}

TEST(CliAuto, BadToleranceAndMisplacedOptionsExitTwo) {
    const auto zero = ff("compute builtin:cube --method auto --tolerance 0 --quiet");
    EXPECT_EQ(zero.exitCode, 2);
    EXPECT_NE(zero.err.find("--tolerance"), std::string::npos) << zero.err;
    const auto other = ff("compute builtin:cube --method exact --tolerance 1e-3 --quiet");
    EXPECT_EQ(other.exitCode, 2);
    EXPECT_NE(other.err.find("--tolerance: applies to --method auto and adaptive only"), std::string::npos) << other.err;
    const auto rule = ff("compute builtin:cube --method auto --receivers gauss:x --quiet");
    EXPECT_EQ(rule.exitCode, 2);
    EXPECT_NE(rule.err.find("--receivers"), std::string::npos) << rule.err;
    const auto sigma = ff("compute builtin:cube --method auto --error-output /tmp/ff-never.csv --quiet");
    EXPECT_EQ(sigma.exitCode, 2);
    EXPECT_NE(sigma.err.find("--error-output"), std::string::npos) << sigma.err;
}

TEST(CliStudy, BadSuiteAndUnwritableOutputExitTwo) {
    const auto bad = ff("study --suite huge --output /tmp/ff-never-written");
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("--suite"), std::string::npos) << bad.err;
    const auto unwritable = ff("study --suite quick --output /proc/ff-no/such");
    EXPECT_EQ(unwritable.exitCode, 2);
    EXPECT_NE(unwritable.err.find("--output"), std::string::npos) << unwritable.err;
}

TEST(CliStudy, QuickSuiteWritesCsvJsonAndSummary) {
    const std::string dir = test::makeTempDir("ff-cli-study");
    const auto r = ff("study --suite quick --output " + dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("runs in"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("hemicube"), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(dir + "/study.csv"));
    EXPECT_TRUE(std::filesystem::exists(dir + "/study.json"));
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ff
