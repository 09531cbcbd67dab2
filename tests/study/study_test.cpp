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

TEST_F(QuickStudy, CsvHasOneFiniteRowPerRun) {
    std::ifstream in(*dir_ + "/study.csv");
    ASSERT_TRUE(in) << *dir_;
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "scene,method,parameter,receivers,seconds,max_abs_error,rms_error,row_sum_deviation,"
                    "reciprocity_error,receiver_rms_error,warnings");
    size_t rows = 0;
    while (std::getline(in, line)) {
        ++rows;
        std::vector<std::string> cells;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) cells.push_back(cell);
        ASSERT_EQ(cells.size(), 11u) << line;  // warnings hold no comma
        EXPECT_EQ(cells[10].front(), '"') << line;
        for (size_t k = 4; k < 10; ++k) {
            const double v = std::stod(cells[k]);
            EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << line;
        }
    }
    EXPECT_EQ(rows, result_->runs.size());
    // per scene: the receiver rule's floor, quadrature and contour 5 orders each; hemicube and plane 4 N
    // each with GL; montecarlo 3 ray counts with Embree
    size_t perScene = 11;
#ifdef FF_WITH_GL
    perScene += 8;
#endif
#ifdef FF_WITH_EMBREE
    perScene += 3;
#endif
    EXPECT_EQ(rows, 3u * perScene);
    std::ifstream json(*dir_ + "/study.json");
    const nlohmann::json j = nlohmann::json::parse(json);
    EXPECT_EQ(j["runs"].size(), rows);
    EXPECT_EQ(j["suite"], "quick");
}

TEST_F(QuickStudy, PlotsExistWhenGnuplotDoes) {
    for (const char* name : {"summary", "builtin_cube_n_2"}) {
        EXPECT_TRUE(std::filesystem::exists(*dir_ + "/" + name + ".gp")) << name;
    }
    if (!result_->plotted) GTEST_SKIP() << "plots not drawn: " << result_->plotNote;
    for (const char* name : {"summary", "builtin_cube_n_2", "builtin_perpendicular_squares",
                             "builtin_parallel_squares_d_0_5"}) {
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
        EXPECT_NE(std::string(e.what()).find("--suite"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace ff
