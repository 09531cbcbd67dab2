// The quick suite of the accuracy study, run once, and the shape of its results: errors fall with
// resolution as each method's law says. Margins below are measured on the quick suite (README).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/error.h"
#include "study/study.h"
#include "study/study_fixture.h"
#include "support/test_support.h"

namespace ff {
namespace {

struct QuickOptions {
    static constexpr const char* kPrefix = "ff-study";
    static StudyOptions make() {
        StudyOptions o;
        o.suite = "quick";
        return o;
    }
};
using QuickStudy = test::StudyFixture<QuickOptions>;

#ifdef FF_WITH_GL
// The 1/N law predicts 8 from N = 16 to 128; measured 8.8 (parallel-squares), 9.8 (cube n=2) and 18.5
// (perpendicular-squares) with gauss:2 receivers on llvmpipe. Asserted: half the prediction, since the
// aliasing error of one N is one draw of a pattern, not a mean.
constexpr double kHemicubeFactor = 4.0;
#endif

// The quick suite's scenes where nothing can occlude (the fourth, the blocker, has its own tests).
const char* const kScenes[] = {"builtin:cube?n=2", "builtin:perpendicular-squares", "builtin:parallel-squares?d=0.5"};

TEST_F(QuickStudy, HemicubeErrorFallsWithResolution) {
#ifndef FF_WITH_GL
    GTEST_SKIP() << "built without GL: no hemicube";
#else
    for (const char* scene : kScenes) {
        const StudyRun* coarse = find(scene, "hemicube", 16);
        const StudyRun* fine = find(scene, "hemicube", 128);
        ASSERT_TRUE(coarse && fine) << scene;
        EXPECT_LT(fine->maxAbsError * kHemicubeFactor, coarse->maxAbsError) << scene;
    }
#endif
}

TEST_F(QuickStudy, QuadratureErrorFallsWithOrderOnSeparatedScene) {
    const std::string scene = "builtin:parallel-squares?d=0.5";
    double previous = INFINITY;
    for (int order : {1, 2, 4, 8}) {
        const StudyRun* r = find(scene, "quadrature", order);
        ASSERT_TRUE(r) << order;
        EXPECT_LT(r->maxAbsError, previous) << "order " << order;
        previous = r->maxAbsError;
    }
    EXPECT_LT(previous, 1e-6);
}

TEST_F(QuickStudy, MonteCarloErrorFallsPerDecadeOfRays) {
#ifndef FF_WITH_EMBREE
    GTEST_SKIP() << "built without Embree: no montecarlo";
#else
    // Jittered sampling: ~N^-3/4, a factor 5.6 per decade. Against the exact rows at the same gauss:2
    // receivers (the rule's own error, ~1e-4 RMS, would floor the total) and RMS over 5 seeds, measured
    // per decade 3.5 to 10.4 (100 -> 1000 -> 10000 rays; fixed seeds, so deterministic). Asserted: 3.
    for (const char* scene : kScenes) {
        for (int rays : {100, 1000}) {
            const StudyRun* a = find(scene, "montecarlo", rays);
            const StudyRun* b = find(scene, "montecarlo", rays * 10);
            ASSERT_TRUE(a && b) << scene;
            EXPECT_GT(a->receiverRmsError / b->receiverRmsError, 3.0) << scene << " rays " << rays;
        }
    }
#endif
}

// One CSV line into cells, honouring double quotes (warnings and notes may hold commas).
std::vector<std::string> csvCells(const std::string& line) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (char c : line) {
        if (c == '"') quoted = !quoted;
        if (c == ',' && !quoted) cells.emplace_back();
        else cells.back() += c;
    }
    return cells;
}

TEST_F(QuickStudy, CsvHasOneFiniteRowPerRun) {
    std::ifstream in(*dir_ + "/study.csv");
    ASSERT_TRUE(in) << *dir_;
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "scene,method,parameter,receivers,seconds,max_abs_error,rms_error,row_sum_deviation,"
                    "reciprocity_error,receiver_rms_error,reference_error,warnings,note");
    size_t rows = 0;
    while (std::getline(in, line)) {
        ++rows;
        const std::vector<std::string> cells = csvCells(line);
        ASSERT_EQ(cells.size(), 13u) << line;
        EXPECT_EQ(cells[11].front(), '"') << line;
        EXPECT_EQ(cells[12].front(), '"') << line;
        for (size_t k = 4; k < 11; ++k) {
            const double v = std::stod(cells[k]);
            EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << line;
        }
    }
    EXPECT_EQ(rows, result_->runs.size());
    // Per scene where nothing can occlude: the receiver rule's floor, exact, quadrature and contour 5
    // orders each, adaptive and auto at 3 tolerances each; hemicube and plane 4 N each with GL; montecarlo 3 ray counts
    // with Embree. The blocker (patches hide others): the floors of gauss:2, 4 and 8, exact,
    // quadrature and contour, adaptive, auto; with GL hemicube and plane 4 N × 3 rules; with Embree
    // contour+visibility K = 2..32 and montecarlo 7 runs.
    size_t open = 1 + 1 + 10 + 3 + 3, occluded = 3 + 1 + 10 + 3 + 3;
#ifdef FF_WITH_GL
    open += 8;
    occluded += 24;
#endif
#ifdef FF_WITH_EMBREE
    open += 3;
    occluded += 5 + 7;  // montecarlo: gauss:2 at 1e2..1e4, gauss:4 and gauss:8 at 1e2 and 1e3 (quick)
#endif
    EXPECT_EQ(rows, 3u * open + occluded);
    std::ifstream json(*dir_ + "/study.json");
    const nlohmann::json j = nlohmann::json::parse(json);
    EXPECT_EQ(j["runs"].size(), rows);
    EXPECT_EQ(j["suite"], "quick");
    ASSERT_EQ(j["references"].size(), 4u);
    for (const auto& r : j["references"]) EXPECT_LT(r["stated_error"].get<double>(), 1e-6) << r.dump();
}

