// The vector paths of the analytic kernels (kernelQuadrature, the contour sum): their lanes and
// whether they may run.
#pragma once

#if defined(__x86_64__) && __has_include(<sys/platform/x86.h>)
#include <sys/platform/x86.h>
#define FF_GLIBC_X86_FEATURES 1
#endif

namespace ff {

// Lanes of doubles (GCC/Clang vector extensions: arithmetic and comparisons lane by lane, a
// comparison giving a mask of all-ones or zero per lane), two (SSE2) or four (AVX2).
using Lanes2 = double __attribute__((vector_size(16)));
using Mask2 = long long __attribute__((vector_size(16)));
using Lanes4 = double __attribute__((vector_size(32)));
using Mask4 = long long __attribute__((vector_size(32)));

// AVX2 usable here (the CPU has it and the OS saves its registers). From glibc's record of the
// features where there is one: __builtin_cpu_supports would link libgcc's start-up probe, a dozen
// cpuid instructions more, each a trap to the hypervisor in a VM.
inline bool hasAvx2() {
#if defined(FF_GLIBC_X86_FEATURES)
    static const bool avx2 = CPU_FEATURE_ACTIVE(AVX2);
#elif defined(__x86_64__)
    static const bool avx2 = __builtin_cpu_supports("avx2");
#else
    constexpr bool avx2 = false;
#endif
    return avx2;
}

}  // namespace ff
