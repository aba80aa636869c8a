#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""gics.dataset against the command line, on the jobs of issue 36, interleaved in one run.

Scenarios (--scenario, repeatable; default all three):
  small   heat descriptors of four TOSCA 5k shapes: four `gics descriptors` runs in a row
          against one `python3 -m gics.dataset descriptors` (target: at most 1.1x the CLI);
  eval    the README's eval example (cat0 against cat1, cat2, gics:x4 and wks, symmetric):
          `gics eval --no-cache` against `gics.dataset eval` (target: at most 1.1x);
  exact   exact descriptors of two TOSCA 5k shapes (cat0, centaur0): two `gics descriptors -m
          exact` runs against `gics.dataset descriptors -m exact` (target: at least 1.8x faster
          on 2 cores). --cli-threads 1 adds one-thread CLI runs (what a core does alone).
Each pair runs CLI first, then gics.dataset with its defaults (it decides whether to start the
cluster), --repeat times, alternating; the outputs are compared bit for bit; the load average
(os.getloadavg, 1 min) is printed before and after each run.

From the cluster runs' summary.json: the overhead per task (worker time not spent inside a
task: scheduling, transfer, result handling) as a share of the mean task time (target: at most
1 %), and the wall time expected on N hosts of C cores:
    start + ceil(blocks / (N*C)) * (mean task + overhead) + merge,
the blocks being independent (what the README quotes).

    PYTHONPATH=build/python /usr/bin/python3 bench/dataset_bench.py [--scenario small]
        [--cli build/app/gics] [--repeat 1] [--cli-threads 1] [--json out.json]

$GICS_DATA (default ../shared/data beside the repository) holds tosca_5k_bcicp. Run it on an
otherwise idle machine: it refuses to time when the 1-minute load is above --max-load (default
0.5) unless --force.
"""

import argparse
import json
import math
import os
import pathlib
import resource
import shutil
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def load():
    return os.getloadavg()[0]


def timed(command, env=None):
    """(wall, CPU of the child, load before, load after); exits on failure."""
    before = load()
    cpu0, t0 = child_cpu(), time.perf_counter()
    r = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                       env=env)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"dataset_bench: {' '.join(map(str, command))} failed:\n{r.stderr}")
    return {"wall": wall, "cpu": child_cpu() - cpu0, "load_before": before,
            "load_after": load(), "stderr": r.stderr}


def same_files(a, b, names):
    return all((a / n).read_bytes() == (b / n).read_bytes() for n in names)


def dataset(*args):
    return [sys.executable, "-m", "gics.dataset", *map(str, args)]


def scenario_descriptors(args, tmp, meshes, method, label, runs):
    cli_runs, ours = [], []
    for i in range(args.repeat):
        cli_out, our_out = tmp / f"{label}-cli-{i}", tmp / f"{label}-ours-{i}"
        cli_out.mkdir()
        t = {"wall": 0.0, "cpu": 0.0, "load_before": load()}
        for mesh in meshes:
            r = timed([args.cli, "descriptors", mesh, "-m", method, "-o",
                       cli_out / f"{pathlib.Path(mesh).stem}.npy"])
            t["wall"] += r["wall"]
            t["cpu"] += r["cpu"]
        t["load_after"] = load()
        cli_runs.append(t)
        r = timed(dataset("descriptors", *meshes, "-m", method, "-q", "-o", our_out))
        r["summary"] = json.loads((our_out / "summary.json").read_text())
        ours.append(r)
        names = [f"{pathlib.Path(m).stem}{x}" for m in meshes for x in (".npy", ".json")]
        if not same_files(cli_out, our_out, names):
            sys.exit(f"dataset_bench: {label}: gics.dataset's files differ from gics descriptors'")
        if args.cli_threads:
            t1 = {"wall": 0.0, "cpu": 0.0, "load_before": load()}
            for mesh in meshes:
                r1 = timed([args.cli, "descriptors", mesh, "-m", method, "-j",
                            str(args.cli_threads), "-o", tmp / f"{label}-j-{i}.npy"])
                t1["wall"] += r1["wall"]
                t1["cpu"] += r1["cpu"]
            t1["load_after"] = load()
            runs.setdefault(f"{label}-cli-j{args.cli_threads}", []).append(t1)
    runs[f"{label}-cli"] = cli_runs
    runs[f"{label}-dataset"] = ours


def scenario_eval(args, tmp, shapes, runs):
    common = ["--reference", shapes / "cat0.off", "--shapes", shapes / "cat1.off",
              shapes / "cat2.off", "--gt", "vts", "--symmetric", "-d", "gics:x4", "-d", "wks"]
    cli_runs, ours = [], []
    for i in range(args.repeat):
        cli_out, our_out = tmp / f"eval-cli-{i}", tmp / f"eval-ours-{i}"
        cli_runs.append(timed([args.cli, "eval", *common, "--no-cache", "-o", cli_out]))
        r = timed(dataset("eval", *common, "-q", "-o", our_out))
        r["summary"] = json.loads((our_out / "summary.json").read_text())
        ours.append(r)
        csvs = sorted(p.relative_to(cli_out) for p in cli_out.rglob("*.csv"))
        if not csvs or not same_files(cli_out, our_out, csvs):
            sys.exit("dataset_bench: eval: gics.dataset's curves differ from gics eval's")
    runs["eval-cli"] = cli_runs
    runs["eval-dataset"] = ours


def cluster_figures(summary):
    """(blocks, mean task s, overhead per task s, start-up and merge s) of a run's summary."""
    s = summary.get("seconds") or summary["dataset"]["seconds"]
    c = summary.get("counts") or summary["dataset"]["counts"]
    tasks = c["computed"] - (1 if summary.get("block") == "auto" else 0)  # the probe
    return c["computed"], s["tasks"] / max(tasks, 1), s["overhead_per_block"], s


