# SPDX-License-Identifier: MIT
"""Whole datasets on a Dask cluster: `python3 -m gics.dataset descriptors MESH... --out DIR`.

Each shape's all-vertex descriptors are split into blocks of vertices (--block, 256 by default)
computed as tasks on Dask workers (dask.distributed), so that one large shape spreads over many
workers. Every task loads its mesh from the path (once per worker process: the solver is kept
for the next block of the same shape) and writes its block atomically as
DIR/.blocks/<shape key>/<first>-<last>.npy + .json (the files of gics.Descriptors.save). A rerun
skips the blocks whose files exist and load correctly, so an interrupted run resumes.

When all blocks of a shape are done they are merged (gics.merge_descriptors) into DIR/<stem>.npy
and DIR/<stem>.json, the files `gics descriptors MESH -o DIR/<stem>.npy` writes (the same
matrix, bit for bit). A shape that fails is named in DIR/summary.json and on stderr while the
others complete; the exit status is then 1.

Without --scheduler an embedded LocalCluster runs --workers single-threaded worker processes
(one per core by default) and is closed at the end; with --scheduler ADDRESS a running cluster
is used (`dask scheduler` and `dask worker ADDRESS` processes: every host needs the gics package
and the meshes and DIR at the same paths, e.g. on shared storage).
"""

import argparse
import collections
import hashlib
import json
import logging
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

import gics
from gics import merge_descriptors

__all__ = ["descriptors", "main"]

METHODS = ("heat", "exact", "fmm", "dijkstra")

# ---------------------------------------------------------------------------------------------
# Worker side

# Solvers of this worker process, most recently used last: (path, method) -> GeodesicSolver.
# A few are kept so that a worker moving between the blocks of some shapes does not reload
# and refactor the mesh for each block.
_SOLVERS = collections.OrderedDict()
_SOLVERS_KEPT = 4


def _solver(path, method, checksum):
    key = (path, method)
    solver = _SOLVERS.get(key)
    if solver is not None and solver.mesh.checksum == checksum:
        _SOLVERS.move_to_end(key)
        return solver, False
    mesh = gics.read_mesh(path)
    if mesh.checksum != checksum:
        raise gics.MeshError(
            f"{path}: the mesh changed during the run (checksum {mesh.checksum}, "
            f"expected {checksum})"
        )
    solver = gics.GeodesicSolver(mesh, method=method)
    _SOLVERS[key] = solver
    _SOLVERS.move_to_end(key)
    while len(_SOLVERS) > _SOLVERS_KEPT:
        _SOLVERS.popitem(last=False)
    return solver, True


def compute_block(path, method, checksum, first, last, options, block_path):
    """One task: the descriptors of vertices first..last (inclusive) of the mesh at `path`,
    written atomically to `block_path` (.npy and its .json). Returns timings for the report."""
    start = time.perf_counter()
    solver, loaded = _solver(path, method, checksum)
    ready = time.perf_counter()
    d = gics.descriptors(solver, vertices=np.arange(first, last + 1), threads=1, **options)
    d.save(block_path)
    end = time.perf_counter()
    return {
        "seconds": end - start,
        "load_seconds": ready - start if loaded else 0.0,
        "pid": os.getpid(),
    }


# ---------------------------------------------------------------------------------------------
# Driver side


def _shape_key(stem, checksum, options, method):
    key = json.dumps({"options": options, "method": method}, sort_keys=True)
    return f"{stem}-{checksum}-{hashlib.sha1(key.encode()).hexdigest()[:12]}"


def _blocks(n_vertices, block):
    return [(first, min(first + block, n_vertices) - 1) for first in range(0, n_vertices, block)]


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


def _write_json_atomically(path, data):
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "w") as f:
            json.dump(data, f, indent=1)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


