#!/usr/bin/env bash
# Builds the libFuzzer targets (build-fuzz: clang, -DFF_FUZZ=ON, ASan and UBSan) and runs each for a
# fixed number of executions over a copy of its seed corpus, so tests/fuzz/corpus/ never changes.
#   scripts/fuzz.sh [EXECUTIONS [READER...]]    EXECUTIONS per target (default 100000); READER: obj vs3 exr stl bc materials
# Each run's corpus, log and any reproducer (crash-*, leak-*, timeout-*, oom-*) stay in
# build-fuzz/runs/<time>/<reader>/; replay one with build-fuzz/tests/fuzz/ff_fuzz_<reader> FILE.
# Exits 1 when a target found something, after running the others.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-100000}
shift || true

launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
mkdir -p build-fuzz
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DFF_FUZZ=ON \
  "${launcher[@]}" > build-fuzz/configure.log 2>&1 || { cat build-fuzz/configure.log; exit 1; }
cmake --build build-fuzz --target ff_fuzz -j 2

readers=("$@")
if ((${#readers[@]} == 0)); then
  for bin in build-fuzz/tests/fuzz/ff_fuzz_*; do readers+=("${bin##*/ff_fuzz_}"); done
fi

# Inputs longer than the seeds gain little: text scenes of a few dozen faces, STL of ~80 triangles,
# EXR dumps of up to 16 kB (the golden plane N=32 is 10 kB).
max_len() {
  case "$1" in
    exr) echo 16384 ;;
    *) echo 4096 ;;
  esac
}

out="build-fuzz/runs/$(date +%Y%m%d-%H%M%S)"
failed=()
for reader in "${readers[@]}"; do
  bin="build-fuzz/tests/fuzz/ff_fuzz_$reader"
  [[ -x $bin ]] || { echo "fuzz: no target $bin (readers built: see build-fuzz/tests/fuzz/)" >&2; exit 1; }
  dir="$out/$reader"
  mkdir -p "$dir"
  cp -r "tests/fuzz/corpus/$reader" "$dir/corpus"
  dict=()
  if [[ -f tests/fuzz/$reader.dict ]]; then dict=(-dict="tests/fuzz/$reader.dict"); fi
  start=$SECONDS
  status=0
  "$bin" -runs="$runs" -max_len="$(max_len "$reader")" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    "${dict[@]}" -artifact_prefix="$dir/" "$dir/corpus" > "$dir/log" 2>&1 || status=$?
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
  echo "fuzz: $reader: ${executions:-?} executions in $((SECONDS - start)) s, corpus" \
    "$(ls "$dir/corpus" | wc -l) files, exit $status"
  if ((status != 0)); then
    failed+=("$reader")
    grep -E "^==[0-9]+==ERROR|runtime error|FF_CHECK|terminate|Test unit written" "$dir/log" | head -20 >&2 || true
    echo "fuzz: $reader: full log $dir/log" >&2
  fi
done
if ((${#failed[@]} > 0)); then
  echo "fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
