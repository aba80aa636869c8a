# SPDX-License-Identifier: MIT
"""What a potpourri3d, libigl or numpy user expects of `import gics`: every index checked (a
typed error naming it, never a crash or garbage), no value accepted silently, numpy arrays
wherever lists are, plain (V, F) entry points, scipy Laplacians, the value types pickling through
multiprocessing and joblib, and one rule for the defaults."""

import multiprocessing
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

import gics


@pytest.fixture(scope="module")
def sphere():
    return gics.procedural.icosphere(1.0, 2)  # 162 vertices


@pytest.fixture(scope="module")
def some_rows(sphere):
    return gics.descriptors(sphere, [10, 20], samples=16)


@pytest.fixture(scope="module")
def all_rows(sphere):
    return gics.descriptors(sphere, samples=16)


# --- every index checked ------------------------------------------------------------------------

@pytest.mark.parametrize("row", [2, 10, 10**7, -1, 10**20, -(10**20)])
def test_descriptor_rows_out_of_range_are_refused(some_rows, row):
    # d.signature(10**7) crashed the interpreter; -1 and 10 returned garbage.
    with pytest.raises(gics.InvalidArgument, match=r"row .* out of range \[0, 2\)"):
        some_rows.signature(row)


def test_descriptor_rows_of_all_vertices_are_checked_too(sphere, all_rows):
    with pytest.raises(gics.InvalidArgument, match=r"\[0, 162\)"):
        all_rows.signature(sphere.n_vertices)
    with pytest.raises(gics.InvalidArgument):
        all_rows.signature(-1)
    with pytest.raises(TypeError):
        all_rows.signature(1.5)
    with pytest.raises(TypeError):
        all_rows.signature(True)
    last = all_rows.signature(np.int64(sphere.n_vertices - 1))
    assert np.array_equal(last.lengths.astype(np.float32), all_rows.lengths[-1])


@pytest.mark.parametrize("source", [10**20, 2**63, [0, 10**20], np.array([2**63], np.uint64)])
def test_huge_vertex_ids_are_invalid_arguments(sphere, source):
    # was RuntimeError: Unable to cast Python instance to C++ type
    with pytest.raises(gics.InvalidArgument, match="out of range"):
        gics.GeodesicSolver(sphere, "heat").distance(source)


def test_numpy_integer_arrays_are_sources_like_lists(sphere):
    solver = gics.GeodesicSolver(sphere, "heat")
    as_list = solver.distance([0, 10])
    for source in (np.array([0, 10]), np.array([0, 10], np.int32), np.array([[0], [10]]),
                   (np.int64(0), np.uint16(10))):
        assert np.array_equal(solver.distance(source), as_list)
    assert np.array_equal(solver.distance(np.array(7)), solver.distance(7))
    with pytest.raises(TypeError):
        solver.distance(np.array([0.0, 10.0]))  # a float array is not truncated into ids


# --- no value accepted silently -----------------------------------------------------------------

@pytest.mark.parametrize("threads", [-1, 10**6])
def test_thread_counts_out_of_range_are_refused(sphere, threads):
    with pytest.raises(gics.InvalidArgument, match="threads"):
        gics.descriptors(sphere, [0], samples=8, threads=threads)
    with pytest.raises(gics.InvalidArgument, match="threads"):
        gics.GeodesicSolver(sphere, "heat").distances([0, 1], threads=threads)
    with pytest.raises(gics.InvalidArgument, match="threads"):
        gics.hks(sphere, [0], threads=threads)


def test_many_threads_print_no_tbb_warning():
    # threads above the cores printed "TBB Warning: The number of workers is currently limited"
    code = ("import gics; m = gics.procedural.icosphere(1, 2); "
            "gics.descriptors(m, samples=8, threads=64, batch=1)")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ), timeout=120)
    assert run.returncode == 0, run.stderr
    assert "TBB" not in run.stderr, run.stderr


def test_an_unusable_cache_folder_is_an_error(sphere, tmp_path):
    blocker = tmp_path / "a file"
    blocker.write_text("not a folder")
    for folder in (blocker / "cache", "/proc/nope"):
        with pytest.raises(gics.IoError, match="cache_dir"):
            gics.descriptors(sphere, samples=8, cache_dir=folder)
    made = tmp_path / "new" / "cache"
    gics.descriptors(sphere, samples=8, cache_dir=made)  # created when missing, then used
    assert any(made.iterdir())


def test_nan_in_a_field_is_refused_and_inf_is_unreachable(sphere):
    field = gics.GeodesicSolver(sphere, "heat").distance(0)
    with_nan = field.copy()
    with_nan[5] = np.nan
    with pytest.raises(gics.InvalidArgument, match="NaN at vertex 5"):
        gics.signature(sphere, field=with_nan)
    with pytest.raises(gics.InvalidArgument, match="NaN"):
        gics.isocontours(sphere, with_nan, 0.5)
    with pytest.raises(gics.InvalidArgument, match="NaN"):
        gics.isocontour_lengths(sphere, with_nan, [0.5, 1.0])
    with_inf = field.copy()
    with_inf[5] = np.inf
    assert len(gics.signature(sphere, field=with_inf, samples=8)) == 8


