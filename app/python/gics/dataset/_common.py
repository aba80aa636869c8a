# SPDX-License-Identifier: MIT
"""What the dataset commands share on the driver: atomic files, the progress bar, the Dask
client (an embedded LocalCluster or a running scheduler) and the queue of block tasks."""

import collections
import contextlib
import hashlib
import json
import logging
import math
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

METHODS = ("heat", "exact", "fmm", "dijkstra")

# What one geodesic field costs, before anything is measured: seconds per field per mesh
# vertex on one core (heat in a batch: 0.23 ms a field at 5k vertices; exact: 33 ms).
FIELD_SECONDS_PER_VERTEX = {"heat": 0.05e-6, "exact": 7e-6, "fmm": 2e-6, "dijkstra": 0.5e-6}
# Work a task should hold: Dask's ~1 ms a task and a worker's first load of a mesh are then
# under 1 % of it.
TASK_SECONDS = 1.0
# What the cost probe computes on the driver before anything else (its rows are kept).
PROBE_SECONDS = 0.1
# The embedded cluster starts (1.5-3 s: processes, imports, the first mesh load on each
# worker) only when there are at least this many seconds of work a core; below it the work runs
# in this process on every core, as fast as `gics descriptors` / `gics eval`. (The README's
# eval example, about 31 s a core on 2 cores, took 1.25x the CLI's time on the cluster.)
CLUSTER_SECONDS_PER_CORE = 60.0


def digest(data):
    """A short stable digest of JSON-able data (and numpy arrays by their bytes)."""
    h = hashlib.sha1()

    def feed(x):
        if isinstance(x, np.ndarray):
            h.update(str((x.dtype.str, x.shape)).encode())
            h.update(np.ascontiguousarray(x).tobytes())
        else:
            h.update(json.dumps(x, sort_keys=True).encode())

    for item in data if isinstance(data, (list, tuple)) else [data]:
        feed(item)
    return h.hexdigest()[:12]


def blocks_of(count, block):
    """Inclusive (first, last) ranges of `block` items covering 0..count-1."""
    return [(first, min(first + block, count) - 1) for first in range(0, count, block)]


