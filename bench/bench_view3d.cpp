// formfactor against View3D 3.2 (Walton, NIST; NREL/View3D-3.2), side by side in one run (issue 7).
//
//   ff_bench_view3d [--view3d PATH] [--formfactor PATH] [--sizes 4,8,12,24] [--furnished N] [--box S]
//                   [--out bench/results/view3d.csv] [--work DIR] [--crosscheck-samples K] [--timeout S]
//                   [--quick]
//
// Rooms: builtin:cube?n=k (the unit cube, k x k inward squares per face) and builtin:cube?n=k&box=S (a
// centred box of side S inside, its 6 faces ordinary surfaces), for every k of --sizes, and one
// builtin:furnished-room?n=N (five boxes on the floor and against walls: the adjacent obstruction).
// Each room goes through `formfactor convert` to a .vs3; copies differ only in the C record:
//   - `View3D room.vs3 out.bin` at eps 1e-4 and 1e-6 with out=1: View3D's binary output, float32 F,
//     so its error is not inflated by the text output's 6 decimals (5e-7);
//   - `formfactor view3d room.vs3 out.bin --threads 0` at eps 1e-4 on the same file (out=1), and at
//     eps 1e-8 with out=0 (View3D's text output, 10 decimals there: float32 would hide its errors).
//     View3D is serial; formfactor uses every core (--threads 0).
// Both run with encl=0 (no row normalisation), as subprocesses in a scratch folder (View3D writes
// VIEW3D.LOG into its working directory). Wall time from fork to wait4, median of 3 when the first
// run takes under 1 s, of 11 under 0.1 s, of 31 under 20 ms (a few milliseconds' run varies by tens
// of percent on the 2-core VM), a room's four runs taking turns (runInTurns); peak RSS of the child from wait4's rusage.
// Errors against a reference, over all N^2 entries: max |F - R|, RMS, and max over rows of
// |sum_j F_ij - sum_j R_ij|. Two measures need no reference: the closure, max over rows of
// |sum_j F_ij - S_i| with S_i the exact row sum of these closed rooms (1, less the part of a room
// patch that a piece of furniture resting on it covers: that part sees only back faces), and
// max (F - F_unobstructed), how far a tool exceeds the unobstructed factor (which no visibility can
// do: the u-dales#359 failure).
//   - Unobstructed rooms (sceneMayOcclude false): R = computePairMatrix(PairMethod::Exact), in process,
//     ~1e-14 on the cube.
//   - Obstructed rooms: R = formfactor's tightest run, `compute --method adaptive --tolerance 1e-10`
//     (binary64 .npy) when this formfactor has the method, else `view3d` at eps 1e-10 (text). It is
//     trusted only when (a) every row closes within 1e-9, (b) no entry exceeds the unobstructed factor
//     by more than 1e-9 and (c) every entry agrees with the independent contour+visibility method
//     (exact pair factors times a ray-cast K x K visible fraction) within 3 sigma + F_unobstructed/K,
//     sigma its stated error: (c) catches gross errors only (a shadow missing or misplaced), (a) is the
//     sharp test. The CSV gives each number and the verdict; a row without a trusted reference claims
//     no error (its max_abs_err is empty) and the table shows the closure instead.
// Prints a Markdown table (and whether the floors are met) to stdout. Not a test: no asserts.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analytic/pair_matrix.h"
#include "analytic/polygon_polygon.h"
#include "core/builtin_scenes.h"
#include "core/matrix.h"
#include "io/matrix_writer.h"
#include "io/view3d_file.h"

using namespace ff;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Options {
    std::string view3d;  // empty: formfactor only
    std::string formfactor;
    std::vector<int> sizes{4, 8, 12, 24};
    int furnished = 12;
    double box = 0.3;
    std::string out = "bench/results/view3d.csv";
    std::string work;
    int crosscheckSamples = 0;  // 0: 8 up to 1000 patches, 4 above (K^4 rays per blocked pair)
    double timeout = 3600.0;
    bool quick = false;
};

[[noreturn]] void usage(const std::string& problem) {
    std::fprintf(stderr,
                 "ff_bench_view3d: %s\nusage: ff_bench_view3d [--view3d PATH] [--formfactor PATH] "
                 "[--sizes 4,8,12,24] [--furnished N] [--box S] [--out FILE.csv] [--work DIR] "
                 "[--crosscheck-samples K] [--timeout SECONDS] [--quick]\n",
                 problem.c_str());
    std::exit(2);
}

double parseNumber(const std::string& option, const std::string& text) {
    size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(v)) usage(option + ": expected a number, got '" + text + "'");
    return v;
}

int parsePositiveInt(const std::string& option, const std::string& text) {
    const double v = parseNumber(option, text);
    if (v != std::floor(v) || v < 1 || v > 200) usage(option + ": expected an integer from 1 to 200, got '" + text + "'");
    return static_cast<int>(v);
}

// The formfactor binary beside this one (build/bench/ -> build/src/formfactor), else on PATH.
std::string defaultFormfactor(const char* argv0) {
    std::error_code ec;
    const fs::path self = fs::canonical("/proc/self/exe", ec);
    const fs::path sibling = (ec ? fs::path(argv0) : self).parent_path().parent_path() / "src" / "formfactor";
    return fs::exists(sibling) ? sibling.string() : std::string("formfactor");
}

