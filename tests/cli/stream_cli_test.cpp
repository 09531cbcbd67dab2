// Streamed output (io/stream_writer.h, h5/h5_matrix.h) end to end: .mtx and .h5 hold the matrix the
// dense writers write, a run killed with SIGKILL and resumed ends with the same bytes (mtx) and arrays
// (h5) as an uninterrupted one, and a resume of another run is refused.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "io/matrix_writer.h"
#include "support/test_support.h"
#ifdef FF_WITH_HDF5
#include "h5/h5_matrix.h"
#endif

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;

test::CommandResult ff(const std::string& args) { return test::runCommand(kExe + " " + args); }

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class Stream : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::makeTempDir("ff-stream"); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

// A montecarlo run long enough to be killed part way (about 1.5 s on the 2-core build machine), in
// blocks of 32 rows.
const std::string kSlow = "'builtin:cube?n=12' --method montecarlo --rays 20000 --row-block 32 --quiet";

// Starts `args` in the background, waits until its journal says at least `rows` rows are done, and
// kills it with SIGKILL. Returns the rows done at the kill (0 when it finished first).
size_t killPartWay(const std::string& args, const std::string& output, size_t rows) {
    const std::string pidFile = output + ".pid";
    test::runCommand("(" + kExe + " compute " + args + " --output " + output + " > /dev/null 2>&1 & echo $! > " +
                     pidFile + ")");
    std::string pid = slurp(pidFile);
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    const std::string journal = output + ".partial/journal.json";
    size_t done = 0;
    for (int k = 0; k < 400; ++k) {  // up to 20 s
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        try {
            done = nlohmann::json::parse(slurp(journal)).at("rows_done").get<size_t>();
        } catch (const std::exception&) {
            continue;  // not written yet, or being replaced
        }
        if (done >= rows) break;
    }
    // Gone, or a zombie nobody reaps (its parent shell has exited): at most 10 s.
    test::runCommand("kill -9 " + pid + " 2>/dev/null; for k in $(seq 200); do [ -e /proc/" + pid +
                     " ] || break; grep -q ' Z ' /proc/" + pid + "/stat 2>/dev/null && break; sleep 0.05; done");
    return done;
}

