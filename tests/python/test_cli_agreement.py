# SPDX-License-Identifier: MIT
"""Python and the command line compute the same bits: `gics geodesic` and `gics descriptors` on a
bundled mesh against GeodesicSolver.distance and gics.descriptors."""

import json
import os
import subprocess

import numpy as np
import pytest

import gics


def run_cli(cli, *args):
    result = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True, timeout=300,
                            env=dict(os.environ))
    assert result.returncode == 0, f"gics {' '.join(map(str, args))} failed:\n{result.stderr}"
    return result


@pytest.mark.parametrize("method", ["exact", "heat"])
def test_geodesic_matches_the_cli_bitwise(cli, spot_path, spot, tmp_path, method):
    out = tmp_path / f"distance_{method}.npy"
    run_cli(cli, "geodesic", spot_path, "-s", "v:0", "-m", method, "-o", out)
    from_cli = np.load(out)
    from_python = gics.GeodesicSolver(spot, method).distance(0)
    assert from_cli.dtype == from_python.dtype == np.float64
    assert from_cli.shape == from_python.shape == (spot.n_vertices,)
    assert np.array_equal(from_cli, from_python)
    # The one-shot wrapper and a source given as gics.vertex solve the same field.
    assert np.array_equal(gics.geodesic_distance(spot, gics.vertex(0), method), from_python)


def test_geodesic_set_source_matches_the_cli(cli, spot_path, spot, tmp_path):
    out = tmp_path / "set.npy"
    run_cli(cli, "geodesic", spot_path, "-s", "v:0", "-s", "f:77:0.2,0.3", "-o", out)
    source = gics.vertex(0) | gics.surface_point(77, [0.2, 0.3])
    assert np.array_equal(np.load(out), gics.GeodesicSolver(spot, "exact").distance(source))
    assert np.array_equal(np.load(out),
                          gics.GeodesicSolver(spot).distance(gics.parse_source("v:0", spot) |
                                                             gics.parse_source("f:77:0.2,0.3", spot)))


def test_descriptors_match_the_cli_bitwise(cli, spot_path, spot, tmp_path):
    out = tmp_path / "d.npy"
    run_cli(cli, "descriptors", spot_path, "-n", "16", "-o", out)
    lengths = np.load(out)
    sidecar = json.loads((tmp_path / "d.json").read_text())
    ours = gics.descriptors(spot, samples=16)
    assert lengths.dtype == np.float32 and lengths.shape == (spot.n_vertices, 16)
    assert np.array_equal(lengths, ours.lengths)
    # JSON numbers round-trip doubles exactly (shortest repr).
    assert np.array_equal(np.asarray(sidecar["dmax"], dtype=np.float64), np.asarray(ours.dmax))
    assert np.array_equal(np.asarray(sidecar["vertices"]), ours.vertices)
    assert sidecar["mesh_checksum"] == ours.mesh_checksum == spot.checksum
    np.testing.assert_array_equal(np.asarray(sidecar["unit_radii"]), np.asarray(ours.unit_radii))
    # What the CLI wrote reads back as the same Descriptors.
    loaded = gics.load_descriptors(out)
    assert np.array_equal(loaded.lengths, ours.lengths)
    assert np.array_equal(np.asarray(loaded.dmax), np.asarray(ours.dmax))


def test_descriptors_save_is_what_the_cli_writes(cli, spot_path, spot, tmp_path):
    run_cli(cli, "descriptors", spot_path, "-n", "8", "--vertices", "0,5,10-19", "-o",
            tmp_path / "cli.npy")
    ours = gics.descriptors(spot, [0, 5, *range(10, 20)], samples=8)
    ours.save(tmp_path / "py.npy")
    assert np.array_equal(np.load(tmp_path / "cli.npy"), np.load(tmp_path / "py.npy"))
    cli_json = json.loads((tmp_path / "cli.json").read_text())
    py_json = json.loads((tmp_path / "py.json").read_text())
    assert cli_json["dmax"] == py_json["dmax"] and cli_json["vertices"] == py_json["vertices"]
    assert cli_json["vertices"] == [0, 5, *range(10, 20)]