class _ProgressBar:
    """blocks done / total, elapsed and an estimate, on one line of stderr."""

    def __init__(self, total, stream=sys.stderr):
        self.total, self.done, self.stream = total, 0, stream
        self.start = time.monotonic()
        self.last = 0.0
        self.tty = hasattr(stream, "isatty") and stream.isatty()

    def _line(self):
        elapsed = time.monotonic() - self.start
        width = 30
        filled = int(width * self.done / self.total) if self.total else width
        eta = elapsed * (self.total - self.done) / self.done if self.done else float("nan")
        eta_text = f"{eta:.0f}s" if eta == eta else "?"
        return (
            f"blocks [{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total}"
            f"  {elapsed:.1f}s elapsed, ~{eta_text} left"
        )

    def update(self, done):
        self.done = done
        now = time.monotonic()
        final = done >= self.total
        # A terminal gets the line redrawn; a log gets a line every few seconds and the last.
        if self.tty and (final or now - self.last >= 0.1):
            self.stream.write("\r" + self._line() + "\033[K")
            if final:
                self.stream.write("\n")
        elif not self.tty and (final or now - self.last >= 5.0):
            self.stream.write(self._line() + "\n")
        else:
            return
        self.last = now
        self.stream.flush()


def _start_client(scheduler, workers):
    """(client, cluster or None, description)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler, timeout="20s")
        return client, None, scheduler
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=":0",  # a free port: runs side by side do not collide
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    return client, cluster, f"local cluster of {workers} worker processes"


def _dashboard(client, local):
    """The dashboard's address, where the scheduler runs one (locally: where bokeh is here)."""
    try:
        if local:
            import bokeh  # noqa: F401  (without it the dashboard is an error page)
        if "dashboard" in client.scheduler_info().get("services", {}):
            return client.dashboard_link
    except Exception:  # noqa: BLE001  (the address is a courtesy)
        pass
    return None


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
    from dask.distributed import as_completed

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

    shapes, failed, stems = [], [], {}

    def fail(mesh_path, message):
        failed.append({"mesh": str(mesh_path), "error": message})
        shown = message  # the library's messages mostly begin with the path already
        for prefix in (f"{mesh_path}: ", f"{pathlib.Path(mesh_path).absolute()}: "):
            shown = shown[len(prefix) :] if shown.startswith(prefix) else shown
        print(f"gics.dataset: FAILED {mesh_path}: {shown}", file=sys.stderr, flush=True)

    for mesh_path in meshes:
        path = pathlib.Path(mesh_path).absolute()
        stem = path.stem
        if stem in stems:
            fail(mesh_path, f"its output {stem}.npy is also that of {stems[stem]}")
            continue
        try:
            mesh = gics.read_mesh(path)
        except (gics.Error, OSError) as e:
            fail(mesh_path, str(e))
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
            "blocks": _blocks(mesh.n_vertices, block),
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
    where = "none needed"
    interrupted = False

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
            fail(shape["mesh"], shape["error"])

    for shape in shapes:
        if shape["pending"] == 0:
            finish(shape)

    if todo:
        own_client = client is None
        cluster = None
        if own_client:
            client, cluster, where = _start_client(scheduler, workers or os.cpu_count() or 1)
        else:
            where = str(getattr(client, "scheduler", "given client"))
        link = _dashboard(client, cluster is not None)
        if link:
            print(f"gics.dataset: Dask dashboard at {link}", file=sys.stderr, flush=True)
        bar = _ProgressBar(len(todo)) if progress else None
        try:
            compute_start = time.perf_counter()
            futures = {}
            for shape, first, last, block_path in todo:
                future = client.submit(
                    compute_block,
                    shape["path"],
                    method,
                    shape["checksum"],
                    first,
                    last,
                    options,
                    str(block_path),
                    key=f"gics-block-{shape['folder'].name}-{first}-{last}",
                    pure=False,
                )
                futures[future] = shape
            done = 0
            for future in as_completed(futures):
                shape = futures.pop(future)
                done += 1
                if future.status != "finished":  # "error", or "cancelled" by the scheduler
                    if shape["error"] is None:
                        shape["error"] = (
                            str(future.exception())
                            if future.status == "error"
                            else f"a block task was {future.status}"
                        )
                        fail(shape["mesh"], shape["error"])
                else:
                    result = future.result()
                    task_seconds += result["seconds"]
                    load_seconds += result["load_seconds"]
                    shape["computed"] += 1
                future.release()
                shape["pending"] -= 1
                if bar:
                    bar.update(done)
                if shape["pending"] == 0:
                    finish(shape)
            compute_wall = time.perf_counter() - compute_start
            n_workers = len(client.scheduler_info().get("workers", {}))
        except KeyboardInterrupt:
            interrupted = True
            n_workers = 0
        finally:
            if own_client:
                client.close()
                if cluster is not None:
                    cluster.close()
        if interrupted:
            raise KeyboardInterrupt
    else:
        n_workers = 0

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
            "failed": len(failed),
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
        "failed": failed,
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
    _write_json_atomically(out / "summary.json", summary)
    return summary