Options parseOptions(int argc, char** argv) {
    Options o;
    o.formfactor = defaultFormfactor(argv[0]);
    bool sizesGiven = false, furnishedGiven = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage(a + " needs a value");
            return argv[++i];
        };
        if (a == "--view3d") {
            o.view3d = value();
        } else if (a == "--formfactor") {
            o.formfactor = value();
        } else if (a == "--sizes") {
            o.sizes.clear();
            std::stringstream s(value());
            for (std::string item; std::getline(s, item, ',');) o.sizes.push_back(parsePositiveInt(a, item));
            if (o.sizes.empty()) usage("--sizes: expected a list such as 4,8,12,24");
            sizesGiven = true;
        } else if (a == "--furnished") {
            o.furnished = parsePositiveInt(a, value());
            furnishedGiven = true;
        } else if (a == "--box") {
            o.box = parseNumber(a, value());
            if (!(o.box > 0.0 && o.box < 1.0)) usage("--box: the side must be > 0 and < 1");
        } else if (a == "--out") {
            o.out = value();
        } else if (a == "--work") {
            o.work = value();
        } else if (a == "--crosscheck-samples") {
            o.crosscheckSamples = parsePositiveInt(a, value());
            if (o.crosscheckSamples > 32) usage("--crosscheck-samples: at most 32");
        } else if (a == "--timeout") {
            o.timeout = parseNumber(a, value());
            if (o.timeout <= 0) usage("--timeout: must be > 0");
        } else if (a == "--quick") {
            o.quick = true;
        } else if (a == "--help" || a == "-h") {
            usage("help");
        } else {
            usage("unknown option '" + a + "'");
        }
    }
    if (o.quick) {  // a smoke run: the smallest rooms only
        if (!sizesGiven) o.sizes = {4};
        if (!furnishedGiven) o.furnished = 2;
    }
    return o;
}

// ---- subprocesses --------------------------------------------------------------------------------

struct Run {
    int status = -1;       // exit code, or 128 + signal
    bool timedOut = false;  // killed by the watchdog
    double seconds = 0.0;  // wall clock, fork to wait4
    double peakRssMiB = 0.0;
};

// Runs argv[0] with its stdout and stderr in `logStem`.out/.err, in `cwd`. A watchdog thread kills
// the child after `timeout` seconds of wall clock; the parent blocks in wait4, so the time measured is
// the child's own.
Run runOnce(const std::vector<std::string>& args, const fs::path& cwd, const std::string& logStem, double timeout) {
    std::vector<char*> argv;
    for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    const std::string outPath = logStem + ".out", errPath = logStem + ".err";
    const auto t0 = Clock::now();
    const pid_t pid = fork();
    if (pid < 0) {
        std::perror("fork");
        std::exit(1);
    }
    if (pid == 0) {
        if (chdir(cwd.c_str()) != 0) _exit(126);
        const int out = open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err = open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out < 0 || err < 0) _exit(126);
        dup2(out, 1);
        dup2(err, 2);
        const int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, 0);  // View3D asks for file names interactively when it has none
        execvp(argv[0], argv.data());
        _exit(127);
    }
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false, killed = false;
    std::thread watchdog([&] {
        std::unique_lock lock(mutex);
        if (!finished.wait_for(lock, std::chrono::duration<double>(timeout), [&] { return done; })) {
            kill(pid, SIGKILL);
            killed = true;
        }
    });
    // Wait for the exit without reaping, so the watchdog can never signal a recycled pid.
    siginfo_t info{};
    while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0) {
        if (errno != EINTR) {
            std::perror("waitid");
            std::exit(1);
        }
    }
    Run r;
    r.seconds = since(t0);
    {
        std::lock_guard lock(mutex);
        done = true;
    }
    finished.notify_one();
    watchdog.join();
    int status = 0;
    rusage usage{};
    while (wait4(pid, &status, 0, &usage) < 0) {
        if (errno != EINTR) {
            std::perror("wait4");
            std::exit(1);
        }
    }
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.timedOut = killed;
    r.peakRssMiB = static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
    return r;
}

// One command of runInTurns: its arguments, working folder and log stem.
struct Timed {
    std::vector<std::string> args;
    fs::path cwd;
    std::string logStem;
};

