// A study run once per test suite into a temporary folder, shared by the suite's tests.
// Options supplies `static StudyOptions make()` (the folder is filled in here) and `kPrefix`.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "study/study.h"
#include "support/test_support.h"

namespace ff::test {

template <class Options>
class StudyFixture : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new std::string(makeTempDir(Options::kPrefix));
        StudyOptions o = Options::make();
        o.outputDir = *dir_;
        result_ = new StudyResult(runStudy(o));
    }
    static void TearDownTestSuite() {
        std::filesystem::remove_all(*dir_);
        delete result_;
        delete dir_;
    }
    // The run of (scene, method, parameter), or nullptr.
    static const StudyRun* find(const std::string& scene, const std::string& method, double parameter) {
        for (const StudyRun& r : result_->runs)
            if (r.scene == scene && r.method == method && r.parameter == parameter) return &r;
        return nullptr;
    }
    static inline std::string* dir_ = nullptr;
    static inline StudyResult* result_ = nullptr;
};

}  // namespace ff::test
