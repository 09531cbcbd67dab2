// The GL hemicube and single plane on headless Mesa (EGL and OSMesa), against the exact analytic factors,
// the CPU pixel-centre reference, and each other.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "core/polygon.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#include "raster/cpu_reference.h"
#include "raster/gl/hemicube_estimator.h"
#include "raster_gl/gl_support.h"

namespace ff {
namespace {

struct PointCase {
    std::string name, scene;
    Vec3 at, normal;
};

void PrintTo(const PointCase& c, std::ostream* os) { *os << c.name; }

std::vector<PointCase> unoccludedCases() {
    return {
        {"cube_floor_off_centre", "builtin:cube", {0.3, 0.6, 0}, {0, 0, 1}},
        {"perpendicular_floor_point", "builtin:perpendicular-squares", {0.5, 0.3, 0}, {0, 0, 1}},
        {"parallel_squares_d05", "builtin:parallel-squares?d=0.5", {0.2, 0.7, 0}, {0, 0, 1}},
        {"cube_interior_tilted", "builtin:cube", {0.5, 0.5, 0.5}, glm::normalize(Vec3{1, 2, 3})},
        {"hinge_120", "builtin:hinge?angle=120", {0.5, 0.4, 0}, {0, 0, 1}},
    };
}

std::vector<double> exactRow(const Scene& s, const Vec3& p, const Vec3& n) {
    std::vector<double> row;
    for (const Patch& q : s.patches) row.push_back(pointToPolygonFormFactor(p, n, q.vertices, q.normal));
    return row;
}

std::vector<double> projectionRow(const Scene& s, const Vec3& p, const Vec3& n, ProjectionOptions o) {
    ProjectionRowEstimator e(s, o);
    std::vector<double> row(s.patches.size(), 0.0);
    e.addRow(p, n, row);
    return row;
}

double maxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
    return m;
}

class Hemicube : public ::testing::TestWithParam<std::tuple<PointCase, GlBackend>> {};

// Law measured on these five configurations (llvmpipe, exact pixel weights): the largest error over
// all patches is at most 0.21/N for N = 32..512 (N·err between 0.002 and 0.203): O(1/N) aliasing of
// edges that do not fall on pixel boundaries. The bound asserted is 0.3/N.
TEST_P(Hemicube, ErrorShrinksLikeOneOverN) {
    const auto& [c, backend] = GetParam();
    FF_GL_CONTEXT_OR_SKIP(ctx, backend);
    const Scene s = makeBuiltinScene(c.scene);
    const Vec3 p = c.at - s.origin;
    const std::vector<double> exact = exactRow(s, p, c.normal);
    for (int n : {32, 64, 128, 256}) {
        ProjectionOptions o;
        o.resolution = n;
        o.backend = backend;
        const std::vector<double> row = projectionRow(s, p, c.normal, o);
        EXPECT_LE(maxAbsDifference(row, exact), 0.3 / n) << "N=" << n;
    }
}

std::string caseName(const ::testing::TestParamInfo<std::tuple<PointCase, GlBackend>>& info) {
    return std::get<0>(info.param).name + "_" + test::backendName(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Unoccluded, Hemicube,
                         ::testing::Combine(::testing::ValuesIn(unoccludedCases()),
                                            ::testing::Values(GlBackend::Egl, GlBackend::OsMesa)),
                         caseName);

// The single plane sees only the pyramid through its edges: its oracle is the exact factor of each
// polygon clipped to that pyramid. Measured: error <= 0.36 a/N (a = half-width, pixel = 2a/N).
TEST(SinglePlane, MatchesExactFactorOfTheVisiblePyramid) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    for (const PointCase& c : unoccludedCases()) {
        const Scene s = makeBuiltinScene(c.scene);
        const Vec3 p = c.at - s.origin;
        Vec3 u, v;
        tangentFrame(c.normal, u, v);
        for (double a : {1.0, 3.0}) {
            std::vector<double> exact;
            for (const Patch& q : s.patches) {
                std::vector<Vec3> poly = q.vertices;
                // Inward normals of the pyramid's four side planes through the point.
                for (const Vec3& inward : {a * c.normal + u, a * c.normal - u, a * c.normal + v, a * c.normal - v}) {
                    if (poly.size() >= 3) poly = clipToHalfSpace(poly, p, inward);
                }
                exact.push_back(poly.size() >= 3 ? pointToPolygonFormFactor(p, c.normal, poly, q.normal) : 0.0);
            }
            for (int n : {64, 256}) {
                ProjectionOptions o;
                o.method = ProjectionMethod::Plane;
                o.planeHalfWidth = a;
                o.resolution = n;
                const std::vector<double> row = projectionRow(s, p, c.normal, o);
                EXPECT_LE(maxAbsDifference(row, exact), 0.5 * a / n) << c.name << " a=" << a << " N=" << n;
            }
        }
    }
}

// Closed enclosures: every pixel sees a patch and the exact weights sum to 1, so every row of F sums
// to 1 to the rounding of the accumulation (~1e-15; the bound is 1e-6).
TEST(Hemicube, ClosedRoomsRowsSumToOne) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    for (const char* spec : {"builtin:cube", "builtin:cube?n=5", "builtin:prism?n=7&h=2"}) {
        const Scene s = makeBuiltinScene(spec);
        for (const char* rule : {"centroid", "vertices", "gauss:2"}) {
            ProjectionOptions o;
            o.resolution = 64;
            ProjectionRowEstimator e(s, o);
            const Matrix f = assembleFromReceivers(s, makeReceivers(s, parseReceiverRule(rule)), e);
            for (size_t i = 0; i < f.n; ++i) {
                double sum = 0;
                for (size_t j = 0; j < f.n; ++j) sum += f(i, j);
                EXPECT_NEAR(sum, 1.0, 1e-12) << spec << " " << rule << " row " << i;
            }
        }
    }
}

