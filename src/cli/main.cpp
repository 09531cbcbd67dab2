#include <malloc.h>

#include "cli/commands.h"
#ifdef FF_WITH_MPI
#include "mpi/mpi_rows.h"
#endif

int main(int argc, char** argv) {
#ifdef __GLIBC__
    // llvmpipe churns large bin allocations per frame; without these glibc maps and trims them every
    // time (measured: up to 3.4x slower item buffers for 100k-triangle scenes under Mesa llvmpipe).
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
#endif
#ifdef FF_WITH_MPI
    // Under mpirun with several ranks (else MPI is not touched); a rank that fails ends them all.
    ff::MpiSession mpi(&argc, &argv);
    const int rc = ff::cli::run(argc, argv);
    if (rc != 0 && ff::MpiSession::size() > 1) ff::MpiSession::abort(rc);
    return rc;
#else
    return ff::cli::run(argc, argv);
#endif
}
