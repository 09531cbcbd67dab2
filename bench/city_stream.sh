#!/usr/bin/env bash
# City scenes to disk: `formfactor compute builtin:city?facets=F --method METHOD ... --output X.h5`, one
# run per F, with wall time, peak RSS, nonzeros and bytes per nonzero in the file.
#   bench/city_stream.sh OUT.csv [FORMFACTOR] [METHOD ARGS...]
#   e.g. bench/city_stream.sh bench/results/city_stream.csv ./build/src/formfactor
#        FACETS="1000 22176" bench/city_stream.sh out.csv ./build/src/formfactor --method montecarlo --rays 1024
# Defaults: FACETS="1000 4000 22176", the hemicube at N = 128 with centroid receivers. PROGRESS=1 shows
# each run's progress on stderr.
set -euo pipefail
out=${1:?usage: bench/city_stream.sh OUT.csv [FORMFACTOR] [METHOD ARGS...]}
ff=${2:-./build/src/formfactor}
shift $(($# >= 2 ? 2 : 1))
method=("$@")
((${#method[@]} > 0)) || method=(--method hemicube --resolution 128 --receivers centroid)
facets=${FACETS:-1000 4000 22176}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
echo "facets,patches,method,args,wall_s,compute_s,peak_rss_mib,nonzeros,nonzeros_per_row,file_bytes,bytes_per_nonzero,min_row_sum,max_row_sum" > "$out"
for f in $facets; do
  start=$(date +%s.%N)
  "$ff" compute "builtin:city?facets=$f" "${method[@]}" --output "$dir/F.h5" --report "$dir/r.json" $([[ -n "${PROGRESS:-}" ]] || echo --quiet)
  end=$(date +%s.%N)
  python3 - "$dir/r.json" "$f" "$start" "$end" "${method[*]}" >> "$out" <<'PY'
import json, sys
sys.argv[3] = str(float(sys.argv[4]) - float(sys.argv[3]))
sys.argv[4] = sys.argv[5]
r = json.load(open(sys.argv[1]))
n, nnz, size = r["patch_count"], r["nonzeros"], r["stream"]["file_bytes"]
print(",".join(str(x) for x in [sys.argv[2], n, r["method"], '"' + sys.argv[4] + '"', round(float(sys.argv[3]), 2),
      round(r["timings_s"]["compute"], 2), round(r["peak_rss_bytes"] / 2**20, 1), nnz, round(nnz / n, 1), int(size),
      round(size / max(nnz, 1), 2), r["row_sum"]["min"], r["row_sum"]["max"]]))
PY
  tail -1 "$out"
done
