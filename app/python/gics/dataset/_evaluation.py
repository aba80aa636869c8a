# SPDX-License-Identifier: MIT
"""`eval`: the CMC, ROC and Princeton protocols of `gics eval` with the work spread over the
workers, written to the same OUT/summary.json and CSV curves (the same numbers).

Two kinds of task, each writing one file atomically under OUT/.blocks/:
- features/<key>/<first>-<last>.npy: descriptor rows of a block of vertices of a shape (WKS and
  HKS, whose rows all come from one eigendecomposition, in one block a shape). When all blocks
  of a shape are done they are joined into features/<key>.npy.
- queries/<key>/<first>-<last>.npz: what the protocols keep of a block of queries of a target
  shape (gics.evaluate_queries), submitted as soon as the rows of the reference and of that
  shape are joined.
The driver then summarizes every shape's records (gics.summarize_queries, in query order) and
writes the files of `gics eval` with its writer. A rerun skips every block whose file loads.
"""

import json
import pathlib
import time

import numpy as np

import gics

from . import _worker
from ._common import (
    FIELD_SECONDS_PER_VERTEX,
    METHODS,
    Failures,
    ProgressBar,
    blocks_of,
    digest,
    even_blocks,
    read_plan,
    runner,
    save_npy_atomically,
    task_error,
    worker_count,
    write_plan,
)
from ._descriptors import CostModel, plan_blocks

MAX_NEGATIVES = 100_000  # as `gics eval`
# Rows of these come from one Laplace-Beltrami eigendecomposition of the whole shape: a block
# of vertices would redo it, so a shape is one block.
WHOLE_SHAPE = ("wks", "hks")
# Their cost, one core: seconds a vertex of the shape (the 300 eigenpairs: 1.9 s at 5k).
WHOLE_SHAPE_SECONDS_PER_VERTEX = 0.4e-3
# What a query costs besides its geodesic field on the target: its descriptor distance to every
# target row, seconds a target vertex (D_GICS integrates over the radii: 0.8 us a row with 100;
# the others' distances are vector norms or chi-squared).
QUERY_SECONDS_PER_TARGET_VERTEX = {"gics": 0.8e-6, "other": 0.15e-6}


def _rows_ok(path, rows, dimensions):
    """Whether `path` holds a (rows, dimensions) float32 matrix (a damaged one is removed)."""
    if not path.exists():
        return False
    try:
        a = np.load(path, mmap_mode="r", allow_pickle=False)
        ok = a.dtype == np.float32 and a.shape == (rows, dimensions)
    except (OSError, ValueError):
        ok = False
    if not ok:
        path.unlink(missing_ok=True)
    return ok


def _records_ok(path, first, last, symmetric):
    if not path.exists():
        return False
    try:
        with np.load(path, allow_pickle=False) as z:
            ok = (
                int(z["first"]) == first
                and bool(z["symmetric"]) == symmetric
                and z["rank"].shape == (last - first + 1,)
            )
    except (OSError, ValueError, KeyError):
        ok = False
    if not ok:
        path.unlink(missing_ok=True)
    return ok


def _load_records(path):
    with np.load(path, allow_pickle=False) as z:
        records = {k: z[k] for k in z.files}
    records["first"] = int(records["first"])
    records["symmetric"] = bool(records["symmetric"])
    return records


class _Job:
    """One file made of blocks (`kind` "features" or "queries"): its blocks, those still to
    compute, and the time its tasks took."""

    def __init__(self, kind, folder, blocks, suffix, done):
        self.kind, self.folder, self.blocks, self.suffix = kind, folder, blocks, suffix
        self.computed, self.seconds, self.error = 0, 0.0, None
        self.joined = self.submitted = False
        folder.mkdir(parents=True, exist_ok=True)
        self.todo = [(a, b) for a, b in blocks if not done(self.path(a, b), a, b)]
        self.skipped = len(blocks) - len(self.todo)
        self.pending = len(self.todo)

    def path(self, first, last):
        return self.folder / f"{first}-{last}{self.suffix}"


