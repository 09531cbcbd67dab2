// Rows over MPI ranks (the only code that includes MPI; optional, FF_WITH_MPI). Under `mpirun -np K`
// every rank loads the scene and builds the same method; rank 0 hands row blocks out one at a time
// to whichever rank asks (it computes blocks itself between requests), gathers the finished blocks
// and pushes them to its sink in row order, so the output is the one a single process writes, byte
// for byte. Methods that compute their whole matrix first (core/matrix_method.h: streams() false) run
// on rank 0 alone and the other ranks wait.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/matrix_method.h"
#include "core/row_sink.h"
#include "core/scene.h"

namespace ff {

// MPI for this process: initialised when it was started by mpirun with more than one rank (Open MPI's
// OMPI_COMM_WORLD_SIZE, or PMI_SIZE), else not touched, so a plain run pays nothing.
class MpiSession {
public:
    MpiSession(int* argc, char*** argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    static int rank();  // 0 without MPI
    static int size();  // 1 without MPI
    // Ends every rank (a rank that failed would leave the others waiting for its rows).
    static void abort(int code);
    // Rank 0's value on every rank (the value given without MPI).
    static uint64_t fromRank0(uint64_t value);
};

struct DistributedStats {
    size_t blocks = 0;
    std::vector<size_t> blocksPerRank;  // rank 0 only
    // Rank 0 only, one per rank: {"rank", "blocks", "fragment" (the method's report over the blocks
    // that rank computed), "warnings"}.
    std::vector<nlohmann::json> rankReports;
};

// Collective: every rank calls it with the same method options, scene and rows. `sink` receives the
// rows on rank 0 only; progress(rows done, rows) is called on rank 0.
DistributedStats runDistributed(MatrixMethod& method, const Scene& scene, RowSink& sink, RowRange rows,
                                const std::function<void(size_t, size_t)>& progress = {});

}  // namespace ff
