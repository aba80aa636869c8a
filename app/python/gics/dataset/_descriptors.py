# SPDX-License-Identifier: MIT
"""`descriptors`: all-vertex GICS descriptors of each shape, in vertex blocks on the workers,
merged into the files `gics descriptors` writes."""

import pathlib
import time

import numpy as np

import gics
from gics import merge_descriptors

from . import _worker
from ._common import (
    METHODS,
    Failures,
    ProgressBar,
    TaskQueue,
    blocks_of,
    connected,
    digest,
    task_error,
    worker_count,
    write_json_atomically,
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


def descriptors(
    meshes,
    out,
    *,
    samples=100,
    ls=2.0,
    sampling="x4",
    normalized=False,
    method="heat",
    block=256,
    scheduler=None,
    workers=None,
    client=None,
    progress=True,
):
    """All-vertex descriptors of each mesh file into out/<stem>.npy + .json, in vertex blocks
    on a Dask cluster (`client`, else `scheduler` ADDRESS, else a LocalCluster of `workers`
    processes). Returns the summary (also written to out/summary.json)."""
    if method not in METHODS:
        raise ValueError(f"method '{method}': expected one of {', '.join(METHODS)}")
    if block < 1:
        raise ValueError("block must be at least 1")
    meshes = [str(m) for m in meshes]
    options = {"samples": samples, "ls": ls, "sampling": sampling, "normalized": normalized}
    unit_radii = gics.signature_radii(1.0, **options)  # also validates the options now
    out = pathlib.Path(out).absolute()
    blocks_root = out / ".blocks"
    blocks_root.mkdir(parents=True, exist_ok=True)
    wall_start = time.perf_counter()

    shapes, failures, stems = [], Failures(), {}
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
        key = _shape_key(stem, mesh.checksum, options, method)
        shape = {
            "mesh": str(mesh_path),
            "path": str(path),
            "name": stem,
            "checksum": mesh.checksum,
            "method": method,
            "options": options,
            "unit_radii": unit_radii,
            "vertices": mesh.n_vertices,
            "folder": blocks_root / key,
            "blocks": blocks_of(mesh.n_vertices, block),
            "pending": 0,
            "computed": 0,
            "skipped": 0,
            "error": None,
        }
        shape["folder"].mkdir(exist_ok=True)
        shapes.append(shape)
        del mesh

    todo = []
    for shape in shapes:
        for first, last in shape["blocks"]:
            block_path = shape["folder"] / f"{first}-{last}.npy"
            if _block_done(block_path, first, last, shape):
                shape["skipped"] += 1
            else:
                todo.append((shape, first, last, block_path))
                shape["pending"] += 1

    task_seconds, load_seconds, compute_wall = 0.0, 0.0, 0.0
    where, n_workers = "none needed", 0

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
        with connected(client, scheduler, workers) as (client, where):
            tasks = TaskQueue(client, ProgressBar(len(todo)) if progress else None)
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
                shape["pending"] -= 1
                if shape["pending"] == 0:
                    finish(shape)
            compute_wall = time.perf_counter() - compute_start
            n_workers = worker_count(client)

    computed = sum(s["computed"] for s in shapes)
    summary = {
        "command": "descriptors",
        "method": method,
        "options": options,
        "block": block,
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
            "overhead_per_block": (compute_wall * n_workers - task_seconds) / computed
            if computed and n_workers
            else None,
        },
    }
    write_json_atomically(out / "summary.json", summary)
    return summary