// Each command's median wall time: 3 runs when its first is under 1 s, 11 under 0.1 s, 31 under 20 ms
// (where the host's share of the second core moves a run by 10-20%, 11 runs' medians still moved
// ~5% from one bench run to the next), the commands
// taking turns, one run of each per round, so that all see the machine as it is then (on the 2-core VM a
// few milliseconds' run varies by tens of percent from one minute to the next). A failed run ends its
// command's runs; the peak RSS is the largest of its runs. runs[k]: how many command k made.
std::vector<Run> runInTurns(const std::vector<Timed>& commands, double timeout, std::vector<int>& runs) {
    const size_t m = commands.size();
    std::vector<std::vector<Run>> all(m);
    std::vector<size_t> wanted(m, 1);
    std::vector<bool> failed(m, false);
    for (bool pending = true; pending;) {
        pending = false;
        for (size_t k = 0; k < m; ++k) {
            if (failed[k] || all[k].size() >= wanted[k]) continue;
            const Timed& c = commands[k];
            all[k].push_back(runOnce(c.args, c.cwd, c.logStem, timeout));
            if (all[k].back().status != 0) {
                failed[k] = true;
                continue;
            }
            const double first = all[k].front().seconds;
            wanted[k] = first >= 1.0 ? 1 : first >= 0.1 ? 3 : first >= 0.02 ? 11 : 31;
            pending = pending || all[k].size() < wanted[k];
        }
    }
    std::vector<Run> medians(m);
    runs.assign(m, 0);
    for (size_t k = 0; k < m; ++k) {
        runs[k] = int(all[k].size());
        if (failed[k]) {
            medians[k] = all[k].back();
            continue;
        }
        std::vector<Run> sorted = all[k];
        std::sort(sorted.begin(), sorted.end(), [](const Run& a, const Run& b) { return a.seconds < b.seconds; });
        medians[k] = sorted[sorted.size() / 2];
        for (const Run& r : sorted) medians[k].peakRssMiB = std::max(medians[k].peakRssMiB, r.peakRssMiB);
    }
    return medians;
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The 1-minute load average: the machine may be shared, and timings are only as steady as it is.
double loadAverage() {
    std::ifstream in("/proc/loadavg");
    double load = NAN;
    in >> load;
    return load;
}

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
            return line.substr(line.find(':') + 2);
    return "unknown CPU";
}

std::string firstLine(const fs::path& path) {
    const std::string text = readFile(path);
    return text.substr(0, text.find('\n'));
}

std::string lastLine(const fs::path& path) {
    std::string text = readFile(path);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const size_t nl = text.rfind('\n');
    return nl == std::string::npos ? text : text.substr(nl + 1);
}

// ---- View3D files --------------------------------------------------------------------------------

// A copy of `vs3` with its C record replaced by ours (before the F record, where View3D reads it).
void writeVs3WithControls(const std::string& vs3, const fs::path& path, double eps, int out) {
    std::stringstream in(vs3);
    std::ofstream o(path);
    char control[128];
    std::snprintf(control, sizeof control, "C eps=%.3g encl=0 out=%d\n", eps, out);
    bool written = false;
    for (std::string line; std::getline(in, line);) {
        const size_t first = line.find_first_not_of(" \t");
        const char key = first == std::string::npos ? '\0' : line[first];
        if (key == 'C' || key == 'c') continue;
        if (!written && (key == 'F' || key == 'f')) {
            o << control;
            written = true;
        }
        o << line << '\n';
    }
    if (!written) throw std::runtime_error("no F record in the converted .vs3");
}

// Either form of View3D's output (text from formfactor, binary from View3D), checked against N.
std::optional<Matrix> readView3DOutput(const fs::path& path, size_t n, std::string* problem) {
    try {
        View3DFile file = readView3DFile(path.string());
        if (file.f.n != n) {
            *problem = path.string() + " has " + std::to_string(file.f.n) + " surfaces, expected " + std::to_string(n);
            return std::nullopt;
        }
        return std::move(file.f);
    } catch (const std::exception& e) {
        *problem = e.what();
        return std::nullopt;
    }
}

// ---- errors --------------------------------------------------------------------------------------

struct Errors {
    double maxAbs = 0.0, rms = 0.0, maxRowSum = 0.0;
    double overUnobstructed = 0.0;  // max (F - F_unobstructed), 0 when never above
};

Errors compare(const Matrix& f, const Matrix& ref, const Matrix& unobstructed) {
    Errors e;
    double sq = 0.0;
    for (size_t i = 0; i < f.n; ++i) {
        double rowF = 0.0, rowR = 0.0;
        for (size_t j = 0; j < f.n; ++j) {
            const double d = f(i, j) - ref(i, j);
            e.maxAbs = std::max(e.maxAbs, std::abs(d));
            sq += d * d;
            rowF += f(i, j);
            rowR += ref(i, j);
            e.overUnobstructed = std::max(e.overUnobstructed, f(i, j) - unobstructed(i, j));
        }
        e.maxRowSum = std::max(e.maxRowSum, std::abs(rowF - rowR));
    }
    e.rms = std::sqrt(sq / static_cast<double>(f.values.size()));
    return e;
}

