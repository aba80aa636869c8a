# SPDX-License-Identifier: MIT
"""`descriptors`: all-vertex GICS descriptors of each shape, in vertex blocks on the workers,
merged into the files `gics descriptors` writes."""

import math
import pathlib
import time

import numpy as np

import gics
from gics import merge_descriptors

from . import _worker
from ._common import (
    FIELD_SECONDS_PER_VERTEX,
    METHODS,
    PROBE_SECONDS,
    Failures,
    ProgressBar,
    blocks_of,
    digest,
    even_blocks,
    read_plan,
    runner,
    task_error,
    worker_count,
    write_json_atomically,
    write_plan,
)


def _shape_key(stem, checksum, options, method):
    return f"{stem}-{checksum}-{digest({'options': options, 'method': method})}"


def _block_done(path, first, last, shape):
    """Whether a block file exists and holds exactly the block (a corrupt one is removed)."""
    if not path.exists():
        return False
    try:
        d = gics.load_descriptors(path)
        ok = (
            d.mesh_checksum == shape["checksum"]
            and d.method == shape["method"]
            and all(d.options[k] == shape["options"][k] for k in ("samples", "ls", "normalized"))
            and np.array_equal(d.unit_radii, shape["unit_radii"])
            and np.array_equal(d.vertices, np.arange(first, last + 1))
        )
    except (gics.Error, OSError):
        ok = False
    if not ok:
        for p in (path, path.with_suffix(".json")):
            try:
                p.unlink()
            except OSError:
                pass
    return ok


class CostModel:
    """Seconds of one core a row (one geodesic field and its signature) costs on a mesh of n
    vertices: k * n, with k the method's prior until `measure` replaces it by a measurement."""

    def __init__(self, method):
        self.k = FIELD_SECONDS_PER_VERTEX[method]
        self.measured = False

    def row_seconds(self, n):
        return self.k * max(n, 1)

    def measure(self, n, seconds_per_row):
        self.k = seconds_per_row / max(n, 1)
        self.measured = True


def probe_count(cost, n):
    """Rows the probe computes: about PROBE_SECONDS of work by the prior, 1 to n."""
    return max(1, min(n, int(math.ceil(PROBE_SECONDS / cost.row_seconds(n)))))


def plan_blocks(folder, n, block, cost, probe):
    """The block ranges of a shape of n rows, and whether `probe` computed the first: `block`
    rows each when given; else those a previous run chose (folder/plan.json, so that a rerun
    resumes with the same files); else blocks of TASK_SECONDS of work by `cost`, measured first
    by probe(count) (it computes rows 0..count-1 as the first block and returns seconds a row)
    when nothing is measured yet."""
    if block:
        return blocks_of(n, block), False
    kept = read_plan(folder, n, with_cost=True)
    if kept:
        if not cost.measured and kept[1] > 0:  # what that run measured
            cost.measure(n, kept[1])
        return kept[0], False
    probed = False
    if not cost.measured:
        count = probe_count(cost, n)
        cost.measure(n, probe(count))
        blocks = [(0, count - 1), *even_blocks(count, n - 1, cost.row_seconds(n))]
        probed = True
    else:
        blocks = even_blocks(0, n - 1, cost.row_seconds(n))
    write_plan(folder, blocks, cost.row_seconds(n))
    return blocks, probed


