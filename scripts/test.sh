#!/usr/bin/env bash
# Builds with warnings as errors and runs the whole test suite through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DFF_WARNINGS_AS_ERRORS=ON
ctest --test-dir build --output-on-failure -j 2 --timeout 600