class _Run:
    """The tasks of one evaluation on the cluster: feature blocks first, each target's query
    blocks once the rows of the reference and of that target are joined."""

    def __init__(self, reference, targets, features, evaluations, method, negatives, seed,
                 failures):
        self.reference, self.targets = reference, targets
        self.features, self.evaluations = features, evaluations
        self.method, self.negatives, self.seed = method, negatives, seed
        self.failures = failures
        self.tasks = None
        self.task_seconds = self.load_seconds = 0.0
        self.task_count = 0

    def join(self, job):
        """Joins the rows of a feature job whose blocks are all done (False if it failed)."""
        if job.error is None and not job.joined:
            n, dims = job.shape["vertices"], job.descriptor.dimensions
            if job.computed or not _rows_ok(job.merged, n, dims):
                try:
                    parts = [np.load(job.path(a, b), allow_pickle=False) for a, b in job.blocks]
                    save_npy_atomically(job.merged, np.concatenate(parts, axis=0))
                except (OSError, ValueError) as e:
                    job.error = f"joining its {job.descriptor.name} rows: {e}"
            job.joined = job.error is None
        return job.error is None

    def fail(self, path, message):
        """Fails every target at mesh `path` (the reference: the whole run)."""
        if path == self.reference["path"]:
            raise gics.Error(f"{self.reference['mesh']}: {message}")
        for t in self.targets:
            if t["path"] == path and t["error"] is None:
                t["error"] = message
                self.failures.add(t["mesh"], message)
                for e in self.evaluations:  # its queries no longer count in the progress
                    if e.target is t and not e.submitted and self.tasks and self.tasks.bar:
                        self.tasks.bar.total -= len(e.todo)

    def features_done(self, job):
        if not self.join(job):
            self.fail(job.shape["path"], job.error)
            return
        for e in self.evaluations:
            ready = all(n.joined for n in e.needs)
            if job in e.needs and ready and not e.submitted and e.target["error"] is None:
                self.submit_queries(e)

    def submit_queries(self, job):
        job.submitted = True
        t = job.target
        for first, last in job.todo:
            self.tasks.submit(
                _worker.query_block,
                job.descriptor.name,
                t["path"],
                self.method,
                t["checksum"],
                str(job.needs[0].merged),
                str(job.needs[1].merged),
                t["pairs"],
                first,
                last,
                self.negatives,
                self.seed,
                str(job.path(first, last)),
                key=f"gics-queries-{job.folder.name}-{first}-{last}",
                what=job,
                cost=(last - first + 1) * job.row_seconds,
            )

    def run(self, tasks):
        """Every block to compute, on `tasks` (None: nothing is left to compute)."""
        self.tasks = tasks
        for job in self.features.values():
            for first, last in job.todo:
                tasks.submit(
                    _worker.feature_block,
                    job.descriptor.name,
                    job.shape["path"],
                    self.method,
                    job.shape["checksum"],
                    first,
                    last,
                    str(job.path(first, last)),
                    key=f"gics-features-{job.folder.name}-{first}-{last}",
                    what=job,
                    cost=(last - first + 1) * job.row_seconds,
                )
        for job in self.features.values():
            if job.pending == 0:
                self.features_done(job)
        if tasks is None:
            return
        for future, job in tasks:
            job.pending -= 1
            if future.status != "finished":  # "error", or "cancelled" by the scheduler
                job.error = job.error or task_error(future)
                self.fail(job.shape["path"] if job.kind == "features" else job.target["path"],
                          job.error)
            else:
                result = future.result()
                job.computed += 1
                self.task_count += 1
                job.seconds += result["seconds"]
                self.task_seconds += result["seconds"]
                self.load_seconds += result["load_seconds"]
            if job.pending == 0 and job.kind == "features":
                self.features_done(job)


