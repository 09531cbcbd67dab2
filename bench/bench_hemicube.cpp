// Item-buffer throughput and accuracy. Not a test: nothing here asserts a time.
//   ff_bench_hemicube throughput [out.csv]   hemicubes/s at N = 64..512 for ~12, ~1,000 and ~100,000
//                                            triangles, with the split draw / readback / reduction
//   ff_bench_hemicube error [out.csv]        max |F - exact| against N for hemicube and plane on three
//                                            unoccluded configurations, with the time per row
//   ff_bench_hemicube extent [out.csv]       the single plane's worst error over four configurations
//                                            against its half-width a (how the default a was chosen)
//   ff_bench_hemicube tables [out.csv]       exact delta-form-factor table build time per N, and the
//                                            CPU reduction's ns/pixel at N = 1024 (no GL)
// Backend: FF_BENCH_BACKEND=egl|osmesa (default egl). One GL thread.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bench_common.h"
#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "raster/gl/hemicube_estimator.h"
#include "raster/reduce.h"

using namespace ff;
using ff::bench::Clock;
using ff::bench::emit;
using ff::bench::openOut;
using ff::bench::since;

namespace {

GlBackend benchBackend() {
    const char* b = std::getenv("FF_BENCH_BACKEND");
    return b && std::string(b) == "osmesa" ? GlBackend::OsMesa : GlBackend::Egl;
}

int throughput(int argc, char** argv) {
    FILE* f = openOut(argc, argv, "bench/results/hemicube_throughput.csv");
    auto ctx = createOffscreenContext(benchBackend());
    std::fprintf(stderr, "%s | %s | %s\n", ctx->backend().c_str(), ctx->renderer().c_str(), ctx->version().c_str());
    emit(f, "scene,triangles,N,hemicubes_per_s,batch16_hemicubes_per_s,ms_per_hemicube,draw_ms,readback_ms,reduce_ms,"
            "readback_reduce_share,triangles_culled_share\n");
    // Closed rooms: the unit cube split n×n per face, 12·n² triangles.
    for (int n : {1, 9, 91}) {
        const std::string spec = "builtin:cube?n=" + std::to_string(n);
        const Scene scene = makeBuiltinScene(spec);
        const size_t triangles = 12 * size_t(n) * size_t(n);
        for (int res : {64, 128, 256, 512}) {
            const ItemBufferLayout layout = ItemBufferLayout::hemicube(res);
            const DeltaFormFactorTable& table = cachedTable(layout, DeltaRule::Exact);
            std::mt19937_64 rng(7);
            std::uniform_real_distribution<double> u(0.05, 0.95);
            std::vector<double> row(scene.patches.size());
            std::vector<uint32_t> ids;
            // Pipelined loop (what `compute` runs): render, read back, reduce.
            double seconds = 0;
            size_t count = 0;
            {
                ItemBufferRenderer r(*ctx, scene, layout);
                const double budget = n == 91 ? 3.0 : 1.5;
                const auto t0 = Clock::now();
                while (since(t0) < budget || count < 8) {
                    const Vec3 p = Vec3{u(rng), u(rng), 0.0} - scene.origin;
                    r.render(p, {0, 0, 1}, ids);
                    std::fill(row.begin(), row.end(), 0.0);
                    reduceItemBuffer(ids, table, row);
                    ++count;
                }
                seconds = since(t0);
            }
            // 16 receivers side by side in one framebuffer, one readback.
            double batchRate = 0;
            {
                constexpr size_t kBatch = 16;
                ItemBufferRenderer r(*ctx, scene, layout, int(kBatch));
                std::vector<std::vector<uint32_t>> batchIds(kBatch);
                Vec3 points[kBatch], normals[kBatch];
                const double budget = n == 91 ? 3.0 : 1.5;
                size_t done = 0;
                const auto t0 = Clock::now();
                while (since(t0) < budget || done < 16) {
                    for (size_t k = 0; k < kBatch; ++k) {
                        points[k] = Vec3{u(rng), u(rng), 0.0} - scene.origin;
                        normals[k] = {0, 0, 1};
                    }
                    r.renderBatch(points, normals, kBatch, batchIds.data());
                    for (size_t k = 0; k < kBatch; ++k) {
                        std::fill(row.begin(), row.end(), 0.0);
                        reduceItemBuffer(batchIds[k], table, row);
                    }
                    done += kBatch;
                }
                batchRate = double(done) / since(t0);
            }
            // Split: glFinish after the draws, so readback is the transfer alone.
            ItemBufferRenderer r(*ctx, scene, layout);
            r.setSynchronousTiming(true);
            double reduceSeconds = 0;
            const size_t splitCount = std::max<size_t>(4, count / 2);
            for (size_t k = 0; k < splitCount; ++k) {
                const Vec3 p = Vec3{u(rng), u(rng), 0.0} - scene.origin;
                r.render(p, {0, 0, 1}, ids);
                const auto t0 = Clock::now();
                std::fill(row.begin(), row.end(), 0.0);
                reduceItemBuffer(ids, table, row);
                reduceSeconds += since(t0);
            }
            const RenderStats& s = r.stats();
            const double draw = 1e3 * s.drawSeconds / double(splitCount), read = 1e3 * s.readSeconds / double(splitCount),
                         reduce = 1e3 * reduceSeconds / double(splitCount);
            const double culled = double(s.trianglesCulled) / double(s.trianglesCulled + s.trianglesSubmitted);
            emit(f, "%s,%zu,%d,%.1f,%.1f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", spec.c_str(), triangles, res,
                 double(count) / seconds, batchRate, 1e3 * seconds / double(count), draw, read, reduce,
                 (read + reduce) / (draw + read + reduce), culled);
        }
    }
    if (f) std::fclose(f);
    return 0;
}

int error(int argc, char** argv) {
    FILE* f = openOut(argc, argv, "bench/results/hemicube_error.csv");
    const bench::PointCase cases[] = {
        {"cube_floor_off_centre", "builtin:cube", {0.3, 0.6, 0}, {0, 0, 1}},
        {"perpendicular_floor_point", "builtin:perpendicular-squares", {0.5, 0.3, 0}, {0, 0, 1}},
        {"cube_interior_tilted", "builtin:cube", {0.5, 0.5, 0.5}, {0.2672612419124244, 0.5345224838248488, 0.8017837257372732}},
    };
    emit(f, "case,method,N,plane_half_width,max_abs_error,ms_per_row\n");
    for (const bench::PointCase& c : cases) {
        const Scene scene = makeBuiltinScene(c.spec);
        const Vec3 p = c.at - scene.origin;
        const std::vector<double> exact = bench::exactPointRow(scene, p, c.normal);
        for (ProjectionMethod m : {ProjectionMethod::Hemicube, ProjectionMethod::Plane}) {
            for (int res : {16, 32, 64, 128, 256, 512, 1024}) {
                ProjectionOptions o;
                o.method = m;
                o.resolution = res;
                o.backend = benchBackend();
                ProjectionRowEstimator e(scene, o);
                std::vector<double> row(scene.patches.size());
                const int reps = res <= 256 ? 20 : 4;
                const auto t0 = Clock::now();
                for (int k = 0; k < reps; ++k) {
                    std::fill(row.begin(), row.end(), 0.0);
                    e.addRow(p, c.normal, row);
                }
                const double ms = 1e3 * since(t0) / reps;
                double err = 0;
                for (size_t j = 0; j < row.size(); ++j) err = std::max(err, std::abs(row[j] - exact[j]));
                emit(f, "%s,%s,%d,%g,%.4e,%.3f\n", c.name, m == ProjectionMethod::Hemicube ? "hemicube" : "plane", res,
                     m == ProjectionMethod::Plane ? o.planeHalfWidth : 0.0, err, ms);
            }
        }
    }
    if (f) std::fclose(f);
    return 0;
}

int extent(int argc, char** argv) {
    FILE* f = openOut(argc, argv, "bench/results/plane_extent.csv");
    const bench::PointCase cases[] = {
        {"cube_floor_off_centre", "builtin:cube", {0.3, 0.6, 0}, {0, 0, 1}},
        {"perpendicular_floor_point", "builtin:perpendicular-squares", {0.5, 0.3, 0}, {0, 0, 1}},
        {"cube_interior_tilted", "builtin:cube", {0.5, 0.5, 0.5}, {0.2672612419124244, 0.5345224838248488, 0.8017837257372732}},
        {"cube_n4_floor", "builtin:cube?n=4", {0.4, 0.45, 0}, {0, 0, 1}}};
    emit(f, "N,plane_half_width,missed_fraction,worst_max_abs_error\n");
    for (int res : {128, 256, 512}) {
        for (double a : {1.5, 2.0, 3.0, 4.0, 6.0, 10.0, 20.0}) {
            double worst = 0, missed = 0;
            for (const bench::PointCase& c : cases) {
                const Scene scene = makeBuiltinScene(c.spec);
                const Vec3 p = c.at - scene.origin;
                ProjectionOptions o;
                o.method = ProjectionMethod::Plane;
                o.resolution = res;
                o.planeHalfWidth = a;
                o.backend = benchBackend();
                ProjectionRowEstimator e(scene, o);
                std::vector<double> row(scene.patches.size());
                e.addRow(p, c.normal, row);
                missed = 1.0 - e.table().total;
                const std::vector<double> exact = bench::exactPointRow(scene, p, c.normal);
                for (size_t j = 0; j < row.size(); ++j) worst = std::max(worst, std::abs(row[j] - exact[j]));
            }
            emit(f, "%d,%g,%.4f,%.4e\n", res, a, missed, worst);
        }
    }
    if (f) std::fclose(f);
    return 0;
}

// The delta form-factor tables (exact rule) and the CPU reduction, without GL: build seconds per N, and
// nanoseconds per pixel of reduceItemBuffer at N = 1024 for mean runs of 1 (every pixel a new ID) and
// 64 (a typical scene).
int tables(int argc, char** argv) {
    FILE* f = openOut(argc, argv, "bench/results/delta_tables.csv");
    emit(f, "what,N,mean_run,seconds,ns_per_pixel\n");
    for (int res : {128, 512, 1024}) {
        const auto t0 = Clock::now();
        const DeltaFormFactorTable t = DeltaFormFactorTable::build(ItemBufferLayout::hemicube(res), DeltaRule::Exact);
        const double seconds = since(t0);
        emit(f, "table_build,%d,,%.4f,%.3f\n", res, seconds, 1e9 * seconds / double(t.weights.size()));
    }
    const DeltaFormFactorTable& t = cachedTable(ItemBufferLayout::hemicube(1024), DeltaRule::Exact);
    std::mt19937_64 random(99);
    for (const double meanRun : {1.0, 64.0}) {
        std::vector<uint32_t> ids(t.weights.size());
        std::geometric_distribution<int> runLength(1.0 / meanRun);
        std::uniform_int_distribution<uint32_t> patch(0, 4999);
        for (size_t k = 0; k < ids.size();) {
            const uint32_t id = patch(random);
            for (int r = runLength(random) + 1; r > 0 && k < ids.size(); --r) ids[k++] = id;
        }
        std::vector<double> row(5000, 0.0);
        double best = 1e9;
        for (int rep = 0; rep < 5; ++rep) {
            const auto t0 = Clock::now();
            reduceItemBuffer(ids, t, row);
            best = std::min(best, since(t0));
        }
        emit(f, "reduce,1024,%g,%.5f,%.3f\n", meanRun, best, 1e9 * best / double(ids.size()));
    }
    if (f) std::fclose(f);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // as in formfactor's main (glprobe.md §4.4)
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
    const std::string what = argc > 1 ? argv[1] : "throughput";
    try {
        if (what == "throughput") return throughput(argc, argv);
        if (what == "error") return error(argc, argv);
        if (what == "extent") return extent(argc, argv);
        if (what == "tables") return tables(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ff_bench_hemicube: %s\n", e.what());
        return 2;
    }
    std::fprintf(stderr, "usage: ff_bench_hemicube throughput|error|extent|tables [out.csv]\n");
    return 2;
}
