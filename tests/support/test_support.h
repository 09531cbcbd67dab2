// Small helpers shared by the test suites.
#pragma once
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

// A fresh, empty directory under the system temp dir.
std::string makeTempDir(const std::string& prefix);

}  // namespace ff::test
