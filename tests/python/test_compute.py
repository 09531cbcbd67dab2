# compute(): the CLI's matrix, report and options, through the same library calls.
import json

import numpy as np
import pytest
import scipy.sparse

from conftest import cli, cli_matrix, data, gl_or_skip


def test_exact_cube_is_the_cli_matrix(ff, tmp_path):
    r = ff.compute("builtin:cube?n=2", method="exact")
    expected = cli_matrix(tmp_path, "builtin:cube?n=2", "--method", "exact")
    assert isinstance(r.F, np.ndarray) and r.F.dtype == np.float64 and r.F.shape == (24, 24)
    np.testing.assert_allclose(r.F, expected, rtol=0, atol=1e-15)
    assert r.error is None
    assert r.surfaces == ["x0", "x1", "y0", "y1", "z0", "z1"]
    np.testing.assert_allclose(r.areas, np.full(24, 0.25), rtol=1e-15)
    np.testing.assert_allclose(r.F.sum(axis=1), 1.0, atol=1e-13)


def test_report_has_the_cli_report(ff, tmp_path):
    r = ff.compute("builtin:cornell?n=2", method="contour", order=4)
    path = tmp_path / "report.json"
    cli("compute", "builtin:cornell?n=2", "--method", "contour", "--order", "4", "--quiet", "--report", str(path))
    expected = json.loads(path.read_text())
    for key in ["method", "parameters", "scene", "visibility", "occlusion_check", "coincidence", "patch_count",
                "row_sum", "reciprocity_error", "min_entry", "nonzeros", "warnings", "formfactor_version"]:
        assert r.report[key] == expected[key], key
    assert set(r.report["timings_s"]) == {"load", "compute", "total"}


def test_sparse_adaptive_is_the_dense_matrix(ff):
    scene = "builtin:cornell?n=2&blocks=1"
    dense = ff.compute(scene, method="adaptive", tolerance=1e-3)
    sparse = ff.compute(scene, method="adaptive", tolerance=1e-3, sparse=True)
    assert isinstance(sparse.F, scipy.sparse.csr_matrix)
    assert sparse.F.shape == dense.F.shape
    assert sparse.F.nnz == np.count_nonzero(dense.F)
    assert np.array_equal(sparse.F.toarray(), dense.F)
    assert sparse.error is None
    assert dense.error.shape == dense.F.shape and (dense.error >= 0).all()  # adaptive's stated bounds


def test_by_surface_is_the_cli_matrix(ff, tmp_path):
    r = ff.compute(data("two_squares_90.stl"), by_surface=True)
    expected = cli_matrix(tmp_path, data("two_squares_90.stl"), "--method", "exact", "--by-surface")
    np.testing.assert_allclose(r.F, expected, rtol=0, atol=1e-15)
    assert r.F.shape == (2, 2) and len(r.surfaces) == 2 and r.areas.shape == (2,)
    floor, wall = r.surfaces.index("floor"), r.surfaces.index("wall")
    assert r.F[floor, wall] == pytest.approx(0.2000437760754032, abs=1e-15)  # the closed form (README)


@pytest.mark.filterwarnings("ignore:some patches may block others")
def test_vs3_scene(ff, tmp_path):
    r = ff.compute(data("two_zones.vs3"), method="contour", order=2)
    expected = cli_matrix(tmp_path, data("two_zones.vs3"), "--method", "contour", "--order", "2")
    np.testing.assert_allclose(r.F, expected, rtol=0, atol=1e-15)


def test_rows_are_the_whole_runs_rows(ff):
    whole = ff.compute("builtin:cube?n=2", method="exact").F
    part = ff.compute("builtin:cube?n=2", method="exact", rows=(5, 9)).F
    assert np.array_equal(part[5:9], whole[5:9])
    assert not part[:5].any() and not part[9:].any()
    assert np.array_equal(ff.compute("builtin:cube?n=2", method="exact", rows=(20, None)).F[20:], whole[20:])


def test_drop_below_keeps_reciprocity_and_closed_rows(ff):
    r = ff.compute("builtin:cube?n=3", method="exact", drop_below=1e-2)
    t = r.report["truncation"]
    assert t["dropped_entries"] > 0 and t["eps"] == 1e-2
    F, A = r.F, r.areas
    assert F[F > 0].min() >= 1e-2
    np.testing.assert_allclose(F.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(A[:, None] * F, (A[:, None] * F).T, atol=1e-15)


def test_montecarlo_is_the_cli_matrix_with_its_errors(ff, tmp_path):
    if "montecarlo" not in ff.methods():
        pytest.skip("built without Embree: no montecarlo")
    r = ff.compute("builtin:cube", method="montecarlo", rays=256, seed=7, receivers="gauss:2")
    args = ["builtin:cube", "--method", "montecarlo", "--rays", "256", "--seed", "7", "--receivers", "gauss:2"]
    err = tmp_path / "E.csv"
    expected = cli_matrix(tmp_path, *args, "--error-output", str(err))
    assert np.array_equal(r.F, expected)
    assert np.array_equal(r.error, np.loadtxt(err, delimiter=","))
    assert r.report["rays"]["seed"] == 7


def test_hemicube_is_the_cli_matrix(ff, tmp_path):
    r = gl_or_skip(lambda: ff.compute("builtin:cube", method="hemicube", resolution=32))
    expected = cli_matrix(tmp_path, "builtin:cube", "--method", "hemicube", "--resolution", "32")
    assert np.array_equal(r.F, expected)
    assert r.report["visibility"] == "item-buffer"


def test_threads_do_not_change_the_matrix(ff):
    one = ff.compute("builtin:cornell?n=2", method="adaptive", threads=1).F
    two = ff.compute("builtin:cornell?n=2", method="adaptive", threads=2).F
    assert np.array_equal(one, two)