// A point, a target square and a smaller blocker whose projection from the point lies inside the
// target: the visible factor is F(target) - F(blocker), exactly.
TEST(Hemicube, OccludedPointQueryMatchesExactOracle) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    SceneBuilder b("test:blocker");
    b.fixOrigin(Vec3{0.0});
    const auto quadDown = [&](double h, double z, const char* name) {  // facing -z, centred on the axis
        const int s = b.surface(name);
        std::vector<int> ids = {b.addVertex({-h, -h, z}), b.addVertex({-h, h, z}), b.addVertex({h, h, z}),
                                b.addVertex({h, -h, z})};
        b.addPatch(ids, s);
    };
    quadDown(1.0, 2.0, "target");
    quadDown(0.25, 1.0, "blocker");  // projects onto [-0.5, 0.5]^2 of the target plane
    {                      // the receiver's own floor patch
        std::vector<int> ids = {b.addVertex({-3, -3, 0}), b.addVertex({3, -3, 0}), b.addVertex({3, 3, 0}),
                                b.addVertex({-3, 3, 0})};
        b.addPatch(ids, b.surface("floor"));
    }
    const Scene s = b.build();
    const Vec3 p{0.1, -0.05, 0}, n{0, 0, 1};
    const double target = pointToPolygonFormFactor(p, n, s.patches[0].vertices, s.patches[0].normal);
    const double blocker = pointToPolygonFormFactor(p, n, s.patches[1].vertices, s.patches[1].normal);
    for (int res : {64, 128, 256, 512}) {
        ProjectionOptions o;
        o.resolution = res;
        const std::vector<double> row = projectionRow(s, p, n, o);
        // Same 0.3/N law as the unoccluded cases (the blocker adds edges, not a new kind of error).
        EXPECT_NEAR(row[0], target - blocker, 0.3 / res) << "N=" << res;
        EXPECT_NEAR(row[1], blocker, 0.3 / res) << "N=" << res;
    }
}

