#!/usr/bin/env bash
# Builds with warnings as errors and runs the whole test suite through CTest; then some suites under
# ASan and UBSan and a short run of every fuzz target.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DFF_WARNINGS_AS_ERRORS=ON
ctest --test-dir build --output-on-failure -j 2 --timeout 600
# Under ASan and UBSan, the readers, scenes, View3D's pipeline, item buffers and their reduction (core,
# io, raster): they build ff::core, ff::analytic, ff::io, ff::view3d and ff::raster once more and run
# in half a minute. analytic's tests take 67 s more under ASan, rays builds ff::rays again, cli, exr
# and study build every library again and gl runs Mesa:
# scripts/sanitize.sh with no argument runs them all (514 tests, about 4 minutes once built).
bash scripts/sanitize.sh ff_core_tests ff_io_tests ff_raster_tests
bash scripts/fuzz.sh 20000