def even_blocks(first, last, seconds_per_item, target=TASK_SECONDS):
    """Inclusive ranges covering first..last, as many as hold at least `target` seconds each
    (at least one), their sizes differing by at most one item."""
    count = last - first + 1
    if count <= 0:
        return []
    least = max(1, math.ceil(target / seconds_per_item)) if seconds_per_item > 0 else count
    n = max(1, count // least)
    bounds = [first + (count * i) // n for i in range(n + 1)]
    return [(bounds[i], bounds[i + 1] - 1) for i in range(n)]


def read_plan(folder, count, with_cost=False):
    """The block ranges a previous run chose for `folder` (plan.json), if they still tile
    0..count-1; else None. Keeping them is what lets a rerun resume with the same files. With
    `with_cost`: (ranges, the seconds an item it measured) or None."""
    try:
        plan = json.loads((folder / "plan.json").read_text())
        blocks = [tuple(b) for b in plan["blocks"]]
        seconds = float(plan["seconds_per_item"])
    except (OSError, ValueError, KeyError, TypeError):
        return None
    expected = 0
    for first, last in blocks:
        if first != expected or last < first:
            return None
        expected = last + 1
    if expected != count:
        return None
    return (blocks, seconds) if with_cost else blocks


def write_plan(folder, blocks, seconds_per_item):
    write_json_atomically(
        folder / "plan.json",
        {"blocks": [list(b) for b in blocks], "seconds_per_item": seconds_per_item},
    )


@contextlib.contextmanager
def atomic_path(path):
    """A temporary path beside `path`, renamed onto it when the block ends without error (so a
    reader never sees a half-written file) and removed otherwise."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        yield pathlib.Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_json_atomically(path, data):
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


def save_npy_atomically(path, array):
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.save(f, array, allow_pickle=False)


def save_npz_atomically(path, arrays):
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez(f, **arrays)


class Failures:
    """Shapes that failed, for the summary, each announced on stderr once."""

    def __init__(self):
        self.items = []

    def add(self, mesh_path, message):
        self.items.append({"mesh": str(mesh_path), "error": message})
        shown = message  # the library's messages mostly begin with the path already
        for prefix in (f"{mesh_path}: ", f"{pathlib.Path(mesh_path).absolute()}: "):
            shown = shown[len(prefix) :] if shown.startswith(prefix) else shown
        print(f"gics.dataset: FAILED {mesh_path}: {shown}", file=sys.stderr, flush=True)


class ProgressBar:
    """blocks done / total, elapsed and an estimate of the time left, on one line of stderr.
    With the blocks' estimated costs (seconds of work) the estimate weighs each block by its
    cost, so that a few long blocks left do not read as almost done."""

    def __init__(self, total, total_cost=None, stream=sys.stderr, prefix="", after=None):
        self.total, self.done, self.stream = total, 0, stream
        self.prefix = prefix  # e.g. "class 2/5 "
        self.after = after  # after(eta of this bar) -> more text, e.g. the whole run's eta
        self.total_cost, self.done_cost = total_cost, 0.0
        self.start = time.monotonic()
        self.last = 0.0
        self.tty = hasattr(stream, "isatty") and stream.isatty()

    def _eta(self, elapsed):
        if self.total_cost and self.done_cost > 0:
            left = max(self.total_cost - self.done_cost, 0.0)
            return elapsed * left / self.done_cost
        if self.done:
            return elapsed * (self.total - self.done) / self.done
        return float("nan")

    def _line(self):
        elapsed = time.monotonic() - self.start
        width = 30
        filled = int(width * self.done / self.total) if self.total else width
        eta = self._eta(elapsed) if self.done < self.total else 0.0
        eta_text = f"{eta:.0f}s" if eta == eta else "?"
        more = self.after(eta) if self.after else ""
        return (
            f"{self.prefix}blocks [{'#' * filled}{'.' * (width - filled)}] {self.done}/"
            f"{self.total}  {elapsed:.1f}s elapsed, ~{eta_text} left{more}"
        )

    def update(self, done, cost=0.0):
        self.done = done
        self.done_cost += cost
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
    # LocalCluster starts its worker processes concurrently (one nanny each, awaited together).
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


def cores():
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def wants_cluster(work_seconds, client, scheduler, workers, cluster="auto"):
    """Whether to run on a Dask cluster: always with a client or a scheduler address, or with
    `cluster` "yes" or `workers` given; never with `cluster` "no"; otherwise (the embedded
    cluster, "auto") only with at least CLUSTER_SECONDS_PER_CORE of work a core."""
    if client is not None or scheduler:
        return True
    if cluster in ("yes", "no"):
        return cluster == "yes"
    if workers is not None:
        return True
    n = cores()
    return n > 1 and work_seconds / n >= CLUSTER_SECONDS_PER_CORE


class Runner:
    """Where the tasks run: `where` (text for the summary), `workers` (processes running tasks),
    `local` (in this process), and `queue(bar)`, a fresh task queue."""

    def __init__(self, client, where, workers):
        self.client, self.where, self.workers = client, where, workers
        self.local = client is None

    def queue(self, bar=None):
        return InProcessQueue(bar) if self.local else TaskQueue(self.client, bar)


@contextlib.contextmanager
def runner(work_seconds, *, client=None, scheduler=None, workers=None, cluster="auto",
           what="", announce=True):
    """A Runner for `work_seconds` of estimated work (one core): this process on every core,
    `client` as given, a client of `scheduler`, or a new LocalCluster of `workers` processes
    (one per core by default); says which on stderr, and closes what it opened."""
    from . import _worker

    use_cluster = wants_cluster(work_seconds, client, scheduler, workers, cluster)
    work = f"about {work_seconds:.0f} s of work{what}" if work_seconds >= 1 else (
        f"about {work_seconds:.1f} s of work{what}")
    if not use_cluster:
        n = cores()
        if announce:
            print(f"gics.dataset: {work}: computing in this process on {n} core"
                  f"{'s' if n > 1 else ''} (too little to need a cluster; --cluster yes "
                  f"starts one)", file=sys.stderr, flush=True)
        threads = _worker.THREADS
        _worker.THREADS = 0  # every core, as the command-line tool
        try:
            yield Runner(None, f"this process ({n} threads)", 1)
        finally:
            _worker.THREADS = threads
        return
    own = client is None
    local_cluster = None
    if own:
        n = workers or cores()
        if announce:
            target = scheduler or f"a local cluster of {n} worker processes"
            print(f"gics.dataset: {work}: running on {target}", file=sys.stderr, flush=True)
        client, local_cluster, where = _start_client(scheduler, n)
    else:
        where = str(getattr(client, "scheduler", "given client"))
    try:
        link = _dashboard(client, local_cluster is not None)
        if link:
            print(f"gics.dataset: Dask dashboard at {link}", file=sys.stderr, flush=True)
        yield Runner(client, where, None)
    finally:
        if own:
            client.close()
            if local_cluster is not None:
                local_cluster.close()


def worker_count(client):
    return len(client.scheduler_info().get("workers", {}))


class TaskQueue:
    """Block tasks on the cluster, more added while earlier ones complete; iterating yields
    (future, what it was submitted with) as each finishes, errs or is cancelled."""

    def __init__(self, client, bar=None):
        from dask.distributed import as_completed

        self.client, self.bar = client, bar
        self.pending = as_completed()
        self.what = {}
        self.done = 0

    def submit(self, function, *args, key, what, cost=0.0):
        future = self.client.submit(function, *args, key=key, pure=False)
        self.what[future] = (what, cost)
        self.pending.add(future)

    def __iter__(self):
        for future in self.pending:
            what, cost = self.what.pop(future)
            self.done += 1
            yield future, what
            future.release()
            if self.bar:
                self.bar.update(self.done, cost)


class _Outcome:
    """What a task run in this process gave: the face of a finished or failed Dask future."""

    def __init__(self, status, value):
        self.status, self._value = status, value

    def result(self):
        return self._value

    def exception(self):
        return self._value


class InProcessQueue:
    """The TaskQueue's interface, running each task in this process in submission order (tasks
    may be added while iterating). Ctrl-C stops it; finished blocks are kept as on a cluster."""

    def __init__(self, bar=None):
        self.bar = bar
        self.items = collections.deque()
        self.done = 0

    def submit(self, function, *args, key, what, cost=0.0):
        del key
        self.items.append((function, args, what, cost))

    def __iter__(self):
        while self.items:
            function, args, what, cost = self.items.popleft()
            try:
                outcome = _Outcome("finished", function(*args))
            except Exception as e:  # noqa: BLE001  (as a failed task: the shape is named)
                outcome = _Outcome("error", e)
            self.done += 1
            yield outcome, what
            if self.bar:
                self.bar.update(self.done, cost)


def task_error(future):
    """Why a task did not finish: its exception, or that the scheduler cancelled it."""
    if future.status == "error":
        return str(future.exception())
    return f"a block task was {future.status}"