def test_subsample_counts_are_checked():
    pairs = gics.identity_correspondence(100, 100)
    assert len(pairs.subsample(10)) == 10
    assert len(pairs.subsample(1000)) == 100
    assert len(pairs.subsample(None)) == 100
    for count in (-1, 0, -(10**20)):
        with pytest.raises(gics.InvalidArgument, match="count"):
            pairs.subsample(count)


def test_vts_correspondence_without_symmetry(tmp_path):
    # The default target_sym was Path('.'), which was then read as a file.
    (tmp_path / "a.vts").write_text("1\n2\n3\n")
    (tmp_path / "b.vts").write_text("3\n2\n1\n")
    pairs = gics.read_vts_correspondence(tmp_path / "a.vts", 5, tmp_path / "b.vts", 5)
    assert len(pairs) == 3
    assert list(pairs.reference) == [0, 1, 2] and list(pairs.target) == [2, 1, 0]


# --- signatures from one's own arrays; matrices of Descriptors ----------------------------------

def test_a_signature_from_arrays_compares_like_the_computed_one(sphere):
    solver = gics.GeodesicSolver(sphere, "exact")
    computed = gics.signature(solver, 0, samples=32)
    made = gics.Signature(computed.radii, computed.lengths, computed.dmax)
    assert gics.signature_distance(computed, made) == 0.0
    other = gics.signature(solver, 40, samples=32)
    assert gics.signature_distance(made, other) == gics.signature_distance(computed, other)
    assert np.array_equal(made.radii, computed.radii) and made.dmax == computed.dmax


@pytest.mark.parametrize("radii, lengths, dmax, message", [
    ([1.0, 2.0], [1.0], 2.0, "lengths has 1 values for 2 radii"),
    ([2.0, 1.0], [1.0, 1.0], 2.0, "ascending"),
    ([1.0, 1.0], [1.0, 1.0], 2.0, "ascending"),
    ([1.0, 2.0], [1.0, -1.0], 2.0, "negative"),
    ([1.0, np.nan], [1.0, 1.0], 2.0, "not finite"),
    ([1.0, 2.0], [1.0, 1.0], 0.0, "dmax"),
    ([], [], 1.0, "at least one"),
])
def test_signature_arrays_are_validated(radii, lengths, dmax, message):
    with pytest.raises(gics.InvalidArgument, match=message):
        gics.Signature(radii, lengths, dmax)


def test_distance_matrix_of_descriptors(all_rows):
    matrix = gics.signature_distance_matrix(all_rows, all_rows)
    assert matrix.shape == (len(all_rows), len(all_rows)) and matrix.dtype == np.float64
    assert np.all(np.diag(matrix) == 0.0)
    assert np.allclose(matrix, matrix.T, rtol=0, atol=1e-12)  # D_GICS is symmetric
    for row in (0, 77, len(all_rows) - 1):
        assert np.array_equal(matrix[row], gics.distance_map(all_rows.signature(row), all_rows))
    mixed = gics.signature_distance_matrix([all_rows.signature(3), all_rows.signature(9)], all_rows)
    assert np.array_equal(mixed, matrix[[3, 9]])
    assert np.array_equal(gics.signature_distance_matrix(all_rows, all_rows, threads=1), matrix)
    with pytest.raises(TypeError):
        gics.signature_distance_matrix([1, 2], all_rows)


def test_distance_matrix_progress_and_cancel(all_rows):
    seen = []
    gics.signature_distance_matrix(all_rows, all_rows, progress=seen.append)
    assert seen and seen[-1] == 1.0 and np.all(np.diff(seen) > 0)
    with pytest.raises(gics.Cancelled):
        gics.signature_distance_matrix(all_rows, all_rows, progress=lambda f: False)


def test_a_distance_matrix_too_large_is_refused_before_allocating(all_rows):
    many = [all_rows.signature(0)] * 200_000
    with pytest.raises(gics.InvalidArgument, match="distance matrix of 200000 x 200000"):
        gics.signature_distance_matrix(many, many)


# --- plain arrays in, scipy matrices out --------------------------------------------------------

def test_plain_array_entry_points(sphere):
    V, F = np.array(sphere.V), np.array(sphere.F)
    assert np.array_equal(gics.geodesic_distance(V, F, 3), gics.geodesic_distance(sphere, 3))
    assert np.array_equal(gics.geodesic_distance(V, F.astype(np.int64), [3], "heat"),
                          gics.geodesic_distance(sphere, 3, "heat"))
    solver = gics.GeodesicSolver(V, F, "heat")
    assert solver.method == "heat" and solver.mesh.n_vertices == sphere.n_vertices
    with pytest.raises(gics.MeshError):
        gics.geodesic_distance(V, np.array([[0, 1, 1]]), 0)


