// Small helpers shared by the benchmark drivers: timing, the output CSV (argv[2] or a default path),
// and printing a row to both stdout and the file.
#pragma once
#include <chrono>
#include <cstdio>
#include <vector>

#include "analytic/point_polygon.h"
#include "core/scene.h"

namespace ff::bench {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

inline FILE* openOut(int argc, char** argv, const char* fallback) {
    const char* path = argc > 2 ? argv[2] : fallback;
    FILE* f = std::fopen(path, "w");
    if (!f) std::fprintf(stderr, "cannot write %s\n", path);
    return f;
}

template <class... Args>
void emit(FILE* f, const char* fmt, Args... args) {
    std::printf(fmt, args...);
    if (f) std::fprintf(f, fmt, args...);
}

// A receiving point in a built-in scene (absolute coordinates) and its exact, unoccluded row.
struct PointCase {
    const char* name;
    const char* spec;
    Vec3 at, normal;
};

inline std::vector<double> exactPointRow(const Scene& scene, const Vec3& point, const Vec3& normal) {
    std::vector<double> row;
    for (const Patch& q : scene.patches) row.push_back(pointToPolygonFormFactor(point, normal, q.vertices, q.normal));
    return row;
}

}  // namespace ff::bench
