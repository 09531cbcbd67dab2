// What a compute run checks about its options before the work, alike for the command line
// (cli/compute_command.cpp) and the Python module (python/): each check names the value by its meaning
// (InputError::ofParameter), and withFlag names the command-line flag that sets it, so both print the
// same message (a Python keyword is its flag in snake_case).
#pragma once
#include <cstddef>
#include <string>

#include "core/error.h"
#include "core/matrix_method.h"
#include "methods/method_factory.h"

namespace ff {

// The options only some methods take: a tolerance (auto, adaptive; `toleranceGiven`: set by the
// caller, so it must be positive) and sparse rows (adaptive).
void checkMethodOptions(const MethodSpec& spec, bool toleranceGiven);

// Rows [first, last) of a scene of n patches, as `text` (A:B) names them: a nonempty part of 0:n.
void checkRows(RowRange rows, size_t n, const std::string& text);

// Dropping the entries below eps (core/truncation.h; 0: keep every entry) needs the whole patch matrix.
void checkDropBelow(double eps, bool bySurface, bool errorOutput, bool resume, bool someRows);

// A library error about a value names its meaning; the message names the flag that sets it
// ("--tolerance: must lie in ..."); other errors as they are (file:line: problem).
std::string withFlag(const InputError& e);

}  // namespace ff
