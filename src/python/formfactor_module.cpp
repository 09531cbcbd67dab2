// The Python module `formfactor` (pybind11, NumPy): compute and point as `formfactor compute` and
// `formfactor point` run them, through the same library calls (methods/method_factory.h, the sinks of
// core/row_sink.h, methods/run_options.h, methods/run_report.h, methods/point_row.h), so a matrix is the
// CLI's bit for bit. Options are the CLI's flags in snake_case; bad input raises ValueError with the
// message the CLI prints (InputError through withFlag), anything else RuntimeError. The GIL is released
// while a scene loads and while a method runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/builtin_scenes.h"
#include "core/coincidence.h"
#include "core/error.h"
#include "core/row_sink.h"
#include "core/truncation.h"
#include "methods/method_factory.h"
#include "methods/point_row.h"
#include "methods/run_options.h"
#include "methods/run_report.h"
#include "python/python_scene.h"

namespace ff::python {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// What compute returns.
struct ComputeResult {
    py::object F, error, areas, surfaces, report;
};

// The options compute and point share, as the CLI's flags (commands.cpp) name and default them.
struct Options {
    std::string method;
    std::optional<double> tolerance;
    int order = 8;
    std::optional<std::string> receivers;
    int resolution = 128;
    std::string backend = "auto";
    double planeExtent = 10.0;
    std::string delta = "exact";
    int rays = 4096;
    py::object seed;
    std::string sampling = "jittered";
    int visibilitySamples = 4;
    int threads = 0;
    bool sparse = false;
};

// A seed as the CLI takes it: an integer from 0 to 2^64 - 1.
uint64_t seedOf(const py::object& seed) {
    const std::string text = py::str(seed);
    if (py::isinstance<py::int_>(seed)) {
        try {
            return py::cast<uint64_t>(seed);
        } catch (const py::cast_error&) {
        }
    }
    throw InputError::ofParameter("seed", "expected a non-negative integer below 2^64, got '" + text + "'");
}

MethodSpec specOf(const Options& o) {
    MethodSpec s;
    s.method = o.method;
    s.threads = o.threads;
    s.order = o.order;
    s.tolerance = o.tolerance.value_or(0.0);
    s.receivers = o.receivers.value_or("centroid");
    s.receiversGiven = o.receivers.has_value();
    s.resolution = o.resolution;
    s.backend = o.backend;
    s.planeExtent = o.planeExtent;
    s.delta = o.delta;
    s.rays = o.rays;
    s.seed = seedOf(o.seed);
    s.sampling = o.sampling;
    s.visibilitySamples = o.visibilitySamples;
    s.sparse = o.sparse;
    s.keepErrors = statesErrors(o.method) && !o.sparse;  // every stated error comes back (.error)
    return s;
}

// rows=(A, B): rows A to B-1, either end None (open), as `--rows A:B`.
struct Rows {
    bool given = false;
    std::optional<size_t> first, last;
    std::string text;
};

Rows rowsOf(const py::object& rows) {
    Rows r;
    if (rows.is_none()) return r;
    r.given = true;
    const auto bad = [&] {
        return InputError::ofParameter("rows", std::string("expected (A, B) with row numbers or None, got ") +
                                                   std::string(py::repr(rows)));
    };
    if (!py::isinstance<py::sequence>(rows) || py::isinstance<py::str>(rows) || py::len(rows) != 2) throw bad();
    const py::sequence ends = py::reinterpret_borrow<py::sequence>(rows);
    std::optional<size_t>* slots[2] = {&r.first, &r.last};
    for (size_t k = 0; k < 2; ++k) {
        const py::object end = ends[k];
        if (end.is_none()) continue;
        if (!py::isinstance<py::int_>(end)) throw bad();
        try {
            *slots[k] = py::cast<size_t>(end);
        } catch (const py::cast_error&) {
            throw bad();
        }
    }
    r.text = (r.first ? std::to_string(*r.first) : std::string()) + ":" + (r.last ? std::to_string(*r.last) : std::string());
    return r;
}

py::list stringList(const std::vector<std::string>& items) {
    py::list out;
    for (const std::string& s : items) out.append(s);
    return out;
}

void warnAll(const std::vector<std::string>& warnings) {
    const py::object warn = py::module_::import("warnings").attr("warn");
    for (const std::string& w : warnings) warn(w, py::reinterpret_borrow<py::object>(PyExc_UserWarning), 1);  // the caller's line
}

py::object dictOf(const nlohmann::json& j) {
    return py::module_::import("json").attr("loads")(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

py::object denseArray(Matrix&& m) {
    const auto n = py::ssize_t(m.n);
    return ownedArray(std::move(m.values), {n, n});
}

// scipy.sparse.csr_matrix over the nonzeros (indices as int32 where they fit, as SciPy keeps them).
py::object csrMatrix(SparseMatrix&& f) {
    const auto n = py::ssize_t(f.n);
    const auto nnz = py::ssize_t(f.value.size());
    py::object indices, indptr;
    if (f.n <= size_t(INT32_MAX) && f.value.size() <= size_t(INT32_MAX)) {
        indices = ownedArray(std::vector<int32_t>(f.column.begin(), f.column.end()), {nnz});
        indptr = ownedArray(std::vector<int32_t>(f.rowStart.begin(), f.rowStart.end()), {n + 1});
    } else {
        indices = ownedArray(std::vector<int64_t>(f.column.begin(), f.column.end()), {nnz});
        indptr = ownedArray(std::vector<int64_t>(f.rowStart.begin(), f.rowStart.end()), {n + 1});
    }
    const py::object data = ownedArray(std::move(f.value), {nnz});
    const py::object csr = py::module_::import("scipy.sparse").attr("csr_matrix");
    return csr(py::make_tuple(data, indices, indptr), py::arg("shape") = py::make_tuple(n, n));
}

ComputeResult compute(const py::object& sceneSource, const Options& options, bool bySurface, const py::object& rowsArg,
                      std::optional<double> dropBelowArg, bool strictPlanarity, const py::object& surfaceLabels) {
    const auto t0 = Clock::now();
    // The checks of `formfactor compute`, in its order: values, then how they go together.
    const MethodSpec spec = specOf(options);
    checkMethodSpec(spec);
    const Rows rows = rowsOf(rowsArg);
    const double eps = dropBelowArg.value_or(0.0);
    if (dropBelowArg && !(eps >= 1e-15 && eps <= 0.5))
        throw InputError::ofParameter("drop below", std::string("expected a value from 1e-15 to 0.5, got ") +
                                                        std::string(py::repr(py::float_(eps))));
    const bool truncate = eps > 0.0;
    checkDropBelow(eps, bySurface, false, false, rows.given);
    checkMethodOptions(spec, options.tolerance.has_value());
    const std::unique_ptr<MatrixMethod> method = makeMethod(spec);

    const std::shared_ptr<const Scene> loaded = sceneFrom(sceneSource, surfaceLabels, strictPlanarity);
    const Scene& scene = *loaded;
    const double tLoad = secondsSince(t0);
    const size_t n = scene.patches.size();
    const RowRange range{rows.first.value_or(0), rows.last.value_or(n)};
    if (rows.given) checkRows(range, n, rows.text);

    RunFacts facts;
    facts.warnings = scene.warnings;
    DenseSink dense;
    SparseSink sparse;
    SurfaceSink surfaces;
    std::vector<double> areas;
    nlohmann::json truncation;
    double tCompute = 0.0;
    {
        const py::gil_scoped_release unlocked;
        facts.mayOcclude = sceneMayOcclude(scene, &facts.occlusionChecked);
        areas = separatedAreas(scene);
        const auto t1 = Clock::now();
        std::vector<RowSink*> sinks;
        sinks.push_back(spec.sparse || truncate ? static_cast<RowSink*>(&sparse) : &dense);
        if (bySurface) sinks.push_back(&surfaces);
        TeeSink sink(sinks);
        PaddedRangeSink padded(sink, 0, range.first, range.last);  // the rows outside `rows`, empty
        method->run(scene, rows.given ? static_cast<RowSink&>(padded) : sink, range);
        for (const std::string& w : method->report().warnings) facts.warnings.push_back(w);
        if (truncate) {
            TruncationResult t;
            sparse.f = dropBelow(sparse.f, areas, eps, t);
            truncation = truncationJson(t, eps);
            if (t.emptiedRows > 0)
                facts.warnings.push_back(std::to_string(t.emptiedRows) + " rows lost every entry to --drop-below");
        }
        tCompute = secondsSince(t1);
        facts.stats = spec.sparse || truncate ? matrixStats(sparse.f, areas) : matrixStats(dense.f, areas);
    }

    nlohmann::json report = computeReport(scene, spec.method, method->report(), facts);
    if (rows.given) report["rows"] = {range.first, range.last};
    if (truncate) report["truncation"] = truncation;
    report["by_surface"] = bySurface;
    report["timings_s"] = {{"load", tLoad}, {"compute", tCompute}, {"total", secondsSince(t0)}};

    ComputeResult r;
    r.surfaces = stringList(scene.surfaces);
    r.error = py::none();
    if (bySurface) {
        r.F = denseArray(std::move(surfaces.f));
        if (surfaces.errors.n > 0) r.error = denseArray(std::move(surfaces.errors));
        areas = surfaces.areas;
    } else if (spec.sparse) {
        r.F = csrMatrix(std::move(sparse.f));
    } else if (truncate) {
        r.F = denseArray(toDense(sparse.f));
    } else {
        r.F = denseArray(std::move(dense.f));
        if (dense.errors.n > 0) r.error = denseArray(std::move(dense.errors));
    }
    const auto k = py::ssize_t(areas.size());
    r.areas = ownedArray(std::move(areas), {k});
    r.report = dictOf(report);
    warnAll(facts.warnings);
    return r;
}

// at or normal: three finite numbers.
Vec3 vectorOf(const py::object& v, const char* meaning) {
    using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
    const Doubles a = Doubles::ensure(v);
    if (!a || a.size() != 3)
        throw InputError::ofParameter(meaning, std::string("expected X, Y, Z: three numbers, got ") + std::string(py::repr(v)));
    const Vec3 out(a.data()[0], a.data()[1], a.data()[2]);
    if (!std::isfinite(out.x) || !std::isfinite(out.y) || !std::isfinite(out.z))
        throw InputError::ofParameter(meaning, std::string("coordinates must be finite, got ") + std::string(py::repr(v)));
    return out;
}

py::object point(const py::object& sceneSource, const py::object& atArg, const py::object& normalArg,
                 const Options& options, bool withError, bool strictPlanarity, const py::object& surfaceLabels) {
    const MethodSpec spec = specOf(options);
    checkPointSpec(spec);
    const Vec3 at = vectorOf(atArg, "receiving point");
    const Vec3 normal = unitNormal(vectorOf(normalArg, "normal"));
    const std::shared_ptr<const Scene> loaded = sceneFrom(sceneSource, surfaceLabels, strictPlanarity);
    PointRow row;
    {
        const py::gil_scoped_release unlocked;
        row = computePointRow(*loaded, at, normal, spec);
    }
    std::vector<std::string> warnings = loaded->warnings;
    for (const std::string& w : row.warnings) warnings.push_back(w);
    warnAll(warnings);
    const auto n = py::ssize_t(row.f.size());
    py::object f = ownedArray(std::move(row.f), {n});
    if (!withError) return f;
    py::object sigma = row.sigma.empty() ? py::object(py::none()) : py::object(ownedArray(std::move(row.sigma), {n}));
    return py::make_tuple(f, sigma);
}

std::shared_ptr<Scene> loadedScene(const py::object& source, const py::object& surfaces, bool strictPlanarity) {
    return std::const_pointer_cast<Scene>(sceneFrom(source, surfaces, strictPlanarity));
}

py::list scenePolygons(const Scene& s) {
    py::list out;
    for (const Patch& p : s.patches) {
        std::vector<double> xyz;
        for (const Vec3& v : p.vertices)
            for (int c = 0; c < 3; ++c) xyz.push_back(s.origin[c] + v[c]);
        out.append(ownedArray(std::move(xyz), {py::ssize_t(p.vertices.size()), 3}));
    }
    return out;
}

py::dict builtinSceneDict() {
    py::dict out;
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        py::dict params;
        for (const auto& [key, meaning] : info.params) params[py::str(key)] = meaning;
        out[py::str("builtin:" + info.name)] = py::dict(py::arg("description") = info.description, py::arg("parameters") = params);
    }
    return out;
}

}  // namespace

}  // namespace ff::python

