// Every method by name (DESIGN.md: "built from its options"): one MethodSpec, as the command line or
// the study gives it, becomes the MatrixMethod that computes it (core/matrix_method.h). The only code
// that knows every method; the CLI and the study drive them all through it.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/matrix_method.h"
#include "raster/item_buffer_dump.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/malley.h"
#endif

namespace ff {

struct MethodSpec {
    // exact, contour, quadrature, adaptive, hemicube, plane, montecarlo, contour+visibility, auto
    std::string method = "exact";
    int threads = 0;  // 0: all hardware threads; no method's result depends on it
    int glContexts = 0;  // hemicube/plane: exactly this many GL contexts (tests); 0: chosen by the run's size
    std::function<void(size_t, size_t)> progress;  // rows, receivers or pairs done (from worker threads, serialised)
    // contour, quadrature: Gauss points per direction.
    int order = 8;
    // adaptive and auto: the error asked of each entry; 0: the method's default (adaptive 1e-4, auto 1e-3).
    double tolerance = 0.0;
    // Point methods: the receiver rule ("centroid", "vertices", "gauss:K"). auto: chooses gauss:K
    // itself unless receiversGiven.
    std::string receivers = "centroid";
    bool receiversGiven = false;
    // hemicube, plane.
    int resolution = 128;
    std::string backend = "auto";  // auto, egl, osmesa
    double planeExtent = 10.0;     // the single plane's half-width at distance 1
    std::string delta = "exact";   // exact or centre (the delta form factors' rule)
    // Item-buffer dumps of the receivers `dumpSelect` accepts, handed to dumpSink (hemicube, plane).
    std::function<bool(size_t receiver)> dumpSelect;
    std::function<void(ItemBufferDump&)> dumpSink;
    // montecarlo (and auto's Monte Carlo).
    int rays = 4096;
    uint64_t seed = 1;
    std::string sampling = "jittered";  // jittered or independent
    // contour+visibility: K×K points per patch.
    int visibilitySamples = 4;
    // adaptive: keep the nonzeros alone (the rows are pushed sparse), and state a bound per entry.
    bool sparse = false;
    // adaptive: stop an obstructed pair's refinement when each element's estimate, not their sum, is
    // within the pair's target (View3D's test; AdaptiveOptions::obstructedTest).
    bool elementTest = false;
    bool keepErrors = false;
};

// The methods this build has (GL and Embree are optional layers), in the order the CLI lists them.
std::vector<std::string> builtMethods();
bool isKnownMethod(const std::string& name);  // built or not
// What a method needs that a scene may lack, for the caller's checks before the work.
bool isPointMethod(const std::string& name);        // hemicube, plane, montecarlo: rows from receivers
bool isProjectionMethod(const std::string& name);   // hemicube, plane: item buffers
bool statesErrors(const std::string& name);         // montecarlo, contour+visibility, adaptive

// Every value of the spec in the range the command line's parser allows (order 1..64, resolution
// 2..4096, plane half-width 1e-3..1e3, rays 1..2^30, visibility samples 1..32, threads 0..1024, the
// backend, delta rule and sampling by name, tolerance 0 or positive), so that a caller without that
// parser (the Python module) is refused as the command line is. Throws InputError::ofParameter naming
// the first value out of range.
void checkMethodSpec(const MethodSpec& spec);

// The method of the spec, after checkMethodSpec. Throws InputError (its parameter "method") for an
// unknown method or one this build lacks, and (parameter "receiver rule") for a bad receiver rule.
std::unique_ptr<MatrixMethod> makeMethod(const MethodSpec& spec);

// The spec's options of one receiving point's item buffer and of Malley's rays (methods/point_row.h
// and the matrix methods use the same).
#ifdef FF_WITH_GL
ProjectionOptions projectionOptions(const MethodSpec& spec);
#endif
#ifdef FF_WITH_EMBREE
MalleyOptions malleyOptions(const MethodSpec& spec);
#endif

}  // namespace ff
