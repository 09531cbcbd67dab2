#!/usr/bin/env python3
"""formfactor view3d against View3D on View3D input files as users have them, side by side.

  bench/real_files.py --view3d PATH [--formfactor build/src/formfactor] [--out bench/results/real_files.csv]
                      [--ref-eps 1e-7] [--timeout 300] FILE.vs3 ...

For each file, copies that differ only in the C record's eps (and out=0: the text output both tools
write) run through `View3D copy.vs3 out.txt` and `formfactor view3d copy.vs3 out.txt` at eps 1e-4 and
1e-6 (formfactor as users run it: View3D's own stopping test per element; and at 1e-4 also with
--obstructed-test sum, eps a bound on every entry), in a scratch folder, wall time from start to exit
(the median of 3 where a run takes under 1 s, of 11 under 0.1 s, of 31 under 20 ms; a file's runs take turns, one of each
per round). The reference is `formfactor view3d --obstructed-test
sum` at --ref-eps; each run's error is max |F - R| over the entries of
the written matrix (View3D's post-processing applied by both: combined surfaces, subsurfaces, encl).
Writes one CSV row per run and prints a Markdown table. Needs numpy. Not a test: no asserts.
"""
import argparse
import csv
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def with_eps(text, eps):
    """The file with its C record's eps set (and out=0, list=0), or a C record added after the title."""
    lines = text.splitlines()
    for k, line in enumerate(lines):
        if re.match(r"\s*C\b", line):
            rest = re.sub(r"\b(eps|out|list)\s*=\s*\S+", "", line.split(None, 1)[1] if len(line.split()) > 1 else "")
            lines[k] = f"C eps={eps:g} out=0 list=0 {rest.strip()}"
            return "\n".join(lines) + "\n"
    for k, line in enumerate(lines):
        if re.match(r"\s*T\b", line):
            lines.insert(k + 1, f"C eps={eps:g} out=0 list=0")
            return "\n".join(lines) + "\n"
    raise ValueError("no T record")


def read_output(path):
    """View3D's text output: header (its last number: N), N areas, N x N factors."""
    with open(path) as f:
        header = f.readline().split()
        n = int(header[-1])
        values = np.array(f.read().split(), dtype=float)
    return values[n : n + n * n].reshape(n, n)


def timed(cmd, cwd, timeout):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=timeout)
    return time.perf_counter() - t0, p.returncode, p.stderr.decode(errors="replace")[-300:]


def prepare(tool, exe, src, eps, work, extra=()):
    """A scratch folder with src at eps, and the command that runs the tool there."""
    name = os.path.basename(src)
    d = tempfile.mkdtemp(prefix=f"{tool}-{eps:g}-", dir=work)
    vs3 = os.path.join(d, name)
    with open(src, encoding="utf-8", errors="replace") as f:
        text = f.read().replace("\r\n", "\n")
    with open(vs3, "w") as f:
        f.write(with_eps(text, eps))
    cmd = [exe, vs3, "out.txt"] if tool == "View3D" else [exe, "view3d", vs3, "out.txt", "--quiet", *extra]
    return cmd, d


def run_all(specs, work, timeout):
    """(seconds, matrix or None, status) of each (tool, exe, src, eps, extra) in specs. The runs take
    turns, one of each per round, so that all see the machine as it is then (on the 2-core VM a few
    milliseconds' run varies by tens of percent from one minute to the next): 3 runs where the first
    takes under 1 s, 11 under 0.1 s, 31 under 20 ms (there 11 runs' medians still moved ~5% from one
    bench run to the next)."""
    jobs = [prepare(tool, exe, src, eps, work, extra) for tool, exe, src, eps, extra in specs]
    times = [[] for _ in jobs]
    failed = [None] * len(jobs)
    wanted = [1] * len(jobs)
    while True:
        pending = [k for k in range(len(jobs)) if failed[k] is None and len(times[k]) < wanted[k]]
        if not pending:
            break
        for k in pending:
            cmd, d = jobs[k]
            try:
                t, rc, err = timed(cmd, d, timeout)
            except subprocess.TimeoutExpired:
                failed[k] = (timeout, f"timed out after {timeout} s")
                continue
            if rc != 0:
                failed[k] = (t, f"exit {rc}: {err.strip().splitlines()[-1] if err.strip() else ''}")
                continue
            times[k].append(t)
            wanted[k] = 1 if times[k][0] >= 1.0 else 3 if times[k][0] >= 0.1 else 11 if times[k][0] >= 0.02 else 31
    results = []
    for k, (cmd, d) in enumerate(jobs):
        if failed[k] is not None:
            results.append((failed[k][0], None, failed[k][1]))
        else:
            results.append((statistics.median(times[k]), read_output(os.path.join(d, "out.txt")), "ok"))
    return results


