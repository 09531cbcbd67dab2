// The formfactor command line: the commands and their options (CLI11). Each command's work is in its
// own file (commands.h); the methods, readers and writers are in the libraries.
#include "cli/commands.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include "core/builtin_scenes.h"
#include "io/png_writer.h"
#include "io/view3d_file.h"
#include "methods/run_options.h"
#ifdef FF_WITH_EXR
#include "exr/item_buffer_exr.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/ray_scene.h"
#endif
#ifdef FF_WITH_HDF5
#include "h5/h5_matrix.h"
#endif

namespace ff::cli {

int runScenes() {
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        std::printf("builtin:%s\n    %s\n", info.name.c_str(), info.description.c_str());
        for (const auto& [key, meaning] : info.params) std::printf("    %-8s %s\n", key.c_str(), meaning.c_str());
    }
    return 0;
}

namespace {

// The view3d command's options into `view3d`.
CLI::App* addView3D(CLI::App& app, View3DArgs& view3d) {
    CLI::App* v3 = app.add_subcommand(
        "view3d", "Drop-in for `View3D INPUT.vs3 OUTPUT`: View3D's post-processing (nulls, subsurfaces, combinations, "
                  "encl, emit) and its output file; row/col write the row (entry) instead");
    v3->add_option("input", view3d.input, "View3D input file (.vs3, F 3)")->required();
    v3->add_option("output", view3d.output, "View3D output file to write")->required();
    v3->add_option("--method", view3d.method,
                   "adaptive: View3D-class per-pair rules to the file's eps with exact obstruction; exact: "
                   "closed-form factors (unoccluded; eps is not needed)")
        ->check(CLI::IsMember({"adaptive", "exact"}))
        ->capture_default_str();
    v3->add_option("--obstructed-test", view3d.obstructedTest,
                   "adaptive: when an obstructed pair's refinement stops. element: each element's error estimate "
                   "within eps · min area, View3D's own test (ViewRP / ViewTP), so eps means what it means to View3D; "
                   "sum: the estimates add up to it, so every entry's stated bound meets eps (slower)")
        ->check(CLI::IsMember({"element", "sum"}))
        ->capture_default_str();
    v3->add_option("--threads", view3d.threads, "Worker threads (0: all cores); results do not depend on it")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    v3->add_option("--decimals", view3d.decimals,
                   "Decimals of the factors in the text output: -1 writes the shortest form that reads back to "
                   "the same double; the default (auto) is 2 places below eps for adaptive (rounding adds at most "
                   "eps/200) and -1 for exact")
        ->check(CLI::Range(-1, kMaxDecimals));
    v3->add_flag("--quiet", view3d.quiet, "No summary");
    v3->add_flag("--strict-planarity", view3d.strictPlanarity, "Refuse non-planar polygons instead of projecting them");
    return v3;
}

constexpr const char* kDescription =
    "formfactor: radiosity form factors (view factors) between the polygons of a scene.\n"
    "F[i][j] is the fraction of the energy leaving patch i that reaches patch j.";

// Parses argv into app: -1 once parsed, else the exit status (help or version printed: 0; a parse
// error: 2, with CLI11's message).
int parseArguments(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    return -1;
}

// A command's exit status, its exceptions turned into the command line's messages and statuses.
template <class Command>
int guarded(Command&& command) {
    try {
        return command();
    } catch (const InputError& e) {
        std::fprintf(stderr, "formfactor: error: %s\n", withFlag(e).c_str());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "formfactor: error: out of memory\n");
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "formfactor: internal error: %s\n", e.what());
        return 1;
    }
}

