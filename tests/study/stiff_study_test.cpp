// A subset of the stiff suite (docs/accuracy.md) and what was measured on it: the margins are the
// measured values with room (see the docs for the numbers and the reasons).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "study/study.h"
#include "study/study_fixture.h"
#include "support/test_support.h"

namespace ff {
namespace {

struct StiffOptions {
    static constexpr const char* kPrefix = "ff-stiff-study";
    static StudyOptions make() {
        StudyOptions o;
        o.suite = "stiff";
        o.scenes = {"builtin:cube?n=2",
                    "builtin:cube?n=2&tx=1e5",
                    "builtin:perpendicular-squares?gap=1e-8",
                    "builtin:parallel-squares?a=1e3&d=1e-3",
                    "data/cube_at_1e6.obj",
                    "data/wall_through_floor.obj",
                    "builtin:hinge?angle=60"};
        return o;
    }
};
using StiffStudy = test::StudyFixture<StiffOptions>;

TEST(StiffSuite, NamesAndAll) {
    const std::vector<std::string> stiff = studySuiteScenes("stiff");
    EXPECT_GE(stiff.size(), 10u);
    for (const std::string& s : stiff) EXPECT_TRUE(isStiffStudyScene(s)) << s;
    EXPECT_EQ(studySuiteScenes("all").size(), studySuiteScenes("default").size() + stiff.size());
    EXPECT_FALSE(isStiffStudyScene("builtin:cube?n=2"));
}

// The stiff sweep: 2 orders per pair method, 2 resolutions per projection, 2 ray counts.
TEST_F(StiffStudy, ReducedSweep) {
    EXPECT_NE(find("builtin:cube?n=2", "contour", 16), nullptr);
    EXPECT_EQ(find("builtin:cube?n=2", "contour", 8), nullptr);
#ifdef FF_WITH_GL
    EXPECT_NE(find("builtin:cube?n=2", "hemicube", 256), nullptr);
    EXPECT_EQ(find("builtin:cube?n=2", "hemicube", 128), nullptr);
#endif
}

// Translation by 1e5 changes no method's error: built-in scenes keep their origin at t and store the
// vertices relative to it, so the GL path's float positions are those of the untranslated scene. The
// same cube read from a file at ~1e6 (re-centred by the reader, ~1e-10 of rounding left in its
// relative coordinates) gives every method the error it has on the built-in cube: measured equal to 3
// digits (the hemicube's pixels see the cube from its centre instead of its corner: 5.963e-4 both).
TEST_F(StiffStudy, TranslationChangesNoError) {
    size_t compared = 0;
    for (const StudyRun& r : result_->runs) {
        if (r.scene != "builtin:cube?n=2") continue;
        const StudyRun* t = find("builtin:cube?n=2&tx=1e5", r.method, r.parameter);
        ASSERT_NE(t, nullptr) << r.method;
        EXPECT_LE(t->maxAbsError, 1.01 * r.maxAbsError + 1e-15) << r.method << ' ' << r.parameter;
        const StudyRun* file = find("data/cube_at_1e6.obj", r.method, r.parameter);
        ASSERT_NE(file, nullptr) << r.method;
        // 1e-9: the file's rounding of F itself. Monte Carlo's receivers come in another order, so they
        // draw other rays: its RMS over 5 seeds of the largest error differs by up to 6% (measured), 25%.
        const double ratio = r.method == "montecarlo" ? 1.25 : 1.01;
        EXPECT_LE(file->maxAbsError, ratio * r.maxAbsError + 1e-9) << r.method << ' ' << r.parameter;
        EXPECT_GE(file->maxAbsError, r.maxAbsError / ratio - 1e-9) << r.method << ' ' << r.parameter;
        ++compared;
    }
    EXPECT_GE(compared, 5u);
}

// At a gap of 1e-8 of the size the contour integral still converges (5e-9 at order 16 measured), while
// quadrature's point-to-point kernel, singular at the near-shared edge, stalls at ~4e-2, and says so.
TEST_F(StiffStudy, NearlyTouchingSquares) {
    const std::string s = "builtin:perpendicular-squares?gap=1e-8";
    const StudyRun* c = find(s, "contour", 16);
    const StudyRun* q = find(s, "quadrature", 16);
    ASSERT_TRUE(c && q);
    EXPECT_LT(c->maxAbsError, 1e-7);
    EXPECT_TRUE(c->warnings.empty()) << c->warnings;
    EXPECT_GT(q->maxAbsError, 1e-2);
    EXPECT_NE(q->warnings.find("quadrature: 1 pair of patches is closer than 1/order"), std::string::npos)
        << q->warnings;
}

// In the closed cube quadrature's row sums exceed 1: the study flags it.
TEST_F(StiffStudy, ClosedRoomWarning) {
    const StudyRun* q = find("builtin:cube?n=2", "quadrature", 4);
    ASSERT_NE(q, nullptr);
    EXPECT_NE(q->warnings.find("closed scene"), std::string::npos) << q->warnings;
    const StudyRun* c = find("builtin:cube?n=2", "contour", 16);
    ASSERT_NE(c, nullptr);
    EXPECT_TRUE(c->warnings.empty()) << c->warnings;
}

// Huge patches very close (1e3 squares 1e-3 apart, F ~ 1): contour is right to 2e-6. The point methods
// used to return 0 silently (an offset of 1e-6 of the scene's size put the eye beyond the opposite
// square). Their offset now follows the clearance, so they see it; but 1e-3 is under 32 float floors of
// coordinates up to 1e3, so they also warn that they may miss part of it (the hemicube loses 2.2e-3 at
// N = 256, measured; Malley's rays 2e-6, the receiver rule's own error).
TEST_F(StiffStudy, HugeAndClose) {
    const std::string s = "builtin:parallel-squares?a=1e3&d=1e-3";
    const StudyRun* c = find(s, "contour", 16);
    ASSERT_NE(c, nullptr);
    EXPECT_LT(c->maxAbsError, 1e-5);
#ifdef FF_WITH_GL
    const StudyRun* h = find(s, "hemicube", 256);
    ASSERT_NE(h, nullptr);
    EXPECT_LT(h->maxAbsError, 1e-2);
    EXPECT_NE(h->warnings.find("closer than float positions resolve"), std::string::npos) << h->warnings;
#endif
#ifdef FF_WITH_EMBREE
    const StudyRun* m = find(s, "montecarlo", 10000);
    ASSERT_NE(m, nullptr);
    EXPECT_LT(m->maxAbsError, 1e-4);
    EXPECT_NE(m->warnings.find("closer than float positions resolve"), std::string::npos) << m->warnings;
#endif
}

// A wall leaning through the floor's plane: the exact and contour methods clip it (contour 1e-14 at order
// 16, measured); every point method stalls at the receiver rule's error (the wall's Gauss points on
// both sides of the floor's plane integrate a row that jumps there: 3.5e-2 with gauss:2), which their
// reciprocity check flags.
TEST_F(StiffStudy, PatchPartlyBehindTheReceiversPlane) {
    const std::string s = "data/wall_through_floor.obj";
    const StudyRun* c = find(s, "contour", 16);
    const StudyRun* floor = find(s, "receivers", 8);
    ASSERT_TRUE(c && floor);
    EXPECT_LT(c->maxAbsError, 1e-12);
    EXPECT_TRUE(c->warnings.empty()) << c->warnings;  // two patches: nothing can occlude
    EXPECT_GT(floor->maxAbsError, 1e-2);
#ifdef FF_WITH_GL
    const StudyRun* h = find(s, "hemicube", 256);
    ASSERT_NE(h, nullptr);
    EXPECT_NEAR(h->maxAbsError, floor->maxAbsError, 0.2 * floor->maxAbsError);
    EXPECT_NE(h->warnings.find("reciprocity error"), std::string::npos) << h->warnings;
#endif
}

// The vertices rule on a 60-degree hinge: receivers at the shared edge's ends. Contour warns about the
// touching pair (3.5e-6 at order 16, algebraic there); the point methods with vertex receivers match the
// vertex rule's own error (measured 9.8e-3) within their resolution, with no eye trouble to report.
TEST_F(StiffStudy, VertexReceiversOnASharedEdge) {
    const std::string s = "builtin:hinge?angle=60";
    const StudyRun* c = find(s, "contour", 16);
    ASSERT_NE(c, nullptr);
    EXPECT_NE(c->warnings.find("contour: 1 pair of patches touches at an angle other than 90"), std::string::npos)
        << c->warnings;
    const StudyRun* floor = nullptr;
    for (const StudyRun& r : result_->runs)
        if (r.scene == s && r.method == "receivers" && r.receivers == "vertices") floor = &r;
    ASSERT_NE(floor, nullptr);
#ifdef FF_WITH_GL
    const StudyRun* h = nullptr;
    for (const StudyRun& r : result_->runs)
        if (r.scene == s && r.method == "hemicube" && r.parameter == 256 && r.receivers == "vertices") h = &r;
    ASSERT_NE(h, nullptr);
    EXPECT_LE(std::abs(h->maxAbsError - floor->maxAbsError), 0.3 / 256 + 1e-3) << h->maxAbsError;
    EXPECT_EQ(h->warnings.find("float"), std::string::npos) << h->warnings;
#endif
}

}  // namespace
}  // namespace ff
