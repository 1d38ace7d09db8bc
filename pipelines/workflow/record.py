#!/usr/bin/env python3
"""The run record of one pair (pipelines/Snakefile), as study.mk writes it for
pipelines/study_table.py:

  record.py DIR [--kv KEY=VALUE]... [--time FILE WEIGHT]...

writes DIR/run.txt (the KEY=VALUE lines), DIR/status (ok) and
DIR/wall_seconds: the sum of each FILE's first number (a stage's wall seconds,
workflow/stage.sh's TIMES) times its WEIGHT (1 for the pair's own stages, 1/n
for a mesh's stages shared by n pairs). Prints nothing."""
import argparse
import os


def seconds(path):
    try:
        with open(path) as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--kv", action="append", default=[])
    ap.add_argument("--time", nargs=2, action="append", default=[], metavar=("FILE", "WEIGHT"))
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    with open(os.path.join(a.dir, "run.txt"), "w") as f:
        f.write("".join(kv + "\n" for kv in a.kv))
    with open(os.path.join(a.dir, "status"), "w") as f:
        f.write("ok\n")
    wall = sum(seconds(p) * float(w) for p, w in a.time)
    with open(os.path.join(a.dir, "wall_seconds"), "w") as f:
        f.write("%.1f\n" % wall)


if __name__ == "__main__":
    main()
