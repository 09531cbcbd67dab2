// Kernel throughput on one core (issue 2 targets: >= 5e6 point-to-quad evaluations/s and >= 1e5 exact
// quad-to-quad pairs/s). Writes CSV to the path given as the first argument (default
// bench/results/kernels.csv) and prints it. Not a test: nothing here asserts a time.
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "analytic/point_polygon.h"
#include "analytic/polygon_polygon.h"
#include "core/builtin_scenes.h"

using namespace ff;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Row {
    std::string kernel, workload;
    double count, secondsTaken;
};

// Repeats `fn` (which returns how many evaluations it did) until at least minSeconds have passed.
template <class F>
Row measure(const std::string& kernel, const std::string& workload, F&& fn, double minSeconds = 1.0) {
    double count = 0.0;
    volatile double sink = 0.0;
    const auto t0 = Clock::now();
    do {
        double s = 0.0;
        count += fn(s);
        sink = sink + s;
    } while (seconds(t0) < minSeconds);
    return {kernel, workload, count, seconds(t0)};
}

}  // namespace

int main(int argc, char** argv) {
    const std::string out = argc > 1 ? argv[1] : "bench/results/kernels.csv";
    std::vector<Row> rows;
    const std::vector<Vec3> quad = {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};  // faces -z
    const Vec3 quadNormal{0, 0, -1};
    std::mt19937_64 rng(1);
    for (double height : {0.1, 1.0, 10.0}) {
        std::uniform_real_distribution<double> u(-1.0, 2.0);
        std::vector<Vec3> points(4096);
        for (Vec3& p : points) p = {u(rng), u(rng), -height};
        rows.push_back(measure("point_to_quad_exact", "receivers at height " + std::to_string(height), [&](double& s) {
            for (const Vec3& p : points) s += pointToPolygonFormFactor(p, {0, 0, 1}, quad, quadNormal);
            return double(points.size());
        }));
    }
    for (int k : {4, 8}) {
        const Scene scene = makeBuiltinScene("builtin:cube?n=" + std::to_string(k));
        const auto& p = scene.patches;
        rows.push_back(measure("quad_to_quad_exact", "all pairs of builtin:cube?n=" + std::to_string(k), [&](double& s) {
            double pairs = 0.0;
            for (size_t i = 0; i < p.size(); ++i) {
                for (size_t j = i + 1; j < p.size(); ++j) {
                    s += exactAreaFormFactor(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal);
                    pairs += 1.0;
                }
            }
            return pairs;
        }));
    }
    {
        // Near pairs only: the closed-form branch (touching and adjacent patches).
        const Scene scene = makeBuiltinScene("builtin:cube?n=8");
        const auto& p = scene.patches;
        std::vector<std::pair<size_t, size_t>> near;
        for (size_t i = 0; i < p.size(); ++i)
            for (size_t j = i + 1; j < p.size(); ++j)
                if (length(p[i].centroid - p[j].centroid) < 2.5 * (p[i].radius + p[j].radius)) near.push_back({i, j});
        rows.push_back(measure("quad_to_quad_exact", "near pairs of builtin:cube?n=8 (" + std::to_string(near.size()) + ")",
                               [&](double& s) {
                                   for (auto [i, j] : near)
                                       s += exactAreaFormFactor(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal);
                                   return double(near.size());
                               }));
    }
    FILE* f = std::fopen(out.c_str(), "w");
    std::printf("kernel,workload,evaluations,seconds,per_second\n");
    if (f) std::fprintf(f, "kernel,workload,evaluations,seconds,per_second\n");
    for (const Row& r : rows) {
        std::printf("%s,%s,%.0f,%.3f,%.4g\n", r.kernel.c_str(), r.workload.c_str(), r.count, r.secondsTaken,
                    r.count / r.secondsTaken);
        if (f) std::fprintf(f, "%s,%s,%.0f,%.3f,%.4g\n", r.kernel.c_str(), r.workload.c_str(), r.count, r.secondsTaken,
                            r.count / r.secondsTaken);
    }
    if (f) std::fclose(f);
    return f ? 0 : 1;
}