def run(tool, exe, src, eps, work, timeout, extra=()):
    """run_all of one run."""
    return run_all([(tool, exe, src, eps, extra)], work, timeout)[0]


SUM = ("--obstructed-test", "sum")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--view3d", required=True)
    ap.add_argument("--formfactor", default="build/src/formfactor")
    ap.add_argument("--out", default="bench/results/real_files.csv")
    ap.add_argument("--ref-eps", type=float, default=1e-7)
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    # The tools run in scratch folders (View3D writes VIEW3D.LOG where it runs): absolute paths.
    a.view3d, a.formfactor = os.path.abspath(a.view3d), os.path.abspath(a.formfactor)
    work = tempfile.mkdtemp(prefix="ff-real-files-")
    rows, table = [], []
    for src in a.files:
        name = os.path.basename(src)
        print(f"== {name}", flush=True)
        # The reference: every entry's stated bound within ref-eps (the sum test).
        ref_s, ref, ref_status = run("formfactor", a.formfactor, src, a.ref_eps, work, a.timeout, SUM)
        print(f"   reference formfactor eps {a.ref_eps:g} (sum test): {ref_s:.2f} s, {ref_status}", flush=True)
        cells = {}
        # formfactor view3d as users run it (View3D's own test per element), and with --obstructed-test
        # sum (eps a bound on every entry) at 1e-4.
        runs = [("View3D", a.view3d, eps, ()) for eps in (1e-4, 1e-6)]
        runs += [("formfactor", a.formfactor, eps, ()) for eps in (1e-4, 1e-6)]
        runs += [("formfactor sum", a.formfactor, 1e-4, SUM)]
        results = run_all([(tool, exe, src, eps, extra) for tool, exe, eps, extra in runs], work, a.timeout)
        for (tool, exe, eps, extra), (s, f, status) in zip(runs, results):
            err = float(np.abs(f - ref).max()) if f is not None and ref is not None and f.shape == ref.shape else None
            if f is not None and ref is not None and f.shape != ref.shape:
                status = f"shape {f.shape} vs reference {ref.shape}"
            cells[(tool, eps)] = (s, err, status)
            n = f.shape[0] if f is not None else ""
            rows.append([name, n, tool, eps, f"{s:.4f}", "" if err is None else f"{err:.3e}", status,
                         f"{a.ref_eps:g}", f"{ref_s:.2f}"])
            print(f"   {tool:10s} eps {eps:g}: {s:.3f} s, max error {err if err is None else f'{err:.2e}'} ({status})",
                  flush=True)

        def cell(k):
            s, err, status = cells[k]
            if err is not None:
                return f"{s:.3g} s, {err:.1e}"
            return f"{s:.3g} s, no reference" if status == "ok" else status

        table.append(f"| {name} | {cell(('View3D', 1e-4))} | {cell(('formfactor', 1e-4))} | "
                     f"{cell(('formfactor sum', 1e-4))} | {cell(('View3D', 1e-6))} | {cell(('formfactor', 1e-6))} |")
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["file", "surfaces_out", "tool", "eps", "seconds", "max_abs_err", "status", "reference_eps",
                    "reference_seconds"])
        w.writerows(rows)
    shutil.rmtree(work, ignore_errors=True)
    print("\n| file | View3D 1e-4 | formfactor 1e-4 | formfactor sum 1e-4 | View3D 1e-6 | formfactor 1e-6 |\n"
          "|---|---|---|---|---|---|")
    print("\n".join(table))
    return 0


if __name__ == "__main__":
    sys.exit(main())
