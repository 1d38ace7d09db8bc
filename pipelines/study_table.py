#!/usr/bin/env python3
"""Tables, plot data and summary of the TOSCA study (pipelines/study.mk).

  study_table.py median RUN_DIR...      prints the run dir with the median C
  study_table.py table --out DIR --plots DIR --level L \\
                 --kappa-dirs D... --tau-dirs D... --runs RUN_DIR...
        writes DIR/results.csv, DIR/results.json and the gnuplot data
        (kappa.dat, tau.dat, mean_c.dat, clean.gp, pairs-<class>.dat and, with
        dense maps, cumulative.dat) in --plots
  study_table.py summary --out DIR --plots PNG... --pictures PNG... --spans FILE...
        writes DIR/SUMMARY.md from DIR/results.json

A run dir is a match.mk OUT with run.txt (key=value lines written by study.mk),
status (ok | failed), wall_seconds, evaluation.json, sigma1.json, sigma2.json
and correspondences.json. When evaluation.json has a "dense" block
(pfc-evaluate --map), the rows gain dense_C, dense_orientation, dense_within
(share within 0.05 d_g), dense_coverage and dense_tearing, the summary a dense
table, and plots/cumulative.dat the mean cumulative curve per degradation at
--level (and clean). Standard library only."""
import argparse
import csv
import filecmp
import json
import os
import sys

DEGRADATIONS = ["clean", "noise", "outliers", "holes", "partial", "topology"]
# Issue 5's targets: mean C per level (partial: 17 / 33 / 50 % removed).
TARGETS = {"noise": [0.03, 0.03, 0.03], "outliers": [0.03, 0.03, 0.03],
           "holes": [0.03, 0.03, 0.03], "partial": [0.05, 0.08, 0.12]}
COLUMNS = ["class", "pose", "degradation", "level", "kappa", "tau", "R", "status",
           "X", "X_tilde", "sigma1", "sigma2", "sigma3", "n_correct", "n_symmetric",
           "n_mismatch", "C", "geodesic_diameter", "unverified", "smoothed", "wall_seconds",
           "dense_C", "dense_orientation", "dense_within", "dense_coverage", "dense_tearing", "run_dir"]


def load(path):
    with open(path) as f:
        return json.load(f)


def read_text(path, default=""):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return default


def read_kv(path):
    out = {}
    for line in read_text(path).splitlines():
        if "=" in line:
            k, v = line.split("=", 1)
            out[k] = v
    return out


def n_pairs(path):
    try:
        return len(load(path)["pairs"])
    except (OSError, KeyError, ValueError):
        return None


def read_run(d):
    """One row (dict) for run dir d; C None when the run failed."""
    kv = read_kv(os.path.join(d, "run.txt"))
    row = {k: None for k in COLUMNS}
    row.update({"class": kv.get("class"), "pose": kv.get("pose"),
                "degradation": kv.get("degradation"),
                "level": int(kv["level"]) if kv.get("level") else None,
                "kappa": float(kv["kappa"]) if kv.get("kappa") else None,
                "tau": float(kv["tau"]) if kv.get("tau") else None,
                "R": int(kv["R"]) if kv.get("R") else None,
                "status": read_text(os.path.join(d, "status"), "missing"),
                "run_dir": d})
    w = read_text(os.path.join(d, "wall_seconds"))
    row["wall_seconds"] = float(w) if w else None
    # Whether pfc-smooth changed mesh b (it copies a mesh that measures clean).
    b, mesh_b = kv.get("b"), kv.get("mesh_b")
    if b and mesh_b and os.path.exists(b) and os.path.exists(mesh_b):
        row["smoothed"] = os.path.abspath(b) != os.path.abspath(mesh_b) and not filecmp.cmp(b, mesh_b, shallow=False)
    try:
        e = load(os.path.join(d, "evaluation.json"))
        s1 = load(os.path.join(d, "sigma1.json"))
    except (OSError, ValueError):
        if row["status"] == "ok":
            row["status"] = "incomplete"
        return row
    row["X"] = len(s1["sides"]["a"]["features"])
    row["X_tilde"] = len(s1["sides"]["b"]["features"])
    row["sigma1"] = len(s1["pairs"])
    row["sigma2"] = n_pairs(os.path.join(d, "sigma2.json"))
    row["sigma3"] = e["n_correspondences"]
    for k in ("n_correct", "n_symmetric", "n_mismatch", "C", "geodesic_diameter"):
        row[k] = e[k]
    dn = e.get("dense")
    if dn:
        row["dense_C"] = dn["C"]
        row["dense_orientation"] = dn["orientation"]
        row["dense_within"] = dn.get("within_0.05")
        row["dense_coverage"] = dn["coverage"]
        row["dense_tearing"] = dn.get("tearing", {}).get("share")
        row["_cumulative"] = dn.get("cumulative")
    try:  # pfc-complete's flag: its verification stopped at the floor, pairs still contradicted
        row["unverified"] = bool(load(os.path.join(d, "correspondences.json"))["summary"]
                                 .get("verification_floor", False))
    except (OSError, ValueError, KeyError):
        pass
    return row


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def fmt(x, spec="%.4f"):
    return "NaN" if x is None else spec % x


