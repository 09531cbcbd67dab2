#include "support/test_support.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.h"

namespace ff::test {

std::string inputErrorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

double relativeError(double a, double b) {
    const double d = std::abs(a - b);
    return b == 0.0 ? d : d / std::abs(b);
}

static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

CommandResult runCommand(const std::string& command) {
    const std::string dir = makeTempDir("ff-cmd");
    const std::string outPath = dir + "/out", errPath = dir + "/err";
    const std::string full = "(" + command + ") </dev/null >" + outPath + " 2>" + errPath;
    const int status = std::system(full.c_str());
    CommandResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(outPath);
    r.err = slurp(errPath);
    std::filesystem::remove_all(dir);
    return r;
}

std::string makeTempDir(const std::string& prefix) {
    static std::mt19937_64 rng(std::random_device{}());
    for (;;) {
        auto p = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(rng()));
        if (std::filesystem::create_directory(p)) return p.string();
    }
}

bool inCi() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

bool noGl(const CommandResult& r) {
    return r.exitCode == 2 && (r.err.find("no headless OpenGL") != std::string::npos ||
                               r.err.find("built without the GL rasterizers") != std::string::npos);
}

}  // namespace ff::test
