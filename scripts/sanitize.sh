#!/usr/bin/env bash
# The test suites under AddressSanitizer and UBSan: configures build-asan (g++, -DFF_SANITIZE=ON,
# RelWithDebInfo, no benchmarks), builds the suites named and runs them with CTest. Warnings are not
# errors here: scripts/test.sh's own build holds the same sources to that.
#   scripts/sanitize.sh [SUITE...]    e.g. ff_core_tests ff_io_tests; none: every suite
# Any ASan or UBSan report, or a leak, fails the test. LeakSanitizer's suppressions
# (tests/sanitizer/lsan.supp) name third-party libraries only, never formfactor's code.
set -euo pipefail
cd "$(dirname "$0")/.."

launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
mkdir -p build-asan
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFF_SANITIZE=ON -DFF_BUILD_BENCH=OFF \
  "${launcher[@]}" > build-asan/configure.log 2>&1 ||
  { cat build-asan/configure.log; exit 1; }

suites=("$@")
labels=()
if ((${#suites[@]} > 0)); then
  cmake --build build-asan -j 2 --target "${suites[@]}"
  labels=(-L "^($(IFS='|'; echo "${suites[*]}"))\$")
else
  cmake --build build-asan -j 2
fi

# Mesa's EGL driver (swrast_dri.so) is unloaded at eglTerminate with blocks still held by its globals,
# which LeakSanitizer would then report as leaks it cannot name; preloaded, it stays mapped and they are
# reachable. A preload ahead of libasan needs verify_asan_link_order=0.
asan_extra=""
swrast=/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so
if [[ -f $swrast ]] && { ((${#suites[@]} == 0)) || [[ " ${suites[*]} " =~ \ ff_(gl|exr|cli|study)_tests\  ]]; }; then
  export LD_PRELOAD="$swrast${LD_PRELOAD:+:$LD_PRELOAD}"
  asan_extra=":verify_asan_link_order=0"
fi
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1$asan_extra:${ASAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
ctest --test-dir build-asan --output-on-failure -j 2 --timeout 1200 "${labels[@]}"
