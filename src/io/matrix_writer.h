// Matrix writers, chosen by the file's extension:
//   .csv  N lines of N comma-separated values, each the shortest decimal that reads back to the same binary64
//   .mtx  Matrix Market "coordinate real general", 1-based, zeros omitted
//   .npy  NumPy format 1.0, '<f8', C order, shape (N, N)
//   view3d View3D's text output (io/view3d_file.h: header, areas, F, emissivities); no extension of its
//         own (View3D users name the file as they like), so only chosen by name (--output-format view3d)
// Each writes to a temporary file beside the target and renames it into place, so a failed run
// leaves no output file. Throws InputError naming the path on an unknown extension or an I/O error.
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "core/matrix.h"

namespace ff {

enum class MatrixFormat { Csv, MatrixMarket, Npy, View3D };

// Throws InputError for an extension other than .csv, .mtx, .npy.
MatrixFormat matrixFormatForPath(const std::string& path);

// "csv", "mtx", "npy" or "view3d"; throws InputError(option, 0, ...) for anything else.
MatrixFormat matrixFormatFromName(const std::string& name, const std::string& option);

void writeMatrix(const std::string& path, const Matrix& m);

// In an explicit format. View3D's file also carries each row's area (required) and emissivity (empty:
// kVs3DefaultEmissivity, io/vs3_writer.h); the other formats ignore both.
void writeMatrix(const std::string& path, const Matrix& m, MatrixFormat format, std::span<const double> areas = {},
                 std::span<const double> emissivities = {});

// From the nonzeros alone (memory: one row at a time beyond them): .mtx lists them, .csv and .npy write
// each row in full. The View3D format is refused (InputError naming the path): its post-processing
// needs the dense matrix.
void writeMatrix(const std::string& path, const SparseMatrix& m, MatrixFormat format);

// Reads back what writeMatrix wrote (used by tests and by tools that chain runs).
Matrix readMatrix(const std::string& path);
Matrix readMatrix(const std::string& path, MatrixFormat format);

// One CSV line, shortest round-trip decimals, no trailing newline.
std::string csvLine(const double* values, size_t count);

// Matrix Market as every writer of it here writes it (the dense and sparse writers and the streamed
// output of io/stream_writer.h, so that they give the same bytes): the header with its size line,
// and one entry line "i j value" (0-based in, 1-based out, the shortest round-trip decimal).
std::string matrixMarketHeader(size_t n, uint64_t nonzeros);
void appendMatrixMarketEntry(std::string& out, size_t i, size_t j, double value);

}  // namespace ff
