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
        o.scenes = {"builtin:cube?n=2", "builtin:cube?n=2&tx=1e5", "builtin:perpendicular-squares?gap=1e-8",
                    "builtin:parallel-squares?a=1e3&d=1e-3"};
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
// vertices relative to it, so the GL path's float positions are those of the untranslated scene.
TEST_F(StiffStudy, TranslationChangesNoError) {
    size_t compared = 0;
    for (const StudyRun& r : result_->runs) {
        if (r.scene != "builtin:cube?n=2") continue;
        const StudyRun* t = find("builtin:cube?n=2&tx=1e5", r.method, r.parameter);
        ASSERT_NE(t, nullptr) << r.method;
        EXPECT_LE(t->maxAbsError, 1.01 * r.maxAbsError + 1e-15) << r.method << ' ' << r.parameter;
        ++compared;
    }
    EXPECT_GE(compared, 5u);
}

// At a gap of 1e-8 of the size the contour integral still converges (5e-9 at order 16 measured), while
// quadrature's point-to-point kernel, singular at the near-shared edge, stalls at ~4e-2 and says nothing.
TEST_F(StiffStudy, NearlyTouchingSquares) {
    const std::string s = "builtin:perpendicular-squares?gap=1e-8";
    const StudyRun* c = find(s, "contour", 16);
    const StudyRun* q = find(s, "quadrature", 16);
    ASSERT_TRUE(c && q);
    EXPECT_LT(c->maxAbsError, 1e-7);
    EXPECT_GT(q->maxAbsError, 1e-2);
    EXPECT_TRUE(q->warnings.empty()) << q->warnings;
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

// Huge patches very close (1e3 squares 1e-3 apart, F ~ 1): contour is right to 2e-6; the point methods
// return 0 (their offsets, relative to the scene's size, put the opposite square out of reach) and no
// self-check notices (an open scene may have any row sum below 1).
TEST_F(StiffStudy, HugeAndClose) {
    const std::string s = "builtin:parallel-squares?a=1e3&d=1e-3";
    const StudyRun* c = find(s, "contour", 16);
    ASSERT_NE(c, nullptr);
    EXPECT_LT(c->maxAbsError, 1e-5);
#ifdef FF_WITH_GL
    const StudyRun* h = find(s, "hemicube", 256);
    ASSERT_NE(h, nullptr);
    EXPECT_GT(h->maxAbsError, 0.9);
    EXPECT_TRUE(h->warnings.empty()) << h->warnings;
#endif
#ifdef FF_WITH_EMBREE
    const StudyRun* m = find(s, "montecarlo", 10000);
    ASSERT_NE(m, nullptr);
    EXPECT_GT(m->maxAbsError, 0.9);
#endif
}

}  // namespace
}  // namespace ff
