// One receiving point's row by method name (`formfactor point`, the Python module's point): F from a
// differential area to every patch. exact is Lambert's contour integral of the polygon clipped to the
// point's tangent plane (analytic/point_polygon.h), quadrature a Gauss rule of the kernel; hemicube
// and plane render one item buffer, montecarlo casts Malley's rays (with a standard error per entry).
#pragma once
#include <string>
#include <vector>

#include "core/scene.h"
#include "core/vec.h"
#include "methods/method_factory.h"

namespace ff {

// The methods a point row can be computed with, in the order the CLI lists them.
const std::vector<std::string>& pointMethods();

// The spec's method is one of pointMethods() (else InputError::ofParameter("method")) and its values
// are in range (checkMethodSpec).
void checkPointSpec(const MethodSpec& spec);

// A normal as given, made unit length; throws InputError::ofParameter("normal") for the zero vector.
Vec3 unitNormal(const Vec3& normal);

struct PointRow {
    std::vector<double> f;      // one entry per patch
    std::vector<double> sigma;  // montecarlo: each entry's standard error; else empty
    std::vector<std::string> warnings;  // what the estimator found (eye placement)
};

// `at` in absolute scene coordinates, `normal` of unit length (unitNormal), after checkPointSpec:
// order (quadrature), resolution, backend, plane extent and delta rule (hemicube,
// plane), rays, seed and sampling (montecarlo) as the matrix methods read them. Throws InputError for
// a method this build lacks, or no GL context.
PointRow computePointRow(const Scene& scene, const Vec3& at, const Vec3& normal, const MethodSpec& spec);

}  // namespace ff
