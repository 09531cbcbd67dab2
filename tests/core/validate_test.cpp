// validatePolygon: every rejection with its message, and the valid shapes that must not be rejected
// (concave, collinear edges, many vertices, far from the origin, tiny, slightly non-planar).
#include "core/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"

namespace ff {
namespace {

// The message of the InputError that validating `polygon` throws; fails the test if none is thrown.
std::string rejection(const std::vector<Vec3>& polygon) {
    try {
        validatePolygon(polygon, "poly.obj", 42);
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "poly.obj");
        EXPECT_EQ(e.line(), 42);
        EXPECT_NE(std::string(e.what()).find("poly.obj:42: "), std::string::npos) << e.what();
        return e.message();
    }
    ADD_FAILURE() << "polygon was accepted";
    return {};
}

void expectValid(const std::vector<Vec3>& polygon) {
    EXPECT_NO_THROW(validatePolygon(polygon, "poly.obj", 1));
}

#define EXPECT_REJECTED(polygon, text)                                 \
    do {                                                               \
        const std::string message_ = rejection(polygon);               \
        EXPECT_NE(message_.find(text), std::string::npos) << message_; \
    } while (0)

const std::vector<Vec3> kSquare{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<Vec3> kLShape{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};

std::vector<Vec3> regularPolygon(int n, double r) {
    std::vector<Vec3> p;
    for (int k = 0; k < n; ++k) {
        const double a = 2.0 * std::numbers::pi * k / n;
        p.push_back({r * std::cos(a), r * std::sin(a), 0.0});
    }
    return p;
}

TEST(ValidatePolygon, AcceptsTriangleSquareAndConcaveL) {
    expectValid({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    expectValid(kSquare);
    expectValid(kLShape);
    // The L walked clockwise (facing -z) is as valid.
    expectValid(std::vector<Vec3>(kLShape.rbegin(), kLShape.rend()));
}

TEST(ValidatePolygon, AcceptsCollinearConsecutiveEdges) {
    // A vertex in the middle of a straight side (a T-junction made conforming).
    expectValid({{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
}

TEST(ValidatePolygon, AcceptsManyVertices) { expectValid(regularPolygon(1024, 1.0)); }

TEST(ValidatePolygon, TolerancesAreRelativeToSize) {
    for (const double scale : {1e-9, 1e9}) {
        std::vector<Vec3> p;
        for (const Vec3& v : kLShape) p.push_back(scale * v + Vec3{3 * scale, -2 * scale, scale});
        expectValid(p);
    }
    std::vector<Vec3> far;
    for (const Vec3& v : kSquare) far.push_back(v + Vec3{1e6, 1e6, 1e6});
    expectValid(far);
}

TEST(ValidatePolygon, AcceptsSlightlyNonPlanarWithinTolerance) {
    // Diameter sqrt(2); 0.5e-6 is within 1e-6 of it.
    expectValid({{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5e-6}, {0, 1, 0}});
}

TEST(ValidatePolygon, RejectsFewerThanThreeVertices) {
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}}),
                    "polygon has 2 vertices; at least 3 are needed");
    EXPECT_REJECTED(std::vector<Vec3>{}, "polygon has 0 vertices");
}

TEST(ValidatePolygon, RejectsNaNAndInf) {
    const double nan = std::numeric_limits<double>::quiet_NaN(),
                 inf = std::numeric_limits<double>::infinity();
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {1, nan, 0}, {1, 1, 0}}),
                    "vertex 2 has a non-finite coordinate");
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, -inf}}),
                    "vertex 3 has a non-finite coordinate");
}

TEST(ValidatePolygon, RejectsRepeatedVertex) {
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 0, 0}}),
                    "repeated vertex: vertices 2 and 4 are the same point");
    // Consecutive repeats too (a zero-length edge).
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}}),
                    "repeated vertex: vertices 2 and 3 are the same point");
    // Within 1e-9 of the size counts as the same point, and the message says so.
    const std::string m = rejection({{0, 0, 0}, {1, 0, 0}, {1, 1e-10, 0}, {1, 1, 0}});
    EXPECT_NE(m.find("repeated vertex: vertices 2 and 3 are 1e-10 apart"), std::string::npos) << m;
    EXPECT_NE(m.find("1e-09 of the polygon's size"), std::string::npos) << m;
}