// What every row of a closed room sums to, exactly. Surfaces 0..5 are the room's faces (builtin:cube
// and builtin:furnished-room list them first), axis-aligned rectangles; every later surface is one
// axis-aligned piece of furniture or the box, whose bounds are those of its patches. Where a piece
// rests on the floor or stands against a wall it has no face, and the room's patches there are partly
// covered: points of a covered part Q see the piece's inside, back faces that count for no patch, and
// the other covered parts Q' of the same piece (a cabinet's floor and wall), with nothing between
// inside the box. So row i sums to
//     1 - sum_Q A_Q / A_i + sum_Q sum_Q' A_Q F(Q -> Q') / A_i,
// the last term by the exact polygon-to-polygon factor (unobstructed inside the convex box).
std::vector<double> expectedRowSums(const Scene& scene) {
    constexpr size_t kRoomSurfaces = 6;
    auto bounds = [](const std::vector<Vec3>& points, Vec3& lo, Vec3& hi) {
        for (const Vec3& v : points)
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], v[a]);
                hi[a] = std::max(hi[a], v[a]);
            }
    };
    std::vector<std::pair<Vec3, Vec3>> pieces(scene.surfaces.size(), {Vec3(1e300), Vec3(-1e300)});
    for (const Patch& p : scene.patches) {
        auto& [lo, hi] = pieces[static_cast<size_t>(p.surface)];
        bounds(p.vertices, lo, hi);
    }
    struct Covered {
        size_t patch;
        std::vector<Vec3> polygon;  // counter-clockwise about the patch's normal
    };
    std::vector<std::vector<Covered>> covered(pieces.size());
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        const Patch& p = scene.patches[i];
        if (static_cast<size_t>(p.surface) >= kRoomSurfaces) continue;
        Vec3 lo(1e300), hi(-1e300);
        bounds(p.vertices, lo, hi);
        int axis = 0;  // the patch's plane is normal to `axis`
        for (int a = 1; a < 3; ++a)
            if (std::abs(p.normal[a]) > std::abs(p.normal[axis])) axis = a;
        const int b = (axis + 1) % 3, c = (axis + 2) % 3;
        for (size_t s = kRoomSurfaces; s < pieces.size(); ++s) {
            const auto& [blo, bhi] = pieces[s];
            if (blo[axis] != lo[axis] && bhi[axis] != lo[axis]) continue;  // not resting on this plane
            Vec3 qlo = lo, qhi = hi;
            for (int a : {b, c}) {
                qlo[a] = std::max(lo[a], blo[a]);
                qhi[a] = std::min(hi[a], bhi[a]);
            }
            if (qlo[b] >= qhi[b] || qlo[c] >= qhi[c]) continue;
            std::vector<Vec3> q(4, qlo);
            q[1][b] = qhi[b];
            q[2][b] = qhi[b];
            q[2][c] = qhi[c];
            q[3][c] = qhi[c];
            if (dot(cross(q[1] - q[0], q[3] - q[0]), p.normal) < 0.0) std::swap(q[1], q[3]);
            covered[s].push_back({i, std::move(q)});
        }
    }
    std::vector<double> expected(scene.patches.size(), 1.0);
    for (const std::vector<Covered>& parts : covered)
        for (const Covered& q : parts) {
            const Patch& p = scene.patches[q.patch];
            const double areaQ = length(cross(q.polygon[1] - q.polygon[0], q.polygon[3] - q.polygon[0]));
            double exchange = 0.0;  // A_Q F(Q -> the piece's other covered parts)
            for (const Covered& other : parts) {
                const Vec3& n = scene.patches[other.patch].normal;
                if (dot(n, p.normal) > 0.5) continue;  // the same plane: no exchange
                exchange += exactAreaFormFactor(q.polygon, p.normal, other.polygon, n);
            }
            expected[q.patch] += (exchange - areaQ) / p.area;
        }
    return expected;
}

double closureError(const Matrix& f, const std::vector<double>& expected) {
    double worst = 0.0;
    for (size_t i = 0; i < f.n; ++i) {
        double s = 0.0;
        for (size_t j = 0; j < f.n; ++j) s += f(i, j);
        worst = std::max(worst, std::abs(s - expected[i]));
    }
    return worst;
}

// ---- rooms ---------------------------------------------------------------------------------------

struct Room {
    std::string name, spec;
};

struct Reference {
    Matrix f;
    std::string source = "none";  // how it was computed
    bool trusted = false;
    std::string status;
    double seconds = 0.0;
    // Cross-check (obstructed rooms): contour+visibility.
    int crosscheckSamples = 0;
    double crosscheckMaxDiff = NAN, crosscheckMaxSigma = NAN, crosscheckSeconds = NAN, crosscheckClosure = NAN;
    size_t beyondCrosscheck = 0;
    double selfOverUnobstructed = NAN, closure = NAN;
    double statedError = NAN;  // what the reference itself claims
};

struct ToolRun {
    std::string tool;  // formfactor | View3D
    double eps = 0.0;
    std::string threads;
    Run run;
    int runs = 0;
    double load = NAN;  // 1-minute load average just before the run
    bool ok = false;
    std::string problem;
    Errors errors;
    double closure = NAN;  // max over rows |sum_j F_ij - the exact row sum|, needs no reference
};

