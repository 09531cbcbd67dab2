// Small helpers shared by the test suites.
#pragma once
#include <functional>
#include <string>

namespace ff::test {

// |a - b| / |b|, or |a - b| when b == 0.
double relativeError(double a, double b);

struct CommandResult {
    int exitCode = -1;
    std::string out;  // stdout
    std::string err;  // stderr
};
// Runs `command` through /bin/sh with stdin closed; captures stdout and stderr.
CommandResult runCommand(const std::string& command);

// The message of the InputError `f` throws ("(no error)" where it throws none).
std::string inputErrorOf(const std::function<void()>& f);

// A fresh, empty directory under the system temp dir.
std::string makeTempDir(const std::string& prefix);

// The one policy of the tests that need GL: where no context can be had they are skipped with the
// reason, except under CI=true, where they fail (CI must run them: scripts/setup.sh installs Mesa).
bool inCi();
// The CLI's answer when it has no GL: exit 2 with "no headless OpenGL" or "built without the GL
// rasterizers" in its message.
bool noGl(const CommandResult& r);

}  // namespace ff::test

// Skips the test with `reason` (anything streamable), or fails it under CI=true.
#define FF_GL_SKIP(reason)                                                           \
    do {                                                                             \
        if (::ff::test::inCi()) FAIL() << "CI must run the GL tests: " << (reason); \
        GTEST_SKIP() << (reason);                                                    \
    } while (0)
// For a CLI run (CommandResult) that needed GL.
#define FF_SKIP_WITHOUT_GL(r)                       \
    do {                                            \
        if (::ff::test::noGl(r)) FF_GL_SKIP((r).err); \
    } while (0)

namespace ff::test {

}  // namespace ff::test