// `view3d INPUT OUTPUT` with only --quiet and --threads N (or --threads=N) besides: the form EnergyPlus
// and scripts use, into `a` without CLI11; false (`a` untouched) for anything else (help, other options,
// a stray dash, a bad count), which is CLI11's.
bool parseView3DQuick(int argc, char** argv, View3DArgs& a) {
    if (argc < 4 || std::strcmp(argv[1], "view3d") != 0) return false;
    View3DArgs parsed;
    int positionals = 0;
    bool threadsGiven = false;  // a repeated option is CLI11's to judge
    auto threadsFrom = [&](const char* text) {
        const char* end = text + std::strlen(text);
        int n = -1;
        const auto [at, ec] = std::from_chars(text, end, n);
        if (ec != std::errc{} || at != end || n < 0 || n > 1024) return false;
        parsed.threads = n;
        return true;
    };
    for (int k = 2; k < argc; ++k) {
        const char* arg = argv[k];
        if (arg[0] != '-') {
            if (positionals == 2) return false;
            (positionals++ == 0 ? parsed.input : parsed.output) = arg;
        } else if (std::strcmp(arg, "--quiet") == 0) {
            if (parsed.quiet) return false;
            parsed.quiet = true;
        } else if (std::strcmp(arg, "--threads") == 0 && k + 1 < argc) {
            if (threadsGiven || !threadsFrom(argv[++k])) return false;
            threadsGiven = true;
        } else if (std::strncmp(arg, "--threads=", 10) == 0) {
            if (threadsGiven || !threadsFrom(arg + 10)) return false;
            threadsGiven = true;
        } else {
            return false;
        }
    }
    if (positionals != 2 || parsed.input.empty() || parsed.output.empty()) return false;
    a = std::move(parsed);
    return true;
}

}  // namespace