namespace py = pybind11;
using ff::python::ComputeResult;
using ff::python::Options;

PYBIND11_MODULE(formfactor, m) {
    m.doc() = "Radiosity form factors (view factors) between the planar polygons of a 3D scene.\n\n"
              "F[i][j] is the fraction of the energy leaving patch i that reaches patch j (rows of a closed\n"
              "enclosure sum to 1, A_i F_ij = A_j F_ji). compute() gives the matrix, point() one receiving\n"
              "point's row; options are `formfactor compute`'s flags in snake_case.";
    m.attr("__version__") = FF_VERSION;

    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ff::InputError& e) {
            PyErr_SetString(PyExc_ValueError, ff::withFlag(e).c_str());
        }
    });

    py::class_<ff::Scene, std::shared_ptr<ff::Scene>>(
        m, "Scene",
        "A scene loaded once for several runs: a path (OBJ, STL, .vs3), a builtin: string, or polygons as\n"
        "NumPy arrays (a sequence of (k, 3) arrays or an (m, k, 3) array; vertices counter-clockwise seen\n"
        "from the front) with optional surface labels, one per polygon.")
        .def(py::init(&ff::python::loadedScene), py::arg("source"), py::kw_only(), py::arg("surfaces") = py::none(),
             py::arg("strict_planarity") = false)
        .def_readonly("source", &ff::Scene::source)
        .def_property_readonly("origin", [](const ff::Scene& s) { return py::make_tuple(s.origin.x, s.origin.y, s.origin.z); })
        .def("__len__", [](const ff::Scene& s) { return s.patches.size(); })
        .def_property_readonly("areas",
                               [](const ff::Scene& s) {
                                   std::vector<double> a = ff::separatedAreas(s);
                                   const auto k = py::ssize_t(a.size());
                                   return ff::python::ownedArray(std::move(a), {k});
                               },
                               "each patch's area (a subsurface's base: its net part's)")
        .def_readonly("surfaces", &ff::Scene::surfaces)
        .def_property_readonly("patch_surface",
                               [](const ff::Scene& s) {
                                   std::vector<int64_t> g;
                                   for (const ff::Patch& p : s.patches) g.push_back(p.surface);
                                   const auto k = py::ssize_t(g.size());
                                   return ff::python::ownedArray(std::move(g), {k});
                               },
                               "each patch's index into surfaces")
        .def_property_readonly("polygons", &ff::python::scenePolygons,
                               "each patch's vertices, (k, 3), in absolute coordinates")
        .def_readonly("warnings", &ff::Scene::warnings)
        .def("__repr__", [](const ff::Scene& s) {
            return "<formfactor.Scene " + s.source + ": " + std::to_string(s.patches.size()) + " patches, " +
                   std::to_string(s.surfaces.size()) + " surfaces>";
        });

    py::class_<ComputeResult>(m, "Result", "What compute() returns.")
        .def_readonly("F", &ComputeResult::F,
                      "the N×N matrix (K×K per surface with by_surface), a NumPy array; scipy.sparse.csr_matrix with "
                      "sparse=True")
        .def_readonly("error", &ComputeResult::error,
                      "each entry's standard error (montecarlo) or stated error (contour+visibility, adaptive), "
                      "else None")
        .def_readonly("areas", &ComputeResult::areas, "the patches' areas (per surface with by_surface)")
        .def_readonly("surfaces", &ComputeResult::surfaces, "the surface labels")
        .def_readonly("report", &ComputeResult::report, "the run's report, as `--report` writes it")
        .def("__repr__", [](const ComputeResult& r) {
            const py::dict report = r.report;
            return std::string("<formfactor.Result ") + py::cast<std::string>(report["method"]) + ": F " +
                   py::cast<std::string>(py::str(r.F.attr("shape"))) + ">";
        });

    m.def(
        "compute",
        [](const py::object& scene, const std::string& method, std::optional<double> tolerance, int order,
           std::optional<std::string> receivers, int resolution, const std::string& backend, double planeExtent,
           const std::string& delta, int rays, const py::object& seed, const std::string& sampling,
           int visibilitySamples, int threads, bool sparse, bool bySurface, const py::object& rows,
           std::optional<double> dropBelow, bool strictPlanarity, const py::object& surfaces) {
            const Options o{method, tolerance, order,   receivers, resolution,        backend, planeExtent,
                            delta,  rays,      seed,    sampling,  visibilitySamples, threads, sparse};
            return ff::python::compute(scene, o, bySurface, rows, dropBelow, strictPlanarity, surfaces);
        },
        "The form-factor matrix of a scene (`formfactor compute`): a Result with F, error, areas, surfaces\n"
        "and report. scene: a path (OBJ, STL, .vs3), a builtin: string, a Scene, or polygons as NumPy arrays\n"
        "(then surfaces=[label per polygon]). method: exact, contour, quadrature, adaptive, hemicube, plane,\n"
        "montecarlo, contour+visibility or auto (methods() lists those built). rows=(A, B) computes rows A to\n"
        "B-1 only (the others zero); drop_below=EPS drops small factors keeping reciprocity.",
        py::arg("scene"), py::arg("method") = "exact", py::kw_only(), py::arg("tolerance") = py::none(),
        py::arg("order") = 8, py::arg("receivers") = py::none(), py::arg("resolution") = 128, py::arg("backend") = "auto",
        py::arg("plane_extent") = 10.0, py::arg("delta") = "exact", py::arg("rays") = 4096, py::arg("seed") = 1,
        py::arg("sampling") = "jittered", py::arg("visibility_samples") = 4, py::arg("threads") = 0,
        py::arg("sparse") = false, py::arg("by_surface") = false, py::arg("rows") = py::none(),
        py::arg("drop_below") = py::none(), py::arg("strict_planarity") = false, py::arg("surfaces") = py::none());

    m.def(
        "point",
        [](const py::object& scene, const py::object& at, const py::object& normal, const std::string& method, int order,
           int resolution, const std::string& backend, double planeExtent, const std::string& delta, int rays,
           const py::object& seed, const std::string& sampling, bool withError, bool strictPlanarity,
           const py::object& surfaces) {
            Options o;
            o.method = method;
            o.order = order;
            o.resolution = resolution;
            o.backend = backend;
            o.planeExtent = planeExtent;
            o.delta = delta;
            o.rays = rays;
            o.seed = seed;
            o.sampling = sampling;
            return ff::python::point(scene, at, normal, o, withError, strictPlanarity, surfaces);
        },
        "F from a differential area at `at` (absolute coordinates) with normal `normal` to every patch\n"
        "(`formfactor point`), as a NumPy array; with_error=True returns (row, standard errors), the errors\n"
        "None but for montecarlo. method: exact, quadrature, hemicube, plane or montecarlo.",
        py::arg("scene"), py::arg("at"), py::arg("normal"), py::arg("method") = "exact", py::kw_only(),
        py::arg("order") = 8, py::arg("resolution") = 128, py::arg("backend") = "auto", py::arg("plane_extent") = 10.0,
        py::arg("delta") = "exact", py::arg("rays") = 4096, py::arg("seed") = 1, py::arg("sampling") = "jittered",
        py::arg("with_error") = false, py::arg("strict_planarity") = false, py::arg("surfaces") = py::none());

    m.def("methods", &ff::builtMethods, "The methods this build has.");
    m.def("scenes", &ff::python::builtinSceneDict,
          "The built-in scenes: {'builtin:NAME': {'description': ..., 'parameters': {key: meaning}}}.");
}
