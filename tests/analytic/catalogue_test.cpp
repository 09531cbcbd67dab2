// Tests for the closed-form catalogue (src/analytic/catalogue.h): published values, 90-digit values
// for the stiff cases, cross-checks between independent formulas, reciprocity and closure, and
// argument validation. Sources of the numbers: research/reference.md section 1 (1.11 spot values),
// research/anchors.md section 3.3 (OpenViewFactor's oracle lists), catalogue_reference_values.py
// (mpmath at 90 digits, next to this file).
#include "analytic/catalogue.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace ff::catalogue {
namespace {

using ff::test::relativeError;

// The OpenViewFactor lists print 15 significant digits (15 decimals for F ≥ 0.1), so their own
// rounding is up to 5e-15 relative; 1e-13 checks every printed digit with margin.
constexpr double kPublishedTolerance = 1e-13;
// Two formulas that must agree exactly, both within ~1 ulp: 1e-13 as the project asks; measured
// agreement is ≤ 3e-16.
constexpr double kCrossCheckTolerance = 1e-13;
constexpr double kReciprocityTolerance = 1e-14;
// Against the 90-digit values: the claim is ~1 ulp (measured ≤ 1.2e-16); 1e-15 leaves a factor 8.
constexpr double kHighPrecisionTolerance = 1e-15;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

::testing::AssertionResult isNear(double actual, double expected, double tolerance) {
    const double error = relativeError(actual, expected);
    if (error <= tolerance) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << std::setprecision(17) << actual << " vs " << expected
                                         << ": relative error " << error << " > " << tolerance;
}

// Agreement with every printed digit: |actual − printed| ≤ half a unit of the last printed place.
::testing::AssertionResult matchesPrinted(double actual, const std::string& printed) {
    const std::size_t point = printed.find('.');
    const int decimals = point == std::string::npos ? 0 : static_cast<int>(printed.size() - point - 1);
    const double halfUnit = 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
    const double value = std::stod(printed);
    if (std::abs(actual - value) <= halfUnit) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << std::setprecision(17) << actual << " does not round to " << printed;
}

// ---- published values --------------------------------------------------------------------------

// reference.md 1.11: the published value (few digits) and the reference script's value (10 digits).
TEST(CatalogueTest, ReproducesReferenceSpotValues) {
    const double c11 = parallelAlignedRectangles(1, 1, 1);
    EXPECT_TRUE(matchesPrinted(c11, "0.1998"));  // engdatabase / Incropera table 13.2
    EXPECT_TRUE(matchesPrinted(c11, "0.1998248957"));
    EXPECT_TRUE(isNear(c11, 0.19982489569838738, kHighPrecisionTolerance));  // reference.md 1.1

    const double ees11 = parallelAlignedRectangles(1, 1.5, 0.5);  // EES f3d_1
    EXPECT_TRUE(matchesPrinted(ees11, "0.4756"));
    EXPECT_TRUE(matchesPrinted(ees11, "0.4755764365"));

    const double ees14 = parallelRectangles(0.1, 0.2, 0.1, 0.2, 0.1, 0.2, 0.1, 0.2, 0.05);  // EES f3d_14
    EXPECT_TRUE(matchesPrinted(ees14, "0.4153"));
    EXPECT_TRUE(matchesPrinted(ees14, "0.4152532836"));

    const double ees41 = coaxialDisks(0.1, 0.2, 0.5);  // EES F3D_3
    EXPECT_TRUE(matchesPrinted(ees41, "0.1339"));
    EXPECT_TRUE(matchesPrinted(ees41, "0.1339312527"));

    const double c14 = perpendicularSharedEdge(1, 1, 1);
    EXPECT_TRUE(matchesPrinted(c14, "0.20004"));
    EXPECT_TRUE(matchesPrinted(c14, "0.2000437761"));
    EXPECT_TRUE(isNear(c14, 0.20004377607540316, kHighPrecisionTolerance));  // reference.md 1.3

    // C-16 table (thermalradiation.net phi120.html) and the reference script's quadrature, which
    // it gives to 15 significant digits.
    const double c16 = hingedRectangles(120, 1, 1, 1);
    EXPECT_TRUE(matchesPrinted(c16, "0.086615"));
    EXPECT_TRUE(isNear(c16, 0.086615001118276, kPublishedTolerance));

    // reference.md 1.8: r1 = r2 = h gives (3 − √5)/2; 1.9: the disk from its axis, and the 256-gon
    // inscribed in it (printed to 14 decimals).
    EXPECT_TRUE(isNear(coaxialDisks(1, 1, 1), (3 - std::sqrt(5.0)) / 2, kHighPrecisionTolerance));
    EXPECT_EQ(pointToCoaxialDisk(1, 1), 0.5);
    EXPECT_TRUE(matchesPrinted(pointToRegularPolygonOnAxis(256, 1, 1), "0.49997489954206"));
}

// reference.md 1.7's pitfall: a is the extent along the element's normal. A 2 × 1 rectangle with its
// in-plane edge 2 gives 0.0687; assigning the 2 to a instead gives the wrong 0.0951.
TEST(CatalogueTest, PointToPerpendicularCornerTakesTheNormalExtentFirst) {
    EXPECT_TRUE(matchesPrinted(pointToPerpendicularRectangleCorner(1, 2, 1), "0.0687"));
    EXPECT_TRUE(matchesPrinted(pointToPerpendicularRectangleCorner(2, 1, 1), "0.0951"));
    // Limits from reference.md 1.7: a → ∞ gives atan(b/c)/2π; a, b → ∞ gives 1/4.
    EXPECT_TRUE(isNear(pointToPerpendicularRectangleCorner(1e12, 2, 1),
                       std::atan(2.0) / (2 * std::numbers::pi), 1e-15));
    EXPECT_TRUE(isNear(pointToPerpendicularRectangleCorner(1e12, 1e12, 1), 0.25, 1e-11));
}

struct PublishedCase {
    const char* label;
    double computed;
    double published;
    double tolerance;
};

// anchors.md 3.3: the analytic targets of OpenViewFactor's verification XMLs, 15 digits each.
TEST(CatalogueTest, ReproducesOpenViewFactorOracles) {
    // Two of the targets were evaluated in double from the textbook C-11 formula, which cancels for
    // small X: they equal its double result (0.0031620568387544, 0.012403977313243107), not the exact
    // value (0.00316205683875760197, 0.01240397731324510324 at 90 digits), and are off by 1.1e-12 and
    // 1.7e-13 relative. Those two are held to 2e-12 here and checked to 1e-15 against the 90-digit
    // values below.
    constexpr double kOvfDoubleCancellation = 2e-12;
    const std::vector<PublishedCase> cases = {
        // Parallel aligned squares, side X̄ at unit separation (par-plate-001..016).
        {"par X=0.1", parallelAlignedRectangles(0.1, 0.1, 1), 0.003162056838754, kOvfDoubleCancellation},
        {"par X=0.2", parallelAlignedRectangles(0.2, 0.2, 1), 0.012403977313243, kOvfDoubleCancellation},
        {"par X=0.4", parallelAlignedRectangles(0.4, 0.4, 1), 0.046137416744875, kPublishedTolerance},
        {"par X=0.6", parallelAlignedRectangles(0.6, 0.6, 1), 0.093362337840650, kPublishedTolerance},
        {"par X=1", parallelAlignedRectangles(1, 1, 1), 0.199824895698387, kPublishedTolerance},
        {"par X=2", parallelAlignedRectangles(2, 2, 1), 0.415253283577147, kPublishedTolerance},
        {"par X=4", parallelAlignedRectangles(4, 4, 1), 0.632036430013860, kPublishedTolerance},
        {"par X=10", parallelAlignedRectangles(10, 10, 1), 0.826994522397256, kPublishedTolerance},
        // Perpendicular plates sharing an edge of length 1, Y/X = Z/X (per-plate-sharing-001..016).
        {"perp shared 0.1", perpendicularSharedEdge(0.1, 0.1, 1), 0.281887806787901, kPublishedTolerance},
        {"perp shared 0.2", perpendicularSharedEdge(0.2, 0.2, 1), 0.271036935697358, kPublishedTolerance},
        {"perp shared 0.4", perpendicularSharedEdge(0.4, 0.4, 1), 0.250319555056282, kPublishedTolerance},
        {"perp shared 0.6", perpendicularSharedEdge(0.6, 0.6, 1), 0.231469999626555, kPublishedTolerance},
        {"perp shared 1", perpendicularSharedEdge(1, 1, 1), 0.200043776075403, kPublishedTolerance},
        {"perp shared 2", perpendicularSharedEdge(2, 2, 1), 0.149299795886762, kPublishedTolerance},
        {"perp shared 4", perpendicularSharedEdge(4, 4, 1), 0.101358700221681, kPublishedTolerance},
        {"perp shared 10", perpendicularSharedEdge(10, 10, 1), 0.055023979528411, kPublishedTolerance},
        // Perpendicular plates not sharing: both plates start 0.1 from the common line (emitter Y,
        // receiver Z, common length X = 1); this is the reading that reproduces all three targets.
        {"perp offset 1/1", perpendicularRectangles(0, 1, 0.1, 1.1, 0, 1, 0.1, 1.1), 0.154206868494109,
         kPublishedTolerance},
        {"perp offset 10/10", perpendicularRectangles(0, 1, 0.1, 10.1, 0, 1, 0.1, 10.1), 0.049213054565814,
         kPublishedTolerance},
        {"perp offset 10/1", perpendicularRectangles(0, 1, 0.1, 10.1, 0, 1, 0.1, 1.1), 0.020339424193314,
         kPublishedTolerance},
        // Coaxial discs at unit separation (r1, r2).
        {"discs 0.2/0.2", coaxialDisks(0.2, 0.2, 1), 0.037087982163740, kPublishedTolerance},
        {"discs 0.8/0.8", coaxialDisks(0.8, 0.8, 1), 0.307190448116156, kPublishedTolerance},
        {"discs 1/1", coaxialDisks(1, 1, 1), 0.381966011250105, kPublishedTolerance},
        {"discs 2/2", coaxialDisks(2, 2, 1), 0.609611796797792, kPublishedTolerance},
        {"discs 5/5", coaxialDisks(5, 5, 1), 0.819002487577582, kPublishedTolerance},
        {"discs 8/8", coaxialDisks(8, 8, 1), 0.882568597329052, kPublishedTolerance},
        {"discs 0.2/10", coaxialDisks(0.2, 10, 1), 0.990095126032656, kPublishedTolerance},
        {"discs 10/2", coaxialDisks(10, 2, 1), 0.039587804026310, kPublishedTolerance},
    };
    for (const PublishedCase& c : cases)
        EXPECT_TRUE(isNear(c.computed, c.published, c.tolerance)) << c.label;

    EXPECT_TRUE(
        isNear(parallelAlignedRectangles(0.1, 0.1, 1), 0.00316205683875760197387, kHighPrecisionTolerance));
    EXPECT_TRUE(
        isNear(parallelAlignedRectangles(0.2, 0.2, 1), 0.0124039773132451032396, kHighPrecisionTolerance));
}

// ---- stiff cases against 90-digit values -----------------------------------------------------------

enum class Oracle {
    kC11,
    kC13,
    kC14,
    kPerpendicular,
    kPointToParallel,
    kPointToPerpendicular,
    kPointToPerpendicularCorner,
    kCoaxialDisks,
    kPolygonOnAxis,
    kHinged,
};

struct HighPrecisionCase {
    const char* label;
    Oracle oracle;
    std::array<double, 9> a;
    double expected;
};

double evaluate(const HighPrecisionCase& c) {
    const auto& a = c.a;
    switch (c.oracle) {
        case Oracle::kC11:
            return parallelAlignedRectangles(a[0], a[1], a[2]);
        case Oracle::kC13:
            return parallelRectangles(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]);
        case Oracle::kC14:
            return perpendicularSharedEdge(a[0], a[1], a[2]);
        case Oracle::kPerpendicular:
            return perpendicularRectangles(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]);
        case Oracle::kPointToParallel:
            return pointToParallelRectangle(a[0], a[1], a[2], a[3], a[4]);
        case Oracle::kPointToPerpendicular:
            return pointToPerpendicularRectangle(a[0], a[1], a[2], a[3], a[4]);
        case Oracle::kPointToPerpendicularCorner:
            return pointToPerpendicularRectangleCorner(a[0], a[1], a[2]);
        case Oracle::kCoaxialDisks:
            return coaxialDisks(a[0], a[1], a[2]);
        case Oracle::kPolygonOnAxis:
            return pointToRegularPolygonOnAxis(static_cast<int>(a[0]), a[1], a[2]);
        case Oracle::kHinged:
            return hingedRectangles(a[0], a[1], a[2], a[3]);
    }
    return std::numeric_limits<double>::quiet_NaN();
}

