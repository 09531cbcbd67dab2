#include <malloc.h>

#include "cli/commands.h"

int main(int argc, char** argv) {
#ifdef __GLIBC__
    // llvmpipe churns large bin allocations per frame; without these glibc maps and trims them every
    // time (measured: up to 3.4x slower item buffers for 100k-triangle scenes under Mesa llvmpipe).
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
#endif
    return ff::cli::run(argc, argv);
}
