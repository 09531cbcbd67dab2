// Receiving points that lie on another polygon (on its edge, at its corner, inside it): the exact point
// kernel returns the limit from the polygon's front side along the receiver's tangent plane
// (point_polygon.h), checked here against closed forms derived for each case and against the kernel's
// own values just off the polygon.
//
// Derivation of the closed forms. Near a point p on an edge of P, P looks like a half-plane bounded by
// that edge, so the limit does not depend on P's size. In the plane perpendicular to the edge (2-D), a
// point sees an infinite strip of directions from angle β1 to β2 (from its normal) with F = (sin β2 −
// sin β1)/2. On the common edge of a hinge of included angle φ, approached from inside the base, the
// flap spans from the horizon on the far side (β = −90°) to its own direction (β = 90° − φ):
// F = (1 + cos φ)/2, which is 1/2 for a perpendicular wall. At a corner of P (a right angle) only half
// of the half-plane is there: half the value. Inside P, with the receiver's normal at angle α to P's,
// P is locally a whole plane and F = (1 − cos α)/2 (0 lying on it, 1/2 across it, 1 facing into it).
// Limits of the catalogue's formulas (Howell B-3/1.7) as the distance to the wall goes to 0 agree.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analytic/catalogue.h"
#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "core/polygon.h"

