// What the Python module takes as a scene and gives back as arrays: a path or a builtin: string
// (io/scene_loader.h), a formfactor.Scene already loaded, or polygons as NumPy arrays (a sequence of
// (k, 3) arrays, or one (m, k, 3) array: io/polygon_scene.h), and NumPy arrays that own the vectors
// they were made from (no copy).
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "core/scene.h"

namespace ff::python {

namespace py = pybind11;

// `surfaces`: None, or one label per polygon (polygons only). Throws InputError for what the
// readers refuse and for arrays of the wrong shape; the GIL is released while a file is read.
std::shared_ptr<const Scene> sceneFrom(const py::handle& source, const py::object& surfaces, bool strictPlanarity);

// A C-order array of `shape` over `values`, which it keeps alive.
template <class T, class Allocator>
py::array_t<T> ownedArray(std::vector<T, Allocator>&& values, const std::vector<py::ssize_t>& shape) {
    using Kept = std::vector<T, Allocator>;
    auto* kept = new Kept(std::move(values));
    const py::capsule owner(kept, [](void* p) { delete static_cast<Kept*>(p); });
    return py::array_t<T>(shape, kept->data(), owner);
}

}  // namespace ff::python