def descriptors(
    meshes,
    out,
    *,
    samples=100,
    ls=2.0,
    sampling="x4",
    normalized=False,
    method="heat",
    block=None,
    scheduler=None,
    workers=None,
    client=None,
    cluster="auto",
    progress=True,
):
    """All-vertex descriptors of each mesh file into out/<stem>.npy + .json, in vertex blocks
    (`block` vertices each; None: blocks of about a second of work, by the method's cost
    measured on the first shape) on a Dask cluster (`client`, else `scheduler` ADDRESS, else a
    LocalCluster of `workers` processes), or in this process on every core when the work is
    too little to need a cluster (`cluster` "auto"; "yes" or "no" decide). Returns the summary
    (also written to out/summary.json)."""
    if method not in METHODS:
        raise ValueError(f"method '{method}': expected one of {', '.join(METHODS)}")
    if block is not None and block < 1:
        raise ValueError("block must be at least 1")
    if cluster not in ("auto", "yes", "no"):
        raise ValueError(f"cluster '{cluster}': expected auto, yes or no")
    meshes = [str(m) for m in meshes]
    options = {"samples": samples, "ls": ls, "sampling": sampling, "normalized": normalized}
    unit_radii = gics.signature_radii(1.0, **options)  # also validates the options now
    out = pathlib.Path(out).absolute()
    blocks_root = out / ".blocks"
    blocks_root.mkdir(parents=True, exist_ok=True)
    wall_start = time.perf_counter()

    shapes, failures, stems = [], Failures(), {}
    cost = CostModel(method)
    for mesh_path in meshes:
        path = pathlib.Path(mesh_path).absolute()
        stem = path.stem
        if stem in stems:
            failures.add(mesh_path, f"its output {stem}.npy is also that of {stems[stem]}")
            continue
        try:
            mesh = gics.read_mesh(path)
        except (gics.Error, OSError) as e:
            failures.add(mesh_path, str(e))
            continue
        stems[stem] = str(mesh_path)
        _worker.adopt(str(path), mesh)  # for the probe, and the tasks if they run here
        key = _shape_key(stem, mesh.checksum, options, method)
        folder = blocks_root / key
        folder.mkdir(exist_ok=True)

        def probe(count, path=str(path), checksum=mesh.checksum, folder=folder):
            def rows(solver, count):
                return gics.descriptors(solver, vertices=np.arange(count), threads=1, **options)

            seconds, d = _worker.probe(path, method, checksum, count, rows)
            d.save(folder / f"0-{count - 1}.npy")
            return seconds

        try:
            blocks, probed = plan_blocks(folder, mesh.n_vertices, block, cost, probe)
        except (gics.Error, OSError) as e:
            failures.add(mesh_path, str(e))
            continue
        shape = {
            "mesh": str(mesh_path),
            "path": str(path),
            "name": stem,
            "checksum": mesh.checksum,
            "method": method,
            "options": options,
            "unit_radii": unit_radii,
            "vertices": mesh.n_vertices,
            "folder": folder,
            "blocks": blocks,
            "row_seconds": cost.row_seconds(mesh.n_vertices),
            "probed": probed,
            "pending": 0,
            "computed": 0,
            "skipped": 0,
            "error": None,
        }
        shapes.append(shape)
        del mesh

    todo = []
    for shape in shapes:
        for first, last in shape["blocks"]:
            block_path = shape["folder"] / f"{first}-{last}.npy"
            if _block_done(block_path, first, last, shape):
                probe_block = shape["probed"] and first == 0
                shape["computed" if probe_block else "skipped"] += 1
            else:
                todo.append((shape, first, last, block_path))
                shape["pending"] += 1

    task_seconds, load_seconds, compute_wall = 0.0, 0.0, 0.0
    where, n_workers, n_tasks = "none needed", 0, 0
    work = sum((last - first + 1) * shape["row_seconds"] for shape, first, last, _ in todo)

    def finish(shape):
        if shape["error"] is not None:
            return
        try:
            parts = [
                gics.load_descriptors(shape["folder"] / f"{first}-{last}.npy")
                for first, last in shape["blocks"]
            ]
            merged = merge_descriptors(parts)
            del parts
            merged.save(out / f"{shape['name']}.npy")
        except (gics.Error, OSError) as e:
            shape["error"] = f"merging its blocks: {e}"
            failures.add(shape["mesh"], shape["error"])

    for shape in shapes:
        if shape["pending"] == 0:
            finish(shape)

    if todo:
        what = f" ({len(todo)} blocks of {len({id(t[0]) for t in todo})} shapes, {method})"
        with runner(work, client=client, scheduler=scheduler, workers=workers,
                    cluster=cluster, what=what) as run:
            bar = ProgressBar(len(todo), work) if progress else None
            tasks = run.queue(bar)
            compute_start = time.perf_counter()
            for shape, first, last, block_path in todo:
                tasks.submit(
                    _worker.compute_block,
                    shape["path"],
                    method,
                    shape["checksum"],
                    first,
                    last,
                    options,
                    str(block_path),
                    key=f"gics-block-{shape['folder'].name}-{first}-{last}",
                    what=shape,
                    cost=(last - first + 1) * shape["row_seconds"],
                )
            for future, shape in tasks:
                if future.status != "finished":  # "error", or "cancelled" by the scheduler
                    if shape["error"] is None:
                        shape["error"] = task_error(future)
                        failures.add(shape["mesh"], shape["error"])
                else:
                    result = future.result()
                    task_seconds += result["seconds"]
                    load_seconds += result["load_seconds"]
                    shape["computed"] += 1
                    n_tasks += 1
                shape["pending"] -= 1
                if shape["pending"] == 0:
                    finish(shape)
            compute_wall = time.perf_counter() - compute_start
            where = run.where
            n_workers = run.workers or worker_count(run.client)

    computed = sum(s["computed"] for s in shapes)
    summary = {
        "command": "descriptors",
        "method": method,
        "options": options,
        "block": block if block else "auto",
        "scheduler": where,
        "workers": n_workers,
        "out": str(out),
        "counts": {
            "shapes": len(meshes),
            "done": sum(1 for s in shapes if s["error"] is None),
            "failed": len(failures.items),
            "blocks": sum(len(s["blocks"]) for s in shapes),
            "computed": computed,
            "skipped": sum(s["skipped"] for s in shapes),
        },
        "shapes": [
            {
                "mesh": s["mesh"],
                "name": s["name"],
                "status": "done" if s["error"] is None else "failed",
                "descriptors": f"{s['name']}.npy" if s["error"] is None else None,
                "mesh_checksum": s["checksum"],
                "vertices": s["vertices"],
                "blocks": len(s["blocks"]),
                "computed": s["computed"],
                "skipped": s["skipped"],
                "blocks_folder": str(s["folder"].relative_to(out)),
                "row_seconds": s["row_seconds"],
            }
            for s in shapes
        ],
        "failed": failures.items,
        "seconds": {
            "wall": time.perf_counter() - wall_start,
            "blocks_wall": compute_wall,
            "tasks": task_seconds,
            "mesh_loads": load_seconds,
            # What running as tasks costs per block: worker time not spent in the tasks.
            "overhead_per_block": (compute_wall * n_workers - task_seconds) / n_tasks
            if n_tasks and n_workers
            else None,
            "estimated_work": work,
        },
    }
    write_json_atomically(out / "summary.json", summary)
    return summary