std::string fmt(double v, const char* f = "%.3g") {
    if (std::isnan(v)) return "";
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

std::string csvQuote(const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

class Bench {
public:
    explicit Bench(Options o) : o_(std::move(o)) {}

    int run() {
        work_ = o_.work.empty() ? fs::temp_directory_path() / ("ff-bench-view3d-" + std::to_string(getpid()))
                                : fs::path(o_.work);
        fs::create_directories(work_);
        work_ = fs::canonical(work_);
        const unsigned cores = std::thread::hardware_concurrency();
        std::printf("machine:    %s, %u hardware threads, load average %.2f\n", cpuModel().c_str(), cores,
                    loadAverage());
        std::printf("formfactor: %s (--threads 0: %u threads)\nView3D:     %s (serial)\nscratch:    %s\n\n",
                    o_.formfactor.c_str(), cores, o_.view3d.empty() ? "(not given)" : o_.view3d.c_str(),
                    work_.c_str());
        std::vector<Room> rooms;
        char box[32];
        std::snprintf(box, sizeof box, "%g", o_.box);
        for (int k : o_.sizes) {
            const std::string n = std::to_string(k);
            rooms.push_back({"cube k=" + n, "builtin:cube?n=" + n});
            rooms.push_back({"cube k=" + n + " + box", "builtin:cube?n=" + n + "&box=" + box});
        }
        rooms.push_back({"furnished n=" + std::to_string(o_.furnished),
                         "builtin:furnished-room?n=" + std::to_string(o_.furnished)});

        if (fs::path(o_.out).has_parent_path()) fs::create_directories(fs::path(o_.out).parent_path());
        std::FILE* csv = std::fopen(o_.out.c_str(), "w");
        if (!csv) {
            std::fprintf(stderr, "ff_bench_view3d: cannot write %s\n", o_.out.c_str());
            return 2;
        }
        std::fprintf(csv,
                     "room,spec,patches,obstructed,tool,eps,threads,seconds,runs,peak_rss_mib,status,max_abs_err,"
                     "rms_err,max_rowsum_err,max_closure_err,max_over_unobstructed,reference,reference_trusted,"
                     "reference_status,reference_seconds,ref_stated_error,ref_closure_err,ref_max_over_unobstructed,"
                     "crosscheck,crosscheck_seconds,crosscheck_max_diff,crosscheck_max_sigma,crosscheck_closure_err,"
                     "crosscheck_disagreeing,cores,loadavg_1min\n");
        std::vector<std::string> table;
        for (const Room& room : rooms) {
            std::printf("== %s (%s)\n", room.name.c_str(), room.spec.c_str());
            std::fflush(stdout);
            measureRoom(room, csv, table, cores);
            std::fflush(csv);
        }
        std::fclose(csv);
        std::printf("\n| room | N | View3D 1e-4: s, max err | formfactor 1e-4: s, max err | View3D 1e-6: s, max err | "
                    "formfactor 1e-8: s, max err | floors |\n|---|---:|---|---|---|---|---|\n");
        for (const std::string& line : table) std::printf("%s\n", line.c_str());
        std::printf("\n*: no trusted reference for this room; the error shown is the closure, max over rows of "
                    "|sum_j F_ij - its exact value| (1, less the part a piece of furniture covers), which needs "
                    "none.\n");
        std::printf("\nwrote %s\n", o_.out.c_str());
        return 0;
    }

private:
    Options o_;
    fs::path work_;

    fs::path roomDir(const Room& room) const {
        std::string name = room.name;
        for (char& c : name)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        const fs::path d = work_ / name;
        fs::create_directories(d);
        return d;
    }

    Reference reference(const Room& room, const Scene& scene, const Matrix& exact,
                        const std::vector<double>& expected, bool obstructed, const std::string& vs3,
                        const fs::path& dir) {
        Reference r;
        if (!obstructed) {
            r.f = exact;
            r.source = "exact (computePairMatrix PairMethod::Exact, in process)";
            r.trusted = true;
            r.status = "exact: nothing can occlude (sceneMayOcclude false)";
            r.statedError = 1e-14;
            r.closure = closureError(r.f, expected);
            return r;
        }
        const size_t n = scene.patches.size();
        // The tightest formfactor run: adaptive through compute (binary64), else view3d at 1e-10 (text).
        const fs::path npy = dir / "reference.npy";
        const auto t0 = Clock::now();
        const Run adaptive = runOnce({o_.formfactor, "compute", room.spec, "--method", "adaptive", "--tolerance",
                                      "1e-10", "--threads", "0", "--output", npy.string(), "--quiet"},
                                     dir, (dir / "reference_adaptive").string(), o_.timeout);
        std::string problem;
        if (adaptive.timedOut) {
            r.status = "no reference: compute --method adaptive --tolerance 1e-10 timed out after " + fmt(o_.timeout) +
                       " s";
            r.f = Matrix(n);
            return r;
        }
        if (adaptive.status == 0) {
            r.f = readMatrix(npy.string());
            r.source = "formfactor compute --method adaptive --tolerance 1e-10 (binary64)";
            r.statedError = 1e-10;
        } else {
            const fs::path in = dir / "reference.vs3", out = dir / "reference.txt";
            writeVs3WithControls(vs3, in, 1e-10, 0);
            const Run v = runOnce({o_.formfactor, "view3d", in.string(), out.string(), "--threads", "0"}, dir,
                                  (dir / "reference_view3d").string(), o_.timeout);
            std::optional<Matrix> f;
            if (v.status == 0) f = readView3DOutput(out, n, &problem);
            if (!f) {
                r.status = "no reference: formfactor view3d at eps 1e-10 failed (" +
                           (v.timedOut ? "timed out after " + fmt(o_.timeout) + " s"
                                       : problem.empty() ? lastLine(dir / "reference_view3d.err") : problem) +
                           ")";
                r.f = Matrix(n);
                return r;
            }
            r.f = *f;
            r.source = "formfactor view3d eps=1e-10 (text; compute --method adaptive: " +
                       firstLine(dir / "reference_adaptive.err") + ")";
            r.statedError = 1e-10;
        }
        r.seconds = since(t0);

        // Independent cross-check: contour+visibility, with its stated error per entry.
        r.crosscheckSamples = o_.crosscheckSamples > 0 ? o_.crosscheckSamples : (n <= 1000 ? 8 : 4);
        const fs::path cv = dir / "crosscheck.npy", cvSigma = dir / "crosscheck_sigma.npy";
        const auto t1 = Clock::now();
        const Run c = runOnce({o_.formfactor, "compute", room.spec, "--method", "contour+visibility",
                               "--visibility-samples", std::to_string(r.crosscheckSamples), "--threads", "0",
                               "--output", cv.string(), "--error-output", cvSigma.string(), "--quiet"},
                              dir, (dir / "crosscheck").string(), o_.timeout);
        r.crosscheckSeconds = since(t1);
        r.selfOverUnobstructed = 0.0;
        for (size_t k = 0; k < exact.values.size(); ++k)
            r.selfOverUnobstructed = std::max(r.selfOverUnobstructed, r.f.values[k] - exact.values[k]);
        r.closure = closureError(r.f, expected);
        if (c.status != 0) {
            r.status = "not trusted: the contour+visibility cross-check failed (" +
                       (c.timedOut ? "timed out after " + fmt(o_.timeout) + " s" : lastLine(dir / "crosscheck.err")) +
                       ")";
            return r;
        }
        // An entry disagrees when |R - R_cv| > 3 sigma + F_unobstructed / K: sigma is zero where all
        // or none of the K^4 segments are blocked, and a shadow edge between the sample points can move
        // the visible fraction by about 1/K unseen. So the cross-check catches gross errors (a missing
        // or misplaced shadow), not small ones; the exact row sums (closure) are the sharp test.
        const Matrix fc = readMatrix(cv.string()), sigma = readMatrix(cvSigma.string());
        r.crosscheckClosure = closureError(fc, expected);
        r.crosscheckMaxDiff = 0.0;
        r.crosscheckMaxSigma = 0.0;
        const double k = r.crosscheckSamples;
        for (size_t e = 0; e < fc.values.size(); ++e) {
            const double d = std::abs(r.f.values[e] - fc.values[e]);
            r.crosscheckMaxDiff = std::max(r.crosscheckMaxDiff, d);
            r.crosscheckMaxSigma = std::max(r.crosscheckMaxSigma, sigma.values[e]);
            if (d > 3.0 * sigma.values[e] + exact.values[e] / k) ++r.beyondCrosscheck;
        }
        // 1e-9: well above what a 1e-10 run's rounding and tolerance leave in a row of ~1e3 entries,
        // well below every error measured here.
        constexpr double kSlack = 1e-9;
        const std::string cross = "contour+visibility K=" + std::to_string(r.crosscheckSamples);
        if (r.beyondCrosscheck == 0 && r.selfOverUnobstructed <= kSlack && r.closure <= kSlack) {
            r.trusted = true;
            r.status = "trusted: every row sums to its exact value within " + fmt(r.closure) +
                       ", no entry above the unobstructed factor, every entry within 3 sigma + F/K of " + cross +
                       " (max diff " + fmt(r.crosscheckMaxDiff) + ", its closure " + fmt(r.crosscheckClosure) + ")";
        } else {
            r.status = "not trusted: rows off their exact sums by up to " + fmt(r.closure) + "; " +
                       std::to_string(r.beyondCrosscheck) + " entries beyond 3 sigma + F/K of " + cross +
                       " (max diff " + fmt(r.crosscheckMaxDiff) + ", its closure " + fmt(r.crosscheckClosure) +
                       "); max excess over the unobstructed factor " +
                       fmt(r.selfOverUnobstructed);
        }
        return r;
    }

    // What one room's runs share.
    struct RoomContext {
        const Room& room;
        size_t n;
        fs::path dir;
        std::string vs3;
        const Matrix& exact;
        const std::vector<double>& expected;
        const Reference& ref;
    };

    // A tool's run at eps: its input written, its command (runInTurns times it with the room's others).
    struct Planned {
        ToolRun t;
        std::string stem;
        fs::path out;
        Timed command;
    };

    Planned plan(const std::string& tool, double eps, const RoomContext& c) {
        Planned p;
        ToolRun& t = p.t;
        t.tool = tool;
        t.eps = eps;
        const bool ours = tool == "formfactor";
        t.threads = ours ? std::to_string(std::thread::hardware_concurrency()) : "1";
        char stem[64];
        std::snprintf(stem, sizeof stem, "%s_%.0e", ours ? "formfactor" : "view3d", eps);
        p.stem = stem;
        const fs::path in = c.dir / (p.stem + ".vs3");
        // At 1e-4 formfactor reads the file View3D reads (out=1, binary); at 1e-8 it writes text, whose
        // decimals (10 at that eps) keep errors of 1e-10 that float32 would hide.
        const bool binary = !ours || eps >= 1e-6;
        p.out = c.dir / (p.stem + (binary ? ".bin" : ".txt"));
        writeVs3WithControls(c.vs3, in, eps, binary ? 1 : 0);
        fs::remove(p.out);
        p.command.args = ours ? std::vector<std::string>{o_.formfactor, "view3d", in.string(), p.out.string(), "--threads", "0"}
                              : std::vector<std::string>{o_.view3d, in.string(), p.out.string()};
        p.command.cwd = c.dir;
        p.command.logStem = (c.dir / p.stem).string();
        return p;
    }

    // The room's runs, taking turns (runInTurns), each read back and compared.
    std::vector<ToolRun> runTools(const std::vector<std::pair<std::string, double>>& tools, const RoomContext& c) {
        std::vector<Planned> planned;
        std::vector<Timed> commands;
        for (const auto& [tool, eps] : tools) {
            planned.push_back(plan(tool, eps, c));
            commands.push_back(planned.back().command);
        }
        const double load = loadAverage();
        std::vector<int> runs;
        const std::vector<Run> medians = runInTurns(commands, o_.timeout, runs);
        std::vector<ToolRun> out;
        for (size_t k = 0; k < planned.size(); ++k) {
            Planned& p = planned[k];
            ToolRun& t = p.t;
            t.load = load;
            t.run = medians[k];
            t.runs = runs[k];
            std::optional<Matrix> f;
            if (t.run.status == 0) {
                f = readView3DOutput(p.out, c.n, &t.problem);
            } else {
                t.problem = t.run.timedOut ? "timed out after " + fmt(o_.timeout) + " s"
                                           : "exit " + std::to_string(t.run.status) + ": " +
                                                 lastLine(c.dir / (p.stem + ".err"));
            }
            if (f) {
                t.ok = true;
                t.errors = compare(*f, c.ref.f, c.exact);
                t.closure = closureError(*f, c.expected);
            }
            std::string result = t.problem;
            if (t.ok) {
                result = "closure " + fmt(t.closure) + ", above unobstructed " + fmt(t.errors.overUnobstructed);
                if (c.ref.trusted)
                    result = "max err " + fmt(t.errors.maxAbs) + ", rms " + fmt(t.errors.rms) + ", row sum " +
                             fmt(t.errors.maxRowSum) + ", " + result;
            }
            std::printf("   %-10s eps %-6s %8.3f s (%d run%s, %.0f MiB, load %.1f) %s\n", t.tool.c_str(),
                        fmt(t.eps).c_str(), t.run.seconds, t.runs, t.runs > 1 ? "s, median" : "", t.run.peakRssMiB,
                        t.load, result.c_str());
            std::fflush(stdout);
            out.push_back(t);
        }
        return out;
    }

    void writeCsvRow(std::FILE* csv, const RoomContext& c, bool obstructed, const ToolRun& t, unsigned cores) {
        const Reference& ref = c.ref;
        const bool claim = t.ok && ref.trusted;
        auto num = [](double v, bool show = true) { return show ? fmt(v, "%.4g") : std::string(); };
        const std::vector<std::string> fields{
            csvQuote(c.room.name),
            csvQuote(c.room.spec),
            std::to_string(c.n),
            obstructed ? "1" : "0",
            t.tool,
            fmt(t.eps),
            t.threads,
            fmt(t.run.seconds, "%.6f"),
            std::to_string(t.runs),
            fmt(t.run.peakRssMiB, "%.1f"),
            csvQuote(t.ok ? "ok" : t.problem),
            num(t.errors.maxAbs, claim),
            num(t.errors.rms, claim),
            num(t.errors.maxRowSum, claim),
            num(t.closure, t.ok),
            num(t.errors.overUnobstructed, t.ok),
            csvQuote(ref.source),
            ref.trusted ? "1" : "0",
            csvQuote(ref.status),
            fmt(ref.seconds, "%.3f"),
            fmt(ref.statedError),
            num(ref.closure),
            num(ref.selfOverUnobstructed),
            ref.crosscheckSamples ? csvQuote("contour+visibility K=" + std::to_string(ref.crosscheckSamples)) : "",
            fmt(ref.crosscheckSeconds, "%.1f"),
            num(ref.crosscheckMaxDiff),
            num(ref.crosscheckMaxSigma),
            num(ref.crosscheckClosure),
            ref.crosscheckSamples ? std::to_string(ref.beyondCrosscheck) : "",
            std::to_string(cores),
            fmt(t.load, "%.2f"),
        };
        std::string line;
        for (const std::string& f : fields) line += (line.empty() ? "" : ",") + f;
        std::fprintf(csv, "%s\n", line.c_str());
    }

    void measureRoom(const Room& room, std::FILE* csv, std::vector<std::string>& table, unsigned cores) {
        const Scene scene = makeBuiltinScene(room.spec);
        const size_t n = scene.patches.size();
        const bool obstructed = sceneMayOcclude(scene);
        const fs::path dir = roomDir(room);
        const std::vector<double> expected = expectedRowSums(scene);

        const auto t0 = Clock::now();
        PairOptions exactOptions;
        exactOptions.threads = 0;
        const Matrix exact = computePairMatrix(scene, exactOptions);
        std::printf("   unobstructed exact matrix, in process: %.2f s\n", since(t0));

        const fs::path base = dir / "room.vs3";
        const Run convert = runOnce({o_.formfactor, "convert", room.spec, base.string()}, dir,
                                    (dir / "convert").string(), o_.timeout);
        if (convert.status != 0) {
            const std::string why = "formfactor convert failed: " + lastLine(dir / "convert.err");
            std::printf("   %s\n", why.c_str());
            Reference none;
            none.status = "no reference: nothing was run";
            ToolRun failed;
            failed.tool = "convert";
            failed.run = convert;
            failed.runs = 1;
            failed.problem = why;
            writeCsvRow(csv, {room, n, dir, "", exact, expected, none}, obstructed, failed, cores);
            table.push_back("| " + room.name + " | " + std::to_string(n) + " | convert failed | | | | |");
            return;
        }
        const std::string vs3 = readFile(base);
        const Reference ref = reference(room, scene, exact, expected, obstructed, vs3, dir);
        std::printf("   reference: %s\n   %s\n", ref.source.c_str(), ref.status.c_str());

        const RoomContext c{room, n, dir, vs3, exact, expected, ref};
        std::vector<std::pair<std::string, double>> tools;
        if (!o_.view3d.empty()) tools.emplace_back("View3D", 1e-4);
        tools.emplace_back("formfactor", 1e-4);
        if (!o_.view3d.empty()) tools.emplace_back("View3D", 1e-6);
        tools.emplace_back("formfactor", 1e-8);
        const std::vector<ToolRun> runs = runTools(tools, c);
        for (const ToolRun& t : runs) writeCsvRow(csv, c, obstructed, t, cores);
        table.push_back(tableRow(room, n, ref, runs));
    }

    static const ToolRun* find(const std::vector<ToolRun>& runs, const std::string& tool, double eps) {
        for (const ToolRun& t : runs)
            if (t.tool == tool && t.eps == eps) return &t;
        return nullptr;
    }

    // "time s, max error" against a trusted reference, else "time s, closure C" (marked: no reference).
    static std::string cell(const ToolRun* t, bool trusted) {
        if (!t) return "–";
        if (!t->ok) return t->run.timedOut ? "timed out" : "failed";
        return fmt(t->run.seconds, "%.3g") + " s, " +
               (trusted ? fmt(t->errors.maxAbs, "%.1e") : "closure " + fmt(t->closure, "%.1e") + "*");
    }

    static std::string tableRow(const Room& room, size_t n, const Reference& ref, const std::vector<ToolRun>& runs) {
        const ToolRun *v4 = find(runs, "View3D", 1e-4), *f4 = find(runs, "formfactor", 1e-4),
                      *v6 = find(runs, "View3D", 1e-6), *f8 = find(runs, "formfactor", 1e-8);
        // The floors of issue 7. Without a trusted reference the error is judged by the closure, which
        // needs none; a time counts only for an answer whose rows close (within 1e-6 at eps 1e-8: far
        // above that run's tolerance, far below a missed obstruction).
        std::string floors;
        if (f4 && f4->run.timedOut) floors += "1e-4 timed out ✗";
        if (v4 && f4 && v4->ok && f4->ok) {
            floors += f4->run.seconds <= v4->run.seconds ? "1e-4 as fast ✓" : "1e-4 slower ✗";
            if (ref.trusted)
                floors += f4->errors.maxAbs < v4->errors.maxAbs ? ", smaller error ✓" : ", larger error ✗";
            else
                floors += f4->closure < v4->closure ? ", smaller closure ✓" : ", larger closure ✗";
        }
        if (f8 && f8->run.timedOut) floors += std::string(floors.empty() ? "" : "; ") + "1e-8 timed out ✗";
        if (v6 && f8 && v6->ok && f8->ok) {
            const double ratio = f8->run.seconds / v6->run.seconds;
            floors += "; 1e-8 at " + fmt(ratio, "%.2g") + "× View3D 1e-6";
            if (f8->closure > 1e-6)
                floors += " ✗ (its rows miss their sums by " + fmt(f8->closure, "%.1e") + ")";
            else
                floors += ratio < 5.0 ? " ✓" : " ✗";
        }
        if (floors.empty()) floors = "–";
        return "| " + room.name + " | " + std::to_string(n) + " | " + cell(v4, ref.trusted) + " | " +
               cell(f4, ref.trusted) + " | " + cell(v6, ref.trusted) + " | " + cell(f8, ref.trusted) + " | " +
               floors + " |";
    }
};

}  // namespace

int main(int argc, char** argv) {
    try {
        return Bench(parseOptions(argc, argv)).run();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ff_bench_view3d: %s\n", e.what());
        return 1;
    }
}
