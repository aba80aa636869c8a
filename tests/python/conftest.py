# SPDX-License-Identifier: MIT
"""Fixtures of the Python package's tests (ctest runs each file with pytest, `-m "not slow"` by
default and `-m slow` under the label slow).

Paths come from the environment that the ctest registration sets:
  GICS_CLI        the `gics` command-line binary (tests that need it skip without it);
  GICS_RESOURCES  the bundled resources (default: resources/ of this checkout);
  GICS_DATA       the shared test corpus (optional: tests that need it skip without it).
"""

import os
import pathlib
import shutil

import numpy as np
import pytest

import gics

REPO = pathlib.Path(__file__).resolve().parents[2]


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: takes more than a few seconds (ctest label slow)")


def _env_path(name, default=None):
    value = os.environ.get(name)
    if value:
        return pathlib.Path(value)
    return pathlib.Path(default) if default is not None else None


@pytest.fixture(scope="session")
def resources():
    path = _env_path("GICS_RESOURCES", REPO / "resources")
    assert (path / "meshes").is_dir(), f"GICS_RESOURCES={path} has no meshes/ folder"
    return path


@pytest.fixture(scope="session")
def meshes_dir(resources):
    return resources / "meshes"


@pytest.fixture(scope="session")
def optional_data_dir():
    """The shared test corpus, or None where it is absent."""
    path = _env_path("GICS_DATA", REPO.parent / "shared" / "data")
    return path if path.is_dir() else None


@pytest.fixture(scope="session")
def data_dir(optional_data_dir):
    if optional_data_dir is None:
        pytest.skip(f"the shared test corpus is absent (GICS_DATA={os.environ.get('GICS_DATA')})")
    return optional_data_dir


@pytest.fixture(scope="session")
def cli():
    value = os.environ.get("GICS_CLI") or shutil.which("gics")
    if not value or not os.path.isfile(value) or not os.access(value, os.X_OK):
        pytest.skip(f"the gics command-line binary is not available (GICS_CLI={value!r})")
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def spot_path(meshes_dir):
    return meshes_dir / "spot.obj"


@pytest.fixture(scope="session")
def spot(spot_path):
    mesh = gics.read_mesh(spot_path)
    # Sizes from resources/meshes/README.md: a changed asset fails loudly.
    assert (mesh.n_vertices, mesh.n_faces) == (2930, 5856)
    return mesh


@pytest.fixture(scope="session")
def elephant(meshes_dir):
    mesh = gics.read_mesh(meshes_dir / "elephant.off")
    assert (mesh.n_vertices, mesh.n_faces) == (2775, 5558)
    return mesh


@pytest.fixture(scope="session")
def man_6890_path(data_dir):
    path = data_dir / "single" / "cgal" / "man_6890.off"
    if not path.is_file():
        pytest.skip(f"{path} is absent")
    return path


@pytest.fixture()
def square():
    """Two triangles of the unit square in z = 0."""
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=np.float64)
    F = np.array([[0, 1, 2], [1, 3, 2]], dtype=np.int64)
    return V, F