def evaluate(
    reference,
    shapes,
    out="eval",
    *,
    descriptors,
    gt="identity",
    gt_dir=None,
    symmetric=False,
    method="heat",
    queries=0,
    negatives=100,
    seed=1,
    block=None,
    query_block=None,
    scheduler=None,
    workers=None,
    client=None,
    cluster="auto",
    progress=True,
    announce=True,
    keep_results=None,
    bar_prefix="",
    bar_after=None,
):
    """`gics eval` of `descriptors` (names) from mesh `reference` to each of `shapes` on a Dask
    cluster (`client`, else `scheduler` ADDRESS, else a LocalCluster of `workers` processes):
    OUT/summary.json and the CSV curves, with the numbers `gics eval` writes. A shape that
    fails is left out of the curves and named in the summary's "failed". `block` and
    `query_block` (None: about a second of work a task, by the cost measured on the first
    shape) size the tasks; `cluster` "auto" runs in this process on every core when the work is
    too little to need a cluster ("yes", "no": decide). Returns the summary."""
    if gt not in ("identity", "vts"):
        raise ValueError(f"--gt: expected identity or vts, got '{gt}'")
    if symmetric and gt != "vts":
        raise ValueError("--symmetric needs --gt vts (the symmetric maps are <shape>.sym.vts)")
    if method not in METHODS:
        raise ValueError(f"method '{method}': expected one of {', '.join(METHODS)}")
    if queries < 0:
        raise ValueError("--queries must be >= 0 (0: all)")
    if not 1 <= negatives <= MAX_NEGATIVES:
        raise ValueError(f"--negatives must be 1 to {MAX_NEGATIVES}, got {negatives}")
    if (block is not None and block < 1) or (query_block is not None and query_block < 1):
        raise ValueError("block and query_block must be at least 1")
    if cluster not in ("auto", "yes", "no"):
        raise ValueError(f"cluster '{cluster}': expected auto, yes or no")
    made = [gics.make_descriptor(name) for name in descriptors]
    if not made:
        raise ValueError("give at least one descriptor")
    names = [d.name for d in made]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ValueError(f"--descriptor {descriptors[i]} is given twice")
    shapes = [str(s) for s in shapes]
    stems = [pathlib.Path(s).stem for s in shapes]
    for i, stem in enumerate(stems):
        if stem in stems[:i]:
            raise ValueError(f"two shapes are named '{stem}': their outputs would collide")
    out = pathlib.Path(out)
    if out.exists() and not out.is_dir():
        raise gics.IoError(f"{out}: exists and is not a folder")
    wall_start = time.perf_counter()

    reference_mesh = gics.read_mesh(reference)  # nothing can be done without it
    _worker.adopt(str(pathlib.Path(reference).absolute()), reference_mesh)
    failures = Failures()
    targets = []  # the shapes that load and have ground truth, in the given order
    for path, stem in zip(shapes, stems):
        try:
            mesh = gics.read_mesh(path)
            _worker.adopt(str(pathlib.Path(path).absolute()), mesh)
            # The pairs `gics eval` takes (the same .vts places and subsampling).
            c = gics._gics._eval_ground_truth(
                gt, gt_dir or "", symmetric, queries, reference, reference_mesh, path, mesh
            )
        except (gics.Error, OSError) as e:
            failures.add(path, str(e))
            continue
        pairs = (c.reference, c.target, c.symmetric if len(c.symmetric) else None)
        targets.append(
            {
                "mesh": path,
                "path": str(pathlib.Path(path).absolute()),
                "name": stem,
                "checksum": mesh.checksum,
                "vertices": mesh.n_vertices,
                "pairs": pairs,
                "error": None,
            }
        )
    ref = {
        "mesh": str(reference),
        "path": str(pathlib.Path(reference).absolute()),
        "name": pathlib.Path(reference).stem,
        "checksum": reference_mesh.checksum,
        "vertices": reference_mesh.n_vertices,
    }
    del reference_mesh

    blocks_root = out.absolute() / ".blocks"
    features = {}  # (descriptor name, mesh path) -> _Job

    costs = {}  # descriptor name -> CostModel of its rows

    def feature_job(d, shape):
        key = (d.name, shape["path"])
        if key not in features:
            name = f"{shape['name']}-{shape['checksum']}-{digest([d.name, d.dimensions, method])}"
            folder = blocks_root / "features" / name
            folder.mkdir(parents=True, exist_ok=True)
            n = shape["vertices"]
            probed = False
            if d.name in WHOLE_SHAPE:
                blocks, row_seconds = [(0, n - 1)], WHOLE_SHAPE_SECONDS_PER_VERTEX
            else:
                cost = costs.setdefault(d.name, CostModel(method))

                def probe(count, folder=folder, shape=shape, d=d):
                    def rows(solver, count):
                        return d.compute(solver, vertices=np.arange(count), method=method,
                                         threads=1)

                    seconds, values = _worker.probe(shape["path"], method, shape["checksum"],
                                                    count, rows)
                    save_npy_atomically(folder / f"0-{count - 1}.npy", values)
                    return seconds

                try:
                    blocks, probed = plan_blocks(folder, n, block, cost, probe)
                except (gics.Error, OSError) as e:
                    if shape is ref:
                        raise
                    run_failures.append((shape, str(e)))
                    blocks = [(0, n - 1)]  # its task fails again and names the shape
                row_seconds = cost.row_seconds(n)
            job = _Job(
                "features",
                folder,
                blocks,
                ".npy",
                lambda p, a, b: _rows_ok(p, b - a + 1, d.dimensions),
            )
            if probed:  # the probe computed the first block now
                job.skipped -= 1
                job.computed += 1
            job.descriptor, job.shape, job.row_seconds = d, shape, row_seconds
            job.merged = blocks_root / "features" / f"{name}.npy"
            features[key] = job
        return features[key]

    def query_seconds(d, target):
        kind = "gics" if d.name.startswith("gics") else "other"
        n = target["vertices"]
        return FIELD_SECONDS_PER_VERTEX[method] * n + QUERY_SECONDS_PER_TARGET_VERTEX[kind] * n

    run_failures = []
    evaluations = []  # one _Job a (descriptor, target)
    for d in made:
        reference_features = feature_job(d, ref)
        for t in targets:
            pairs = [p for p in t["pairs"] if p is not None]
            key = digest([d.name, method, ref["checksum"], t["checksum"], negatives, seed, *pairs])
            sym = t["pairs"][2] is not None
            folder = blocks_root / "queries" / f"{d.name.replace(':', '_')}-{t['name']}-{key}"
            folder.mkdir(parents=True, exist_ok=True)
            count, per_query = len(t["pairs"][0]), query_seconds(d, t)
            if query_block:
                blocks = blocks_of(count, query_block)
            else:
                blocks = read_plan(folder, count)
                if blocks is None:
                    blocks = even_blocks(0, count - 1, per_query)
                    write_plan(folder, blocks, per_query)
            job = _Job(
                "queries",
                folder,
                blocks,
                ".npz",
                lambda p, a, b, sym=sym: _records_ok(p, a, b, sym),
            )
            job.descriptor, job.target, job.row_seconds = d, t, per_query
            job.needs = [reference_features, feature_job(d, t)]
            evaluations.append(job)

    run = _Run(ref, targets, features, evaluations, method, negatives, seed, failures)
    for shape, message in run_failures:
        run.fail(shape["path"], message)
    all_jobs = list(features.values()) + evaluations
    n_todo = sum(len(j.todo) for j in all_jobs)
    work = sum((b - a + 1) * j.row_seconds for j in all_jobs for a, b in j.todo)
    where, n_workers, compute_wall = "none needed", 0, 0.0
    if n_todo:
        what = f" ({n_todo} blocks, {len(made)} descriptor{'s' if len(made) > 1 else ''})"
        with runner(work, client=client, scheduler=scheduler, workers=workers,
                    cluster=cluster, what=what, announce=announce) as on:
            compute_start = time.perf_counter()
            bar = ProgressBar(n_todo, work, prefix=bar_prefix, after=bar_after)
            run.run(on.queue(bar if progress else None))
            compute_wall = time.perf_counter() - compute_start
            where = on.where
            n_workers = on.workers or worker_count(on.client)
    else:
        run.run(None)

    # Every block is done: the curves of each shape that did not fail, and the summary.
    done = [t for t in targets if t["error"] is None]
    results = []
    for d in made:
        jobs = [e for e in evaluations if e.descriptor is d and e.target["error"] is None]
        reference_features = features[(d.name, ref["path"])]
        descriptor_seconds = sum(j.seconds for (name, _), j in features.items() if name == d.name)
        protocol_seconds = sum(j.seconds for j in jobs)
        results.append(
            {
                "name": d.name,
                "records": [
                    [_load_records(j.path(a, b)) for a, b in j.blocks] for j in jobs
                ],
                "target_vertices": [j.target["vertices"] for j in jobs],
                "cached": json.dumps(
                    {
                        "reference": reference_features.computed == 0,
                        "shapes": {
                            j.target["name"]: features[(d.name, j.target["path"])].computed == 0
                            for j in jobs
                        },
                    }
                ),
                "descriptor_seconds": descriptor_seconds,
                "protocol_seconds": protocol_seconds,
                "total_seconds": descriptor_seconds + protocol_seconds,
            }
        )
        if keep_results is not None:  # the collection pools them over its classes
            keep_results.append({**results[-1], "shape_names": [j.target["name"] for j in jobs]})
    computed = sum(j.computed for j in all_jobs)
    run_info = {
        "reference": str(reference),
        "shapes": [t["mesh"] for t in done],
        "gt": gt,
        "symmetric": symmetric,
        "method": method,
        "queries_requested": queries,
        "negatives": negatives,
        "seed": seed,
    }
    extra = {
        "failed": failures.items,
        "dataset": {
            "scheduler": where,
            "workers": n_workers,
            "block": block or "auto",
            "query_block": query_block or "auto",
            "counts": {
                "shapes": len(shapes),
                "done": len(done),
                "failed": len(failures.items),
                "blocks": sum(len(j.blocks) for j in all_jobs),
                "feature_blocks": sum(len(j.blocks) for j in features.values()),
                "query_blocks": sum(len(j.blocks) for j in evaluations),
                "computed": computed,
                "skipped": sum(j.skipped for j in all_jobs),
            },
            "seconds": {
                "blocks_wall": compute_wall,
                "tasks": run.task_seconds,
                "mesh_loads": run.load_seconds,
                "overhead_per_block": (compute_wall * n_workers - run.task_seconds)
                / run.task_count
                if run.task_count and n_workers
                else None,
                "estimated_work": work,
            },
        },
    }
    gics._gics._write_eval_outputs(
        str(out),
        json.dumps(run_info),
        results,
        time.perf_counter() - wall_start,
        json.dumps(extra),
    )
    with open(out / "summary.json") as f:
        return json.load(f)
