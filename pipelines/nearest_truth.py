#!/usr/bin/env python3
"""Ground truth between two meshings of one surface in one pose, by nearest vertices.

    nearest_truth.py FROM.off TO.off > map.txt

Line i of the output is the vertex of TO.off nearest (in space) to vertex i
of FROM.off: 0-based ids, the `pfc-evaluate --truth` form when FROM is the
mesh B and TO the mesh A of a match. Both meshes must be in the same pose and
coordinates (the TOSCA null pose and its remesh in ../shared/data/tosca_5k
are). tosca.mk uses it for a remeshed null pose A against the full-resolution
poses B: the full-resolution poses share one vertex order, so the map from the
full-resolution null pose to the remeshed null pose holds for every pose of
the class. This is how ../shared/data/tosca_5k's own truth files were made
(see its README), so it carries their error too: a few percent of the
bounding-box diagonal at the 95th percentile."""
import math
import sys


def read_off_vertices(path):
    with open(path) as f:
        tokens = f.read().split()
    if not tokens or tokens[0] != "OFF":
        sys.exit("nearest_truth: error: '%s' is not an OFF file" % path)
    nv = int(tokens[1])
    return [(float(tokens[4 + 3 * i]), float(tokens[5 + 3 * i]), float(tokens[6 + 3 * i])) for i in range(nv)]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: nearest_truth.py FROM.off TO.off > map.txt")
    src = read_off_vertices(sys.argv[1])
    dst = read_off_vertices(sys.argv[2])
    lo = [min(p[k] for p in dst) for k in range(3)]
    hi = [max(p[k] for p in dst) for k in range(3)]
    # A uniform grid of about 2 target vertices a cell.
    volume = max((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]), 1e-30)
    cell = (volume * 2.0 / len(dst)) ** (1.0 / 3.0)
    key = lambda p: tuple(int(math.floor((p[k] - lo[k]) / cell)) for k in range(3))
    grid = {}
    for j, p in enumerate(dst):
        grid.setdefault(key(p), []).append(j)
    out = []
    for p in src:
        c = key(p)
        best, best_d, r = -1, math.inf, 0
        # Grow the searched shell until no unsearched cell can hold a nearer vertex.
        while best < 0 or (r - 1) * cell < math.sqrt(best_d):
            for dx in range(-r, r + 1):
                for dy in range(-r, r + 1):
                    for dz in range(-r, r + 1):
                        if max(abs(dx), abs(dy), abs(dz)) != r:
                            continue
                        for j in grid.get((c[0] + dx, c[1] + dy, c[2] + dz), ()):
                            q = dst[j]
                            d = (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2
                            if d < best_d or (d == best_d and j < best):
                                best, best_d = j, d
            r += 1
        out.append(str(best))
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
