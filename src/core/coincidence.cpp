#include "core/coincidence.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/patch_bvh.h"
#include "core/polygon.h"

namespace ff {
namespace {

struct P2 {
    double x, y;
};

double cross2(P2 o, P2 a, P2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

double area2(const std::vector<P2>& poly) {
    double s = 0.0;
    for (size_t k = 0; k < poly.size(); ++k) {
        const P2 a = poly[k], b = poly[(k + 1) % poly.size()];
        s += a.x * b.y - a.y * b.x;
    }
    return 0.5 * s;
}

// An orthonormal frame of a plane: origin, and u, w with u × w = normal.
struct Frame {
    Vec3 origin, u, w;
    P2 operator()(const Vec3& p) const { return {dot(p - origin, u), dot(p - origin, w)}; }
};

Frame frameOf(const Patch& p) {
    const Vec3& n = p.normal;
    const Vec3 a = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 u = glm::normalize(cross(a, n));
    return {p.centroid, u, cross(n, u)};
}

// The patch's triangles in `frame`, each counter-clockwise in it.
std::vector<std::array<P2, 3>> trianglesIn(const Patch& p, const Frame& frame) {
    std::vector<std::array<P2, 3>> out;
    for (const auto& t : triangulatePolygon(p.vertices, p.normal)) {
        std::array<P2, 3> q{frame(p.vertices[size_t(t[0])]), frame(p.vertices[size_t(t[1])]),
                            frame(p.vertices[size_t(t[2])])};
        if (cross2(q[0], q[1], q[2]) < 0.0) std::swap(q[1], q[2]);
        out.push_back(q);
    }
    return out;
}

// Sutherland–Hodgman: the part of the convex polygon `poly` left of the directed line a -> b.
std::vector<P2> clipLeft(const std::vector<P2>& poly, P2 a, P2 b) {
    std::vector<P2> out;
    const size_t n = poly.size();
    for (size_t k = 0; k < n; ++k) {
        const P2 p = poly[k], q = poly[(k + 1) % n];
        const double sp = cross2(a, b, p), sq = cross2(a, b, q);
        if (sp >= 0.0) out.push_back(p);
        if ((sp >= 0.0) != (sq >= 0.0)) {
            const double t = sp / (sp - sq);
            out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
        }
    }
    return out;
}

double triangleOverlap(const std::array<P2, 3>& s, const std::array<P2, 3>& t) {
    std::vector<P2> poly(s.begin(), s.end());
    for (int e = 0; e < 3 && poly.size() >= 3; ++e) poly = clipLeft(poly, t[size_t(e)], t[size_t(e + 1) % 3]);
    return poly.size() >= 3 ? std::abs(area2(poly)) : 0.0;
}

double largestDistanceFromPlane(const Patch& of, const Patch& plane) {
    double d = 0.0;
    for (const Vec3& v : of.vertices) d = std::max(d, std::abs(dot(v - plane.centroid, plane.normal)));
    return d;
}

// Whether a line through an edge of `a` (or of `b`) has all of its own polygon on one side and all
// of the other on the other, within `slack`: their interiors are then disjoint, and the overlap area
// is at most slack times the other's extent. The grid of a room's wall shares its edges (a 384-patch
// cube: ~1,500 such neighbours), which the triangles' clipping would otherwise measure one by one.
bool separatedInPlane(const Patch& a, const Patch& b, double slack) {
    auto byEdgeOf = [slack](const Patch& p, const Patch& other) {
        const size_t n = p.vertices.size();
        for (size_t k = 0; k < n; ++k) {
            const Vec3& v = p.vertices[k];
            const Vec3 inward = cross(p.normal, p.vertices[(k + 1) % n] - v);
            const double len = length(inward);
            if (!(len > 0.0)) continue;
            const Vec3 u = inward / len;
            bool supporting = true, apart = true;
            for (const Vec3& w : p.vertices) supporting = supporting && dot(u, w - v) >= -slack;
            for (const Vec3& w : other.vertices) apart = apart && dot(u, w - v) <= slack;
            if (supporting && apart) return true;
        }
        return false;
    };
    return byEdgeOf(a, b) || byEdgeOf(b, a);
}

std::string patchName(const Scene& scene, size_t i) {
    const Patch& p = scene.patches[i];
    std::string s = "patch " + std::to_string(i) + " (surface " + scene.surfaces[size_t(p.surface)];
    if (p.line > 0) s += ", line " + std::to_string(p.line);
    return s + ")";
}

}  // namespace

double coplanarOverlapArea(const Patch& a, const Patch& b) {
    const Frame frame = frameOf(a);
    const auto ta = trianglesIn(a, frame), tb = trianglesIn(b, frame);
    double sum = 0.0;
    for (const auto& s : ta)
        for (const auto& t : tb) sum += triangleOverlap(s, t);
    return sum;
}

bool pointInPatch(const Patch& patch, const Vec3& p) {
    const Frame frame = frameOf(patch);
    const P2 q = frame(p);
    bool inside = false;
    const size_t n = patch.vertices.size();
    for (size_t k = 0, l = n - 1; k < n; l = k++) {
        const P2 a = frame(patch.vertices[k]), b = frame(patch.vertices[l]);
        if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
    }
    return inside;
}

void resolveCoincidentGeometry(Scene& scene) {
    const size_t n = scene.patches.size();
    CoincidenceSummary& summary = scene.coincidence;
    summary = {};
    std::vector<int> candidate(n, -1);  // smallest same-facing patch found to contain each one
    std::vector<double> coordinate(n);
    for (size_t i = 0; i < n; ++i) coordinate[i] = largestCoordinate(scene.patches[i].vertices);
    const PatchBoxTree tree(scene);
    size_t listed = 0;
    auto report = [&](const std::string& message) {
        if (listed++ < 10) scene.warnings.push_back(scene.source + ": " + message);
    };
    for (size_t i = 0; i < n; ++i) {
        const Patch& a = scene.patches[i];
        const double reach = kCoincidentPlaneTolerance * 2.0 * a.radius;
        tree.anyOverlapping(tree.patchBox(i), -reach, [&](size_t j) {
            if (j <= i) return false;
            const Patch& b = scene.patches[j];
            if (std::abs(dot(a.normal, b.normal)) < 0.5) return false;
            const double tolerance =
                std::max(kCoincidentPlaneTolerance * 2.0 * std::max(a.radius, b.radius),
                         planeTolerance(a.radius, coordinate[i], b.radius, coordinate[j]));
            if (largestDistanceFromPlane(b, a) > tolerance || largestDistanceFromPlane(a, b) > tolerance) return false;
            // Apart but for a strip this wide, the overlap could not reach kOverlapTolerance (a quarter of it).
            const double slack =
                0.25 * kOverlapTolerance * std::min(a.area, b.area) / (2.0 * std::max(a.radius, b.radius));
            if (separatedInPlane(a, b, slack)) return false;
            const double overlap = coplanarOverlapArea(a, b);
            if (overlap <= kOverlapTolerance * std::min(a.area, b.area)) return false;
            if (dot(a.normal, b.normal) < 0.0) {
                scene.patches[i].twins.push_back(int(j));
                scene.patches[j].twins.push_back(int(i));
                ++summary.twinPairs;
                return false;
            }
            // Two obstruction-only patches exchange nothing either way: overlapping ones just both block.
            if (a.obstruction && b.obstruction) return false;
            const bool bInA = overlap >= (1.0 - kContainedTolerance) * b.area;
            const bool aInB = overlap >= (1.0 - kContainedTolerance) * a.area;
            auto contain = [&](size_t sub, size_t base) {
                const int c = candidate[sub];
                if (c < 0 || scene.patches[base].area < scene.patches[size_t(c)].area) candidate[sub] = int(base);
            };
            if (bInA && aInB) {
                ++summary.duplicates;
                report(patchName(scene, j) + " repeats " + patchName(scene, i) +
                       " (same polygon, same facing): it is taken as lying on it, so the first one's net part "
                       "is empty and its row and column are zero");
                contain(j, i);
            } else if (bInA) {
                contain(j, i);
            } else if (aInB) {
                contain(i, j);
            } else {
                ++summary.partialOverlaps;
                std::ostringstream m;
                m << patchName(scene, i) << " and " << patchName(scene, j)
                  << " overlap in one plane facing the same way, neither inside the other (overlap "
                  << overlap / std::min(a.area, b.area)
                  << " of the smaller): the overlap has no defined meaning, and the methods may count it "
                     "twice (pair methods) or once (raster, rays)";
                report(m.str());
            }
            return false;
        });
    }
    if (listed > 10)
        scene.warnings.push_back(scene.source + ": " + std::to_string(listed - 10) +
                                 " more coincident-geometry warnings not listed");

    for (size_t i = 0; i < n; ++i) {
        Patch& p = scene.patches[i];
        if (p.base >= 0)
            ++summary.explicitBases;
        else
            p.base = candidate[i];
    }
    for (size_t i = 0; i < n; ++i) {
        const int b = scene.patches[i].base;
        if (b < 0) continue;
        ++summary.subsurfaces;
        scene.patches[size_t(b)].subsurfaces.push_back(int(i));
    }
    // Layers along the base chains (bases are strictly larger, or earlier for duplicates: no cycles;
    // the bound guards a file that states a cycle).
    for (size_t i = 0; i < n; ++i) {
        int layer = 0;
        for (int b = scene.patches[i].base; b >= 0 && layer <= int(n); b = scene.patches[size_t(b)].base) ++layer;
        FF_CHECK(layer, <=, int(n));
        scene.patches[i].layer = layer;
    }
}

std::vector<double> separatedAreas(const Scene& scene) {
    std::vector<double> areas;
    areas.reserve(scene.patches.size());
    for (const Patch& p : scene.patches) {
        double a = p.area;
        if (!p.obstruction)
            for (const int k : p.subsurfaces) a -= scene.patches[size_t(k)].area;
        // A duplicate leaves rounding noise: a net part below 1e-9 of the polygon is empty.
        areas.push_back(a > 1e-9 * p.area ? a : 0.0);
    }
    return areas;
}

namespace {
void separateDense(Matrix& f, const Scene& scene, BaseColumns columns, double sign);

// The bases that separate, outermost first: a base's formulas read its subsurfaces' whole rows and
// columns, so a subsurface that is itself a base is separated after its own base.
std::vector<size_t> basesOutermostFirst(const Scene& scene) {
    std::vector<size_t> bases;
    for (size_t b = 0; b < scene.patches.size(); ++b)
        if (!scene.patches[b].subsurfaces.empty() && !scene.patches[b].obstruction) bases.push_back(b);
    std::stable_sort(bases.begin(), bases.end(),
                     [&](size_t x, size_t y) { return scene.patches[x].layer < scene.patches[y].layer; });
    return bases;
}
}  // namespace

void separateSubsurfaces(Matrix& f, const Scene& scene, BaseColumns columns) {
    separateDense(f, scene, columns, -1.0);
}

void zeroObstructionOnly(Matrix& f, const Scene& scene) {
    for (size_t o = 0; o < f.n; ++o)
        if (scene.patches[o].obstruction)
            for (size_t i = 0; i < f.n; ++i) f(i, o) = f(o, i) = 0.0;
}

void applySceneMeaning(Matrix& f, const Scene& scene, BaseColumns columns) {
    separateSubsurfaces(f, scene, columns);
    zeroObstructionOnly(f, scene);
}

void applySceneMeaning(SparseMatrix& f, const Scene& scene, BaseColumns columns) {
    separateSubsurfaces(f, scene, columns);
    bool any = false;
    for (const Patch& p : scene.patches) any = any || p.obstruction;
    if (!any) return;
    SparseMatrix g;
    g.n = f.n;
    for (size_t i = 0; i < f.n; ++i) {
        if (!scene.patches[i].obstruction)
            for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k) {
                if (scene.patches[f.column[k]].obstruction) continue;
                g.column.push_back(f.column[k]);
                g.value.push_back(f.value[k]);
            }
        g.rowStart.push_back(g.value.size());
    }
    f = std::move(g);
}

void separateErrorBounds(Matrix& bound, const Scene& scene, BaseColumns columns) {
    separateDense(bound, scene, columns, +1.0);
}

namespace {
// sign −1: the separation; +1: the same combination with every term's magnitude added (a bound).
void separateDense(Matrix& f, const Scene& scene, BaseColumns columns, double sign) {
    if (scene.coincidence.subsurfaces == 0) return;
    const size_t n = f.n;
    FF_CHECK(n, ==, scene.patches.size());
    const std::vector<double> net = separatedAreas(scene);
    const std::vector<size_t> bases = basesOutermostFirst(scene);
    if (columns == BaseColumns::Whole)
        for (const size_t b : bases)
            for (size_t i = 0; i < n; ++i)
                for (const int k : scene.patches[b].subsurfaces) f(i, b) += sign * f(i, size_t(k));
    // Rows over net columns: A_b' F_b'j = A_b F_bj − Σ_k A_k F_kj.
    for (const size_t b : bases) {
        const Patch& base = scene.patches[b];
        for (size_t j = 0; j < n; ++j) {
            double af = base.area * f(b, j);
            for (const int k : base.subsurfaces) af += sign * scene.patches[size_t(k)].area * f(size_t(k), j);
            f(b, j) = net[b] > 0.0 ? af / net[b] : 0.0;
        }
    }
    for (size_t b = 0; b < n; ++b)
        if (net[b] == 0.0 && !scene.patches[b].obstruction)
            for (size_t i = 0; i < n; ++i) f(i, b) = f(b, i) = 0.0;
}
}  // namespace

void separateSubsurfaces(SparseMatrix& f, const Scene& scene, BaseColumns columns) {
    if (scene.coincidence.subsurfaces == 0) return;
    const size_t n = f.n;
    FF_CHECK(n, ==, scene.patches.size());
    const std::vector<double> net = separatedAreas(scene);
    const std::vector<size_t> bases = basesOutermostFirst(scene);
    // A sparse accumulator: the row being built, dense, with the columns it touched.
    std::vector<double> acc(n, 0.0);
    std::vector<char> marked(n, 0);
    std::vector<uint32_t> touched;
    auto add = [&](size_t j, double v) {
        if (!marked[j]) {
            marked[j] = 1;
            touched.push_back(uint32_t(j));
        }
        acc[j] += v;
    };
    // weight × row i of the matrix with net base columns.
    auto addRow = [&](size_t i, double weight) {
        for (size_t k = f.rowStart[i]; k < f.rowStart[i + 1]; ++k) add(f.column[k], weight * f.value[k]);
        if (columns == BaseColumns::Whole)
            for (const size_t b : bases)
                for (const int k : scene.patches[b].subsurfaces) add(b, -weight * f.at(i, size_t(k)));
    };
    SparseMatrix g;
    g.n = n;
    for (size_t i = 0; i < n; ++i) {
        const Patch& p = scene.patches[i];
        const bool empty = net[i] == 0.0 && !p.obstruction;
        if (!empty && !p.subsurfaces.empty() && !p.obstruction) {
            addRow(i, p.area / net[i]);
            for (const int k : p.subsurfaces) addRow(size_t(k), -scene.patches[size_t(k)].area / net[i]);
        } else if (!empty) {
            addRow(i, 1.0);
        }
        std::sort(touched.begin(), touched.end());
        for (const uint32_t j : touched) {
            if (acc[j] != 0.0 && !(net[j] == 0.0 && !scene.patches[j].obstruction)) {
                g.column.push_back(j);
                g.value.push_back(acc[j]);
            }
            acc[j] = 0.0;
            marked[j] = 0;
        }
        touched.clear();
        g.rowStart.push_back(g.value.size());
    }
    f = std::move(g);
}

}  // namespace ff
