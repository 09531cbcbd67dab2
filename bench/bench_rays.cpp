// Ray casting (issue 4). Not a test: nothing here asserts a time.
//   ff_bench_rays throughput [out.csv]   Malley rays per second, one thread (and all threads), on closed
//                                        cubes of 12, 972 and 99,372 triangles and random triangle soups of
//                                        1,000 and 100,000; packets of 16 (what the estimator uses) against
//                                        single rays
//   ff_bench_rays error [out.csv]        max |F - exact| over a receiver's row against the time per row, for
//                                        Monte Carlo (jittered, RMS over seeds) and, when built with GL, the
//                                        hemicube: the error each reaches at equal time
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench_common.h"
#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "core/receivers.h"
#include "core/sampling.h"
#include "rays/malley.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif

using namespace ff;
using ff::bench::Clock;
using ff::bench::emit;
using ff::bench::openOut;
using ff::bench::since;

namespace {

// `count` triangles with vertices uniform in the unit cube (glprobe.md §6's soup: high depth complexity,
// a pessimistic scene for the BVH), each its own patch.
Scene triangleSoup(size_t count) {
    SceneBuilder b("soup:" + std::to_string(count));
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int s = b.surface("soup");
    for (size_t k = 0; k < count; ++k) {
        // Small triangles around a random centre (edge ~ 0.1 at 1,000, ~0.01 at 100,000), so the soup
        // fills the cube at both sizes without degenerate slivers.
        const double size = 0.1 * std::sqrt(1000.0 / double(count));
        const Vec3 c{u(rng), u(rng), u(rng)};
        std::vector<int> ids;
        for (int v = 0; v < 3; ++v)
            ids.push_back(b.addVertex(c + size * Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}));
        b.addPatch(ids, s);
    }
    return b.build();
}

struct Workload {
    std::string name;
    Scene scene;
    std::vector<Receiver> receivers;
};

std::vector<Receiver> randomReceivers(const Scene& scene, bool floor, size_t count) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.05, 0.95), g(-1.0, 1.0);
    std::vector<Receiver> out;
    for (size_t k = 0; k < count; ++k) {
        Receiver r;
        r.point = Vec3{u(rng), u(rng), floor ? 0.0 : u(rng)} - scene.origin;
        Vec3 n{0, 0, 1};
        if (!floor) {
            do n = Vec3{g(rng), g(rng), g(rng)};
            while (length(n) > 1.0 || length(n) < 0.1);
            n = glm::normalize(n);
        }
        r.normal = n;
        r.uses = {{0, 1.0}};
        out.push_back(r);
    }
    return out;
}

int throughput(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    FILE* f = openOut(argc, argv, "bench/results/rays.csv");
    std::vector<Workload> loads;
    for (int n : {1, 9, 91}) {
        Scene s = makeBuiltinScene("builtin:cube?n=" + std::to_string(n));
        std::vector<Receiver> r = randomReceivers(s, true, 4096);
        loads.push_back({"cube?n=" + std::to_string(n), std::move(s), std::move(r)});
    }
    for (size_t n : {size_t(1000), size_t(100000)}) {
        Scene s = triangleSoup(n);
        std::vector<Receiver> r = randomReceivers(s, false, 4096);
        loads.push_back({"soup" + std::to_string(n), std::move(s), std::move(r)});
    }
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    emit(f,
         "scene,triangles,bvh_build_ms,rays_per_receiver,mrays_per_s_1thread_packets,mrays_per_s_1thread_single,"
         "mrays_per_s_%uthreads,hit_share\n",
         hw);
    for (const Workload& w : loads) {
        const RayScene rays(w.scene, 1);
        MalleyOptions o;
        o.rays = 4096;
        const MalleyRowEstimator e(rays, o);
        MalleyRowEstimator::Scratch scratch;
        MalleyRow row;
        // One thread, the estimator itself (sampling + packets of 16 + counting).
        size_t count = 0;
        uint64_t hits = 0, cast = 0;
        auto t0 = Clock::now();
        while (since(t0) < 2.0 || count < 4) {
            const Receiver& r = w.receivers[count % w.receivers.size()];
            e.estimate(r.point, r.normal, count, scratch, row);
            for (uint32_t h : row.hits) hits += h;
            cast += row.rays;
            ++count;
        }
        const double packets = double(count) * o.rays / since(t0);
        // Single rays (rtcIntersect1) along the same kind of directions, sampling included.
        size_t single = 0;
        t0 = Clock::now();
        Rng rng(1, 0);
        while (since(t0) < 2.0 || single < 4096) {
            const Receiver& r = w.receivers[(single / 4096) % w.receivers.size()];
            Vec3 t, b;
            tangentFrame(r.normal, t, b);
            const int m = 64;
            const int k = int(single % 4096);
            const Vec3 l = sampleCosineHemisphere(gridSample(serpentineCell(k, m), m, rng.uniform(), rng.uniform()));
            volatile int32_t id =
                rays.firstPatch(r.point + 1e-6 * rays.sceneSize() * r.normal, l.x * t + l.y * b + l.z * r.normal);
            (void)id;
            ++single;
        }
        const double singles = double(single) / since(t0);
        // All threads, each estimating its share of 512 receivers (a dense matrix of 100,000 patches would
        // not fit in memory, so not through assembleMonteCarlo).
        t0 = Clock::now();
        {
            std::vector<std::thread> pool;
            for (unsigned t = 0; t < hw; ++t) {
                pool.emplace_back([&, t] {
                    MalleyRowEstimator::Scratch sc;
                    MalleyRow rw;
                    for (size_t k = t; k < 512; k += hw)
                        e.estimate(w.receivers[k].point, w.receivers[k].normal, k, sc, rw);
                });
            }
            for (auto& th : pool) th.join();
        }
        const double threaded = 512.0 * o.rays / since(t0);
        emit(f, "%s,%zu,%.1f,%d,%.2f,%.2f,%.2f,%.3f\n", w.name.c_str(), rays.triangleCount(), 1e3 * rays.buildSeconds(),
             o.rays, packets / 1e6, singles / 1e6, threaded / 1e6, double(hits) / double(cast));
    }
    if (f) std::fclose(f);
    return 0;
}