// Output of catalogue_reference_values.py: the textbook formulas at 90 digits (for C-16 the contour
// form with mpmath quadrature), on the cases where double evaluation of the textbook forms fails.
// clang-format off
const HighPrecisionCase kHighPrecision[] = {
    {"TINY-PAR: 1e-3 squares at distance 10", Oracle::kC11, {0.001, 0.001, 10.0}, 3.18309884061724794936e-9},
    {"PAR-D1em6: unit squares at 1e-6", Oracle::kC11, {1.0, 1.0, 1e-06}, 0.999998000010029521245},
    {"PAR-D100", Oracle::kC11, {1.0, 1.0, 100.0}, 3.18288667328291964444e-5},
    {"C-11 aspect 1e4 at 1e3", Oracle::kC11, {1.0, 0.0001, 1000.0}, 3.18309780080557893094e-11},
    {"C-13 thin strips far along c", Oracle::kC13, {0.0, 1.0, 0.0, 0.0001, 0.0, 1.0, 0.0, 0.0001, 1000.0}, 3.18309780080557893094e-11},
    {"C-13 grazing, offset 5 at c = 0.01", Oracle::kC13, {0.0, 1.0, 0.0, 1.0, 5.0, 6.0, 0.0, 1.0, 0.01}, 5.37610165327517399325e-8},
    {"C-13 far along x (1e5)", Oracle::kC13, {0.0, 1.0, 0.0, 1.0, 100000.0, 100001.0, 0.0, 1.0, 1.0}, 3.18309886162570012454e-21},
    {"C-13 diagonal offset 100", Oracle::kC13, {-1.0, 1.0, -1.0, 1.0, 100.0, 101.0, 100.0, 101.0, 1.0}, 7.80107681740899589923e-10},
    {"C-13 overlapping at c = 1e-6", Oracle::kC13, {0.0, 1.0, 0.0, 1.0, 0.3, 1.7, -0.2, 0.4, 1e-06}, 0.279999999999231048673},
    {"C-14 W = 1e-6", Oracle::kC14, {1e-06, 1.0, 1.0}, 0.499997492619688762055},
    {"C-14 W = H = 1e4", Oracle::kC14, {10000.0, 10000.0, 1.0}, 1.64944471255747926545e-4},
    {"perpendicular, shifted half an edge (PERP-SHIFT0p5)", Oracle::kPerpendicular, {0.0, 1.0, 0.0, 1.0, 0.5, 1.5, 0.0, 1.0}, 0.131916813439407257597},
    {"perpendicular, far along the common line", Oracle::kPerpendicular, {0.0, 1.0, 0.0, 1.0, 100000.0, 100001.0, 0.0, 1.0}, 7.95774715432950854986e-22},
    {"perpendicular, far from the common line", Oracle::kPerpendicular, {0.0, 1.0, 1000.0, 1001.0, 0.0, 1.0, 1000.0, 1001.0}, 7.94979404813245863829e-8},
    {"perpendicular, gap 1e-6", Oracle::kPerpendicular, {0.0, 1.0, 1e-06, 1.0, 0.0, 1.0, 0.0, 1.0}, 0.200043476121386655938},
    {"PT-TINY-FAR: 1e-3 square at distance 5", Oracle::kPointToParallel, {-0.0005, 0.0005, -0.0005, 0.0005, 5.0}, 1.2732395277586357137e-8},
    {"point to parallel, off axis 1e3", Oracle::kPointToParallel, {1000.0, 1001.0, 1000.0, 1001.0, 1.0}, 7.94184624550042284421e-14},
    {"point to parallel, grazing 1e4 at c = 1e-6", Oracle::kPointToParallel, {10000.0, 10000.0001, 10.0, 11.0, 1e-06}, 3.18309175163808647745e-33},
    {"point to perpendicular, small at 1e3", Oracle::kPointToPerpendicular, {0.2, 0.3, 0.5, 0.6, 1000.0}, 1.75070308432601130322e-12},
    {"point to perpendicular, far along x", Oracle::kPointToPerpendicular, {100000.0, 100001.0, 0.0, 1.0, 1.0}, 1.59151759998339299241e-21},
    {"point to perpendicular corner, a = 1e-6", Oracle::kPointToPerpendicularCorner, {1e-06, 1.0, 1.0}, 1.02288735772887160949e-13},
    {"C-41 r1 = 0.2, r2 = 10", Oracle::kCoaxialDisks, {0.2, 10.0, 1.0}, 0.990095126032697427951},
    {"C-41 tiny disks", Oracle::kCoaxialDisks, {1e-06, 1e-06, 1.0}, 9.99999999997999909496e-13},
    {"triangle on axis", Oracle::kPolygonOnAxis, {3.0, 1.0, 1.0}, 0.281455694303600314175},
    {"tiny heptagon on axis", Oracle::kPolygonOnAxis, {7.0, 1e-06, 1.0}, 8.71026415696798362393e-13},
    {"C-16 1 degree", Oracle::kHinged, {1.0, 1.0, 1.0, 1.0}, 0.982997178574648776271},
    {"C-16 179 degrees", Oracle::kHinged, {179.0, 1.0, 1.0, 1.0}, 2.36087831149833615821e-5},
    {"C-16 60 degrees, 2 x 0.5 x 1.5", Oracle::kHinged, {60.0, 2.0, 0.5, 1.5}, 0.147295922037875294825},
    {"C-16 30 degrees, a = 1e-4", Oracle::kHinged, {30.0, 0.0001, 1.0, 1.0}, 0.932950298512912852716},
    {"C-16 wide to narrow, a/b = 1e8", Oracle::kHinged, {30.0, 10000.0, 0.0001, 1.0}, 9.3295204478640099737e-9},
    {"C-16 narrow to wide at 0.01 degree", Oracle::kHinged, {0.01, 0.0001, 10000.0, 1.0}, 0.999999983653210761477},
};
// clang-format on

