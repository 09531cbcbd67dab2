#!/usr/bin/env bash
# The hemicube and Monte Carlo on a city at equal error: both methods' rows against a reference on a
# sample of rows (`compute --rows`, bit for bit the rows of a whole run), the Monte Carlo ray count
# that matches the hemicube's error fitted from the sample, then both methods on the whole city,
# timed, with peak memory.
#   bench/city_equal_error.sh OUT.csv [FORMFACTOR]
# Environment: FACETS (22176), RESOLUTION (128), RECEIVERS (centroid, both methods), REF_RAYS (65536 per
# reference receiver, gauss:8 receivers: 64 points per patch), PYTHON (/usr/bin/python3 with h5py).
# The error of a row is its L1 distance to the reference, sum_j |F_ij - ref_ij| (the share of the
# row's energy put on the wrong patches); the table gives the mean and the largest over the sample
# rows, and the reference's own noise (sum_j of its standard errors) beside it.
set -euo pipefail
out=${1:?usage: bench/city_equal_error.sh OUT.csv [FORMFACTOR]}
ff=${2:-./build/src/formfactor}
facets=${FACETS:-22176}
resolution=${RESOLUTION:-128}
receivers=${RECEIVERS:-centroid}
ref_rays=${REF_RAYS:-65536}
py=${PYTHON:-/usr/bin/python3}
scene="builtin:city?facets=$facets"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

n=$("$ff" compute "$scene" --method exact --rows 0:1 --output "$dir/n.h5" --report "$dir/n.json" --quiet >/dev/null &&
    "$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['patch_count'])" "$dir/n.json")
# Four runs of 24 rows, at 5, 35, 65 and 95 % of the patches (ground, roofs and walls).
ranges=()
for pct in 5 35 65 95; do
  a=$((n * pct / 100))
  ranges+=("$a:$((a + 24))")
done

part() {  # part NAME METHOD-ARGS...: the sample rows of a method, one .h5 per range
  local name=$1
  shift
  local k=0
  for r in "${ranges[@]}"; do
    "$ff" compute "$scene" "$@" --rows "$r" --output "$dir/$name.$k.h5" --quiet
    k=$((k + 1))
  done
}

echo "equal-error: reference (montecarlo, $ref_rays rays, gauss:8) on ${ranges[*]} of $n patches" >&2
part ref --method montecarlo --rays "$ref_rays" --receivers gauss:8
part hemi --method hemicube --resolution "$resolution" --receivers "$receivers"
mc_rays=(256 1024 4096 16384 65536)
for r in "${mc_rays[@]}"; do part "mc$r" --method montecarlo --rays "$r" --receivers "$receivers"; done

errors() {  # errors NAME: "mean_l1 max_l1 max_entry ref_noise" over the sample rows
  "$py" - "$dir" "$1" "${ranges[*]}" <<'PY'
import sys, h5py, numpy as np
d, name, ranges = sys.argv[1], sys.argv[2], sys.argv[3].split()
l1, entry, noise = [], 0.0, []
for k, r in enumerate(ranges):
    first, last = (int(v) for v in r.split(":"))
    ref, got = h5py.File(f"{d}/ref.{k}.h5", "r"), h5py.File(f"{d}/{name}.{k}.h5", "r")
    n = len(ref["indptr"]) - 1
    ra, ga = ref["indptr"][:], got["indptr"][:]
    ri, rd, re = ref["indices"][:], ref["data"][:], ref["error"][:]
    gi, gd = got["indices"][:], got["data"][:]
    for i in range(first, last):
        row = np.zeros(n)
        row[ri[ra[i]:ra[i + 1]]] -= rd[ra[i]:ra[i + 1]]
        row[gi[ga[i]:ga[i + 1]]] += gd[ga[i]:ga[i + 1]]
        l1.append(np.abs(row).sum())
        entry = max(entry, np.abs(row).max())
        noise.append(re[ra[i]:ra[i + 1]].sum())
print(np.mean(l1), np.max(l1), entry, np.mean(noise))
PY
}

