#!/usr/bin/env python3
"""Prints a table of match results: one row per OUT directory given.

Each directory is a match.mk output ($(OUT)) with evaluation.json; the wall
time is read from $(OUT)/wall_seconds when the pipeline recorded it."""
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
    header = ("pair", "|X|", "|X~|", "|S1|", "|S2|", "|S3|", "correct", "symm", "mism", "C", "wall s")
    print("%-22s %5s %5s %5s %5s %5s %7s %5s %5s %8s %7s" % header)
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
        wall = "-"
        wf = os.path.join(d, "wall_seconds")
        if os.path.exists(wf):
            wall = open(wf).read().strip()
        cs.append(e["C"])
        print("%-22s %5d %5d %5d %5d %5d %7d %5d %5d %8.4f %7s" % (
            name, na, nb, n1, n2, e["n_correspondences"], e["n_correct"], e["n_symmetric"],
            e["n_mismatch"], e["C"], wall))
    if cs:
        print("mean C %.4f, worst %.4f, pairs with C <= 0.03: %d of %d" % (
            sum(cs) / len(cs), max(cs), sum(1 for c in cs if c <= 0.03), len(cs)))


if __name__ == "__main__":
    main(sys.argv[1:])
