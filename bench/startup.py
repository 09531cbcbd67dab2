#!/usr/bin/env python3
"""Start to exit of small runs: the median of RUNS runs each (fork, exec, exit; wall clock from
time.perf_counter around subprocess.run), for the light executable's commands and for those it hands
to the full build (formfactor-full, src/cli/main.cpp). Beside them, /bin/true the same way: what the measurement
itself costs.
    bench/startup.py OUT.csv [FORMFACTOR]"""
import csv, os, statistics, subprocess, sys, tempfile, time

out = sys.argv[1]
ff = sys.argv[2] if len(sys.argv) > 2 else "./build/src/formfactor"
runs = int(os.environ.get("RUNS", "31"))
with tempfile.TemporaryDirectory() as d:
    subprocess.run([ff, "convert", "builtin:parallel-squares", f"{d}/two.vs3"], check=True, stdout=subprocess.DEVNULL)
    cases = [
        ("/bin/true (the measurement's own cost)", ["/bin/true"]),
        ("view3d, 2 surfaces", [ff, "view3d", f"{d}/two.vs3", f"{d}/two.out", "--quiet"]),
        ("compute exact, 2 patches to .csv", [ff, "compute", "builtin:parallel-squares", "--method", "exact", "--output", f"{d}/F.csv", "--quiet"]),
        ("compute adaptive, Cornell box to .mtx", [ff, "compute", "builtin:cornell", "--method", "adaptive", "--output", f"{d}/F.mtx", "--quiet"]),
        ("scenes", [ff, "scenes"]),
        ("--version (the full build)", [ff, "--version"]),
        ("compute montecarlo, 2 patches (the full build)", [ff, "compute", "builtin:parallel-squares", "--method", "montecarlo", "--rays", "64", "--output", f"{d}/M.csv", "--quiet"]),
    ]
    rows = []
    for name, cmd in cases:
        times = []
        for _ in range(runs):
            t = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            times.append((time.perf_counter() - t) * 1e3)
        rows.append([name, " ".join(os.path.basename(c) if c.startswith(d) else c for c in cmd).replace(ff, "formfactor"),
                     f"{statistics.median(times):.2f}", f"{min(times):.2f}", runs])
with open(out, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["case", "command", "median_ms", "min_ms", "runs"])
    w.writerows(rows)
for r in rows:
    print(f"{r[0]:48s} {r[2]:>8s} ms (min {r[3]})")