// The GL item buffer equals the CPU pixel-centre ray cast except for pixels whose centre lies within
// rounding of an edge (measured: at most a handful per 100k pixels); both backends.
TEST(ItemBuffer, GlMatchesCpuReferenceAndBackendsAgree) {
    FF_GL_CONTEXT_OR_SKIP(egl, GlBackend::Egl);
    FF_GL_CONTEXT_OR_SKIP(osmesa, GlBackend::OsMesa);
    const Scene s = makeBuiltinScene("builtin:cornell?n=3&blocks=1");
    const std::vector<std::pair<Vec3, Vec3>> receivers = {
        {{0.5, 0.5, 0.0}, {0, 0, 1}}, {{0.1, 0.9, 0.3}, glm::normalize(Vec3{1, -1, 0.2})}, {{0.5, 0.99, 0.6}, {0, -1, 0}}};
    for (const ItemBufferLayout& layout : {ItemBufferLayout::hemicube(128), ItemBufferLayout::plane(128, 2.0)}) {
        ItemBufferRenderer re(*egl, s, layout), ro(*osmesa, s, layout);
        for (const auto& [at, normal] : receivers) {
            const Vec3 p = at - s.origin;
            std::vector<uint32_t> a, b;
            re.render(p, normal, a);
            ro.render(p, normal, b);
            // The CPU reference casts from the same eye as the GL renderer.
            const std::vector<uint32_t> cpu = renderItemBufferCpu(s, p + re.eyeOffset() * normal, normal, layout);
            ASSERT_EQ(a.size(), cpu.size());
            size_t glVsCpu = 0, eglVsOsmesa = 0, holes = 0;
            for (size_t k = 0; k < a.size(); ++k) {
                glVsCpu += a[k] != cpu[k];
                eglVsOsmesa += a[k] != b[k];
                // A pixel that sees nothing on one side and a patch on the other would be a hole or a
                // leak, not a tie: the room is closed but for its open front.
                holes += a[k] != cpu[k] && (a[k] >= kBackFace || cpu[k] >= kBackFace);
            }
            // Measured: the mismatches are exact ties, pixel centres on a shared edge of two coplanar
            // wall patches (rational slopes put centres on the edge every few pixels): 10 of 49k for the
            // hemicube, 24 of 16k for the plane. 0.3% bounds them; EGL and OSMesa run the same llvmpipe.
            EXPECT_LE(glVsCpu, a.size() * 3 / 1000) << layout.describe();
            EXPECT_LE(holes, a.size() / 10000) << layout.describe();
            EXPECT_LE(eglVsOsmesa, a.size() / 10000) << layout.describe();
        }
    }
}

// The textbook centre-point table against the exact one: its hemicube total exceeds 1 by about 0.54/N²
// and single rows differ from the exact-weight rows by O(1/N²) of the factor.
TEST(Hemicube, CentrePointTableComparedWithExact) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    const Scene s = makeBuiltinScene("builtin:cube");
    const Vec3 p = Vec3{0.5, 0.5, 0.0} - s.origin, n{0, 0, 1};
    for (int res : {32, 128}) {
        ProjectionOptions exact, centre;
        exact.resolution = centre.resolution = res;
        centre.rule = DeltaRule::CentrePoint;
        const std::vector<double> re = projectionRow(s, p, n, exact), rc = projectionRow(s, p, n, centre);
        double se = 0, sc = 0;
        for (size_t j = 0; j < re.size(); ++j) se += re[j], sc += rc[j];
        EXPECT_NEAR(se, 1.0, 1e-13);
        EXPECT_NEAR((sc - 1.0) * res * res, 0.54, 0.02);  // measured 0.5427 (N=32), 0.5423 (N=128)
        // The ceiling covers whole pixels exactly: exact weights give its exact factor.
        const double ceiling = pointToPolygonFormFactor(p, n, s.patches[5].vertices, s.patches[5].normal);
        EXPECT_NEAR(re[5], ceiling, 1e-12) << "N=" << res;
        EXPECT_GT(std::abs(rc[5] - ceiling), 1e-8) << "N=" << res;
    }
}

// Leaving out what a scene does not need: from the bottom square of two parallel squares the four side
// faces see nothing and are not drawn; the patch in the receiver's plane is culled on the CPU.
TEST(Hemicube, SkipsEmptyFacesAndCullsBehindTheTangentPlane) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    const Scene s = makeBuiltinScene("builtin:parallel-squares?d=0.01");
    ItemBufferRenderer r(*ctx, s, ItemBufferLayout::hemicube(64));
    std::vector<uint32_t> ids;
    r.render(Vec3{0.5, 0.5, 0.0} - s.origin, {0, 0, 1}, ids);
    // From the centre at d = 0.01 the top square fills the top face and reaches into all four sides.
    EXPECT_EQ(r.stats().facesDrawn, 5u);
    const Scene room = makeBuiltinScene("builtin:cube?n=8");
    ItemBufferRenderer rr(*ctx, room, ItemBufferLayout::hemicube(64));
    rr.render(Vec3{0.5, 0.5, 0.0} - room.origin, {0, 0, 1}, ids);
    EXPECT_GT(rr.stats().trianglesCulled, 0u);  // the floor's 128 triangles are behind or on the plane
    EXPECT_EQ(rr.stats().facesSkipped, 0u);
    const Scene two = makeBuiltinScene("builtin:parallel-squares?d=1&a=0.5");
    ItemBufferRenderer r2(*ctx, two, ItemBufferLayout::hemicube(64));
    r2.render(Vec3{0.25, 0.25, 0.0} - two.origin, {0, 0, 1}, ids);
    EXPECT_EQ(r2.stats().facesSkipped, 4u);  // the top square is wholly inside the top face's pyramid
    EXPECT_EQ(r2.stats().facesDrawn, 1u);
}

