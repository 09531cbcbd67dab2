// The HDF5 form of a streamed matrix (the only code that includes HDF5; optional, FF_WITH_HDF5).
// Layout (compressed sparse rows, as scipy.sparse.csr_matrix((data, indices, indptr)) takes it):
//   /indptr   uint64 [N+1]   row i's entries are [indptr[i], indptr[i+1])
//   /indices  uint32 [nnz]   their columns, increasing within a row
//   /data     float64 [nnz]  F_ij
//   /error    float64 [nnz]  the method's stated error of each entry (only where it states one)
//   /areas    float64 [N]    A_i (subsurface bases: their net areas)
// Root attributes: format "csr", shape [N, N], nonzeros, convention, formfactor_version, and the run's
// identity as JSON text ("identity": method, options, scene source and hash, rows per block) with its
// method, scene_source and scene_hash also as attributes of their own. Datasets over 64 Ki entries are
// chunked with shuffle and deflate (level 1).
#pragma once
#include <string>
#include <vector>

#include "core/matrix.h"
#include "io/stream_writer.h"

namespace ff {

// Assembles PATH from a finished stream's parts (through PATH.tmp, renamed into place).
void writeHdf5Matrix(const StreamParts& parts);

struct Hdf5Matrix {
    SparseMatrix f;
    std::vector<double> error;  // parallel to f.value, empty when the file has none
    std::vector<double> areas;
    std::string identity;       // the JSON text of the root attribute
};
// Reads what writeHdf5Matrix wrote; InputError naming the path for anything else.
Hdf5Matrix readHdf5Matrix(const std::string& path);

std::string hdf5Version();

}  // namespace ff
