#!/usr/bin/env python3
"""SUMMARY.md and plots of a pairs study (pipelines/Snakefile).

  summary.py --out REPORT --manifest FILE --params TEXT

Reads REPORT/results.json (pipelines/study_table.py's table), writes
REPORT/SUMMARY.md, REPORT/plots/pairs.dat and, through gnuplot
(pipelines/workflow/summary.gp), REPORT/plots/C.png and REPORT/plots/wall.png.
Standard library only; prints nothing on success."""
import argparse
import json
import os
import subprocess
import sys


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def fmt(x, spec="%.4f"):
    return "n/a" if x is None else spec % x


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--params", default="")
    a = ap.parse_args()
    with open(os.path.join(a.out, "results.json")) as f:
        rows = json.load(f)["runs"]
    plots = os.path.join(a.out, "plots")
    os.makedirs(plots, exist_ok=True)
    dat = os.path.join(plots, "pairs.dat")
    with open(dat, "w") as f:
        f.write("# index pair C wall_seconds\n")
        for i, r in enumerate(rows):
            f.write("%d %s %s %s\n" % (i, os.path.basename(r["run_dir"]), fmt(r["C"]).replace("n/a", "NaN"),
                                       fmt(r["wall_seconds"], "%.1f").replace("n/a", "NaN")))
    gp = os.path.join(os.path.dirname(os.path.abspath(__file__)), "summary.gp")
    r = subprocess.run(["gnuplot", "-e", "dat='%s'; dir='%s'" % (dat, plots), gp],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("summary.py: error: gnuplot failed: " + (r.stderr.strip().splitlines() or ["?"])[-1])

    classes = []
    for r in rows:
        if r["class"] not in classes:
            classes.append(r["class"])
    L = ["# Pairs study: results", "",
         "Written by `snakemake -s pipelines/Snakefile` (pipelines/workflow/summary.py) "
         "for manifest `%s`." % a.manifest, "",
         "Parameters: `%s`." % a.params, "",
         "Pairs: %d, evaluated %d." % (len(rows), sum(1 for r in rows if r["C"] is not None)), "",
         "## Mean correspondence error C (fraction of the geodesic diameter) per class", "",
         "| class | pairs | mean C | max C | Σ3 | correct | symmetric | mismatch |",
         "|---|---|---|---|---|---|---|---|"]
    for c in classes + ["all"]:
        g = [r for r in rows if (c == "all" or r["class"] == c) and r["C"] is not None]
        L.append("| %s | %d | %s | %s | %d | %d | %d | %d |" % (
            c, len(g), fmt(mean(r["C"] for r in g)), fmt(max((r["C"] for r in g), default=None)),
            sum(r["sigma3"] for r in g), sum(r["n_correct"] for r in g),
            sum(r["n_symmetric"] for r in g), sum(r["n_mismatch"] for r in g)))
    L += ["", "## Pairs", "",
          "| pair | X | X~ | Σ1 | Σ2 | Σ3 | correct | symmetric | mismatch | C | wall s |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        L.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            os.path.basename(r["run_dir"]), r["X"], r["X_tilde"], r["sigma1"], r["sigma2"], r["sigma3"],
            r["n_correct"], r["n_symmetric"], r["n_mismatch"], fmt(r["C"]), fmt(r["wall_seconds"], "%.1f")))
    walls = [r["wall_seconds"] for r in rows if r["wall_seconds"] is not None]
    L += ["", "## Time", "",
          "Sum of the pairs' wall times (own stages plus a share of their meshes'): %.1f s; "
          "mean %.2f s a pair." % (sum(walls), mean(walls) or 0), "",
          "## Plots", "", "- `plots/C.png`: C per pair", "- `plots/wall.png`: wall seconds per pair", "",
          "Per-pair rows: `results.csv`, `results.json`; each pair's files: `pairs/<name>/`."]
    with open(os.path.join(a.out, "SUMMARY.md"), "w") as f:
        f.write("\n".join(L) + "\n")


if __name__ == "__main__":
    main()
