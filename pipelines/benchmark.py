#!/usr/bin/env python3
"""Speed and memory of the pfc stages, measured from outside as whole processes.

  benchmark.py pairs   [--runs N] ...   every stage of cat0--cat6 and centaur0--centaur1,
                                        single thread and on all cores, and the whole match
  benchmark.py scaling [--sizes ...]    the same shape at several resolutions (pfc-remesh):
                                        time and peak memory of every stage, growth exponents, C

Each figure is the median over the runs; wall time from a monotonic clock around
the process, peak memory (max resident set) from the kernel's accounting of the
finished process (wait4). Results go to stdout as Markdown and to OUT/*.json.
Driven by pipelines/bench.mk (make -f pipelines/bench.mk benchmark | scaling).
"""
import argparse
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time

PAPER_SECONDS = {"cat": 180.0, "centaur": 90.0, "horse": None}


def run(cmd, quiet=True, env=None):
    """Runs cmd; returns (wall seconds, peak RSS in KiB, user+sys seconds). Raises on failure."""
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL if quiet else None,
                            stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    err = proc.stderr.read().decode(errors="replace")
    proc.stderr.close()
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        raise SystemExit("benchmark: command failed (exit %d): %s\n%s" % (code, " ".join(cmd), err.strip()))
    return wall, usage.ru_maxrss, usage.ru_utime + usage.ru_stime


def class_of(name):
    return name.rstrip("0123456789")


HUGEPAGES_TUNABLE = "glibc.malloc.hugetlb=1"


def machine_line():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = "?"
    try:
        with open("/proc/meminfo") as f:
            mem = "%.0f GiB" % (int(f.readline().split()[1]) / 1024 / 1024)
    except (OSError, ValueError, IndexError):
        pass
    line = "%s, %d cores (%s), %s RAM, %s" % (platform.node() or "host", os.cpu_count() or 0, cpu, mem,
                                             platform.platform())
    if HUGEPAGES_TUNABLE in os.environ.get("GLIBC_TUNABLES", ""):
        line += "; malloc on transparent huge pages (GLIBC_TUNABLES=%s)" % HUGEPAGES_TUNABLE
    return line


def stage_commands(bin_dir, mesh, name, out, params, threads):
    """The per-mesh chain as (stage, command) in order."""
    t = [] if threads == 0 else ["--threads", str(threads)]
    p = lambda s: os.path.join(out, name + s)
    smooth = []
    if params.get("SMOOTH", "0") != "0":  # as match.mk: the later stages read the smoothed copy
        smooth = [("smooth", [bin_dir + "/pfc-smooth", "-q", "--iterations", params["SMOOTH"], "--min-noise",
                              params["SMOOTH_NOISE"], *t, mesh, "-o", p(".smooth.off")])]
        mesh = p(".smooth.off")
    return smooth + [
        ("curvature", [bin_dir + "/pfc-curvature", "-q", "--radius", params["RADIUS"], *t, mesh, "-o", p(".curv.ply")]),
        ("critical", [bin_dir + "/pfc-critical", "-q", p(".curv.ply"), "-o", p(".crit.json")]),
        ("persistence", [bin_dir + "/pfc-persistence", "-q", "--kappa", params["KAPPA"], p(".crit.json"),
                         "-o", p(".pers.json")]),
        ("sample", [bin_dir + "/pfc-sample", "-q", "--count", params["SAMPLES"], "--geodesic", params["GEODESIC"],
                    mesh, "-o", p(".samples.json")]),
        ("features", [bin_dir + "/pfc-features", "-q", "--geodesic", params["GEODESIC"], *t, p(".pers.json"),
                      "--mesh", mesh, "--samples", p(".samples.json"), "-o", p(".desc.json")]),
    ]


