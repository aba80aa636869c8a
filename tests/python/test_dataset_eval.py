# SPDX-License-Identifier: MIT
"""gics.dataset eval on a LocalCluster of 2 worker processes: the same summary.json numbers and
byte-identical CSV curves as `gics eval`; a rerun computes only the missing blocks (counted); a
corrupt shape is named and left out while the other completes with its own curves."""

import filecmp
import json
import os
import shutil
import subprocess
import sys

import pytest

import gics

pytest.importorskip("distributed")

# Reference cat0 and targets cat0 and cat1 of the remeshed TOSCA set (~5k vertices): cat0's
# rows serve as reference and target. Heat geodesics, 120 queries a shape, both variants.
DESCRIPTORS = ["-d", "gics:x4", "-d", "wks"]
EVAL_ARGS = ["--gt", "vts", "--symmetric", "--queries", "120", "--negatives", "20", "--seed", "7"]


def run_dataset(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "gics.dataset", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=dict(os.environ))


def numbers_of(summary):
    """The summary without times, cache flags and what only the distributed run reports."""
    s = {k: v for k, v in summary.items() if k not in ("time_s", "failed", "dataset")}
    s["descriptors"] = [
        {k: v for k, v in d.items() if k not in ("time_s", "cached")} for d in s["descriptors"]
    ]
    return s


def summary_of(out):
    return json.loads((out / "summary.json").read_text())


def csv_files(out):
    return sorted(p.relative_to(out) for p in out.rglob("*.csv") if ".blocks" not in p.parts)


def assert_same_outputs(a, b):
    assert numbers_of(summary_of(a)) == numbers_of(summary_of(b))
    files = csv_files(a)
    assert files == csv_files(b) and files
    for f in files:
        assert filecmp.cmp(a / f, b / f, shallow=False), f


@pytest.fixture(scope="module")
def cats(data_dir):
    folder = data_dir / "tosca_5k_bcicp" / "vtx_5k"
    return folder / "cat0.off", [folder / "cat0.off", folder / "cat1.off"]


@pytest.fixture(scope="module")
def cli_eval(tmp_path_factory, cli, cats):
    reference, shapes = cats
    out = tmp_path_factory.mktemp("cli_eval") / "eval"
    subprocess.run([cli, "eval", "--reference", reference, "--shapes", *shapes, *DESCRIPTORS,
                    *EVAL_ARGS, "--no-cache", "-o", out],
                   check=True, capture_output=True, timeout=300)
    return out


@pytest.fixture(scope="module")
def dataset_eval(tmp_path_factory, cats):
    reference, shapes = cats
    out = tmp_path_factory.mktemp("dataset_eval") / "eval"
    r = run_dataset("eval", "--reference", reference, "--shapes", *shapes, *DESCRIPTORS,
                    *EVAL_ARGS, "--workers", 2, "--block", 256, "--query-block", 25, "-o", out)
    assert r.returncode == 0, r.stderr
    return out, r