int run(int argc, char** argv) {
    // The drop-in's common form skips CLI11: building its parser is ~0.4 ms of the 2.3 ms a 2-surface
    // file takes in CPU start to exit on the 2-core VM (parseView3DQuick parses it as CLI11 does).
    if (View3DArgs quick; parseView3DQuick(argc, argv, quick)) return guarded([&] { return runView3D(quick); });
#ifdef FF_LIGHT_BUILD
    // The light executable runs the command named first (main.cpp's fitsLight: help, --version and
    // unknown commands go to the full module). view3d, the drop-in EnergyPlus runs once per zone,
    // registers only its own options: building every command's is most of a small file's start-up.
    if (argc > 1 && std::strcmp(argv[1], "view3d") == 0) {
        CLI::App app{kDescription};
        app.require_subcommand(1);
        View3DArgs view3d;
        addView3D(app, view3d);
        if (const int rc = parseArguments(app, argc, argv); rc >= 0) return rc;
        return guarded([&] { return runView3D(view3d); });
    }
#endif
    CLI::App app{kDescription};
    std::string layers = " (layers: core, analytic, raster, io, solve, render: libpng ";
    layers += libpngVersion();
#ifdef FF_WITH_GL
    layers += ", raster_gl: EGL + OSMesa";
#endif
#ifdef FF_WITH_EXR
    layers += ", exr: OpenEXR ";
    layers += openExrVersion();
#endif
#ifdef FF_WITH_HDF5
    layers += ", h5: HDF5 ";
    layers += hdf5Version();
#endif
#ifdef FF_WITH_MPI
    layers += ", mpi";
#endif
#ifdef FF_WITH_EMBREE
    layers += ", rays: Embree ";
    layers += RayScene::embreeVersion();
#endif
    layers += ")";
#ifndef FF_WITH_GL
    layers += "; built without GL";
#endif
#ifndef FF_WITH_EXR
    layers += "; built without OpenEXR";
#endif
#ifndef FF_WITH_EMBREE
    layers += "; built without Embree";
#endif
    app.set_version_flag("--version", std::string("formfactor ") + FF_VERSION + layers);
    app.require_subcommand(1);

    ComputeArgs compute;
    CLI::App* c = app.add_subcommand("compute", "Compute the N×N form-factor matrix of a scene");
    c->add_option("scene", compute.scene, "OBJ file or builtin:NAME[?k=v&...] (see `formfactor scenes`)")
        ->capture_default_str();
    c->add_option("--output", compute.output,
                  "Write the matrix: F.csv (shortest round-trip decimals), F.npy (dense), F.mtx (Matrix Market) or F.h5 (HDF5, "
                  "compressed sparse rows); .mtx and .h5 are streamed to disk row block by row block");
    c->add_option("--drop-below", compute.dropBelow,
                  "Drop the entries below EPS, both directions of a pair at once, and rescale the rest "
                  "symmetrically so that reciprocity stays exact and rows keep their sums (closed rows 1); the "
                  "report says how much each row lost (core/truncation.h)")
        ->check(CLI::Range(1e-15, 0.5));
    c->add_flag("--resume", compute.resume,
                "Continue the streamed output (.mtx, .h5) of a run that was stopped, after its last complete row "
                "block, with the same command; the result is the same as an uninterrupted run's");
    c->add_option("--output-format", compute.outputFormat,
                  "Format of --output and --error-output instead of their extension: csv, mtx, npy, or view3d "
                  "(View3D's text output: header, areas, F, emissivities; shortest round-trip digits)")
        ->check(CLI::IsMember({"csv", "mtx", "npy", "view3d"}));
    c->add_option("--report", compute.report, "Write a JSON report (method, timings, row sums, reciprocity)");
    c->add_flag("--by-surface", compute.bySurface,
                "Sum the matrix per surface label (OBJ o/g names): area-weighted rows, K×K output");
    c->add_option("--row-block", compute.rowBlock,
                  "Rows per block for the methods that compute rows block by block (hemicube, plane, montecarlo "
                  "on scenes without subsurfaces: memory for one block, not N²); 0: about 4 Mi entries per block")
        ->check(CLI::Range(0, 1 << 30))
        ->capture_default_str();
    c->add_option("--rows", compute.rows,
                  "Compute rows A:B only (0-based, B excluded, A: or :B for an open end); the other rows are "
                  "written empty, so runs of parts of one scene add up to its matrix");
    c->add_flag("--quiet", compute.quiet, "No summary and no progress");
    const auto addProjectionOptions = [](CLI::App* cmd, ProjectionArgs& pa) {
        cmd->add_option("--resolution", pa.resolution,
                        "N: hemicube top face N×N and four N×N/2 half sides, or the single plane N×N (even)")
            ->check(CLI::Range(2, 4096))
            ->capture_default_str();
        cmd->add_option("--backend", pa.backend, "Headless GL: auto (EGL, then OSMesa), egl or osmesa")
            ->check(CLI::IsMember({"auto", "egl", "osmesa"}))
            ->capture_default_str();
        cmd->add_option("--plane-extent", pa.planeExtent,
                        "Single plane: half-width a of the plane at distance 1 (it sees 4F_corner(a,a,1) of the "
                        "hemisphere: the default a=10 misses 0.8%, a=3 misses 8.3%)")
            ->check(CLI::Range(1e-3, 1e3))
            ->capture_default_str();
        cmd->add_option("--delta", pa.delta,
                        "Per-pixel delta form factors: exact (each pixel's analytic factor; the hemicube sums to 1) "
                        "or centre (Cohen & Greenberg's centre-point table)")
            ->check(CLI::IsMember({"exact", "centre"}))
            ->capture_default_str();
    };
    c->add_option("--dump-item-buffers", compute.dumpDir,
                  "hemicube/plane: write the item buffers of the receivers chosen by --dump-receivers as OpenEXR to "
                  "DIR/receiver-NNNNNN.exr (DIR is created if missing; see `formfactor dump`)");
    c->add_option("--dump-receivers", compute.dumpReceivers,
                  "Receivers to dump, by index in rendering order (patch order; --receivers gauss:K gives K×K per "
                  "patch): indices and ranges like 0,5,10-12. Default: receiver 0 only");
    const auto addRayOptions = [](CLI::App* cmd, RayArgs& ra, bool visibility) {
        cmd->add_option("--rays", ra.rays, "montecarlo: rays N per receiving point")
            ->check(CLI::Range(1, 1 << 30))
            ->capture_default_str();
        cmd->add_option("--seed", ra.seed,
                        "montecarlo: seed; each receiver's generator is seeded from (seed, receiver index), so "
                        "results do not depend on --threads")
            ->check(CLI::Validator(
                [](const std::string& text) {
                    // CLI11 would wrap "-1" and 2^64 into range: only digits that fit are a seed.
                    uint64_t value = 0;
                    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
                    if (!text.empty() && text[0] != '-' && ec == std::errc{} && end == text.data() + text.size())
                        return std::string();
                    return "expected a non-negative integer below 2^64, got '" + text + "'";
                },
                "UINT64"))
            ->capture_default_str();
        cmd->add_option("--sampling", ra.sampling,
                        "montecarlo: jittered (floor(sqrt N)^2 jittered grid on the disk, the rest independent; "
                        "error ~ N^-3/4) or independent (error ~ N^-1/2)")
            ->check(CLI::IsMember({"jittered", "independent"}))
            ->capture_default_str();
        if (visibility) {
            cmd->add_option("--visibility-samples", ra.visibilitySamples,
                            "contour+visibility: K, the K×K points per patch between which visibility is ray cast")
                ->check(CLI::Range(1, 32))
                ->capture_default_str();
        }
    };
    // The options that build a method (methods/method_factory.h: MethodSpec), shared by compute and solve.
    const auto addMethodOptions = [&](CLI::App* cmd, ComputeArgs& m) {
        cmd->add_option("--method", m.method,
                        "exact: closed-form double contour integral (near pairs) / exact area rule (far pairs); "
                        "contour: Gauss rule over patch i of the analytic point-to-polygon factor; "
                        "quadrature: Gauss rules over both patches of the point-to-point kernel; "
                        "hemicube / plane: item buffers rendered with headless OpenGL at receiving points (visibility "
                        "included), reduced on the CPU; "
                        "montecarlo: Malley's method, --rays cosine-distributed rays from each receiving point (Embree), "
                        "with a standard error per entry; "
                        "contour+visibility: exact factors times the visible fraction of K×K point pairs per patch, "
                        "ray cast only for pairs some patch may block; "
                        "adaptive: per pair the cheapest analytic rule whose error bound meets --tolerance, obstruction "
                        "by exact shadow clipping (View3D-class); "
                        "auto: per pair the cheapest method the study's error model expects to meet --tolerance "
                        "(exact or contour where nothing can block, else hemicube, plane, montecarlo or "
                        "contour+visibility); the report says what was chosen and why")
            ->check(CLI::IsMember({"exact", "contour", "quadrature", "hemicube", "plane", "montecarlo",
                                   "contour+visibility", "adaptive", "auto"}))
            ->capture_default_str();
        cmd->add_option("--order", m.order, "Gauss points per direction for contour and quadrature")
            ->check(CLI::Range(1, 64))
            ->capture_default_str();
        cmd->add_option("--tolerance", m.tolerance,
                        "auto: the max error |F_ij - F_ij,true| asked of every entry (default 1e-3); adaptive: absolute "
                        "bound on every entry's error (default 1e-4, 1e-13..0.1)")
            ->check(CLI::PositiveNumber);
        cmd->add_flag("--sparse", m.sparse,
                      "--method adaptive: keep only the nonzeros (memory grows with the pairs that see each other, "
                      "not N²); best written as .mtx (the nonzeros), .csv and .npy are written row by row");
        cmd->add_option("--obstructed-test", m.obstructedTest,
                        "--method adaptive: when an obstructed pair's refinement stops. sum: its elements' error "
                        "estimates add up to the target (every entry's stated bound meets --tolerance); element: each "
                        "element's estimate is within the target, View3D's test (far cheaper at loose tolerances; the "
                        "stated bounds, still the sums, may exceed --tolerance)")
            ->check(CLI::IsMember({"sum", "element"}))
            ->capture_default_str();
        cmd->add_option("--threads", m.threads, "Worker threads (0: all cores); results do not depend on it")
            ->check(CLI::Range(0, 1024))
            ->capture_default_str();
        cmd->add_flag("--strict-planarity", m.strictPlanarity,
                      "Refuse non-planar polygons (by default each is projected onto its best-fit plane, with a warning)");
        cmd->add_option("--receivers", m.receivers,
                        "Receiving points of hemicube/plane/montecarlo: vertices (shared vertices render once), centroid, "
                        "or gauss:K (K×K Gauss points per patch); rows are area-weighted")
            ->capture_default_str();
        addProjectionOptions(cmd, m.projection);
        addRayOptions(cmd, m.rays, true);
    };
    addMethodOptions(c, compute);
    c->add_option("--error-output", compute.rays.errorOutput,
                  "montecarlo, contour+visibility: write each entry's standard error (stated error) as a "
                  "matrix in the format of --output (.csv, .mtx, .npy)");
    const auto addVtuFormat = [](CLI::App* cmd, std::string& format) {
        cmd->add_option("--vtu-format", format,
                        "Encoding of the .vtu arrays: binary (base64 inline, exact) or ascii (17 significant digits)")
            ->check(CLI::IsMember({"binary", "ascii"}))
            ->capture_default_str();
    };
    c->add_option("--vtu", compute.vtu,
                  "Write the scene as a VTK XML UnstructuredGrid for ParaView: one polygon per patch with cell "
                  "fields patch, surface (index; field data surface_names), area, row_sum and, with --vtu-row K, "
                  "F_row_K (F[K][j] on each patch j)");
    c->add_option("--vtu-row", compute.vtuRow, "The patch K whose row of F the .vtu holds as the field F_row_K");
    addVtuFormat(c, compute.vtuFormat);

    SolveArgs solve;
    CLI::App* so = app.add_subcommand(
        "solve", "Solve the gray diffuse radiosity system per patch: per surface an emissivity and a temperature or a "
                 "net flux (--boundary BC.csv), per patch the radiosity J, the net flux q and the temperature T "
                 "(--output R.csv); rows of F that sum below 1 see surroundings at --ambient");
    so->add_option("scene", solve.factors.scene, "OBJ file or builtin:NAME[?k=v&...] (see `formfactor scenes`)")
        ->capture_default_str();
    addMethodOptions(so, solve.factors);
    CLI::Option* solveMethod = so->get_option("--method");
    solveMethod->description(solveMethod->get_description() +
                             ". Without --method, solve takes exact factors: exact where no patch can hide another, "
                             "else adaptive at --tolerance 1e-10");
    so->add_option("--matrix", solve.matrix,
                   "F.h5 written by `formfactor compute SCENE --output F.h5` (the same scene: its hash and patch "
                   "count are checked) instead of computing the factors");
    so->add_option("--boundary", solve.boundary,
                   "BC.csv: header surface,emissivity,temperature or surface,emissivity,flux (or both, one filled per "
                   "row); one row per surface label, temperatures in K, fluxes in W/m² leaving positive")
        ->required();
    so->add_option("--output", solve.output,
                   "R.csv: patch,surface,area,emissivity,temperature,radiosity,flux per patch (K, W/m², 17 digits)");
    so->add_option("--report", solve.report,
                   "Write a JSON report (factors, solver, residual, energy balance, power per surface)");
    so->add_option("--vtu", solve.vtu,
                   "Write the scene as a VTK XML UnstructuredGrid for ParaView with cell fields patch, surface, area, "
                   "emissivity, temperature, radiosity, flux, irradiation");
    addVtuFormat(so, solve.vtuFormat);
    so->add_option("--ambient", solve.ambient,
                   "Temperature (K) of the surroundings that each row's missing part 1 - sum_j F_ij sees (open "
                   "scenes); 0 K: what leaves the scene is lost")
        ->capture_default_str();
    so->add_option("--solver", solve.solver,
                   "auto (dense LU up to 4096 patches, BiCGSTAB beyond), lu, or bicgstab (on the nonzeros; SparseLU "
                   "if it stalls)")
        ->check(CLI::IsMember({"auto", "lu", "bicgstab"}))
        ->capture_default_str();
    so->add_flag("--quiet", solve.quiet, "No summary and no progress");

    RenderArgs render;
    CLI::App* re = app.add_subcommand(
        "render", "Draw the radiosity solution of a lit scene as a PNG: per surface a reflectance and an emission in "
                  "RGB (the Cornell box in its classic colours with its ceiling light; other scenes white, lit by "
                  "their highest downward-facing surface), B = E + rho F B per channel on a render mesh, seen by a "
                  "camera through a CPU rasterizer (no GL)");
    re->add_option("scene", render.factors.scene, "OBJ file or builtin:NAME[?k=v&...] (see `formfactor scenes`)")
        ->capture_default_str();
    addMethodOptions(re, render.factors);
    CLI::Option* renderMethod = re->get_option("--method");
    renderMethod->description(renderMethod->get_description() +
                              ". Without --method, render takes exact factors: exact where no patch can hide another, "
                              "else adaptive at --tolerance 1e-4");
    re->add_option("--output", render.output, "IMAGE.png to write (8-bit sRGB)")->required();
    re->add_option("--materials", render.materials,
                   "M.csv: header surface,r,g,b,emission_r,emission_g,emission_b; one row per surface label to set "
                   "(reflectances in [0, 1), emissions >= 0); the others keep the preset's");
    re->add_option("--lights", render.lights,
                   "Surfaces that emit white light (emission 1,1,1), comma-separated; no other surface emits")
        ->delimiter(',');
    re->add_option("--patch-size", render.patchSize,
                   "Split the patches into pieces whose edges are at most H (scene units) before the factors; 0: the "
                   "scene's patches as they are. Default: 1/12 of the scene's largest extent");
    re->add_option("--camera", render.camera,
                   "EYE:TARGET or EYE:TARGET:UP, each X,Y,Z in the scene's coordinates (up default 0,0,1). Default: "
                   "the Cornell box through its open side, other scenes from the front, right and above, the whole "
                   "bounding box in view");
    re->add_option("--fov", render.fov, "Vertical field of view in degrees")->capture_default_str();
    re->add_option("--width", render.width, "Image width in pixels")->capture_default_str();
    re->add_option("--height", render.height, "Image height in pixels")->capture_default_str();
    re->add_option("--samples", render.samples, "S: S×S samples a pixel (anti-aliasing)")
        ->check(CLI::Range(1, 8))
        ->capture_default_str();
    re->add_flag("--smooth", render.smooth,
                 "Smooth shading: the radiosity averaged to the vertices shared within a surface (creases above 30 "
                 "degrees kept) and interpolated across each patch; default flat, one value a patch");
    re->add_option("--exposure", render.exposure,
                   "Stops above the automatic exposure (which puts the 95th percentile of the image's luminance at "
                   "0.85)")
        ->capture_default_str();
    re->add_option("--tone-map", render.toneMap,
                   "clamp: linear, clipped at white; reinhard: Reinhard's global operator, the brightest pixel white")
        ->check(CLI::IsMember({"clamp", "reinhard"}))
        ->capture_default_str();
    re->add_option("--compare-method", render.compareMethod,
                   "A second method for the same image (the method options apply to both), drawn at the first "
                   "image's exposure")
        ->check(CLI::IsMember({"exact", "contour", "quadrature", "hemicube", "plane", "montecarlo",
                               "contour+visibility", "adaptive", "auto"}));
    re->add_option("--compare-output", render.compareOutput, "B.png: the image from --compare-method's factors");
    re->add_option("--difference", render.difference,
                   "D.png: |image - compared| per channel at the first image's exposure, times --difference-gain");
    re->add_option("--difference-gain", render.differenceGain,
                   "Factor on the difference picture; 0: the 99th percentile of the difference becomes white")
        ->capture_default_str();
    re->add_option("--report", render.report,
                   "Write a JSON report (mesh, factors, light solve, camera, exposure, difference)");
    re->add_option("--solver", render.solver,
                   "auto (dense LU up to 4096 patches, BiCGSTAB beyond), lu, or bicgstab, per colour channel")
        ->check(CLI::IsMember({"auto", "lu", "bicgstab"}))
        ->capture_default_str();
    re->add_flag("--quiet", render.quiet, "No summary and no progress");

    PointArgs point;
    CLI::App* p = app.add_subcommand("point", "Form factors from a differential area to every patch (one CSV line)");
    p->add_option("scene", point.scene, "OBJ file or builtin:NAME[?k=v&...]")->capture_default_str();
    p->add_option("--at", point.at, "Position X,Y,Z of the differential area (scene coordinates)")->required();
    p->add_option("--normal", point.normal, "Normal X,Y,Z of the differential area (normalised here)")->required();
    p->add_option("--method", point.method,
                  "exact: clipped Lambert contour integral; quadrature: Gauss rule of the point-to-point kernel; "
                  "hemicube / plane: one item buffer (visibility included); montecarlo: Malley's method, --rays rays "
                  "(visibility included)")
        ->check(CLI::IsMember({"exact", "quadrature", "hemicube", "plane", "montecarlo"}))
        ->capture_default_str();
    p->add_option("--order", point.order, "Gauss points per direction for quadrature")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    addProjectionOptions(p, point.projection);
    addRayOptions(p, point.rays, false);
    p->add_option("--error-output", point.rays.errorOutput, "montecarlo: write each entry's standard error as one CSV line");

    DumpArgs dump;
    CLI::App* d = app.add_subcommand(
        "dump", "Write one receiver's item buffer as OpenEXR (IDs, delta form factors, depth, colour preview)");
    d->add_option("scene", dump.scene, "OBJ file or builtin:NAME[?k=v&...]")->capture_default_str();
    d->add_option("--at", dump.at, "Position X,Y,Z of the receiver (scene coordinates)")->required();
    d->add_option("--normal", dump.normal, "Normal X,Y,Z of the receiver (normalised here)")->required();
    d->add_option("--method", dump.method, "hemicube (N×3N atlas) or plane (N×N)")
        ->check(CLI::IsMember({"hemicube", "plane"}))
        ->capture_default_str();
    addProjectionOptions(d, dump.projection);
    d->add_option("--output", dump.output, "FILE.exr to write")->required();

    ReduceArgs reduce;
    CLI::App* rd = app.add_subcommand(
        "reduce", "Recompute the row of an item-buffer dump from its IDs (the same CSV line as `point`)");
    rd->add_option("file", reduce.input, "FILE.exr written by `dump` or `compute --dump-item-buffers`")->required();
    rd->add_option("scene", reduce.scene,
                   "Optional: the scene it was rendered from, checked against the dump's scene hash");

    ConvertArgs convert;
    CLI::App* cv = app.add_subcommand(
        "convert", "Write a scene as View3D input (.vs3, F 3): polygons View3D cannot take (more than 4 vertices, "
                   "concave) are split into convex pieces combined with cmb, so View3D's output has one row per patch");
    cv->add_option("scene", convert.scene, "OBJ file, .vs3 file or builtin:NAME[?k=v&...]")->required();
    cv->add_option("output", convert.output, "OUT.vs3 to write")->required();
    cv->add_flag("--strict-planarity", convert.strictPlanarity, "Refuse non-planar polygons instead of projecting them");

    View3DArgs view3d;
    CLI::App* v3 = addView3D(app, view3d);

    StudyArgs study;
    CLI::App* st = app.add_subcommand(
        "study", "Accuracy study: every built method over a sweep, errors against exact references, "
                 "as CSV, JSON and log-log plots of error against time (gnuplot)");
    st->add_option("--suite", study.suite, "quick (four small scenes, the CI test), default (eight scenes), stiff (near-singular cases, "
                   "see docs/accuracy.md) or all (default and stiff)")
        ->capture_default_str();
    st->add_option("--output", study.output, "Directory for study.csv, study.json, *.gp, *.png, *.svg (created)")
        ->capture_default_str();
    st->add_flag("--quiet", study.quiet, "No progress and no summary");

    app.add_subcommand("scenes", "List the built-in scenes and their parameters");

    if (argc > 1 && argv[1][0] != '-') {
        const std::string command = argv[1];
        if (command != "compute" && command != "point" && command != "dump" && command != "reduce" &&
            command != "study" && command != "scenes" && command != "convert" &&
            command != "view3d" && command != "solve" && command != "render") {
            std::fprintf(stderr,
                         "formfactor: error: unknown command '%s' (expected compute, solve, render, point, dump, reduce, "
                         "study, scenes, convert or view3d; see --help)\n",
                         command.c_str());
            return 2;
        }
    }
    if (const int rc = parseArguments(app, argc, argv); rc >= 0) return rc;
    return guarded([&] {
        if (c->parsed()) {
            compute.toleranceGiven = c->get_option("--tolerance")->count() > 0;
            compute.receiversGiven = c->get_option("--receivers")->count() > 0;
            return runCompute(compute);
        }
        if (so->parsed()) {
            solve.methodGiven = so->get_option("--method")->count() > 0;
            solve.factors.toleranceGiven = so->get_option("--tolerance")->count() > 0;
            solve.factors.receiversGiven = so->get_option("--receivers")->count() > 0;
            for (const char* name : {"--method", "--order", "--tolerance", "--receivers", "--resolution", "--backend",
                                     "--plane-extent", "--delta", "--rays", "--seed", "--sampling",
                                     "--visibility-samples", "--sparse", "--obstructed-test", "--threads"})
                if (so->get_option(name)->count() > 0) solve.methodOptionsGiven.push_back(name);
            return runSolve(solve);
        }
        if (re->parsed()) {
            render.methodGiven = re->get_option("--method")->count() > 0;
            render.factors.toleranceGiven = re->get_option("--tolerance")->count() > 0;
            render.factors.receiversGiven = re->get_option("--receivers")->count() > 0;
            return runRender(render);
        }
        if (p->parsed()) return runPoint(point);
        if (d->parsed()) return runDump(dump);
        if (rd->parsed()) return runReduce(reduce);
        if (st->parsed()) return runStudyCommand(study);
        if (cv->parsed()) return runConvert(convert);
        if (v3->parsed()) return runView3D(view3d);
        return runScenes();
    });
}

}  // namespace ff::cli