TEST(CatalogueTest, MatchesHighPrecisionValuesOnStiffCases) {
    for (const HighPrecisionCase& c : kHighPrecision)
        EXPECT_TRUE(isNear(evaluate(c), c.expected, kHighPrecisionTolerance)) << c.label;
}

// ---- cross-consistency -------------------------------------------------------------------------

const double kSides[] = {1e-3, 0.5, 1, 7, 1e3};
const double kDistances[] = {1e-6, 1e-2, 1, 1e3};

TEST(CatalogueTest, GeneralParallelEqualsAlignedWhenAligned) {
    for (const double a : kSides)
        for (const double b : kSides)
            for (const double c : kDistances)
                EXPECT_TRUE(isNear(parallelRectangles(0, a, 0, b, 0, a, 0, b, c),
                                   parallelAlignedRectangles(a, b, c), kCrossCheckTolerance))
                    << "a=" << a << " b=" << b << " c=" << c;
}

TEST(CatalogueTest, GeneralPerpendicularEqualsSharedEdgeWhenShared) {
    for (const double w : kSides)
        for (const double h : kSides)
            for (const double l : {1e-2, 1.0, 30.0})
                EXPECT_TRUE(isNear(perpendicularRectangles(0, l, 0, w, 0, l, 0, h),
                                   perpendicularSharedEdge(w, h, l), kCrossCheckTolerance))
                    << "w=" << w << " h=" << h << " l=" << l;
}

