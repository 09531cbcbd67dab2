#include "analytic/pair_matrix.h"

#include <algorithm>
#include <vector>

#include "analytic/polygon_polygon.h"
#include "core/error.h"
#include "core/parallel_rows.h"
#include "core/polygon.h"

namespace ff {

const char* pairMethodName(PairMethod m) {
    switch (m) {
        case PairMethod::Exact: return "exact";
        case PairMethod::Contour: return "contour";
        case PairMethod::Quadrature: return "quadrature";
    }
    return "?";
}

bool patchEntirelyBehind(const Patch& patch, const Patch& other) {
    const double tolerance = planeTolerance(patch.vertices, patch.radius, other.vertices, other.radius);
    for (const Vec3& v : other.vertices) {
        if (dot(patch.normal, v - patch.centroid) > tolerance) return false;
    }
    return true;
}

Matrix computePairMatrix(const Scene& scene, const PairOptions& options) {
    const size_t n = scene.patches.size();
    Matrix f(n);
    const auto& p = scene.patches;
    if (options.method == PairMethod::Exact) {
        // Row i owns the unordered pairs (i, j > i); big rows first keeps the threads balanced.
        forEachRowParallel(n, options.threads, options.progress, [&](size_t i) {
            for (size_t j = i + 1; j < n; ++j) {
                if (patchEntirelyBehind(p[i], p[j]) || patchEntirelyBehind(p[j], p[i])) continue;
                double g = exactAreaFormFactor(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal);
                if (options.adjustExact) g = options.adjustExact(i, j, g);
                f(i, j) = g / p[i].area;
                f(j, i) = g / p[j].area;
            }
        });
        return f;
    }
    FF_CHECK(options.order, >=, 1);
    forEachRowParallel(n, options.threads, options.progress, [&](size_t i) {
        for (size_t j = 0; j < n; ++j) {
            if (j == i || patchEntirelyBehind(p[i], p[j]) || patchEntirelyBehind(p[j], p[i])) continue;
            const double g =
                options.method == PairMethod::Contour
                    ? contourAreaFormFactor(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal, options.order)
                    : quadratureAreaFormFactor(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal,
                                               options.order);
            f(i, j) = g / p[i].area;
        }
    });
    return f;
}

bool sceneMayOcclude(const Scene& scene, bool* checked, size_t maxPatches) {
    const auto& p = scene.patches;
    if (p.size() > maxPatches) {
        if (checked) *checked = false;
        return true;
    }
    if (checked) *checked = true;
    double size = 0.0;
    for (const Patch& q : p) size = std::max(size, length(q.centroid) + q.radius);
    const double tolerance = 1e-9 * size;  // planarity slack of the patches themselves
    for (const Patch& a : p) {
        for (const Vec3& v : scene.vertices) {
            if (dot(a.normal, v - a.centroid) < -tolerance) return true;
        }
    }
    return false;
}

}  // namespace ff