def cmd_median(args):
    runs = [(r["C"], r["run_dir"]) for r in map(read_run, args.dirs) if r["C"] is not None]
    if not runs:
        sys.exit("study_table.py: error: no evaluated run among %d" % len(args.dirs))
    runs.sort()
    print(runs[(len(runs) - 1) // 2][1])


def group_mean(rows, cls, deg, level):
    return mean(r["C"] for r in rows if r["degradation"] == deg and r["level"] == level
                and (cls == "all" or r["class"] == cls))


def classes_of(rows):
    seen = []
    for r in rows:
        if r["class"] and r["class"] not in seen:
            seen.append(r["class"])
    return seen


def write_sweep(path, name, dirs):
    with open(path, "w") as f:
        f.write("# %s correct symmetric mismatch sigma3 C X X_tilde\n" % name)
        for d in dirs:
            r = read_run(d)
            v = r[name]
            if r["C"] is None:
                f.write("%g NaN NaN NaN NaN NaN NaN NaN\n" % v)
                continue
            f.write("%g %d %d %d %d %.4f %d %d\n" % (v, r["n_correct"], r["n_symmetric"],
                                                    r["n_mismatch"], r["sigma3"], r["C"],
                                                    r["X"], r["X_tilde"]))


def cmd_table(args):
    rows = [read_run(d) for d in args.runs]
    os.makedirs(args.plots, exist_ok=True)
    curves = {r["run_dir"]: r.pop("_cumulative", None) for r in rows}
    with open(os.path.join(args.out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in COLUMNS})
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"format": "pfc.study", "format_version": "1.0", "columns": COLUMNS,
                   "runs": rows}, f, indent=1)
        f.write("\n")
    write_sweep(os.path.join(args.plots, "kappa.dat"), "kappa", args.kappa_dirs)
    write_sweep(os.path.join(args.plots, "tau.dat"), "tau", args.tau_dirs)
    classes = classes_of(rows)
    scopes = classes + ["all"]
    with open(os.path.join(args.plots, "mean_c.dat"), "w") as f:
        f.write("# degradation " + " ".join("%s_L%d" % (s, l) for s in scopes for l in (1, 2, 3)) + "\n")
        for deg in DEGRADATIONS[1:]:
            f.write(deg + " " + " ".join(fmt(group_mean(rows, s, deg, l))
                                        for s in scopes for l in (1, 2, 3)) + "\n")
    with open(os.path.join(args.plots, "clean.gp"), "w") as f:
        for s in scopes:
            f.write("clean_%s = %s\n" % (s, fmt(group_mean(rows, s, "clean", 0))))
    for c in classes:
        poses = []
        for r in rows:
            if r["class"] == c and r["pose"] not in poses:
                poses.append(r["pose"])
        with open(os.path.join(args.plots, "pairs-%s.dat" % c), "w") as f:
            f.write("# pose clean " + " ".join("%s%d" % (d, args.level) for d in DEGRADATIONS[1:]) + "\n")
            for p in poses:
                vals = []
                for deg in DEGRADATIONS:
                    lv = 0 if deg == "clean" else args.level
                    m = [r["C"] for r in rows if r["pose"] == p and r["degradation"] == deg
                         and r["level"] == lv]
                    vals.append(fmt(mean(m)))
                f.write(p + " " + " ".join(vals) + "\n")
    # The dense cumulative curves: mean share per threshold, clean and each degradation at --level.
    series = []
    for deg in DEGRADATIONS:
        lv = 0 if deg == "clean" else args.level
        cs = [curves[r["run_dir"]] for r in rows if r["degradation"] == deg and r["level"] == lv
              and curves.get(r["run_dir"])]
        if cs:
            series.append(("clean" if deg == "clean" else "%s%d" % (deg, lv), cs))
    with open(os.path.join(args.plots, "cumulative.dat"), "w") as f:
        f.write("threshold " + " ".join(n for n, _ in series) + "\n")
        if series:
            for k in range(min(len(c) for _, cs in series for c in cs)):
                f.write("%g " % series[0][1][0][k][0] +
                        " ".join("%.4f" % (sum(c[k][1] for c in cs) / len(cs)) for _, cs in series) + "\n")