// reference.md 1.4: a floor separated from the wall by a gap g is the floor [0, g + w] minus the
// strip [0, g], both sharing the edge: A1·F13 = A(1+2)·F(1+2)→3 − A2·F2→3.
TEST(CatalogueTest, SharedEdgeSuperpositionEqualsGeneralPerpendicularWithGap) {
    for (const double g : {1e-3, 0.1, 1.0, 4.0})
        for (const double w : {0.25, 1.0, 3.0})
            for (const double h : {0.5, 2.0})
                for (const double l : {1.0, 5.0}) {
                    const double whole = (g + w) * perpendicularSharedEdge(g + w, h, l);
                    const double strip = g * perpendicularSharedEdge(g, h, l);
                    // The subtraction here is in double: allow for its own cancellation.
                    const double tolerance =
                        kCrossCheckTolerance + 4 * kEpsilon * (whole + strip) / (whole - strip);
                    EXPECT_TRUE(isNear(perpendicularRectangles(0, l, g, g + w, 0, l, 0, h),
                                       (whole - strip) / w, tolerance))
                        << "g=" << g << " w=" << w << " h=" << h << " l=" << l;
                }
}

// A superposition formed in double in the test carries its own rounding, 4ε·Σ|terms|/|result|.
double superpositionTolerance(const std::array<double, 4>& terms, double result) {
    double size = 0;
    for (const double t : terms)
        size += std::abs(t);
    return kCrossCheckTolerance + 4 * kEpsilon * size / std::abs(result);
}

