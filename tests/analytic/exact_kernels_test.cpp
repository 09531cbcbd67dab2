// The exact kernels against the closed-form catalogue (evaluated in binary128, so the oracle is good to
// far better than the tolerance). Every configuration is run as given and again translated by ~1e6.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "analytic/catalogue.h"
#include "analytic/extended.h"
#include "analytic/point_polygon.h"
#include "analytic/polygon_polygon.h"
#include "core/polygon.h"
#include "core/quadrature.h"
#include "support/test_support.h"

namespace ff {
namespace {

using Poly = std::vector<Vec3>;
namespace cat = catalogue;

// Issue 2 requires 1e-10; we measured 1e-16..2e-14 on these cases (binary64 rounding of edge sums),
// so 1e-12 leaves two orders of margin and still catches any formula or branch error.
constexpr double kTolerance = 1e-12;

Poly rect(Vec3 origin, Vec3 u, Vec3 v) { return {origin, origin + u, origin + u + v, origin + v}; }
Poly reversed(Poly p) { return {p.rbegin(), p.rend()}; }
Vec3 unitNormal(const Poly& p) { return glm::normalize(areaVector(p)); }
double area(const Poly& p) { return length(areaVector(p)); }

Poly translated(const Poly& p, const Vec3& t) {
    Poly q;
    for (const Vec3& v : p) q.push_back(v + t);
    return q;
}

// A translation of about 1e6 that keeps the rectangles' coordinates on the binary64 grid used by the
// oracle: the oracle is evaluated on the geometry actually stored (see storedExtent).
const Vec3 kFarOffset{1048576.0, -1048576.0, 2097152.0};

struct PairCase {
    std::string name;
    Poly i, j;
    std::function<double(const Poly&, const Poly&)> oracle;  // F_ij of the stored geometry
};

std::vector<PairCase> pairCases() {
    std::vector<PairCase> cases;
    // C-11: identical opposed squares/rectangles a×b at distance d (i at z=0 facing +z, j at z=d).
    auto opposed = [&](const std::string& name, double a, double b, double d) {
        Poly i = rect({0, 0, 0}, {a, 0, 0}, {0, b, 0});
        Poly j = reversed(rect({0, 0, d}, {a, 0, 0}, {0, b, 0}));
        cases.push_back({name, i, j, [](const Poly& pi, const Poly& pj) {
                             const double a2 = pi[1].x - pi[0].x, b2 = pi[3].y - pi[0].y;
                             return cat::parallelAlignedRectangles(a2, b2, pj[0].z - pi[0].z);
                         }});
    };
    for (double d : {1e-6, 1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 100.0, 1000.0})
        opposed("parallel_squares_d" + std::to_string(d), 1.0, 1.0, d);
    opposed("parallel_aspect_1e4", 1e4, 1.0, 1.0);
    opposed("parallel_aspect_1e3_close", 1e3, 1.0, 0.1);
    opposed("parallel_thin_1e-4", 1.0, 1e-4, 0.5);
    // C-13: parallel rectangles offset in their planes.
    auto offset = [&](const std::string& name, double x1, double x2, double y1, double y2, double xi1, double xi2,
                      double eta1, double eta2, double c) {
        Poly i = rect({x1, y1, 0}, {x2 - x1, 0, 0}, {0, y2 - y1, 0});
        Poly j = reversed(rect({xi1, eta1, c}, {xi2 - xi1, 0, 0}, {0, eta2 - eta1, 0}));
        cases.push_back({name, i, j, [](const Poly& pi, const Poly& pj) {
                             // pj is reversed: pj[0] = corner (xi1, eta2), pj[3] = (xi1+..).
                             double xs[2] = {pi[0].x, pi[1].x}, ys[2] = {pi[0].y, pi[3].y};
                             double minX = 1e300, maxX = -1e300, minY = 1e300, maxY = -1e300;
                             for (const Vec3& v : pj) {
                                 minX = std::min(minX, v.x), maxX = std::max(maxX, v.x);
                                 minY = std::min(minY, v.y), maxY = std::max(maxY, v.y);
                             }
                             const double o = pi[0].x, oy = pi[0].y, oz = pi[0].z;
                             return cat::parallelRectangles(0, xs[1] - o, 0, ys[1] - oy, minX - o, maxX - o,
                                                            minY - oy, maxY - oy, pj[0].z - oz);
                         }});
    };
    offset("parallel_offset_half", 0, 1, 0, 1, 0.5, 1.5, 0.25, 1.25, 1.0);
    offset("parallel_offset_disjoint", 0, 1, 0, 2, 3, 4, -1, 0.5, 0.75);
    offset("parallel_offset_close", 0, 2, 0, 1, 1, 3, 0.5, 1.5, 1e-3);
    // Perpendicular: i in z=0 (x along the common line, y >= 0), normal +z; j in y=0 (z >= 0), normal +y.
    auto perpendicular = [&](const std::string& name, double x1, double x2, double y1, double y2, double xi1,
                             double xi2, double eta1, double eta2) {
        Poly i = rect({x1, y1, 0}, {x2 - x1, 0, 0}, {0, y2 - y1, 0});
        Poly j = rect({xi1, 0, eta1}, {0, 0, eta2 - eta1}, {xi2 - xi1, 0, 0});
        cases.push_back({name, i, j, [](const Poly& pi, const Poly& pj) {
                             const double ox = pi[0].x, oy = pj[0].y, oz = pi[0].z;
                             return cat::perpendicularRectangles(pi[0].x - ox, pi[1].x - ox, pi[0].y - oy,
                                                                 pi[3].y - oy, pj[0].x - ox, pj[3].x - ox,
                                                                 pj[0].z - oz, pj[1].z - oz);
                         }});
    };
    perpendicular("perpendicular_shared_1x1", 0, 1, 0, 1, 0, 1, 0, 1);
    perpendicular("perpendicular_shared_w0.1_h10", 0, 1, 0, 0.1, 0, 1, 0, 10);
    perpendicular("perpendicular_shared_w10_h0.1", 0, 1, 0, 10, 0, 1, 0, 0.1);
    perpendicular("perpendicular_shared_long_edge_1e4", 0, 1e4, 0, 1, 0, 1e4, 0, 1);
    perpendicular("perpendicular_shared_short_edge_1e-4", 0, 1e-4, 0, 1, 0, 1e-4, 0, 1);
    for (double gap : {1e-8, 1e-3, 0.1, 1.0})
        perpendicular("perpendicular_gap_" + std::to_string(gap), 0, 1, gap, 1 + gap, 0, 1, 0, 1);
    perpendicular("perpendicular_wall_gap_1e-6", 0, 1, 0, 1, 0, 1, 1e-6, 1);
    perpendicular("perpendicular_shifted_half_edge", 0, 1, 0, 1, 0.5, 1.5, 0, 1);
    perpendicular("perpendicular_disjoint_along_edge", 0, 1, 0, 1, 1, 2, 0, 1);
    // Partly behind the receiver's plane: the wall reaches below the floor; only z >= 0 counts.
    {
        Poly i = rect({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
        Poly j = rect({0, 0, -0.5}, {0, 0, 1.5}, {1, 0, 0});
        cases.push_back({"wall_partly_behind_floor", i, j, [](const Poly& pi, const Poly& pj) {
                             const double ox = pi[0].x, oz = pi[0].z;
                             return cat::perpendicularRectangles(0, pi[1].x - ox, 0, pi[3].y - pi[0].y, 0,
                                                                 pj[3].x - ox, 0, pj[1].z - oz);
                         }});
    }
    // The floor reaches behind the wall's plane (y < 0): that part sees the wall's back.
    {
        Poly i = rect({0, -1, 0}, {1, 0, 0}, {0, 2, 0});
        Poly j = rect({0, 0, 0}, {0, 0, 1}, {1, 0, 0});
        cases.push_back({"floor_partly_behind_wall", i, j, [](const Poly& pi, const Poly& pj) {
                             const double w = pi[1].x - pi[0].x, front = pi[3].y - pj[0].y,
                                          total = pi[3].y - pi[0].y;
                             return front / total *
                                    cat::perpendicularRectangles(0, w, 0, front, 0, w, 0, pj[1].z - pj[0].z);
                         }});
    }
    return cases;
}

void PrintTo(const PairCase& c, std::ostream* os) { *os << c.name; }

class ExactPair : public ::testing::TestWithParam<std::tuple<PairCase, bool>> {};

TEST_P(ExactPair, MatchesClosedForm) {
    const auto& [c, far] = GetParam();
    const Poly i = far ? translated(c.i, kFarOffset) : c.i;
    const Poly j = far ? translated(c.j, kFarOffset) : c.j;
    const double expected = c.oracle(i, j);
    const double g = exactAreaFormFactor(i, unitNormal(i), j, unitNormal(j));
    const double fij = g / area(i);
    EXPECT_LE(test::relativeError(fij, expected), kTolerance) << "F=" << fij << " expected " << expected;
}

std::string pairName(const ::testing::TestParamInfo<std::tuple<PairCase, bool>>& info) {
    std::string n = std::get<0>(info.param).name + (std::get<1>(info.param) ? "_at_1e6" : "");
    for (char& ch : n) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    return n;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, ExactPair, ::testing::Combine(::testing::ValuesIn(pairCases()), ::testing::Bool()),
                         pairName);

// Regular n-gons (circumradius r) at z = 0 facing +z and z = h facing -z.
Poly ngon(int n, double r, double z, bool up) {
    Poly p;
    for (int k = 0; k < n; ++k) {
        const double t = 2.0 * std::numbers::pi * k / n;
        p.push_back({r * std::cos(t), r * std::sin(t), z});
    }
    return up ? p : reversed(p);
}

// The n-gon is not a disk: F(n) = F_disk + c2/n² + c4/n⁴ + ... Two Richardson steps over n, 2n, 4n
// remove c2 and c4; what is left is O(n⁻⁶) and the rounding of the exact values.
TEST(ExactPolygons, CoaxialPolygonsExtrapolateToDiskFormula) {
    for (auto [r1, r2, h] : {std::tuple{1.0, 1.0, 1.0}, std::tuple{0.5, 2.0, 0.7}}) {
        double f[3];
        int k = 0;
        for (int n : {64, 128, 256}) {
            const Poly a = ngon(n, r1, 0, true), b = ngon(n, r2, h, false);
            f[k++] = exactAreaFormFactor(a, unitNormal(a), b, unitNormal(b)) / area(a);
        }
        const double g1 = (4 * f[1] - f[0]) / 3, g2 = (4 * f[2] - f[1]) / 3;
        const double extrapolated = (16 * g2 - g1) / 15;
        const double disk = cat::coaxialDisks(r1, r2, h);
        // The 256-gon itself differs from the disk by ~5e-5 relative: it is not the disk.
        EXPECT_GT(test::relativeError(f[2], disk), 1e-6);
        // After extrapolation the residual is O(64^-6 c6) ~ 1e-11 (measured 2e-12 and 4e-13).
        EXPECT_LE(test::relativeError(extrapolated, disk), 1e-10) << "r1=" << r1 << " r2=" << r2 << " h=" << h;
    }
}

// ---- point to polygon ----------------------------------------------------------------------------

// The receiver has normal +z. Oracles read their parameters from the geometry as stored, relative to
// the receiver (differences of nearby binary64 values are exact), so a translated copy is checked
// against the closed form of exactly the geometry it holds.
enum class PointOracle { ParallelRectangle, PerpendicularRectangle };

struct PointCase {
    std::string name;
    Vec3 p;
    Poly poly;
    PointOracle oracle;
};

double pointOracle(const PointCase& c, const Vec3& p, const Poly& poly) {
    Vec3 lo{1e300}, hi{-1e300};
    for (const Vec3& v : poly) {
        lo = glm::min(lo, v - p);
        hi = glm::max(hi, v - p);
    }
    if (c.oracle == PointOracle::ParallelRectangle) return cat::pointToParallelRectangle(lo.x, hi.x, lo.y, hi.y, lo.z);
    return cat::pointToPerpendicularRectangle(lo.x, hi.x, std::max(lo.z, 0.0), hi.z, lo.y);
}

std::vector<PointCase> pointCases() {
    std::vector<PointCase> c;
    // B-3: corner of a 1×2 rectangle at height h on the normal, facing down (-z).
    for (double h : {1e-6, 1e-3, 1.0, 1e3, 1e6})
        c.push_back({"corner_h" + std::to_string(h), {0, 0, 0}, reversed(rect({0, 0, h}, {1, 0, 0}, {0, 2, 0})),
                     PointOracle::ParallelRectangle});
    c.push_back({"offset_rectangle", {0, 0, 0}, reversed(rect({-0.5, 0.25, 0.75}, {2, 0, 0}, {0, 1, 0})),
                 PointOracle::ParallelRectangle});
    c.push_back({"tiny_far", {0, 0, 0}, reversed(rect({5, -1e-3, 5}, {1e-3, 0, 0}, {0, 2e-3, 0})),
                 PointOracle::ParallelRectangle});
    c.push_back({"huge_close", {0, 0, 0}, reversed(rect({-1e6, -2e6, 1e-3}, {3e6, 0, 0}, {0, 3e6, 0})),
                 PointOracle::ParallelRectangle});
    // A rectangle in the plane y = c facing -y, spanning x and z.
    c.push_back({"perpendicular_corner", {0, 0, 0}, rect({0, 1, 0}, {1, 0, 0}, {0, 0, 2}),
                 PointOracle::PerpendicularRectangle});
    // Partly below the tangent plane: z in [-1, 1]; only z >= 0 is seen.
    c.push_back({"perpendicular_half_below", {0, 0, 0}, rect({-1, 0.5, -1}, {2, 0, 0}, {0, 0, 2}),
                 PointOracle::PerpendicularRectangle});
    // Grazing: a tall thin wall far away along the tangent plane.
    c.push_back({"perpendicular_grazing", {0, 0, 0}, rect({-1, 100, 0}, {2, 0, 0}, {0, 0, 1e-3}),
                 PointOracle::PerpendicularRectangle});
    // The receiver lies on the line of the wall's bottom edge, outside the wall.
    c.push_back({"point_on_wall_base_line", {0.5, 0, 0}, rect({1, 0.25, 0}, {1, 0, 0}, {0, 0, 1}),
                 PointOracle::PerpendicularRectangle});
    return c;
}

void PrintTo(const PointCase& c, std::ostream* os) { *os << c.name; }

class ExactPoint : public ::testing::TestWithParam<std::tuple<PointCase, bool>> {};

TEST_P(ExactPoint, MatchesClosedForm) {
    const auto& [c, far] = GetParam();
    const Vec3 t = far ? Vec3{1048576.0, 1048576.0, -1048576.0} : Vec3{0.0};
    const Poly poly = translated(c.poly, t);
    const Vec3 p = c.p + t;
    const double expected = pointOracle(c, p, poly);
    const double f = pointToPolygonFormFactor(p, {0, 0, 1}, poly, unitNormal(poly));
    EXPECT_LE(test::relativeError(f, expected), kTolerance) << "F=" << f << " expected " << expected;
}

std::string pointName(const ::testing::TestParamInfo<std::tuple<PointCase, bool>>& info) {
    std::string n = std::get<0>(info.param).name + (std::get<1>(info.param) ? "_at_1e6" : "");
    for (char& ch : n) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    return n;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, ExactPoint, ::testing::Combine(::testing::ValuesIn(pointCases()), ::testing::Bool()),
                         pointName);

// Regular 256-gon on its axis: the polygon's own exact value, and the disk's r²/(r²+h²) only in the limit.
// xp::angle, the contour sums' atan2 for y >= 0, against atan2q rounded to double: within 2 ulp over
// twenty decades of |y| and |x| both ways, near the axes, the diagonals (where the reduction switches
// and k / 8 splits) and its edge cases. Measured: 1.0 ulp at most; glibc's atan2 is within 1 ulp, so
// 2 catches any wrong coefficient, table entry or branch (each of those errs by 1e3 ulp or more).
TEST(ExactPoint, AngleIsAtan2WithinTwoUlp) {
    auto ulpError = [](double y, double x) {
        const double got = xp::angle(y, x);
        const double want = double(atan2q(xp::quad(y), xp::quad(x)));
        const double ulp = std::nextafter(std::abs(want), 10.0) - std::abs(want);
        return std::abs(got - want) / ulp;
    };
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), decade(-10.0, 10.0);
    double worst = 0.0;
    for (int k = 0; k < 200000; ++k) {
        const double y = std::abs(unit(random)) * std::pow(10.0, decade(random));
        double x = unit(random) * std::pow(10.0, decade(random));
        if (k % 5 == 1) x = y * (1.0 + 1e-9 * unit(random));   // the diagonal
        if (k % 5 == 2) x = -y * (1.0 + 1e-9 * unit(random));  // the other diagonal
        if (k % 5 == 3) x = y * (8.0 / (1.0 + 2.0 * (k % 8)) + 1e-12 * unit(random));  // r near a midpoint (2j+1)/16
        worst = std::max(worst, ulpError(y, x));
    }
    EXPECT_LE(worst, 2.0);
    for (const auto& [y, x] : std::vector<std::pair<double, double>>{
             {1.0, 0.0}, {1.0, 1e-300}, {1e-300, 1.0}, {1e-300, -1.0}, {1.0, -1e-300}, {1.0, 1.0}, {1.0, -1.0},
             {1e300, 1e-300}, {5e-324, 1.0}, {1.0, 8.0}, {3.0, 8.0}})
        EXPECT_LE(ulpError(y, x), 2.0) << y << ", " << x;
    EXPECT_EQ(xp::angle(0.0, 2.0), 0.0);
    EXPECT_NEAR(xp::angle(0.0, -2.0), std::numbers::pi, 1e-16);
    EXPECT_TRUE(std::isnan(xp::angle(std::nan(""), 1.0)));
}

// PointFactorTarget (the target's tolerance and sphere kept for many points) gives
// pointToPolygonFormFactor's value bit for bit: points above, below, beside and on a tilted quad and
// a triangle, with the quad clipped by the receiver's plane, on its edge and far away.
TEST(ExactPoint, TargetIsThePointFactorBitForBit) {
    const Poly quad = {{0, 0, 1}, {2, 0, 1.5}, {2, 1, 1.5}, {0, 1, 1}};
    const Poly tri = {{0, 0, -0.5}, {1, 0, 0.5}, {0, 1, 0.5}};
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (const Poly& poly : {quad, tri}) {
        const Vec3 n = unitNormal(poly);
        const PointFactorTarget target(poly, n);
        std::vector<std::pair<Vec3, Vec3>> cases;
        for (int k = 0; k < 400; ++k)
            cases.push_back({{u(random), u(random), u(random)}, glm::normalize(Vec3{u(random), u(random), u(random)})});
        cases.push_back({poly[0], Vec3{0, 0, 1}});                                 // at a vertex
        cases.push_back({0.5 * (poly[0] + poly[1]), Vec3{0, 1, 0}});               // on an edge
        cases.push_back({Vec3{1e4, 2e4, -3e4}, glm::normalize(Vec3{-1, -2, 3})});  // far: quadrature
        int nonzero = 0;
        for (const auto& [x, nx] : cases) {
            const double want = pointToPolygonFormFactor(x, nx, poly, n);
            EXPECT_EQ(target(x, nx), want) << x.x << " " << x.y << " " << x.z;
            nonzero += want > 0.0;
        }
        EXPECT_GT(nonzero, 50);  // the cases reach the contour sum, not only the early returns
    }
}

TEST(ExactPoint, RegularPolygonOnAxis) {
    for (double h : {0.01, 1.0, 100.0}) {
        const Poly poly = ngon(256, 1.0, h, false);
        const double f = pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, poly, unitNormal(poly));
        EXPECT_LE(test::relativeError(f, cat::pointToRegularPolygonOnAxis(256, 1.0, h)), kTolerance) << "h=" << h;
        // Away from the polygon the area deficit (1e-4) shows; at h = 0.01 the point sees almost the whole
        // hemisphere either way (measured 1e-8).
        if (h >= 1.0) {
            EXPECT_GT(test::relativeError(f, cat::pointToCoaxialDisk(1.0, h)), 1e-5) << "h=" << h;
        }
    }
}

// A rectangle cut into four pieces (what shadows might leave of it, here all of it): one contour sum over
// the pieces equals the closed form of the whole (the shared edges cancel; kTolerance as above), from a
// point over it, beside it, and at the foot of a wall it stands on (a vertex on the tangent plane).
// Where the point lies on or behind the pieces' plane, or a vertex below its tangent plane, the sum is
// refused (false) and the caller goes piece by piece.
TEST(ExactPoint, ContourSumOverPiecesIsTheWhole) {
    const Vec3 o{0, 0, 1}, u{2, 0, 0}, v{0, 1, 0};  // the rectangle [0, 2] x [0, 1] at z = 1, facing -z
    const Poly whole = reversed(rect(o, u, v));
    const Vec3 nq = unitNormal(whole);
    ASSERT_LT(nq.z, 0.0);
    const Vec3 m{1, 0.5, 1}, a{1, 0, 1}, b{2, 0.5, 1}, c{1, 1, 1}, d{0, 0.5, 1};
    std::vector<Vec3> pieces;
    std::vector<uint32_t> start{0};
    for (const Poly& p : {Poly{o, d, m, a}, Poly{a, m, b, o + u}, Poly{m, c, o + u + v, b}, Poly{d, o + v, c, m}}) {
        pieces.insert(pieces.end(), p.begin(), p.end());  // clockwise about +z: facing -z, as the whole
        start.push_back(uint32_t(pieces.size()));
    }
    for (const auto& [point, normal] : std::vector<std::pair<Vec3, Vec3>>{
             {{0.7, 0.3, 0.0}, {0, 0, 1}}, {{3.0, -1.0, 0.2}, {0, 0, 1}}, {{1.0, 0.5, 0.0}, {0, 0.6, 0.8}}}) {
        double sum = -1.0;
        ASSERT_TRUE(lambertContourSum(point, normal, pieces, start, nq, sum));
        EXPECT_LE(test::relativeError(sum, pointToPolygonFormFactor(point, normal, whole, nq)), kTolerance);
    }
    // A wall x = 0 standing on the floor z = 0, facing +x; the point on the floor in front of it.
    const Poly wall = rect({0, 0, 0}, {0, 1, 0}, {0, 0, 1});
    const std::vector<uint32_t> one{0, 4};
    double foot = -1.0;
    ASSERT_TRUE(lambertContourSum({0.5, 0.5, 0.0}, {0, 0, 1}, wall, one, unitNormal(wall), foot));
    EXPECT_LE(test::relativeError(foot, pointToPolygonFormFactor({0.5, 0.5, 0.0}, {0, 0, 1}, wall, unitNormal(wall))),
              kTolerance);
    double refused = 0.0;
    EXPECT_FALSE(lambertContourSum({0.5, 0.5, 1.0}, {0, 0, 1}, pieces, start, nq, refused));   // on the plane
    EXPECT_FALSE(lambertContourSum({0.5, 0.5, 2.0}, {0, 0, -1}, pieces, start, nq, refused));  // behind it
    EXPECT_FALSE(lambertContourSum({0.5, 0.5, 0.5}, {1, 0, 0}, pieces, start, nq, refused));   // partly below
}

// The whole less some of its pieces (what shadows hid) is the contour sum over the others; refused
// where most of the whole is taken away (the difference would lose its digits) and where a vertex is
// out of place, as lambertContourSum.
TEST(ExactPoint, ContourDifferenceIsWhatThePiecesLeave) {
    const Vec3 o{0, 0, 1}, u{2, 0, 0}, v{0, 1, 0};  // as above: [0, 2] x [0, 1] at z = 1, facing -z
    const Poly whole = reversed(rect(o, u, v));
    const Vec3 nq = unitNormal(whole);
    const Vec3 m{1, 0.5, 1}, a{1, 0, 1}, b{2, 0.5, 1}, c{1, 1, 1}, d{0, 0.5, 1};
    const std::vector<Poly> quarter{Poly{o, d, m, a}, Poly{a, m, b, o + u}, Poly{m, c, o + u + v, b}, Poly{d, o + v, c, m}};
    auto pool = [&](std::initializer_list<size_t> which, std::vector<Vec3>& vertices, std::vector<uint32_t>& start) {
        vertices.clear();
        start.assign(1, 0);
        for (size_t k : which) {
            vertices.insert(vertices.end(), quarter[k].begin(), quarter[k].end());
            start.push_back(uint32_t(vertices.size()));
        }
    };
    std::vector<Vec3> hidden, left;
    std::vector<uint32_t> hiddenStart, leftStart;
    pool({1}, hidden, hiddenStart);
    pool({0, 2, 3}, left, leftStart);
    for (const auto& [point, normal] : std::vector<std::pair<Vec3, Vec3>>{
             {{0.7, 0.3, 0.0}, {0, 0, 1}}, {{3.0, -1.0, 0.2}, {0, 0, 1}}, {{1.0, 0.5, 0.0}, {0, 0.6, 0.8}}}) {
        double difference = -1.0, sum = -1.0;
        ASSERT_TRUE(lambertContourDifference(point, normal, whole, hidden, hiddenStart, nq, difference));
        ASSERT_TRUE(lambertContourSum(point, normal, left, leftStart, nq, sum));
        EXPECT_LE(test::relativeError(difference, sum), kTolerance);
    }
    // All four pieces taken away: nothing left, and no digits to say so with.
    std::vector<Vec3> all;
    std::vector<uint32_t> allStart;
    pool({0, 1, 2, 3}, all, allStart);
    double refused = 0.0;
    EXPECT_FALSE(lambertContourDifference({0.7, 0.3, 0.0}, {0, 0, 1}, whole, all, allStart, nq, refused));
    EXPECT_FALSE(lambertContourDifference({0.5, 0.5, 2.0}, {0, 0, -1}, whole, hidden, hiddenStart, nq, refused));
}

// kernelQuadrature sums in four lanes (and in vector instructions where the CPU has them): against the
// plain double sum of every term, for sample counts that fill no, some and several groups of four, with
// terms it must leave out: a coincident pair of nodes (r = 0) and nodes behind either plane.
TEST(KernelQuadrature, IsThePlainSumOfItsTerms) {
    const Vec3 ni{0, 0, 1}, nj{0.3, -0.2, -1.0};
    const Vec3 njUnit = nj / length(nj);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (size_t ci : {1u, 3u, 4u, 9u}) {
        for (size_t cj : {1u, 2u, 5u, 8u, 25u, 37u}) {
            std::vector<AreaSample> si, sj;
            for (size_t k = 0; k < ci; ++k) si.push_back({{u(rng), u(rng), 0.0}, 0.1 + 0.05 * u(rng)});
            for (size_t k = 0; k < cj; ++k) sj.push_back({{u(rng), u(rng), 1.0 + 0.5 * u(rng)}, 0.1 + 0.05 * u(rng)});
            sj[0].point = si[0].point;                             // coincident: no term
            if (cj > 1) sj[1].point.z = -0.5;                      // behind i's plane: no term
            if (cj > 2) sj[2].point = si[0].point + 2.0 * njUnit;  // behind j's plane as seen from si[0]
            double plain = 0.0;
            for (const AreaSample& a : si)
                for (const AreaSample& b : sj) {
                    const Vec3 r = b.point - a.point;
                    const double r2 = dot(r, r), c1 = dot(ni, r), c2 = -dot(njUnit, r);
                    if (r2 > 0.0 && c1 > 0.0 && c2 > 0.0) plain += a.weight * b.weight * c1 * c2 / (r2 * r2);
                }
            plain *= std::numbers::inv_pi;
            const double lanes = kernelQuadrature(si, ni, sj, njUnit);
            // Sums of at most 333 positive terms in another order agree within ~333 ulp (7e-14) relative;
            // 1e-13 allows that and fails for any wrongly dropped or kept term above 1e-13 of the sum
            // (the masked ones would be inf, NaN or negative).
            EXPECT_NEAR(lanes, plain, 1e-13 * plain) << ci << " x " << cj;
            EXPECT_TRUE(std::isfinite(lanes));
        }
    }
}

// Both vector paths of kernelQuadrature give the same bits (their lanes' sums are the same in the same
// order; an FMA or a reordering in one of them breaks it).
TEST(KernelQuadrature, TwoAndFourLanesAgreeBitForBit) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Vec3 ni{0, 0, 1}, nj = normalize(Vec3{0.2, 0.1, -1.0});
    bool four = true;
    for (size_t ci = 1; ci <= 9 && four; ++ci)
        for (size_t cj = 1; cj <= 40; ++cj) {
            std::vector<AreaSample> si, sj;
            for (size_t k = 0; k < ci; ++k) si.push_back({{u(rng), u(rng), 0.0}, 0.1 + 0.05 * u(rng)});
            for (size_t k = 0; k < cj; ++k) sj.push_back({{u(rng), u(rng), 0.8 + u(rng)}, 0.1 + 0.05 * u(rng)});
            const double two = detail::kernelQuadratureTwoLanes(si, ni, sj, nj);
            double lanes = 0.0;
            four = detail::kernelQuadratureFourLanes(si, ni, sj, nj, lanes);
            if (!four) break;
            EXPECT_EQ(std::bit_cast<uint64_t>(two), std::bit_cast<uint64_t>(lanes)) << ci << " x " << cj;
            EXPECT_EQ(std::bit_cast<uint64_t>(kernelQuadrature(si, ni, sj, nj)), std::bit_cast<uint64_t>(two));
        }
    if (!four) GTEST_SKIP() << "this CPU has no AVX2: only the two-lane path runs here";
}

// The contour sum four edges at a time gives the scalar sum's bits, value and sum of |terms|, on
// polygons of 3 to 11 vertices (whole, partial and several groups of four edges), convex or not, from
// points in front, on an edge's line (a zero term), far off, at coordinates of 1e7 and at scales of
// 1e-60 and 1e60; and from a NaN point, where every edge's term is left out (no |a × b| > 0), both
// give the same empty sum.
TEST(ExactPoint, ContourSumFourLanesIsTheScalarSumBitForBit) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    size_t checked = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const size_t n = 3 + size_t(trial % 9);
        const double scale = trial % 7 == 0 ? 1e-60 : trial % 7 == 1 ? 1e6 : trial % 7 == 2 ? 1e60 : 1.0;
        const Vec3 offset = trial % 7 == 1 ? Vec3{3e7, -2e7, 1e7} : Vec3{0.0};
        Poly polygon;
        for (size_t k = 0; k < n; ++k) {
            const double a = 2.0 * std::numbers::pi * (double(k) + 0.3 * u(rng)) / double(n);
            const double r = trial % 2 ? 1.0 : 0.4 + 0.6 * u(rng);  // odd trials convex, even ones star-shaped
            polygon.push_back(offset + scale * Vec3{r * std::cos(a), r * std::sin(a), 0.0});
        }
        Vec3 point = offset + scale * Vec3{0.6 * (u(rng) - 0.5), 0.6 * (u(rng) - 0.5), 0.05 + 3.0 * u(rng)};
        if (trial % 5 == 0) point = polygon[0] + 2.0 * (polygon[1] - polygon[0]);  // on edge 0's line
        if (trial % 11 == 0) point = offset + scale * Vec3{40.0, -30.0, 0.5};
        const Vec3 normal = normalize(Vec3{u(rng) - 0.5, u(rng) - 0.5, -1.0});
        std::array<double, 2> lanes{};
        if (!detail::lambertContourFourLanes(point, normal, polygon, lanes))
            GTEST_SKIP() << "this CPU has no AVX2: only the scalar path runs here";
        const std::array<double, 2> scalar = detail::lambertContourScalar(point, normal, polygon);
        EXPECT_EQ(std::bit_cast<uint64_t>(scalar[0]), std::bit_cast<uint64_t>(lanes[0])) << "trial " << trial;
        EXPECT_EQ(std::bit_cast<uint64_t>(scalar[1]), std::bit_cast<uint64_t>(lanes[1])) << "trial " << trial;
        ++checked;
    }
    EXPECT_EQ(checked, 400u);
    const Poly square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    std::array<double, 2> lanes{};
    ASSERT_TRUE(detail::lambertContourFourLanes({0.5, std::nan(""), 1.0}, {0, 0, -1}, square, lanes));
    const std::array<double, 2> scalar = detail::lambertContourScalar({0.5, std::nan(""), 1.0}, {0, 0, -1}, square);
    EXPECT_EQ(std::bit_cast<uint64_t>(scalar[0]), std::bit_cast<uint64_t>(lanes[0]));
    EXPECT_EQ(std::bit_cast<uint64_t>(scalar[1]), std::bit_cast<uint64_t>(lanes[1]));
}

}  // namespace
}  // namespace ff