namespace ff {
namespace {

using Poly = std::vector<Vec3>;

double flapFactor(const Scene& s, const Vec3& at, const Vec3& normal = {0, 0, 1}) {
    const Patch& flap = s.patches[1];
    return pointToPolygonFormFactor(at - s.origin, normal, flap.vertices, flap.normal);
}

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// The contour sum at the limit: within a few roundings of the closed form.
constexpr double kLimitTolerance = 1e-14;

TEST(OnPolygon, FootOfAPerpendicularWallSeesHalfTheHemisphere) {
    const Scene s = makeBuiltinScene("builtin:perpendicular-squares");  // wall y = 0, facing +y
    EXPECT_NEAR(flapFactor(s, {0.5, 0, 0}), 0.5, kLimitTolerance);
    EXPECT_NEAR(flapFactor(s, {0.1, 0, 0}), 0.5, kLimitTolerance);
    EXPECT_NEAR(flapFactor(s, {0, 0, 0}), 0.25, kLimitTolerance);  // the wall's corner
    EXPECT_NEAR(flapFactor(s, {1, 0, 0}), 0.25, kLimitTolerance);
    // The catalogue's differential area to a perpendicular rectangle, c above the foot: c → 0.
    // (Its F falls linearly from the limit, by ~0.8 c for the unit wall: 1e-9 leaves ~1e-9.)
    EXPECT_NEAR(catalogue::pointToPerpendicularRectangle(-0.5, 0.5, 0.0, 1.0, 1e-9), 0.5, 1e-8);
    EXPECT_NEAR(catalogue::pointToPerpendicularRectangleCorner(1.0, 1.0, 1e-9), 0.25, 1e-8);
}

TEST(OnPolygon, CommonEdgeOfAHingeIsOnePlusCosPhiOverTwo) {
    for (double phi : {5.0, 30.0, 60.0, 90.0, 120.0, 150.0, 175.0}) {
        const Scene s = makeBuiltinScene("builtin:hinge?angle=" + std::to_string(phi));
        const double expected = 0.5 * (1.0 + std::cos(radians(phi)));
        // The builtin's angle is rounded to 6 digits by to_string, and the hinge's direction to double.
        EXPECT_NEAR(flapFactor(s, {0.5, 0, 0}), expected, 1e-12) << phi;
        EXPECT_NEAR(flapFactor(s, {0.0, 0, 0}), 0.5 * expected, 1e-12) << phi;  // at the corner
    }
}

// The limit is what the kernel tends to off the edge: approaching along the front direction m the
// value converges linearly; points within the tolerance (either side) get the limit itself; beyond it,
// behind the flap, 0.
TEST(OnPolygon, LimitIsContinuousFromTheFrontAndSnapsOnlyWithinTolerance) {
    for (double phi : {60.0, 90.0, 120.0}) {
        const Scene s = makeBuiltinScene("builtin:hinge?angle=" + std::to_string(phi));
        const Patch& flap = s.patches[1];
        const Vec3 n{0, 0, 1};
        Vec3 m = flap.normal - dot(n, flap.normal) * n;
        m /= length(m);
        const double limit = flapFactor(s, {0.5, 0, 0});
        for (double t : {1e-9, 1e-7, 1e-5}) {
            const double f = flapFactor(s, Vec3{0.5, 0, 0} + t * m);
            EXPECT_NEAR(f, limit, 2.0 * t) << phi << " at " << t;  // measured slope ≤ 0.8 per unit length
        }
        // (the point is projected onto the flap's plane first: last-bit differences)
        EXPECT_NEAR(flapFactor(s, Vec3{0.5, 0, 0} + 1e-14 * m), limit, 1e-15) << phi;
        EXPECT_NEAR(flapFactor(s, Vec3{0.5, 0, 0} - 1e-14 * m), limit, 1e-15) << phi;
        EXPECT_EQ(flapFactor(s, Vec3{0.5, 0, 0} - 1e-7 * m), 0.0) << phi;
    }
}

// Coplanar polygons never reach above the tangent plane: 0 on the edge of the receiver's own patch and
// at the corner of a coplanar neighbour, and for a polygon lying in the tangent plane facing down.
TEST(OnPolygon, CoplanarAndTangentPolygonsGiveZero) {
    const Poly square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const Poly down = {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
    const Vec3 up{0, 0, 1};
    EXPECT_EQ(pointToPolygonFormFactor({0.5, 0, 0}, up, square, up), 0.0);
    EXPECT_EQ(pointToPolygonFormFactor({1, 1, 0}, up, square, up), 0.0);
    EXPECT_EQ(pointToPolygonFormFactor({0.5, 0.5, 0}, up, square, up), 0.0);
    EXPECT_EQ(pointToPolygonFormFactor({0.5, 0, 0}, up, down, -up), 0.0);
}

// Inside a polygon, tilted by α from its normal: (1 − cos α)/2, whatever the polygon's size.
TEST(OnPolygon, InsideAPolygonIsOneMinusCosAlphaOverTwo) {
    const Poly wall = {{0, -2, -3}, {0, 2, -3}, {0, 2, 1}, {0, -2, 1}};  // x = 0, facing +x
    const Vec3 wallNormal{1, 0, 0};
    for (double alpha : {10.0, 45.0, 90.0, 135.0, 170.0}) {
        const Vec3 n{std::cos(radians(alpha)), std::sin(radians(alpha)), 0.0};
        const double f = pointToPolygonFormFactor({0, 0.3, -0.2}, n, wall, wallNormal);
        EXPECT_NEAR(f, 0.5 * (1.0 - std::cos(radians(alpha))), kLimitTolerance) << alpha;
    }
}

// A wall through the receiver's plane (partly behind it): from the line where it crosses the plane, the
// part above is seen as from its foot (1/2); from beside it, the kernel's own clipping gives what the
// part above alone gives.
TEST(OnPolygon, WallCrossingTheTangentPlane) {
    const Poly wall = {{0, 0, -0.5}, {0, 0, 0.5}, {1, 0, 0.5}, {1, 0, -0.5}};  // y = 0, facing +y
    const Poly upper = {{0, 0, 0}, {0, 0, 0.5}, {1, 0, 0.5}, {1, 0, 0}};
    const Vec3 up{0, 0, 1}, wallNormal{0, 1, 0};
    EXPECT_NEAR(pointToPolygonFormFactor({0.4, 0, 0}, up, wall, wallNormal), 0.5, kLimitTolerance);
    for (const Vec3& p : {Vec3{0.4, 0.3, 0}, Vec3{-0.5, 0.2, 0}, Vec3{0.9, 2.0, 0}}) {
        const double f = pointToPolygonFormFactor(p, up, wall, wallNormal);
        EXPECT_NEAR(f, pointToPolygonFormFactor(p, up, upper, wallNormal), 1e-15) << p.x << ' ' << p.y;
        EXPECT_GT(f, 0.0);
    }
}

}  // namespace
}  // namespace ff