TEST(CatalogueTest, PointToParallelSuperpositionEqualsCorners) {
    for (const double a : {0.3, 1.0, 6.0})
        for (const double b : {0.2, 1.0, 9.0})
            for (const double c : {1e-3, 1.0, 40.0}) {
                const double corner = pointToParallelRectangleCorner(a, b, c);
                EXPECT_TRUE(isNear(pointToParallelRectangle(0, a, 0, b, c), corner, kCrossCheckTolerance));
                EXPECT_TRUE(
                    isNear(pointToParallelRectangle(-a, a, -b, b, c), 4 * corner, kCrossCheckTolerance));
                // Straddling the axis: the four quadrants add.
                const double straddling = pointToParallelRectangleCorner(a, b, c) +
                                          pointToParallelRectangleCorner(2 * a, b, c) +
                                          pointToParallelRectangleCorner(a, 3 * b, c) +
                                          pointToParallelRectangleCorner(2 * a, 3 * b, c);
                EXPECT_TRUE(isNear(pointToParallelRectangle(-a, 2 * a, -3 * b, b, c), straddling,
                                   kCrossCheckTolerance));
                // Off the axis: the signed difference of corners. It is formed in double here and
                // cancels for small c, so the tolerance allows for that.
                const std::array<double, 4> corners = {pointToParallelRectangleCorner(2 * a, 2 * b, c),
                                                       pointToParallelRectangleCorner(a, 2 * b, c),
                                                       pointToParallelRectangleCorner(2 * a, b, c),
                                                       pointToParallelRectangleCorner(a, b, c)};
                const double offAxis = corners[0] - corners[1] - corners[2] + corners[3];
                EXPECT_TRUE(isNear(pointToParallelRectangle(a, 2 * a, b, 2 * b, c), offAxis,
                                   superpositionTolerance(corners, offAxis)))
                    << "a=" << a << " b=" << b << " c=" << c;
            }
}

