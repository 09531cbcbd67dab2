#!/usr/bin/env python3
"""Prints the tables of docs/accuracy.md from a stiff study run:

    formfactor study --suite stiff --output /tmp/stiff
    python3 scripts/accuracy_tables.py /tmp/stiff/study.csv

Each error carries the codes of what the run itself warned about (its warnings column):
T touching pairs, N nearly touching pairs (pair methods), F receivers closer to a patch than float
resolves (point methods), R a row sum above 1 or off 1 in a closed scene, P reciprocity off by more
than 1e-3, O the scene may occlude.
"""
import csv
import sys

CODES = [("pairs of patches touch", "T"), ("pair of patches touches", "T"),
         ("closer than 1/order", "N"), ("closer than float", "F"), ("row sum", "R"),
         ("reciprocity", "P"), ("scene may occlude", "O")]


def codes(warnings):
    found = []
    for needle, code in CODES:
        if needle in warnings and code not in found:
            found.append(code)
    return "".join(found)


def main(path):
    rows = list(csv.DictReader(open(path)))
    scenes = []
    for r in rows:
        key = (r["scene"], "vertices" if r["receivers"] == "vertices" else "")
        if key not in scenes:
            scenes.append(key)
    runs = {}
    for r in rows:
        rule = "vertices" if r["receivers"] == "vertices" else ""
        runs[(r["scene"], rule, r["method"], float(r["parameter"]))] = r

    def cell(scene, rule, method, parameter):
        r = runs.get((scene, rule, method, parameter))
        if r is None and rule:
            r = runs.get((scene, "", method, parameter))  # pair methods have no receivers
        if r is None:
            return "–"
        c = codes(r["warnings"])
        return "%.1e%s" % (float(r["max_abs_error"]), " " + c if c else "")

    def receiversCell(scene, rule):
        for (s, ru, m, p), r in runs.items():
            if s == scene and ru == rule and m == "receivers":
                return "%.1e" % float(r["max_abs_error"])
        return "–"

    columns = [("quadrature", (4, 16)), ("contour", (4, 16)), ("hemicube", (64, 256)),
               ("plane(a=10)", (64, 256)), ("montecarlo", (1000, 10000))]
    print("| scene | receivers floor | quadrature 4 / 16 | contour 4 / 16 | hemicube 64 / 256 | "
          "plane(a=10) 64 / 256 | montecarlo 1e3 / 1e4 |")
    print("|---|---|---|---|---|---|---|")
    for scene, rule in scenes:
        name = "`%s`%s" % (scene.replace("builtin:", ""), " (vertices)" if rule else "")
        cells = [receiversCell(scene, rule)]
        for method, (a, b) in columns:
            cells.append("%s / %s" % (cell(scene, rule, method, a), cell(scene, rule, method, b)))
        print("| %s | %s |" % (name, " | ".join(cells)))

    print()
    print("| scene | quadrature 16 | contour 16 | hemicube 256 | plane 256 | montecarlo 1e4 |")
    print("|---|---|---|---|---|---|")
    for scene, rule in scenes:
        if rule:
            continue
        cells = []
        for method, p in [("quadrature", 16), ("contour", 16), ("hemicube", 256), ("plane(a=10)", 256),
                          ("montecarlo", 10000)]:
            r = runs.get((scene, "", method, float(p)))
            cells.append("%.2g s" % float(r["seconds"]) if r else "–")
        print("| `%s` | %s |" % (scene.replace("builtin:", ""), " | ".join(cells)))


if __name__ == "__main__":
    main(sys.argv[1])