def report(runs, walls):
    print("\n| job | run | wall (s) | CPU (s) | load before / after |")
    print("|---|---|---|---|---|")
    for name, items in runs.items():
        for r in items:
            s = r.get("summary", {})
            where = s.get("scheduler") or s.get("dataset", {}).get("scheduler", "")
            print(f"| {name} | {where} | {r['wall']:.2f} | {r['cpu']:.2f} | "
                  f"{r['load_before']:.2f} / {r['load_after']:.2f} |")
    for label, target in (("small", 1.1), ("eval", 1.1), ("exact", 1 / 1.8)):
        if f"{label}-cli" not in runs:
            continue
        cli = min(r["wall"] for r in runs[f"{label}-cli"])
        ours = min(r["wall"] for r in runs[f"{label}-dataset"])
        ok = ours / cli <= target
        print(f"{label}: gics.dataset / CLI = {ours / cli:.3f} (target <= {target:.3f}: "
              f"{'met' if ok else 'NOT met'})")
        walls[label] = {"cli": cli, "dataset": ours, "ratio": ours / cli, "target": target}
        if f"{label}-cli-j1" in runs:
            one = min(r["wall"] for r in runs[f"{label}-cli-j1"])
            print(f"  against the one-thread CLI ({one:.2f} s): {one / ours:.2f}x faster")
            walls[label]["cli_one_thread"] = one


def scaling(runs):
    """Per-task overhead and the N-host estimate from the largest cluster run."""
    def where(r):
        s = r["summary"]
        return s.get("scheduler") or s.get("dataset", {}).get("scheduler", "")

    candidates = [r for items in runs.values() for r in items
                  if "summary" in r and ("cluster" in where(r) or "://" in where(r))]
    if not candidates:
        print("\nno run used a cluster: no per-task overhead to report")
        return None
    r = max(candidates, key=lambda x: x["wall"])
    blocks, task, overhead, s = cluster_figures(r["summary"])
    inside = s["blocks_wall"]
    outside = r["wall"] - inside  # interpreter, planning and probe, cluster start, merge
    print(f"\ncluster run: {blocks} blocks, mean task {task:.3f} s, overhead per task "
          f"{overhead * 1e3:.1f} ms = {100 * overhead / task:.2f} % of a task (target <= 1 %); "
          f"outside the tasks (start, probe, merge) {outside:.2f} s")
    print("expected wall on N hosts of C cores (blocks independent):")
    estimate = {}
    for n, cores in ((1, 2), (4, 16), (16, 16), (64, 16)):
        rounds = math.ceil(blocks / (n * cores))
        wall = outside + rounds * (task + overhead)
        estimate[f"{n}x{cores}"] = wall
        print(f"  N={n:3d}, C={cores:2d}: {wall:8.2f} s ({rounds} round{'s' if rounds > 1 else ''}"
              f"; {blocks} blocks of {task:.2f} s)")
    return {"blocks": blocks, "task_s": task, "overhead_s": overhead,
            "overhead_share": overhead / task, "outside_s": outside, "estimate_s": estimate}


def main():
    data = pathlib.Path(os.environ.get("GICS_DATA", REPO.parent / "shared" / "data"))
    shapes = data / "tosca_5k_bcicp" / "vtx_5k"
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=str(REPO / "build" / "app" / "gics"))
    parser.add_argument("--scenario", action="append", choices=("small", "eval", "exact"))
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--cli-threads", type=int, default=0,
                        help="also time the exact CLI runs with this many threads (0: no)")
    parser.add_argument("--max-load", type=float, default=0.5)
    parser.add_argument("--force", action="store_true", help="time even on a loaded machine")
    parser.add_argument("--json", help="write the figures here")
    args = parser.parse_args()
    scenarios = args.scenario or ["small", "eval", "exact"]
    if load() > args.max_load and not args.force:
        sys.exit(f"dataset_bench: the 1-minute load is {load():.2f} (> {args.max_load}); "
                 "wait for a quiet machine or pass --force")
    if not shutil.which(args.cli) and not os.access(args.cli, os.X_OK):
        sys.exit(f"dataset_bench: no gics binary at {args.cli}")

    runs, walls = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        if "small" in scenarios:
            four = [shapes / f"{s}.off" for s in ("cat0", "centaur0", "david0", "dog0")]
            scenario_descriptors(args, tmp, four, "heat", "small", runs)
        if "eval" in scenarios:
            scenario_eval(args, tmp, shapes, runs)
        if "exact" in scenarios:
            two = [shapes / "cat0.off", shapes / "centaur0.off"]
            scenario_descriptors(args, tmp, two, "exact", "exact", runs)
    report(runs, walls)
    scale = scaling(runs)
    if args.json:
        for items in runs.values():
            for r in items:
                r.pop("stderr", None)
        pathlib.Path(args.json).write_text(json.dumps(
            {"runs": runs, "walls": walls, "scaling": scale, "cores": os.cpu_count()},
            indent=1) + "\n")


if __name__ == "__main__":
    main()