def pair_commands(bin_dir, mesh_a, mesh_b, name_a, name_b, out, params, threads, sym=None, truth=None):
    t = [] if threads == 0 else ["--threads", str(threads)]
    d = lambda s: os.path.join(out, s)
    dense = os.environ.get("DENSE", "1") != "0"  # as match.mk: the dense map, pfc-pair, the dense evaluation
    ev = [bin_dir + "/pfc-evaluate", "-q", "--geodesic", params["GEODESIC"], *t, d("correspondences.json"),
          "--mesh-a", mesh_a, "-o", d("evaluation.json")]
    if dense:
        ev += ["--map", d("map.json"), "--mesh-b", mesh_b]
    if sym:
        ev += ["--sym", sym]
    if truth:
        ev += ["--truth", truth]
    return [
        ("assign", [bin_dir + "/pfc-assign", "-q", d(name_a + ".desc.json"), d(name_b + ".desc.json"),
                    "-o", d("sigma1.json")]),
        ("kernel", [bin_dir + "/pfc-kernel", "-q", "--tau", params["TAU"], *t, d("sigma1.json"), "-o",
                    d("sigma2.json")]),
        ("complete", [bin_dir + "/pfc-complete", "-q", "--tau", params["TAU"], *t, d("sigma2.json"),
                      "-o", d("sigma3.json" if dense else "correspondences.json")]),
    ] + ([("dense", [bin_dir + "/pfc-dense", "-q", "--k-end", params["DENSE_K"], "--coarse-vertices",
                     params["DENSE_COARSE"], *t, d("sigma3.json"), "--mesh-a", mesh_a, "--mesh-b", mesh_b,
                     "-o", d("map.json")]),
          ("pair", [bin_dir + "/pfc-pair", "-q", "--radius", params["PAIR_RADIUS"], d("sigma3.json"),
                    "--map", d("map.json"), "--mesh-a", mesh_a, "--mesh-b", mesh_b,
                    "-o", d("correspondences.json")])] if dense else []) + [
        ("evaluate", ev),
    ]


def read_params(pipelines):
    params = {}
    with open(os.path.join(pipelines, "params.mk")) as f:
        for line in f:
            line = line.strip()
            if "?=" in line and not line.startswith("#"):
                k, v = line.split("?=", 1)
                params[k.strip()] = v.strip()
    for k in list(params):
        if k in os.environ:
            params[k] = os.environ[k]
    return params


