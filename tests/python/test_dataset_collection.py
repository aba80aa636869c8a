# SPDX-License-Identifier: MIT
"""gics.dataset eval --collection: every class of a folder against its reference in one
command. Each class's folder holds the files `gics eval` writes for that class (the same
numbers, the CSV curves byte for byte), the pooled folder pools every query of every class, a
rerun computes nothing and writes the same bytes, and the tables and the plot are written."""

import filecmp
import json
import os
import shutil
import subprocess
import sys

import pytest

pytest.importorskip("distributed")

ARGS = ["-d", "gics:x4", "-d", "hks", "--queries", "40", "--negatives", "20"]


def run_dataset(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "gics.dataset", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=dict(os.environ))


def summary_of(out):
    return json.loads((out / "summary.json").read_text())


def numbers_of(summary):
    s = {k: v for k, v in summary.items() if k not in ("time_s", "failed", "dataset")}
    s["descriptors"] = [
        {k: v for k, v in d.items() if k not in ("time_s", "cached")} for d in s["descriptors"]
    ]
    return s


def csv_files(out):
    return sorted(p.relative_to(out) for p in out.rglob("*.csv") if ".blocks" not in p.parts)


def assert_same_outputs(a, b):
    assert numbers_of(summary_of(a)) == numbers_of(summary_of(b))
    files = csv_files(a)
    assert files == csv_files(b) and files
    for f in files:
        assert filecmp.cmp(a / f, b / f, shallow=False), f


@pytest.fixture(scope="module")
def collection(tmp_path_factory, meshes_dir):
    """Two classes of the bundled meshes, each mesh twice (identity ground truth)."""
    folder = tmp_path_factory.mktemp("collection")
    for name, mesh in (("spot", "spot.obj"), ("knot", "knot1.off")):
        for i in (0, 1):
            shutil.copy(meshes_dir / mesh, folder / f"{name}{i}{pathlib_suffix(mesh)}")
    return folder


def pathlib_suffix(name):
    return name[name.rindex("."):]


@pytest.fixture(scope="module")
def collection_run(tmp_path_factory, collection):
    out = tmp_path_factory.mktemp("collection_run") / "eval"
    r = run_dataset("eval", "--collection", collection, "--gt", "identity", *ARGS, "-o", out)
    assert r.returncode == 0, r.stderr
    return out, r


def test_every_class_equals_its_gics_eval(collection_run, collection, cli, tmp_path):
    out, r = collection_run
    classes = sorted(p.name for p in out.iterdir() if p.is_dir() and p.name != "plots")
    assert classes == ["knot", "pooled", "spot"]
    for name in ("knot", "spot"):
        reference, target = sorted(collection.glob(f"{name}[0-9]*"))
        subprocess.run([cli, "eval", "--reference", reference, "--shapes", target, "--gt",
                        "identity", *ARGS, "--no-cache", "-o", tmp_path / name], check=True,
                       capture_output=True, timeout=300)
        assert_same_outputs(out / name, tmp_path / name)
    assert "class 1/2 knot" in r.stderr and "class 2/2 spot" in r.stderr


def test_pooled_holds_every_query_of_every_class(collection_run):
    out, _ = collection_run
    pooled = summary_of(out / "pooled")
    classes = [summary_of(out / name) for name in ("knot", "spot")]
    for i, d in enumerate(pooled["descriptors"]):
        parts = [c["descriptors"][i]["pooled"]["plain"] for c in classes]
        p = d["pooled"]["plain"]
        assert p["queries"] == sum(x["queries"] for x in parts)
        # CMC fractions pool as query-weighted means.
        expected = sum(x["cmc_at_10"] * x["queries"] for x in parts) / p["queries"]
        assert p["cmc_at_10"] == pytest.approx(expected, abs=1e-12)
        assert sorted(d["shapes"]) == ["knot0-knot1", "spot0-spot1"]
    tables = (out / "tables.md").read_text()
    assert tables.count("| gics:x4 | plain |") == 3 and "## all classes, pooled" in tables
    collection = json.loads((out / "collection.json").read_text())
    if collection["plot"]:  # matplotlib is optional
        assert (out / "plots" / "collection.png").stat().st_size > 0


def test_rerun_resumes_with_the_same_bytes(collection_run, collection, tmp_path):
    first, _ = collection_run
    out = tmp_path / "eval"
    shutil.copytree(first, out)
    spot = out / "spot" / ".blocks" / "queries"
    removed = sorted(spot.glob("*/*.npz"))[0]
    removed.unlink()
    r = run_dataset("eval", "--collection", collection, "--gt", "identity", *ARGS, "-o", out)
    assert r.returncode == 0, r.stderr
    assert summary_of(out / "spot")["dataset"]["counts"]["computed"] == 1
    assert summary_of(out / "knot")["dataset"]["counts"]["computed"] == 0
    for name in ("knot", "spot", "pooled"):
        assert_same_outputs(out / name, first / name)


def test_collection_arguments(collection, tmp_path):
    r = run_dataset("eval", "--collection", collection, "--reference", collection / "spot0.obj",
                    "-d", "wks", "-o", tmp_path / "e")
    assert r.returncode == 2 and "--collection replaces" in r.stderr
    r = run_dataset("eval", "--collection", collection, "--classes", "cow", "-d", "wks",
                    "-o", tmp_path / "e")
    assert r.returncode == 2 and "no class cow" in r.stderr


@pytest.mark.slow
def test_tosca_pairs_file(data_dir, cli, tmp_path):
    """The remeshed TOSCA set with a pairs file: one unit a reference; each unit's outputs are
    those of `gics eval` on its pairs."""
    source = data_dir / "tosca_5k_bcicp" / "vtx_5k"
    folder = tmp_path / "set"
    folder.mkdir()
    for stem in ("cat0", "cat1", "wolf0", "wolf1", "wolf2"):
        (folder / f"{stem}.off").symlink_to(source / f"{stem}.off")
    (folder / "corres").symlink_to(source / "corres")
    pairs = tmp_path / "pairs.txt"
    pairs.write_text("cat0\tcat1\nwolf0\twolf1\nwolf0\twolf2\nwolf1\twolf2\n")
    args = ["--gt", "vts", "--symmetric", "-d", "gics:x4", "-d", "wks", "--queries", "100"]
    out = tmp_path / "eval"
    r = run_dataset("eval", "--collection", folder, "--pairs", pairs, *args, "-o", out)
    assert r.returncode == 0, r.stderr
    units = sorted(p.name for p in out.iterdir() if p.is_dir() and p.name != "plots")
    assert units == ["cat", "pooled", "wolf-wolf0", "wolf-wolf1"]
    subprocess.run([cli, "eval", "--reference", folder / "wolf0.off", "--shapes",
                    folder / "wolf1.off", folder / "wolf2.off", *args, "--no-cache", "-o",
                    tmp_path / "cli"], check=True, capture_output=True, timeout=600)
    assert_same_outputs(out / "wolf-wolf0", tmp_path / "cli")
    assert summary_of(out / "pooled")["descriptors"][0]["pooled"]["symmetric"]["queries"] == 400