def test_local_cluster_equals_gics_eval(dataset_eval, cli_eval, cats):
    out, r = dataset_eval
    assert_same_outputs(out, cli_eval)
    s = summary_of(out)
    counts = s["dataset"]["counts"]
    # Features: gics:x4 in 256-vertex blocks of cat0 and cat1 (cat0's serve the reference and
    # a target), WKS one block a shape; queries: 120 a shape in blocks of 25, per descriptor.
    vertices = [gics.read_mesh(p).n_vertices for p in cats[1]]
    assert counts["feature_blocks"] == sum(-(-v // 256) for v in vertices) + 2
    assert counts["query_blocks"] == 2 * 2 * 5
    assert counts["computed"] == counts["blocks"] and counts["skipped"] == 0
    assert s["failed"] == [] and s["dataset"]["workers"] == 2
    assert s["descriptors"][0]["pooled"]["symmetric"]["queries"] == 240
    assert "blocks" in r.stderr and "CMC@10" in r.stdout


def test_rerun_computes_only_missing_blocks(dataset_eval, cli_eval, tmp_path):
    first, _ = dataset_eval
    out = tmp_path / "eval"
    shutil.copytree(first, out)
    queries = sorted((out / ".blocks" / "queries").glob("*/*.npz"))
    features = sorted((out / ".blocks" / "features").glob("*/*.npy"))
    queries[0].unlink()  # a missing query block
    queries[7].write_bytes(b"not a block")  # a damaged one
    features[3].unlink()  # a missing feature block: its rows are joined again
    for f in out.glob("gics_x4/**/*.csv"):
        f.unlink()
    s0 = summary_of(first)
    r = run_dataset("eval", "--reference", s0["reference"], "--shapes", *s0["shapes"],
                    *DESCRIPTORS, *EVAL_ARGS, "--workers", 2, "--block", 256, "--query-block", 25,
                    "-o", out)
    assert r.returncode == 0, r.stderr
    counts = summary_of(out)["dataset"]["counts"]
    assert (counts["computed"], counts["skipped"]) == (3, counts["blocks"] - 3)
    assert_same_outputs(out, cli_eval)

    # Nothing left to compute: no cluster, the same outputs written again.
    r = run_dataset("eval", "--reference", s0["reference"], "--shapes", *s0["shapes"],
                    *DESCRIPTORS, *EVAL_ARGS, "--block", 256, "--query-block", 25, "-o", out)
    assert r.returncode == 0, r.stderr
    s = summary_of(out)
    assert s["dataset"]["counts"]["computed"] == 0 and s["dataset"]["scheduler"] == "none needed"
    assert s["descriptors"][0]["cached"] == {"reference": True, "shapes": {"cat0": True,
                                                                          "cat1": True}}
    assert_same_outputs(out, cli_eval)


def test_corrupt_shape_is_named_and_the_other_completes(dataset_eval, cats, tmp_path):
    first, _ = dataset_eval
    reference, shapes = cats
    bad = tmp_path / "broken.off"
    bad.write_text("OFF\n4 2 0\n0 0 0\n1 0 0\n")  # truncated
    (tmp_path / "corres").mkdir()
    out = tmp_path / "eval"
    r = run_dataset("eval", "--reference", reference, "--shapes", shapes[1], bad, *DESCRIPTORS,
                    *EVAL_ARGS, "--gt-dir", reference.parent / "corres", "--workers", 2,
                    "--block", 256, "--query-block", 25, "-o", out)
    assert r.returncode == 1, r.stderr
    s = summary_of(out)
    assert [f["mesh"] for f in s["failed"]] == [str(bad)]
    assert [line for line in r.stderr.splitlines() if "FAILED" in line][0].count(str(bad)) == 1
    assert s["shapes"] == [str(shapes[1])]
    # cat1's own curves are those of the full run, whose other shape did not fail.
    full = summary_of(first)
    for d, e in zip(s["descriptors"], full["descriptors"]):
        a, b = d["shapes"]["cat1"], e["shapes"]["cat1"]
        assert a["plain"] == b["plain"]
        assert a["symmetric"] == b["symmetric"]
        for variant in ("plain", "symmetric"):
            for f in a[variant]["files"].values():
                assert filecmp.cmp(out / f, first / f, shallow=False), f


def test_bad_arguments_exit_2(cats, tmp_path):
    reference, shapes = cats
    r = run_dataset("eval", "--reference", reference, "--shapes", *shapes, "-d", "gics:x4",
                    "--symmetric", "-o", tmp_path / "eval")
    assert r.returncode == 2 and "--symmetric needs --gt vts" in r.stderr
    r = run_dataset("eval", "--reference", reference, "--shapes", *shapes, "-d", "nope",
                    "-o", tmp_path / "eval")
    assert r.returncode == 2 and "gics.dataset:" in r.stderr
    r = run_dataset("eval", "--reference", tmp_path / "missing.off", "--shapes", *shapes,
                    "-d", "wks", "-o", tmp_path / "eval")
    assert r.returncode == 2 and "missing.off" in r.stderr
    assert not (tmp_path / "eval" / "summary.json").exists()
