// The commands of the formfactor command line: each parses nothing itself (commands.cpp declares
// the options with CLI11 and fills these), runs its work through the libraries and prints or writes
// the result. Every run function returns the exit code and throws InputError for bad input.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli_support.h"

namespace ff::cli {

// Parses the command line and runs one command. Returns the process exit code:
// 0 success, 2 bad input or bad options (message on stderr), 1 an unexpected internal error.
int run(int argc, char** argv);

struct ComputeArgs {
    std::string scene = "builtin:cornell";
    std::string method = "exact";
    int order = 8;
    double tolerance = 0.0;  // --tolerance; 0: the method's default (auto 1e-3, adaptive 1e-4)
    bool toleranceGiven = false;
    std::string receivers = "centroid";
    bool receiversGiven = false;   // auto chooses gauss:K unless --receivers was given
    ProjectionArgs projection;
    RayArgs rays;
    std::string output;
    std::string outputFormat;  // --output-format; empty: from the extension
    std::string report;
    bool bySurface = false;
    bool sparse = false;  // --sparse: adaptive keeps only the nonzeros
    std::string obstructedTest = "sum";  // --obstructed-test: sum or element (adaptive)
    int threads = 0;
    size_t rowBlock = 0;  // --row-block; 0: the method's default for the scene
    std::string rows;     // --rows A:B: compute rows [A, B) only; empty: all
    bool resume = false;  // --resume: continue a killed run's streamed output
    double dropBelow = 0.0;  // --drop-below EPS (core/truncation.h); 0: keep every entry
    bool quiet = false;
    bool strictPlanarity = false;  // --strict-planarity
    std::string dumpDir;        // --dump-item-buffers
    std::string dumpReceivers;  // --dump-receivers; empty: receiver 0
    std::string vtu;            // --vtu: the scene with per-patch fields (io/vtu_writer.h)
    std::optional<int64_t> vtuRow;     // --vtu-row K: F[K][·] as a field (signed: -1 is refused, not wrapped)
    std::string vtuFormat = "binary";  // --vtu-format: binary (base64) or ascii
};

// The MethodSpec of compute's method options (solve builds its method the same way).
MethodSpec methodSpec(const ComputeArgs& a);

// Without --method (solve, render): exact factors, the closed form where no patch can hide another
// (sceneMayOcclude), else adaptive's shadow clipping at `tolerance` unless --tolerance was given. Sets
// m.method (and m.tolerance); returns why, for the console and the report. In cli_support.cpp.
std::string chooseExactFactors(ComputeArgs& m, const Scene& scene, double tolerance);

struct SolveArgs {
    // The scene and the method options, as compute takes them; its outputs are not used.
    ComputeArgs factors;
    bool methodGiven = false;  // --method on the command line; else exact, adaptive where patches may hide
    std::vector<std::string> methodOptionsGiven;  // every method option given, to refuse them with --matrix
    std::string matrix;        // --matrix F.h5: the factors of `compute --output F.h5` instead of a method
    std::string boundary;      // --boundary BC.csv (solve/boundary_conditions.h)
    std::string output;        // --output R.csv
    std::string report;        // --report R.json
    std::string vtu;           // --vtu R.vtu
    std::string vtuFormat = "binary";
    double ambient = 0.0;      // --ambient T: the surroundings' temperature in K
    std::string solver = "auto";  // --solver auto|lu|bicgstab
    bool quiet = false;
};

struct RenderArgs {
    // The scene and the method options, as compute takes them; its outputs are not used.
    ComputeArgs factors;
    bool methodGiven = false;  // --method on the command line; else exact, adaptive where patches may hide
    std::string output;        // --output IMAGE.png
    std::string materials;     // --materials M.csv (render/materials.h)
    std::vector<std::string> lights;  // --lights S1,S2: these surfaces emit, no other
    double patchSize = -1.0;   // --patch-size H; < 0: 1/12 of the scene's largest extent; 0: no split
    std::string camera;        // --camera EYE:TARGET[:UP], absolute coordinates
    double fov = 40.0;         // --fov: vertical, degrees
    int width = 512, height = 512;
    int samples = 3;           // --samples S: S×S per pixel
    bool smooth = false;       // --smooth: radiosity averaged to the vertices and interpolated
    double exposure = 0.0;     // --exposure EV: stops above the automatic exposure
    std::string toneMap = "clamp";  // --tone-map clamp|reinhard
    std::string compareMethod;      // --compare-method M: a second image from M's factors
    std::string compareOutput;      // --compare-output B.png
    std::string difference;         // --difference D.png: |image − compared| amplified
    double differenceGain = 0.0;    // --difference-gain G; 0: the 99th percentile of the difference is white
    std::string report;             // --report R.json
    std::string solver = "auto";    // --solver auto|lu|bicgstab
    bool quiet = false;
};

struct PointArgs {
    std::string scene = "builtin:cornell";
    std::string at, normal;
    std::string method = "exact";
    int order = 8;
    ProjectionArgs projection;
    RayArgs rays;
};

struct DumpArgs {
    std::string scene = "builtin:cornell";
    std::string at, normal;
    std::string method = "hemicube";
    ProjectionArgs projection;
    std::string output;
};

struct ReduceArgs {
    std::string input;
    std::string scene;  // optional: checked against the dump's scene hash
};

struct StudyArgs {
    std::string suite = "quick";
    std::string output = "study-results";
    bool quiet = false;
};

struct ConvertArgs {
    std::string scene;
    std::string output;
    bool strictPlanarity = false;
};

struct View3DArgs {
    std::string input;
    std::string output;
    std::string method = "adaptive";
    std::string obstructedTest = "element";  // --obstructed-test: element (View3D's test) or sum
    int threads = 0;
    std::optional<int> decimals;  // unset: auto
    bool quiet = false;
    bool strictPlanarity = false;
};

int runCompute(const ComputeArgs& a);    // compute_command.cpp
int runPoint(const PointArgs& a);        // point_command.cpp
int runDump(const DumpArgs& a);          // point_command.cpp
int runReduce(const ReduceArgs& a);      // point_command.cpp
int runStudyCommand(const StudyArgs& a); // study_command.cpp
int runConvert(const ConvertArgs& a);    // view3d_command.cpp
int runView3D(const View3DArgs& a);      // view3d_command.cpp
int runSolve(const SolveArgs& a);        // solve_command.cpp
int runRender(const RenderArgs& a);      // render_command.cpp
int runScenes();                         // commands.cpp

}  // namespace ff::cli