TEST_F(Stream, MtxHoldsTheDenseMatrixAndStreamsWithoutTheDenseWriter) {
    ASSERT_EQ(ff("compute 'builtin:cornell?blocks=1' --method exact --quiet --output " + path("E.csv")).exitCode, 0);
    const auto e = ff("compute 'builtin:cornell?blocks=1' --method exact --quiet --output " + path("E.mtx") +
                      " --report " + path("e.json"));
    ASSERT_EQ(e.exitCode, 0) << e.err;
    EXPECT_EQ(readMatrix(path("E.mtx")).values, readMatrix(path("E.csv")).values);
    // exact streams by row blocks here: its transposes are not kept.
    EXPECT_TRUE(nlohmann::json::parse(slurp(path("e.json")))["reciprocity_error"].is_null());
    // adaptive computes its whole matrix first: its statistics are those of a dense run.
    const std::string ad = "'builtin:cornell?blocks=1' --method adaptive --tolerance 1e-3 --quiet";
    ASSERT_EQ(ff("compute " + ad + " --output " + path("A.mtx") + " --report " + path("a.json")).exitCode, 0);
    EXPECT_FALSE(nlohmann::json::parse(slurp(path("a.json")))["reciprocity_error"].is_null());
    const std::string mc = "'builtin:cornell?blocks=1' --method montecarlo --rays 256 --quiet";
    ASSERT_EQ(ff("compute " + mc + " --output " + path("F.csv")).exitCode, 0);
    const auto r = ff("compute " + mc + " --output " + path("F.mtx") + " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readMatrix(path("F.mtx")).values, readMatrix(path("F.csv")).values);
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_EQ(report["stream"]["format"], "mtx");
    EXPECT_TRUE(report["stream"]["rows_computed_by_blocks"].get<bool>());
    EXPECT_TRUE(report["reciprocity_error"].is_null());  // rows computed block by block: transposes not kept
    EXPECT_GT(report["peak_rss_bytes"].get<double>(), 0.0);
    EXPECT_FALSE(std::filesystem::exists(path("F.mtx.partial")));
}

TEST_F(Stream, KilledAndResumedMtxIsTheSameBytes) {
    ASSERT_EQ(ff("compute " + kSlow + " --output " + path("full.mtx")).exitCode, 0);
    const size_t done = killPartWay(kSlow, path("part.mtx"), 64);
    ASSERT_GE(done, 64u) << "the run was not seen part way";
    if (done >= 864) GTEST_SKIP() << "the run finished before it could be killed";
    EXPECT_FALSE(std::filesystem::exists(path("part.mtx")));
    const auto r = ff("compute " + kSlow + " --output " + path("part.mtx") + " --resume --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_GE(nlohmann::json::parse(slurp(path("r.json")))["stream"]["resumed_at_row"].get<size_t>(), 64u);
    EXPECT_EQ(slurp(path("part.mtx")), slurp(path("full.mtx")));
    EXPECT_FALSE(std::filesystem::exists(path("part.mtx.partial")));
}

TEST_F(Stream, ResumeOfAnotherRunIsRefused) {
    const size_t done = killPartWay(kSlow, path("part.mtx"), 32);
    ASSERT_GE(done, 32u);
    if (done >= 864) GTEST_SKIP() << "the run finished before it could be killed";
    const std::string other = "'builtin:cube?n=12' --method montecarlo --rays 2000 --row-block 32 --quiet";
    const auto r = ff("compute " + other + " --output " + path("part.mtx") + " --resume");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("was started by another run"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("options.rays"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("part.mtx.partial"), std::string::npos) << r.err;
    // Without --resume the old run is replaced and the new one completes.
    EXPECT_EQ(ff("compute " + other + " --output " + path("part.mtx")).exitCode, 0);
    EXPECT_TRUE(std::filesystem::exists(path("part.mtx")));
}

TEST_F(Stream, ResumeNeedsAStreamedOutput) {
    const auto r = ff("compute builtin:cornell --quiet --resume --output " + path("F.csv"));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
}

// The check: --drop-below 1e-3 on a closed cube n=6 leaves it symmetric to 1e-15, rows 1 to
// 1e-12 and nothing below 1e-3.
TEST_F(Stream, DropBelowKeepsReciprocityAndClosure) {
    const auto r = ff("compute 'builtin:cube?n=6' --method exact --drop-below 1e-3 --quiet --output " + path("F.mtx") +
                      " --report " + path("r.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Matrix f = readMatrix(path("F.mtx"));
    ASSERT_EQ(f.n, 216u);
    const double area = 1.0 / 36.0;  // every patch: a unit face in 6×6
    for (size_t i = 0; i < f.n; ++i) {
        double sum = 0.0;
        for (size_t j = 0; j < f.n; ++j) {
            sum += f(i, j);
            if (f(i, j) != 0.0) {
                EXPECT_GE(f(i, j), 1e-3);
            }
            EXPECT_LE(std::abs(area * f(i, j) - area * f(j, i)), 1e-15 * area);
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);
    }
    const auto report = nlohmann::json::parse(slurp(path("r.json")));
    EXPECT_GT(report["truncation"]["dropped_entries"].get<size_t>(), 0u);
    EXPECT_EQ(report["truncation"]["dropped_per_row"].size(), 216u);
    EXPECT_LE(report["truncation"]["max_row_change_after_rescaling"].get<double>(), 1e-12);
    EXPECT_EQ(ff("compute builtin:cornell --drop-below 1e-3 --by-surface --quiet --output " + path("S.csv")).exitCode, 2);
}

#ifdef FF_WITH_HDF5
TEST_F(Stream, H5IsCsrOfTheMatrixWithAreasErrorsAndIdentity) {
    const std::string args = "'builtin:cornell?blocks=1' --method montecarlo --rays 500 --receivers gauss:2 --quiet";
    ASSERT_EQ(ff("compute " + args + " --output " + path("F.csv") + " --error-output " + path("E.csv")).exitCode, 0);
    const auto r = ff("compute " + args + " --output " + path("F.h5"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Hdf5Matrix h = readHdf5Matrix(path("F.h5"));
    const Matrix dense = readMatrix(path("F.csv")), errors = readMatrix(path("E.csv"));
    EXPECT_EQ(toDense(h.f).values, dense.values);
    ASSERT_EQ(h.error.size(), h.f.nonzeros());
    for (size_t i = 0; i < h.f.n; ++i)
        for (size_t k = h.f.rowStart[i]; k < h.f.rowStart[i + 1]; ++k) EXPECT_EQ(h.error[k], errors(i, h.f.column[k]));
    EXPECT_EQ(h.areas.size(), h.f.n);
    const auto identity = nlohmann::json::parse(h.identity);
    EXPECT_EQ(identity["method"], "montecarlo");
    EXPECT_EQ(identity["options"]["rays"], 500);
    // h5py, as a user reads it (python3-h5py; the layout is documented in h5/h5_matrix.h).
    if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
    const auto py = test::runCommand("/usr/bin/python3 -c \"import h5py; f = h5py.File('" + path("F.h5") +
                                     "'); print(f.attrs['format'].decode() if isinstance(f.attrs['format'], bytes) "
                                     "else f.attrs['format'], f['indptr'].shape[0], f['data'].shape[0])\"");
    if (py.exitCode != 0 && py.err.find("No module named") != std::string::npos) GTEST_SKIP() << py.err;
    ASSERT_EQ(py.exitCode, 0) << py.err;
    EXPECT_EQ(py.out, "csr " + std::to_string(h.f.n + 1) + " " + std::to_string(h.f.nonzeros()) + "\n");
}

TEST_F(Stream, KilledAndResumedH5IsTheSameArrays) {
    ASSERT_EQ(ff("compute " + kSlow + " --output " + path("full.h5")).exitCode, 0);
    const size_t done = killPartWay(kSlow, path("part.h5"), 64);
    ASSERT_GE(done, 64u);
    if (done >= 864) GTEST_SKIP() << "the run finished before it could be killed";
    ASSERT_EQ(ff("compute " + kSlow + " --output " + path("part.h5") + " --resume").exitCode, 0);
    const Hdf5Matrix a = readHdf5Matrix(path("full.h5")), b = readHdf5Matrix(path("part.h5"));
    EXPECT_EQ(a.f.rowStart, b.f.rowStart);
    EXPECT_EQ(a.f.column, b.f.column);
    EXPECT_EQ(a.f.value, b.f.value);
    EXPECT_EQ(a.error, b.error);
    EXPECT_EQ(a.areas, b.areas);
    EXPECT_EQ(a.identity, b.identity);
}

TEST_F(Stream, AdaptiveSparseStreamsToH5) {
    ASSERT_EQ(ff("compute 'builtin:cube?n=4&box=0.3' --method adaptive --sparse --quiet --output " + path("F.mtx")).exitCode, 0);
    ASSERT_EQ(ff("compute 'builtin:cube?n=4&box=0.3' --method adaptive --sparse --quiet --output " + path("F.h5")).exitCode, 0);
    EXPECT_EQ(toDense(readHdf5Matrix(path("F.h5")).f).values, readMatrix(path("F.mtx")).values);
}
#endif

// --rows A:B computes those rows only, bit for bit the whole run's, and writes the others empty: parts
// of one scene run apart add up to its matrix. A resume with other rows is another run.
TEST_F(Stream, RowsComputeAPartThatAddsUpToTheWhole) {
    const std::string scene = "'builtin:cube?n=4&box=0.3' --row-block 8 --quiet";
    for (const std::string m : {"--method exact", "--method montecarlo --rays 300", "--method adaptive"}) {
        ASSERT_EQ(ff("compute " + scene + " " + m + " --output " + path("all.mtx")).exitCode, 0) << m;
        const Matrix all = readMatrix(path("all.mtx"));
        const size_t n = all.n;
        ASSERT_GT(n, size_t(40));
        Matrix sum(n);
        for (const std::string part : {":13", "13:40", "40:"}) {
            const auto r = ff("compute " + scene + " " + m + " --rows " + part + " --output " + path("part.mtx") +
                              " --report " + path("r.json"));
            ASSERT_EQ(r.exitCode, 0) << m << " " << part << ": " << r.err;
            const Matrix p = readMatrix(path("part.mtx"));
            ASSERT_EQ(p.n, n);
            const auto rows = nlohmann::json::parse(slurp(path("r.json")))["rows"];
            const size_t first = rows[0].get<size_t>(), last = rows[1].get<size_t>();
            for (size_t i = 0; i < n; ++i)
                for (size_t j = 0; j < n; ++j) {
                    const bool inside = i >= first && i < last;
                    if (!inside) {
                        ASSERT_EQ(p(i, j), 0.0) << m << " " << part << " row " << i;
                    } else {
                        ASSERT_EQ(p(i, j), all(i, j)) << m << " " << part << " row " << i;
                    }
                    sum(i, j) += p(i, j);
                }
        }
        EXPECT_EQ(sum.values, all.values) << m;
    }
    // A killed run of some rows resumes only with the same rows.
    const size_t done = killPartWay(kSlow + " --rows 0:800", path("p.mtx"), 32);
    if (done > 0 && done < 864) {
        const auto other = ff("compute " + kSlow + " --rows 0:700 --resume --output " + path("p.mtx"));
        EXPECT_EQ(other.exitCode, 2) << other.err;
        EXPECT_NE(other.err.find("options.rows"), std::string::npos) << other.err;
    }
    for (const std::string bad : {"5", "7:3", "3:3", "0:9999", "a:b", "-1:4", "1:2:3"}) {
        const auto r = ff("compute 'builtin:cube?n=4' --method exact --quiet --rows " + bad + " --output " + path("x.mtx"));
        EXPECT_EQ(r.exitCode, 2) << bad;
        EXPECT_NE(r.err.find("--rows"), std::string::npos) << bad << ": " << r.err;
    }
}

#ifdef FF_TEST_MPI
// mpirun -np 2 (Open MPI runs as root only with --allow-run-as-root; --oversubscribe lets two ranks
// share a machine of fewer slots): the same bytes as one process, for a method computed block by
// block over the ranks and one computed whole on rank 0.
test::CommandResult mpi2(const std::string& args) {
    return test::runCommand("timeout 120 mpirun --allow-run-as-root --oversubscribe -np 2 " + kExe + " compute " + args);
}

TEST_F(Stream, TwoMpiRanksWriteTheOneProcessBytes) {
    for (const std::string& m : {std::string("--method montecarlo --rays 500 --receivers gauss:2"),
                                 std::string("--method exact"), std::string("--method hemicube --resolution 16"),
                                 std::string("--method montecarlo --rays 200 --rows 20:100")}) {
        const std::string args = "'builtin:cube?n=6&box=0.4' " + m + " --row-block 16 --quiet --output ";
        const auto one = ff("compute " + args + path("one.mtx"));
        if (m.find("hemicube") != std::string::npos) FF_SKIP_WITHOUT_GL(one);
        ASSERT_EQ(one.exitCode, 0) << one.err;
        const auto two = mpi2(args + path("two.mtx") + " --report " + path("r.json"));
        ASSERT_EQ(two.exitCode, 0) << m << ": " << two.err;
        EXPECT_EQ(slurp(path("two.mtx")), slurp(path("one.mtx"))) << m;
        const auto report = nlohmann::json::parse(slurp(path("r.json")));
        EXPECT_EQ(report["mpi"]["ranks"], 2) << m;
        if (m.find("exact") == std::string::npos) {
            // every block of 16 rows (222 patches: 14 blocks) handed out to one rank or the other
            const auto& per = report["mpi"]["blocks_per_rank"];
            EXPECT_EQ(per[0].get<size_t>() + per[1].get<size_t>(), report["mpi"]["blocks"].get<size_t>()) << m;
            // each rank's method report covers the blocks it computed: together, every receiver once
            const auto& ranks = report["mpi"]["rank_reports"];
            ASSERT_EQ(ranks.size(), 2u) << m;
            if (m.find("hemicube") != std::string::npos) {
                EXPECT_EQ(ranks[0]["fragment"]["raster"]["hemicubes_rendered"].get<size_t>() +
                              ranks[1]["fragment"]["raster"]["hemicubes_rendered"].get<size_t>(),
                          222u);
            }
        }
    }
}

TEST_F(Stream, AFailingMpiRunEndsEveryRank) {
    const auto r = mpi2("no-such-scene.obj --quiet --output " + path("x.mtx"));
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.exitCode, 124) << "mpirun hung";  // timeout's code
    EXPECT_NE(r.err.find("no-such-scene.obj"), std::string::npos) << r.err;
}
#endif

}  // namespace
}  // namespace ff
