#pragma once
namespace ff::cli {
// Parses the command line and runs one command. Returns the process exit code:
// 0 success, 2 bad input or bad options (message on stderr), 1 an unexpected internal error.
int run(int argc, char** argv);
}  // namespace ff::cli