TEST(ValidatePolygon, RejectsZeroArea) {
    const std::string m = rejection({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
    EXPECT_NE(m.find("zero area"), std::string::npos) << m;
    EXPECT_NE(m.find("1e-12 times its size squared"), std::string::npos) << m;
    // A sliver far below the relative tolerance: area 1e-14 for size ~1.
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0.5, 2e-14, 0}}), "zero area");
}

TEST(ValidatePolygon, RejectsNonPlanar) {
    const std::string m = rejection({{0, 0, 0}, {1, 0, 0}, {1, 1, 0.02}, {0, 1, 0}});
    EXPECT_NE(m.find("non-planar polygon: vertex"), std::string::npos) << m;
    EXPECT_NE(m.find("from the plane (tolerance 1e-06 of the polygon's size"), std::string::npos) << m;
    // Every vertex of this twisted quad is 0.005/sqrt(1.0002) off the best (Newell) plane.
    EXPECT_NE(m.find("of 4 is 0.0049995 from the plane"), std::string::npos) << m;
}

TEST(ValidatePolygon, RejectsBowTieAsSelfIntersecting) {
    // Symmetric: the lobes' signed areas cancel, yet the message names the crossing, not "zero area".
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}),
                    "self-intersecting polygon: edge 1-2 crosses edge 3-4");
    // Asymmetric lobes.
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {2, 1, 0}, {2, 0, 0}, {0, 2, 0}}),
                    "self-intersecting polygon: edge 1-2 crosses edge 3-4");
}

TEST(ValidatePolygon, RejectsPentagram) {
    std::vector<Vec3> star;
    const std::vector<Vec3> pentagon = regularPolygon(5, 1.0);
    for (size_t k = 0; k < 5; ++k) star.push_back(pentagon[(2 * k) % 5]);
    EXPECT_REJECTED(star, "self-intersecting polygon: edge 1-2 crosses edge 3-4");
}

TEST(ValidatePolygon, RejectsVertexTouchingAnEdge) {
    // Vertex 5 is pushed onto edge 1-2: two lobes pinched at one point.
    EXPECT_REJECTED(
        (std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1.5, 1, 0}, {1, 0, 0}, {0.5, 1, 0}, {0, 1, 0}}),
        "self-intersecting polygon: vertex 5 touches edge 1-2");
}

TEST(ValidatePolygon, RejectsEdgesFoldingBack) {
    EXPECT_REJECTED((std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}}),
                    "self-intersecting polygon: edges 1-2 and 2-3 fold back onto each other at vertex 2");
}

// View3D's convexity rule for quadrilaterals (io/vs3_reader.h).
TEST(FindReflexVertex, ConvexConcaveAndStraight) {
    EXPECT_EQ(findReflexVertex(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}), -1);
    EXPECT_EQ(findReflexVertex(regularPolygon(1024, 1.0)), -1);
    // A dart: the third vertex turns right.
    EXPECT_EQ(findReflexVertex(std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {1, 0.5, 0}, {1, 2, 0}}), 2);
    // The same seen from behind (clockwise about +z): the normal flips with it, still the third vertex.
    EXPECT_EQ(findReflexVertex(std::vector<Vec3>{{1, 2, 0}, {1, 0.5, 0}, {2, 0, 0}, {0, 0, 0}}), 1);
    // A vertex in the middle of a side is a straight angle, not a reflex one.
    EXPECT_EQ(findReflexVertex(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}}), -1);
    // The concave L hexagon: the reflex corner is the fourth vertex.
    EXPECT_EQ(findReflexVertex(std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}}), 3);
}

}  // namespace
}  // namespace ff