def cmd_summary(args):
    data = load(os.path.join(args.out, "results.json"))
    rows = data["runs"]
    classes = classes_of(rows)
    scopes = classes + ["all"]
    ok = [r for r in rows if r["C"] is not None]
    failed = [r for r in rows if r["C"] is None]
    L = []
    L.append("# TOSCA study: results")
    L.append("")
    L.append("Written by `make -f pipelines/study.mk` (pipelines/study_table.py summary). "
             "Every non-null pose against the clean null pose of its class; B (the pose) "
             "degraded by pfc-degrade, ground truth through its vertex map, symmetric "
             "ground truth from `<class>.sym.txt`.")
    L.append("")
    p = rows[0] if rows else {}
    L.append("Parameters: kappa = %s, tau = %s, R = %s samples (pipelines/params.mk); "
             "study stamp: `%s`." % (p.get("kappa"), p.get("tau"), p.get("R"),
                                      read_text(args.params)))
    L.append("")
    L.append("Runs: %d (%s), evaluated %d, failed or incomplete %d%s." % (
        len(rows), ", ".join("%s %d" % (c, sum(1 for r in rows if r["class"] == c)) for c in classes),
        len(ok), len(failed),
        (": " + ", ".join(os.path.basename(r["run_dir"]) for r in failed)) if failed else ""))
    L.append("")
    L.append("## Mean correspondence error C (fraction of the geodesic diameter)")
    L.append("")
    L.append("| degradation | level | " + " | ".join(scopes) + " | n (all) |")
    L.append("|---|---|" + "---|" * len(scopes) + "---|")
    for deg in DEGRADATIONS:
        for lv in ([0] if deg == "clean" else [1, 2, 3]):
            n = sum(1 for r in ok if r["degradation"] == deg and r["level"] == lv)
            L.append("| %s | %s | " % (deg, "-" if lv == 0 else lv) +
                     " | ".join(fmt(group_mean(rows, s, deg, lv)) for s in scopes) + " | %d |" % n)
    L.append("")
    dense_rows = [r for r in ok if r.get("dense_C") is not None]
    if dense_rows:
        L.append("## Dense map (pfc-dense, evaluated by pfc-evaluate --map on the vertices with truth)")
        L.append("")
        L.append("Mean dense C per scope; then over all classes: runs, mirrored runs, mean share within "
                 "0.05 d_g, mean coverage, mean tearing.")
        L.append("")
        L.append("| degradation | level | " + " | ".join(scopes) + " | runs | mirrored | within 0.05 "
                 "| coverage | tearing |")
        L.append("|---|---|" + "---|" * len(scopes) + "---|---|---|---|---|")
        for deg in DEGRADATIONS:
            for lv in ([0] if deg == "clean" else [1, 2, 3]):
                g = [r for r in dense_rows if r["degradation"] == deg and r["level"] == lv]
                if not g:
                    continue
                cells = [fmt(mean(r["dense_C"] for r in g if s == "all" or r["class"] == s)) for s in scopes]
                L.append("| %s | %s | %s | %d | %d | %s | %s | %s |" % (
                    deg, "-" if lv == 0 else lv, " | ".join(cells), len(g),
                    sum(1 for r in g if r["dense_orientation"] == "mirrored"),
                    fmt(mean(r["dense_within"] for r in g), "%.3f"),
                    fmt(mean(r["dense_coverage"] for r in g), "%.3f"),
                    fmt(mean(r["dense_tearing"] for r in g), "%.4f")))
        L.append("")
    L.append("## Matches by category, summed over all classes")
    L.append("")
    L.append("| degradation | level | runs | Σ3 | correct | symmetric | mismatch | runs with C ≤ 0.03 "
             "| unverified runs (C > 0.03) | B smoothed |")
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    for deg in DEGRADATIONS:
        for lv in ([0] if deg == "clean" else [1, 2, 3]):
            g = [r for r in ok if r["degradation"] == deg and r["level"] == lv]
            L.append("| %s | %s | %d | %d | %d | %d | %d | %d | %d (%d) | %d |" % (
                deg, "-" if lv == 0 else lv, len(g), sum(r["sigma3"] for r in g),
                sum(r["n_correct"] for r in g), sum(r["n_symmetric"] for r in g),
                sum(r["n_mismatch"] for r in g), sum(1 for r in g if r["C"] <= 0.03),
                sum(1 for r in g if r["unverified"]),
                sum(1 for r in g if r["unverified"] and r["C"] > 0.03),
                sum(1 for r in g if r["smoothed"])))
    L.append("")
    L.append("## Issue 5 targets (mean C per level)")
    L.append("")
    L.append("| degradation | level | target | " + " | ".join(scopes) + " |")
    L.append("|---|---|---|" + "---|" * len(scopes))
    for deg, ts in TARGETS.items():
        for lv, t in enumerate(ts, 1):
            cells = []
            for s in scopes:
                m = group_mean(rows, s, deg, lv)
                cells.append("n/a" if m is None else "%.4f %s" % (m, "met" if m <= t else "MISSED"))
            L.append("| %s | %d | ≤ %.2f | %s |" % (deg, lv, t, " | ".join(cells)))
    L.append("| topology | 1-3 | (report) | " + " | ".join(
        "/".join(fmt(group_mean(rows, s, "topology", lv), "%.3f") for lv in (1, 2, 3)) for s in scopes) + " |")
    L.append("")
    walls = [r["wall_seconds"] for r in rows if r["wall_seconds"] is not None]
    spans = []
    for f in args.spans:
        t = read_text(f).split()
        if len(t) == 2:
            spans.append((float(t[0]), float(t[1])))
    L.append("## Time")
    L.append("")
    L.append("Sum of the per-run wall times (runs of the table, two at a time under -j2): %.0f s; "
             "mean %.1f s, max %.1f s per run." % (sum(walls), mean(walls) or 0, max(walls or [0])))
    if spans:
        L.append("Span from the first match run's start to the last one's end (null poses, runs, sweeps, "
                 "cross pairs; a true total only when everything ran in one build): %.0f s = %.1f min." % (
                     max(e for _, e in spans) - min(s for s, _ in spans),
                     (max(e for _, e in spans) - min(s for s, _ in spans)) / 60))
    L.append("")
    L.append("## Plots and pictures")
    L.append("")
    for f in args.plots:
        L.append("- `%s`" % f)
    for f in args.pictures:
        src = read_text(f + ".source")
        L.append("- `%s`%s" % (f, (" (" + src.split(": ", 1)[-1] + ")") if src else ""))
    L.append("")
    L.append("Per-run rows: `%s`, `%s`." % (os.path.join(args.out, "results.csv"),
                                          os.path.join(args.out, "results.json")))
    with open(os.path.join(args.out, "SUMMARY.md"), "w") as f:
        f.write("\n".join(L) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("median")
    m.add_argument("dirs", nargs="+")
    t = sub.add_parser("table")
    t.add_argument("--out", required=True)
    t.add_argument("--plots", required=True)
    t.add_argument("--level", type=int, default=2)
    t.add_argument("--kappa-dirs", nargs="*", default=[])
    t.add_argument("--tau-dirs", nargs="*", default=[])
    t.add_argument("--runs", nargs="+", required=True)
    s = sub.add_parser("summary")
    s.add_argument("--out", required=True)
    s.add_argument("--params", default="")
    s.add_argument("--plots", nargs="*", default=[])
    s.add_argument("--pictures", nargs="*", default=[])
    s.add_argument("--spans", nargs="*", default=[])
    a = ap.parse_args()
    {"median": cmd_median, "table": cmd_table, "summary": cmd_summary}[a.cmd](a)


if __name__ == "__main__":
    main()
