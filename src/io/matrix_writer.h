// Matrix writers, chosen by the file's extension:
//   .csv  N lines of N comma-separated values, 17 significant digits (round-trips binary64)
//   .mtx  Matrix Market "coordinate real general", 1-based, zeros omitted
//   .npy  NumPy format 1.0, '<f8', C order, shape (N, N)
// Each writes to a temporary file beside the target and renames it into place, so a failed run
// leaves no output file. Throws InputError naming the path on an unknown extension or an I/O error.
#pragma once
#include <string>

#include "core/matrix.h"

namespace ff {

enum class MatrixFormat { Csv, MatrixMarket, Npy };

// Throws InputError for an extension other than .csv, .mtx, .npy.
MatrixFormat matrixFormatForPath(const std::string& path);

void writeMatrix(const std::string& path, const Matrix& m);

// Reads back what writeMatrix wrote (used by tests and by tools that chain runs).
Matrix readMatrix(const std::string& path);

// One CSV line, 17 significant digits, no trailing newline.
std::string csvLine(const double* values, size_t count);

}  // namespace ff
