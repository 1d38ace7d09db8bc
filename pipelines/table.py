#!/usr/bin/env python3
"""Prints a table of match results: one row per OUT directory given.

Each directory is a match.mk output ($(OUT)) with evaluation.json; the wall
time is read from $(OUT)/wall_seconds when the pipeline recorded it. |S2| is
the kernel stage's Σ2; "kern" is the kernel Σ3 was completed from (pfc-complete
may choose one of the kernel stage's proposals), "k#" its index (0 = Σ2)."""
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


def main(dirs):
    rows = []
    header = ("pair", "|X|", "|X~|", "|S1|", "|S2|", "kern", "k#", "|S3|", "correct", "symm", "mism", "C",
              "wall s")
    print("%-22s %5s %5s %5s %5s %5s %3s %5s %7s %5s %5s %8s %7s" % header)
    n_all = n_good = n_short = 0
    cs = []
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
        print("%-22s %5d %5d %5d %5d %5d %3d %5d %7d %5d %5d %8.4f %7s" % (
            name, na, nb, n1, n2, nk, kc, e["n_correspondences"], e["n_correct"], e["n_symmetric"],
            e["n_mismatch"], e["C"], wall) + flag)
    if cs:
        print("mean C %.4f, worst %.4f, pairs with C <= 0.03: %d of %d, with < 15 correspondences: %d, "
              "within 0.05 d_g: %d of %d (%.1f %%)" % (
                  sum(cs) / len(cs), max(cs), sum(1 for c in cs if c <= 0.03), len(cs), n_short,
                  n_good, n_all, 100.0 * n_good / max(n_all, 1)))


if __name__ == "__main__":
    main(sys.argv[1:])
