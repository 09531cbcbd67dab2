// Malley's method on stiff receivers (as tests/raster_gl/stiff_points_test.cpp for the item buffers): a
// huge patch very close above the receiver in a general orientation, and receivers on another patch's
// edge, against the exact point kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "rays/malley.h"
#include "support/stiff_scenes.h"

namespace ff {
namespace {

struct Measured {
    std::vector<double> row;
    nlohmann::json report;
};

Measured measure(const Scene& s, const Vec3& p, const Vec3& n, int rays) {
    const RayScene scene(s, 1);
    MalleyOptions o;
    o.rays = rays;
    o.seed = 7;
    MalleyRowEstimator e(scene, o);
    Measured m;
    m.row.assign(s.patches.size(), 0.0);
    e.addRow(p, n, m.row);
    m.report = e.report();
    return m;
}

// Four binomial standard deviations of the exact F (jittered sampling's error is smaller), plus 1e-9
// for the F = 1 - 1e-9 cases where every ray hits.
double fourSigma(double f, int rays) { return 4.0 * std::sqrt(f * (1.0 - f) / rays) + 1e-9; }

// Resolved gaps (>= 32 float floors: 1e-4 and 1e-3 of the size here) meet the exact factor within the
// sampling error; at 1e-6 and below the report says the receiver is unresolved. (Before, every gap
// below 1e-6 of the scene's size gave F = 0, silently.)
TEST(MalleyStiff, HugeCloseCeilingAgainstExactOrWarned) {
    for (double gap : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) {
        const test::HugeClose h = test::hugeClose(1.0, gap);
        const double exact =
            pointToPolygonFormFactor(h.point, h.normal, h.scene.patches[1].vertices, h.scene.patches[1].normal);
        const Measured m = measure(h.scene, h.point, h.normal, 4096);
        const bool warned = !m.report["warnings"].empty();
        EXPECT_EQ(m.report["eye"]["unresolved"], warned ? 1 : 0);
        if (gap >= 1e-4) {
            EXPECT_FALSE(warned) << gap;
            EXPECT_LE(std::abs(m.row[1] - exact), fourSigma(exact, 4096)) << gap;
        }
        if (gap <= 1e-6) {
            EXPECT_TRUE(warned) << gap;
        }
        if (warned) {
            const std::string w = m.report["warnings"][0];
            EXPECT_NE(w.find("montecarlo: 1 of 1 receivers"), std::string::npos) << w;
        }
    }
}

// On a wall's foot and corner and on hinge edges the ray origin is nudged towards the patch's front:
// the estimates meet the exact limits (1/2, 1/4, (1 + cos φ)/2). Before: 1/2 at the foot by accident
// (rays from inside the wall's plane hit it at t = 0), 1/2 instead of 1/4 at its corner, and 0 instead
// of 3/4 on the 60° hinge (the origin sat behind the flap). The nudge's own bias is below 1e-3
// (measured at the corner with 1e6 rays: +7e-4; eye_placement.h).
TEST(MalleyStiff, ReceiversOnAnotherPatchsEdge) {
    struct Case {
        const char* name;
        const char* scene;
        Vec3 at;
    };
    const Case cases[] = {
        {"wall foot", "builtin:perpendicular-squares", {0.5, 0, 0}},
        {"wall corner", "builtin:perpendicular-squares", {0, 0, 0}},
        {"hinge 60 edge", "builtin:hinge?angle=60", {0.3, 0, 0}},
        {"hinge 60 corner", "builtin:hinge?angle=60", {0, 0, 0}},
        {"hinge 120 edge", "builtin:hinge?angle=120", {0.5, 0, 0}},
    };
    constexpr int kRays = 65536;
    for (const Case& c : cases) {
        const Scene s = makeBuiltinScene(c.scene);
        const Vec3 p = c.at - s.origin, n{0, 0, 1};
        const double exact = pointToPolygonFormFactor(p, n, s.patches[1].vertices, s.patches[1].normal);
        const Measured m = measure(s, p, n, kRays);
        EXPECT_LE(std::abs(m.row[1] - exact), fourSigma(exact, kRays) + 1e-3) << c.name << ": " << m.row[1];
        EXPECT_EQ(m.report["eye"]["nudged_off_patches"], 1) << c.name;
        EXPECT_TRUE(m.report["warnings"].empty()) << c.name;
    }
}

}  // namespace
}  // namespace ff
