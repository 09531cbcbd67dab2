// What the commands share: argument parsing helpers, progress, the report's common parts and the
// mapping of library errors to flags. Option parsing and output only; the work is in the libraries.
#pragma once
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/scene.h"
#include "core/vec.h"
#include "methods/method_factory.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif

namespace ff::cli {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// X,Y,Z with three finite numbers; errors name `option`.
Vec3 parseVector(const std::string& text, const std::string& option);

// Progress on a terminal only: rows done, rate, time left.
class Progress {
public:
    Progress(bool enabled, const char* what) : enabled_(enabled && isatty(STDERR_FILENO)), what_(what) {}
    // A new total, or a count below half the last one (threads report a little out of order), starts
    // a new pass: its own clock and rate.
    void operator()(size_t done, size_t total) {
        if (!enabled_) return;
        if (2 * done < lastDone_ || total != lastTotal_) {
            start_ = Clock::now();
            last_ = -1.0;
            lastDone_ = done;
        }
        lastDone_ = std::max(lastDone_, done);
        lastTotal_ = total;
        const double t = secondsSince(start_);
        if (done < total && t - last_ < 0.5) return;
        last_ = t;
        const double rate = double(done) / std::max(t, 1e-9);
        const double left = rate > 0 ? double(total - done) / rate : 0.0;
        std::fprintf(stderr, "\r%s: %zu/%zu, %.1f/s, %.0f s left   ", what_, done, total, rate, left);
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }

private:
    bool enabled_;
    const char* what_;
    Clock::time_point start_ = Clock::now();
    double last_ = -1.0;
    size_t lastDone_ = 0, lastTotal_ = 0;
};

// What the reader changed or dropped, and what coincident geometry it found, on stderr.
void printReaderWarnings(const Scene& scene);
// What core/coincidence.h found and did: the summary's line (the report's object: methods/run_report.h).
std::string coincidenceLine(const Scene& scene);

// Options of the item-buffer methods, shared by compute, point and dump.
struct ProjectionArgs {
    int resolution = 128;
    std::string backend = "auto";
    double planeExtent = 10.0;  // measured: the smallest worst-case error at N = 128..512 (README)
    std::string delta = "exact";
};

// Options of the ray-cast methods (montecarlo, contour+visibility), shared by compute and point.
struct RayArgs {
    int rays = 4096;
    uint64_t seed = 1;
    std::string sampling = "jittered";
    int visibilitySamples = 4;
    std::string errorOutput;
};

// The options as a MethodSpec (methods/method_factory.h) of `method`.
MethodSpec methodSpec(const std::string& method, const ProjectionArgs& projection, const RayArgs& rays);
#ifdef FF_WITH_GL
ProjectionOptions projectionOptions(const std::string& method, const ProjectionArgs& a);
#endif
[[noreturn]] void noGl(const std::string& method);
[[noreturn]] void noExr(const std::string& what);
[[noreturn]] void noEmbree(const std::string& method);

// --at and --normal (normalised), shared by point and dump.
struct PointReceiver {
    Vec3 at, normal;
};
PointReceiver parsePointReceiver(const std::string& at, const std::string& normal);

// --error-output: only the methods that state an error per entry have one to write; checked before the work.
void checkErrorOutput(const std::string& method, const RayArgs& a);

}  // namespace ff::cli
