#include "analytic/pair_matrix.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "analytic/polygon_polygon.h"
#include "core/error.h"
#include "core/parallel_rows.h"
#include "core/patch_bvh.h"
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

void computePairRows(const Scene& scene, const PairOptions& options, size_t first, size_t rows, std::span<double> out) {
    const size_t n = scene.patches.size();
    FF_CHECK(out.size(), ==, rows * n);
    const auto& p = scene.patches;
    forEachRowParallel(rows, options.threads, options.progress, [&](size_t r) {
        const size_t i = first + r;
        double* row = out.data() + r * n;
        for (size_t j = 0; j < n; ++j) {
            if (j == i || patchEntirelyBehind(p[i], p[j]) || patchEntirelyBehind(p[j], p[i])) continue;
            if (options.method == PairMethod::Exact) {
                const size_t a = std::min(i, j), b = std::max(i, j);
                double g = exactAreaFormFactor(p[a].vertices, p[a].normal, p[b].vertices, p[b].normal);
                if (options.adjustExact) g = options.adjustExact(a, b, g);
                row[j] = g / p[i].area;
            } else {
                const double g =
                    options.method == PairMethod::Contour
                        ? contourAreaFormFactor(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal, options.order)
                        : quadratureAreaFormFactor(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal,
                                                   options.order);
                row[j] = g / p[i].area;
            }
        }
    });
}

ClosePairs closePairs(const Scene& scene, int order) {
    ClosePairs c;
    const auto& p = scene.patches;
    const PatchBoxTree tree(scene);
    const double resolution = 1.0 / double(std::max(order, 1));
    for (size_t i = 0; i < p.size(); ++i) {
        // Any pair closer than size/order has its other patch's box within 2 r_i / order of this box.
        Box query = tree.patchBox(i);
        const Vec3 pad{2.0 * p[i].radius * resolution};
        query.lo -= pad;
        query.hi += pad;
        tree.anyOverlapping(query, 0.0, [&](size_t j) {
            if (j <= i || patchEntirelyBehind(p[i], p[j]) || patchEntirelyBehind(p[j], p[i])) return false;
            const double size = 2.0 * std::min(p[i].radius, p[j].radius);
            const double gap = polygonDistance(p[i].vertices, p[i].normal, p[j].vertices, p[j].normal) / size;
            if (gap <= kTouchingGap) {
                ++c.touching;
                c.touchingOblique += std::abs(dot(p[i].normal, p[j].normal)) > 1e-9;
            } else if (gap < resolution) {
                c.smallestNearGap = c.near == 0 ? gap : std::min(c.smallestNearGap, gap);
                ++c.near;
            }
            return false;
        });
    }
    return c;
}

std::vector<std::string> pairMethodWarnings(const Scene& scene, const PairOptions& options) {
    std::vector<std::string> w;
    if (options.method == PairMethod::Exact) return w;
    const ClosePairs c = closePairs(scene, options.order);
    const char* name = pairMethodName(options.method);
    char text[512];
    // The rates were measured against exact on perpendicular-squares and hinge?angle=60, 120 (orders 2..64).
    // No commas: the study's CSV keeps warnings in one quoted cell and its readers split on commas.
    const auto pairs = [](size_t k) { return k == 1 ? "pair of patches touches" : "pairs of patches touch"; };
    if (c.touching > 0 && options.method == PairMethod::Quadrature) {
        std::snprintf(text, sizeof text,
                      "%s: %zu %s (a shared edge or vertex): the point-to-point kernel is singular there and the "
                      "error decays only algebraically: ~order^-0.7 (measured 3.9e-2 at order 16 and 1.4e-2 at 64 on "
                      "perpendicular squares); the exact method is exact there",
                      name, c.touching, pairs(c.touching));
        w.push_back(text);
    }
    if (c.touchingOblique > 0 && options.method == PairMethod::Contour) {
        std::snprintf(text, sizeof text,
                      "%s: %zu %s at an angle other than 90 degrees (a shared edge or vertex): the error decays only "
                      "algebraically there: ~order^-3.8 (measured 3.5e-6 at order 16 and 1.5e-8 at 64 on a 60-degree "
                      "hinge); the exact method is exact there",
                      name, c.touchingOblique, pairs(c.touchingOblique));
        w.push_back(text);
    }
    if (c.near > 0 && options.method == PairMethod::Quadrature) {
        std::snprintf(text, sizeof text,
                      "%s: %zu %s closer than 1/order of their size (down to %.3g of it): the Gauss rule has not "
                      "converged there (measured 7e-3 at order 16 for a gap of 1e-2); raise the order above "
                      "size/gap or use the exact method",
                      name, c.near, c.near == 1 ? "pair of patches is" : "pairs of patches are", c.smallestNearGap);
        w.push_back(text);
    }
    return w;
}

bool sceneMayOcclude(const Scene& scene, bool* checked, size_t maxPatches) {
    const auto& p = scene.patches;
    if (p.size() < 3) {  // only a third patch can block a pair
        if (checked) *checked = true;
        return false;
    }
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