TEST(Context, ReportsBackendRendererAndVersion) {
    for (GlBackend b : {GlBackend::Egl, GlBackend::OsMesa}) {
        FF_GL_CONTEXT_OR_SKIP(ctx, b);
        EXPECT_FALSE(ctx->renderer().empty());
        EXPECT_NE(ctx->version().find("Core Profile"), std::string::npos) << ctx->version();
        EXPECT_EQ(ctx->backend().rfind(b == GlBackend::Egl ? "egl-" : "osmesa", 0), 0u) << ctx->backend();
    }
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// Depth readback: the distance along each face's forward axis. From the floor centre of the unit cube
// the ceiling is 1 - eyeOffset away along the top face's axis; the side faces see walls 0.5 away.
TEST(ItemBuffer, DepthIsDistanceAlongTheFaceAxis) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    const Scene s = makeBuiltinScene("builtin:cube");
    const ItemBufferLayout layout = ItemBufferLayout::hemicube(32);
    ItemBufferRenderer r(*ctx, s, layout);
    std::vector<uint32_t> ids;
    std::vector<float> depth;
    r.render(Vec3{0.5, 0.5, 0.0} - s.origin, {0, 0, 1}, ids, depth);
    ASSERT_EQ(depth.size(), ids.size());
    const size_t centre = 16 * 32 + 16;  // a top-face pixel next to the centre
    // Float depth: 2^-24 relative, and the float positions: 6e-8 of the scene's size.
    EXPECT_NEAR(depth[centre], 1.0 - r.eyeOffset(), 1e-6);
    const size_t side = size_t(32 + 4) * 32 + 16;  // the +u side face, near the horizon
    EXPECT_NEAR(depth[side], 0.5, 1e-6);
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// A receiver very close to a wall it touches (the perpendicular squares share an edge): the near plane
// (1e-9 of the scene with reversed-Z) does not lose the wall. Measured at N = 256: |error| 7.8e-5 at a
// distance of 1e-4, 4.2e-4 at 1e-6, 3.2e-3 at 1e-7 (float positions: 6e-8 of the scene's size).
TEST(Hemicube, NearPlaneKeepsAWallTouchingTheReceiver) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    const Scene s = makeBuiltinScene("builtin:perpendicular-squares");
    for (auto [distance, bound] : {std::pair{1e-4, 2e-3}, std::pair{1e-6, 2e-3}, std::pair{1e-7, 1e-2}}) {
        const Vec3 p = Vec3{0.5, distance, 0.0} - s.origin, n{0, 0, 1};
        const double exact = pointToPolygonFormFactor(p, n, s.patches[1].vertices, s.patches[1].normal);
        ProjectionOptions o;
        o.resolution = 256;
        const std::vector<double> row = projectionRow(s, p, n, o);
        EXPECT_NEAR(row[1], exact, bound) << "distance " << distance;
    }
}

}  // namespace
}  // namespace ff

namespace ff {
namespace {

// Receivers batched 16 to a framebuffer give the rows of one-at-a-time rendering except for edge-tie
// pixels (snapping depends on the tile's offset): entries agree to a few pixel weights (one pixel at
// N = 64 weighs at most (2/64)²/π = 3.1e-4; measured max difference 0 here and 1.1e-4 on cube n=9 at N=128).
TEST(Hemicube, BatchedReceiversMatchOneAtATime) {
    FF_GL_CONTEXT_OR_SKIP(ctx, GlBackend::Auto);
    const Scene s = makeBuiltinScene("builtin:cube?n=4");
    const std::vector<Receiver> receivers = makeReceivers(s, parseReceiverRule("gauss:2"));
    Matrix f[2];
    for (int k = 0; k < 2; ++k) {
        ProjectionOptions o;
        o.resolution = 64;
        o.batch = k == 0 ? 1 : 16;
        ProjectionRowEstimator e(s, o);
        EXPECT_EQ(e.batchSize(), size_t(o.batch));
        f[k] = assembleFromReceivers(s, receivers, e);
    }
    double maxDiff = 0;
    for (size_t i = 0; i < f[0].values.size(); ++i) maxDiff = std::max(maxDiff, std::abs(f[0].values[i] - f[1].values[i]));
    EXPECT_LE(maxDiff, 4 * 3.1e-4);
    for (size_t i = 0; i < f[1].n; ++i) {
        double sum = 0;
        for (size_t j = 0; j < f[1].n; ++j) sum += f[1](i, j);
        EXPECT_NEAR(sum, 1.0, 1e-12);
    }
}

}  // namespace
}  // namespace ff