int error(int argc, char** argv) {
    FILE* f = openOut(argc, argv, "bench/results/rays_error.csv");
    const bench::PointCase cases[] = {
        {"cube_floor_off_centre", "builtin:cube", {0.3, 0.6, 0}, {0, 0, 1}},
        {"cube_n9_floor", "builtin:cube?n=9", {0.3, 0.6, 0}, {0, 0, 1}},
        {"perpendicular_floor_point", "builtin:perpendicular-squares", {0.5, 0.3, 0}, {0, 0, 1}},
    };
    emit(f, "case,method,parameter,ms_per_row,max_abs_error\n");
    for (const bench::PointCase& c : cases) {
        const Scene scene = makeBuiltinScene(c.spec);
        const Vec3 p = c.at - scene.origin;
        const std::vector<double> exact = bench::exactPointRow(scene, p, c.normal);
        const RayScene rays(scene, 1);
        for (int n = 256; n <= (1 << 22); n *= 4) {
            MalleyOptions o;
            o.rays = n;
            const int seeds = n <= 65536 ? 16 : 4;
            double e2 = 0;
            const auto t0 = Clock::now();
            for (int s = 1; s <= seeds; ++s) {
                o.seed = uint64_t(s);
                MalleyRowEstimator e(rays, o);
                std::vector<double> row(scene.patches.size(), 0.0);
                e.addRow(p, c.normal, row);
                double err = 0;
                for (size_t j = 0; j < row.size(); ++j) err = std::max(err, std::abs(row[j] - exact[j]));
                e2 += err * err;
            }
            emit(f, "%s,montecarlo,%d,%.4f,%.4e\n", c.name, n, 1e3 * since(t0) / seeds, std::sqrt(e2 / seeds));
        }
#ifdef FF_WITH_GL
        for (int res : {16, 32, 64, 128, 256, 512, 1024}) {
            ProjectionOptions o;
            o.resolution = res;
            o.backend = GlBackend::Egl;
            ProjectionRowEstimator e(scene, o);
            std::vector<double> row(scene.patches.size());
            e.addRow(p, c.normal, row);  // warm-up: shader compile, table
            const int reps = res <= 256 ? 20 : 4;
            const auto t0 = Clock::now();
            for (int k = 0; k < reps; ++k) {
                std::fill(row.begin(), row.end(), 0.0);
                e.addRow(p, c.normal, row);
            }
            const double ms = 1e3 * since(t0) / reps;
            double err = 0;
            for (size_t j = 0; j < row.size(); ++j) err = std::max(err, std::abs(row[j] - exact[j]));
            emit(f, "%s,hemicube,%d,%.4f,%.4e\n", c.name, res, ms, err);
        }
#endif
    }
    if (f) std::fclose(f);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string what = argc > 1 ? argv[1] : "throughput";
    try {
        if (what == "throughput") return throughput(argc, argv);
        if (what == "error") return error(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ff_bench_rays: %s\n", e.what());
        return 1;
    }
    std::fprintf(stderr, "usage: ff_bench_rays throughput|error [out.csv]\n");
    return 2;
}