def test_cotan_laplacian_of_a_plane_reproduces_the_dirichlet_energy():
    patch = gics.procedural.plane_patch(2.0, 1.0, 8, 6, jitter=0.3, seed=4)
    L = gics.cotan_laplacian(patch)
    assert scipy.sparse.issparse(L) and L.shape == (patch.n_vertices,) * 2
    assert abs(L - L.T).max() < 1e-12
    assert np.abs(L @ np.ones(patch.n_vertices)).max() < 1e-12
    x = np.array(patch.V[:, 0])
    # The piecewise-linear x is exactly linear: its energy is the integral of |grad x|^2 = area.
    assert x @ (L @ x) == pytest.approx(2.0 * 1.0, rel=1e-12)
    M = gics.mass_matrix(patch.V, patch.F)
    assert M.diagonal().sum() == pytest.approx(patch.total_area, rel=1e-12)
    assert np.allclose(M.diagonal(), patch.vertex_areas, rtol=1e-12, atol=0)  # Heron vs cross


def test_laplace_beltrami_spectrum_of_the_unit_sphere():
    sphere = gics.procedural.icosphere(1.0, 4)  # 2562 vertices
    L = gics.cotan_laplacian(sphere, intrinsic_delaunay=True)
    M = gics.mass_matrix(sphere, intrinsic_delaunay=True)
    offdiagonal = L - scipy.sparse.diags(L.diagonal())
    assert offdiagonal.max() <= 1e-15  # intrinsic Delaunay: non-negative cotan weights
    values = np.sort(scipy.sparse.linalg.eigsh(L.tocsc(), k=5, M=M.tocsc(), sigma=-0.01)[0])
    assert abs(values[0]) < 1e-8
    # l = 1 has eigenvalue l (l + 1) = 2, with multiplicity 3.
    assert np.allclose(values[1:4], 2.0, rtol=0.01), values


# --- pickling: multiprocessing, joblib ----------------------------------------------------------

def test_value_types_pickle(sphere, some_rows):
    solver = gics.GeodesicSolver(sphere, "heat")
    edge = [int(v) for v in sphere.E[0]]
    source = gics.vertex(3) | gics.surface_point(2, [0.2, 0.3, 0.5]) | gics.polyline(edge, sphere)
    sig = gics.signature(solver, 5, samples=12)
    for value in (sphere, solver, source, gics.SurfacePoint(1, [0.1, 0.2]), sig, some_rows):
        copy = pickle.loads(pickle.dumps(value))
        assert type(copy) is type(value) and repr(copy) == repr(value)
    mesh = pickle.loads(pickle.dumps(sphere))
    assert np.array_equal(mesh.V, sphere.V) and np.array_equal(mesh.F, sphere.F)
    assert mesh.checksum == sphere.checksum and mesh.name == sphere.name
    assert np.array_equal(pickle.loads(pickle.dumps(solver)).distance(source),
                          solver.distance(source))
    copy = pickle.loads(pickle.dumps(sig))
    assert np.array_equal(copy.lengths, sig.lengths) and np.array_equal(copy.components,
                                                                         sig.components)
    rows = pickle.loads(pickle.dumps(some_rows))
    assert np.array_equal(rows.lengths, some_rows.lengths) and rows.options == some_rows.options
    assert rows.method == some_rows.method and rows.mesh_checksum == some_rows.mesh_checksum


def test_a_repaired_mesh_keeps_its_report_through_pickling(tmp_path):
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 0]], float)
    F = np.array([[0, 1, 2], [1, 3, 2]])
    mesh = gics.Mesh(V, F, name="welded", repair=True)
    copy = pickle.loads(pickle.dumps(mesh))
    assert copy.report["problems"] == mesh.report["problems"] and copy.report["problems"]
    assert np.array_equal(copy.report["vertex_map"], mesh.report["vertex_map"])


def _field_at(solver_and_source):
    solver, source = solver_and_source
    return solver.distance(source)


def test_solvers_go_to_worker_processes(sphere):
    solver = gics.GeodesicSolver(sphere, "heat")
    sources = [0, gics.surface_point(7, [0.5, 0.25, 0.25]), np.array([3, 4])]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        fields = pool.map(_field_at, [(solver, s) for s in sources])
    for field, source in zip(fields, sources):
        assert np.array_equal(field, solver.distance(source))


def test_functions_pickle_by_name():
    # pybind11's builtins could not be pickled ("cannot pickle 'PyCapsule' object")
    for function in (gics.descriptors, gics.geodesic_distance, gics.procedural.icosphere):
        assert pickle.loads(pickle.dumps(function)) is function


