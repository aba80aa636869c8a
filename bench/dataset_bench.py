#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""gics.dataset against one process: exact all-vertex descriptors of two TOSCA 5k shapes.

Runs, one after the other on this machine:
  1. `gics descriptors MESH -m exact -o ...` for each shape (one process, all cores), timing the
     wall and the CPU time (user + system of the child);
  2. `python3 -m gics.dataset descriptors MESHES -m exact --workers W --block B` (an embedded
     LocalCluster of W single-threaded worker processes), timing the wall; the run's
     summary.json gives the time inside the tasks and the overhead per block (worker time not
     spent in a task: scheduling, transfer, the mesh load on a worker's first block).
Checks that both give the same matrices bit for bit, then prints the table, the overhead as a
share of the single-process CPU time (issue 18's target: under 5 %), and the wall time one would
expect on N hosts of C cores: cluster start + ceil(blocks / (N*C)) * (mean block time +
overhead per block), the blocks being independent.

    PYTHONPATH=build/python /usr/bin/python3 bench/dataset_bench.py [--cli build/app/gics]
        [--meshes A.off B.off] [--workers 2] [--block 256] [--method exact]

--meshes defaults to cat0 and centaur0 of $GICS_DATA/tosca_5k_bcicp/vtx_5k ($GICS_DATA
defaults to ../shared/data beside the repository). Run it on an otherwise idle machine.
"""

import argparse
import json
import math
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(command, env=None):
    cpu0, t0 = child_cpu(), time.perf_counter()
    r = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                       env=env)
    if r.returncode != 0:
        sys.exit(f"dataset_bench: {' '.join(command)} failed:\n{r.stderr}")
    return time.perf_counter() - t0, child_cpu() - cpu0


def main():
    data = pathlib.Path(os.environ.get("GICS_DATA", REPO.parent / "shared" / "data"))
    shapes = data / "tosca_5k_bcicp" / "vtx_5k"
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=str(REPO / "build" / "app" / "gics"))
    parser.add_argument("--meshes", nargs="+",
                        default=[str(shapes / "cat0.off"), str(shapes / "centaur0.off")])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--block", type=int, default=256)
    parser.add_argument("--method", default="exact")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        cli_wall = cli_cpu = 0.0
        (tmp / "cli").mkdir()
        for mesh in args.meshes:
            wall, cpu = timed([args.cli, "descriptors", mesh, "-m", args.method,
                               "-o", str(tmp / "cli" / (pathlib.Path(mesh).stem + ".npy"))])
            cli_wall += wall
            cli_cpu += cpu
            print(f"gics descriptors {pathlib.Path(mesh).name}: {wall:.2f} s wall, "
                  f"{cpu:.2f} s CPU", file=sys.stderr)
        wall, _ = timed([sys.executable, "-m", "gics.dataset", "descriptors", *args.meshes,
                         "-m", args.method, "--workers", str(args.workers), "--block",
                         str(args.block), "-q", "-o", str(tmp / "dataset")],
                        env=dict(os.environ))
        summary = json.loads((tmp / "dataset" / "summary.json").read_text())
        for mesh in args.meshes:
            stem = pathlib.Path(mesh).stem
            same = all((tmp / "cli" / f"{stem}{x}").read_bytes() ==
                       (tmp / "dataset" / f"{stem}{x}").read_bytes() for x in (".npy",))
            if not same:
                sys.exit(f"dataset_bench: {stem}.npy differs from gics descriptors'")

    s, c = summary["seconds"], summary["counts"]
    blocks = c["computed"]
    per_block = s["tasks"] / blocks
    overhead = s["overhead_per_block"]
    startup = wall - s["blocks_wall"]
    print(f"\n{len(args.meshes)} shapes, {args.method}, {blocks} blocks of {args.block} "
          f"vertices, {summary['workers']} workers")
    print("| run | wall (s) |")
    print("|---|---|")
    print(f"| gics descriptors, one process a shape | {cli_wall:.2f} |")
    print(f"| gics.dataset, LocalCluster of {args.workers} | {wall:.2f} |")
    print(f"\nratio dataset / one process: {wall / cli_wall:.3f}")
    print(f"tasks {s['tasks']:.2f} s (mean block {per_block * 1e3:.1f} ms), mesh loads "
          f"{s['mesh_loads']:.2f} s; cluster start and merge {startup:.2f} s")
    print(f"overhead per block: {overhead * 1e3:.1f} ms = "
          f"{100 * overhead * blocks / cli_cpu:.2f} % of the single-process CPU time "
          f"({cli_cpu:.1f} s)")
    print("\nexpected wall on N hosts of C cores (blocks independent):")
    for n, cores in ((1, 2), (4, 16), (16, 16), (64, 16)):
        rounds = math.ceil(blocks / (n * cores))
        print(f"  N={n:3d}, C={cores:2d}: {startup + rounds * (per_block + overhead):7.2f} s "
              f"({rounds} round{'s' if rounds > 1 else ''})")


if __name__ == "__main__":
    main()