def stages_once(args, params, mesh_a, mesh_b, out, threads, sym=None, truth=None):
    """All stages of one pair, one after the other: {(stage, mesh): (wall, kib, cpu)} and the evaluation."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    na = os.path.splitext(os.path.basename(mesh_a))[0]
    nb = os.path.splitext(os.path.basename(mesh_b))[0]
    if nb == na:
        nb += "-b"
    res = {}
    for mesh, name in ((mesh_a, na), (mesh_b, nb)):
        for stage, cmd in stage_commands(args.bin, mesh, name, out, params, threads):
            res[(stage, name)] = run(cmd)
    if params.get("SMOOTH", "0") != "0":
        mesh_a = os.path.join(out, na + ".smooth.off")  # evaluated on mesh a as the stages saw it
        mesh_b = os.path.join(out, nb + ".smooth.off")
    for stage, cmd in pair_commands(args.bin, mesh_a, mesh_b, na, nb, out, params, threads, sym, truth):
        res[(stage, "pair")] = run(cmd)
    with open(os.path.join(out, "evaluation.json")) as f:
        ev = json.load(f)
    return res, ev, na, nb


def whole_match(args, mesh_a, mesh_b, out, jobs, threads, sym=None, truth=None):
    """The match pipeline from the two mesh files to the evaluation: (wall, peak KiB)."""
    shutil.rmtree(out, ignore_errors=True)
    cmd = ["make", "-s", "-f", os.path.join(args.pipelines, "match.mk"), "A=" + mesh_a, "B=" + mesh_b,
           "OUT=" + out, "BIN=" + args.bin, "RENDER=0", "EVALUATE=1", "-j%d" % jobs]
    if sym:
        cmd.append("SYM=" + sym)
    if truth:
        cmd.append("TRUTH=" + truth)
    if threads:
        for s in ("CURVATURE", "FEATURES", "KERNEL", "COMPLETE", "DENSE", "EVALUATE"):
            cmd.append("%s_FLAGS=--threads %d" % (s, threads))
    return run(cmd)


def med(xs):
    return statistics.median(xs)


def cmd_pairs(args):
    params = read_params(args.pipelines)
    report = {"machine": machine_line(), "runs": args.runs, "params": params, "pairs": []}
    lines = ["# pfc benchmark", "", "Machine: " + report["machine"], "",
             "Parameters: " + ", ".join("%s=%s" % kv for kv in sorted(params.items())) +
             "; median of %d runs; wall seconds, peak resident memory in MiB." % args.runs, ""]
    for pair in args.pairs:
        a, b = pair.split("--")
        mesh_a, mesh_b = os.path.join(args.data, a + ".off"), os.path.join(args.data, b + ".off")
        sym = os.path.join(args.data, class_of(a) + ".sym.txt")
        sym = sym if os.path.exists(sym) else None
        work = os.path.join(args.out, pair)
        per = {1: [], 0: []}  # threads -> list of per-run results
        ev = None
        for threads in (1, 0):
            for _ in range(args.runs):
                res, ev, na, nb = stages_once(args, params, mesh_a, mesh_b, os.path.join(work, "stages"), threads, sym)
                per[threads].append(res)
        whole = {}
        for label, jobs, threads in (("1 thread (make -j1, --threads 1)", 1, 1), ("both cores (make -j2)", 2, 0)):
            runs = [whole_match(args, mesh_a, mesh_b, os.path.join(work, "match"), jobs, threads, sym)
                    for _ in range(args.runs)]
            whole[label] = (med([r[0] for r in runs]), max(r[1] for r in runs), [r[0] for r in runs],
                            med([r[2] for r in runs]))
        keys = list(per[1][0].keys())
        rows = []
        for key in keys:
            w1 = med([r[key][0] for r in per[1]])
            w2 = med([r[key][0] for r in per[0]])
            mem = max(max(r[key][1] for r in per[1]), max(r[key][1] for r in per[0])) / 1024
            c1 = med([r[key][2] for r in per[1]])
            rows.append((key[0], key[1], w1, w2, mem, c1))
        lines.append("## %s" % pair)
        lines.append("")
        lines.append("| stage | mesh | wall, 1 thread | CPU, 1 thread | wall, all cores | peak MiB |")
        lines.append("|---|---|---:|---:|---:|---:|")
        for st, mesh, w1, w2, mem, c1 in rows:
            lines.append("| %s | %s | %.3f | %.3f | %.3f | %.0f |" % (st, mesh, w1, c1, w2, mem))
        s1 = sum(r[2] for r in rows)
        s2 = sum(r[3] for r in rows)
        sc = sum(r[5] for r in rows)
        lines.append("| all stages, one after the other | | %.3f | %.3f | %.3f | |" % (s1, sc, s2))
        lines.append("")
        paper = PAPER_SECONDS.get(class_of(a))
        for label, (w, kib, ws, cpu) in whole.items():
            ratio = " = paper's %.0f s / %.1f" % (paper, paper / w) if paper else ""
            lines.append("- whole match, %s: **%.2f s** wall (runs: %s), %.2f s CPU, peak %.0f MiB%s" %
                         (label, w, ", ".join("%.2f" % x for x in ws), cpu, kib / 1024, ratio))
        lines.append("- result: C = %.4f, %d correspondences (%d correct, %d symmetric, %d mismatches)" %
                     (ev["C"], ev["n_correspondences"], ev["n_correct"], ev["n_symmetric"], ev["n_mismatch"]))
        lines.append("")
        report["pairs"].append({"pair": pair, "stages": [
            {"stage": st, "mesh": m, "wall_1_thread": w1, "cpu_1_thread": c1, "wall_all_cores": w2, "peak_mib": mem}
            for st, m, w1, w2, mem, c1 in rows],
            "whole": {k: {"wall_median": v[0], "walls": v[2], "cpu_median": v[3], "peak_mib": v[1] / 1024}
                      for k, v in whole.items()},
            "C": ev["C"], "n_correspondences": ev["n_correspondences"], "paper_seconds": paper})
    text = "\n".join(lines)
    print(text)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "benchmark.md"), "w") as f:
        f.write(text + "\n")
    with open(os.path.join(args.out, "benchmark.json"), "w") as f:
        json.dump(report, f, indent=1)


def fit_exponent(ns, ts):
    """Least-squares slope of log t against log n."""
    pts = [(math.log(n), math.log(t)) for n, t in zip(ns, ts) if t > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else float("nan")


def mesh_vertices(path):
    with open(path) as f:
        for line in f:
            t = line.split("#", 1)[0].split()
            if not t:
                continue
            if t[0].endswith("OFF") and len(t) == 1:
                continue
            nums = t[1:] if t[0].endswith("OFF") else t
            return int(nums[0])
    return 0


def cmd_scaling(args):
    params = read_params(args.pipelines)
    a, b = args.pair.split("--")
    src_a, src_b = os.path.join(args.data, a + ".off"), os.path.join(args.data, b + ".off")
    sym_src = os.path.join(args.data, class_of(a) + ".sym.txt")
    meshes = os.path.join(args.out, "meshes")
    os.makedirs(meshes, exist_ok=True)
    remesh = args.bin + "/pfc-remesh"
    series = []  # (label, mesh a, mesh b, sym)
    have_sym = os.path.exists(sym_src)
    for size in args.sizes:
        label = size
        ma, mb = os.path.join(meshes, "%s.%s.off" % (a, label)), os.path.join(meshes, "%s.%s.off" % (b, label))
        sym = os.path.join(meshes, "%s.%s.sym.txt" % (class_of(a), label)) if have_sym else None
        sym_args = ["--sym", sym_src, "--sym-out", sym] if have_sym else []
        if size == "orig":
            ma, mb, sym = src_a, src_b, (sym_src if have_sym else None)
        elif size.startswith("dec"):
            target = size[3:]
            amap = os.path.join(meshes, "%s.%s.map" % (a, label))
            if not os.path.exists(mb):
                run([remesh, "decimate", "--vertices", target, src_a, "-o", ma, "--map", amap, *sym_args])
                run([remesh, "transfer", "--like", ma, "--map", amap, src_b, "-o", mb])
        elif size.startswith("loop"):
            levels = size[4:]
            if not os.path.exists(mb):
                run([remesh, "loop", "--levels", levels, src_a, "-o", ma, *sym_args])
                run([remesh, "loop", "--levels", levels, src_b, "-o", mb])
        else:
            raise SystemExit("benchmark: unknown size '%s' (orig, decN, loopN)" % size)
        series.append((label, ma, mb, sym))
    rows = []
    for label, ma, mb, sym in series:
        n = mesh_vertices(ma)
        runs = 1 if n > 200000 else args.runs
        results = []
        for _ in range(runs):
            res, ev, na, nb = stages_once(args, params, ma, mb, os.path.join(args.out, "runs", label), 0, sym)
            results.append(res)
        whole = [whole_match(args, ma, mb, os.path.join(args.out, "match", label), 2, 0, sym) for _ in range(runs)]
        stage_fig = {}
        for key in results[0]:
            st = key[0]
            if key[1] not in ("pair", na):  # stages of mesh a and the pair stages
                continue
            stage_fig[st] = (med([r[key][0] for r in results]), max(r[key][1] for r in results) / 1024,
                             med([r[key][2] for r in results]))
        rows.append({"size": label, "vertices": n, "stages": stage_fig, "whole_wall": med([w[0] for w in whole]),
                     "whole_cpu": med([w[2] for w in whole]),
                     "whole_peak_mib": max(w[1] for w in whole) / 1024, "C": ev["C"],
                     "n_correspondences": ev["n_correspondences"], "runs": runs})
        print("scaling: %s (%d vertices) done: whole match %.2f s, C %.4f" %
              (label, n, rows[-1]["whole_wall"], ev["C"]), file=sys.stderr)
    stages = list(rows[0]["stages"].keys())
    lines = ["# pfc scaling series: %s at several resolutions" % args.pair, "",
             "Machine: " + machine_line(), "",
             "Meshes: pfc-remesh (decN: decimated to N vertices, the deformed pose given the same "
             "connectivity; loopL: L levels of Loop subdivision of both poses), identity ground truth. "
             "Per stage: wall seconds / CPU seconds / peak MiB of mesh a's process (pair stages: the pair); whole match: "
             "make -j2 from the two OFF files to the evaluation. Growth exponent: least-squares slope of "
             "log(CPU seconds) over log(vertices), sizes from 100k vertices up (start-up no longer dominates; "
             "CPU rather than wall time, which a shared machine inflates).",
             "", "| stage | " + " | ".join("%s (%d)" % (r["size"], r["vertices"]) for r in rows) + " | exponent |",
             "|---|" + "---:|" * (len(rows) + 1)]
    big = [r for r in rows if r["vertices"] >= 100000]
    for st in stages:
        cells = ["%.2f / %.2f / %.0f" % (r["stages"][st][0], r["stages"][st][2], r["stages"][st][1]) for r in rows]
        e = fit_exponent([r["vertices"] for r in big], [r["stages"][st][2] for r in big])
        lines.append("| %s | %s | %.2f |" % (st, " | ".join(cells), e))
    e = fit_exponent([r["vertices"] for r in big], [r["whole_cpu"] for r in big])
    lines.append("| whole match | %s | %.2f |" % (" | ".join("%.2f / %.2f / %.0f" % (r["whole_wall"], r["whole_cpu"],
                                                                                     r["whole_peak_mib"])
                                                      for r in rows), e))
    lines.append("| C | %s | |" % " | ".join("%.4f" % r["C"] for r in rows))
    lines.append("| correspondences | %s | |" % " | ".join(str(r["n_correspondences"]) for r in rows))
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(args.out, "scaling.md"), "w") as f:
        f.write(text + "\n")
    with open(os.path.join(args.out, "scaling.json"), "w") as f:
        json.dump({"machine": machine_line(), "pair": args.pair, "rows": rows}, f, indent=1)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["pairs", "scaling"])
    ap.add_argument("--bin", default=os.path.join(here, "..", "build", "bin"))
    ap.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data", "tosca"))
    ap.add_argument("--out", default="out/bench")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--hugepages", action="store_true",
                    help="run every command with GLIBC_TUNABLES=%s (glibc >= 2.35: large allocations on "
                         "transparent huge pages, fewer page faults and TLB misses)" % HUGEPAGES_TUNABLE)
    ap.add_argument("--pairs", nargs="+", default=["cat0--cat6", "centaur0--centaur1"])
    ap.add_argument("--pair", default="cat0--cat6", help="scaling: the pair")
    ap.add_argument("--sizes", nargs="+", default=["dec5000", "orig", "loop1", "loop2", "loop3"])
    args = ap.parse_args()
    args.bin = os.path.abspath(args.bin)
    args.data = os.path.abspath(args.data)
    args.pipelines = here
    if not os.path.isdir(args.data):
        raise SystemExit("benchmark: no data directory %s (give --data)" % args.data)
    if args.hugepages:
        tun = os.environ.get("GLIBC_TUNABLES", "")
        os.environ["GLIBC_TUNABLES"] = (tun + ":" if tun else "") + HUGEPAGES_TUNABLE
    else:
        # Defined (maybe empty), so that match.mk does not turn huge pages on.
        os.environ["GLIBC_TUNABLES"] = os.environ.get("GLIBC_TUNABLES", "")
    if args.runs < 1:
        raise SystemExit("benchmark: --runs must be >= 1")
    if args.mode == "pairs":
        cmd_pairs(args)
    else:
        args.out = os.path.join(args.out, "scaling")
        cmd_scaling(args)


if __name__ == "__main__":
    main()