def test_joblib_runs_descriptors_of_meshes_in_parallel(sphere):
    joblib = pytest.importorskip("joblib")
    meshes = [sphere, gics.procedural.torus(1.0, 0.3, 24, 12)]
    rows = joblib.Parallel(n_jobs=2)(
        joblib.delayed(gics.descriptors)(m, samples=8) for m in meshes)
    for got, mesh in zip(rows, meshes):
        assert np.array_equal(got.lengths, gics.descriptors(mesh, samples=8).lengths)


# --- one rule for the defaults ------------------------------------------------------------------

def _default(function, name):
    """The default of argument `name` in the signature line of the docstring (the first
    overload's that has it)."""
    head = next(line for line in function.__doc__.splitlines() if f"{name}: " in line)
    start = head.index(f"{name}: ")
    value = head[start:].split(" = ", 1)[1]
    return value.split(",", 1)[0].split(")", 1)[0].strip()


@pytest.mark.parametrize("function", [
    gics.descriptors, gics.render, gics.wks, gics.hks, gics.hog, gics.tevs, gics.evaluate,
    gics.stability, gics.compatibility_matrix])
def test_work_over_every_vertex_defaults_to_heat_and_no_cache(function):
    assert _default(function, "method") == "'heat'", function.__name__
    if "cache_dir: " in function.__doc__:
        assert _default(function, "cache_dir") == "None", function.__name__


@pytest.mark.parametrize("function", [gics.signature, gics.geodesic_distance,
                                      gics.curve_signatures, gics.geodesic_path])
def test_one_field_defaults_to_exact(function):
    assert _default(function, "method") == "'exact'", function.__name__


def test_render_takes_one_array_for_one_mesh_and_honours_cone_radius(sphere):
    scalars = np.array(sphere.V[:, 2])
    one = gics.render(sphere, scalars=scalars, size=(96, 64), supersample=1)
    listed = gics.render(sphere, scalars=[scalars], size=(96, 64), supersample=1)
    assert np.array_equal(one, listed)
    with pytest.raises(gics.InvalidArgument, match="one 1-D array per mesh"):
        gics.render([sphere, sphere], scalars=scalars, size=(96, 64))
    # cone_radius was dropped: the heatmap of the cone model must differ from the plain one.
    torus = gics.procedural.torus(1.0, 0.4, 32, 16)
    plain = gics.render([torus, torus], 5, size=(160, 96), supersample=1, samples=16)
    cone = gics.render([torus, torus], 5, size=(160, 96), supersample=1, samples=16,
                       cone_radius=3.0)
    assert not np.array_equal(plain, cone)


def test_without_numpy_the_import_says_so():
    code = "import sys; sys.modules['numpy'] = None; import gics"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ), timeout=60)
    assert run.returncode != 0
    assert "gics needs numpy" in run.stderr and sys.executable in run.stderr, run.stderr


# --- the table of docs/python.md stays true -----------------------------------------------------

DOCS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "python.md")
ERRORS = {"Error", "IoError", "FormatError", "MeshError", "InvalidArgument", "Cancelled",
          "InternalError"}


def _table_rows():
    """{name: has ✓ in the progress= column} of the table "Every function at a glance"."""
    rows, inside = {}, False
    for line in open(DOCS, encoding="utf-8"):
        if line.startswith("## "):
            inside = line.strip() == "## Every function at a glance"
        elif inside and line.startswith("| `"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            for name in cells[0].replace("`", "").split(","):
                rows[name.strip()] = cells[-1] == "✓"
    return rows


def test_the_function_table_names_every_public_callable():
    rows = _table_rows()
    assert len(rows) > 40, "the table was not found in docs/python.md"
    missing = [name for name in gics.__all__
               if name not in ERRORS and callable(getattr(gics, name)) and name not in rows
               and not (name == "procedural" or name.startswith("procedural."))]
    assert not missing, f"docs/python.md's table lacks {missing}"
    for name in rows:
        if name.endswith(".*"):
            continue
        target = gics
        for part in name.split("."):
            target = getattr(target, part)  # a name in the table that does not exist fails here


@pytest.mark.parametrize("name", sorted(_table_rows()) if os.path.exists(DOCS) else [])
def test_the_table_marks_exactly_the_calls_that_take_progress(name):
    if name.endswith(".*"):
        return
    target = gics
    for part in name.split("."):
        target = getattr(target, part)
    doc = (target.__init__.__doc__ if isinstance(target, type) else target.__doc__) or ""
    takes = "progress: " in doc
    assert takes == _table_rows()[name], f"{name}: the table says progress= is " \
        f"{'' if _table_rows()[name] else 'not '}taken, the signature says otherwise"
