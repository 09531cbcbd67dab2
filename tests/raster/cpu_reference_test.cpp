// The CPU reference item buffer and the rows it gives: closure in the unit cube, the ceiling factor
// against Lambert's exact value (with the discretisation law measured), an occluded configuration,
// back faces, the receiver's own patch, a concave patch and invariance under a rigid motion.
//
// Oracle used throughout: with the exact table, a set of whole pixels gets exactly its own form factor,
// so for an axis-aligned rectangle seen on the top face the row must equal the exact factor of the
// rectangle with its edges moved to the nearest pixel boundaries (no pixel centre lies on an edge in
// these tests). That checks the renderer and the reduction to rounding; the remaining error against
// the true factor is then pure geometry: an edge moved by up to half a pixel (1/N in face units).
#include "raster/cpu_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "analytic/point_polygon.h"
#include "core/polygon.h"
#include "raster/point_rows.h"
#include "raster/test_scenes.h"
#include "support/test_support.h"

namespace ff {
namespace {

using test::kCeiling;
using test::kFloor;
using test::quad;
using test::relativeError;

const Vec3 kUp{0, 0, 1};
// A row entry is a double sum of up to ~N²/4 weights (16k at N = 256) of a value < 1: random-walk
// rounding ~1e-15 (measured <= 2.4e-15); 1e-14 is well above it and far below one pixel's weight (> 1e-7 on the
// parallel faces used).
constexpr double kSumTolerance = 1e-14;

double exactFactor(const Vec3& p, const Vec3& n, const std::vector<Vec3>& polygon) {
    const Vec3 a = areaVector(polygon);
    return pointToPolygonFormFactor(p, n, polygon, a / length(a));
}

double rowSum(const std::vector<double>& row) {
    long double s = 0.0L;
    for (double f : row) s += f;
    return static_cast<double>(s);
}

// Position x (face units, in [-half, half]) moved to the nearest boundary of n pixels across [-half, half].
double snapToPixelBoundary(double x, double half, int n) {
    const double k = std::round((x + half) * n / (2.0 * half));
    return half * (2.0 * k - n) / n;
}

// Exact factor of the pixels whose centres fall inside the rectangle [x0,x1] × [y0,y1] (face units on a
// parallel face of half-width `half`, n pixels across), i.e. of the rectangle snapped to pixel edges.
double snappedRectangleFactor(double x0, double x1, double y0, double y1, double half, int n) {
    return parallelRectangleFactor(snapToPixelBoundary(x0, half, n), snapToPixelBoundary(x1, half, n),
                                   snapToPixelBoundary(y0, half, n), snapToPixelBoundary(y1, half, n));
}

// Sensitivity of the rectangle's factor to moving each of its four edges outward (first order):
// a snapped edge moves by at most half a pixel, so |error| <= (half-pixel) · this + O(pixel²).
double edgeSensitivity(double x0, double x1, double y0, double y1) {
    const double e = 1e-6, f = parallelRectangleFactor(x0, x1, y0, y1);
    return (parallelRectangleFactor(x0 - e, x1, y0, y1) - f + parallelRectangleFactor(x0, x1 + e, y0, y1) - f +
            parallelRectangleFactor(x0, x1, y0 - e, y1) - f + parallelRectangleFactor(x0, x1, y0, y1 + e) - f) /
           e;
}

size_t countIds(const std::vector<uint32_t>& ids, uint32_t id) {
    size_t c = 0;
    for (uint32_t x : ids) c += x == id;
    return c;
}

TEST(CpuReference, UnitCubeIsClosed) {
    // Every pixel of every face hits a wall, so the row sums to the table's total: 1 to rounding. The
    // sum of 3N² pixel weights in double adds < 3N² · 1.1e-16 ≈ 2.2e-11 at N = 256 in the worst case;
    // measured <= 1.2e-14, so 1e-12 has margin yet fails for a single missed pixel (the smallest weight at N = 256
    // is 9.5e-9).
    constexpr double kTolerance = 1e-12;
    // Receivers on a diagonal of the floor at non-dyadic positions cast rays through the cube's vertical
    // edges whose hit points round to just outside both walls; without the renderer's edge tolerance
    // one of these leaves a hole (checked: it does).
    test::TestScene cube = test::unitCube();
    const Scene scene = cube.build();
    double worst = 0.0;
    for (const Vec3& p : {Vec3(0.5, 0.5, 1e-6), Vec3(0.5, 0.5, 0.25), Vec3(0.3587, 0.6732, 1e-6), Vec3(0.3, 0.3, 0.1),
                          Vec3(0.7, 0.3, 0.3), Vec3(0.1, 0.9, 0.7)}) {
        for (int n : {32, 64, 128, 256}) {
            const ItemBufferLayout layout = ItemBufferLayout::hemicube(n);
            const std::vector<uint32_t> ids = renderItemBufferCpu(scene, p, kUp, layout, kFloor);
            ASSERT_EQ(countIds(ids, kNoPatch), 0u) << n;
            ASSERT_EQ(countIds(ids, kBackFace), 0u) << n;
            ASSERT_EQ(countIds(ids, kFloor), 0u) << n;
            const std::vector<double> row = itemBufferRow(scene, p, kUp, layout, DeltaRule::Exact, kFloor);
            EXPECT_LE(std::abs(rowSum(row) - 1.0), kTolerance) << "N=" << n << " z=" << p.z;
            worst = std::max(worst, std::abs(rowSum(row) - 1.0));
        }
    }
    std::printf("unit cube closure: worst |row sum - 1| = %.3g\n", worst);
}

TEST(CpuReference, CeilingFromTheFloorCentre) {
    // Receiver at (0.5, 0.5, 1e-6): the ceiling projects onto |s|, |t| <= 0.5 / (1 - 1e-6), 5e-7 beyond
    // the pixel boundary at 0.5 (N divisible by 4), so the exact table gives exactly the factor of the
    // square [-0.5, 0.5]²: 4 S(0.5, 0.5) to rounding (kSumTolerance), and the error
    // against Lambert's value is the missed 5e-7 sliver, -3.61e-7 for every N < 10^6. It does not shrink
    // with N: it is the resolution limit of any pixel grid, not a table error.
    // The centre-point table adds its own O(1/N²) error; measured (err - sliver) · N² = 0.1824 (N=32),
    // 0.1823 (64), 0.1823 (128), 0.1823 (256): the law asserted is 0.18 <= (err - sliver) N² <= 0.185.
    test::TestScene cube = test::unitCube();
    const Scene scene = cube.build();
    const Vec3 p{0.5, 0.5, 1e-6};
    const double exact = exactFactor(p, kUp, cube.polygon(kCeiling));
    const double square = parallelRectangleFactor(-0.5, 0.5, -0.5, 0.5);
    const double sliver = square - exact;
    EXPECT_NEAR(sliver, -3.61e-7, 0.01e-7);
    for (int n : {32, 64, 128, 256}) {
        const ItemBufferLayout layout = ItemBufferLayout::hemicube(n);
        const double fExact = itemBufferRow(scene, p, kUp, layout, DeltaRule::Exact, kFloor)[kCeiling];
        const double fCentre = itemBufferRow(scene, p, kUp, layout, DeltaRule::CentrePoint, kFloor)[kCeiling];
        const double law = (fCentre - exact - sliver) * n * n;
        std::printf("floor centre N=%3d: exact-table error %.4g, centre-point error %.4g, (err-sliver)N^2 %.4f\n", n,
                    fExact - exact, fCentre - exact, law);
        EXPECT_NEAR(fExact, square, kSumTolerance) << n;
        EXPECT_GE(law, 0.18) << n;
        EXPECT_LE(law, 0.185) << n;
    }
}

TEST(CpuReference, CeilingErrorIsFirstOrderInOnePixel) {
    // Receiver on the cube's axis at height 0.25: the ceiling projects onto |s|, |t| <= 2/3, i.e. 5N/6
    // pixels from the face's edge: a third of a pixel off a boundary for every N = 2^k, so each edge is
    // moved by 1/3 pixel (inward and outward alternately with N) and the error is C/N with one constant.
    // Measured N · error = +0.4518 (N=32), -0.4566 (64), +0.4542 (128), -0.4554 (256) (exact table);
    // first order predicts (1/3 pixel = (2/3)/N) · edge sensitivity = 0.4550/N. Asserted: N |error|
    // within 0.01 (2%, room for the O(1/N²) corner terms, measured <= 0.7%) of that, the sign
    // alternating, and the row equal to the snapped square.
    test::TestScene cube = test::unitCube();
    const Scene scene = cube.build();
    const Vec3 p{0.5, 0.5, 0.25};
    const double exact = exactFactor(p, kUp, cube.polygon(kCeiling));
    const double predicted = (2.0 / 3.0) * edgeSensitivity(-2.0 / 3, 2.0 / 3, -2.0 / 3, 2.0 / 3);
    std::printf("axis point: predicted N*error %.4f\n", predicted);
    double previous = 0.0;
    for (int n : {32, 64, 128, 256}) {
        const double f =
            itemBufferRow(scene, p, kUp, ItemBufferLayout::hemicube(n), DeltaRule::Exact, kFloor)[kCeiling];
        const double err = f - exact;
        std::printf("axis point N=%3d: error %.4g, N*error %.4f\n", n, err, err * n);
        EXPECT_NEAR(f, snappedRectangleFactor(-2.0 / 3, 2.0 / 3, -2.0 / 3, 2.0 / 3, 1.0, n), kSumTolerance);
        EXPECT_NEAR(std::abs(err) * n, predicted, 0.01) << n;
        if (n > 32) {
            EXPECT_LT(err * previous, 0.0) << n;  // snapped inward and outward alternately
        }
        previous = err;
    }
}

TEST(CpuReference, CeilingFromAGenericPoint) {
    // A receiver with no special alignment: the row must equal the snapped rectangle's exact factor
    // (kSumTolerance), and the error stays within the first-order bound (1/N) · edge sensitivity
    // + 4/(π N²) (two edges moved at a corner; the kernel is <= 1/π). Measured N · |error| = 0.0495 (32),
    // 0.0639 (64), 0.0910 (128), 0.0693 (256): error ~0.07/N, against the bound's C = 0.7082.
    test::TestScene cube = test::unitCube();
    const Scene scene = cube.build();
    const Vec3 p{0.2913, 0.5377, 1e-6};
    const double d = 1.0 - p.z;
    const double x0 = -p.x / d, x1 = (1 - p.x) / d, y0 = -p.y / d, y1 = (1 - p.y) / d;
    const double exact = exactFactor(p, kUp, cube.polygon(kCeiling));
    const double c = edgeSensitivity(x0, x1, y0, y1);
    std::printf("generic point: bound constant C = %.4f\n", c);
    for (int n : {32, 64, 128, 256}) {
        const double f =
            itemBufferRow(scene, p, kUp, ItemBufferLayout::hemicube(n), DeltaRule::Exact, kFloor)[kCeiling];
        std::printf("generic point N=%3d: error %.4g, N*|error| %.4f\n", n, f - exact, std::abs(f - exact) * n);
        // The top face's s runs along -x: snapping is symmetric, so x can be snapped directly.
        EXPECT_NEAR(f, snappedRectangleFactor(x0, x1, y0, y1, 1.0, n), kSumTolerance) << n;
        EXPECT_LE(std::abs(f - exact), c / n + 4.0 / (std::numbers::pi * n * n)) << n;
    }
}

TEST(CpuReference, SinglePlaneInTheCube) {
    // The plane misses the grazing band but every one of its pixels hits a wall: the row sums to the
    // table's total (both sums of the same weights; 1e-13 covers double rounding of N² terms).
    // Half-width 2: the ceiling's edges at ±0.5 lie on pixel boundaries (5N/8), so the ceiling gets
    // exactly 4 S(0.5, 0.5) as on the hemicube. Half-width 3: they lie 1/3 pixel off (7N/12), so
    // N · |error| is constant: measured 1.4425, 1.4427, 1.4455, 1.4450 (N = 32 .. 256) against the
    // first-order 2 · edge sensitivity (a third of a 6/N pixel) = 1.4453; asserted within 2%.
    test::TestScene cube = test::unitCube();
    const Scene scene = cube.build();
    const Vec3 p{0.5, 0.5, 1e-6};
    const double exact = exactFactor(p, kUp, cube.polygon(kCeiling));
    const double planePredicted = 2.0 * edgeSensitivity(-0.5, 0.5, -0.5, 0.5);
    std::printf("plane a=3: predicted N*error %.4f\n", planePredicted);
    for (int n : {32, 64, 128, 256}) {
        for (double a : {2.0, 3.0}) {
            const ItemBufferLayout layout = ItemBufferLayout::plane(n, a);
            const std::vector<uint32_t> ids = renderItemBufferCpu(scene, p, kUp, layout, kFloor);
            ASSERT_EQ(countIds(ids, kNoPatch), 0u);
            const std::vector<double> row = itemBufferRow(scene, p, kUp, layout, DeltaRule::Exact, kFloor);
            EXPECT_NEAR(rowSum(row), cachedTable(layout, DeltaRule::Exact).total, 1e-13) << n << " " << a;
            EXPECT_NEAR(row[kCeiling], snappedRectangleFactor(-0.5, 0.5, -0.5, 0.5, a, n), kSumTolerance);
            const double err = row[kCeiling] - exact;
            std::printf("plane a=%g N=%3d: ceiling error %.4g, N*error %.4f\n", a, n, err, err * n);
            if (a == 2.0) {
                EXPECT_NEAR(row[kCeiling], parallelRectangleFactor(-0.5, 0.5, -0.5, 0.5), kSumTolerance);
            } else {
                EXPECT_NEAR(std::abs(err) * n, planePredicted, 0.02 * planePredicted) << n;
            }
        }
    }
}

// Receiver at the origin facing +z; target [-1,1]² + shift at z = 2 facing down; blocker
// [-0.25,0.25]² + shift/2 at z = 1 facing down (`blockerFacesUp` turns it round). The blocker's shadow
// on the target's plane, seen from the origin, is [-0.5,0.5]² + shift.
struct Occluded {
    test::TestScene scene{"test:occluded"};
    int target = -1, blocker = -1;
    std::vector<Vec3> shadow;
    Occluded(const Vec3& shift, bool blockerFacesUp = false) {
        target = scene.add(quad(Vec3(-1, -1, 2) + shift, {0, 2, 0}, {2, 0, 0}));
        const Vec3 b = Vec3(-0.25, -0.25, 1) + 0.5 * shift;
        blocker = blockerFacesUp ? scene.add(quad(b, {0.5, 0, 0}, {0, 0.5, 0}))
                                 : scene.add(quad(b, {0, 0.5, 0}, {0.5, 0, 0}));
        shadow = quad(Vec3(-0.5, -0.5, 2) + shift, {0, 1, 0}, {1, 0, 0});
    }
    double visibleExact() const {
        return exactFactor(Vec3(0.0), kUp, scene.polygon(target)) - exactFactor(Vec3(0.0), kUp, shadow);
    }
};

TEST(CpuReference, OccludedTargetCentred) {
    // The configuration as specified: on the top face the target spans [-0.5, 0.5]² and the blocker
    // [-0.25, 0.25]², both on pixel boundaries for N divisible by 8. The exact table then gives the
    // visible factor to rounding (measured <= 2.2e-15 relative; asserted 1e-14). The centre-point table
    // errs by its own O(1/N²): measured relative error · N² = 0.5945, 0.5944, 0.5944, 0.5944
    // (N = 32 .. 256); asserted 0.59 .. 0.60.
    Occluded o(Vec3(0.0));
    const Scene scene = o.scene.build();
    const double exact = o.visibleExact();
    for (int n : {32, 64, 128, 256}) {
        const ItemBufferLayout layout = ItemBufferLayout::hemicube(n);
        const std::vector<double> row = itemBufferRow(scene, Vec3(0.0), kUp, layout, DeltaRule::Exact);
        const std::vector<double> centre = itemBufferRow(scene, Vec3(0.0), kUp, layout, DeltaRule::CentrePoint);
        const double law = relativeError(centre[static_cast<size_t>(o.target)], exact) * n * n;
        std::printf("occluded centred N=%3d: exact-table rel. error %.3g, centre-point rel. error * N^2 %.4f\n", n,
                    relativeError(row[static_cast<size_t>(o.target)], exact), law);
        EXPECT_LE(relativeError(row[static_cast<size_t>(o.target)], exact), 1e-14) << n;
        EXPECT_GE(law, 0.59) << n;
        EXPECT_LE(law, 0.60) << n;
        // The blocker is seen from its front and gets the factor of [-0.25, 0.25]² at distance 1.
        EXPECT_NEAR(row[static_cast<size_t>(o.blocker)], parallelRectangleFactor(-0.25, 0.25, -0.25, 0.25),
                    kSumTolerance);
    }
}

TEST(CpuReference, OccludedTargetShifted) {
    // The same shifted by (0.1618, -0.0731) so no edge is aligned: the row must equal the snapped target
    // minus the snapped shadow (kSumTolerance), and the error is within the first-order bound of
    // CeilingFromAGenericPoint over the eight edges. Measured N · |error| = 3.4e-4, 1.8e-2, 1.5e-2,
    // 9.5e-3 (N = 32 .. 256) against C = 1.2571: the target's and the shadow's snapping errors partly
    // cancel (their x edges, and their y edges, sit at the same fraction of a pixel).
    const Vec3 shift{0.1618, -0.0731, 0.0};
    Occluded o(shift);
    const Scene scene = o.scene.build();
    const double exact = o.visibleExact();
    const double tx0 = (-1 + shift.x) / 2, tx1 = (1 + shift.x) / 2, ty0 = (-1 + shift.y) / 2, ty1 = (1 + shift.y) / 2;
    const double sx0 = (-0.5 + shift.x) / 2, sx1 = (0.5 + shift.x) / 2, sy0 = (-0.5 + shift.y) / 2,
                 sy1 = (0.5 + shift.y) / 2;
    const double c = edgeSensitivity(tx0, tx1, ty0, ty1) + edgeSensitivity(sx0, sx1, sy0, sy1);
    std::printf("occluded shifted: bound constant C = %.4f\n", c);
    for (int n : {32, 64, 128, 256}) {
        const double f = itemBufferRow(scene, Vec3(0.0), kUp, ItemBufferLayout::hemicube(n),
                                       DeltaRule::Exact)[static_cast<size_t>(o.target)];
        const double snapped =
            snappedRectangleFactor(tx0, tx1, ty0, ty1, 1.0, n) - snappedRectangleFactor(sx0, sx1, sy0, sy1, 1.0, n);
        std::printf("occluded shifted N=%3d: error %.4g, N*|error| %.4g\n", n, f - exact, std::abs(f - exact) * n);
        EXPECT_NEAR(f, snapped, kSumTolerance) << n;
        EXPECT_LE(std::abs(f - exact), c / n + 8.0 / (std::numbers::pi * n * n)) << n;
    }
}

TEST(CpuReference, BackFacesOccludeAndCountForNothing) {
    // The blocker turned round: its pixels ((N/4)² of them, aligned) read kBackFace, it gets nothing,
    // and the target's row is the same as with a front-facing blocker (same pixels, same weights).
    for (int n : {32, 64}) {
        Occluded front(Vec3(0.0)), back(Vec3(0.0), true);
        const Scene frontScene = front.scene.build(), backScene = back.scene.build();
        const ItemBufferLayout layout = ItemBufferLayout::hemicube(n);
        const std::vector<uint32_t> ids = renderItemBufferCpu(backScene, Vec3(0.0), kUp, layout);
        EXPECT_EQ(countIds(ids, kBackFace), static_cast<size_t>(n / 4) * static_cast<size_t>(n / 4));
        EXPECT_EQ(countIds(ids, static_cast<uint32_t>(back.blocker)), 0u);
        const std::vector<double> rowBack = itemBufferRow(backScene, Vec3(0.0), kUp, layout, DeltaRule::Exact);
        const std::vector<double> rowFront = itemBufferRow(frontScene, Vec3(0.0), kUp, layout, DeltaRule::Exact);
        EXPECT_EQ(rowBack[static_cast<size_t>(back.blocker)], 0.0);
        EXPECT_EQ(rowBack[static_cast<size_t>(back.target)], rowFront[static_cast<size_t>(front.target)]);
        // A patch seen only from behind: nothing but kBackFace and kNoPatch.
        test::TestScene lone("test:lone-back-face");
        lone.add(quad({-1, -1, 1}, {2, 0, 0}, {0, 2, 0}));  // normal +z, away from the receiver
        const std::vector<uint32_t> loneIds = renderItemBufferCpu(lone.build(), Vec3(0.0), kUp, layout);
        EXPECT_EQ(countIds(loneIds, kBackFace), static_cast<size_t>(n) * static_cast<size_t>(n));  // the top face
        EXPECT_EQ(countIds(loneIds, kNoPatch), loneIds.size() - static_cast<size_t>(n) * static_cast<size_t>(n));
    }
}

TEST(CpuReference, SkippedPatchIsNeverHit) {
    test::TestScene cube = test::unitCube();
    const Scene scene = cube.build();
    const ItemBufferLayout layout = ItemBufferLayout::hemicube(32);
    // Skipping the ceiling opens a hole of exactly the aligned central (N/2)² top pixels.
    const std::vector<uint32_t> ids = renderItemBufferCpu(scene, {0.5, 0.5, 1e-6}, kUp, layout, kCeiling);
    EXPECT_EQ(countIds(ids, kCeiling), 0u);
    EXPECT_EQ(countIds(ids, kNoPatch), 16u * 16u);
    // A receiver lying on its own patch does not hit it even unskipped (hits need distance > 0).
    const std::vector<uint32_t> onFloor = renderItemBufferCpu(scene, {0.5, 0.5, 0.0}, kUp, layout);
    EXPECT_EQ(countIds(onFloor, kFloor), 0u);
    EXPECT_EQ(countIds(onFloor, kNoPatch), 0u);
}

TEST(CpuReference, ConcavePatch) {
    // An L-shaped patch at z = 1.5 facing down, at no special alignment: the even-odd test must give
    // the union of its two rectangles snapped to pixel boundaries, and the error the first-order bound.
    const double z = 1.5, x0 = -0.6123, x1 = 0.4871, xm = -0.0913, y0 = -0.5377, ym = 0.1291, y1 = 0.5719;
    const std::vector<Vec3> fromAbove = {{x0, y0, z}, {x1, y0, z}, {x1, ym, z}, {xm, ym, z}, {xm, y1, z}, {x0, y1, z}};
    test::TestScene ts("test:concave-l");
    const int l = ts.add({fromAbove.rbegin(), fromAbove.rend()});  // counter-clockwise seen from below
    const Scene scene = ts.build();
    const double exact = exactFactor(Vec3(0.0), kUp, ts.polygon(l));
    const double c = edgeSensitivity(x0 / z, x1 / z, y0 / z, ym / z) + edgeSensitivity(x0 / z, xm / z, ym / z, y1 / z);
    for (int n : {32, 64, 128, 256}) {
        const double f = itemBufferRow(scene, Vec3(0.0), kUp, ItemBufferLayout::hemicube(n), DeltaRule::Exact)[0];
        const double snapped = snappedRectangleFactor(x0 / z, x1 / z, y0 / z, ym / z, 1.0, n) +
                               snappedRectangleFactor(x0 / z, xm / z, ym / z, y1 / z, 1.0, n);
        std::printf("concave N=%3d: error %.4g, N*|error| %.4f (bound C %.4f)\n", n, f - exact, std::abs(f - exact) * n,
                    c);
        EXPECT_NEAR(f, snapped, kSumTolerance) << n;
        EXPECT_LE(std::abs(f - exact), c / n + 8.0 / (std::numbers::pi * n * n)) << n;
    }
}

TEST(CpuReference, RigidMotionKeepsEveryId) {
    // The shifted occluded scene moved so that the receiver sits at c with normal n, its local axes
    // mapped to n's own tangent frame: every pixel ray is the same ray, so every ID must be the same
    // (no pixel centre lies within rounding of an edge here), and so the row, bit for bit.
    Occluded o(Vec3(0.1618, -0.0731, 0.0));
    const Scene local = o.scene.build();
    const Vec3 c{3.25, -1.5, 0.75};
    const Vec3 n = glm::normalize(Vec3(1.0, -2.0, 0.5));
    Vec3 u, v;
    tangentFrame(n, u, v);
    test::TestScene moved("test:occluded-moved");
    for (const Patch& p : local.patches) {
        std::vector<Vec3> polygon;
        for (const Vec3& q : p.vertices) polygon.push_back(c + q.x * u + q.y * v + q.z * n);
        moved.add(polygon);
    }
    const Scene world = moved.build();
    for (int res : {32, 128}) {
        const ItemBufferLayout layout = ItemBufferLayout::hemicube(res);
        EXPECT_EQ(renderItemBufferCpu(world, c, n, layout), renderItemBufferCpu(local, Vec3(0.0), kUp, layout)) << res;
        EXPECT_EQ(itemBufferRow(world, c, n, layout, DeltaRule::Exact),
                  itemBufferRow(local, Vec3(0.0), kUp, layout, DeltaRule::Exact));
    }
}

}  // namespace
}  // namespace ff