TEST(CatalogueTest, PointToPerpendicularSuperpositionEqualsCorners) {
    for (const double a : {0.3, 1.0, 6.0})
        for (const double b : {0.2, 1.0, 9.0})
            for (const double c : {1e-3, 1.0, 40.0}) {
                const double corner = pointToPerpendicularRectangleCorner(a, b, c);
                EXPECT_TRUE(
                    isNear(pointToPerpendicularRectangle(0, b, 0, a, c), corner, kCrossCheckTolerance));
                EXPECT_TRUE(
                    isNear(pointToPerpendicularRectangle(-b, b, 0, a, c), 2 * corner, kCrossCheckTolerance));
                const std::array<double, 4> corners = {pointToPerpendicularRectangleCorner(2 * a, 2 * b, c),
                                                       pointToPerpendicularRectangleCorner(2 * a, b, c),
                                                       pointToPerpendicularRectangleCorner(a, 2 * b, c),
                                                       pointToPerpendicularRectangleCorner(a, b, c)};
                const double offset = corners[0] - corners[1] - corners[2] + corners[3];
                EXPECT_TRUE(isNear(pointToPerpendicularRectangle(b, 2 * b, a, 2 * a, c), offset,
                                   superpositionTolerance(corners, offset)))
                    << "a=" << a << " b=" << b << " c=" << c;
            }
}

// The square (n = 4) is a rectangle: circumradius r gives side r√2.
TEST(CatalogueTest, SquareOnAxisEqualsParallelRectangle) {
    for (const double r : {1e-3, 0.7, 1.0, 50.0})
        for (const double h : {1e-4, 0.5, 1.0, 300.0}) {
            const double halfSide = r / std::sqrt(2.0);
            EXPECT_TRUE(isNear(pointToRegularPolygonOnAxis(4, r, h),
                               pointToParallelRectangle(-halfSide, halfSide, -halfSide, halfSide, h),
                               kCrossCheckTolerance))
                << "r=" << r << " h=" << h;
        }
}

// Inscribed n-gons approach the disk from below with error ~ c/n²: halving 1/n quarters the error.
TEST(CatalogueTest, RegularPolygonOnAxisTendsToDisk) {
    for (const double h : {0.2, 1.0, 5.0}) {
        const double disk = pointToCoaxialDisk(1, h);
        double previous = disk - pointToRegularPolygonOnAxis(32, 1, h);
        for (int n = 64; n <= 4096; n *= 2) {
            const double error = disk - pointToRegularPolygonOnAxis(n, 1, h);
            EXPECT_GT(error, 0) << "n=" << n;
            EXPECT_NEAR(previous / error, 4.0, 0.4) << "n=" << n << " h=" << h;
            previous = error;
        }
        EXPECT_LT(disk - pointToRegularPolygonOnAxis(1 << 20, 1, h), 1e-11);
    }
}

TEST(CatalogueTest, HingedAtRightAngleEqualsSharedEdge) {
    for (const double a : {1e-2, 0.5, 1.0, 20.0})
        for (const double b : {1e-2, 1.0, 3.0})
            for (const double l : {0.1, 1.0, 10.0})
                EXPECT_TRUE(isNear(hingedRectangles(90, a, b, l), perpendicularSharedEdge(a, b, l),
                                   kCrossCheckTolerance))
                    << "a=" << a << " b=" << b << " l=" << l;
}

// Long plates: the 2-D crossed-strings value (a + b − c)/(2a), c the far-edge distance; the 3-D
// correction is O((a/l)·ln(l/a)).
TEST(CatalogueTest, HingedTendsToStripValueForLongPlates) {
    for (const double phi : {15.0, 60.0, 120.0, 170.0}) {
        const double a = 1, b = 2, rad = phi * std::numbers::pi / 180;
        const double c = std::sqrt(a * a + b * b - 2 * a * b * std::cos(rad));
        EXPECT_TRUE(isNear(hingedRectangles(phi, a, b, 1e7), (a + b - c) / (2 * a), 1e-5)) << phi;
    }
}

TEST(CatalogueTest, HingedDecreasesAsTheAngleOpens) {
    double previous = 1;
    for (double phi = 5; phi < 180; phi += 15) {
        const double f = hingedRectangles(phi, 1, 1, 1);
        EXPECT_LT(f, previous) << phi;
        EXPECT_GT(f, 0) << phi;
        previous = f;
    }
}

// ---- physical invariants -----------------------------------------------------------------------

