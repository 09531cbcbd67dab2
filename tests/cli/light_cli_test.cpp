// The executable is the light build and hands the rest to the full CLI, formfactor-full (src/cli/main.cpp):
// it links none of the libraries that are slow to load (statically linked where it can be: none at
// all), runs what it can without the full build, and says clearly when a command needs it and it
// cannot be run.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace ff {
namespace {

const std::string kExe = FF_FORMFACTOR_EXE;

TEST(LightCli, LinksNoneOfTheFullBuildsLibraries) {
    const auto r = test::runCommand("ldd " + kExe + " 2>&1");
    if (r.out.find("not a dynamic executable") != std::string::npos) return;  // static: links nothing
    ASSERT_EQ(r.exitCode, 0) << r.out;
    for (const char* lib : {"embree", "OpenEXR", "hdf5", "libmpi", "tbb", "libGL", "libEGL", "OSMesa"})
        EXPECT_EQ(r.out.find(lib), std::string::npos) << lib << " in\n" << r.out;
}

TEST(LightCli, RunsWithoutTheModuleWhereItCanAndSaysWhenItCannot) {
    const std::string dir = test::makeTempDir("ff-light");
    const std::string noModule = "FF_FULL_CLI=" + dir + "/missing.so ";
    const std::vector<std::string> light = {
        "compute 'builtin:cube?n=2' --method exact --quiet --output " + dir + "/F.csv",
        "compute 'builtin:cube?n=2' --method adaptive --quiet --output " + dir + "/F.mtx",
        "point 'builtin:cube?n=2' --at 0.5,0.5,0 --normal 0,0,1 --method exact", "scenes"};
    for (const std::string& args : light) {
        const auto r = test::runCommand(noModule + kExe + " " + args);
        EXPECT_EQ(r.exitCode, 0) << args << ": " << r.err;
    }
    const std::vector<std::string> full = {
        "compute 'builtin:cube?n=2' --method montecarlo --quiet --output " + dir + "/M.csv",
        "compute 'builtin:cube?n=2' --method=auto --quiet --output " + dir + "/A.csv",
        "compute 'builtin:cube?n=2' --method exact --quiet --output " + dir + "/F.h5", "study --suite quick --quiet",
        "compute 'builtin:cube?n=2' --method hemicube --quiet --output " + dir + "/H.csv", "--version"};
    for (const std::string& args : full) {
        const auto r = test::runCommand(noModule + kExe + " " + args);
        EXPECT_EQ(r.exitCode, 2) << args;
        EXPECT_NE(r.err.find("needs formfactor's full build"), std::string::npos) << args << ": " << r.err;
        EXPECT_NE(r.err.find("missing.so"), std::string::npos) << args << ": " << r.err;
    }
    // With the module, the same commands run (and write what the light build would have).
    const auto mc = test::runCommand(kExe + " compute 'builtin:cube?n=2' --method montecarlo --rays 64 --quiet --output " +
                                     dir + "/M.csv");
    EXPECT_EQ(mc.exitCode, 0) << mc.err;
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ff
