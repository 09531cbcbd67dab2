// formfactor's entry points. The executable is the light build (FF_LIGHT_BUILD: no GL, Embree,
// OpenEXR, HDF5, MPI or study, whose shared libraries take ~30 ms to load and relocate on every start);
// a command that needs one of them goes on, with the same arguments, in the full CLI, the executable
// formfactor-full next to it (FF_FULL_BUILD), which it runs in its own place (execv). Commands whose
// flags show they need the full build go there at once; any other that finds it needs it
// (NeedsFullBuild, core/error.h) before doing anything is handed over then.
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cli/commands.h"
#include "core/error.h"
#ifdef FF_WITH_MPI
#include "mpi/mpi_rows.h"
#endif

namespace {

void tuneMalloc() {
#ifdef __GLIBC__
    // llvmpipe churns large bin allocations per frame; without these glibc maps and trims them every
    // time (measured: up to 3.4x slower item buffers for 100k-triangle scenes under Mesa llvmpipe).
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
#endif
}

}  // namespace

#ifdef FF_FULL_BUILD

int main(int argc, char** argv) {
    tuneMalloc();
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

#else

// The start of the executable's image and the end of its code (GNU ld's default linker script).
extern "C" char __executable_start, etext;

namespace {

bool endsWith(const std::string& s, const char* suffix) {
    const size_t n = std::strlen(suffix);
    return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

// Whether the light build can run this command line: a command it has, no help or version text (they
// list the full build's layers), no .h5 or .exr file, no method of the full build, not under mpirun.
bool fitsLight(int argc, char** argv) {
    for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
        const char* v = std::getenv(size);
        if (v && std::atoi(v) > 1) return false;
    }
    if (argc < 2) return false;
    static const char* const commands[] = {"compute", "point", "view3d", "convert", "scenes", "solve", "render"};
    bool known = false;
    for (const char* c : commands) known = known || std::strcmp(argv[1], c) == 0;
    if (!known) return false;
    for (int k = 2; k < argc; ++k) {
        const std::string arg = argv[k];
        if (arg == "--help" || arg == "-h" || arg == "--version" || arg.rfind("--dump-item-buffers", 0) == 0)
            return false;
        if (endsWith(arg, ".h5") || endsWith(arg, ".exr")) return false;
        std::string method;
        if (arg == "--method" && k + 1 < argc) method = argv[k + 1];
        if (arg.rfind("--method=", 0) == 0) method = arg.substr(9);
        if (method == "montecarlo" || method == "contour+visibility" || method == "auto" || method == "hemicube" ||
            method == "plane")
            return false;
    }
    return true;
}

// The executable's code mapped at once (MADV_POPULATE_READ, Linux 5.14 on; an older kernel refuses it
// and nothing changes): on this VM each first touch of a code page is a fault of its own, a few µs
// each, where one call maps every page of the text (read from disk where the page cache lacks it:
// once after a boot, 3.8 MB). A small run's faults 106 -> 81;
// start to exit after 50 ms of idle, the 2-surface file 3.12 -> 2.69 ms, test4.vs3 4.85 -> 4.60 ms,
// the k=4 cube 6.06 -> 5.38 ms (run back to back 0.04-0.36 ms faster).
void mapCode() {
#ifdef MADV_POPULATE_READ
    const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
    const uintptr_t begin = reinterpret_cast<uintptr_t>(&__executable_start) & ~(page - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(&etext) + page - 1) & ~(page - 1);
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_READ);
#endif
}

// Runs the full CLI beside this executable in this process's place (FF_FULL_CLI names another); returns
// only when it cannot.
int runFull(char** argv) {
    std::string path;
    if (const char* override = std::getenv("FF_FULL_CLI")) {
        path = override;
    } else {
        char self[4096];
        const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        if (n > 0) {
            self[n] = '\0';
            path = self;
            path = path.substr(0, path.rfind('/') + 1);
        }
        path += "formfactor-full";
    }
    std::fflush(nullptr);
    execv(path.c_str(), argv);
    std::fprintf(stderr, "error: this command needs formfactor's full build (%s), which could not be run: %s\n",
                 path.c_str(), std::strerror(errno));
    return 2;
}

// The command's exit status, then the process ends without running the static destructors (the
// Gauss rule cache's 257 rules, the threads' scratch buffers, the locale's facets: ~0.7% of a small
// file's run, all memory the kernel takes back anyway): every output is closed by then.
[[noreturn]] void exitNow(int rc) {
    std::fflush(nullptr);
    std::_Exit(rc);
}

}  // namespace

// mapCode runs from .preinit_array, before the static constructors (the locale's facets, iostreams,
// CLI11's validators), whose code would otherwise fault in page by page first: a k=4 cube room's run
// takes 114 faults instead of 121, test4.vs3's 67 instead of 77 (start to exit ~0.1 ms less).
__attribute__((used, section(".preinit_array"))) static void (*const kMapCodeFirst)() = mapCode;

int main(int argc, char** argv) {
    tuneMalloc();
    if (!fitsLight(argc, argv)) exitNow(runFull(argv));
    try {
        exitNow(ff::cli::run(argc, argv));
    } catch (const ff::NeedsFullBuild&) {
        exitNow(runFull(argv));
    }
}

#endif