TEST(CatalogueTest, Reciprocity) {
    struct Parallel {
        std::array<double, 4> first, second;
        double c;
    };
    const Parallel parallel[] = {
        {{0, 1, 0, 2}, {0.5, 3, -1, 0.5}, 0.7},
        {{0, 1, 0, 1}, {5, 6, 0, 1}, 0.01},
        {{-2, 1, 0, 1e-2}, {0, 1e3, 0, 1}, 10},
        {{0, 1, 0, 1}, {100, 101, 100, 101}, 1},
    };
    for (const Parallel& p : parallel) {
        const auto& [x1, x2, y1, y2] = p.first;
        const auto& [xi1, xi2, eta1, eta2] = p.second;
        const double a1 = (x2 - x1) * (y2 - y1), a2 = (xi2 - xi1) * (eta2 - eta1);
        EXPECT_TRUE(isNear(a1 * parallelRectangles(x1, x2, y1, y2, xi1, xi2, eta1, eta2, p.c),
                           a2 * parallelRectangles(xi1, xi2, eta1, eta2, x1, x2, y1, y2, p.c),
                           kReciprocityTolerance));
    }
    // Perpendicular: reflecting y ↔ z swaps the two planes, so the same function gives F21.
    const std::array<double, 8> perpendicular[] = {
        {0, 1, 0, 1, 0.5, 1.5, 0, 1}, {0, 2, 0.1, 1.1, -1, 1, 0.3, 4}, {0, 1, 0, 3, 4, 6, 1, 2}};
    for (const auto& [x1, x2, y1, y2, xi1, xi2, eta1, eta2] : perpendicular) {
        const double a1 = (x2 - x1) * (y2 - y1), a2 = (xi2 - xi1) * (eta2 - eta1);
        EXPECT_TRUE(isNear(a1 * perpendicularRectangles(x1, x2, y1, y2, xi1, xi2, eta1, eta2),
                           a2 * perpendicularRectangles(xi1, xi2, eta1, eta2, x1, x2, y1, y2),
                           kReciprocityTolerance));
    }
    for (const auto& [w, h, l] : {std::array<double, 3>{1, 2, 3}, {0.01, 5, 1}, {40, 0.5, 2}})
        EXPECT_TRUE(isNear(w * perpendicularSharedEdge(w, h, l), h * perpendicularSharedEdge(h, w, l),
                           kReciprocityTolerance));
    for (const auto& [r1, r2, h] : {std::array<double, 3>{0.2, 10, 1}, {1, 1.5, 0.1}, {3, 0.01, 7}})
        EXPECT_TRUE(isNear(r1 * r1 * coaxialDisks(r1, r2, h), r2 * r2 * coaxialDisks(r2, r1, h),
                           kReciprocityTolerance));
    // C-16: surface 2's integral runs over the other plate, so this also checks the quadrature.
    for (const auto& [phi, a, b] : {std::array<double, 3>{30, 1, 3}, {120, 0.1, 2}, {75, 5, 0.02}})
        EXPECT_TRUE(isNear(a * hingedRectangles(phi, a, b, 1.5), b * hingedRectangles(phi, b, a, 1.5),
                           kReciprocityTolerance));
}

// A closed box: from its floor, the ceiling and the four walls take everything.
TEST(CatalogueTest, BoxFloorSeesEverythingOnce) {
    for (const auto& [a, b, c] :
         {std::array<double, 3>{1, 1, 1}, {2, 0.5, 0.1}, {1, 3, 20}, {1e-3, 1, 1e-4}}) {
        const double total = parallelAlignedRectangles(a, b, c) + 2 * perpendicularSharedEdge(b, c, a) +
                             2 * perpendicularSharedEdge(a, c, b);
        EXPECT_NEAR(total, 1.0, 1e-14) << a << " " << b << " " << c;
    }
}

// The same from a point on the floor, off centre: the ceiling (B-3 superposition) and four walls
// (1.7 superposition, each wall turned into the y = c position by a rotation or mirror).
TEST(CatalogueTest, BoxFloorPointSeesEverythingOnce) {
    const double x = 3, y = 2, height = 1.5;  // box [0,3] × [0,2] × [0,1.5]
    for (const auto& [px, py] : {std::array<double, 2>{1.5, 1}, {0.2, 1.7}, {2.999, 0.001}}) {
        const double total = pointToParallelRectangle(-px, x - px, -py, y - py, height) +
                             pointToPerpendicularRectangle(-px, x - px, 0, height, y - py) +
                             pointToPerpendicularRectangle(-px, x - px, 0, height, py) +
                             pointToPerpendicularRectangle(-py, y - py, 0, height, x - px) +
                             pointToPerpendicularRectangle(-py, y - py, 0, height, px);
        EXPECT_NEAR(total, 1.0, 1e-14) << px << " " << py;
    }
}

