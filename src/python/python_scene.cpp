#include "python/python_scene.h"

#include <sstream>

#include "core/error.h"
#include "io/polygon_scene.h"
#include "io/scene_loader.h"

namespace ff::python {

namespace {

std::string typeName(const py::handle& h) { return py::str(py::type::of(h).attr("__name__")); }

std::string shapeText(const py::array& a) {
    std::ostringstream s;
    s << '(';
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s << (d ? ", " : "") << a.shape(d);
    s << (a.ndim() == 1 ? ",)" : ")");
    return s.str();
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The rows of a (k, 3) array as vertices; `line` numbers the polygon in messages.
std::vector<Vec3> polygonOf(const py::handle& item, const std::string& source, int line) {
    Doubles a;
    try {
        a = Doubles::ensure(item);
    } catch (const py::error_already_set&) {
        a = Doubles();
    }
    if (!a) throw InputError(source, line, std::string("expected a (k, 3) array of vertices, got a ") + typeName(item));
    if (a.ndim() != 2 || a.shape(1) != 3)
        throw InputError(source, line, std::string("expected a (k, 3) array of vertices, got shape ") + shapeText(a));
    std::vector<Vec3> out(size_t(a.shape(0)));
    const auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) out[size_t(i)] = Vec3(r(i, 0), r(i, 1), r(i, 2));
    return out;
}

std::vector<std::vector<Vec3>> polygonsOf(const py::handle& source, const std::string& name) {
    std::vector<std::vector<Vec3>> polygons;
    if (py::isinstance<py::array>(source)) {
        const Doubles a = Doubles::ensure(source);
        if (!a || a.ndim() != 3 || a.shape(2) != 3)
            throw InputError(name, 0,
                             std::string("expected an (m, k, 3) array of m polygons of k vertices, or a sequence of "
                                         "(k, 3) arrays, got shape ") +
                                 shapeText(py::reinterpret_borrow<py::array>(source)));
        const auto r = a.unchecked<3>();
        for (py::ssize_t p = 0; p < a.shape(0); ++p) {
            std::vector<Vec3> polygon(size_t(a.shape(1)));
            for (py::ssize_t i = 0; i < a.shape(1); ++i) polygon[size_t(i)] = Vec3(r(p, i, 0), r(p, i, 1), r(p, i, 2));
            polygons.push_back(std::move(polygon));
        }
        return polygons;
    }
    int line = 0;
    for (const py::handle item : py::iter(source)) polygons.push_back(polygonOf(item, name, ++line));
    return polygons;
}

}  // namespace

std::shared_ptr<const Scene> sceneFrom(const py::handle& source, const py::object& surfaces, bool strictPlanarity) {
    ReadOptions options;
    options.strictPlanarity = strictPlanarity;
    if (py::isinstance<Scene>(source)) {
        if (!surfaces.is_none()) throw InputError("surfaces", 0, "label polygons given as arrays, not a loaded Scene");
        return py::cast<std::shared_ptr<Scene>>(source);
    }
    const py::object fspath = py::module_::import("os").attr("fspath");
    if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
        const std::string spec = py::cast<std::string>(fspath(source));
        if (!surfaces.is_none())
            throw InputError(spec, 0, "surfaces label polygons given as arrays; a file or builtin: scene names its own");
        const py::gil_scoped_release unlocked;
        return std::make_shared<const Scene>(loadScene(spec, options));
    }
    if (!py::isinstance<py::array>(source) && !py::isinstance<py::sequence>(source))
        throw InputError("scene", 0,
                         std::string("expected a path, a builtin: string, a formfactor.Scene or polygons as NumPy "
                                     "arrays, got a ") + typeName(source));
    const std::string name = "polygons";
    std::vector<std::vector<Vec3>> polygons = polygonsOf(source, name);
    std::vector<std::string> labels;
    if (!surfaces.is_none()) {
        for (const py::handle label : py::iter(surfaces)) labels.push_back(py::cast<std::string>(py::str(label)));
        if (labels.empty()) throw InputError(name, 0, "surfaces is empty: give one label per polygon, or None");
    }
    const py::gil_scoped_release unlocked;
    return std::make_shared<const Scene>(polygonScene(polygons, labels, options, name));
}

}  // namespace ff::python