read -r h_mean h_max h_entry noise <<<"$(errors hemi)"
fit_x=() fit_y=()
for r in "${mc_rays[@]}"; do
  read -r m _ _ _ <<<"$(errors "mc$r")"
  fit_x+=("$r")
  fit_y+=("$m")
  echo "equal-error: montecarlo $r rays: mean row L1 $m (hemicube N=$resolution: $h_mean)" >&2
done
# Rays for the hemicube's mean error: Monte Carlo's error is its receivers' bias (the same centroid
# bias as the hemicube's, with the same receivers) and its noise, err(R)^2 = B^2 + C^2 R^(-2a): B^2 and
# C^2 by least squares for each a in [0.3, 1.2], the best fit kept, solved for the hemicube's error and
# rounded up to a square (the jittered grid's size). Where the hemicube's error is below B, no ray
# count reaches it: the largest count of the sample is used and the table says so.
rays=$("$py" - "$h_mean" "${fit_x[*]}" "${fit_y[*]}" <<'PY'
import sys, math, numpy as np
target = float(sys.argv[1])
R = np.array([float(v) for v in sys.argv[2].split()])
e = np.array([float(v) for v in sys.argv[3].split()])
best = None
for a in np.linspace(0.3, 1.2, 91):
    A = np.stack([np.ones_like(R), R ** (-2 * a)], axis=1)
    coef, *_ = np.linalg.lstsq(A, e ** 2, rcond=None)
    if coef[0] < 0 or coef[1] <= 0:
        continue
    res = np.sum((np.sqrt(np.maximum(A @ coef, 1e-300)) / e - 1) ** 2)
    if best is None or res < best[0]:
        best = (res, a, coef)
if best is None or target ** 2 <= best[2][0]:
    print(int(R.max()))
else:
    _, a, (b2, c2) = best
    r = (c2 / (target ** 2 - b2)) ** (1 / (2 * a))
    s = math.ceil(math.sqrt(max(r, 1.0)))
    print(s * s)
PY
)
part mcfit --method montecarlo --rays "$rays" --receivers "$receivers"
read -r m_mean m_max m_entry _ <<<"$(errors mcfit)"

whole() {  # whole ARGS...: "wall_s peak_rss_mib nonzeros" of the whole city to .h5
  local start end
  start=$(date +%s.%N)
  "$ff" compute "$scene" "$@" --output "$dir/whole.h5" --report "$dir/whole.json" --quiet
  end=$(date +%s.%N)
  "$py" -c "import json,sys; r=json.load(open(sys.argv[1])); print(round(float(sys.argv[3])-float(sys.argv[2]),2), round(r['peak_rss_bytes']/2**20,1), r['nonzeros'])" \
    "$dir/whole.json" "$start" "$end"
}
echo "equal-error: whole city, hemicube N=$resolution and montecarlo $rays rays" >&2
read -r h_wall h_rss h_nnz <<<"$(whole --method hemicube --resolution "$resolution" --receivers "$receivers")"
read -r m_wall m_rss m_nnz <<<"$(whole --method montecarlo --rays "$rays" --receivers "$receivers")"

echo "facets,patches,sample_rows,reference,reference_noise_l1,method,args,mean_row_l1_error,max_row_l1_error,max_entry_error,wall_s,peak_rss_mib,nonzeros" > "$out"
sample=$((24 * ${#ranges[@]}))
ref="montecarlo $ref_rays rays gauss:8"
echo "$facets,$n,$sample,$ref,$noise,hemicube,N=$resolution $receivers,$h_mean,$h_max,$h_entry,$h_wall,$h_rss,$h_nnz" >> "$out"
echo "$facets,$n,$sample,$ref,$noise,montecarlo,$rays rays $receivers,$m_mean,$m_max,$m_entry,$m_wall,$m_rss,$m_nnz" >> "$out"
cat "$out"
