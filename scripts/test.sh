#!/usr/bin/env bash
# Builds with warnings as errors and runs the whole test suite through CTest; then some suites under
# ASan and UBSan and a short run of every fuzz target.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DFF_WARNINGS_AS_ERRORS=ON
ctest --test-dir build --output-on-failure -j 2 --timeout 600
# Under ASan and UBSan, the suites that need neither the formfactor program nor GL: they build ff::core,
# ff::itembuffer and ff::rays once more, where cli, exr and study would build every library again and
# gl runs Mesa (scripts/sanitize.sh with no argument runs them all).
bash scripts/sanitize.sh ff_core_tests ff_analytic_tests ff_io_tests ff_raster_tests ff_mc_tests
bash scripts/fuzz.sh 20000
