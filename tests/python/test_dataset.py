# SPDX-License-Identifier: MIT
"""gics.dataset on Dask: block descriptors merged into the files `gics descriptors` writes, a
rerun that computes only the missing blocks, a corrupt mesh named in the summary, and a real
`dask scheduler` with two `dask worker` processes on loopback."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import gics

distributed = pytest.importorskip("distributed")

SAMPLES = ["--samples", "16"]  # heat, 16 radii: seconds for the two bundled meshes


def run_dataset(*args, timeout=180):
    """`python3 -m gics.dataset ARGS` as a user runs it (PYTHONPATH from the environment)."""
    return subprocess.run(
        [sys.executable, "-m", "gics.dataset", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=dict(os.environ),
    )


def summary_of(out):
    return json.loads((out / "summary.json").read_text())


def assert_same_descriptors(a_npy, b_npy):
    """Same matrix bit for bit (the whole .npy file) and the same sidecar."""
    assert a_npy.read_bytes() == b_npy.read_bytes()
    a_json = json.loads(a_npy.with_suffix(".json").read_text())
    b_json = json.loads(b_npy.with_suffix(".json").read_text())
    assert a_json == b_json


@pytest.fixture(scope="module")
def two_meshes(meshes_dir):
    return [meshes_dir / "spot.obj", meshes_dir / "elephant.off"]


@pytest.fixture(scope="module")
def local_run(tmp_path_factory, two_meshes):
    """One run on a LocalCluster of 2 worker processes."""
    out = tmp_path_factory.mktemp("dataset") / "out"
    r = run_dataset("descriptors", *two_meshes, "--out", out, *SAMPLES, "--workers", 2,
                    "--block", 256)
    assert r.returncode == 0, r.stderr
    return out, r


@pytest.fixture(scope="module")
def cli_outputs(tmp_path_factory, cli, two_meshes):
    out = tmp_path_factory.mktemp("cli")
    for mesh in two_meshes:
        subprocess.run(
            [cli, "descriptors", mesh, *SAMPLES, "-o", out / f"{mesh.stem}.npy"],
            check=True,
            capture_output=True,
            timeout=120,
        )
    return out


def test_local_cluster_equals_cli(local_run, cli_outputs, two_meshes):
    out, r = local_run
    for mesh in two_meshes:
        assert_same_descriptors(out / f"{mesh.stem}.npy", cli_outputs / f"{mesh.stem}.npy")
        d = gics.load_descriptors(out / f"{mesh.stem}.npy")
        assert d.lengths.shape == (gics.read_mesh(mesh).n_vertices, 16)
    s = summary_of(out)
    n_blocks = sum(-(-gics.read_mesh(m).n_vertices // 256) for m in two_meshes)
    assert s["counts"] == {
        "shapes": 2,
        "done": 2,
        "failed": 0,
        "blocks": n_blocks,
        "computed": n_blocks,
        "skipped": 0,
    }
    assert s["workers"] == 2 and s["failed"] == []
    assert "blocks" in r.stderr and f"{n_blocks}/{n_blocks}" in r.stderr  # the progress bar
    assert f"{n_blocks} blocks computed, 0 skipped" in r.stdout


def test_small_job_runs_in_process_with_measured_blocks(local_run, two_meshes, tmp_path):
    """Without --workers or --block: seconds of work, so no cluster (and it says so); blocks
    sized by the measured cost, kept in plan.json; the same bytes as the CLI."""
    first, _ = local_run
    out = tmp_path / "out"
    r = run_dataset("descriptors", *two_meshes, "--out", out, *SAMPLES)
    assert r.returncode == 0, r.stderr
    assert "computing in this process" in r.stderr
    s = summary_of(out)
    assert s["scheduler"].startswith("this process") and s["block"] == "auto"
    for shape in s["shapes"]:
        plan = json.loads((out / shape["blocks_folder"] / "plan.json").read_text())
        blocks = plan["blocks"]
        assert blocks[0][0] == 0 and blocks[-1][1] == shape["vertices"] - 1
        assert all(b[0] == a[1] + 1 for a, b in zip(blocks, blocks[1:]))  # a tiling
        assert len(blocks) == shape["blocks"] and shape["computed"] == len(blocks)
    # Every block but the probe holds at least TASK_SECONDS of work by the measured cost.
    for shape in s["shapes"]:
        blocks = json.loads((out / shape["blocks_folder"] / "plan.json").read_text())["blocks"]
        rows = [b - a + 1 for a, b in blocks[1:]]
        if len(rows) > 1:
            assert min(rows) * shape["row_seconds"] >= 1.0
    for mesh in two_meshes:
        assert_same_descriptors(out / f"{mesh.stem}.npy", first / f"{mesh.stem}.npy")

    # A rerun keeps the plan (whatever it would measure now), so it resumes: only the missing
    # block is computed and the bytes are the same.
    folder = out / s["shapes"][1]["blocks_folder"]
    last = json.loads((folder / "plan.json").read_text())["blocks"][-1]
    (folder / f"{last[0]}-{last[1]}.npy").unlink()
    (out / "elephant.npy").unlink()
    r = run_dataset("descriptors", *two_meshes, "--out", out, *SAMPLES)
    assert r.returncode == 0, r.stderr
    counts = summary_of(out)["counts"]
    assert (counts["computed"], counts["skipped"]) == (1, counts["blocks"] - 1)
    assert_same_descriptors(out / "elephant.npy", first / "elephant.npy")


def test_even_blocks_tile_and_hold_the_target():
    from gics.dataset._common import even_blocks

    for first, last, cost in [(0, 0, 1e-3), (0, 4999, 2.3e-4), (800, 4999, 0.03), (0, 9, 5.0)]:
        blocks = even_blocks(first, last, cost)
        assert blocks[0][0] == first and blocks[-1][1] == last
        assert all(b[0] == a[1] + 1 for a, b in zip(blocks, blocks[1:]))
        sizes = [b - a + 1 for a, b in blocks]
        assert max(sizes) - min(sizes) <= 1
        if len(blocks) > 1:
            assert min(sizes) * cost >= 1.0


def test_rerun_computes_only_missing_blocks(local_run, tmp_path):
    first, _ = local_run
    out = tmp_path / "out"
    shutil.copytree(first, out)
    s = summary_of(out)
    spot, elephant = (out / shape["blocks_folder"] for shape in s["shapes"])
    (spot / "0-255.npy").unlink()  # a missing matrix
    (elephant / "512-767.json").unlink()  # a missing sidecar
    (spot / "256-511.npy").write_bytes(b"not a block")  # a damaged block
    for name in ("spot", "elephant"):
        (out / f"{name}.npy").unlink()
    r = run_dataset("descriptors", *(sh["mesh"] for sh in s["shapes"]), "--out", out, *SAMPLES,
                    "--workers", 2, "--block", 256)
    assert r.returncode == 0, r.stderr
    counts = summary_of(out)["counts"]
    assert counts["computed"] == 3
    assert counts["skipped"] == counts["blocks"] - 3
    for name in ("spot", "elephant"):
        assert_same_descriptors(out / f"{name}.npy", first / f"{name}.npy")

    # Everything done: nothing is computed, the files are merged again identically.
    r = run_dataset("descriptors", *(sh["mesh"] for sh in s["shapes"]), "--out", out, *SAMPLES,
                    "--block", 256)
    assert r.returncode == 0, r.stderr
    assert summary_of(out)["counts"]["computed"] == 0
    assert_same_descriptors(out / "spot.npy", first / "spot.npy")


def test_corrupt_mesh_is_named_and_others_complete(local_run, meshes_dir, tmp_path):
    first, _ = local_run
    bad = tmp_path / "broken.off"
    bad.write_text("OFF\n4 2 0\n0 0 0\n1 0 0\n")  # truncated: two vertices and no faces
    out = tmp_path / "out"
    r = run_dataset("descriptors", meshes_dir / "spot.obj", bad, "--out", out, *SAMPLES,
                    "--workers", 2, "--block", 1024)
    assert r.returncode == 1
    s = summary_of(out)
    assert s["counts"]["failed"] == 1 and s["counts"]["done"] == 1
    assert [f["mesh"] for f in s["failed"]] == [str(bad)]
    assert s["failed"][0]["error"]
    assert [line for line in r.stderr.splitlines() if "FAILED" in line] == [
        line for line in r.stderr.splitlines() if str(bad) in line
    ]
    assert not (out / "broken.npy").exists()
    # Other block sizes give the same merged matrix.
    assert_same_descriptors(out / "spot.npy", first / "spot.npy")


def test_bad_arguments_exit_2(tmp_path, meshes_dir):
    r = run_dataset("descriptors", meshes_dir / "spot.obj", "--out", tmp_path, "--samples", "0")
    assert r.returncode == 2 and "gics.dataset:" in r.stderr


def test_merge_descriptors_checks_its_parts(spot):
    solver = gics.GeodesicSolver(spot, method="heat")
    whole = gics.descriptors(solver, vertices=np.arange(0, 40), samples=8, threads=1)
    a = gics.descriptors(solver, vertices=np.arange(20, 40), samples=8, threads=1)
    b = gics.descriptors(solver, vertices=np.arange(0, 20), samples=8, threads=1)
    merged = gics._gics.merge_descriptors([a, b])
    assert np.array_equal(merged.vertices, whole.vertices)
    assert np.array_equal(merged.lengths, whole.lengths)
    assert np.array_equal(merged.dmax, whole.dmax)
    assert merged.options == whole.options and merged.mesh_checksum == whole.mesh_checksum
    with pytest.raises(ValueError, match="vertex 0 is in parts"):
        gics._gics.merge_descriptors([b, b])
    other = gics.descriptors(solver, vertices=[50], samples=9, threads=1)
    with pytest.raises(ValueError, match="other signature options"):
        gics._gics.merge_descriptors([a, other])
    with pytest.raises(ValueError, match="no parts"):
        gics._gics.merge_descriptors([])


def dask_command(name):
    """`dask NAME` (newer Dask) or `dask-NAME` (older), or None."""
    if shutil.which("dask"):
        probe = subprocess.run(["dask", name, "--help"], capture_output=True, timeout=60)
        if probe.returncode == 0:
            return ["dask", name]
    legacy = shutil.which(f"dask-{name}")
    return [legacy] if legacy else None


@pytest.fixture()
def dask_cluster(tmp_path):
    """A `dask scheduler` and two single-threaded `dask worker` processes on 127.0.0.1."""
    scheduler_cmd, worker_cmd = dask_command("scheduler"), dask_command("worker")
    if not scheduler_cmd or not worker_cmd:
        pytest.skip("the dask scheduler/worker commands are absent (python3-distributed)")
    processes = []

    def start(cmd, log):
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                             env=dict(os.environ))
        processes.append(p)
        return p

    scheduler_file = tmp_path / "scheduler.json"
    logs = tmp_path / "logs"
    logs.mkdir()
    try:
        with open(logs / "scheduler.log", "w") as log:
            start([*scheduler_cmd, "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                   "--scheduler-file", scheduler_file], log)
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            assert processes[0].poll() is None, (logs / "scheduler.log").read_text()
            time.sleep(0.1)
        time.sleep(0.2)  # the file is written once; let it be complete
        address = json.loads(scheduler_file.read_text())["address"]
        for i in range(2):
            with open(logs / f"worker{i}.log", "w") as log:
                start([*worker_cmd, address, "--nthreads", "1", "--nworkers", "1", "--host",
                       "127.0.0.1", "--no-dashboard", "--name", f"w{i}"], log)
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for p in reversed(processes):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in reversed(processes):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # tornado, inside distributed
def test_external_scheduler_and_workers(dask_cluster, local_run, cli_outputs, two_meshes,
                                        tmp_path):
    """Descriptors on a `dask scheduler` and two one-thread `dask worker` processes: the bytes
    of `gics descriptors`."""
    first, _ = local_run
    out = tmp_path / "out"
    r = run_dataset("descriptors", *two_meshes, "--out", out, *SAMPLES, "--scheduler",
                    dask_cluster)
    assert r.returncode == 0, r.stderr
    s = summary_of(out)
    assert s["scheduler"] == dask_cluster and s["workers"] == 2
    assert s["counts"]["computed"] == s["counts"]["blocks"]
    for mesh in two_meshes:
        assert_same_descriptors(out / f"{mesh.stem}.npy", first / f"{mesh.stem}.npy")
        assert_same_descriptors(out / f"{mesh.stem}.npy", cli_outputs / f"{mesh.stem}.npy")


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_external_scheduler_eval_equals_gics_eval(dask_cluster, cli, meshes_dir, tmp_path):
    """eval on the separate scheduler and workers: the CSV curves of `gics eval`, byte for
    byte, and its numbers."""
    args = ["--reference", meshes_dir / "spot.obj", "--shapes", meshes_dir / "spot.obj",
            "-d", "gics:x4", "-d", "hks", "--queries", "60", "--negatives", "20"]
    subprocess.run([cli, "eval", *args, "--no-cache", "-o", tmp_path / "cli"], check=True,
                   capture_output=True, timeout=300)
    r = run_dataset("eval", *args, "--query-block", 20, "--scheduler", dask_cluster,
                    "-o", tmp_path / "dask")
    assert r.returncode == 0, r.stderr
    s = summary_of(tmp_path / "dask")
    assert s["dataset"]["scheduler"] == dask_cluster and s["dataset"]["workers"] == 2
    files = sorted(p.relative_to(tmp_path / "cli") for p in (tmp_path / "cli").rglob("*.csv"))
    assert files
    for f in files:
        assert (tmp_path / "cli" / f).read_bytes() == (tmp_path / "dask" / f).read_bytes(), f
    ours, theirs = s["descriptors"], summary_of(tmp_path / "cli")["descriptors"]
    assert [d["pooled"] for d in ours] == [d["pooled"] for d in theirs]


# --- Faults: a worker killed mid-run, the whole command interrupted ---------------------------

FAULT_ARGS = ["-m", "exact", *SAMPLES, "--block", "8", "--workers", "2"]  # 100 blocks of ~30 ms


@pytest.fixture(scope="module")
def torus(tmp_path_factory):
    """800 vertices: exact descriptors in a few seconds, in 100 blocks of 8."""
    path = tmp_path_factory.mktemp("torus") / "torus.off"
    gics.procedural.torus(1.0, 0.4, 40, 20).write_off(str(path))
    return path


@pytest.fixture(scope="module")
def torus_cli(tmp_path_factory, cli, torus):
    out = tmp_path_factory.mktemp("torus_cli") / "torus.npy"
    subprocess.run([cli, "descriptors", torus, "-m", "exact", *SAMPLES, "-o", out], check=True,
                   capture_output=True, timeout=300)
    return out


def start_dataset(*args):
    """`python3 -m gics.dataset ARGS` in the background, with Ctrl-C (SIGINT) not ignored."""
    return subprocess.Popen(
        [sys.executable, "-m", "gics.dataset", *map(str, args)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=dict(os.environ),
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def finished_blocks(out):
    return sorted(out.glob(".blocks/*/*.npy"))


def wait_for_blocks(p, out, count, timeout=120):
    deadline = time.monotonic() + timeout
    while len(finished_blocks(out)) < count:
        assert p.poll() is None, p.communicate()[1]
        assert time.monotonic() < deadline, "no block was written"
        time.sleep(0.02)


def test_killed_worker_has_its_blocks_rerun(torus, torus_cli, tmp_path):
    psutil = pytest.importorskip("psutil")
    out = tmp_path / "out"
    p = start_dataset("descriptors", torus, "--out", out, *FAULT_ARGS)
    try:
        wait_for_blocks(p, out, 4)
        workers = [
            c for c in psutil.Process(p.pid).children(recursive=True)
            if any("spawn_main" in part for part in c.cmdline())
        ]
        assert len(workers) == 2, [c.cmdline() for c in workers]
        os.kill(workers[0].pid, signal.SIGKILL)
        done_at_kill = len(finished_blocks(out))
        _, err = p.communicate(timeout=300)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert done_at_kill < 100, "the run ended before the worker was killed"
    assert p.returncode == 0, err
    s = summary_of(out)
    assert s["counts"]["computed"] == 100 and s["counts"]["failed"] == 0
    assert_same_descriptors(out / "torus.npy", torus_cli)


def test_interrupted_run_resumes_with_the_unfinished_blocks(torus, torus_cli, tmp_path):
    out = tmp_path / "out"
    p = start_dataset("descriptors", torus, "--out", out, *FAULT_ARGS)
    try:
        wait_for_blocks(p, out, 4)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 130, err
    assert "interrupted" in err
    assert not (out / "torus.npy").exists()  # the final files appear only when complete
    done = len(finished_blocks(out))
    assert 4 <= done < 100
    r = run_dataset("descriptors", torus, "--out", out, *FAULT_ARGS)
    assert r.returncode == 0, r.stderr
    counts = summary_of(out)["counts"]
    assert (counts["computed"], counts["skipped"]) == (100 - done, done)
    assert_same_descriptors(out / "torus.npy", torus_cli)
