# SPDX-License-Identifier: MIT
"""What the dataset commands share on the driver: atomic files, the progress bar, the Dask
client (an embedded LocalCluster or a running scheduler) and the queue of block tasks."""

import contextlib
import hashlib
import json
import logging
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

METHODS = ("heat", "exact", "fmm", "dijkstra")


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


@contextlib.contextmanager
def connected(client, scheduler, workers):
    """(client, description): `client` as given, else one to `scheduler`, else to a new
    LocalCluster of `workers` processes (one per core by default); what it opened it closes."""
    own = client is None
    cluster = None
    if own:
        client, cluster, where = _start_client(scheduler, workers or os.cpu_count() or 1)
    else:
        where = str(getattr(client, "scheduler", "given client"))
    try:
        link = _dashboard(client, cluster is not None)
        if link:
            print(f"gics.dataset: Dask dashboard at {link}", file=sys.stderr, flush=True)
        yield client, where
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()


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

    def submit(self, function, *args, key, what):
        future = self.client.submit(function, *args, key=key, pure=False)
        self.what[future] = what
        self.pending.add(future)

    def __iter__(self):
        for future in self.pending:
            what = self.what.pop(future)
            self.done += 1
            yield future, what
            future.release()
            if self.bar:
                self.bar.update(self.done)


def task_error(future):
    """Why a task did not finish: its exception, or that the scheduler cancelled it."""
    if future.status == "error":
        return str(future.exception())
    return f"a block task was {future.status}"
