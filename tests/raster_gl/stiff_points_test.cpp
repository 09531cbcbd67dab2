// The hemicube and the single plane on stiff receivers: a huge patch very close above the receiver (in
// a general orientation, so float rounding decides), and receivers on another patch's edge, against the
// exact point kernel (whose on-edge limits are checked against closed forms in on_polygon_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "raster/gl/hemicube_estimator.h"
#include "raster_gl/gl_support.h"
#include "support/stiff_scenes.h"

namespace ff {
namespace {

std::vector<double> exactRow(const Scene& s, const Vec3& p, const Vec3& n) {
    std::vector<double> row;
    for (const Patch& q : s.patches) row.push_back(pointToPolygonFormFactor(p, n, q.vertices, q.normal));
    return row;
}

struct Measured {
    std::vector<double> row;
    EyePlacement placement;
    nlohmann::json report;
    double missed = 0.0;  // 1 - the table's total: the plane's band beyond its extent
};

Measured measure(const Scene& s, const Vec3& p, const Vec3& n, ProjectionMethod method, int resolution) {
    ProjectionOptions o;
    o.method = method;
    o.resolution = resolution;
    ProjectionRowEstimator e(s, o);
    Measured m;
    m.row.assign(s.patches.size(), 0.0);
    e.addRow(p, n, m.row);
    m.placement = e.renderer().lastPlacement();
    m.report = e.report();
    m.missed = 1.0 - e.table().total;
    return m;
}

const char* name(ProjectionMethod m) { return m == ProjectionMethod::Hemicube ? "hemicube" : "plane"; }

// Error bound of a projection row, from the laws measured in projection_test.cpp: the hemicube's
// O(1/N) aliasing (0.21/N, asserted 0.3/N); the single plane's against its visible pyramid (0.36 a/N,
// asserted 0.5 a/N, a = 10 here) plus the cosine-weighted band beyond its extent, which these
// configurations (a ceiling over the whole hemisphere, a wall down to the horizon) may lose entirely.
double bound(ProjectionMethod method, const Measured& m, int n) {
    return method == ProjectionMethod::Hemicube ? 0.3 / n : 0.5 * 10.0 / n + m.missed;
}

// A square 1e-3..1e-8 of its size above the receiver, turned so that no coordinate is exact in float:
// where the placement resolves it (clearance >= 32 float floors, ~1e-5 of the size here) the row meets
// the exact kernel's within the method's own error; where it does not, the report and its warning say
// so. (Before the per-receiver offset, every gap below 1e-6 of the scene's size gave F = 0, silently.)
TEST(StiffPoints, HugeCloseCeilingAgainstExactOrWarned) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    for (double gap : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) {
        const test::HugeClose h = test::hugeClose(1.0, gap);
        const std::vector<double> exact = exactRow(h.scene, h.point, h.normal);
        ASSERT_GT(exact[1], 0.99) << gap;
        for (ProjectionMethod method : {ProjectionMethod::Hemicube, ProjectionMethod::Plane}) {
            for (int n : {64, 256}) {
                const Measured m = measure(h.scene, h.point, h.normal, method, n);
                const bool warned = !m.report["warnings"].empty();
                EXPECT_EQ(warned, m.placement.unresolved) << name(method) << " gap " << gap;
                EXPECT_EQ(m.report["eye"]["unresolved"], warned ? 1 : 0);
                if (gap >= 1e-4) {
                    EXPECT_FALSE(warned) << name(method) << " gap " << gap;
                }
                if (gap <= 1e-6) {
                    EXPECT_TRUE(warned) << name(method) << " gap " << gap;
                } else if (!warned) {
                    EXPECT_LE(std::abs(m.row[1] - exact[1]), bound(method, m, n)) << name(method) << " N=" << n << " gap " << gap;
                }
                if (warned) {
                    const std::string w = m.report["warnings"][0];
                    EXPECT_NE(w.find(std::string(name(method)) + ": 1 of 1 receivers"), std::string::npos) << w;
                    EXPECT_NE(w.find("closer than float positions resolve"), std::string::npos) << w;
                }
            }
        }
    }
}

struct EdgeCase {
    const char* name;
    const char* scene;
    Vec3 at;
};

// Receivers on another patch's edge or corner: the eye is nudged off it towards its front, so the rows
// meet the exact kernel's limits (1/2 at a wall's foot, 1/4 at its corner, (1 + cos φ)/2 on a hinge's
// edge). Before, the eye sat in the wall's plane (F = 0, or 1/2 where rounding put it in front) or
// behind an acute flap (0 instead of 3/4).
TEST(StiffPoints, ReceiversOnAnotherPatchsEdge) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    const EdgeCase cases[] = {
        {"wall foot", "builtin:perpendicular-squares", {0.5, 0, 0}},
        {"wall corner", "builtin:perpendicular-squares", {0, 0, 0}},
        {"hinge 60 edge", "builtin:hinge?angle=60", {0.3, 0, 0}},
        {"hinge 120 edge", "builtin:hinge?angle=120", {0.5, 0, 0}},
        {"hinge 120 corner", "builtin:hinge?angle=120", {1, 0, 0}},
        {"translated wall foot", "builtin:perpendicular-squares?tx=1e6&ty=-2e6", {1e6 + 0.5, -2e6, 0}},
    };
    for (const EdgeCase& c : cases) {
        const Scene s = makeBuiltinScene(c.scene);
        const Vec3 p = c.at - s.origin, n{0, 0, 1};
        const std::vector<double> exact = exactRow(s, p, n);
        for (ProjectionMethod method : {ProjectionMethod::Hemicube, ProjectionMethod::Plane}) {
            for (int res : {64, 256}) {
                const Measured m = measure(s, p, n, method, res);
                EXPECT_LE(std::abs(m.row[1] - exact[1]), bound(method, m, res))
                    << c.name << ' ' << name(method) << " N=" << res << ": " << m.row[1] << " vs " << exact[1];
                EXPECT_EQ(m.placement.touched, 1) << c.name;
                EXPECT_TRUE(m.report["warnings"].empty()) << c.name;
            }
        }
    }
}

}  // namespace
}  // namespace ff