# ---------------------------------------------------------------------------------------------
# Command line


def _parser():
    parser = argparse.ArgumentParser(
        prog="python3 -m gics.dataset",
        description="GICS Studio on whole datasets, on a Dask cluster (dask.distributed).",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    d = commands.add_parser(
        "descriptors",
        help="all-vertex descriptors of each mesh, in vertex blocks on the workers",
        description=(
            "All-vertex descriptors of each MESH into OUT/<stem>.npy and OUT/<stem>.json, the "
            "files `gics descriptors MESH -o OUT/<stem>.npy` writes. Blocks of --block vertices "
            "run as Dask tasks and are kept in OUT/.blocks/, so a rerun computes only the "
            "missing ones. OUT/summary.json names the shapes that failed (exit status 1)."
        ),
    )
    d.add_argument("meshes", nargs="+", metavar="MESH", help="mesh files (.off, .obj, .ply, .stl)")
    d.add_argument("-o", "--out", required=True, metavar="DIR", help="output folder")
    d.add_argument("-n", "--samples", type=int, default=100, help="number of radii n (100)")
    d.add_argument("--ls", type=float, default=2.0, help="sampling domain [0, l_s] (2)")
    d.add_argument("--sampling", default="x4", help="radius sampling x, x2, x4 or pow:P (x4)")
    d.add_argument("--normalized", action="store_true", help="divide radii and lengths by d_max")
    d.add_argument("-m", "--method", default="heat", choices=METHODS, help="geodesics (heat)")
    d.add_argument("--block", type=int, default=256, help="vertices per task (256)")
    d.add_argument(
        "--scheduler", metavar="ADDRESS", help="a running Dask scheduler (tcp://host:8786)"
    )
    d.add_argument(
        "--workers",
        type=int,
        default=None,
        help="worker processes of the embedded cluster (default: one per core)",
    )
    d.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    return parser


def main(argv=None):
    args = _parser().parse_args(argv)
    if args.workers is not None and args.workers < 1:
        print("gics.dataset: --workers must be at least 1", file=sys.stderr)
        return 2
    try:
        summary = descriptors(
            args.meshes,
            args.out,
            samples=args.samples,
            ls=args.ls,
            sampling=args.sampling,
            normalized=args.normalized,
            method=args.method,
            block=args.block,
            scheduler=args.scheduler,
            workers=args.workers,
            progress=not args.quiet,
        )
    except KeyboardInterrupt:
        print(
            "gics.dataset: interrupted; a rerun resumes from the finished blocks", file=sys.stderr
        )
        return 130
    except (ValueError, gics.Error, OSError) as e:
        print(f"gics.dataset: {e}", file=sys.stderr)
        return 2
    c, s = summary["counts"], summary["seconds"]
    print(
        f"descriptors: {c['done']} shapes done, {c['failed']} failed; "
        f"{c['computed']} blocks computed, {c['skipped']} skipped, of {c['blocks']}; "
        f"{s['wall']:.2f} s"
    )
    return 1 if c["failed"] else 0


if __name__ == "__main__":
    # Run as gics.dataset, not __main__, so that the tasks pickle by reference and each worker
    # process keeps its solvers in gics.dataset._SOLVERS between tasks.
    from gics import dataset as _dataset

    sys.exit(_dataset.main())
