#!/usr/bin/env python3
"""Prints a table of match results: one row per OUT directory given.

Each directory is a match.mk output ($(OUT)) with evaluation.json; the wall
time is read from $(OUT)/wall_seconds when the pipeline recorded it. |S2| is
the kernel stage's Σ2; "kern" is the kernel Σ3 was completed from (pfc-complete
may choose one of the kernel stage's proposals), "k#" its index (0 = Σ2).

When evaluation.json has a "dense" block (pfc-evaluate --map, the dense map of
pfc-dense), the dense columns follow: "dC" its C, "o" its orientation (d =
direct, m = mirrored), "w.05" the share of vertices within 0.05 d_g, "cov" the
share of B's vertices that are an image, "tear" the share of A's edges that
tear, "iso" how much the truth itself changes geodesic distances (mean
relative change; the dense block's truth_isometry: a map that keeps
distances cannot follow a truth that does not). With --cumulative FILE the per-pair cumulative curves (dense) go to FILE as gnuplot
data (pipelines/dense_cumulative.gp plots it).

  table.py [--cumulative FILE.dat] OUT_DIR..."""
import json
import os
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def count(path, key):
    try:
        return len(load(path)[key])
    except (OSError, KeyError, ValueError):
        return -1


def dense_of(d):
    try:
        return load(os.path.join(d, "evaluation.json")).get("dense")
    except (OSError, ValueError):
        return None


def write_cumulative(path, dirs):
    """Gnuplot data: threshold (fraction of d_g), then one column per pair
    with a dense block, then their mean; a header line of column names."""
    curves = []
    for d in dirs:
        dn = dense_of(d)
        if dn and dn.get("cumulative"):
            curves.append((os.path.basename(os.path.normpath(d)), dn["cumulative"]))
    with open(path + ".tmp", "w") as f:
        f.write("threshold " + " ".join(n for n, _ in curves) + " mean\n")
        if curves:
            for k in range(min(len(c) for _, c in curves)):
                shares = [c[k][1] for _, c in curves]
                f.write("%g " % curves[0][1][k][0] + " ".join("%.4f" % x for x in shares) +
                        " %.4f\n" % (sum(shares) / len(shares)))
    os.replace(path + ".tmp", path)


def main(args):
    cumulative = None
    if len(args) >= 2 and args[0] == "--cumulative":
        cumulative, args = args[1], args[2:]
    dirs = args
    has_dense = any(dense_of(d) for d in dirs)
    rows = []
    header = ("pair", "|X|", "|X~|", "|S1|", "|S2|", "kern", "k#", "|S3|", "correct", "symm", "mism", "C",
              "wall s")
    dense_header = " %8s %1s %6s %6s %6s %5s" % ("dC", "o", "w.05", "cov", "tear", "iso") if has_dense else ""
    print("%-22s %5s %5s %5s %5s %5s %3s %5s %7s %5s %5s %8s %7s" % header + dense_header)
    n_all = n_good = n_short = 0
    cs = []
    dense = []
    for d in dirs:
        name = os.path.basename(os.path.normpath(d))
        try:
            e = load(os.path.join(d, "evaluation.json"))
            s1 = load(os.path.join(d, "sigma1.json"))
        except (OSError, ValueError) as err:
            print("%-22s (no result: %s)" % (name, err))
            continue
        na = len(s1["sides"]["a"]["features"])
        nb = len(s1["sides"]["b"]["features"])
        n1 = len(s1["pairs"])
        n2 = count(os.path.join(d, "sigma2.json"), "pairs")
        nk, kc, flag = n2, 0, ""
        try:
            summary = load(os.path.join(d, "correspondences.json"))["summary"]
            nk, kc = summary.get("n_kernel", n2), summary.get("kernel_chosen", 0)
            if summary.get("verification_floor", False):
                flag = "  unverified"
        except (OSError, KeyError, ValueError):
            pass
        wall = "-"
        wf = os.path.join(d, "wall_seconds")
        if os.path.exists(wf):
            wall = open(wf).read().strip()
        cs.append(e["C"])
        n_all += e["n_correspondences"]
        n_good += e["n_correct"] + e["n_symmetric"]
        n_short += e["n_correspondences"] < 15
        dn = e.get("dense")
        dense_cells = ""
        if has_dense and dn:
            dense.append(dn)
            tear = dn.get("tearing", {}).get("share")
            iso = dn.get("truth_isometry", {}).get("mean_relative")
            dense_cells = " %8.4f %1s %6.3f %6.3f %6s %5s" % (
                dn["C"], dn["orientation"][0], dn.get("within_0.05", float("nan")), dn["coverage"],
                "-" if tear is None else "%.4f" % tear, "-" if iso is None else "%.3f" % iso)
        elif has_dense:
            dense_cells = " %8s" % "-"
        print("%-22s %5d %5d %5d %5d %5d %3d %5d %7d %5d %5d %8.4f %7s" % (
            name, na, nb, n1, n2, nk, kc, e["n_correspondences"], e["n_correct"], e["n_symmetric"],
            e["n_mismatch"], e["C"], wall) + dense_cells + flag)
    if cs:
        print("mean C %.4f, worst %.4f, pairs with C <= 0.03: %d of %d, with < 15 correspondences: %d, "
              "within 0.05 d_g: %d of %d (%.1f %%)" % (
                  sum(cs) / len(cs), max(cs), sum(1 for c in cs if c <= 0.03), len(cs), n_short,
                  n_good, n_all, 100.0 * n_good / max(n_all, 1)))
    if dense:
        dcs = [x["C"] for x in dense]
        tears = [x["tearing"]["share"] for x in dense if "tearing" in x]
        isos = [x["truth_isometry"]["mean_relative"] for x in dense if "truth_isometry" in x]
        print("dense: mean C %.4f, worst %.4f, pairs with dense C <= 0.03: %d of %d, direct: %d of %d, "
              "mean within 0.05 d_g %.3f, coverage mean %.3f min %.3f%s" % (
                  sum(dcs) / len(dcs), max(dcs), sum(1 for c in dcs if c <= 0.03), len(dcs),
                  sum(1 for x in dense if x["orientation"] == "direct"), len(dense),
                  sum(x.get("within_0.05", 0) for x in dense) / len(dense),
                  sum(x["coverage"] for x in dense) / len(dense), min(x["coverage"] for x in dense),
                  (", tearing mean %.4f max %.4f" % (sum(tears) / len(tears), max(tears))) if tears else "")
              + ((", the truth changes distances by %.3f on average (%.3f to %.3f)" %
                  (sum(isos) / len(isos), min(isos), max(isos))) if isos else ""))
    if cumulative:
        write_cumulative(cumulative, dirs)


if __name__ == "__main__":
    main(sys.argv[1:])
