// Small helpers shared by the test suites.
#pragma once
#include <string>

namespace ff::test {

// True in an ASan build (scripts/sanitize.sh): the few tests that bound a time keep only their
// printout there, since instrumented loads and stores run several times slower.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// |a - b| / |b|, or |a - b| when b == 0.
double relativeError(double a, double b);

struct CommandResult {
    int exitCode = -1;
    std::string out;  // stdout
    std::string err;  // stderr
};
// Runs `command` through /bin/sh with stdin closed; captures stdout and stderr.
CommandResult runCommand(const std::string& command);

// A fresh, empty directory under the system temp dir.
std::string makeTempDir(const std::string& prefix);

}  // namespace ff::test