TEST(CatalogueTest, LimitsOfLargeAndSmallSeparations) {
    // C-14 for l → ∞ is the 2-D value 1 − √2/2 (reference.md 1.3); the correction is O(1/l).
    EXPECT_NEAR(perpendicularSharedEdge(1, 1, 1e8), 1 - std::sqrt(0.5), 1e-7);
    // Parallel rectangles touching: F → 1 − O(c/a).
    EXPECT_NEAR(parallelAlignedRectangles(1, 1, 1e-9), 1.0, 1e-8);
    EXPECT_NEAR(pointToParallelRectangle(-1e6, 1e6, -1e6, 1e6, 1), 1.0, 1e-11);
    // Far field: F → A2/(π c²).
    EXPECT_TRUE(isNear(parallelAlignedRectangles(1, 1, 1e8), 1 / (std::numbers::pi * 1e16), 1e-15));
    EXPECT_TRUE(isNear(coaxialDisks(1, 1, 1e8), 1 / 1e16, 1e-15));
}

// ---- argument validation -----------------------------------------------------------------------

template <class F>
void expectRejected(const F& call, const std::string& fragment) {
    try {
        call();
        ADD_FAILURE() << "no exception; expected one mentioning '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

TEST(CatalogueTest, RejectsInvalidArguments) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    expectRejected([&] { parallelAlignedRectangles(-1, 1, 1); },
                   "parallelAlignedRectangles: a must be > 0 (got -1)");
    expectRejected([&] { parallelAlignedRectangles(1, 0, 1); }, "b must be > 0");
    expectRejected([&] { parallelAlignedRectangles(1, 1, nan); }, "c must be finite");
    expectRejected([&] { parallelRectangles(1, 0, 0, 1, 0, 1, 0, 1, 1); },
                   "parallelRectangles: need x1 < x2 (got 1, 0)");
    expectRejected([&] { parallelRectangles(0, 1, 0, 1, 0, 1, 0, inf, 1); }, "eta2 must be finite");
    expectRejected([&] { parallelRectangles(0, 1, 0, 1, 0, 1, 0, 1, 0); }, "c must be > 0");
    expectRejected([&] { perpendicularSharedEdge(1, -2, 1); }, "perpendicularSharedEdge: h must be > 0");
    expectRejected([&] { perpendicularRectangles(0, 1, -0.5, 1, 0, 1, 0, 1); }, "y1 must be >= 0");
    expectRejected([&] { perpendicularRectangles(0, 1, 0, 1, 0, 1, 2, 1); }, "need eta1 < eta2");
    expectRejected([&] { perpendicularRectangles(0, 1, 0, 1, nan, 1, 0, 1); }, "xi1 must be finite");
    expectRejected([&] { pointToParallelRectangleCorner(-1, 1, 1); },
                   "pointToParallelRectangleCorner: a must be >= 0");
    expectRejected([&] { pointToParallelRectangle(0, 1, 0, 1, -1); }, "c must be > 0");
    expectRejected([&] { pointToParallelRectangle(0, 1, 1, 1, 1); }, "need y1 < y2");
    expectRejected([&] { pointToPerpendicularRectangleCorner(1, 1, 0); }, "c must be > 0");
    expectRejected([&] { pointToPerpendicularRectangle(0, 1, -1, 1, 1); }, "z1 must be >= 0");
    expectRejected([&] { coaxialDisks(0, 1, 1); }, "coaxialDisks: r1 must be > 0");
    expectRejected([&] { pointToCoaxialDisk(1, 0); }, "pointToCoaxialDisk: h must be > 0");
    expectRejected([&] { pointToRegularPolygonOnAxis(2, 1, 1); }, "n must be >= 3 (got 2)");
    expectRejected([&] { pointToRegularPolygonOnAxis(5, nan, 1); }, "r must be finite");
    expectRejected([&] { hingedRectangles(180, 1, 1, 1); },
                   "hingedRectangles: phiDegrees must be in (0, 180)");
    expectRejected([&] { hingedRectangles(0, 1, 1, 1); }, "phiDegrees must be in (0, 180)");
    expectRejected([&] { hingedRectangles(nan, 1, 1, 1); }, "phiDegrees must be finite");
    expectRejected([&] { hingedRectangles(45, 1, 1, -1); }, "l must be > 0");
}

// Zero-size receivers are allowed where the factor is plainly zero.
TEST(CatalogueTest, DegenerateReceiversGiveZero) {
    EXPECT_EQ(pointToParallelRectangleCorner(0, 1, 1), 0.0);
    EXPECT_EQ(pointToPerpendicularRectangleCorner(1, 0, 1), 0.0);
    EXPECT_EQ(pointToPerpendicularRectangleCorner(0, 1, 1), 0.0);
    EXPECT_EQ(pointToCoaxialDisk(0, 1), 0.0);
    EXPECT_EQ(pointToRegularPolygonOnAxis(6, 0, 1), 0.0);
}

}  // namespace
}  // namespace ff::catalogue