// The blocker's reference (shadow clipping) states its own error, and contour+visibility at K = 32,
// ray cast, agrees within its own O(1/K) error: measured 5.9e-4 (contour+visibility's error against
// the closed form is the same; tests/mc). Asserted: 2e-3.
// auto's promise: where its plan says the tolerance is met, the run meets it (against the reference,
// whose stated error is added), and the study's check of its cost (kAutoCostSlack times the cheapest
// single run that met the tolerance, plus kAutoCostFloorSeconds) found nothing to say. Where the plan
// says no candidate is predicted to meet the tolerance, a single run may still have met it on this
// scene by luck the scene-independent tables cannot see (the blocker at 1e-3: Monte Carlo with gauss:8
// receivers, 8.7e-4, where the tables' gauss:8 floor, from the Cornell box, is 7.4e-3); the study's
// warnings column reports that cost, the test does not assert it.
// (One test for both: under CTest every test of this fixture runs the quick suite in its own process.)
TEST_F(QuickStudy, OccludedReferenceAndAuto) {
    const StudyReference* ref = nullptr;
    for (const StudyReference& r : result_->references)
        if (r.scene == "builtin:blocker?h=0.4&z=1.5") ref = &r;
    ASSERT_TRUE(ref);
    EXPECT_LT(ref->statedError, 1e-6);
#ifdef FF_WITH_EMBREE
    EXPECT_EQ(ref->crossCheckMethod, "contour+visibility K=32");
    EXPECT_GE(ref->crossCheckDifference, 0.0);
    EXPECT_LT(ref->crossCheckDifference, 2e-3);
#endif
    // The unoccluded methods are told to ignore visibility there, and it shows.
    const StudyRun* exact = find("builtin:blocker?h=0.4&z=1.5", "exact", 0);
    ASSERT_TRUE(exact);
    EXPECT_NE(exact->warnings.find("ignores visibility"), std::string::npos);
    EXPECT_GT(exact->maxAbsError, 0.05);  // the hidden part of F(floor -> target): 0.0736

    size_t checked = 0;
    for (const StudyRun& r : result_->runs) {
        if (r.method != "auto") continue;
        ++checked;
        if (r.note.find("none predicted to meet") != std::string::npos) continue;
        EXPECT_LE(r.maxAbsError + r.referenceError, r.parameter) << r.scene << " T=" << r.parameter;
        // auto's cost against the cheapest single run is the study's check (its warnings, the cost
        // table), not asserted here: it is a timing, and under CTest's two jobs the blocker's 2 ms
        // runs took 6 ms (tests assert no timings; the benchmarks and the study report them).
    }
    EXPECT_EQ(checked, 3u * 4u);
    // Where nothing can occlude every tolerance is promised; on the blocker 1e-2 is (the finer ones
    // need contour+visibility beyond K = 32, which no built method reaches: stated in the note).
    const StudyRun* blocker = find("builtin:blocker?h=0.4&z=1.5", "auto", 1e-2);
    ASSERT_TRUE(blocker);
#if defined(FF_WITH_EMBREE) || defined(FF_WITH_GL)
    EXPECT_EQ(blocker->note.find("none predicted"), std::string::npos) << blocker->note;
#endif
}

TEST_F(QuickStudy, CostTableAndPlotsExist) {
    std::ifstream in(*dir_ + "/cost_table.md");
    ASSERT_TRUE(in);
    std::stringstream text;
    text << in.rdbuf();
    for (const char* m : {"| exact", "| contour", "| auto"}) EXPECT_NE(text.str().find(m), std::string::npos) << m;
    EXPECT_TRUE(std::filesystem::exists(*dir_ + "/cost_table.csv"));
    for (const char* name : {"summary", "builtin_cube_n_2"}) {
        EXPECT_TRUE(std::filesystem::exists(*dir_ + "/" + name + ".gp")) << name;
    }
    if (!result_->plotted) GTEST_SKIP() << "plots not drawn: " << result_->plotNote;
    for (const char* name : {"summary", "builtin_cube_n_2", "builtin_perpendicular_squares",
                             "builtin_parallel_squares_d_0_5", "builtin_blocker_h_0_4_z_1_5"}) {
        for (const char* ext : {".png", ".svg"}) {
            EXPECT_GT(std::filesystem::file_size(*dir_ + "/" + name + ext), 1000u) << name << ext;
        }
    }
}

TEST(Study, BadSuiteIsAnInputError) {
    try {
        studySuiteScenes("huge");
        FAIL() << "no throw";
    } catch (const InputError& e) {
        EXPECT_EQ(e.parameter(), "suite") << e.what();  // the CLI names it --suite (tests/cli)
    }
}

}  // namespace
}  // namespace ff
